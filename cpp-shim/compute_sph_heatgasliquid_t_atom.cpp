// lammps-dmp: plumbing of compute sph/heatgasliquid/t/atom; the temperature laws are
// rust/sph/heatgasliquid.rs (rust/sph/heatgasliquid/temperature.rs for this compute).
#include "compute_sph_heatgasliquid_t_atom.h"

#include "dmp_shim.h"
#include "pair_sph_heatgasliquid.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair.h"
#include "update.h"

#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

static const char *const LABEL = "compute sph/heatgasliquid/t/atom";

namespace {
// the Rust core of a PairSPHHeatGasLiquid, reached as a derived class may reach a protected
// member (through a member pointer), so that the pair style's files need no accessor
struct CoreOf : PairSPHHeatGasLiquid {
  static DmpHeatGasLiquid *of(PairSPHHeatGasLiquid *p) { return p->*(&CoreOf::core); }
};
}    // namespace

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

// the sph/heatgasliquid style in use (alone or as a hybrid sub-style), looked up at every use:
// the deck may have replaced the pair style since the last run
DmpHeatGasLiquid *ComputeSPHHeatGasLiquidTAtom::heatgasliquid_core()
{
  auto *pair = dynamic_cast<PairSPHHeatGasLiquid *>(force->pair_match("sph/heatgasliquid", 0));
  if (!pair)
    error->all(FLERR, std::string(LABEL) + " requires pair_style sph/heatgasliquid (alone, or once in pair_style " +
                          "hybrid), whose temperature laws it uses");
  return CoreOf::of(pair);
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
  DmpHeatGasLiquid *core = heatgasliquid_core();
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
