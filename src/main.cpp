// liggghts-epb: the stock LIGGGHTS 3.8 engine plus the epb-dem fix styles.
// Same command line as `liggghts` (the shape of LIGGGHTS's own main.cpp).

#include <mpi.h>

#include <cstdio>
#include <cstring>

#include "input.h"
#include "lammps.h"
#include "register_fixes.h"

int main(int argc, char **argv) {
  MPI_Init(&argc, &argv);

  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  for (int i = 1; i < argc; i++) {
    // LAMMPS prints its stock style lists for -h and exits inside its
    // constructor, so the project's list goes out first.
    if (me == 0 && (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "-help") == 0)) {
      epb::print_project_fixes(stdout);
      fflush(stdout);
    }
  }

  auto *lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  epb::register_project_fixes(lmp);
  lmp->input->file();
  delete lmp;

  MPI_Finalize();
  return 0;
}
