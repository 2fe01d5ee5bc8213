// lammps-dmp: the one registration file of the plugin library. Three ways in:
//  - lammpsplugin_init (LAMMPS' plugin API; `plugin load`),
//  - LAMMPS::create(), Input::file() and Atom's constructors interposed when the library is
//    preloaded into the stock lmp (bin/lmp-dmp) or loaded before liblammps (Python):
//    create() runs at construction and at every `clear`; file() is the fallback should a
//    LAMMPS build bind create() internally; a new Atom (`replicate`) gets the atom styles,
//  - dmp_register(LAMMPS*) for Python and other library users.
// All three end in the same table of styles.
#include "atom_vec_sph.h"
#include "bond_kv.h"
#include "compute_sph_atom.h"
#include "compute_sph_heatgasliquid_t_atom.h"
#include "compute_sph_nasg_atom.h"
#include "compute_sph_viscosity_atom.h"
#include "dmp_shim.h"
#include "fix_sph.h"
#include "fix_sph_fullstationary.h"
#include "pair_sph.h"
#include "pair_sph_heatgasliquid.h"
#include "pair_sph_rhosum.h"
#include "plugin_command.h"
#include "viscosity_command.h"

#include "atom.h"
#include "comm.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "modify.h"
#include "utils.h"
#include "version.h"

#include <dlfcn.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace dmp;

namespace {

template <int KIND> Pair *create_pair(LAMMPS *lmp);
template <> Pair *create_pair<TAITWATER>(LAMMPS *lmp) { return new PairSPH(lmp, TAITWATER, "pair_style sph/taitwater"); }
template <> Pair *create_pair<TAITWATER_MORRIS>(LAMMPS *lmp) { return new PairSPH(lmp, TAITWATER_MORRIS, "pair_style sph/taitwater/morris"); }
template <> Pair *create_pair<IDEALGAS>(LAMMPS *lmp) { return new PairSPH(lmp, IDEALGAS, "pair_style sph/idealgas"); }
template <> Pair *create_pair<LJ>(LAMMPS *lmp) { return new PairSPH(lmp, LJ, "pair_style sph/lj"); }
template <> Pair *create_pair<RHOSUM>(LAMMPS *lmp) { return new PairSPHRhoSum(lmp); }
template <> Pair *create_pair<HEATCONDUCTION>(LAMMPS *lmp) { return new PairSPH(lmp, HEATCONDUCTION, "pair_style sph/heatconduction"); }
template <> Pair *create_pair<NASGLIQUID>(LAMMPS *lmp) { return new PairSPH(lmp, NASGLIQUID, "pair_style sph/nasgliquid"); }

struct PairEntry { const char *name; Force::PairCreator create; };
const PairEntry pairs[] = {
    {"sph/taitwater", &create_pair<TAITWATER>},
    {"sph/taitwater/morris", &create_pair<TAITWATER_MORRIS>},
    {"sph/idealgas", &create_pair<IDEALGAS>},
    {"sph/lj", &create_pair<LJ>},
    {"sph/rhosum", &create_pair<RHOSUM>},
    {"sph/heatconduction", &create_pair<HEATCONDUCTION>},
    {"sph/heatgasliquid", &create_pair_sph_heatgasliquid},
    {"sph/nasgliquid", &create_pair<NASGLIQUID>},
};

struct BondEntry { const char *name; Force::BondCreator create; };
const BondEntry bonds[] = {
    {"kv", &create_bond_kv},
};

// fixes and computes, each under its name and its pre-2020 `meso` alias (null: none, for
// styles that are newer than the rename)
struct FixEntry { const char *name, *alias; Modify::FixCreator create; };
const FixEntry fixes[] = {
    {"sph", "meso", &create_fix_sph},
    {"sph/stationary", "meso/stationary", &create_fix_sph_stationary},
    {"sph/fullstationary", "meso/fullstationary", &create_fix_sph_fullstationary},
};

struct ComputeEntry { const char *name, *alias; Modify::ComputeCreator create; };
const ComputeEntry computes[] = {
    {"sph/rho/atom", "meso/rho/atom", &create_compute_sph_rho_atom},
    {"sph/e/atom", "meso/e/atom", &create_compute_sph_e_atom},
    {"sph/t/atom", "meso/t/atom", &create_compute_sph_t_atom},
    {"sph/nasg/atom", nullptr, &create_compute_sph_nasg_atom},
    {"sph/viscosity/atom", nullptr, &create_compute_sph_viscosity_atom},
    {"sph/heatgasliquid/t/atom", nullptr, &create_compute_sph_heatgasliquid_t_atom},
};

struct CommandEntry { const char *name; Input::CommandCreator create; };
const CommandEntry commands[] = {
    {"viscosity", &create_viscosity_command},
};

// The package's per-instance state (the `viscosity` laws) starts afresh when its styles enter
// registries that do not hold them yet: a new instance (possibly at the address of a deleted
// one) or the registries `clear` rebuilt. Loading twice into the same registries keeps it.
void start_state_if_fresh(LAMMPS *lmp)
{
  auto it = lmp->force->pair_map->find(pairs[0].name);
  if (it == lmp->force->pair_map->end() || it->second != pairs[0].create) forget_viscosity(lmp);
}

const char *const atom_styles[] = {"sph", "meso"};

// Styles of the running LAMMPS that ours took the place of ("pair_style sph/taitwater", ...):
// on a LAMMPS built with its SPH package (Debian 13) the deck's styles are then ours.
std::vector<std::string> replaced;

// Enter one style into one registry, noting a different style it replaces.
template <class Map, class Creator> void enter(Map *map, const char *kind, const char *name, Creator create, int &n)
{
  if (!name) return;
  auto it = map->find(name);
  if (it != map->end() && it->second != create) {
    std::string what = std::string(kind) + " " + name;
    if (std::find(replaced.begin(), replaced.end(), what) == replaced.end()) replaced.push_back(what);
  }
  (*map)[name] = create;
  n++;
}

int register_atom_styles(Atom *atom)
{
  int n = 0;
  for (const char *name : atom_styles) enter(atom->avec_map, "atom_style", name, &create_atom_vec_sph, n);
  return n;
}

// Say once per process, in the log of the first instance that had any, which built-in styles
// lammps-dmp replaces.
void report_replaced(LAMMPS *lmp)
{
  static bool reported = false;
  if (reported || replaced.empty()) return;
  reported = true;
  if (lmp->comm->me != 0) return;
  std::string list;
  for (const auto &r : replaced) list += (list.empty() ? "" : ", ") + r;
  utils::logmesg(lmp, "lammps-dmp: replacing this LAMMPS' built-in " + list +
                          " with lammps-dmp's (the stock binary without lammps-dmp runs the built-in ones)\n");
}

struct InputPeek : public Input {
  static LAMMPS *lmp_of(Input *in) { return static_cast<InputPeek *>(in)->lmp; }
};

}    // namespace

int dmp::register_styles(LAMMPS *lmp)
{
  start_state_if_fresh(lmp);
  int n = register_atom_styles(lmp->atom);
  for (const auto &p : pairs) enter(lmp->force->pair_map, "pair_style", p.name, p.create, n);
  for (const auto &b : bonds) enter(lmp->force->bond_map, "bond_style", b.name, b.create, n);
  for (const auto &f : fixes)
    for (const char *name : {f.name, f.alias}) enter(lmp->modify->fix_map, "fix", name, f.create, n);
  for (const auto &c : computes)
    for (const char *name : {c.name, c.alias}) enter(lmp->modify->compute_map, "compute", name, c.create, n);
  for (const auto &c : commands) enter(lmp->input->command_map, "command", c.name, c.create, n);
  // a LAMMPS with the PLUGIN package keeps its own plugin command
  if (lmp->input->command_map->find("plugin") == lmp->input->command_map->end())
    enter(lmp->input->command_map, "command", "plugin", &create_plugin_command, n);
  report_replaced(lmp);
  return n;
}

extern "C" int dmp_shim_register(void *lmp)
{
  return register_styles(static_cast<LAMMPS *>(lmp));
}

extern "C" void dmp_shim_plugin_init(void *lmp_, void *handle, void *regfunc_)
{
  auto *lmp = static_cast<LAMMPS *>(lmp_);
  auto regfunc = (lammpsplugin_regfunc) regfunc_;
  start_state_if_fresh(lmp);
  lammpsplugin_t p;
  p.version = LAMMPS_VERSION;
  p.author = "lammps-dmp developers";
  p.handle = handle;
  p.style = "pair";
  p.info = "lammps-dmp SPH pair style";
  for (const auto &e : pairs) {
    p.name = e.name;
    p.creator.v1 = (lammpsplugin_factory1 *) e.create;
    (*regfunc)(&p, lmp);
  }
  p.style = "bond";
  p.info = "lammps-dmp Kelvin-Voigt bond style";
  for (const auto &e : bonds) {
    p.name = e.name;
    p.creator.v1 = (lammpsplugin_factory1 *) e.create;
    (*regfunc)(&p, lmp);
  }
  p.style = "fix";
  p.info = "lammps-dmp SPH fix";
  for (const auto &e : fixes) {
    for (const char *name : {e.name, e.alias}) {
      p.name = name;
      p.creator.v2 = (lammpsplugin_factory2 *) e.create;
      (*regfunc)(&p, lmp);
    }
  }
  p.style = "compute";
  p.info = "lammps-dmp SPH compute";
  for (const auto &e : computes) {
    for (const char *name : {e.name, e.alias}) {
      if (!name) continue;
      p.name = name;
      p.creator.v2 = (lammpsplugin_factory2 *) e.create;
      (*regfunc)(&p, lmp);
    }
  }
  p.style = "command";
  p.info = "lammps-dmp command";
  for (const auto &e : commands) {
    p.name = e.name;
    p.creator.v1 = (lammpsplugin_factory1 *) e.create;
    (*regfunc)(&p, lmp);
  }
  // the plugin API of this LAMMPS version has no atom styles: enter them directly (LAMMPS'
  // loader warns of each other built-in style a plugin replaces, not of these)
  register_atom_styles(lmp->atom);
  report_replaced(lmp);
  // ...which `plugin unload`/`plugin clear` cannot remove: upstream's plugin command dlcloses
  // the library once its last registered style is unloaded, leaving atom_style sph (and any
  // live AtomVecSPH) pointing into unmapped code. Keep the library loaded for good.
  Dl_info self;
  if (dladdr((void *) &dmp_shim_plugin_init, &self) && self.dli_fname)
    dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}

namespace {
typedef void (*MemberFn)(void *);
typedef void (*ConstructorFn)(void *, void *);

// the definition the preloaded one stands in front of
template <class Fn = MemberFn> Fn next_definition(const char *symbol, const char *what)
{
  dlerror();
  auto fn = (Fn) dlsym(RTLD_NEXT, symbol);
  if (!fn) {
    const char *why = dlerror();
    fprintf(stderr, "lammps-dmp: cannot find LAMMPS' %s behind the preload: %s\n", what, why ? why : "");
    exit(1);
  }
  return fn;
}
}    // namespace

// set once LAMMPS::create() was seen: the styles are then registered at every create(), and
// Input::file() (which `include` also runs) must not re-register what `plugin unload` removed
static bool create_interposed = false;

extern "C" void dmp_shim_input_file(void *input)
{
  static MemberFn next = next_definition("_ZN9LAMMPS_NS5Input4fileEv", "Input::file()");
  if (!create_interposed) register_styles(InputPeek::lmp_of(static_cast<Input *>(input)));
  next(input);
}

extern "C" void dmp_shim_lammps_create(void *lmp)
{
  static MemberFn next = next_definition("_ZN9LAMMPS_NS6LAMMPS6createEv", "LAMMPS::create()");
  create_interposed = true;
  next(lmp);
  // fresh registries: what `plugin load` entered before is gone
  forget_plugins(static_cast<LAMMPS *>(lmp));
  register_styles(static_cast<LAMMPS *>(lmp));
}

// replicate (and LAMMPS::create) construct an Atom, whose registry of atom styles LAMMPS fills
// with its built-in ones: ours are entered before anyone can look up the deck's atom style
extern "C" void dmp_shim_atom_constructed(void *atom, void *lmp, int complete)
{
  static ConstructorFn next_complete =
      next_definition<ConstructorFn>("_ZN9LAMMPS_NS4AtomC1EPNS_6LAMMPSE", "Atom::Atom(LAMMPS *)");
  static ConstructorFn next_base =
      next_definition<ConstructorFn>("_ZN9LAMMPS_NS4AtomC2EPNS_6LAMMPSE", "Atom::Atom(LAMMPS *)");
  (complete ? next_complete : next_base)(atom, lmp);
  register_atom_styles(static_cast<Atom *>(atom));
}
