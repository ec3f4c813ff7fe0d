// Adds the project's fix styles to a LIGGGHTS instance at start-up.
#ifndef EPB_REGISTER_FIXES_H
#define EPB_REGISTER_FIXES_H

#include <cstdio>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace epb {

// Registers every style listed in fixes/fix_list.h (Modify) and fixes/pair_list.h (Force).
void register_project_fixes(LAMMPS_NS::LAMMPS *lmp);

// Prints the project's style names, one line each, for `liggghts-epb -h`.
void print_project_fixes(FILE *out);

}  // namespace epb

#endif
