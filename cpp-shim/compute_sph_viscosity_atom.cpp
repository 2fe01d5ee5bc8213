// lammps-dmp: plumbing of compute sph/viscosity/atom; the laws are rust/sph/viscosity.rs.
#include "compute_sph_viscosity_atom.h"

#include "dmp_shim.h"
#include "viscosity_command.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

ComputeSPHViscosityAtom::ComputeSPHViscosityAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), values(nullptr)
{
  require_no_args_after_group(lmp, "compute", narg, arg);
  require_sph_atom_style(lmp, "compute sph/viscosity/atom", SPH_ESPH | SPH_CV);
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputeSPHViscosityAtom::~ComputeSPHViscosityAtom()
{
  memory->destroy(values);
}

void ComputeSPHViscosityAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  grow_per_atom(this, lmp, nmax, values, "sph/viscosity/atom:values");
  DmpError err;
  if (!dmp_viscosity_atom(viscosity_rules(lmp), atom->ntypes, atom->nlocal, atom->mask, groupbit, atom->type,
                          atom->esph, atom->cv, atom->tag, values, &err))
    error->one(FLERR, err.text);
}

double ComputeSPHViscosityAtom::memory_usage()
{
  return (double) nmax * sizeof(double);
}

Compute *dmp::create_compute_sph_viscosity_atom(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeSPHViscosityAtom(lmp, narg, arg);
}
