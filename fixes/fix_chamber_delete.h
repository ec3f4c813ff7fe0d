/* fix chamber_delete: excavation, removing particles from the soil chamber
   of a fix tunnel_advance machine as its excavation law answers
   (excavation_law.h): the chamber held at the ground's earth pressure (epb),
   at its fill (balance), a prescribed gross or solid rate (rate, solid) or a
   proportional servo on the chamber pressure (pressure).
   See doc/fix_chamber_delete.md. */

// clang-format off
#ifdef FIX_CLASS

FixStyle(chamber_delete,FixChamberDelete)

#else
// clang-format on

#ifndef LMP_FIX_CHAMBER_DELETE_H
#define LMP_FIX_CHAMBER_DELETE_H

#include <memory>
#include <string>
#include <vector>

#include "excavation_law.h"
#include "fix.h"

namespace LAMMPS_NS {

class FixChamberDelete : public Fix {
 public:
  FixChamberDelete(class LAMMPS *, int, char **);
  FixChamberDelete(const FixChamberDelete &) = delete;
  FixChamberDelete &operator=(const FixChamberDelete &) = delete;
  ~FixChamberDelete() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void post_integrate() override;
  void pre_exchange() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  double self_seconds_ = 0.0;  // [s] wall time in this fix's callbacks (last vector element)
  double chamber_pressure();
  double face_support();
  double part_pressure(const std::string &part);
  double mean_pressure();
  const char *mode_name() const;
  double pressure_sum_ = 0.0;  // [Pa] bulkhead pressure summed since the last removal
  double support_sum_ = 0.0;   // [Pa] face support summed over the same samples
  double support_ = NAN;       // [Pa] face support, mean over the last removal interval
  bigint pressure_samples_ = 0;
  bigint particles_now() const;
  void check_nothing_lost();
  bigint expected_ = -1;                    // particles that must be present (-1: not counted yet)
  struct Candidate;                         // a chamber particle, as every rank sees it
  std::vector<Candidate> gather_chamber();  // every rank's chamber particles, in removal order
  double choose(const std::vector<Candidate> &chamber, double area_wanted);
  std::vector<int> pending_;  // tags chosen at this step's check, deleted in its pre_exchange
  bigint next_check_ = -1;    // step of the next check
  double excavation_ratio();

  char *tunnel_id_;
  class FixTunnelAdvance *tunnel_;
  char *pressure_id_;          // the fix holding the bulkhead (mesh/surface/stress or wall/disc2d)
  std::string bulkhead_part_;  // its name among the machine's parts (fix tunnel_advance)
  std::string cutter_part_;    // the cutterhead's, empty if the machine has none
  void find_bulkhead();
  int every_;  // steps between checks of the chamber
  enum Mode { RATE, PRESSURE, BALANCE, SOLID, EPB } mode_;
  std::unique_ptr<epb_excavation::ExcavationLaw> law_;
  double porosity_;         // planar porosity of the undisturbed ground at the tunnel (-1: not given)
  double fill_;             // [m2] chamber particle area held in balance mode (NaN: not measured yet)
  double chamber_area_;     // [m2] particle area in the chamber after the last removal
  double start_travelled_;  // [m] machine travel when this fix first ran
  double thickness_;        // [m] slab thickness the pressure is per
  double target_area_;      // [m2] area that should be gone by now
  double removed_area_;     // [m2]
  bigint removed_;          // particles
  double last_travelled_;   // [m]
  double pressure_;         // [Pa] last measured
  int in_chamber_;          // particles in the chamber at the last removal
};

}  // namespace LAMMPS_NS

#endif
#endif
