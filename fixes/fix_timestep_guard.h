/* fix timestep_guard: refuses a run whose time step is beyond a stable
   fraction of the critical step of the lightest particle on the stiffest
   spring.  See doc/fix_timestep_guard.md. */

// clang-format off
#ifdef FIX_CLASS

FixStyle(timestep_guard,FixTimestepGuard)

#else
// clang-format on

#ifndef LMP_FIX_TIMESTEP_GUARD_H
#define LMP_FIX_TIMESTEP_GUARD_H

#include "fix.h"

namespace LAMMPS_NS {

class FixTimestepGuard : public Fix {
 public:
  FixTimestepGuard(class LAMMPS *, int, char **);
  int setmask() override;
  void setup(int) override;
  double compute_scalar() override;

 private:
  double lightest_mass() const;

  double kmax_;      // [N/m] stiffest contact spring of the scene
  double fraction_;  // largest accepted dt / sqrt(m_min / kmax)
};

}  // namespace LAMMPS_NS

#endif
#endif
