// lammps-dmp: plumbing of compute sph/nasg/atom; the values come from the pair style's
// equation of state (rust/sph/force.rs, rust/sph/nasgliquid.rs).
#include "compute_sph_nasg_atom.h"

#include "dmp_shim.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

static const char *const LABEL = "compute sph/nasg/atom";

ComputeSPHNasgAtom::ComputeSPHNasgAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), values(nullptr)
{
  require_no_args_after_group(lmp, "compute", narg, arg);
  require_sph_atom_style(lmp, LABEL, SPH_RHO | SPH_ESPH);
  peratom_flag = 1;
  size_peratom_cols = 2;
}

ComputeSPHNasgAtom::~ComputeSPHNasgAtom()
{
  memory->destroy(values);
}

// the Rust core of the pair style in use whose equation of state has a temperature
DmpPair *ComputeSPHNasgAtom::nasg_pair()
{
  return pair_serving(lmp, LABEL, DmpPairCompute_NasgAtom, "coefficients");
}

void ComputeSPHNasgAtom::init()
{
  nasg_pair();
  require_per_type_masses(lmp, LABEL);
}

void ComputeSPHNasgAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  grow_per_atom(this, lmp, nmax, values, 2, "sph/nasg/atom:values");
  DmpPair *core = nasg_pair();
  DmpError err;
  if (!dmp_compute_nasg_atom(core, atom->nlocal, atom->mask, groupbit, atom->type, atom->rho, atom->esph, atom->mass,
                             atom->ntypes, first(values), &err))
    error->one(FLERR, err.text);
}

double ComputeSPHNasgAtom::memory_usage()
{
  return 2.0 * nmax * sizeof(double);
}

Compute *dmp::create_compute_sph_nasg_atom(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeSPHNasgAtom(lmp, narg, arg);
}
