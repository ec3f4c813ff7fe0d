// fix local_damping: Cundall's local non-viscous damping, as in PFC2D.
//
// Each component of the unbalanced force and torque of a particle is reduced
// by alpha times its magnitude against the particle's velocity component:
//     F_k <- F_k - alpha |F_k| sign(v_k),   M_k <- M_k - alpha |M_k| sign(omega_k)
// It removes a fixed fraction of the work of the unbalanced force, whatever
// the particle's mass or stiffness, and nothing at equilibrium (F = 0) or at
// rest (v = 0), so a packing settles fast without viscous drag on its
// steady motion.  The force damped is the whole unbalanced force: pair,
// walls, gravity and every fix, which is why it acts in PRE_FINAL_INTEGRATE
// (after all POST_FORCE contributions).  Velocity Verlet's v there is the
// half-step velocity, the one PFC's central-difference scheme uses.

#include "fix_local_damping.h"

#include <cmath>
#include <string>

#include "atom.h"
#include "comm.h"
#include "epb_args.h"
#include "error.h"
#include "modify.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
// sign(0) = 0: a component at rest is not damped
inline double sign(double v) { return (v > 0.0) - (v < 0.0); }
}  // namespace

FixLocalDamping::FixLocalDamping(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), alpha_(0.0), warned_(false) {
  using namespace epb_args;
  const char *text = value_of(error, this, narg, arg, 3, "alpha");
  alpha_ = number(error, this, "alpha", text, NONNEGATIVE);
  // alpha 1 would cancel the whole force against the motion: no dynamics left
  if (!(alpha_ < 1.0)) fail(error, this, std::string("'alpha' must be < 1, got '") + text + "'");
  if (narg > 4) unknown_keyword(error, this, arg[4]);
  if (!atom->omega_flag || !atom->torque_flag)
    fail(error, this, "needs atom_style sphere (omega, torque)");
}

int FixLocalDamping::setmask() { return PRE_FINAL_INTEGRATE; }

void FixLocalDamping::init() {
  // At the start of a run (setup) the force of the first half step is summed
  // in the order the fixes are defined; a force fix defined after this one
  // adds its force undamped for that half step only.
  if (warned_ || comm->me != 0) return;
  bool after = false;
  for (int i = 0; i < modify->nfix; i++) {
    if (modify->fix[i] == this)
      after = true;
    else if (after && (modify->fmask[i] & POST_FORCE)) {
      const std::string msg = epb_args::fix_name(this) + ": fix " + modify->fix[i]->id + " (" +
                              modify->fix[i]->style +
                              ") is defined after it: its force in the first half step of a run is not damped";
      error->warning(FLERR, msg.c_str());
      warned_ = true;
      return;
    }
  }
}

void FixLocalDamping::setup(int /*vflag*/) { damp(); }

void FixLocalDamping::pre_final_integrate() { damp(); }

void FixLocalDamping::damp() {
  double **f = atom->f, **v = atom->v, **torque = atom->torque, **omega = atom->omega;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; k++) {
      f[i][k] -= alpha_ * std::fabs(f[i][k]) * sign(v[i][k]);
      torque[i][k] -= alpha_ * std::fabs(torque[i][k]) * sign(omega[i][k]);
    }
  }
}
