// lammps-dmp: compute sph/heatgasliquid/t/atom, the temperature pair_style sph/heatgasliquid
// gives each SPH particle in the group, by the law of its type's phase.
#ifndef DMP_COMPUTE_SPH_HEATGASLIQUID_T_ATOM_H
#define DMP_COMPUTE_SPH_HEATGASLIQUID_T_ATOM_H

#include "compute.h"
#include "dmp_core.h"

namespace dmp {

class ComputeSPHHeatGasLiquidTAtom : public LAMMPS_NS::Compute {
 public:
  ComputeSPHHeatGasLiquidTAtom(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg);
  ~ComputeSPHHeatGasLiquidTAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  int nmax;
  double *temperature;
  DmpPair *heatgasliquid_core();
};

LAMMPS_NS::Compute *create_compute_sph_heatgasliquid_t_atom(LAMMPS_NS::LAMMPS *, int, char **);

}    // namespace dmp

#endif
