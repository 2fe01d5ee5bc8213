// lammps-dmp: compute sph/nasg/atom, the pressure and NASG temperature of each SPH particle in
// the group, from the coefficients of the pair_style sph/nasgliquid in use.
#ifndef DMP_COMPUTE_SPH_NASG_ATOM_H
#define DMP_COMPUTE_SPH_NASG_ATOM_H

#include "compute.h"
#include "dmp_core.h"

namespace dmp {

class ComputeSPHNasgAtom : public LAMMPS_NS::Compute {
 public:
  ComputeSPHNasgAtom(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg);
  ~ComputeSPHNasgAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  int nmax;
  double **values;    // nmax x 2: pressure, temperature
  DmpPair *nasg_pair();
};

LAMMPS_NS::Compute *create_compute_sph_nasg_atom(LAMMPS_NS::LAMMPS *, int, char **);

}    // namespace dmp

#endif
