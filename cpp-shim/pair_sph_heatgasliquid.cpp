// lammps-dmp: plumbing of pair_style sph/heatgasliquid; the physics is rust/sph/heatgasliquid.rs.
#include "pair_sph_heatgasliquid.h"

#include "dmp_shim.h"
#include "lammps_compat.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

#include <mpi.h>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace dmp;

namespace {
const char *const NAME = "pair_style sph/heatgasliquid";
}

Pair *dmp::create_pair_sph_heatgasliquid(LAMMPS *lmp)
{
  return new PairSPHHeatGasLiquid(lmp);
}

PairSPHHeatGasLiquid::PairSPHHeatGasLiquid(LAMMPS *lmp) : Pair(lmp), core(dmp_heatgasliquid_new())
{
  restartinfo = 0;    // like the other SPH styles: coefficients are not stored in restart files
  single_enable = 0;
}

PairSPHHeatGasLiquid::~PairSPHHeatGasLiquid()
{
  dmp_heatgasliquid_free(core);
  free_pair_arrays(this, lmp);
}

void PairSPHHeatGasLiquid::settings(int narg, char **arg)
{
  // pair_style may come before the box: the type ranges are then checked at pair_coeff
  DmpError err;
  check_outcome(lmp, dmp_heatgasliquid_settings(core, domain->box_exist ? atom->ntypes : 0, narg, arg, &err), err);
}

void PairSPHHeatGasLiquid::coeff(int narg, char **arg)
{
  if (!allocated) allocate_pair_arrays(this, lmp);
  DmpError err;
  check_outcome(lmp, dmp_heatgasliquid_coeff(core, atom->ntypes, narg, arg, setflag[0], &err), err);
}

void PairSPHHeatGasLiquid::init_style()
{
  require_sph_atom_style(lmp, NAME, SPH_RHO | SPH_ESPH);
  require_per_type_masses(lmp, NAME);
  DmpError err;
  check_outcome(lmp, dmp_heatgasliquid_init(core, &err), err);
  compat::request_neighbor_list(this, neighbor, instance_me);
  require_deferred_checks(lmp);
  check_timestep();
}

// warn (once, from rank 0) when the time step exceeds the explicit-diffusion estimate, which
// needs the smallest density of each type over all ranks
void PairSPHHeatGasLiquid::check_timestep()
{
  if (time_step_is_adaptive(lmp)) return;
  int n1 = atom->ntypes + 1;
  std::vector<double> local(n1), global(n1);
  DmpAtoms a = atoms_view(atom);
  DmpError err, warning;
  check_outcome(lmp, dmp_heatgasliquid_rho_min(core, &a, local.data(), &err), err, false);
  MPI_Allreduce(local.data(), global.data(), n1, MPI_DOUBLE, MPI_MIN, world);
  int warned = dmp_heatgasliquid_dt_check(core, atom->ntypes, global.data(), atom->mass, update->dt,
                                          domain->dimension, &warning, &err);
  report_dt_check(lmp, warned, warning, err);
}

double PairSPHHeatGasLiquid::init_one(int i, int j)
{
  DmpError err;
  double cut = 0.0;
  check_outcome(lmp, dmp_heatgasliquid_init_one(core, i, j, &cut, &err), err);
  return cut;
}

void PairSPHHeatGasLiquid::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);    // a heat style: no forces, no energy or virial to tally
  DmpAtoms a = atoms_view(atom);
  DmpNeighList l = neigh_view(list);
  DmpError err;
  bool ok = dmp_heatgasliquid_compute(core, &a, &l, cutsq[0], domain->dimension, force->newton_pair, &err);
  check_outcome_deferred(lmp, ok, err);    // the ranks agree where they wait for each other anyway
}
