// The decks' contact law for the disc kernels (pair gran/disc2d, fix
// wall/disc2d): its per-type-pair coefficients (fix property/global
// peratomtypepair: kn, kt, gamman_abs, gammat_abs, coefficientFriction) as
// flat row-major arrays over [itype * (ntypes + 1) + jtype], types from 1:
// read by the disc kernels (pair gran/disc2d, fix wall/disc2d) at each run's
// init, as the stock model reads them, so a deck that redefines a matrix
// between runs is followed.
// Header-only, so the styles still compile as plain sources in a LIGGGHTS tree.
#ifndef EPB_DISC_LAW_H
#define EPB_DISC_LAW_H

#include <cmath>
#include <vector>

#include "atom.h"
#include "fix_property_global.h"
#include "force.h"
#include "modify.h"

namespace LAMMPS_NS {
namespace epb_disc_law {

inline std::vector<double> matrix(Modify *modify, Atom *atom, const char *name, const char *caller) {
  const int nt = atom->ntypes, row = nt + 1;
  auto *property = static_cast<FixPropertyGlobal *>(
      modify->find_fix_property(name, "property/global", "peratomtypepair", nt, nt, caller));
  std::vector<double> m(static_cast<size_t>(row) * row, 0.0);
  for (int i = 1; i <= nt; i++)
    for (int j = 1; j <= nt; j++) m[i * row + j] = property->compute_array(i - 1, j - 1);
  return m;
}

// The decks' law: linear springs, absolute viscous damping, Coulomb friction.
struct Law {
  int row = 0;  // ntypes + 1
  std::vector<double> kn, kt, gamman, gammat, friction;
  void load(Modify *modify, Atom *atom, Force *force, const char *caller) {
    row = atom->ntypes + 1;
    kn = matrix(modify, atom, "kn", caller);
    kt = matrix(modify, atom, "kt", caller);
    gamman = matrix(modify, atom, "gamman_abs", caller);
    gammat = matrix(modify, atom, "gammat_abs", caller);
    friction = matrix(modify, atom, "coefficientFriction", caller);
    for (double &k : kn) k /= force->nktv2p;
    for (double &k : kt) k /= force->nktv2p;
  }
  // whether every type pair has the same springs and dampings (the decks'
  // types differ in friction only)
  bool uniform_springs_and_damping() const {
    for (int i = 1; i < row; i++)
      for (int j = 1; j < row; j++)
        for (const std::vector<double> *m : {&kn, &kt, &gamman, &gammat})
          if ((*m)[i * row + j] != (*m)[row + 1]) return false;
    return true;
  }
};

// Whether a contact sticks (kt |shear| <= mu |Fn|), decided without the
// square root where the squares leave no doubt: the sticking contacts, most
// of a dense packing's, then skip it.  The margin is far above the squares'
// rounding, so every contact it does not decide goes through the stock
// model's own test, and the result is the stock model's to the last bit.
inline bool surely_sticks(double kt, double shear_sq, double friction) {
  return kt * kt * shear_sq < friction * friction * (1.0 - 1e-10);
}

// The tangential model of the decks' law (LIGGGHTS's `tangential history`)
// for a contact in the slab's plane, term for term in the stock order: the
// shear (s1, s3) advanced by the sliding velocity (vtr1, vtr3) over dt and
// turned into the contact plane (when `update`); the spring force -kt shear
// limited by friction |Fn| (the shear rescaled to the limit when `update`),
// the dashpot -gammat vtr while sticking.  The force goes to (Ft1, Ft3).
inline void tangential(double kt, double gammat, double friction, double Fn, double enx, double enz,
                       double vtr1, double vtr3, double dt, bool update, double &s1, double &s3, double &Ft1,
                       double &Ft3) {
  if (update) {
    s1 += vtr1 * dt;
    s3 += vtr3 * dt;
    const double rsht = s1 * enx + s3 * enz;
    s1 -= rsht * enx;
    s3 -= rsht * enz;
  }
  Ft1 = -(kt * s1);
  Ft3 = -(kt * s3);
  const double Ft_friction = friction * std::fabs(Fn);
  const double shear_sq = s1 * s1 + s3 * s3;
  double shrmag = 0.0;
  bool slides = false;
  if (!surely_sticks(kt, shear_sq, Ft_friction)) {
    shrmag = std::sqrt(shear_sq);
    slides = kt * shrmag > Ft_friction;  // the stock model's test
  }
  if (slides) {
    if (shrmag != 0.0) {
      const double ratio = Ft_friction / (kt * shrmag);  // Ft_friction / Ft_shear
      Ft1 *= ratio;
      Ft3 *= ratio;
      if (update) {
        s1 = -Ft1 / kt;
        s3 = -Ft3 / kt;
      }
    } else {
      Ft1 = Ft3 = 0.0;
    }
  } else {
    Ft1 -= gammat * vtr1;
    Ft3 -= gammat * vtr3;
  }
}

}  // namespace epb_disc_law
}  // namespace LAMMPS_NS

#endif
