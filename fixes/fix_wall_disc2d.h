// fix wall/disc2d: the machine's walls as moving segments in the x-z plane,
// with the decks' contact law and a tangential history per disc and
// segment.  See doc/fix_wall_disc2d.md.

// clang-format off
#ifdef FIX_CLASS

FixStyle(wall/disc2d,FixWallDisc2d)

#else
// clang-format on

#ifndef EPB_FIX_WALL_DISC2D_H
#define EPB_FIX_WALL_DISC2D_H

#include <string>
#include <vector>

#include "epb_disc_law.h"
#include "fix.h"

namespace LAMMPS_NS {

class FixWallDisc2d : public Fix {
 public:
  FixWallDisc2d(class LAMMPS *, int, char **);
  FixWallDisc2d(const FixWallDisc2d &) = delete;
  FixWallDisc2d &operator=(const FixWallDisc2d &) = delete;
  ~FixWallDisc2d() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void pre_neighbor() override;
  void post_force(int) override;
  double compute_vector(int) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  // Moved by fix tunnel_advance: every segment shifted by dx along x from
  // where the file draws it; the parts move at vx, except `still_part`
  // (-1: none), which is at rest to the soil (a lining).
  void place(double dx, double vx, int still_part);
  int part_index(const std::string &name) const;  // -1: no such part
  double part_force(int part, int dim);           // [N] the discs' push on a part, all ranks

 private:
  struct Segment {
    double x0, z0;  // start, as drawn
    double ux, uz;  // unit direction
    double length;
    int part;
  };
  struct Candidate {
    int i;    // local particle
    int seg;  // segment index
  };
  static const int SLOTS = 4;        // wall contacts a disc may hold at once
  static const int SLOT_VALUES = 3;  // segment (-1: free), shear x, shear z
  static const int HISTORY = SLOTS * SLOT_VALUES;

  void read_segments(const char *path, bool listed);
  void build_candidates();
  int slot_of(int i, int seg) const;
  double *shear_of(int i, int seg);
  void forget_others(int i, const std::vector<char> &near);

  std::vector<Segment> segments_;
  std::vector<std::string> parts_;  // part names, in the order of the vector output
  std::vector<double> part_v_;      // [m/s] each part's x velocity now
  double shift_;                    // [m] x shift of every segment from the file's drawing
  double shift_at_build_;           // shift when the candidates were last built
  bool candidates_stale_;
  std::vector<Candidate> candidates_;
  int wall_type_;
  epb_disc_law::Law law_;
  double **history_;                     // per particle: SLOTS x (segment, shear x, shear z)
  std::vector<double> part_force_mine_;  // [N] this rank's, 3 per part, this step
  std::vector<double> part_force_all_;   // reduced
  bigint reduced_at_;                    // step part_force_all_ was reduced at (-1: never)
};

}  // namespace LAMMPS_NS

#endif
#endif
