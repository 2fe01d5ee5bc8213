// lammps-dmp: fix sph/dt/reset, the time step set every N steps from the scene's limits at the
// group's atoms; the limits are rust/sph/dt_reset.rs.
#ifndef DMP_FIX_SPH_DT_RESET_H
#define DMP_FIX_SPH_DT_RESET_H

#include "dmp_core.h"
#include "fix.h"

#include <string>

namespace dmp {

class FixSPHDtReset : public LAMMPS_NS::Fix {
 public:
  FixSPHDtReset(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg);
  ~FixSPHDtReset() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  DmpDtReset *core;
  std::string name;
  bool respa;
  bool warned_none;
  LAMMPS_NS::bigint last_set;    // the step the limits were last evaluated at (-1: never)
  double dt_set;                  // the step this fix set then
  int governed;       // what set the step: 0 kept, 1-6 a limit, 7 min, 8 max
  double limits[DMP_DT_RESET_NLIMITS];
  void set_step();
  void apply(double dt);    // hand the step to LAMMPS and every class that caches it
};

LAMMPS_NS::Fix *create_fix_sph_dt_reset(LAMMPS_NS::LAMMPS *lmp, int narg, char **arg);

}    // namespace dmp

#endif
