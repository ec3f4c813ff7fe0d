// fix timestep_guard: the linear spring-mass step limit, checked at every run.
//
// For a linear spring k between two masses m the period is 2 pi sqrt(m_eff/k);
// velocity Verlet is stable below dt = 2 sqrt(m_eff/k), and a DEM contact needs
// tens of steps per contact to resolve it, so decks use dt = f sqrt(m_min/k)
// with f about 0.1-0.2.  This fix stops any run whose dt exceeds the accepted
// fraction, before a single step is taken: a blow-up found after a day of
// compute wastes the day.

#include "fix_timestep_guard.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "atom.h"
#include "epb_args.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixTimestepGuard::FixTimestepGuard(LAMMPS *lmp, int narg, char **arg)
    : Fix(lmp, narg, arg), kmax_(-1.0), fraction_(0.2) {
  using namespace epb_args;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    const char *val = value_of(error, this, narg, arg, iarg + 1, key);
    if (strcmp(key, "kmax") == 0)
      kmax_ = number(error, this, key, val, POSITIVE);
    else if (strcmp(key, "fmax") == 0)
      fraction_ = number(error, this, key, val, POSITIVE);
    else
      unknown_keyword(error, this, key);
  }
  if (kmax_ < 0.0) fail(error, this, "missing required keyword 'kmax'");
  if (fraction_ >= 2.0)
    fail(error, this,
         "'fmax' must be < 2 (velocity Verlet's stability limit), got " + num(fraction_));
  if (!atom->rmass_flag) fail(error, this, "needs per-particle masses (atom_style sphere)");
  scalar_flag = 1;  // dt / sqrt(m_min / kmax) of the current run
  global_freq = 1;
  extscalar = 0;
}

int FixTimestepGuard::setmask() { return 0; }

double FixTimestepGuard::lightest_mass() const {
  double mine = INFINITY;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && atom->rmass[i] < mine) mine = atom->rmass[i];
  double all = INFINITY;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  return all;
}

double FixTimestepGuard::compute_scalar() {
  const double m = lightest_mass();
  return std::isfinite(m) ? update->dt / std::sqrt(m / kmax_) : 0.0;
}

void FixTimestepGuard::setup(int /*vflag*/) {
  const double m = lightest_mass();
  if (!std::isfinite(m)) return;  // no particles: nothing can go unstable
  const double dt_limit = fraction_ * std::sqrt(m / kmax_);
  if (update->dt > dt_limit) {
    char msg[256];
    snprintf(msg, sizeof msg, "timestep %g s exceeds fmax %g * sqrt(m_min %g kg / kmax %g N/m) = %g s",
             update->dt, fraction_, m, kmax_, dt_limit);
    epb_args::fail(error, this, msg);
  }
}
