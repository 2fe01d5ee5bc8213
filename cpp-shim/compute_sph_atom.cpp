// lammps-dmp: plumbing of the per-atom SPH computes; the values come from rust/integrate.rs.
#include "compute_sph_atom.h"

#include "dmp_core.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

ComputeSPHAtom::ComputeSPHAtom(LAMMPS *lmp, int narg, char **arg, int which_) :
    Compute(lmp, narg, arg), which(which_), nmax(0), values(nullptr)
{
  std::string label = std::string("compute ") + arg[2];
  if (narg != 3)
    error->all(FLERR, label + ": expects no arguments after the group (compute ID group " + arg[2] +
                          "), got " + std::to_string(narg - 3));
  bool ok = (which == 0) ? atom->rho_flag : (which == 1) ? atom->esph_flag : (atom->esph_flag && atom->cv_flag);
  if (!ok)
    error->all(FLERR, label + " requires atom_style sph (or hybrid with sph): the atom style has no " +
                          ((which == 0) ? "rho" : (which == 1) ? "esph" : "esph and cv"));
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputeSPHAtom::~ComputeSPHAtom()
{
  memory->destroy(values);
}

void ComputeSPHAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(values);
    nmax = atom->nmax;
    memory->create(values, nmax, "sph/atom:values");
    vector_atom = values;
  }
  DmpError err;
  if (!dmp_compute_sph_atom(which, atom->nlocal, atom->mask, groupbit, atom->rho, atom->esph, atom->cv,
                            values, &err))
    error->one(FLERR, err.text);
}

double ComputeSPHAtom::memory_usage()
{
  return (double) nmax * sizeof(double);
}

Compute *dmp::create_compute_sph_rho_atom(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeSPHAtom(lmp, narg, arg, 0);
}
Compute *dmp::create_compute_sph_e_atom(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeSPHAtom(lmp, narg, arg, 1);
}
Compute *dmp::create_compute_sph_t_atom(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeSPHAtom(lmp, narg, arg, 2);
}
