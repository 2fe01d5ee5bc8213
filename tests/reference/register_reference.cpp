// Test infrastructure for lammps-dmp (not part of the plugin).
//
// Preloaded into the stock /usr/bin/lmp together with the upstream SPH sources,
// which build-reference.sh compiles from Debian's source package at test time.
// This file only wires those classes into the style registries of the running
// LAMMPS instance, so that decks can use the upstream ("reference") SPH styles.
//
// Mechanism: /usr/bin/lmp calls LAMMPS_NS::Input::file() through the PLT. We
// define that symbol here; our definition registers the styles and then
// forwards to the real definition in liblammps (found with RTLD_NEXT).

#include "lammps.h"
#include "atom.h"
#include "force.h"
#include "input.h"
#include "modify.h"

#include "atom_vec_sph.h"
#include "compute_sph_e_atom.h"
#include "compute_sph_rho_atom.h"
#include "compute_sph_t_atom.h"
#include "fix_sph.h"
#include "fix_sph_stationary.h"
#include "pair_sph_heatconduction.h"
#include "pair_sph_idealgas.h"
#include "pair_sph_lj.h"
#include "pair_sph_rhosum.h"
#include "pair_sph_taitwater.h"
#include "pair_sph_taitwater_morris.h"

#include <dlfcn.h>
#include <cstdio>
#include <cstdlib>

using namespace LAMMPS_NS;

namespace {

template <class T> AtomVec *make_avec(LAMMPS *lmp) { return new T(lmp); }
template <class T> Pair *make_pair(LAMMPS *lmp) { return new T(lmp); }
template <class T> Fix *make_fix(LAMMPS *lmp, int narg, char **arg) { return new T(lmp, narg, arg); }
template <class T> Compute *make_compute(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}

void register_reference_styles(LAMMPS *lmp)
{
  // Idempotent per instance: the maps belong to the instance, so a marker
  // entry tells whether this instance was already wired up (robust even if a
  // later instance reuses the address of a deleted one).
  if (lmp->force->pair_map->count("sph/taitwater")) return;

  Atom::AtomVecCreatorMap &avec = *lmp->atom->avec_map;
  avec["sph"] = &make_avec<AtomVecSPH>;
  avec["meso"] = &make_avec<AtomVecSPH>;

  Modify::FixCreatorMap &fix = *lmp->modify->fix_map;
  fix["sph"] = &make_fix<FixSPH>;
  fix["sph/stationary"] = &make_fix<FixSPHStationary>;
  fix["meso"] = &make_fix<FixSPH>;
  fix["meso/stationary"] = &make_fix<FixSPHStationary>;

  Force::PairCreatorMap &pair = *lmp->force->pair_map;
  pair["sph/taitwater"] = &make_pair<PairSPHTaitwater>;
  pair["sph/taitwater/morris"] = &make_pair<PairSPHTaitwaterMorris>;
  pair["sph/idealgas"] = &make_pair<PairSPHIdealGas>;
  pair["sph/lj"] = &make_pair<PairSPHLJ>;
  pair["sph/rhosum"] = &make_pair<PairSPHRhoSum>;
  pair["sph/heatconduction"] = &make_pair<PairSPHHeatConduction>;

  Modify::ComputeCreatorMap &compute = *lmp->modify->compute_map;
  compute["sph/rho/atom"] = &make_compute<ComputeSPHRhoAtom>;
  compute["sph/e/atom"] = &make_compute<ComputeSPHEAtom>;
  compute["sph/t/atom"] = &make_compute<ComputeSPHTAtom>;
  compute["meso/rho/atom"] = &make_compute<ComputeSPHRhoAtom>;
  compute["meso/e/atom"] = &make_compute<ComputeSPHEAtom>;
  compute["meso/t/atom"] = &make_compute<ComputeSPHTAtom>;
}

typedef void (*InputFileFn)(Input *);

InputFileFn real_input_file()
{
  static InputFileFn fn = nullptr;
  if (!fn) {
    fn = reinterpret_cast<InputFileFn>(dlsym(RTLD_NEXT, "_ZN9LAMMPS_NS5Input4fileEv"));
    if (!fn) {
      fprintf(stderr, "lammps-dmp reference: cannot find the real LAMMPS_NS::Input::file(): %s\n",
              dlerror());
      abort();
    }
  }
  return fn;
}

}    // namespace

// Interposes on the definition in liblammps.so.0. Being a member of Input, it
// can read the protected Pointers::lmp directly.
void LAMMPS_NS::Input::file()
{
  register_reference_styles(lmp);
  real_input_file()(this);
}
