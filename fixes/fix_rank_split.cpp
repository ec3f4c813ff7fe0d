// fix rank_split: the processor grid over x and z, with its cuts where the
// particle counts are equal, set once, when the fix is defined.
//
// The decks' boxes hold far more than the particles: the tunnel box reaches
// left of the ground by the lining's travel and above it for heave, so
// LIGGGHTS's uniform grid idles the ranks over empty space (an x split
// would leave half of them empty) and the z split the decks used gives thin
// slabs at 16 ranks and more.  LAMMPS's balance command moves the cuts to
// equal counts; LIGGGHTS 3.8 keeps the machinery (Comm's xsplit/zsplit with
// uniform = 0, Irregular's migration) but not the command.  This fix sets the
// grid (px x 1 x pz: the slab is one particle thick in y) to the one with the
// shortest cell perimeter over the particles' extent, then cuts x and z at
// the count quantiles, and moves the particles to their new ranks.
//
// The split happens at the first run's set-up, not when the fix is defined:
// the contact history a restart holds is restored at the run's init, into
// per-particle arrays that migrate with the particles (the restart's own
// copy would not).  The meshes must be defined after the fix: a mesh hands
// its elements to the ranks at its first set-up, after this one.
//
// LIGGGHTS keeps the cuts as fractions of the box, so they move with it: a
// run whose box differs from the one the cuts were made in (change_box
// between runs) is split again at its set-up, and shrink-wrapped boundaries,
// which move the box at every re-neighbouring, are refused.

#include "fix_rank_split.h"

#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "epb_args.h"
#include "error.h"
#include "irregular.h"
#include "modify.h"

using namespace LAMMPS_NS;

namespace {
// two histograms of 8-byte counts per bin and dimension: 16 MB at most
const int MAX_BINS = 1 << 20;
}  // namespace

FixRankSplit::FixRankSplit(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg),
      bins_(4096),
      requested_{0, 1, 0},
      shares_{0.0, 0.0, 0.0},
      done_(false),
      split_lo_{0.0, 0.0, 0.0},
      split_hi_{0.0, 0.0, 0.0} {
  using namespace epb_args;
  for (int iarg = 3; iarg < narg;) {
    if (std::strcmp(arg[iarg], "grid") == 0) {
      requested_[0] = integer(error, this, "grid", value_of(error, this, narg, arg, iarg + 1, "grid"), 1);
      requested_[2] = integer(error, this, "grid", value_of(error, this, narg, arg, iarg + 2, "grid"), 1);
      iarg += 3;
    } else if (std::strcmp(arg[iarg], "bins") == 0) {
      const char *text = value_of(error, this, narg, arg, iarg + 1, "bins");
      bins_ = integer(error, this, "bins", text, 16);
      if (bins_ > MAX_BINS)
        fail(error, this,
             "'bins' must be <= " + std::to_string(MAX_BINS) + " (two 8-byte counts per bin), got '" + text +
                 "'");
      iarg += 2;
    } else {
      unknown_keyword(error, this, arg[iarg]);
    }
  }
  if (igroup != 0)
    fail(error, this, std::string("group must be all (the cuts count every particle), got '") + arg[1] + "'");
  if (domain->triclinic) fail(error, this, "needs an orthogonal box");
  require_fixed_box();
  if (requested_[0] && requested_[0] * requested_[2] != comm->nprocs)
    fail(error, this,
         "'grid' " + std::to_string(requested_[0]) + " " + std::to_string(requested_[2]) +
             " must multiply to the " + std::to_string(comm->nprocs) + " ranks of this run");
  if (atom->natoms == 0) fail(error, this, "no particles to split the ranks by");
  for (int i = 0; i < modify->nfix; i++)
    if (std::strncmp(modify->fix[i]->style, "mesh/surface", 12) == 0)
      fail(error, this,
           std::string("fix ") + modify->fix[i]->id + " (" + modify->fix[i]->style +
               ") is defined before it: define rank_split before the meshes, which hand their elements to "
               "the ranks at their first set-up");

  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;
}

int FixRankSplit::setmask() { return FixConst::PRE_EXCHANGE; }

// The cuts are fractions of the box: a box that moves while the cuts stay
// would carry them off the particles' quantiles without a word.
void FixRankSplit::require_fixed_box() {
  for (int d = 0; d < 3; d++)
    for (int side = 0; side < 2; side++)
      if (domain->boundary[d][side] >= 2)
        epb_args::fail(error, this,
                       std::string("needs fixed or periodic boundaries (boundary f|p), got shrink-wrapped ") +
                           "xyz"[d] + (side ? "hi" : "lo") +
                           ": the box would move at every re-neighbouring, and the cuts with it");
}

void FixRankSplit::init() { require_fixed_box(); }

// At the first run's set-up: the fixes that keep state in a restart have
// read it back by then (the pair's contact history at its init), and the
// meshes hand out their elements after this (their first setup_pre_force).
// Again at the set-up of a run whose box is not the one the cuts were made
// in (change_box between runs).
void FixRankSplit::setup_pre_exchange() {
  bool same_box = done_;
  for (int k = 0; k < 3; k++)
    same_box = same_box && domain->boxlo[k] == split_lo_[k] && domain->boxhi[k] == split_hi_[k];
  if (same_box) return;
  done_ = true;
  for (int k = 0; k < 3; k++) {
    split_lo_[k] = domain->boxlo[k];
    split_hi_[k] = domain->boxhi[k];
  }
  // the particles' extent
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) {
      lo[k] = std::min(lo[k], atom->x[i][k]);
      hi[k] = std::max(hi[k], atom->x[i][k]);
    }
  double glo[3], ghi[3];
  MPI_Allreduce(lo, glo, 3, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(hi, ghi, 3, MPI_DOUBLE, MPI_MAX, world);
  const double extent[3] = {ghi[0] - glo[0], ghi[1] - glo[1], ghi[2] - glo[2]};

  int grid[3] = {1, 1, 1};
  choose_grid(comm->nprocs, extent, grid);
  for (int k = 0; k < 3; k++) comm->user_procgrid[k] = grid[k];
  comm->set_proc_grid(0);
  const std::vector<double> xs = cuts(0, grid[0]), zs = cuts(2, grid[2]);
  std::copy(xs.begin(), xs.end(), comm->xsplit);
  std::copy(zs.begin(), zs.end(), comm->zsplit);
  comm->uniform = 0;
  domain->set_local_box();
  atom->setup();  // the sort bins of the new sub-box

  const bigint before = atom->natoms;
  Irregular irregular(lmp);
  irregular.migrate_atoms();
  bigint nlocal = atom->nlocal, after = 0;
  MPI_Allreduce(&nlocal, &after, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (after != before)
    epb_args::fail(
        error, this,
        "particles lost moving to the new ranks: " + std::to_string(static_cast<long long>(before)) +
            " before, " + std::to_string(static_cast<long long>(after)) + " after");
  report();
}

// The px x 1 x pz grid of the shortest cell perimeter (the ghost layers a rank
// exchanges) over the particles' extent.  Grids within 5 % of the shortest go
// to the fewest x cuts: on the decks' 2:1 grounds 4x4 and 8x2 tie exactly at
// 16 ranks, and an x cut puts the machine's mesh work on fewer ranks
// (bench/README.md), so the choice must not hang on the top disc's height.
void FixRankSplit::choose_grid(int nprocs, const double extent[3], int grid[3]) const {
  grid[1] = 1;
  if (requested_[0]) {
    grid[0] = requested_[0];
    grid[2] = requested_[2];
    return;
  }
  auto perimeter = [&](int px) { return extent[0] / px + extent[2] / (nprocs / px); };
  double best = 1e300;
  for (int px = 1; px <= nprocs; px++)
    if (nprocs % px == 0) best = std::min(best, perimeter(px));
  for (int px = 1; px <= nprocs; px++)
    if (nprocs % px == 0 && perimeter(px) <= 1.05 * best) {
      grid[0] = px;
      grid[2] = nprocs / px;
      return;
    }
}

// Fractions of the box (0 ... 1) at which `parts` ranks along dimension dim
// hold equal particle counts, from a histogram of bins_ bins over the box.
std::vector<double> FixRankSplit::cuts(int dim, int parts) const {
  std::vector<double> split(parts + 1, 0.0);
  split[parts] = 1.0;
  if (parts == 1) return split;
  const double lo = domain->boxlo[dim], width = domain->prd[dim];
  std::vector<double> local(bins_, 0.0), count(bins_, 0.0);
  for (int i = 0; i < atom->nlocal; i++) {
    // clamped as a double: a NaN or huge coordinate has no int value
    double t = (atom->x[i][dim] - lo) / width * bins_;
    if (!(t >= 0.0)) t = 0.0;
    if (t > bins_ - 1) t = bins_ - 1;
    local[static_cast<int>(t)] += 1.0;
  }
  MPI_Allreduce(local.data(), count.data(), bins_, MPI_DOUBLE, MPI_SUM, world);
  double total = 0.0;
  for (double c : count) total += c;
  double below = 0.0;
  int k = 1;
  for (int b = 0; b < bins_ && k < parts; b++) {
    // the cut inside bin b where the running count reaches k / parts of all
    while (k < parts && below + count[b] >= total * k / parts) {
      const double into = count[b] > 0.0 ? (total * k / parts - below) / count[b] : 0.0;
      split[k] = (b + into) / bins_;
      k++;
    }
    below += count[b];
  }
  // cuts one bin apart at least: a rank of zero width would hold nothing
  for (int i = 1; i < parts; i++) split[i] = std::max(split[i], split[i - 1] + 1.0 / bins_);
  if (split[parts - 1] >= 1.0)
    epb_args::fail(error, this,
                   std::to_string(parts) + " ranks along " + std::string(1, "xyz"[dim]) + " are more than " +
                       std::to_string(bins_) + " bins can cut: raise 'bins' or use fewer ranks");
  return split;
}

void FixRankSplit::report() {
  const double n = atom->nlocal;
  double lo = 0.0, hi = 0.0;
  MPI_Allreduce(&n, &lo, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(&n, &hi, 1, MPI_DOUBLE, MPI_MAX, world);
  shares_[0] = lo;
  shares_[1] = hi;
  shares_[2] = static_cast<double>(atom->natoms) / comm->nprocs;
  if (comm->me != 0) return;
  char line[256];
  snprintf(line, sizeof line,
           "fix rank_split: %d x %d x %d ranks, cut at equal particle counts: particles per rank min %.0f "
           "max %.0f "
           "mean %.1f\n",
           comm->procgrid[0], comm->procgrid[1], comm->procgrid[2], shares_[0], shares_[1], shares_[2]);
  if (screen) fputs(line, screen);
  if (logfile) fputs(line, logfile);
}

double FixRankSplit::compute_vector(int i) { return shares_[i]; }
