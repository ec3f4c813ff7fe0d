// pair gran/disc2d: the decks' contact law for spheres whose centres stay on
// y = 0 (fix slab2d), computed in x-z with the torque about y only.
//
// It is LIGGGHTS's `gran model hooke/stiffness tangential history
// absolute_damping on` with every term that is zero on the slab left out.
// The stock model is still built underneath (PairGranProxy): it reads and
// checks the property/global matrices, writes the restart settings, and the
// contact history lives in the same fix contacthistory with the same three
// shear components per contact.  So re-neighbouring, migration, deletion,
// restarts and compute pair/gran/local all go through LIGGGHTS's own
// machinery, and a restart written on either path is read by the other (the
// style registers itself under the stock name "gran" once created).
//
// Only compute_force differs: one loop, the per-type-pair values in flat
// arrays, no per-contact structs.  The arithmetic is the stock model's, term
// for term and in the same order, with the y terms dropped where they are
// exactly zero (y, vy, omega_x, omega_z and the shear's y component are 0 on
// the slab), so both paths give the same forces to the last bit
// (tests/test_contact_path.py).

#include "pair_gran_disc2d.h"

#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "contact_model_constants.h"
#include "domain.h"
#include "epb_disc_law.h"
#include "error.h"
#include "fix.h"
#include "fix_contact_history.h"
#include "fix_far_field_sleep.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;

namespace {

const char *const STYLE = "pair gran/disc2d";

[[noreturn]] void fail(Error *error, const std::string &what) {
  const std::string msg = std::string(STYLE) + ": " + what;
  error->all(FLERR, msg.c_str());
  std::abort();  // not reached: Error::all exits
}

// The stock model this kernel is the slab case of.
char STOCK_MODEL_ARGS[][20] = {"model", "hooke/stiffness", "tangential", "history", "absolute_damping", "on"};

// The contact-flag bits the stock model sets on a touching pair; fix
// contacthistory keeps the history of every flagged pair at re-neighbouring.
const int TOUCH_FLAGS =
    LIGGGHTS::ContactModels::CONTACT_NORMAL_MODEL | LIGGGHTS::ContactModels::CONTACT_TANGENTIAL_MODEL;

}  // namespace

PairGranDisc2d::PairGranDisc2d(LAMMPS *lmp) : PairGranProxy(lmp), announced_(false), sleep_(nullptr) {}

void PairGranDisc2d::settings(int narg, char **arg) {
  if (narg != 0)
    fail(error, std::string("takes no arguments (its law is fixed: hooke/stiffness, tangential history, "
                            "absolute damping), got '") +
                    arg[0] + "'");
  char *args[6];
  for (int k = 0; k < 6; k++) args[k] = STOCK_MODEL_ARGS[k];
  PairGranProxy::settings(6, args);
  // LIGGGHTS's fix contacthistory and fix check/timestep/gran find the
  // granular pair by the exact name "gran"; under it, restart files also
  // record the stock style, which either path reads back.
  delete[] force->pair_style;
  force->pair_style = new char[std::strlen("gran") + 1];
  std::strcpy(force->pair_style, "gran");
}

void PairGranDisc2d::init_granular() {
  PairGranProxy::init_granular();
  require_supported_setup();
  load_type_pair_matrices();
  sleep_ = static_cast<FixFarFieldSleep *>(modify->find_fix_style("far_field_sleep", 0));
  if (comm->me == 0 && !announced_) {
    announced_ = true;  // once: decks run many short runs (settling loops)
    const char *line = "pair gran/disc2d: disc contact kernel on the slab (x-z forces, torque about y)\n";
    if (screen) fputs(line, screen);
    if (logfile) fputs(line, logfile);
  }
}

// What the stock loop handles and this one does not: refuse it by name
// rather than compute something else.
void PairGranDisc2d::require_supported_setup() {
  if (force->newton_pair) fail(error, "needs 'newton off' (contact history)");
  // it drops dely: a y-periodic slab thinner than 2 r + skin would list a
  // disc's own image as a neighbour at distance 0
  if (domain->yperiodic)
    fail(error,
         "needs a non-periodic y boundary (boundary X f Z): it drops the y distance, so a disc would "
         "meet its own periodic image");
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    fail(error, "needs atom_style sphere (radius, omega, torque)");
  if (neighbor->contactDistanceFactor != 1.0)
    fail(error, "needs neigh_modify contact_distance_factor 1 (no forces at a distance)");
  // fix rigid and fix freeze change only the pair's effective mass, which
  // absolute damping does not use: both are fine here.
  if (store_contact_forces_ || store_contact_forces_stress_ || store_multicontact_data_ ||
      fix_sum_normal_force_)
    fail(error, "does not store per-contact forces (use compute pair/gran/local)");
  if (energytrack_enable) fail(error, "does not track contact energies");
  if (dnum() != 3)
    fail(error, "contact history of 3 values expected (a fix adds history), got " + std::to_string(dnum()));
  static const char *const unsupported[] = {"relax/contacts", "insert/stream/predefined", nullptr};
  for (int k = 0; unsupported[k]; k++)
    if (modify->n_fixes_style(unsupported[k]) > 0)
      fail(error, std::string("does not handle fix ") + unsupported[k]);
  // The dropped y terms are zero only on the slab.
  bool slab_on_all = false;
  for (int i = 0; i < modify->nfix; i++)
    if (std::strcmp(modify->fix[i]->style, "slab2d") == 0 && modify->fix[i]->igroup == group->find("all"))
      slab_on_all = true;
  if (!slab_on_all) fail(error, "needs fix slab2d on group all (it computes forces in x-z only)");
}

// Read at each run's init, as the stock model does, so that a deck that
// redefines the friction matrix between runs is followed.
void PairGranDisc2d::load_type_pair_matrices() { law_.load(modify, atom, force, STYLE); }

// The arrays of one force pass.  x, v, f, omega and torque are LIGGGHTS's
// n x 3 arrays, one contiguous block each: particle j's x is x[3 j].
struct PairGranDisc2d::Pass {
  const double *x, *v, *omega;
  double *f, *torque;
  const double *radius;
  const int *type, *mask;
  int nlocal, sleep_bit, addflag;
  bool add_forces, update_history;
  double dt;
};

void PairGranDisc2d::compute_force(int eflag, int vflag, int addflag) {
  if (eflag || vflag)
    ev_setup(eflag, vflag);
  else
    evflag = vflag_fdotr = 0;

  Pass p;
  p.x = atom->nmax ? atom->x[0] : nullptr;
  p.v = atom->nmax ? atom->v[0] : nullptr;
  p.omega = atom->nmax ? atom->omega[0] : nullptr;
  p.f = atom->nmax ? atom->f[0] : nullptr;
  p.torque = atom->nmax ? atom->torque[0] : nullptr;
  p.radius = atom->radius;
  p.type = atom->type;
  p.mask = atom->mask;
  p.nlocal = atom->nlocal;
  p.addflag = addflag;
  p.add_forces = computeflag_ != 0;
  p.update_history = computeflag_ && shearupdate_;
  p.dt = update->dt;
  // A contact between two sleepers (fix far_field_sleep) is skipped except on
  // the fix's full passes and when contacts or the virial are output: neither
  // particle moves, so its history would not change and its force is only
  // read on the full passes.
  p.sleep_bit =
      (sleep_ && sleep_->skips_sleeping_pairs() && !addflag && !eflag && !vflag) ? sleep_->sleep_bit() : 0;
  // the step's pass (forces and history, nothing tallied) without a test
  // for what it does not do; the arithmetic is the same in every pass
  const bool plain = p.add_forces && p.update_history && !evflag && !(addflag && cpl_);
  if (plain && p.sleep_bit)
    pass<true, true>(p);
  else if (plain)
    pass<false, true>(p);
  else
    pass<true, false>(p);
  if (addflag && cpl_) cpl_->pair_finalize();
}

// Particle i's force and torque are summed in registers and stored once: the
// same sums in the same order as summing into f[i] (no pair of i's list
// writes f[i] through j), so the stock model's result to the last bit.
template <bool SLEEP, bool PLAIN>
void PairGranDisc2d::pass(const Pass &p) {
  const double *x = p.x, *v = p.v, *omega = p.omega, *radius = p.radius;
  double *f = p.f, *torque = p.torque;
  const int *type = p.type, *mask = p.mask;
  const int nlocal = p.nlocal;
  const bool add_forces = PLAIN || p.add_forces;
  const bool update_history = PLAIN || p.update_history;
  const double dt = p.dt;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **first_flags = listgranhistory->firstneigh;
  double **first_hist = listgranhistory->firstdouble;
  const int row = law_.row;
  const double *kn_m = law_.kn.data(), *kt_m = law_.kt.data(), *gn_m = law_.gamman.data();
  const double *gt_m = law_.gammat.data(), *mu_m = law_.friction.data();

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = x[3 * i], zi = x[3 * i + 2];
    const double vxi = v[3 * i], vzi = v[3 * i + 2], wi = omega[3 * i + 1];
    const double radi = radius[i];
    const int irow = type[i] * row;
    const int *jlist = firstneigh[i];
    int *flags = first_flags[i];
    double *hist_i = first_hist[i];
    const int jnum = numneigh[i];
    const bool i_asleep = SLEEP && (mask[i] & p.sleep_bit) != 0;
    double fxi = f[3 * i], fzi = f[3 * i + 2], tqi_sum = torque[3 * i + 1];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (SLEEP && i_asleep && (mask[j] & p.sleep_bit)) continue;
      const double delx = xi - x[3 * j];
      const double delz = zi - x[3 * j + 2];
      const double rsq = delx * delx + delz * delz;
      const double radj = radius[j];
      const double radsum = radi + radj;
      if (rsq >= radsum * radsum) continue;  // history kept as the stock loop keeps it

      flags[jj] |= TOUCH_FLAGS;
      const int tp = irow + type[j];
      const double r = std::sqrt(rsq);
      const double rinv = 1.0 / r;
      const double enx = delx * rinv;
      const double enz = delz * rinv;

      // surface model: relative velocity at the contact
      const double vr1 = vxi - v[3 * j];
      const double vr3 = vzi - v[3 * j + 2];
      const double vn = vr1 * enx + vr3 * enz;
      const double vt1 = vr1 - vn * enx;
      const double vt3 = vr3 - vn * enz;
      const double deltan = radsum - r;
      const double cri = radi - 0.5 * deltan;
      const double crj = radj - 0.5 * deltan;
      const double wr2 = (cri * wi + crj * omega[3 * j + 1]) * rinv;
      const double vtr1 = vt1 - delz * wr2;
      const double vtr3 = vt3 + delx * wr2;

      // normal model: spring and dashpot
      const double Fn = -gn_m[tp] * vn + kn_m[tp] * deltan;

      // tangential model: history spring, Coulomb limit, dashpot while sticking
      double *shear = &hist_i[3 * jj];
      double Ft1, Ft3;
      epb_disc_law::tangential(kt_m[tp], gt_m[tp], mu_m[tp], Fn, enx, enz, vtr1, vtr3, dt, update_history,
                               shear[0], shear[2], Ft1, Ft3);
      const double tor2 = enz * Ft1 - enx * Ft3;
      const double fx = Fn * enx + Ft1;
      const double fz = Fn * enz + Ft3;
      const double tqi = -cri * tor2;

      if (add_forces) {
        fxi += fx;
        fzi += fz;
        tqi_sum += tqi;
        if (j < nlocal) {
          f[3 * j] -= fx;
          f[3 * j + 2] -= fz;
          torque[3 * j + 1] += -crj * tor2;
        }
      }
      if (!PLAIN) {
        if (p.addflag && cpl_) cpl_->add_pair(i, j, fx, 0.0, fz, 0.0, tqi, 0.0, shear, nullptr);
        if (evflag) ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, fx, 0.0, fz, delx, 0.0, delz);
      }
    }
    f[3 * i] = fxi;
    f[3 * i + 2] = fzi;
    torque[3 * i + 1] = tqi_sum;
  }
}
