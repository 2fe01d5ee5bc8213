// lammps-dmp: plumbing of fix sph/fullstationary.
#include "fix_sph_fullstationary.h"

#include "dmp_shim.h"
#include "fix_sph.h"

#include "atom.h"
#include "error.h"
#include "group.h"
#include "modify.h"

#include <mpi.h>
#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

namespace {
// by the class, not the style's name, so that an alias (meso/...) or a renamed style is the same
bool is_fullstationary(const Fix *f)
{
  return dynamic_cast<const FixSPHFullStationary *>(f) != nullptr;
}

// fixes that change rho or esph without being time integrators
bool is_sph_stationary(const Fix *f)
{
  const auto *sph = dynamic_cast<const FixSPH *>(f);
  return sph && sph->is_stationary();
}
}    // namespace

FixSPHFullStationary::FixSPHFullStationary(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  require_no_args_after_group(lmp, "fix", narg, arg);
  require_sph_atom_style(lmp, style_label("fix", arg), SPH_RHO | SPH_ESPH | SPH_VEST);
}

// A group member that another fix moves or heats would not stay put: refuse it, naming the
// fix. Then vest = v, so the pair styles see the walls' own velocity.
void FixSPHFullStationary::init()
{
  int *mask = atom->mask;
  int nlocal = atom->nlocal;
  for (int k = 0; k < modify->nfix; k++) {
    Fix *f = modify->fix[k];
    if (f == this || !(f->time_integrate || is_sph_stationary(f))) continue;
    int mine = 0, all = 0;
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & groupbit) && (mask[i] & f->groupbit)) mine++;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_SUM, world);
    if (all)
      error->all(FLERR, std::string("fix ") + style + ": " + std::to_string(all) + " atoms of group " +
                            group->names[igroup] + " are also integrated by fix " + f->id + " (" + f->style +
                            "); give that fix a group without them");
  }
  double **v = atom->v, **vest = atom->vest;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit)
      for (int d = 0; d < 3; d++) vest[i][d] = v[i][d];
}

Fix *dmp::create_fix_sph_fullstationary(LAMMPS *lmp, int narg, char **arg)
{
  return new FixSPHFullStationary(lmp, narg, arg);
}

int dmp::fullstationary_groupbits(LAMMPS *lmp)
{
  int bits = 0;
  for (int k = 0; k < lmp->modify->nfix; k++)
    if (is_fullstationary(lmp->modify->fix[k])) bits |= lmp->modify->fix[k]->groupbit;
  return bits;
}
