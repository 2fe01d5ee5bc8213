// lammps-dmp: atom_style sph (alias meso): point particles with per-type mass and the SPH
// per-atom fields rho, drho, esph, desph, cv, vest that LAMMPS' core Atom class carries.
#ifndef DMP_ATOM_VEC_SPH_H
#define DMP_ATOM_VEC_SPH_H

#include "atom_vec.h"
#include "lammps_compat.h"

namespace dmp {

class AtomVecSPH : public LAMMPS_NS::AtomVec {
 public:
  AtomVecSPH(LAMMPS_NS::LAMMPS *lmp);
  void process_args(int narg, char **arg) override;
  void grow_pointers() override;
  void force_clear(int n, size_t nbytes) override;
  void create_atom_post(int i) override;
  void data_atom_post(int i) override;
  int property_atom(compat::PropertyName name) override;
  void pack_property_atom(int index, double *buf, int nvalues, int groupbit) override;

 private:
  double *rho, *drho, *esph, *desph, *cv;
  double **vest;
};

LAMMPS_NS::AtomVec *create_atom_vec_sph(LAMMPS_NS::LAMMPS *lmp);

}    // namespace dmp

#endif
