// lammps-dmp: pair_style sph/rhosum, density by kernel summation every N steps.
#ifndef DMP_PAIR_SPH_RHOSUM_H
#define DMP_PAIR_SPH_RHOSUM_H

#include "pair_sph.h"

namespace dmp {

class PairSPHRhoSum : public PairSPH {
 public:
  PairSPHRhoSum(LAMMPS_NS::LAMMPS *lmp);
  void compute(int eflag, int vflag) override;
  void init_style() override;
  int pack_forward_comm(int n, int *list, double *buf, int pbc_flag, int *pbc) override;
  void unpack_forward_comm(int n, int first, double *buf) override;
  int pack_reverse_comm(int n, int first, double *buf) override;
  void unpack_reverse_comm(int n, int *list, double *buf) override;

 private:
  int frozen;    // groups of fix sph/fullstationary: their density is kept
  bool warned_order;
  void warn_if_listed_late();
};

}    // namespace dmp

#endif
