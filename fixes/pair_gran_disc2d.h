// pair gran/disc2d: the decks' contact law (linear springs, absolute viscous
// damping, tangential history with the Coulomb limit) for spheres on y = 0,
// in a loop written for that case alone.  See doc/pair_gran_disc2d.md.

// clang-format off
#ifdef PAIR_CLASS

PairStyle(gran/disc2d,PairGranDisc2d)

#else
// clang-format on

#ifndef EPB_PAIR_GRAN_DISC2D_H
#define EPB_PAIR_GRAN_DISC2D_H

#include <vector>

#include "epb_disc_law.h"
#include "pair_gran_proxy.h"

namespace LAMMPS_NS {

class PairGranDisc2d : public PairGranProxy {
 public:
  explicit PairGranDisc2d(class LAMMPS *lmp);

  void settings(int narg, char **arg) override;
  void init_granular() override;

 protected:
  void compute_force(int eflag, int vflag, int addflag) override;

 private:
  struct Pass;
  template <bool SLEEP, bool PLAIN>
  void pass(const Pass &p);
  void paired_pass(const Pass &p);
  void build_stream();
  void require_supported_setup();
  void load_type_pair_matrices();
  bool announced_;                 // the kernel's one line in the log, printed at the first init
  class FixFarFieldSleep *sleep_;  // the sleeping far field, if any: its pairs may be skipped
  epb_disc_law::Law law_;          // per type pair
  bool uniform_ = false;           // kn, kt and the dampings the same for every type pair
  struct Entry {                   // one entry of the list
    int i, j;
    double *shear;  // its tangential history
    int *flags;     // its contact flags
  };
  std::vector<Entry> stream_;  // the list's entries in order
  bigint stream_built_ = -1;   // neighbor->ncalls at their build
  bigint stream_step_ = -1;    // and neighbor->lastcall, the step of that build
  const int *stream_list_ = nullptr;
};

}  // namespace LAMMPS_NS

#endif
#endif
