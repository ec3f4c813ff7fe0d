// Registration of the project's fix and pair styles into a stock libliggghts.
//
// LIGGGHTS 3.8 fills Modify::fix_map from its compiled-in style_fix.h and
// offers no registration API; the map is private.  Access checks do not apply
// to names used in an explicit template instantiation ([temp.explicit]), so the
// member pointer below reaches the map in standard C++ without editing or
// rebuilding LIGGGHTS.  Force::pair_map is public and needs no such device.

#include "register_fixes.h"

#include <map>
#include <string>

#include "force.h"
#include "lammps.h"
#include "modify.h"

// The class definitions of every project fix and pair style.
#include "fix_list.h"
#include "pair_list.h"

namespace {

using LAMMPS_NS::Fix;
using LAMMPS_NS::LAMMPS;
using LAMMPS_NS::Modify;

using FixCreator = Fix *(*)(LAMMPS *, int, char **);
using FixMap = std::map<std::string, FixCreator>;

struct FixMapTag {
  using type = FixMap *Modify::*;
  friend type member(FixMapTag);
};

template <typename Tag, typename Tag::type Member>
struct Expose {
  friend typename Tag::type member(Tag) { return Member; }
};

template struct Expose<FixMapTag, &Modify::fix_map>;

template <typename T>
Fix *create_fix(LAMMPS *lmp, int narg, char **arg) {
  return new T(lmp, narg, arg);
}

template <typename T>
LAMMPS_NS::Pair *create_pair(LAMMPS *lmp) {
  return new T(lmp);
}

}  // namespace

namespace epb {

void register_project_fixes(LAMMPS *lmp) {
  FixMap &fix_map = *(lmp->modify->*member(FixMapTag()));
#define FIX_CLASS
#define FixStyle(key, Class) fix_map[#key] = &create_fix<LAMMPS_NS::Class>;
#include "fix_list.h"
#undef FixStyle
#undef FIX_CLASS
#define PAIR_CLASS
#define PairStyle(key, Class) (*lmp->force->pair_map)[#key] = &create_pair<LAMMPS_NS::Class>;
#include "pair_list.h"
#undef PairStyle
#undef PAIR_CLASS
}

void print_project_fixes(FILE *out) {
  fprintf(out, "\n* Fix styles added by epb-dem:\n\n");
#define FIX_CLASS
#define FixStyle(key, Class) fprintf(out, "%s\n", #key);
#include "fix_list.h"
#undef FixStyle
#undef FIX_CLASS
  fprintf(out, "\n* Pair styles added by epb-dem:\n\n");
#define PAIR_CLASS
#define PairStyle(key, Class) fprintf(out, "%s\n", #key);
#include "pair_list.h"
#undef PairStyle
#undef PAIR_CLASS
  fprintf(out, "\n");
}

}  // namespace epb
