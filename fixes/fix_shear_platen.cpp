// fix shear_platen: the top platen of a simple shear test.
//
// LIGGGHTS's servo wall (mesh/surface/stress/servo) cannot also be moved
// sideways by fix move/mesh on the same mesh, and the paper's container walls
// are frictionless, so a wall could not shear the specimen anyway.  The platen
// here is a layer of the specimen's own particles moved as one rigid body:
// each step the contact force of the specimen on the layer is summed (all
// ranks), the vertical speed is set by a proportional servo on the normal
// stress, vz = gain * (sigma_measured - sigma_target) / sigma_target (clamped to
// +/- vmax; positive: the platen retreats when the specimen pushes harder);
// while the specimen does not touch it the platen approaches at `approach`
// (default gain, what the proportional law gives at zero stress), so a gain
// scaled down for a stiff specimen does not slow the approach), and
// every platen particle gets velocity (vx, 0, vz), no spin and no force, so
// the time integration moves the layer rigidly.  Define it after every fix
// that adds forces (gravity, walls): their forces must be in the sum, and a
// later post_force fix is refused at init.

#include "fix_shear_platen.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "atom.h"
#include "epb_args.h"
#include "error.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixShearPlaten::FixShearPlaten(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg),
      stress_(-1.0),
      area_(-1.0),
      vx_(0.0),
      gain_(-1.0),
      vmax_(-1.0),
      approach_(-1.0),
      vz_(0.0),
      force_z_(0.0),
      force_x_(0.0),
      moved_x_(0.0),
      moved_z_(0.0),
      platen_count_(0.0) {
  using namespace epb_args;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    const char *val = value_of(error, this, narg, arg, iarg + 1, key);
    if (strcmp(key, "stress") == 0)
      stress_ = number(error, this, key, val, POSITIVE);
    else if (strcmp(key, "area") == 0)
      area_ = number(error, this, key, val, POSITIVE);
    else if (strcmp(key, "vx") == 0)
      vx_ = number(error, this, key, val);
    else if (strcmp(key, "gain") == 0)
      gain_ = number(error, this, key, val, POSITIVE);
    else if (strcmp(key, "vmax") == 0)
      vmax_ = number(error, this, key, val, POSITIVE);
    else if (strcmp(key, "approach") == 0)
      approach_ = number(error, this, key, val, POSITIVE);
    else
      unknown_keyword(error, this, key);
  }
  if (stress_ < 0.0) fail(error, this, "missing required keyword 'stress'");
  if (area_ < 0.0) fail(error, this, "missing required keyword 'area'");
  if (gain_ < 0.0) fail(error, this, "missing required keyword 'gain'");
  if (vmax_ < 0.0) vmax_ = 10.0 * gain_;
  if (approach_ < 0.0) approach_ = gain_;
  vector_flag = 1;
  size_vector = 6;  // sigma_n [Pa], tau [Pa], platen dx [m], dz [m], vz [m/s], particles
  global_freq = 1;
  extvector = 0;
}

int FixShearPlaten::setmask() { return POST_FORCE; }

void FixShearPlaten::init() {
  // a later fix adding forces (gravity, walls, any post_force fix) would act
  // on the platen after the sum, and its force would be missing from it
  epb_args::require_last_force_fix(error, modify, this, "the platen");
}

void FixShearPlaten::setup(int vflag) { post_force(vflag); }

void FixShearPlaten::post_force(int /*vflag*/) {
  double **f = atom->f, **v = atom->v, **omega = atom->omega, **torque = atom->torque;
  double mine[3] = {0.0, 0.0, 0.0}, all[3];
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) {
      mine[0] += f[i][0];
      mine[1] += f[i][2];
      mine[2] += 1.0;
    }
  MPI_Allreduce(mine, all, 3, MPI_DOUBLE, MPI_SUM, world);
  force_x_ = all[0];
  force_z_ = all[1];
  // the specimen pushes the (top) platen up: compression is force_z > 0
  const double sigma = force_z_ / area_;
  if (force_z_ <= 0.0)
    vz_ = -std::min(approach_, vmax_);  // no contact yet: close in
  else
    vz_ = std::max(-vmax_, std::min(vmax_, gain_ * (sigma - stress_) / stress_));
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) {
      v[i][0] = vx_;
      v[i][1] = 0.0;
      v[i][2] = vz_;
      f[i][0] = f[i][1] = f[i][2] = 0.0;
      omega[i][0] = omega[i][1] = omega[i][2] = 0.0;
      torque[i][0] = torque[i][1] = torque[i][2] = 0.0;
    }
  if (update->setupflag == 0) {
    moved_x_ += vx_ * update->dt;
    moved_z_ += vz_ * update->dt;
  }
  platen_count_ = all[2];
}

double FixShearPlaten::compute_vector(int n) {
  switch (n) {
    case 0:
      return force_z_ / area_;
    case 1:
      return -force_x_ / area_;  // shear stress the platen applies
    case 2:
      return moved_x_;
    case 3:
      return moved_z_;
    case 4:
      return vz_;
    default:
      return platen_count_;
  }
}
