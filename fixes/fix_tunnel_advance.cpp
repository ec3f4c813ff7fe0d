// fix tunnel_advance: moves the machine meshes together along +x.
//
// The machine is a set of fix mesh/surface walls drawn at its first position
// (meshes/make_meshes.py machine).  Each step the meshes are translated by
// speed * dt (no further than the target) and their node velocity is set, so
// fix wall/gran sees a moving wall.  Only this fix moves these meshes: a fix
// move/mesh on the same mesh would double the motion, and it restores its
// elapsed time truncated to an integer after read_restart (LIGGGHTS 3.8).
// The meshes restore their node positions from a restart file themselves;
// this fix restores the face position and the placement bookkeeping.
//
// Or the machine is one fix wall/disc2d (`walls ID`, segments in the slab's
// plane, drawn at advance 0 by the same script): it is placed each step at
// the machine's travel and velocity, and its part named by `lining` is the
// lining.
//
// The mesh named by `lining ID still` translates with the machine but keeps
// node velocity zero: a plate of constant section sliding in its own
// plane is, to the soil, the same surface as one at rest, so its contacts
// feel a lining that stays where it was built, as a segmental lining does.

#include "fix_tunnel_advance.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "custom_value_tracker.h"
#include "domain.h"
#include "epb_args.h"
#include "epb_delete.h"
#include "epb_timer.h"
#include "error.h"
#include "fix_mesh.h"
#include "fix_wall_disc2d.h"
#include "modify.h"
#include "tri_mesh.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixTunnelAdvance::FixTunnelAdvance(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg),
      diameter_(-1.0),
      axis_z_(NAN),
      chamber_length_(-1.0),
      face_start_(NAN),
      face_(NAN),
      target_(NAN),
      speed_(0.1),
      clear_(true),
      placed_(false),
      removed_(0),
      v_now_(0.0),
      progress_(0),
      wall_start_(0.0),
      face_at_setup_(0.0) {
  using namespace epb_args;
  std::string lining_id;      // keyword lining: the lining's mesh, if named
  bool lining_still = false;  // and whether it stays at rest
  for (int iarg = 3; iarg < narg;) {
    const char *key = arg[iarg];
    if (strcmp(key, "meshes") == 0) {
      const int n = integer(error, this, key, value_of(error, this, narg, arg, iarg + 1, key), 1);
      for (int k = 0; k < n; k++) {
        const char *mid = value_of(error, this, narg, arg, iarg + 2 + k, key);
        mesh_ids_.push_back(strdup(mid));
      }
      iarg += 2 + n;
      continue;
    }
    if (strcmp(key, "walls") == 0) {
      walls_id_ = value_of(error, this, narg, arg, iarg + 1, key);
      iarg += 2;
      continue;
    }
    if (strcmp(key, "lining") == 0) {
      lining_id = value_of(error, this, narg, arg, iarg + 1, key);
      static const char *const motions[] = {"moving", "still", nullptr};
      lining_still = choice(error, this, key, value_of(error, this, narg, arg, iarg + 2, key), motions) == 1;
      iarg += 3;
      continue;
    }
    const char *val = value_of(error, this, narg, arg, iarg + 1, key);
    if (strcmp(key, "diameter") == 0)
      diameter_ = number(error, this, key, val, POSITIVE);
    else if (strcmp(key, "axis_z") == 0)
      axis_z_ = number(error, this, key, val);
    else if (strcmp(key, "chamber") == 0)
      chamber_length_ = number(error, this, key, val, POSITIVE);
    else if (strcmp(key, "face") == 0)
      face_start_ = number(error, this, key, val);
    else if (strcmp(key, "target") == 0)
      target_ = number(error, this, key, val);
    else if (strcmp(key, "progress") == 0)
      progress_ = integer(error, this, key, val, 0);
    else if (strcmp(key, "speed") == 0)
      speed_ = number(error, this, key, val, NONNEGATIVE);
    else if (strcmp(key, "clear") == 0) {
      static const char *const yn[] = {"yes", "no", nullptr};
      clear_ = choice(error, this, key, val, yn) == 0;
    } else
      unknown_keyword(error, this, key);
    iarg += 2;
  }
  if (mesh_ids_.empty() && walls_id_.empty())
    fail(error, this, "missing required keyword 'meshes' or 'walls' (the machine's walls)");
  if (!mesh_ids_.empty() && !walls_id_.empty())
    fail(error, this, "'meshes' and 'walls' both given: the machine is drawn one way");
  if (diameter_ < 0.0) fail(error, this, "missing required keyword 'diameter'");
  if (std::isnan(axis_z_)) fail(error, this, "missing required keyword 'axis_z'");
  if (chamber_length_ < 0.0) fail(error, this, "missing required keyword 'chamber'");
  if (std::isnan(face_start_)) fail(error, this, "missing required keyword 'face'");
  if (std::isnan(target_)) target_ = face_start_;
  if (target_ < face_start_)
    fail(
        error, this,
        "'target' " + num(target_) + " is behind 'face' " + num(face_start_) + ": the machine only advances");
  for (char *mid : mesh_ids_) {
    Fix *f = other_fix(error, modify, this, "meshes", mid, "mesh/surface");
    meshes_.push_back(static_cast<FixMesh *>(f));
  }
  for (size_t a = 0; a < mesh_ids_.size(); a++)
    for (size_t b = a + 1; b < mesh_ids_.size(); b++)
      if (strcmp(mesh_ids_[a], mesh_ids_[b]) == 0)
        fail(error, this, std::string("'meshes' lists '") + mesh_ids_[a] + "' twice");
  if (!walls_id_.empty()) {
    walls_ = static_cast<FixWallDisc2d *>(
        other_fix(error, modify, this, "walls", walls_id_.c_str(), "wall/disc2d"));
    if (!lining_id.empty()) {
      const int part = walls_->part_index(lining_id);
      if (part < 0) fail(error, this, "'lining' names '" + lining_id + "', which is no part of the 'walls'");
      if (lining_still) still_part_ = part;
    }
  } else if (!lining_id.empty()) {
    size_t k = 0;
    while (k < mesh_ids_.size() && lining_id != mesh_ids_[k]) k++;
    if (k == mesh_ids_.size())
      fail(error, this, "'lining' names '" + lining_id + "', which is not one of the 'meshes'");
    if (lining_still) still_mesh_ = static_cast<int>(k);
  }
  face_ = face_start_;

  restart_global = 1;
  time_integrate = 0;
  scalar_flag = 1;  // face position [m]
  vector_flag = 1;
  size_vector = 5;  // face [m], travelled [m], speed now [m/s], removed at placement, own time [s]
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
}

bool FixTunnelAdvance::has_part(const std::string &name) const {
  if (walls_) return walls_->part_index(name) >= 0;
  for (char *mid : mesh_ids_)
    if (name == mid) return true;
  return false;
}

double FixTunnelAdvance::part_force_x(const std::string &name) {
  if (walls_) return walls_->part_force(walls_->part_index(name), 0);
  for (size_t k = 0; k < mesh_ids_.size(); k++)
    // mesh/surface/stress: vector 1-3 is the total force on the mesh [N]
    if (name == mesh_ids_[k] && mesh_unchanged(k))
      return strcmp(meshes_[k]->style, "mesh/surface/stress") == 0 ? meshes_[k]->compute_vector(0) : NAN;
  return NAN;
}

FixTunnelAdvance::~FixTunnelAdvance() {
  for (char *mid : mesh_ids_) free(mid);
}

// PRE_EXCHANGE only so that Modify calls setup_pre_exchange (its list holds
// pre_exchange fixes alone): placement clearing runs there, before the
// neighbour lists of the first step are built.
int FixTunnelAdvance::setmask() { return INITIAL_INTEGRATE | PRE_EXCHANGE; }

void FixTunnelAdvance::post_create() {
  for (FixMesh *m : meshes_) m->mesh()->registerMove(false, true, false);
}

void FixTunnelAdvance::pre_delete(bool unfixflag) {
  if (!unfixflag) return;
  // a mesh fix unfixed before this one is freed: only the ones still there
  for (size_t k = 0; k < meshes_.size(); k++)
    if (mesh_unchanged(k)) meshes_[k]->mesh()->unregisterMove(false, true, false);
}

bool FixTunnelAdvance::mesh_unchanged(size_t k) const {
  const int i = modify->find_fix(mesh_ids_[k]);
  return i >= 0 && modify->fix[i] == meshes_[k];
}

void FixTunnelAdvance::init() {
  // placed before any set-up force: the walls' fix is defined before this
  // one, so its setup runs first, and on a resumed run they would otherwise
  // still be where the file draws them
  if (walls_) {
    epb_args::require_unchanged(error, modify, this, walls_id_.c_str(), walls_);
    walls_->place(travelled(), 0.0, still_part_);
  }
  // a mesh fix deleted and redefined since this fix was created
  for (size_t k = 0; k < mesh_ids_.size(); k++)
    if (!mesh_unchanged(k))
      epb_args::fail(error, this, std::string("mesh fix '") + mesh_ids_[k] + "' was deleted or replaced");
  check_meshes_stay_in_box();
  if (modify->n_fixes_style("move/mesh") > 0 && comm->me == 0)
    error->warning(FLERR,
                   "fix tunnel_advance: a fix move/mesh is defined: it must not move the machine meshes");
}

void FixTunnelAdvance::check_meshes_stay_in_box() {
  // LIGGGHTS drops mesh elements outside a fixed box without an error; a
  // machine that would leave the box through its travel is refused here.
  // Once a run has dealt the elements out, a rank holds only those near its
  // sub-box: the extent is reduced over all ranks, so all of them decide.
  const double ahead = target_ - face_;
  for (size_t k = 0; k < meshes_.size(); k++) {
    double mine[6] = {INFINITY, INFINITY, INFINITY, -INFINITY, -INFINITY, -INFINITY};
    meshes_[k]->box_extent(mine[0], mine[3], mine[1], mine[4], mine[2], mine[5]);
    double lo[3], hi[3];
    MPI_Allreduce(mine, lo, 3, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(mine + 3, hi, 3, MPI_DOUBLE, MPI_MAX, world);
    const double *blo = domain->boxlo, *bhi = domain->boxhi;
    const double tol = 1e-9 * (bhi[0] - blo[0]);
    char msg[320];
    if (lo[0] < blo[0] - tol || hi[0] + ahead > bhi[0] + tol || lo[2] < blo[2] - tol ||
        hi[2] > bhi[2] + tol) {
      snprintf(
          msg, sizeof msg,
          "mesh '%s' spans x %g..%g m (%g m at the target), z %g..%g m: outside the box x %g..%g, z %g..%g "
          "(the lining trails the machine: make the ground with room left of x = 0, decks/ground -var "
          "x_left)",
          mesh_ids_[k], lo[0], hi[0], hi[0] + ahead, lo[2], hi[2], blo[0], bhi[0], blo[2], bhi[2]);
      epb_args::fail(error, this, msg);
    }
  }
}

bool FixTunnelAdvance::in_chamber(double x, double z) const {
  return x > bulkhead() && x < face_ && std::fabs(z - axis_z_) < radius();
}

void FixTunnelAdvance::clear_machine_footprint() {
  // Everything the machine occupies: the lining interior behind the
  // bulkhead, and any particle overlapping a wall; chamber particles that
  // touch no wall stay (an EPB chamber is full of soil).
  double **x = atom->x;
  double *r = atom->radius;
  std::vector<int> gone;
  const double R = radius();
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double dz = std::fabs(x[i][2] - axis_z_);
    if (x[i][0] >= face_ + r[i] || dz >= R + r[i]) continue;  // clear of the machine
    const bool in_lining = x[i][0] < bulkhead() + r[i];
    const bool on_plate = dz > R - r[i];
    const bool on_cutter = x[i][0] > face_ - r[i];
    if (in_lining || on_plate || on_cutter) gone.push_back(static_cast<int>(i));
  }
  removed_ += epb_delete::delete_local(lmp, gone);
  if (comm->me == 0) {
    char msg[160];
    snprintf(msg, sizeof msg,
             "fix tunnel_advance %s: placed at face x = %g m, removed %ld overlapping particles\n", id, face_,
             static_cast<long>(removed_));
    if (screen) fputs(msg, screen);
    if (logfile) fputs(msg, logfile);
  }
}

void FixTunnelAdvance::setup_pre_exchange() {
  if (!placed_ && clear_) clear_machine_footprint();
  placed_ = true;
}

void FixTunnelAdvance::setup(int /*vflag*/) {
  // wall/gran reads the node velocity "v" of a moving mesh
  for (FixMesh *m : meshes_) {
    CustomValueTracker &p = m->mesh()->prop();
    if (!p.getElementProperty<MultiVectorContainer<double, 3, 3> >("v"))
      p.addElementProperty<MultiVectorContainer<double, 3, 3> >("v", "comm_none", "frame_general",
                                                                "restart_no");
  }
  move_meshes(0.0, 0.0);  // the walls' fix was placed at rest in init
  wall_start_ = MPI_Wtime();
  face_at_setup_ = face_;
}

void FixTunnelAdvance::report_progress() {
  // advance, percent of the way to the target, and the wall time still to go
  const double total = target_ - face_start_;
  const double pct = total > 0.0 ? 100.0 * (face_ - face_start_) / total : 100.0;
  const double done_now = face_ - face_at_setup_;
  const double elapsed = MPI_Wtime() - wall_start_;
  char eta[32] = "-";
  if (done_now > 0.0) {
    const double left = elapsed * (target_ - face_) / done_now;
    snprintf(eta, sizeof eta, "%dh%02dm%02ds", static_cast<int>(left / 3600),
             static_cast<int>(std::fmod(left, 3600.0) / 60), static_cast<int>(std::fmod(left, 60.0)));
  }
  char msg[200];
  snprintf(msg, sizeof msg, "tunnel_advance %s: step %ld face %.4f m of %.4f m (%.1f %%) ETA %s\n", id,
           static_cast<long>(update->ntimestep), face_, target_, pct, eta);
  // flushed: a run whose screen is a file or pipe (post/run_demo.py's
  // console.txt, nohup, a batch queue) would otherwise show its progress
  // only when the stdio buffer fills, minutes apart
  if (screen) {
    fputs(msg, screen);
    fflush(screen);
  }
  if (logfile) {
    fputs(msg, logfile);
    fflush(logfile);
  }
}

void FixTunnelAdvance::move_meshes(double dx, double vx) {
  const double d[3] = {dx, 0.0, 0.0};
  for (size_t k = 0; k < meshes_.size(); k++) {
    FixMesh *m = meshes_[k];
    const double v_wall = static_cast<int>(k) == still_mesh_ ? 0.0 : vx;
    if (dx != 0.0) m->mesh()->move(d);
    MultiVectorContainer<double, 3, 3> *v =
        m->mesh()->prop().getElementProperty<MultiVectorContainer<double, 3, 3> >("v");
    if (!v) continue;
    double ***vn = v->begin();
    const int n = v->size();
    for (int e = 0; e < n; e++)
      for (int j = 0; j < 3; j++) {
        vn[e][j][0] = v_wall;
        vn[e][j][1] = vn[e][j][2] = 0.0;
      }
  }
}

void FixTunnelAdvance::initial_integrate(int /*vflag*/) {
  epb_timer::Scope timing(self_seconds_);
  const double dt = update->dt;
  const double dx = std::fmin(speed_ * dt, std::fmax(target_ - face_, 0.0));
  v_now_ = dx / dt;
  face_ += dx;
  if (std::fabs(target_ - face_) < 1e-12 * std::fmax(1.0, std::fabs(target_))) face_ = target_;
  move_meshes(dx, v_now_);
  if (walls_) walls_->place(travelled(), v_now_, still_part_);
  if (progress_ > 0 && comm->me == 0 && update->ntimestep % progress_ == 0) report_progress();
}

void FixTunnelAdvance::write_restart(FILE *fp) {
  const double list[5] = {face_start_, face_, placed_ ? 1.0 : 0.0, static_cast<double>(removed_),
                          static_cast<double>(mesh_ids_.size())};
  if (comm->me == 0) {
    int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 5, fp);
  }
}

void FixTunnelAdvance::restart(char *buf) {
  const double *list = reinterpret_cast<double *>(buf);
  // meshes restore their own position from the file; walls/disc2d take it
  // from the travel, so they resume a run written with either
  if (!walls_ && static_cast<size_t>(list[4]) != mesh_ids_.size())
    epb_args::fail(error, this,
                   "restart file was written with " + std::to_string(static_cast<int>(list[4])) +
                       " machine meshes, this deck has " + std::to_string(mesh_ids_.size()) +
                       " (a run of the wall/disc2d machine resumes only with it: -var machine segments)");
  face_start_ = list[0];
  face_ = list[1];
  placed_ = list[2] > 0.5;
  removed_ = static_cast<bigint>(list[3]);
  if (target_ < face_) target_ = face_;  // a target already passed: hold
}

double FixTunnelAdvance::compute_scalar() { return face_; }

double FixTunnelAdvance::compute_vector(int n) {
  switch (n) {
    case 0:
      return face_;
    case 1:
      return travelled();
    case 2:
      return v_now_;
    case 3:
      return static_cast<double>(removed_);
    default:
      return epb_timer::slowest_rank(self_seconds_, world);
  }
}
