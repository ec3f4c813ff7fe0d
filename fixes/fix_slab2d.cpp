// fix slab2d: a quasi-2D slab that reproduces a 2D disc model's mechanics.
//
// The paper's Table 1 values are PFC2D values: discs of unit thickness, so
// masses, contact stiffnesses (N/m) and stresses are per metre of thickness.
// Spheres on y = 0 carry the same contact law; giving each sphere the mass of
// its disc (rho * pi r^2 * t) makes every force, acceleration and stress of
// the 2D model carry over.  What still differs is the moment of inertia:
// LIGGGHTS integrates spheres with 2/5 m r^2, a disc has 1/2 m r^2.  Scaling
// the in-plane torque by (2/5)/(1/2) = 0.8 gives exactly the disc's angular
// acceleration with either integrator (nve/sphere or nve/disc2d, which both
// divide by 2/5 m r^2).  The torque is scaled once every force contribution
// is in: on a step in pre_final_integrate, after every post_force; for the
// force a run's set-up computes, in pre_initial_integrate of its first step,
// after every fix's setup.  Both points come after all fixes of their phase,
// whatever the order the fixes are defined in, so every half step (the
// first of a run too) turns the discs with the disc inertia and a run split
// into pieces integrates as the straight run does.
//
// Centres within ytol of the plane are moved onto it at the run's init,
// before the set-up computes any force: the disc kernel (pair gran/disc2d)
// ignores y and the stock pair does not, so both see the same slab.

#include "fix_slab2d.h"

#include <cmath>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "epb_args.h"
#include "error.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const double SPHERE_INERTIA = 0.4;  // I / (m r^2) that LIGGGHTS integrates
const double DISC_INERTIA = 0.5;    // I / (m r^2) of a disc
}  // namespace

FixSlab2d::FixSlab2d(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg),
      disc_density_(-1.0),
      thickness_(1.0),
      torque_scale_(1.0),
      ymax_(0.0),
      setup_force_pending_(false) {
  using namespace epb_args;
  int iarg = 3;
  bool disc_inertia = true;
  while (iarg < narg) {
    const char *key = arg[iarg];
    const char *val = value_of(error, this, narg, arg, iarg + 1, key);
    if (strcmp(key, "density") == 0) {
      disc_density_ = number(error, this, key, val, POSITIVE);
    } else if (strcmp(key, "thickness") == 0) {
      thickness_ = number(error, this, key, val, POSITIVE);
    } else if (strcmp(key, "inertia") == 0) {
      static const char *const kinds[] = {"disc", "sphere", nullptr};
      disc_inertia = choice(error, this, key, val, kinds) == 0;
    } else if (strcmp(key, "ytol") == 0) {
      ymax_ = number(error, this, key, val, NONNEGATIVE);
    } else {
      unknown_keyword(error, this, key);
    }
    iarg += 2;
  }
  if (disc_density_ < 0.0) fail(error, this, "missing required keyword 'density'");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    fail(error, this, "needs atom_style sphere (radius, rmass, omega, torque)");
  torque_scale_ = disc_inertia ? SPHERE_INERTIA / DISC_INERTIA : 1.0;

  scalar_flag = 1;  // total disc mass [kg], for checks from the deck
  global_freq = 1;
  extscalar = 1;
}

int FixSlab2d::setmask() { return PRE_INITIAL_INTEGRATE | PRE_FINAL_INTEGRATE; }

void FixSlab2d::init() {
  if (strcmp(update->integrate_style, "verlet") != 0) epb_args::fail(error, this, "needs run_style verlet");
  // A centre off the plane means the deck built a 3D packing: refuse it
  // rather than silently flattening it.
  int bad = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && std::fabs(atom->x[i][1]) > ymax_) bad = 1;
  int any_bad = 0;
  MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, world);
  if (any_bad)
    epb_args::fail(error, this, "a particle centre has |y| > ytol: the slab needs centres on y = 0");
  // Before the set-up's neighbour lists and forces: both contact paths see
  // every centre on the plane.
  lock_out_of_plane();
  // In init, before any fix's setup, so fixes that read masses in setup
  // (fix timestep_guard) see the disc masses.
  assign_disc_mass();
  integrator_completes_ = false;
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "nve/disc2d") == 0 && modify->fix[i]->igroup == igroup)
      integrator_completes_ = true;
}

// The set-up's force is complete only after every fix's setup: it is locked
// and scaled at the first step's pre_initial_integrate.
void FixSlab2d::setup(int /*vflag*/) { setup_force_pending_ = true; }

void FixSlab2d::pre_initial_integrate() {
  if (!setup_force_pending_) return;
  setup_force_pending_ = false;
  complete_force();
}

void FixSlab2d::assign_disc_mass() {
  // Re-derived at every run from the radius, so it is idempotent and holds for
  // particles created between runs and for restarts.
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double r = atom->radius[i];
    atom->rmass[i] = disc_density_ * M_PI * r * r * thickness_;
    if (atom->density_flag) atom->density[i] = atom->rmass[i] / (4.0 / 3.0 * M_PI * r * r * r);
  }
}

void FixSlab2d::lock_out_of_plane() {
  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    x[i][1] = 0.0;
    v[i][1] = f[i][1] = 0.0;
    omega[i][0] = omega[i][2] = 0.0;
    torque[i][0] = torque[i][2] = 0.0;
  }
}

// Runs after every force contribution (pair, walls, other fixes), so the
// lock and the inertia correction see the complete force and torque; where
// fix nve/disc2d integrates this fix's group, it does the same completion
// in its own pass, particle by particle before each kick (doc/fix_nve_disc2d.md).
void FixSlab2d::pre_final_integrate() {
  if (!integrator_completes_) complete_force();
}

void FixSlab2d::complete_force() {
  double **f = atom->f, **torque = atom->torque;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    f[i][1] = 0.0;
    torque[i][0] = torque[i][2] = 0.0;
    torque[i][1] *= torque_scale_;
  }
}

double FixSlab2d::compute_scalar() {
  double mine = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) mine += atom->rmass[i];
  double all = 0.0;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}
