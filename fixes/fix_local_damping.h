/* fix local_damping: Cundall's local non-viscous damping (PFC), each force and
   torque component reduced by alpha times its magnitude against the motion.
   See doc/fix_local_damping.md. */

// clang-format off
#ifdef FIX_CLASS

FixStyle(local_damping,FixLocalDamping)

#else
// clang-format on

#ifndef LMP_FIX_LOCAL_DAMPING_H
#define LMP_FIX_LOCAL_DAMPING_H

#include "fix.h"

namespace LAMMPS_NS {

class FixLocalDamping : public Fix {
 public:
  FixLocalDamping(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void pre_final_integrate() override;

 private:
  void damp();

  double alpha_;  // [-] damping coefficient, 0 <= alpha < 1
  bool warned_;   // the fix-order warning is printed once
};

}  // namespace LAMMPS_NS

#endif
#endif
