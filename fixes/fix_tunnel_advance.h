/* fix tunnel_advance: the EPB machine (shield, cutterhead, bulkhead meshes)
   advancing through the ground at a set rate.  See doc/fix_tunnel_advance.md. */

// clang-format off
#ifdef FIX_CLASS

FixStyle(tunnel_advance,FixTunnelAdvance)

#else
// clang-format on

#ifndef LMP_FIX_TUNNEL_ADVANCE_H
#define LMP_FIX_TUNNEL_ADVANCE_H

#include <string>
#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

class FixTunnelAdvance : public Fix {
 public:
  FixTunnelAdvance(class LAMMPS *, int, char **);
  FixTunnelAdvance(const FixTunnelAdvance &) = delete;
  FixTunnelAdvance &operator=(const FixTunnelAdvance &) = delete;
  ~FixTunnelAdvance() override;
  int setmask() override;
  void post_create() override;
  void pre_delete(bool) override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override {}
  void setup(int) override;
  void initial_integrate(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double compute_scalar() override;
  double compute_vector(int) override;

  // Machine geometry, current position: read by chamber_delete and
  // region_friction so that one fix owns where the machine is.
  double face() const { return face_; }  // [m] x of the cutterhead
  double bulkhead() const { return face_ - chamber_length_; }
  double axis_z() const { return axis_z_; }  // [m]
  double radius() const { return 0.5 * diameter_; }
  double diameter() const { return diameter_; }
  double speed() const { return speed_; }  // [m/s] set advance rate
  double travelled() const { return face_ - face_start_; }
  bool in_chamber(double x, double z) const;
  // The machine's parts by name (a mesh's fix ID, or a part of its
  // wall/disc2d), for the fixes that read the soil's load on them.
  bool has_part(const std::string &name) const;
  // [N] the soil's force on the part along x, the same on every rank (a
  // collective call with walls); NaN for a mesh without a force output
  double part_force_x(const std::string &name);

 private:
  bool mesh_unchanged(size_t k) const;  // mesh fix k is still the one this fix was given
  double self_seconds_ = 0.0;           // [s] wall time in this fix's callbacks (last vector element)
  void move_meshes(double dx, double vx);
  void clear_machine_footprint();
  void report_progress();
  void check_meshes_stay_in_box();

  std::vector<class FixMesh *> meshes_;
  std::vector<char *> mesh_ids_;
  std::string walls_id_;  // keyword walls: the fix wall/disc2d, if the machine is one
  class FixWallDisc2d *walls_ = nullptr;
  int still_part_ = -1;  // the walls' part kept at rest to the soil, -1 none
  int still_mesh_ = -1;  // index in meshes_ of a lining kept at node velocity zero, -1 none
  double diameter_, axis_z_, chamber_length_;
  double face_start_;  // [m] face x when first placed
  double face_;        // [m] face x now
  double target_;      // [m] face x to stop at
  double speed_;       // [m/s]
  bool clear_;         // remove particles overlapping the machine at placement
  bool placed_;        // placement (and its clearing) done
  bigint removed_;     // particles removed at placement
  double v_now_;       // [m/s] machine speed this step
  int progress_;       // steps between progress lines, 0 = none
  double wall_start_;  // [s] MPI_Wtime at setup, for the ETA
  double face_at_setup_;
};

}  // namespace LAMMPS_NS

#endif
#endif
