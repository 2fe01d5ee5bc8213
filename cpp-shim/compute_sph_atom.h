// lammps-dmp: compute sph/rho/atom, sph/e/atom, sph/t/atom (aliases meso/...): per-atom
// density, internal energy and temperature esph/cv of the SPH particles in the group.
#ifndef DMP_COMPUTE_SPH_ATOM_H
#define DMP_COMPUTE_SPH_ATOM_H

#include "compute.h"
#include "dmp_core.h"

namespace dmp {

class ComputeSPHAtom : public LAMMPS_NS::Compute {
 public:
  ComputeSPHAtom(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg, DmpAtomQuantity which);
  ~ComputeSPHAtom() override;
  void init() override {}
  void compute_peratom() override;
  double memory_usage() override;

 private:
  DmpAtomQuantity which;
  int nmax;
  double *values;
};

LAMMPS_NS::Compute *create_compute_sph_rho_atom(LAMMPS_NS::LAMMPS *, int, char **);
LAMMPS_NS::Compute *create_compute_sph_e_atom(LAMMPS_NS::LAMMPS *, int, char **);
LAMMPS_NS::Compute *create_compute_sph_t_atom(LAMMPS_NS::LAMMPS *, int, char **);

}    // namespace dmp

#endif
