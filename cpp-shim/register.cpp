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
#include "fix_sph_dt_reset.h"
#include "fix_sph_fullstationary.h"
#include "pair_sph.h"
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
#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using namespace dmp;

namespace {

// One style: its name, its pre-2020 `meso` alias (null: none, for styles newer than the
// rename) and its creator, of the type of its kind's registry.
template <class Creator> struct Entry {
  const char *name, *alias;
  Creator create;
};

// The pair styles are the Rust core's registry (rust/sph/pair.rs, read through
// dmp_pair_registry): a creator per DmpPairKind, made for kinds 0..MAX_PAIR_KINDS-1.
constexpr int MAX_PAIR_KINDS = 32;
bool sums_density[MAX_PAIR_KINDS];    // sph/rhosum's role: a class of its own

template <int KIND> Pair *create_pair(LAMMPS *lmp)
{
  if (sums_density[KIND]) return new PairSPHRhoSum(lmp);
  return new PairSPH(lmp, (DmpPairKind) KIND);
}

template <int... K> constexpr std::array<Force::PairCreator, sizeof...(K)> pair_creators(std::integer_sequence<int, K...>)
{
  return {{&create_pair<K>...}};
}

// the table of pair styles, read from the core once
const std::vector<Entry<Force::PairCreator>> &pair_table()
{
  static const std::vector<Entry<Force::PairCreator>> table = [] {
    static constexpr auto creators = pair_creators(std::make_integer_sequence<int, MAX_PAIR_KINDS>{});
    std::vector<Entry<Force::PairCreator>> t;
    DmpError err;
    int n = dmp_pair_registry(-1, nullptr, nullptr, nullptr, &err);    // the count alone
    if (n <= 0) {
      fprintf(stderr, "lammps-dmp: the core's registry of pair styles is empty or unreadable: %s\n", n < 0 ? err.text : "");
      exit(1);
    }
    for (int i = 0; i < n; i++) {
      const char *name = nullptr;
      int kind = -1;
      bool density = false;
      if (dmp_pair_registry(i, &name, &kind, &density, &err) < 0 || kind < 0 || kind >= MAX_PAIR_KINDS) {
        fprintf(stderr, "lammps-dmp: pair style %d of the core's registry: %s\n", i,
                kind >= MAX_PAIR_KINDS ? "kind beyond register.cpp's MAX_PAIR_KINDS" : err.text);
        exit(1);
      }
      sums_density[kind] = density;
      t.push_back({name, nullptr, creators[kind]});
    }
    return t;
  }();
  return table;
}

// The tables of the other kinds: a new style is one line here.
const Entry<Force::BondCreator> bonds[] = {
    {"kv", nullptr, &create_bond_kv},
};

const Entry<Modify::FixCreator> fixes[] = {
    {"sph", "meso", &create_fix_sph},
    {"sph/stationary", "meso/stationary", &create_fix_sph_stationary},
    {"sph/fullstationary", "meso/fullstationary", &create_fix_sph_fullstationary},
    {"sph/dt/reset", nullptr, &create_fix_sph_dt_reset},
};

const Entry<Modify::ComputeCreator> computes[] = {
    {"sph/rho/atom", "meso/rho/atom", &create_compute_sph_rho_atom},
    {"sph/e/atom", "meso/e/atom", &create_compute_sph_e_atom},
    {"sph/t/atom", "meso/t/atom", &create_compute_sph_t_atom},
    {"sph/nasg/atom", nullptr, &create_compute_sph_nasg_atom},
    {"sph/viscosity/atom", nullptr, &create_compute_sph_viscosity_atom},
    {"sph/heatgasliquid/t/atom", nullptr, &create_compute_sph_heatgasliquid_t_atom},
};

const Entry<Input::CommandCreator> commands[] = {
    {"viscosity", nullptr, &create_viscosity_command},
};

// A kind of style: its name in LAMMPS' plugin API, the deck command that uses it (for
// messages) and the plugin's description.
struct Kind {
  const char *plugin, *command, *info;
};
const Kind PAIR = {"pair", "pair_style", "lammps-dmp SPH pair style"};
const Kind BOND = {"bond", "bond_style", "lammps-dmp Kelvin-Voigt bond style"};
const Kind FIX = {"fix", "fix", "lammps-dmp SPH fix"};
const Kind COMPUTE = {"compute", "compute", "lammps-dmp SPH compute"};
const Kind COMMAND = {"command", "command", "lammps-dmp command"};

// f(kind, name, create) for every name of every entry of `table`
template <class Table, class F> void each_name(const Table &table, const Kind &kind, F &f)
{
  for (const auto &e : table)
    for (const char *name : {e.name, e.alias})
      if (name) f(kind, name, e.create);
}

// f(kind, name, create) for every style of the package under each of its names (PAIR,
// "sph/taitwater", its creator): the one walk over the tables, for every way in.
template <class F> void for_each_style(F f)
{
  each_name(pair_table(), PAIR, f);
  each_name(bonds, BOND, f);
  each_name(fixes, FIX, f);
  each_name(computes, COMPUTE, f);
  each_name(commands, COMMAND, f);
}

// the registry of the styles a creator makes
Force::PairCreatorMap *registry(LAMMPS *lmp, Force::PairCreator) { return lmp->force->pair_map; }
Force::BondCreatorMap *registry(LAMMPS *lmp, Force::BondCreator) { return lmp->force->bond_map; }
Modify::FixCreatorMap *registry(LAMMPS *lmp, Modify::FixCreator) { return lmp->modify->fix_map; }
Modify::ComputeCreatorMap *registry(LAMMPS *lmp, Modify::ComputeCreator) { return lmp->modify->compute_map; }
Input::CommandCreatorMap *registry(LAMMPS *lmp, Input::CommandCreator) { return lmp->input->command_map; }

// the creator in LAMMPS' plugin struct: factory1 makes a style from a LAMMPS*, factory2 also
// takes the command's arguments (fixes, computes)
template <class Style> void set_creator(lammpsplugin_t &p, Style *(*create)(LAMMPS *))
{
  p.creator.v1 = (lammpsplugin_factory1 *) create;
}

template <class Style> void set_creator(lammpsplugin_t &p, Style *(*create)(LAMMPS *, int, char **))
{
  p.creator.v2 = (lammpsplugin_factory2 *) create;
}

// The package's per-instance state (the `viscosity` laws) starts afresh when its styles enter
// registries that do not hold them yet: a new instance (possibly at the address of a deleted
// one) or the registries `clear` rebuilt. Loading twice into the same registries keeps it.
void start_state_if_fresh(LAMMPS *lmp)
{
  const auto &first = pair_table().at(0);
  auto it = lmp->force->pair_map->find(first.name);
  if (it == lmp->force->pair_map->end() || it->second != first.create) forget_viscosity(lmp);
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

// read_restart checks the atoms it read at once (atom_vec_sph.cpp); LAMMPS' own does the
// reading. No style of the package: not in the tables above, not counted, not reported.
void register_read_restart(LAMMPS *lmp)
{
  (*lmp->input->command_map)["read_restart"] = &create_read_restart_checked;
}

struct InputPeek : public Input {
  static LAMMPS *lmp_of(Input *in) { return static_cast<InputPeek *>(in)->lmp; }
};

}    // namespace

int dmp::register_styles(LAMMPS *lmp)
{
  start_state_if_fresh(lmp);
  int n = register_atom_styles(lmp->atom);
  for_each_style([&](const Kind &kind, const char *name, auto create) {
    enter(registry(lmp, create), kind.command, name, create, n);
  });
  // a LAMMPS with the PLUGIN package keeps its own plugin command
  if (lmp->input->command_map->find("plugin") == lmp->input->command_map->end())
    enter(lmp->input->command_map, "command", "plugin", &create_plugin_command, n);
  register_read_restart(lmp);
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
  for_each_style([&](const Kind &kind, const char *name, auto create) {
    p.style = kind.plugin;
    p.name = name;
    p.info = kind.info;
    set_creator(p, create);
    (*regfunc)(&p, lmp);
  });
  // the plugin API of this LAMMPS version has no atom styles: enter them directly (LAMMPS'
  // loader warns of each other built-in style a plugin replaces, not of these)
  register_atom_styles(lmp->atom);
  register_read_restart(lmp);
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

// Under the preload (bin/lmp-dmp) with -screen none, rank 0's ERROR lines still reach stderr,
// the rest of the screen output stays dropped (doc/lmp-dmp.md); Python's load() does the same
static void screenless_errors_to_stderr(LAMMPS *lmp)
{
  if (lmp->comm && lmp->comm->me == 0) errors_to_stderr(lmp);
}

extern "C" void dmp_shim_input_file(void *input)
{
  static MemberFn next = next_definition("_ZN9LAMMPS_NS5Input4fileEv", "Input::file()");
  if (!create_interposed) {
    LAMMPS *lmp = InputPeek::lmp_of(static_cast<Input *>(input));
    screenless_errors_to_stderr(lmp);
    register_styles(lmp);
  }
  next(input);
}

extern "C" void dmp_shim_lammps_create(void *lmp)
{
  static MemberFn next = next_definition("_ZN9LAMMPS_NS6LAMMPS6createEv", "LAMMPS::create()");
  create_interposed = true;
  next(lmp);
  // fresh registries: what `plugin load` entered before is gone
  forget_plugins(static_cast<LAMMPS *>(lmp));
  screenless_errors_to_stderr(static_cast<LAMMPS *>(lmp));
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
