// lammps-dmp: plumbing of sph/rhosum: a half neighbour list, the sums of pairs with a ghost
// added to its owner (newton on), and the new densities of the owned atoms sent to their
// ghost copies.
#include "pair_sph_rhosum.h"

#include "dmp_shim.h"
#include "lammps_compat.h"
#include "fix_sph_fullstationary.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include <algorithm>

using namespace LAMMPS_NS;
using namespace dmp;

PairSPHRhoSum::PairSPHRhoSum(LAMMPS *lmp) : PairSPH(lmp, RHOSUM, "pair_style sph/rhosum"), frozen(0)
{
  comm_forward = 1;
  comm_reverse = 1;
}

void PairSPHRhoSum::init_style()
{
  if (!atom->rho_flag) error->all(FLERR, std::string(name) + " requires atom_style sph (or hybrid with sph): the atom style has no rho");
  if (!atom->mass) error->all(FLERR, std::string(name) + " requires per-type masses");
  DmpError err;
  check(dmp_pair_init(core, nullptr, &err), err);
  frozen = fullstationary_groupbits(lmp);
  compat::request_neighbor_list(this, neighbor, instance_me);
}

void PairSPHRhoSum::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  DmpAtoms a = atoms_view(atom);
  DmpNeighList l = neigh_view(list);
  DmpError err;
  int newton = force->newton_pair;
  int did = dmp_pair_rho_sum(core, &a, &l, cutsq[0], domain->dimension, newton, update->ntimestep, atom->mask,
                             frozen, &err);
  check(did >= 0, err, false);
  if (!did) return;
  if (newton) compat::reverse_comm(comm, this);
  compat::forward_comm(comm, this);
}

int PairSPHRhoSum::pack_reverse_comm(int n, int first, double *buf)
{
  std::copy(atom->rho + first, atom->rho + first + n, buf);
  return n;
}

void PairSPHRhoSum::unpack_reverse_comm(int n, int *list, double *buf)
{
  if (dmp_unpack_add(n, list, buf, 1, atom->nlocal + atom->nghost, atom->rho) < 0)
    error->one(FLERR, std::string(name) + ": lammps-dmp internal error: reverse communication to an atom index out of range");
}

int PairSPHRhoSum::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  return dmp_pack(n, list, atom->rho, 1, atom->nlocal + atom->nghost, buf);
}

void PairSPHRhoSum::unpack_forward_comm(int n, int first, double *buf)
{
  dmp_unpack(n, first, buf, 1, atom->rho);
}
