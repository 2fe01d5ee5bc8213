// lammps-dmp: plumbing of fix sph and fix sph/stationary; the integrators are rust/integrate.rs.
#include "fix_sph.h"

#include "dmp_shim.h"
#include "lammps_compat.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <mpi.h>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace dmp;

FixSPH::FixSPH(LAMMPS *lmp, int narg, char **arg, bool stationary_) :
    Fix(lmp, narg, arg), stationary(stationary_), warned_twice(false), dtv(0.0), dtf(0.0)
{
  require_no_args_after_group(lmp, "fix", narg, arg);
  require_sph_atom_style(lmp, style_label("fix", arg), SPH_RHO | SPH_ESPH | (stationary ? 0 : SPH_VEST));
  time_integrate = stationary ? 0 : 1;
  comm_forward = 3;    // vest
}

int FixSPH::setmask()
{
  int mask = INITIAL_INTEGRATE | FINAL_INTEGRATE;
  if (!stationary) mask |= PRE_FORCE;
  return mask;
}

void FixSPH::init()
{
  reset_dt();
  warn_integrated_twice();
}

// fix sph and fix sph/stationary both advance rho and esph: an atom in the groups of two of them
// advances twice a step. LAMMPS' own check counts only fixes that move atoms (time_integrate),
// which sph/stationary does not; the first of the package's integrators checks every pair, once.
void FixSPH::warn_integrated_twice()
{
  std::vector<FixSPH *> all;
  for (int k = 0; k < modify->nfix; k++)
    if (auto *f = dynamic_cast<FixSPH *>(modify->fix[k])) all.push_back(f);
  if (all.empty() || all[0] != this || warned_twice) return;
  int *mask = atom->mask;
  for (size_t a = 0; a < all.size(); a++)
    for (size_t b = a + 1; b < all.size(); b++) {
      int mine = 0, total = 0;
      for (int i = 0; i < atom->nlocal; i++)
        if ((mask[i] & all[a]->groupbit) && (mask[i] & all[b]->groupbit)) mine++;
      MPI_Allreduce(&mine, &total, 1, MPI_INT, MPI_SUM, world);
      if (!total) continue;
      warned_twice = true;
      if (comm->me == 0)
        error->warning(FLERR, std::string("fix ") + all[b]->id + " (" + all[b]->style + ") and fix " + all[a]->id +
                                  " (" + all[a]->style + ") both integrate rho and esph: " + std::to_string(total) +
                                  " atoms are in both groups, so their rho and esph advance twice per step; "
                                  "give one of the fixes a group without them");
    }
}

void FixSPH::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

void FixSPH::stage(DmpFixStage which)
{
  bool first_half = which == DmpFixStage_Initial || which == DmpFixStage_StationaryInitial;
  // a rank whose check of the last step failed, and is not yet reported (the ranks settle it
  // with the next force evaluation's check), leaves its atoms where they are: they may be
  // non-finite or carried out of their neighbours' reach
  if (first_half && check_failed_here(lmp)) return;
  int nlocal = atom->nlocal;
  if (igroup == atom->firstgroup) nlocal = atom->nfirst;
  DmpIntegrate view = integrate_view(atom, nlocal, groupbit, dtf, dtv, 0.5 * dtv);
  view.ntimestep = update->ntimestep;
  // an atom that would move farther than the neighbour cutoff in one step has blown up: its
  // pairs would be missed and LAMMPS would end in "Lost atoms" (without a pair style there are
  // no pairs to miss, and the cutoff is only the skin: no limit)
  view.max_move = force->pair ? neighbor->cutneighmax : 0.0;
  DmpError err;
  bool ok = dmp_fix_sph(which, &view, &err);
  // the first half steps check nothing (their inputs were checked the stage before)
  if (first_half) {
    if (!ok) error->one(FLERR, err.text);
    return;
  }
  // the second half steps' checks wait for the package's next collective (no wait of their
  // own, on several ranks), the setup's are settled at once
  if (which == DmpFixStage_Final || which == DmpFixStage_StationaryHalf)
    check_outcome_batched(lmp, ok, err);
  else
    error_all_if_any(lmp, ok, err);
}

// Before the first force evaluation vest = v, on the ghost copies too: otherwise ghosts keep
// the vest that borders() sent before it was set, and the first step depends on the domain
// decomposition (upstream's fix sph does not send it).
void FixSPH::setup_pre_force(int)
{
  if (stationary) return;
  stage(DmpFixStage_Setup);
  compat::forward_comm(comm, this);
}

// After the setup force evaluation: a NaN or infinity in the force or rates is reported now,
// at step 0 of the run, not by the first step that integrates it. A pair style's own error
// of that evaluation comes first: it names the atom the NaN came from.
void FixSPH::setup(int)
{
  settle_deferred_checks(lmp);
  stage(stationary ? DmpFixStage_CheckStationary : DmpFixStage_CheckMoving);
}

int FixSPH::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  return dmp_pack(n, list, first(atom->vest), 3, atom->nlocal + atom->nghost, buf);
}

void FixSPH::unpack_forward_comm(int n, int first_atom, double *buf)
{
  if (dmp_unpack(n, first_atom, buf, 3, first(atom->vest)) < 0)
    error->one(FLERR, "fix sph: lammps-dmp internal error: forward communication of vest without vest");
}

void FixSPH::initial_integrate(int)
{
  stage(stationary ? DmpFixStage_StationaryInitial : DmpFixStage_Initial);
}

void FixSPH::final_integrate()
{
  stage(stationary ? DmpFixStage_StationaryHalf : DmpFixStage_Final);
}

Fix *dmp::create_fix_sph(LAMMPS *lmp, int narg, char **arg)
{
  return new FixSPH(lmp, narg, arg, false);
}

Fix *dmp::create_fix_sph_stationary(LAMMPS *lmp, int narg, char **arg)
{
  return new FixSPH(lmp, narg, arg, true);
}
