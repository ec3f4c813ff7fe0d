// fix far_field_sleep: a sleeping far field for the tunnel scene.
//
// Most of a tunnel ground, below the invert and far ahead of the face, is at
// rest while the machine drives.  A particle of the fix group falls asleep
// at a window boundary (every `window` steps) when
//   - it has moved less than `still` since the previous boundary,
//   - its unbalanced force is at most `force` times its weight, and its
//     torque at most `force` times weight x radius,
//   - it is farther than `distance` from the machine: the strip the tunnel
//     occupies from the lining to the face, plus the conditioning cap ahead
//     of the face when `condition` names the fix region_friction.
// A sleeping particle is not integrated (velocity, spin, force and torque
// held at zero), and pair gran/disc2d skips a contact between two sleepers;
// a contact between a sleeper and an awake particle is computed as always,
// so a sleeper still pushes on the awake soil with its full stiffness.
//
// Every `every` steps the pair computes every contact (a full pass) and the
// fix wakes a sleeper whose unbalanced force or torque, now complete, is
// above the threshold (the soil above a cavity loses its support and wakes),
// or that the machine has come within `distance` of.  Between full passes a
// sleeper cannot move, so its missing contacts change nothing; the awake
// particles' forces are complete on every step.  The machine's advance over
// `every` steps is added to `distance`, so no history row between two full
// passes finds a sleeper nearer than `distance`.
//
// The sleeping set is a group (`ID_asleep`): its mask bit travels with
// migration, ghost borders and restart files; between re-neighbourings the
// fix sends the bit to the ghosts after each decision.  Only the fix group
// sleeps: a fix defined again (same ID) starts with the group empty unless
// it resumes a restart file's state, and a particle outside the fix group
// (a restart's sleeper given to a fix on another group) is woken at set-up.
// A particle created while the fix exists starts awake with a new window.

#include "fix_far_field_sleep.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "epb_args.h"
#include "epb_timer.h"
#include "error.h"
#include "fix_gravity.h"
#include "fix_region_friction.h"
#include "fix_tunnel_advance.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const int REF_COLUMNS = 3;  // x, z at the window start; 1 if a full window runs

double clamp_positive(double v) { return v > 0.0 ? v : 0.0; }
}  // namespace

FixFarFieldSleep::FixFarFieldSleep(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg),
      still_(-1.0),
      window_(2000),
      every_(50),
      force_(2.0),
      reach_(-1.0),
      tunnel_id_(nullptr),
      condition_id_(nullptr),
      tunnel_(nullptr),
      condition_(nullptr),
      sleep_bit_(0),
      g_(0.0),
      full_pass_(true),
      last_window_step_(-1),
      ref_(nullptr),
      asleep_(nullptr),
      woken_(0.0),
      slept_(0.0) {
  using namespace epb_args;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    const char *val = value_of(error, this, narg, arg, iarg + 1, key);
    if (strcmp(key, "still") == 0) {
      still_ = number(error, this, key, val, POSITIVE);
    } else if (strcmp(key, "window") == 0) {
      window_ = integer(error, this, key, val, 1);
    } else if (strcmp(key, "every") == 0) {
      every_ = integer(error, this, key, val, 1);
    } else if (strcmp(key, "force") == 0) {
      force_ = number(error, this, key, val, POSITIVE);
    } else if (strcmp(key, "distance") == 0) {
      reach_ = number(error, this, key, val, NONNEGATIVE);
    } else if (strcmp(key, "tunnel") == 0) {
      tunnel_id_ = strdup(val);
    } else if (strcmp(key, "condition") == 0) {
      condition_id_ = strdup(val);
    } else {
      unknown_keyword(error, this, key);
    }
  }
  if (still_ < 0.0) fail(error, this, "missing required keyword 'still' (a displacement [m])");
  if (window_ % every_ != 0)
    fail(error, this,
         "'window' must be a multiple of 'every' (" + std::to_string(every_) + "), got '" +
             std::to_string(window_) + "'");
  if (tunnel_id_) {
    tunnel_ = static_cast<FixTunnelAdvance *>(
        other_fix(error, modify, this, "tunnel", tunnel_id_, "tunnel_advance"));
    if (reach_ < 0.0)
      fail(error, this, "keyword 'tunnel' needs 'distance' (how near the machine nothing sleeps [m])");
  } else if (reach_ >= 0.0 || condition_id_) {
    fail(error, this, "'distance' and 'condition' are measured from the machine: they need keyword 'tunnel'");
  }
  if (condition_id_)
    condition_ = static_cast<FixRegionFriction *>(
        other_fix(error, modify, this, "condition", condition_id_, "region_friction"));
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    fail(error, this, "needs atom_style sphere (radius, mass, omega, torque)");

  // the sleeping set as a group: a restart file brings it back; any other
  // bits of it (a fix of this ID defined before) are stale
  group_name_ = std::string(id) + "_asleep";
  if (group->find(group_name_.c_str()) < 0) group->create(group_name_.c_str(), nullptr);
  sleep_bit_ = group->bitmask[group->find(group_name_.c_str())];
  if (!modify->have_restart_data(this))
    for (int i = 0; i < atom->nlocal + atom->nghost; i++) atom->mask[i] &= ~sleep_bit_;

  restart_peratom = 1;
  peratom_flag = 1;
  size_peratom_cols = 0;
  peratom_freq = 1;
  // no global scalar: in an atom-style variable f_ID is then the per-atom flag
  vector_flag = 1;
  size_vector = 5;  // asleep, nearest sleeper to the machine [m], woken, slept, own time [s]
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  comm_forward = 1;
  create_attribute = 1;  // set_arrays for particles created while it exists

  FixFarFieldSleep::grow_arrays(atom->nmax);  // this class's: called from the constructor
  atom->add_callback(0);
  atom->add_callback(1);
  for (int i = 0; i < atom->nlocal; i++) {
    set_reference(i, false);
    asleep_[i] = (atom->mask[i] & sleep_bit_) ? 1.0 : 0.0;
  }
}

FixFarFieldSleep::~FixFarFieldSleep() {
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(ref_);
  memory->destroy(asleep_);
  free(tunnel_id_);
  free(condition_id_);
}

int FixFarFieldSleep::setmask() { return PRE_FORCE | POST_FORCE; }

void FixFarFieldSleep::init() {
  using namespace epb_args;
  if (tunnel_) require_unchanged(error, modify, this, tunnel_id_, tunnel_);
  if (condition_) require_unchanged(error, modify, this, condition_id_, condition_);
  auto *gravity = static_cast<FixGravity *>(modify->find_fix_style("gravity", 0));
  if (!gravity) fail(error, this, "needs fix gravity: the wake threshold is a fraction of the weight");
  double acc[3];
  gravity->get_gravity(acc);
  g_ = std::sqrt(acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]);
  if (!(g_ > 0.0)) fail(error, this, "needs gravity > 0: the wake threshold is a fraction of the weight");
  // a force added after this fix would move a sleeper and be missing from
  // the unbalanced force the decisions read
  epb_args::require_last_force_fix(error, modify, this, "far_field_sleep");
}

void FixFarFieldSleep::setup_pre_force(int /*vflag*/) { full_pass_ = true; }

void FixFarFieldSleep::pre_force(int /*vflag*/) { full_pass_ = update->ntimestep % every_ == 0; }

// No decision at a run's setup: its step repeats the last of the run before,
// and LIGGGHTS's wall/gran gives particles touching a wall another force
// there than on the steps (up to several weights, stock and fast paths
// alike), which would wake them.  So a run split at any step, or resumed from
// a restart file, decides as the straight run does.
void FixFarFieldSleep::setup(int /*vflag*/) {
  epb_timer::Scope timed(self_seconds_);
  int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    // outside the fix group nothing sleeps (nothing would wake it)
    if (!(mask[i] & groupbit) && (mask[i] & sleep_bit_)) {
      mask[i] &= ~sleep_bit_;
      set_reference(i, false);
    }
    asleep_[i] = (mask[i] & sleep_bit_) ? 1.0 : 0.0;
  }
  comm->forward_comm_fix(this);  // the ghosts' sleep bits, for the pair
  freeze_sleepers();
}

void FixFarFieldSleep::post_force(int /*vflag*/) {
  epb_timer::Scope timed(self_seconds_);
  if (full_pass_) evaluate();
  freeze_sleepers();
}

void FixFarFieldSleep::set_reference(int i, bool full_window) {
  ref_[i][0] = atom->x[i][0];
  ref_[i][1] = atom->x[i][2];
  ref_[i][2] = full_window ? 1.0 : 0.0;
}

// Distance [m] from particle i's centre to the machine: the strip from the
// lining (behind the face, to the box's end) to the face plus the cap.
double FixFarFieldSleep::distance_to_machine(int i) const {
  const double front = tunnel_->face() + (condition_ ? condition_->cap_depth() : 0.0);
  const double dx = clamp_positive(atom->x[i][0] - front);
  const double dz = clamp_positive(std::fabs(atom->x[i][2] - tunnel_->axis_z()) - tunnel_->radius());
  return std::sqrt(dx * dx + dz * dz);
}

bool FixFarFieldSleep::near_machine(int i, double reach) const {
  return tunnel_ && distance_to_machine(i) < reach;
}

bool FixFarFieldSleep::unbalanced(int i) const {
  const double *f = atom->f[i], *t = atom->torque[i];
  const double weight = atom->rmass[i] * g_;
  const double fmax = force_ * weight, tmax = fmax * atom->radius[i];
  return f[0] * f[0] + f[1] * f[1] + f[2] * f[2] > fmax * fmax ||
         t[0] * t[0] + t[1] * t[1] + t[2] * t[2] > tmax * tmax;
}

// On a full pass (all forces complete): wake sleepers the machine nears or
// whose force is unbalanced; at a window boundary put still, balanced,
// distant particles to sleep and start the next window.
void FixFarFieldSleep::evaluate() {
  const bigint step = update->ntimestep;
  const bool boundary = step % window_ == 0 && step != last_window_step_;
  if (boundary) last_window_step_ = step;
  // the machine's advance until the next full pass
  const double reach = tunnel_ ? reach_ + std::fabs(tunnel_->speed()) * every_ * update->dt : 0.0;
  int *mask = atom->mask;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double still_sq = still_ * still_;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (mask[i] & sleep_bit_) {
      if (near_machine(i, reach) || unbalanced(i)) {
        mask[i] &= ~sleep_bit_;
        asleep_[i] = 0.0;
        set_reference(i, false);
        woken_ += 1.0;
      }
      continue;
    }
    if (!boundary) continue;
    const double dx = x[i][0] - ref_[i][0], dz = x[i][2] - ref_[i][1];
    const bool full_window = ref_[i][2] != 0.0;
    if (full_window && dx * dx + dz * dz < still_sq && !near_machine(i, reach) && !unbalanced(i)) {
      mask[i] |= sleep_bit_;
      asleep_[i] = 1.0;
      for (int k = 0; k < 3; k++) v[i][k] = omega[i][k] = 0.0;
      slept_ += 1.0;
    }
    set_reference(i, true);
  }
  comm->forward_comm_fix(this);  // the ghosts' sleep bits, for the pair
}

void FixFarFieldSleep::freeze_sleepers() {
  const int *mask = atom->mask;
  double **v = atom->v, **omega = atom->omega, **f = atom->f, **torque = atom->torque;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && (mask[i] & sleep_bit_))
      for (int k = 0; k < 3; k++) v[i][k] = omega[i][k] = f[i][k] = torque[i][k] = 0.0;
}

double FixFarFieldSleep::compute_vector(int n) {
  const int *mask = atom->mask;
  if (n == 0) {
    double mine = 0.0, all = 0.0;
    for (int i = 0; i < atom->nlocal; i++)
      if (mask[i] & sleep_bit_) mine += 1.0;
    MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return all;
  }
  if (n == 1) {  // -1 when nothing sleeps or there is no machine
    double mine = INFINITY, all = INFINITY;
    if (tunnel_)
      for (int i = 0; i < atom->nlocal; i++)
        if (mask[i] & sleep_bit_) mine = std::fmin(mine, distance_to_machine(i));
    MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_MIN, world);
    return std::isinf(all) ? -1.0 : all;
  }
  if (n == 2 || n == 3) {
    double mine = n == 2 ? woken_ : slept_, all = 0.0;
    MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return all;
  }
  return epb_timer::slowest_rank(self_seconds_, world);
}

void FixFarFieldSleep::grow_arrays(int nmax) {
  memory->grow(ref_, nmax, REF_COLUMNS, "far_field_sleep:ref");
  memory->grow(asleep_, nmax, "far_field_sleep:asleep");
  vector_atom = asleep_;
}

void FixFarFieldSleep::copy_arrays(int i, int j, int /*delflag*/) {
  for (int k = 0; k < REF_COLUMNS; k++) ref_[j][k] = ref_[i][k];
  asleep_[j] = asleep_[i];
}

// A particle created while the fix exists (create_atoms, fix insert): awake,
// its window starting where it is.
void FixFarFieldSleep::set_arrays(int i) {
  atom->mask[i] &= ~sleep_bit_;
  asleep_[i] = 0.0;
  set_reference(i, false);
}

int FixFarFieldSleep::pack_exchange(int i, double *buf) {
  for (int k = 0; k < REF_COLUMNS; k++) buf[k] = ref_[i][k];
  return REF_COLUMNS;
}

int FixFarFieldSleep::unpack_exchange(int nlocal, double *buf) {
  for (int k = 0; k < REF_COLUMNS; k++) ref_[nlocal][k] = buf[k];
  // the flag is the mask's sleep bit, which the atom style unpacked first
  asleep_[nlocal] = (atom->mask[nlocal] & sleep_bit_) ? 1.0 : 0.0;
  return REF_COLUMNS;
}

// The asleep flag is the group's mask bit, which the restart file keeps.
int FixFarFieldSleep::pack_restart(int i, double *buf) {
  buf[0] = REF_COLUMNS + 1;
  for (int k = 0; k < REF_COLUMNS; k++) buf[k + 1] = ref_[i][k];
  return REF_COLUMNS + 1;
}

void FixFarFieldSleep::unpack_restart(int nlocal, int nth) {
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < REF_COLUMNS; k++) ref_[nlocal][k] = extra[nlocal][m++];
  asleep_[nlocal] = (atom->mask[nlocal] & sleep_bit_) ? 1.0 : 0.0;
}

int FixFarFieldSleep::size_restart(int /*nlocal*/) { return REF_COLUMNS + 1; }

int FixFarFieldSleep::maxsize_restart() { return REF_COLUMNS + 1; }

int FixFarFieldSleep::pack_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/) {
  const int *mask = atom->mask;
  for (int k = 0; k < n; k++) buf[k] = (mask[list[k]] & sleep_bit_) ? 1.0 : 0.0;
  return 1;  // values per atom: LIGGGHTS's forward_comm_fix sends this times n
}

void FixFarFieldSleep::unpack_comm(int n, int first, double *buf) {
  int *mask = atom->mask;
  for (int k = 0; k < n; k++) {
    if (buf[k] != 0.0)
      mask[first + k] |= sleep_bit_;
    else
      mask[first + k] &= ~sleep_bit_;
  }
}

double FixFarFieldSleep::memory_usage() { return atom->nmax * (REF_COLUMNS + 1) * sizeof(double); }
