// fix wall/disc2d: walls as segments in the x-z plane of the slab - the
// machine's (shield plates, lining, cutterhead spokes, bulkhead), moved by
// fix tunnel_advance, or the container's, fixed - each disc meeting each
// segment with the decks' law:
// LIGGGHTS's `wall/gran model hooke/stiffness tangential history
// absolute_damping on` on a mesh strip, term for term, for a sphere on
// y = 0 (the strip spans the slab, so the nearest point of the strip is the
// nearest point of its segment).
//
// Why: the same walls as fix mesh/surface strips cost about a fifth of a
// tunnel step, most of it O(particles) per mesh per step (the mesh contact
// history's marking and clean-up of every particle); here only the discs
// within a skin of a segment are visited, listed again when LIGGGHTS
// re-neighbours or the machine has moved half a skin.
//
// What it reproduces of the meshes: each (disc, segment) pair is one contact
// with its own shear history, created on touching and dropped on parting, as
// wall/gran's mesh history is; a segment's ends are free edges (a disc meets
// a spoke's edge in a slot as it meets the strip's edge); contacts with
// segments of different parts are independent, as wall/gran's are across
// meshes.  make_meshes.py draws the segments of one part disjoint, so no
// two segments of a part share an end (the mesh would merge such contacts).
// The meshes' own 1 cm pieces carry their history across coplanar neighbours;
// a whole segment has no seams to carry it across.
//
// The segments come from make_meshes.py machine or box (segments.txt, written
// with the STL meshes from the same geometry); the machine's are drawn at
// advance 0.

#include "fix_wall_disc2d.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "atom.h"
#include "comm.h"
#include "epb_args.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixWallDisc2d::FixWallDisc2d(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg),
      shift_(0.0),
      shift_at_build_(NAN),
      candidates_stale_(true),
      wall_type_(-1),
      history_(nullptr),
      reduced_at_(-1) {
  using namespace epb_args;
  const char *path = nullptr;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    if (strcmp(key, "parts") == 0) {
      const int n = integer(error, this, key, value_of(error, this, narg, arg, iarg + 1, key), 1);
      for (int k = 0; k < n; k++) {
        const std::string name = value_of(error, this, narg, arg, iarg + 2 + k, key);
        if (part_index(name) >= 0) fail(error, this, "'parts' lists '" + name + "' twice");
        parts_.push_back(name);
      }
      iarg += n + 2;
      continue;
    }
    const char *val = value_of(error, this, narg, arg, iarg + 1, key);
    if (strcmp(key, "file") == 0)
      path = val;
    else if (strcmp(key, "type") == 0)
      wall_type_ = integer(error, this, key, val, 1);
    else
      unknown_keyword(error, this, key);
  }
  if (!path)
    fail(error, this, "missing required keyword 'file' (segments.txt of make_meshes.py machine or box)");
  if (wall_type_ < 0) fail(error, this, "missing required keyword 'type' (the walls' atom type)");
  if (wall_type_ > atom->ntypes)
    fail(error, this,
         "'type' " + std::to_string(wall_type_) + " > atom types " + std::to_string(atom->ntypes));
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    fail(error, this, "needs atom_style sphere (radius, omega, torque)");
  const size_t listed = parts_.size();
  read_segments(path, listed > 0);
  for (size_t k = 0; k < listed; k++) {
    bool drawn = false;
    for (const Segment &g : segments_) drawn = drawn || g.part == static_cast<int>(k);
    if (!drawn)
      fail(error, this, "'parts' names '" + parts_[k] + "', which 'file' " + path + " does not draw");
  }
  part_v_.assign(parts_.size(), 0.0);
  part_force_mine_.assign(3 * parts_.size(), 0.0);
  part_force_all_.assign(3 * parts_.size(), 0.0);

  restart_peratom = 1;
  create_attribute = 1;
  vector_flag = 1;
  size_vector = 3 * static_cast<int>(parts_.size());  // force on each part [N]: x, y (0), z
  global_freq = 1;
  extvector = 1;

  FixWallDisc2d::grow_arrays(atom->nmax);  // this class's: called from the constructor
  atom->add_callback(0);
  atom->add_callback(1);
  for (int i = 0; i < atom->nlocal; i++) FixWallDisc2d::set_arrays(i);  // this class's, as grow_arrays
}

FixWallDisc2d::~FixWallDisc2d() {
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(history_);
}

// One segment a line: part x0 z0 x1 z1 [m]; '#' starts a comment.  With
// `listed`, every part must be one of the keyword parts' names.
void FixWallDisc2d::read_segments(const char *path, bool listed) {
  std::ifstream in(path);
  if (!in) epb_args::fail(error, this, std::string("cannot read 'file' ") + path);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    lineno++;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream s(line);
    std::string part;
    if (!(s >> part)) continue;
    double x0, z0, x1, z1;
    std::string extra;
    if (!(s >> x0 >> z0 >> x1 >> z1) || (s >> extra))
      epb_args::fail(error, this,
                     std::string("'file' ") + path + " line " + std::to_string(lineno) +
                         ": expected 'part x0 z0 x1 z1', got '" + line + "'");
    const double len = std::hypot(x1 - x0, z1 - z0);
    if (!(len > 0.0))
      epb_args::fail(
          error, this,
          std::string("'file' ") + path + " line " + std::to_string(lineno) + ": segment of length 0");
    int k = part_index(part);
    if (k < 0 && listed)
      epb_args::fail(error, this,
                     std::string("'file' ") + path + " line " + std::to_string(lineno) + " draws part '" +
                         part + "', which 'parts' does not list");
    if (k < 0) {
      k = static_cast<int>(parts_.size());
      parts_.push_back(part);
    }
    segments_.push_back({x0, z0, (x1 - x0) / len, (z1 - z0) / len, len, k});
  }
  if (segments_.empty()) epb_args::fail(error, this, std::string("'file' ") + path + " holds no segment");
}

int FixWallDisc2d::part_index(const std::string &name) const {
  for (size_t k = 0; k < parts_.size(); k++)
    if (parts_[k] == name) return static_cast<int>(k);
  return -1;
}

int FixWallDisc2d::setmask() { return PRE_NEIGHBOR | POST_FORCE; }

void FixWallDisc2d::init() {
  law_.load(modify, atom, force, "fix wall/disc2d");
  bool slab = false;
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "slab2d") == 0) slab = true;
  if (!slab) epb_args::fail(error, this, "needs fix slab2d (it computes contacts in x-z only)");
  candidates_stale_ = true;
}

void FixWallDisc2d::setup(int vflag) {
  candidates_stale_ = true;
  post_force(vflag);
}

void FixWallDisc2d::pre_neighbor() { candidates_stale_ = true; }

void FixWallDisc2d::place(double dx, double vx, int still_part) {
  shift_ = dx;
  for (size_t k = 0; k < part_v_.size(); k++) part_v_[k] = static_cast<int>(k) == still_part ? 0.0 : vx;
}

// The discs within a skin of a segment.  Between LIGGGHTS's neighbour builds
// a disc moves less than half a skin, and the list is built again once the
// machine has moved half a skin: no disc not listed can reach a segment.
void FixWallDisc2d::build_candidates() {
  candidates_.clear();
  const double skin = neighbor->skin;
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  std::vector<char> near(segments_.size());
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double reach = radius[i] + skin;
    for (size_t s = 0; s < segments_.size(); s++) {
      const Segment &g = segments_[s];
      const double px = x[i][0] - (g.x0 + shift_), pz = x[i][2] - g.z0;
      const double t = std::fmin(std::fmax(px * g.ux + pz * g.uz, 0.0), g.length);
      const double dx = px - t * g.ux, dz = pz - t * g.uz;
      near[s] = dx * dx + dz * dz < reach * reach;
      if (near[s]) candidates_.push_back({i, static_cast<int>(s)});
    }
    forget_others(i, near);
  }
  shift_at_build_ = shift_;
  candidates_stale_ = false;
}

// A contact with a segment no longer near has parted: its history goes.
void FixWallDisc2d::forget_others(int i, const std::vector<char> &near) {
  double *h = history_[i];
  for (int k = 0; k < SLOTS; k++) {
    const int seg = static_cast<int>(h[k * SLOT_VALUES]);
    if (seg >= 0 && !near[seg]) h[k * SLOT_VALUES] = -1.0;
  }
}

// The slot of particle i's contact with segment seg, -1: none.
int FixWallDisc2d::slot_of(int i, int seg) const {
  const double *h = history_[i];
  for (int k = 0; k < SLOTS; k++)
    if (static_cast<int>(h[k * SLOT_VALUES]) == seg) return k;
  return -1;
}

// Particle i's shear (x, z) with segment seg; a contact just made gets a
// free slot with zero shear.
double *FixWallDisc2d::shear_of(int i, int seg) {
  double *h = history_[i];
  const int k = slot_of(i, seg);
  if (k >= 0) return &h[k * SLOT_VALUES + 1];
  const int free_slot = slot_of(i, -1);
  if (free_slot < 0)
    epb_args::fail_one(error, this,
                       "particle " + std::to_string(static_cast<long long>(atom->tag[i])) +
                           " touches more than " + std::to_string(SLOTS) + " wall segments at once");
  double *slot = &h[free_slot * SLOT_VALUES];
  slot[0] = seg;
  slot[1] = slot[2] = 0.0;
  return slot + 1;
}

void FixWallDisc2d::post_force(int /*vflag*/) {
  if (candidates_stale_ || std::fabs(shift_ - shift_at_build_) > 0.5 * neighbor->skin) build_candidates();
  reduced_at_ = -1;
  std::fill(part_force_mine_.begin(), part_force_mine_.end(), 0.0);

  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const double dt = update->dt;
  const int row = law_.row;
  const bool update_history = update->setupflag == 0;  // the set-up's force leaves the history as it is

  for (const Candidate &c : candidates_) {
    const int i = c.i;
    const Segment &g = segments_[c.seg];
    const double px = x[i][0] - (g.x0 + shift_), pz = x[i][2] - g.z0;
    const double t = std::fmin(std::fmax(px * g.ux + pz * g.uz, 0.0), g.length);
    // delta: from the contact point on the wall to the centre
    const double delx = px - t * g.ux, delz = pz - t * g.uz;
    const double rsq = delx * delx + delz * delz;
    const double radi = radius[i];
    if (rsq >= radi * radi) {
      // parted (or never touching): wall/gran's mesh history drops the contact
      const int k = slot_of(i, c.seg);
      if (k >= 0) history_[i][k * SLOT_VALUES] = -1.0;
      continue;
    }
    const int tp = type[i] * row + wall_type_;
    const double r = std::sqrt(rsq);
    const double rinv = 1.0 / r;
    const double enx = delx * rinv, enz = delz * rinv;

    // surface model (wall): relative velocity at the contact
    const double vr1 = v[i][0] - part_v_[g.part];
    const double vr3 = v[i][2];
    const double vn = vr1 * enx + vr3 * enz;
    const double vt1 = vr1 - vn * enx;
    const double vt3 = vr3 - vn * enz;
    const double deltan = radi - r;
    const double cr = radi - 0.5 * deltan;
    const double wr2 = cr * omega[i][1] * rinv;
    const double vtr1 = vt1 - delz * wr2;
    const double vtr3 = vt3 + delx * wr2;

    // normal model: spring and dashpot
    const double Fn = -law_.gamman[tp] * vn + law_.kn[tp] * deltan;

    // tangential model: history spring, Coulomb limit, dashpot while sticking
    double *shear = shear_of(i, c.seg);  // [0] x, [1] z
    double Ft1, Ft3;
    epb_disc_law::tangential(law_.kt[tp], law_.gammat[tp], law_.friction[tp], Fn, enx, enz, vtr1, vtr3, dt,
                             update_history, shear[0], shear[1], Ft1, Ft3);
    const double tor2 = enz * Ft1 - enx * Ft3;
    const double fx = Fn * enx + Ft1;
    const double fz = Fn * enz + Ft3;
    f[i][0] += fx;
    f[i][2] += fz;
    torque[i][1] += -cr * tor2;
    part_force_mine_[3 * g.part] -= fx;
    part_force_mine_[3 * g.part + 2] -= fz;
  }
}

double FixWallDisc2d::part_force(int part, int dim) {
  if (reduced_at_ != update->ntimestep) {
    MPI_Allreduce(part_force_mine_.data(), part_force_all_.data(), static_cast<int>(part_force_mine_.size()),
                  MPI_DOUBLE, MPI_SUM, world);
    reduced_at_ = update->ntimestep;
  }
  return part_force_all_[3 * part + dim];
}

double FixWallDisc2d::compute_vector(int n) { return part_force(n / 3, n % 3); }

// --- per-particle history: it moves, grows and restarts with the particle ---

double FixWallDisc2d::memory_usage() { return atom->nmax * HISTORY * sizeof(double); }

void FixWallDisc2d::grow_arrays(int nmax) { memory->grow(history_, nmax, HISTORY, "wall/disc2d:history"); }

void FixWallDisc2d::copy_arrays(int i, int j, int /*delflag*/) {
  for (int k = 0; k < HISTORY; k++) history_[j][k] = history_[i][k];
}

void FixWallDisc2d::set_arrays(int i) {
  for (int k = 0; k < SLOTS; k++) {
    history_[i][k * SLOT_VALUES] = -1.0;
    history_[i][k * SLOT_VALUES + 1] = history_[i][k * SLOT_VALUES + 2] = 0.0;
  }
}

int FixWallDisc2d::pack_exchange(int i, double *buf) {
  for (int k = 0; k < HISTORY; k++) buf[k] = history_[i][k];
  return HISTORY;
}

int FixWallDisc2d::unpack_exchange(int nlocal, double *buf) {
  for (int k = 0; k < HISTORY; k++) history_[nlocal][k] = buf[k];
  return HISTORY;
}

int FixWallDisc2d::pack_restart(int i, double *buf) {
  buf[0] = HISTORY + 1;
  for (int k = 0; k < HISTORY; k++) buf[k + 1] = history_[i][k];
  return HISTORY + 1;
}

void FixWallDisc2d::unpack_restart(int nlocal, int nth) {
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < HISTORY; k++) history_[nlocal][k] = extra[nlocal][m++];
}

int FixWallDisc2d::size_restart(int /*nlocal*/) { return HISTORY + 1; }

int FixWallDisc2d::maxsize_restart() { return HISTORY + 1; }
