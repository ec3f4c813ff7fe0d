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
#ifdef __SSE2__
#include <emmintrin.h>
#endif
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
  // LIGGGHTS counts the builds from 0 again at each run's set-up: a stream kept from an
  // earlier run could match the new count
  stream_built_ = -1;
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
void PairGranDisc2d::load_type_pair_matrices() {
  law_.load(modify, atom, force, STYLE);
  uniform_ = law_.uniform_springs_and_damping();  // once per run, not per step
}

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
  if (plain && p.sleep_bit) pass<true, true>(p);
#ifdef __SSE2__
  else if (plain && uniform_)
    paired_pass(p);
#endif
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

#ifdef __SSE2__
namespace {

// Two contacts in the two lanes of an SSE2 register, every operation the
// scalar one lane by lane (IEEE: each lane rounds as the scalar operation
// does; SSE2 has no fused multiply-add), so the result is the scalar loop's
// to the last bit.  A contact's arithmetic is one long chain of dependent
// operations; two chains side by side fill the time each one waits.
inline __m128d gather(const double *a, int stride, int ja, int jb, int k) {
  return _mm_set_pd(a[stride * jb + k], a[stride * ja + k]);
}
inline double lane(__m128d v, int l) { return l ? _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)) : _mm_cvtsd_f64(v); }
const __m128d SIGN = _mm_set1_pd(-0.0);
inline __m128d neg(__m128d a) { return _mm_xor_pd(a, SIGN); }

}  // namespace

// The step's plain pass (forces and history, nothing tallied, no sleepers)
// with kn, kt and both dampings the same for every type pair: the whole
// list as one stream of neighbour entries, two at a time (a row has two or
// three neighbours: rows alone would leave lanes empty).  Each lane's
// results are added to i, to j and to the history in the scalar loop's order.
void PairGranDisc2d::paired_pass(const Pass &p) {
  const double *x = p.x, *v = p.v, *omega = p.omega, *radius = p.radius;
  double *f = p.f, *torque = p.torque;
  const int *type = p.type;
  const int nlocal = p.nlocal;
  if (stream_built_ != neighbor->ncalls || stream_step_ != neighbor->lastcall || stream_list_ != list->ilist)
    build_stream();
  const int n = static_cast<int>(stream_.size());
  const Entry *s = stream_.data();
  const int row = law_.row;
  const double *mu_m = law_.friction.data();
  const double kn = law_.kn[row + 1], kt = law_.kt[row + 1];
  const __m128d KN = _mm_set1_pd(kn), KT = _mm_set1_pd(kt), NEG_GN = _mm_set1_pd(-law_.gamman[row + 1]);
  const __m128d GT = _mm_set1_pd(law_.gammat[row + 1]), DT = _mm_set1_pd(p.dt), HALF = _mm_set1_pd(0.5);
  const __m128d KT2 = _mm_set1_pd(kt * kt), MARGIN = _mm_set1_pd(1.0 - 1e-10), ZERO = _mm_setzero_pd();

  for (int e = 0; e < n; e += 2) {
    // an odd stream's last entry fills both lanes; the second is dropped
    const int eb = e + 1 < n ? e + 1 : e;
    const int ia = s[e].i, ib = s[eb].i, ja = s[e].j, jb = s[eb].j;
    const __m128d radi = gather(radius, 1, ia, ib, 0), radj = gather(radius, 1, ja, jb, 0);
    const __m128d delx = _mm_sub_pd(gather(x, 3, ia, ib, 0), gather(x, 3, ja, jb, 0));
    const __m128d delz = _mm_sub_pd(gather(x, 3, ia, ib, 2), gather(x, 3, ja, jb, 2));
    const __m128d rsq = _mm_add_pd(_mm_mul_pd(delx, delx), _mm_mul_pd(delz, delz));
    const __m128d radsum = _mm_add_pd(radi, radj);
    // !(rsq >= radsum^2), the scalar loop's test to the letter (a NaN touches)
    int touch = _mm_movemask_pd(_mm_cmpnge_pd(rsq, _mm_mul_pd(radsum, radsum)));
    if (eb == e) touch &= 1;
    if (!touch) continue;  // history kept as the stock loop keeps it

    const __m128d r = _mm_sqrt_pd(rsq);
    const __m128d rinv = _mm_div_pd(_mm_set1_pd(1.0), r);
    const __m128d enx = _mm_mul_pd(delx, rinv), enz = _mm_mul_pd(delz, rinv);
    // surface model: relative velocity at the contact
    const __m128d vr1 = _mm_sub_pd(gather(v, 3, ia, ib, 0), gather(v, 3, ja, jb, 0));
    const __m128d vr3 = _mm_sub_pd(gather(v, 3, ia, ib, 2), gather(v, 3, ja, jb, 2));
    const __m128d vn = _mm_add_pd(_mm_mul_pd(vr1, enx), _mm_mul_pd(vr3, enz));
    const __m128d vt1 = _mm_sub_pd(vr1, _mm_mul_pd(vn, enx)), vt3 = _mm_sub_pd(vr3, _mm_mul_pd(vn, enz));
    const __m128d deltan = _mm_sub_pd(radsum, r);
    const __m128d cri = _mm_sub_pd(radi, _mm_mul_pd(HALF, deltan));
    const __m128d crj = _mm_sub_pd(radj, _mm_mul_pd(HALF, deltan));
    const __m128d wr2 = _mm_mul_pd(_mm_add_pd(_mm_mul_pd(cri, gather(omega, 3, ia, ib, 1)),
                                              _mm_mul_pd(crj, gather(omega, 3, ja, jb, 1))),
                                   rinv);
    const __m128d vtr1 = _mm_sub_pd(vt1, _mm_mul_pd(delz, wr2));
    const __m128d vtr3 = _mm_add_pd(vt3, _mm_mul_pd(delx, wr2));
    // normal model: spring and dashpot
    const __m128d Fn = _mm_add_pd(_mm_mul_pd(NEG_GN, vn), _mm_mul_pd(KN, deltan));
    // tangential model (epb_disc_law::tangential, lane by lane)
    double *sa = s[e].shear, *sb = s[eb].shear;
    __m128d s1 = _mm_add_pd(_mm_set_pd(sb[0], sa[0]), _mm_mul_pd(vtr1, DT));
    __m128d s3 = _mm_add_pd(_mm_set_pd(sb[2], sa[2]), _mm_mul_pd(vtr3, DT));
    const __m128d rsht = _mm_add_pd(_mm_mul_pd(s1, enx), _mm_mul_pd(s3, enz));
    s1 = _mm_sub_pd(s1, _mm_mul_pd(rsht, enx));
    s3 = _mm_sub_pd(s3, _mm_mul_pd(rsht, enz));
    __m128d Ft1 = neg(_mm_mul_pd(KT, s1)), Ft3 = neg(_mm_mul_pd(KT, s3));
    const __m128d mu = _mm_set_pd(mu_m[type[ib] * row + type[jb]], mu_m[type[ia] * row + type[ja]]);
    const __m128d Ft_friction = _mm_mul_pd(mu, _mm_andnot_pd(SIGN, Fn));
    const __m128d shear_sq = _mm_add_pd(_mm_mul_pd(s1, s1), _mm_mul_pd(s3, s3));
    const __m128d sure =
        _mm_cmplt_pd(_mm_mul_pd(KT2, shear_sq), _mm_mul_pd(_mm_mul_pd(Ft_friction, Ft_friction), MARGIN));
    __m128d slides = ZERO;
    if (_mm_movemask_pd(sure) != 3) {
      const __m128d shrmag = _mm_sqrt_pd(shear_sq);
      slides = _mm_andnot_pd(sure, _mm_cmpgt_pd(_mm_mul_pd(KT, shrmag), Ft_friction));
    }
    if (_mm_movemask_pd(slides)) {
      // the Coulomb limit: the spring force scaled to it, the shear with
      // it; a zero shear that slides gives no force
      const __m128d shrmag = _mm_sqrt_pd(shear_sq);
      const __m128d nonzero = _mm_cmpneq_pd(shrmag, ZERO);
      const __m128d ratio = _mm_div_pd(Ft_friction, _mm_mul_pd(KT, shrmag));
      const __m128d Fs1 = _mm_and_pd(nonzero, _mm_mul_pd(Ft1, ratio));
      const __m128d Fs3 = _mm_and_pd(nonzero, _mm_mul_pd(Ft3, ratio));
      const __m128d scaled = _mm_and_pd(slides, nonzero);
      s1 = _mm_or_pd(_mm_and_pd(scaled, _mm_div_pd(neg(Fs1), KT)), _mm_andnot_pd(scaled, s1));
      s3 = _mm_or_pd(_mm_and_pd(scaled, _mm_div_pd(neg(Fs3), KT)), _mm_andnot_pd(scaled, s3));
      const __m128d Fd1 = _mm_sub_pd(Ft1, _mm_mul_pd(GT, vtr1)), Fd3 = _mm_sub_pd(Ft3, _mm_mul_pd(GT, vtr3));
      Ft1 = _mm_or_pd(_mm_and_pd(slides, Fs1), _mm_andnot_pd(slides, Fd1));
      Ft3 = _mm_or_pd(_mm_and_pd(slides, Fs3), _mm_andnot_pd(slides, Fd3));
    } else {
      Ft1 = _mm_sub_pd(Ft1, _mm_mul_pd(GT, vtr1));
      Ft3 = _mm_sub_pd(Ft3, _mm_mul_pd(GT, vtr3));
    }
    const __m128d tor2 = _mm_sub_pd(_mm_mul_pd(enz, Ft1), _mm_mul_pd(enx, Ft3));
    const __m128d fx = _mm_add_pd(_mm_mul_pd(Fn, enx), Ft1);
    const __m128d fz = _mm_add_pd(_mm_mul_pd(Fn, enz), Ft3);
    const __m128d tqi = _mm_mul_pd(neg(cri), tor2), tqj = _mm_mul_pd(neg(crj), tor2);

    const int es[2] = {e, eb};
    double *ss[2] = {sa, sb};
    for (int l = 0; l < 2; l++) {
      if (!(touch >> l & 1)) continue;
      const int i = s[es[l]].i, j = s[es[l]].j;
      *s[es[l]].flags |= TOUCH_FLAGS;
      ss[l][0] = lane(s1, l);
      ss[l][2] = lane(s3, l);
      const double fxl = lane(fx, l), fzl = lane(fz, l);
      f[3 * i] += fxl;
      f[3 * i + 2] += fzl;
      torque[3 * i + 1] += lane(tqi, l);
      if (j < nlocal) {
        f[3 * j] -= fxl;
        f[3 * j + 2] -= fzl;
        torque[3 * j + 1] += lane(tqj, l);
      }
    }
  }
}

// The list as a stream of entries (i, j, the pair's history and flags),
// made once per build: between builds the pages stay where they are.
void PairGranDisc2d::build_stream() {
  stream_.clear();
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    for (int k = 0; k < list->numneigh[i]; k++)
      stream_.push_back({i, list->firstneigh[i][k] & NEIGHMASK, &listgranhistory->firstdouble[i][3 * k],
                         &listgranhistory->firstneigh[i][k]});
  }
  stream_built_ = neighbor->ncalls;
  stream_step_ = neighbor->lastcall;
  stream_list_ = list->ilist;
}
#endif
