// lammps-dmp: plumbing of compute sph/heatgasliquid/t/atom; the temperature laws are
// rust/sph/heatgasliquid.rs (rust/sph/heatgasliquid/temperature.rs for this compute), reached
// through the pair style's core.
#include "compute_sph_heatgasliquid_t_atom.h"

#include "dmp_shim.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

static const char *const LABEL = "compute sph/heatgasliquid/t/atom";

ComputeSPHHeatGasLiquidTAtom::ComputeSPHHeatGasLiquidTAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), temperature(nullptr)
{
  require_no_args_after_group(lmp, "compute", narg, arg);
  require_sph_atom_style(lmp, LABEL, SPH_ESPH);
  peratom_flag = 1;
  size_peratom_cols = 0;
}

ComputeSPHHeatGasLiquidTAtom::~ComputeSPHHeatGasLiquidTAtom()
{
  memory->destroy(temperature);
}

// the Rust core of the pair style in use whose temperature laws the compute reports
DmpPair *ComputeSPHHeatGasLiquidTAtom::heatgasliquid_core()
{
  return pair_serving(lmp, LABEL, DmpPairCompute_HeatGasLiquidTAtom, "temperature laws");
}

void ComputeSPHHeatGasLiquidTAtom::init()
{
  heatgasliquid_core();
  require_per_type_masses(lmp, LABEL);
}

void ComputeSPHHeatGasLiquidTAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  grow_per_atom(this, lmp, nmax, temperature, "sph/heatgasliquid/t/atom:temperature");
  DmpPair *core = heatgasliquid_core();
  DmpError err;
  if (!dmp_compute_heatgasliquid_t_atom(core, atom->nlocal, atom->mask, groupbit, atom->type, atom->esph, atom->mass,
                                        atom->ntypes, temperature, &err))
    error->one(FLERR, err.text);
}

double ComputeSPHHeatGasLiquidTAtom::memory_usage()
{
  return (double) nmax * sizeof(double);
}

Compute *dmp::create_compute_sph_heatgasliquid_t_atom(LAMMPS *lmp, int narg, char **arg)
{
  return new ComputeSPHHeatGasLiquidTAtom(lmp, narg, arg);
}
