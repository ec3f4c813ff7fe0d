/* fix rank_split: a processor grid over x and z with cuts at equal particle
   counts, set at the first run after the fix is defined and again when the
   box has changed (LIGGGHTS 3.8 has no balance command).  See
   doc/fix_rank_split.md. */

// clang-format off
#ifdef FIX_CLASS

FixStyle(rank_split,FixRankSplit)

#else
// clang-format on

#ifndef LMP_FIX_RANK_SPLIT_H
#define LMP_FIX_RANK_SPLIT_H

#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

class FixRankSplit : public Fix {
 public:
  FixRankSplit(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  double compute_vector(int) override;

 private:
  void choose_grid(int nprocs, const double extent[3], int grid[3]) const;
  std::vector<double> cuts(int dim, int parts) const;
  void report();
  void require_fixed_box();

  int bins_;                          // histogram bins per dimension for the cuts
  int requested_[3];                  // the grid asked for (0: chosen)
  double shares_[3];                  // particles per rank after the split: min, max, mean
  bool done_;                         // a split has been made
  double split_lo_[3], split_hi_[3];  // [m] the box it was made in
};

}  // namespace LAMMPS_NS

#endif
#endif
