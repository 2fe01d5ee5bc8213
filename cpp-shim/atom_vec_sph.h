// lammps-dmp: atom_style sph (alias meso): point particles with per-type mass and the SPH
// per-atom fields rho, drho, esph, desph, cv, vest that LAMMPS' core Atom class carries.
#ifndef DMP_ATOM_VEC_SPH_H
#define DMP_ATOM_VEC_SPH_H

#include "atom_vec.h"
#include "command.h"
#include "lammps_compat.h"

#include <array>
#include <string>
#include <vector>

namespace dmp {

class AtomVecSPH : public LAMMPS_NS::AtomVec {
 public:
  AtomVecSPH(LAMMPS_NS::LAMMPS *lmp);
  void process_args(int narg, char **arg) override;
  void grow_pointers() override;
  void force_clear(int n, size_t nbytes) override;
  void create_atom_post(int i) override;
  void data_atom_post(int i) override;
  void unpack_restart_init(int i) override;
  void init() override;
  int property_atom(compat::PropertyName name) override;
  void pack_property_atom(int index, double *buf, int nvalues, int groupbit) override;

 private:
  double *rho, *drho, *esph, *desph, *cv;
  double **vest;

  // Atoms read from a file since the last init: read_restart (unpack_restart_init) and
  // read_data (data_atom_post) mark them, the next init checks them on every rank before
  // anything is binned (see check_read_atoms).
  int read_from;              // the lowest local index read since the last init; -1: none
  std::string read_source;    // "read_restart FILE" or "read_data FILE", for the message
  void mark_read(int i, const char *command);
  // bonds of restart atoms to a partner ID beyond the file's atom count: hidden from LAMMPS'
  // special-list build at read_restart (which indexes its atom map by that ID) until the check
  // has found every partner; {atom ID, bond type, partner ID}
  std::vector<std::array<long long, 3>> held_bonds;
  std::string check_held_bonds();

 public:
  void check_read_atoms();
};

// The check of atoms read from a file (AtomVecSPH::check_read_atoms), for styles whose init
// runs before the atom style's (bond_style kv); nothing unless the atom style is or holds sph.
void check_read_atoms(LAMMPS_NS::LAMMPS *lmp);

LAMMPS_NS::AtomVec *create_atom_vec_sph(LAMMPS_NS::LAMMPS *lmp);

// LAMMPS' read_restart followed by check_read_atoms: registered in place of read_restart
LAMMPS_NS::Command *create_read_restart_checked(LAMMPS_NS::LAMMPS *lmp);

}    // namespace dmp

#endif
