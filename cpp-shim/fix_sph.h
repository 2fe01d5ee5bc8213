// lammps-dmp: fix sph (velocity Verlet of x, v with half steps of rho and esph) and
// fix sph/stationary (rho and esph only). Aliases: meso, meso/stationary.
#ifndef DMP_FIX_SPH_H
#define DMP_FIX_SPH_H

#include "dmp_core.h"
#include "fix.h"

namespace dmp {

class FixSPH : public LAMMPS_NS::Fix {
 public:
  FixSPH(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg, bool stationary);
  int setmask() override;
  void init() override;
  void setup_pre_force(int) override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;
  int pack_forward_comm(int n, int *list, double *buf, int pbc_flag, int *pbc) override;
  void unpack_forward_comm(int n, int first, double *buf) override;
  // fix sph/stationary (rho and esph only), whichever name the deck gave it
  bool is_stationary() const { return stationary; }

 private:
  bool stationary;
  bool warned_twice;
  double dtv, dtf;
  void stage(DmpFixStage which);
  void warn_integrated_twice();
};

LAMMPS_NS::Fix *create_fix_sph(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg);
LAMMPS_NS::Fix *create_fix_sph_stationary(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg);

}    // namespace dmp

#endif
