/* fix region_friction: soil conditioning, giving the particles in the
   conditioning zone (the chamber plus a cap ahead of the cutterhead of a fix
   tunnel_advance machine) the atom type of conditioned soil, whose
   type-pair friction is mu_c.  See doc/fix_region_friction.md. */

// clang-format off
#ifdef FIX_CLASS

FixStyle(region_friction,FixRegionFriction)

#else
// clang-format on

#ifndef LMP_FIX_REGION_FRICTION_H
#define LMP_FIX_REGION_FRICTION_H

#include "fix.h"

namespace LAMMPS_NS {

class FixRegionFriction : public Fix {
 public:
  FixRegionFriction(class LAMMPS *, int, char **);
  FixRegionFriction(const FixRegionFriction &) = delete;
  FixRegionFriction &operator=(const FixRegionFriction &) = delete;
  ~FixRegionFriction() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void setup(int) override;
  void pre_exchange() override {}
  void post_integrate() override;
  int pack_comm(int, int *, double *, int, int *) override;
  void unpack_comm(int, int, double *) override;
  double compute_scalar() override;
  double compute_vector(int) override;

  bool in_zone(double x, double z) const;
  double cap_depth() const { return cap_depth_; }  // [m] the cap's reach ahead of the face

 private:
  double self_seconds_ = 0.0;  // [s] wall time in this fix's callbacks (last vector element)
  void apply();

  char *tunnel_id_;
  class FixTunnelAdvance *tunnel_;
  int soil_type_, cond_type_;
  bool sticky_;
  bool ellipse_;      // cap shape: half ellipse, else circular segment
  double cap_depth_;  // [m] how far the cap reaches ahead of the face
  int every_;
  bigint next_check_ = -1;         // step of the next zone update
  bigint conditioned_, reverted_;  // switches since the fix was defined
};

}  // namespace LAMMPS_NS

#endif
#endif
