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

#include "fix_nve_disc2d.h"

#include <cstring>
#include <string>

#include "atom.h"
#include "epb_args.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const double SPHERE_INERTIA = 0.4;  // I / (m r^2) of nve/sphere, which fix slab2d corrects for
}

FixNveDisc2d::FixNveDisc2d(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), dtv_(0.0), dtf_(0.0) {
  if (narg > 3) epb_args::unknown_keyword(error, this, arg[3]);
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    epb_args::fail(error, this, "needs atom_style sphere (radius, rmass, omega, torque)");
  time_integrate = 1;
}

int FixNveDisc2d::setmask() { return INITIAL_INTEGRATE | FINAL_INTEGRATE; }

void FixNveDisc2d::init() {
  // the left-out updates are zero only where fix slab2d holds the particles
  bool covered = false;
  for (int i = 0; i < modify->nfix; i++)
    if (std::strcmp(modify->fix[i]->style, "slab2d") == 0 &&
        (modify->fix[i]->igroup == group->find("all") || modify->fix[i]->igroup == igroup))
      covered = true;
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
}

namespace {

// Half a step of velocity and spin for particle i (nve/sphere's kick).
inline void kick(double dtf, double dtfrotate, int i, double **v, double **f, double **omega, double **torque,
                 const double *radius, const double *rmass) {
  const double dtfm = dtf / (rmass[i] * 1.0);
  v[i][0] += dtfm * f[i][0];
  v[i][2] += dtfm * f[i][2];
  const double dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i]);
  omega[i][1] += dtirotate * torque[i][1];
}

}  // namespace

void FixNveDisc2d::initial_integrate(int /*vflag*/) {
  double **x = atom->x, **v = atom->v;
  const int *mask = atom->mask;
  const int nlocal = igroup == atom->firstgroup ? atom->nfirst : atom->nlocal;
  const double dtfrotate = dtf_ / SPHERE_INERTIA;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    kick(dtf_, dtfrotate, i, v, atom->f, atom->omega, atom->torque, atom->radius, atom->rmass);
    x[i][0] += dtv_ * v[i][0];
    x[i][2] += dtv_ * v[i][2];
  }
}

void FixNveDisc2d::final_integrate() {
  const int *mask = atom->mask;
  const int nlocal = igroup == atom->firstgroup ? atom->nfirst : atom->nlocal;
  const double dtfrotate = dtf_ / SPHERE_INERTIA;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit)
      kick(dtf_, dtfrotate, i, atom->v, atom->f, atom->omega, atom->torque, atom->radius, atom->rmass);
}
