/* fix slab2d: makes a layer of spheres with centres on y = 0 behave as the
   unit-thickness discs of a 2D (PFC2D-style) model.  See doc/fix_slab2d.md. */

// clang-format off
#ifdef FIX_CLASS

FixStyle(slab2d,FixSlab2d)

#else
// clang-format on

#ifndef LMP_FIX_SLAB2D_H
#define LMP_FIX_SLAB2D_H

#include "fix.h"

namespace LAMMPS_NS {

class FixSlab2d : public Fix {
 public:
  FixSlab2d(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void pre_initial_integrate() override;
  void pre_final_integrate() override;
  double compute_scalar() override;
  double torque_scale() const { return torque_scale_; }

 private:
  void assign_disc_mass();
  void lock_out_of_plane();
  void complete_force();

  double disc_density_;                // [kg/m3] material density of the 2D discs
  double thickness_;                   // [m] disc thickness the 2D model assumes
  double torque_scale_;                // sphere inertia / disc inertia, 1 when off
  double ymax_;                        // [m] largest |y| of a centre accepted at init
  bool setup_force_pending_;           // the set-up's force is not yet locked and scaled
  bool integrator_completes_ = false;  // fix nve/disc2d on this group completes each step's force
};

}  // namespace LAMMPS_NS

#endif
#endif
