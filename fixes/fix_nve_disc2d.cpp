// fix nve/disc2d: the velocity-Verlet update of nve/sphere restricted to the
// slab's degrees of freedom (x, z and the spin about y).  fix slab2d keeps
// y, vy, omega_x and omega_z at zero and the out-of-plane force and torque
// at zero, so nve/sphere's other six updates add zero: this fix leaves them
// out and keeps every remaining expression, in nve/sphere's order, so both
// integrators give the same trajectory to the last bit (tests/test_contact_path.py).
// The torque about y reaching it has been scaled by fix slab2d to the disc's
// inertia, on every half step (the first of a run too: fix slab2d scales the
// set-up's torque before the first initial_integrate), as it is for
// nve/sphere, which divides by 0.4 m r^2 as this fix does.
//
// Two things make it cheaper than nve/sphere beyond the left-out updates,
// with the same numbers: each particle's kick factors (the two divisions of
// nve/sphere's kick) are computed once per neighbour build, when the
// particles may have been reordered, not at every half step; and where fix
// slab2d is on this fix's group, its per-step force completion (the lock
// and the disc inertia) is done in this fix's final pass, particle by
// particle, just before the kick that reads it (fix slab2d leaves it).

#include "fix_nve_disc2d.h"

#include <cstring>
#include <string>

#include "atom.h"
#include "epb_args.h"
#include "fix_slab2d.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const double SPHERE_INERTIA = 0.4;  // I / (m r^2) of nve/sphere, which fix slab2d corrects for
}

FixNveDisc2d::FixNveDisc2d(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), dtv_(0.0), dtf_(0.0), slab_(nullptr) {
  if (narg > 3) epb_args::unknown_keyword(error, this, arg[3]);
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    epb_args::fail(error, this, "needs atom_style sphere (radius, rmass, omega, torque)");
  time_integrate = 1;
}

int FixNveDisc2d::setmask() { return INITIAL_INTEGRATE | FINAL_INTEGRATE | PRE_NEIGHBOR; }

void FixNveDisc2d::init() {
  // the left-out updates are zero only where fix slab2d holds the particles
  bool covered = false;
  slab_ = nullptr;
  for (int i = 0; i < modify->nfix; i++) {
    if (std::strcmp(modify->fix[i]->style, "slab2d") != 0) continue;
    if (modify->fix[i]->igroup == group->find("all") || modify->fix[i]->igroup == igroup) covered = true;
    if (modify->fix[i]->igroup == igroup) slab_ = static_cast<FixSlab2d *>(modify->fix[i]);
  }
  if (!covered) epb_args::fail(error, this, "needs fix slab2d on the same group (or all)");
  // a rank's own particles: only the rank holding one knows (error->one)
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && !(atom->radius[i] > 0.0))
      epb_args::fail_one(error, this,
                         "particle " + std::to_string(static_cast<long long>(atom->tag[i])) + " has radius " +
                             epb_args::num(atom->radius[i]) + ": a disc needs radius > 0");
  reset_dt();
}

void FixNveDisc2d::reset_dt() {
  dtv_ = update->dt;
  dtf_ = 0.5 * update->dt * force->ftm2v;
  kick_factors();
}

void FixNveDisc2d::setup_pre_neighbor() { kick_factors(); }

void FixNveDisc2d::pre_neighbor() { kick_factors(); }

// nve/sphere's dtfm = dtf / m and dtirotate = dtfrotate / (r^2 m), per
// particle, for the particles as they are now ordered.
void FixNveDisc2d::kick_factors() {
  const int n = atom->nlocal;
  const double dtfrotate = dtf_ / SPHERE_INERTIA;
  dtfm_.resize(n);
  dtirotate_.resize(n);
  for (int i = 0; i < n; i++) {
    dtfm_[i] = dtf_ / (atom->rmass[i] * 1.0);
    dtirotate_[i] = dtfrotate / (atom->radius[i] * atom->radius[i] * atom->rmass[i]);
  }
}

// LIGGGHTS's per-atom n x 3 arrays are one block each (x[0] is its start):
// indexed flat, a particle's values are read without the row pointers.
void FixNveDisc2d::initial_integrate(int /*vflag*/) {
  if (atom->nlocal == 0) return;
  double *x = atom->x[0], *v = atom->v[0], *omega = atom->omega[0];
  const double *f = atom->f[0], *torque = atom->torque[0];
  const int *mask = atom->mask;
  const int nlocal = igroup == atom->firstgroup ? atom->nfirst : atom->nlocal;
  if (static_cast<int>(dtfm_.size()) != atom->nlocal) kick_factors();
  const double *dtfm = dtfm_.data(), *dtirotate = dtirotate_.data();
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    v[3 * i] += dtfm[i] * f[3 * i];
    v[3 * i + 2] += dtfm[i] * f[3 * i + 2];
    omega[3 * i + 1] += dtirotate[i] * torque[3 * i + 1];
    x[3 * i] += dtv_ * v[3 * i];
    x[3 * i + 2] += dtv_ * v[3 * i + 2];
  }
}

void FixNveDisc2d::final_integrate() {
  if (atom->nlocal == 0) return;
  double *v = atom->v[0], *f = atom->f[0], *omega = atom->omega[0], *torque = atom->torque[0];
  const int *mask = atom->mask;
  const int nlocal = igroup == atom->firstgroup ? atom->nfirst : atom->nlocal;
  if (static_cast<int>(dtfm_.size()) != atom->nlocal) kick_factors();
  const double *dtfm = dtfm_.data(), *dtirotate = dtirotate_.data();
  const double scale = slab_ ? slab_->torque_scale() : 1.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (slab_) {  // fix slab2d's completion of the step's force (FixSlab2d::complete_force)
      f[3 * i + 1] = 0.0;
      torque[3 * i] = torque[3 * i + 2] = 0.0;
      torque[3 * i + 1] *= scale;
    }
    v[3 * i] += dtfm[i] * f[3 * i];
    v[3 * i + 2] += dtfm[i] * f[3 * i + 2];
    omega[3 * i + 1] += dtirotate[i] * torque[3 * i + 1];
  }
}
