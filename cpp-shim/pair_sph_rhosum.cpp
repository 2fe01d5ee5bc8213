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
#include "pair_hybrid.h"
#include "update.h"

#include <algorithm>

using namespace LAMMPS_NS;
using namespace dmp;

PairSPHRhoSum::PairSPHRhoSum(LAMMPS *lmp) : PairSPH(lmp, DmpPairKind_RhoSum), frozen(0), warned_order(false)
{
  comm_forward = 1;
  comm_reverse = 1;
}

void PairSPHRhoSum::init_style()
{
  require_needs();
  DmpError err;
  check_outcome(lmp, dmp_pair_init(core, nullptr, &err), err);
  frozen = fullstationary_groupbits(lmp);
  compat::request_neighbor_list(this, neighbor, instance_me);
  warn_if_listed_late();
}

// pair_style hybrid computes its sub-styles in the order they are listed: an SPH style listed
// before sph/rhosum reads the densities of the previous step. Say so, once.
void PairSPHRhoSum::warn_if_listed_late()
{
  if (!dynamic_cast<PairHybrid *>(force->pair) || warned_order || comm->me != 0) return;
  for (const PairInUse &s : pair_styles_in_use(lmp)) {
    Pair *p = s.pair;
    if (p == this) return;
    bool reads_rho = dynamic_cast<PairSPH *>(p) && !dynamic_cast<PairSPHRhoSum *>(p);
    if (!reads_rho) continue;
    const std::string &other = s.keyword;
    error->warning(FLERR, std::string(name) + " is listed after " + other + " in pair_style " + force->pair_style +
                              ", which computes its sub-styles in order: " + other +
                              " uses the densities of the previous step; list sph/rhosum first");
    warned_order = true;
    return;
  }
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
  check_outcome(lmp, did >= 0, err, false);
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
  if (dmp_unpack(n, first, buf, 1, atom->rho) < 0)
    error->one(FLERR, std::string(name) + ": lammps-dmp internal error: forward communication of rho without rho");
}
