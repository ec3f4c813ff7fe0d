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
#include "error.h"
#include "fix.h"
#include "fix_contact_history.h"
#include "fix_far_field_sleep.h"
#include "fix_property_global.h"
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

PairGranDisc2d::PairGranDisc2d(LAMMPS *lmp)
    : PairGranProxy(lmp), ntypes_row_(0), announced_(false), sleep_(nullptr) {}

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

std::vector<double> PairGranDisc2d::type_pair_matrix(const char *name) const {
  const int nt = atom->ntypes;
  auto *property = static_cast<FixPropertyGlobal *>(
      modify->find_fix_property(name, "property/global", "peratomtypepair", nt, nt, STYLE));
  std::vector<double> m(static_cast<size_t>(ntypes_row_) * ntypes_row_, 0.0);
  for (int i = 1; i <= nt; i++)
    for (int j = 1; j <= nt; j++) m[i * ntypes_row_ + j] = property->compute_array(i - 1, j - 1);
  return m;
}

// Read at each run's init, as the stock model does, so that a deck that
// redefines the friction matrix between runs is followed.
void PairGranDisc2d::load_type_pair_matrices() {
  ntypes_row_ = atom->ntypes + 1;
  kn_ = type_pair_matrix("kn");
  kt_ = type_pair_matrix("kt");
  gamman_ = type_pair_matrix("gamman_abs");
  gammat_ = type_pair_matrix("gammat_abs");
  friction_ = type_pair_matrix("coefficientFriction");
  for (double &k : kn_) k /= force->nktv2p;
  for (double &k : kt_) k /= force->nktv2p;
}

void PairGranDisc2d::compute_force(int eflag, int vflag, int addflag) {
  if (eflag || vflag)
    ev_setup(eflag, vflag);
  else
    evflag = vflag_fdotr = 0;

  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **first_flags = listgranhistory->firstneigh;
  double **first_hist = listgranhistory->firstdouble;

  const bool add_forces = computeflag_ != 0;
  const bool update_history = computeflag_ && shearupdate_;
  const double dt = update->dt;
  const int row = ntypes_row_;
  const double *kn_m = kn_.data(), *kt_m = kt_.data(), *gn_m = gamman_.data();
  const double *gt_m = gammat_.data(), *mu_m = friction_.data();
  // A contact between two sleepers (fix far_field_sleep) is skipped except on
  // the fix's full passes and when contacts or the virial are output: neither
  // particle moves, so its history would not change and its force is only
  // read on the full passes.
  const int *mask = atom->mask;
  const int sleep_bit =
      (sleep_ && sleep_->skips_sleeping_pairs() && !addflag && !eflag && !vflag) ? sleep_->sleep_bit() : 0;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = x[i][0], zi = x[i][2];
    const double radi = radius[i];
    const int irow = type[i] * row;
    const int *jlist = firstneigh[i];
    int *flags = first_flags[i];
    double *hist_i = first_hist[i];
    const int jnum = numneigh[i];
    const bool i_asleep = (mask[i] & sleep_bit) != 0;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (i_asleep && (mask[j] & sleep_bit)) continue;
      const double delx = xi - x[j][0];
      const double delz = zi - x[j][2];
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
      const double vr1 = v[i][0] - v[j][0];
      const double vr3 = v[i][2] - v[j][2];
      const double vn = vr1 * enx + vr3 * enz;
      const double vt1 = vr1 - vn * enx;
      const double vt3 = vr3 - vn * enz;
      const double deltan = radsum - r;
      const double cri = radi - 0.5 * deltan;
      const double crj = radj - 0.5 * deltan;
      const double wr2 = (cri * omega[i][1] + crj * omega[j][1]) * rinv;
      const double vtr1 = vt1 - delz * wr2;
      const double vtr3 = vt3 + delx * wr2;

      // normal model: spring and dashpot
      const double Fn = -gn_m[tp] * vn + kn_m[tp] * deltan;

      // tangential model: history spring, Coulomb limit, dashpot while sticking
      double *shear = &hist_i[3 * jj];
      if (update_history) {
        shear[0] += vtr1 * dt;
        shear[2] += vtr3 * dt;
        const double rsht = shear[0] * enx + shear[2] * enz;
        shear[0] -= rsht * enx;
        shear[2] -= rsht * enz;
      }
      const double shrmag = std::sqrt(shear[0] * shear[0] + shear[2] * shear[2]);
      const double kt = kt_m[tp];
      double Ft1 = -(kt * shear[0]);
      double Ft3 = -(kt * shear[2]);
      const double Ft_shear = kt * shrmag;
      const double Ft_friction = mu_m[tp] * std::fabs(Fn);
      if (Ft_shear > Ft_friction) {
        if (shrmag != 0.0) {
          const double ratio = Ft_friction / Ft_shear;
          Ft1 *= ratio;
          Ft3 *= ratio;
          if (update_history) {
            shear[0] = -Ft1 / kt;
            shear[2] = -Ft3 / kt;
          }
        } else {
          Ft1 = Ft3 = 0.0;
        }
      } else {
        Ft1 -= gt_m[tp] * vtr1;
        Ft3 -= gt_m[tp] * vtr3;
      }
      const double tor2 = enz * Ft1 - enx * Ft3;
      const double fx = Fn * enx + Ft1;
      const double fz = Fn * enz + Ft3;
      const double tqi = -cri * tor2;

      if (add_forces) {
        f[i][0] += fx;
        f[i][2] += fz;
        torque[i][1] += tqi;
        if (j < nlocal) {
          f[j][0] -= fx;
          f[j][2] -= fz;
          torque[j][1] += -crj * tor2;
        }
      }
      if (addflag && cpl_) cpl_->add_pair(i, j, fx, 0.0, fz, 0.0, tqi, 0.0, shear, nullptr);
      if (evflag) ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, fx, 0.0, fz, delx, 0.0, delz);
    }
  }
  if (addflag && cpl_) cpl_->pair_finalize();
}
