// lammps-dmp: bond_style kv, the Kelvin–Voigt bond (spring and dashpot in parallel). This class
// is LAMMPS plumbing (coefficient storage for restart and data files, tallies, MPI); the
// coefficients, their checks and the bond loop are rust/bond/kv.rs.
#ifndef DMP_BOND_KV_H
#define DMP_BOND_KV_H

#include "bond.h"
#include "dmp_core.h"

namespace dmp {

class BondKV : public LAMMPS_NS::Bond {
 public:
  BondKV(LAMMPS_NS::LAMMPS *lmp);
  ~BondKV() override;
  void compute(int eflag, int vflag) override;
  void coeff(int narg, char **arg) override;
  void init_style() override;
  double equilibrium_distance(int btype) override;
  void write_restart(FILE *fp) override;
  void read_restart(FILE *fp) override;
  void write_data(FILE *fp) override;
  double single(int btype, double rsq, int i, int j, double &fforce) override;
  // "dmp_bond_kv": the Rust core, for fix sph/dt/reset's bond limits
  void *extract(const char *str, int &dim) override;

 protected:
  DmpBondKV *core;
  int nsetflag;    // bond types setflag has room for
  void allocate();
  void check_timestep();
};

LAMMPS_NS::Bond *create_bond_kv(LAMMPS_NS::LAMMPS *lmp);

}    // namespace dmp

#endif
