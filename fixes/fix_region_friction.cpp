// fix region_friction: soil conditioning as a zone of lower friction.
//
// The paper models conditioning by giving the soil in a zone - the soil
// chamber and a cap-shaped area in front of the cutterhead, both moving with
// the machine - a lower interparticle friction.  LIGGGHTS looks friction up
// per pair of atom types, so a particle in the zone is switched from the soil
// type to the conditioned type (friction matrix in decks/common/friction.in).
//
// Modes: zone (default, the paper's reading: friction is a property of the
// zone, so a particle that leaves it gets the soil friction back) and sticky
// (once conditioned, a particle stays conditioned, as foam that stays in the
// soil would).
//
// Types change every `every` steps in post_integrate, on the owned particles,
// and a forward communication of this fix then carries them to the ghost
// copies before any force is computed, so every rank sees the same type for
// a particle and 1 and N ranks agree.  No neighbour build is needed for it
// (it was forced at every check; the zone's edge passes a disc every few
// thousand steps).

#include "fix_region_friction.h"

#include <cmath>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "epb_args.h"
#include "epb_timer.h"
#include "error.h"
#include "fix_tunnel_advance.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixRegionFriction::FixRegionFriction(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg),
      tunnel_id_(nullptr),
      tunnel_(nullptr),
      soil_type_(1),
      cond_type_(2),
      sticky_(false),
      ellipse_(false),
      cap_depth_(-1.0),
      every_(100),
      conditioned_(0),
      reverted_(0) {
  using namespace epb_args;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    const char *val = value_of(error, this, narg, arg, iarg + 1, key);
    if (strcmp(key, "tunnel") == 0) {
      tunnel_id_ = strdup(val);
    } else if (strcmp(key, "soil_type") == 0) {
      soil_type_ = integer(error, this, key, val, 1);
    } else if (strcmp(key, "cond_type") == 0) {
      cond_type_ = integer(error, this, key, val, 1);
    } else if (strcmp(key, "mode") == 0) {
      static const char *const modes[] = {"zone", "sticky", nullptr};
      sticky_ = choice(error, this, key, val, modes) == 1;
    } else if (strcmp(key, "cap") == 0) {
      static const char *const shapes[] = {"circle", "ellipse", nullptr};
      ellipse_ = choice(error, this, key, val, shapes) == 1;
    } else if (strcmp(key, "cap_depth") == 0) {
      cap_depth_ = number(error, this, key, val, NONNEGATIVE);
    } else if (strcmp(key, "every") == 0) {
      every_ = integer(error, this, key, val, 1);
    } else {
      unknown_keyword(error, this, key);
    }
  }
  if (!tunnel_id_) fail(error, this, "missing required keyword 'tunnel'");
  tunnel_ =
      static_cast<FixTunnelAdvance *>(other_fix(error, modify, this, "tunnel", tunnel_id_, "tunnel_advance"));
  if (soil_type_ > atom->ntypes)
    fail(error, this,
         "'soil_type' " + std::to_string(soil_type_) + " > atom types " + std::to_string(atom->ntypes));
  if (cond_type_ > atom->ntypes)
    fail(error, this,
         "'cond_type' " + std::to_string(cond_type_) + " > atom types " + std::to_string(atom->ntypes));
  if (soil_type_ == cond_type_)
    fail(error, this, "'soil_type' and 'cond_type' are both " + std::to_string(soil_type_));
  if (cap_depth_ < 0.0) cap_depth_ = tunnel_->radius();  // default: a half disc ahead of the face

  comm_forward = 1;  // the type
  scalar_flag = 1;   // particles of the conditioned type now
  vector_flag = 1;
  size_vector = 4;  // conditioned now, switched to conditioned, switched back, own time [s]
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
}

FixRegionFriction::~FixRegionFriction() { free(tunnel_id_); }

// PRE_EXCHANGE for setup_pre_exchange alone: the zone's types before the
// set-up's exchange and neighbour build
int FixRegionFriction::setmask() { return PRE_EXCHANGE | POST_INTEGRATE; }

void FixRegionFriction::init() { epb_args::require_unchanged(error, modify, this, tunnel_id_, tunnel_); }

bool FixRegionFriction::in_zone(double x, double z) const {
  if (tunnel_->in_chamber(x, z)) return true;
  const double xf = tunnel_->face(), R = tunnel_->radius(), h = cap_depth_;
  const double dx = x - xf, dz = z - tunnel_->axis_z();
  if (dx < 0.0 || h <= 0.0 || std::fabs(dz) > R) return false;
  if (ellipse_) return (dx * dx) / (h * h) + (dz * dz) / (R * R) <= 1.0;
  // circular segment of chord 2R (the face) and height h
  const double rho = (R * R + h * h) / (2.0 * h);
  const double xc = xf + h - rho;
  return (x - xc) * (x - xc) + dz * dz <= rho * rho;
}

void FixRegionFriction::apply() {
  double **x = atom->x;
  int *type = atom->type;
  bigint on = 0, off = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    if (type[i] == soil_type_ && in_zone(x[i][0], x[i][2])) {
      type[i] = cond_type_;
      on++;
    } else if (!sticky_ && type[i] == cond_type_ && !in_zone(x[i][0], x[i][2])) {
      type[i] = soil_type_;
      off++;
    }
  }
  bigint local[2] = {on, off}, all[2] = {0, 0};
  MPI_Allreduce(local, all, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  conditioned_ += all[0];
  reverted_ += all[1];
}

void FixRegionFriction::setup_pre_exchange() { apply(); }

void FixRegionFriction::setup(int /*vflag*/) { next_check_ = (update->ntimestep / every_ + 1) * every_; }

void FixRegionFriction::post_integrate() {
  epb_timer::Scope timing(self_seconds_);
  if (next_check_ != update->ntimestep) return;
  next_check_ = update->ntimestep + every_;
  apply();
  comm->forward_comm_fix(this);
}

int FixRegionFriction::pack_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/) {
  for (int k = 0; k < n; k++) buf[k] = atom->type[list[k]];
  return 1;  // values per particle (LIGGGHTS's Comm multiplies by the count)
}

void FixRegionFriction::unpack_comm(int n, int first, double *buf) {
  for (int k = 0; k < n; k++) atom->type[first + k] = static_cast<int>(buf[k]);
}

double FixRegionFriction::compute_scalar() {
  bigint mine = 0, all = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->type[i] == cond_type_) mine++;
  MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return static_cast<double>(all);
}

double FixRegionFriction::compute_vector(int n) {
  if (n == 0) return compute_scalar();
  if (n == 3) return epb_timer::slowest_rank(self_seconds_, world);
  return static_cast<double>(n == 1 ? conditioned_ : reverted_);
}
