// lammps-dmp: plumbing of the per-atom SPH computes; the values come from rust/integrate.rs.
#include "compute_sph_atom.h"

#include "dmp_shim.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

ComputeSPHAtom::ComputeSPHAtom(LAMMPS *lmp, int narg, char **arg, DmpAtomQuantity which_) :
    Compute(lmp, narg, arg), which(which_), nmax(0), values(nullptr)
{
  require_no_args_after_group(lmp, "compute", narg, arg);
  int fields = (which == DmpAtomQuantity_Density) ? SPH_RHO : (which == DmpAtomQuantity_Energy) ? SPH_ESPH : SPH_ESPH | SPH_CV;
  require_sph_atom_style(lmp, style_label("compute", arg), fields);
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
  grow_per_atom(this, lmp, nmax, values, "sph/atom:values");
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
  return new ComputeSPHAtom(lmp, narg, arg, DmpAtomQuantity_Density);
}
Compute *dmp::create_compute_sph_e_atom(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeSPHAtom(lmp, narg, arg, DmpAtomQuantity_Energy);
}
Compute *dmp::create_compute_sph_t_atom(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeSPHAtom(lmp, narg, arg, DmpAtomQuantity_Temperature);
}
