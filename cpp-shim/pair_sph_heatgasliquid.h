// lammps-dmp: pair_style sph/heatgasliquid, heat exchange between an SPH liquid and an ideal
// gas (Albano et al. 2021, Section 5). LAMMPS plumbing only: the temperature laws, the
// argument checks, the time-step estimate and the pair loop are rust/sph/heatgasliquid.rs.
#ifndef DMP_PAIR_SPH_HEATGASLIQUID_H
#define DMP_PAIR_SPH_HEATGASLIQUID_H

#include "dmp_core.h"
#include "pair.h"

namespace dmp {

class PairSPHHeatGasLiquid : public LAMMPS_NS::Pair {
 public:
  PairSPHHeatGasLiquid(LAMMPS_NS::LAMMPS *lmp);
  ~PairSPHHeatGasLiquid() override;
  void compute(int eflag, int vflag) override;
  void settings(int narg, char **arg) override;
  void coeff(int narg, char **arg) override;
  void init_style() override;
  double init_one(int i, int j) override;

 protected:
  DmpHeatGasLiquid *core;
  void check_timestep();
};

LAMMPS_NS::Pair *create_pair_sph_heatgasliquid(LAMMPS_NS::LAMMPS *lmp);

}    // namespace dmp

#endif
