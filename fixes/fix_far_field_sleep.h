/* fix far_field_sleep: particles far from the machine that have stopped
   moving are put to sleep (not integrated; contacts between two sleepers
   not computed) until the machine comes near or their unbalanced force
   grows.  See doc/fix_far_field_sleep.md. */

// clang-format off
#ifdef FIX_CLASS

FixStyle(far_field_sleep,FixFarFieldSleep)

#else
// clang-format on

#ifndef LMP_FIX_FAR_FIELD_SLEEP_H
#define LMP_FIX_FAR_FIELD_SLEEP_H

#include <string>

#include "fix.h"

namespace LAMMPS_NS {

class FixFarFieldSleep : public Fix {
 public:
  FixFarFieldSleep(class LAMMPS *, int, char **);
  FixFarFieldSleep(const FixFarFieldSleep &) = delete;
  FixFarFieldSleep &operator=(const FixFarFieldSleep &) = delete;
  ~FixFarFieldSleep() override;
  int setmask() override;
  void init() override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  int pack_comm(int, int *, double *, int, int *) override;
  void unpack_comm(int, int, double *) override;
  double memory_usage() override;

  // Read by pair gran/disc2d: on this step's force computation a contact
  // between two particles carrying sleep_bit() may be skipped.
  int sleep_bit() const { return sleep_bit_; }
  bool skips_sleeping_pairs() const { return !full_pass_; }

 private:
  void evaluate();
  void freeze_sleepers();
  void set_reference(int i, bool full_window);
  bool near_machine(int i, double reach) const;
  bool unbalanced(int i) const;
  double distance_to_machine(int i) const;

  double still_;  // [m] a particle moving less over a window may sleep
  int window_;    // [steps] displacement window (a multiple of every_)
  int every_;     // [steps] between full force passes and decisions
  double force_;  // [-] wake above this fraction of the weight (torque: weight x radius)
  double reach_;  // [m] never asleep within this distance of the machine
  char *tunnel_id_, *condition_id_;
  class FixTunnelAdvance *tunnel_;
  class FixRegionFriction *condition_;
  std::string group_name_;
  int sleep_bit_;
  double g_;  // [m/s2] magnitude of fix gravity's acceleration
  bool full_pass_;
  bigint last_window_step_;  // the step whose window boundary was last evaluated

  double **ref_;          // per atom: x, z at the window start, 1 if a full window is running
  double *asleep_;        // per atom: 1 asleep, 0 awake (the per-atom output)
  double woken_, slept_;  // this rank's transitions since the fix was defined
  double self_seconds_ = 0.0;
};

}  // namespace LAMMPS_NS

#endif
#endif
