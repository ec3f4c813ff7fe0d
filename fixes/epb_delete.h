// Deleting particles during a run, the way LIGGGHTS's own deleting fixes do
// (fix_evaporate / fix_massflow_mesh pattern): call from pre_exchange or
// setup_pre_exchange only, before the neighbour lists are rebuilt.
#ifndef EPB_DELETE_H
#define EPB_DELETE_H

#include <mpi.h>

#include <algorithm>
#include <functional>
#include <vector>

#include "atom.h"
#include "atom_vec.h"
#include "lammps.h"

namespace LAMMPS_NS {
namespace epb_delete {

// Removes the local particles with the given indices; returns the number
// removed on all ranks together and keeps atom->natoms and the map exact.
inline bigint delete_local(LAMMPS *lmp, std::vector<int> indices) {
  Atom *atom = lmp->atom;
  // highest index first, so each copy from the end moves a kept particle
  std::sort(indices.begin(), indices.end(), std::greater<int>());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  int nlocal = atom->nlocal;
  for (int i : indices) {
    atom->avec->copy(nlocal - 1, i, 1);
    nlocal--;
  }
  atom->nlocal = nlocal;
  bigint mine = static_cast<bigint>(indices.size()), all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, lmp->world);
  if (all > 0) {
    bigint nblocal = atom->nlocal;
    MPI_Allreduce(&nblocal, &atom->natoms, 1, MPI_LMP_BIGINT, MPI_SUM, lmp->world);
    if (atom->map_style) {
      atom->nghost = 0;
      atom->map_init();
      atom->map_set();
    }
  }
  return all;
}

}  // namespace epb_delete
}  // namespace LAMMPS_NS

#endif
