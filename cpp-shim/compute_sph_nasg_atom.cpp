// lammps-dmp: plumbing of compute sph/nasg/atom; the values come from rust/sph/pair.rs.
#include "compute_sph_nasg_atom.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair.h"
#include "update.h"

#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

static const char *const LABEL = "compute sph/nasg/atom";

ComputeSPHNasgAtom::ComputeSPHNasgAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), values(nullptr)
{
  if (narg != 3)
    error->all(FLERR, std::string(LABEL) + ": expects no arguments after the group (compute ID group " +
                          arg[2] + "), got " + std::to_string(narg - 3));
  if (!atom->rho_flag || !atom->esph_flag)
    error->all(FLERR, std::string(LABEL) + " requires atom_style sph (or hybrid with sph): the atom style has no " +
                          (atom->rho_flag ? "esph" : atom->esph_flag ? "rho" : "rho esph"));
  peratom_flag = 1;
  size_peratom_cols = 2;
}

ComputeSPHNasgAtom::~ComputeSPHNasgAtom()
{
  memory->destroy(values);
}

// the Rust core of the sph/nasgliquid style in use (alone or as a hybrid sub-style), looked up
// at every use: the deck may have replaced the pair style since the last run
DmpPair *ComputeSPHNasgAtom::nasg_pair()
{
  Pair *pair = force->pair_match("sph/nasgliquid", 0);
  int dim = 0;
  void *core = pair ? pair->extract("dmp_pair", dim) : nullptr;
  if (!core)
    error->all(FLERR, std::string(LABEL) + " requires pair_style sph/nasgliquid (alone, or once in pair_style hybrid), " +
                          "whose coefficients it uses");
  return static_cast<DmpPair *>(core);
}

void ComputeSPHNasgAtom::init()
{
  nasg_pair();
  if (!atom->mass) error->all(FLERR, std::string(LABEL) + " requires per-type masses");
}

void ComputeSPHNasgAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(values);
    nmax = atom->nmax;
    memory->create(values, nmax, 2, "sph/nasg/atom:values");
    array_atom = values;
  }
  DmpPair *core = nasg_pair();
  DmpError err;
  if (!dmp_compute_nasg_atom(core, atom->nlocal, atom->mask, groupbit, atom->type, atom->rho, atom->esph, atom->mass,
                             atom->ntypes, values ? values[0] : nullptr, &err))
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
