/* fix nve/disc2d: velocity-Verlet for discs on the slab: x, z and the spin
   about y only.  See doc/fix_nve_disc2d.md. */

// clang-format off
#ifdef FIX_CLASS

FixStyle(nve/disc2d,FixNveDisc2d)

#else
// clang-format on

#ifndef LMP_FIX_NVE_DISC2D_H
#define LMP_FIX_NVE_DISC2D_H

#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

class FixNveDisc2d : public Fix {
 public:
  FixNveDisc2d(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;
  void setup_pre_neighbor() override;
  void pre_neighbor() override;

 private:
  void kick_factors();
  double dtv_, dtf_;                      // [s] full and half step (times ftm2v)
  class FixSlab2d *slab_;                 // fix slab2d on this group, whose step completion this fix does
  std::vector<double> dtfm_, dtirotate_;  // per particle: half-step kick factors
};

}  // namespace LAMMPS_NS

#endif
#endif
