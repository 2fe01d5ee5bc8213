// lammps-dmp: atom_style sph. AtomVec of this LAMMPS version packs, communicates and reads
// the fields named below generically; this class only names them and sets their defaults.
#include "atom_vec_sph.h"

#include "lammps_compat.h"

#include "atom.h"
#include "error.h"

#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

AtomVecSPH::AtomVecSPH(LAMMPS *lmp) :
    AtomVec(lmp), rho(nullptr), drho(nullptr), esph(nullptr), desph(nullptr), cv(nullptr), vest(nullptr)
{
  molecular = Atom::ATOMIC;
  mass_type = PER_TYPE;
  forceclearflag = 1;    // drho and desph are rates, cleared with the forces

  atom->rho_flag = 1;
  atom->esph_flag = 1;
  atom->cv_flag = 1;
  atom->vest_flag = 1;

  // what each AtomVec operation carries besides the defaults (id, type, x, v, f, ...):
  // ghosts need the state the pair loops read, owners get back the rates ghosts received
  compat::set_fields(fields_grow, "rho drho esph desph cv vest");
  compat::set_fields(fields_copy, "rho drho esph desph cv vest");
  compat::set_fields(fields_comm, "rho esph vest");
  compat::set_fields(fields_comm_vel, "rho esph vest");
  compat::set_fields(fields_reverse, "drho desph");
  compat::set_fields(fields_border, "rho esph cv vest");
  compat::set_fields(fields_border_vel, "rho esph cv vest");
  compat::set_fields(fields_exchange, "rho esph cv vest");
  compat::set_fields(fields_restart, "rho esph cv vest");
  compat::set_fields(fields_create, "rho esph cv vest desph drho");
  // data file "Atoms" line: atom-ID atom-type rho esph cv x y z
  compat::set_fields(fields_data_atom, "id type rho esph cv x");
  compat::set_fields(fields_data_vel, "id v");

  setup_fields();
}

// AtomVec's own check says only "Invalid atom_style command"
void AtomVecSPH::process_args(int narg, char **)
{
  if (narg)
    error->all(FLERR, "atom_style sph: expects no arguments, got " + std::to_string(narg));
}

void AtomVecSPH::grow_pointers()
{
  rho = atom->rho;
  drho = atom->drho;
  esph = atom->esph;
  desph = atom->desph;
  cv = atom->cv;
  vest = atom->vest;
}

void AtomVecSPH::force_clear(int n, size_t nbytes)
{
  memset(&drho[n], 0, nbytes);
  memset(&desph[n], 0, nbytes);
}

void AtomVecSPH::create_atom_post(int i)
{
  cv[i] = 1.0;
}

void AtomVecSPH::data_atom_post(int i)
{
  vest[i][0] = vest[i][1] = vest[i][2] = 0.0;
  drho[i] = 0.0;
  desph[i] = 0.0;
}

// names usable in compute property/atom (and so in dumps)
static const char *const property_names[] = {"rho", "drho", "esph", "desph", "cv"};

int AtomVecSPH::property_atom(compat::PropertyName name)
{
  for (int k = 0; k < 5; k++)
    if (strcmp(compat::c_str(name), property_names[k]) == 0) return k;
  return -1;
}

void AtomVecSPH::pack_property_atom(int index, double *buf, int nvalues, int groupbit)
{
  double *src[] = {rho, drho, esph, desph, cv};
  if (index < 0 || index > 4) return;
  double *field = src[index];
  int *mask = atom->mask;
  int nlocal = atom->nlocal;
  for (int i = 0, n = 0; i < nlocal; i++, n += nvalues) buf[n] = (mask[i] & groupbit) ? field[i] : 0.0;
}

AtomVec *dmp::create_atom_vec_sph(LAMMPS *lmp)
{
  return new AtomVecSPH(lmp);
}
