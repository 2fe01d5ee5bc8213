// lammps-dmp: the `plugin` command (LAMMPS' plugin API, our implementation).
#include "plugin_command.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "modify.h"
#include "utils.h"
#include "version.h"

#include <dlfcn.h>
#include <cstring>
#include <map>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace dmp;

namespace {

struct Loaded {
  std::string style, name, info;
  void *handle;
};

// what `plugin load` entered into each LAMMPS instance (keyed by instance; entries of an
// instance are dropped by `plugin clear`)
std::map<LAMMPS *, std::vector<Loaded>> &loaded()
{
  static std::map<LAMMPS *, std::vector<Loaded>> table;
  return table;
}

const char *const usage = "plugin load <file> ... | plugin unload <style> <name> | plugin list | plugin clear";

template <class Map, class Creator> bool enter(LAMMPS *lmp, Map *map, const char *name, Creator c)
{
  auto it = map->find(name);
  if (it != map->end() && it->second != c && lmp->comm->me == 0)
    lmp->error->warning(FLERR, std::string("plugin: replacing the existing style '") + name + "'");
  (*map)[name] = c;
  return true;
}

}    // namespace

extern "C" void dmp::dmp_plugin_register(void *p, void *ptr)
{
  auto *plugin = static_cast<lammpsplugin_t *>(p);
  auto *lmp = static_cast<LAMMPS *>(ptr);
  if (strcmp(plugin->version, LAMMPS_VERSION) != 0)
    lmp->error->all(FLERR, std::string("plugin load: ") + plugin->style + " style '" + plugin->name +
                               "' was built for LAMMPS version '" + plugin->version + "', this is '" +
                               LAMMPS_VERSION + "'");
  std::string style = plugin->style;
  if (style == "pair")
    enter(lmp, lmp->force->pair_map, plugin->name, (Force::PairCreator) plugin->creator.v1);
  else if (style == "bond")
    enter(lmp, lmp->force->bond_map, plugin->name, (Force::BondCreator) plugin->creator.v1);
  else if (style == "angle")
    enter(lmp, lmp->force->angle_map, plugin->name, (Force::AngleCreator) plugin->creator.v1);
  else if (style == "dihedral")
    enter(lmp, lmp->force->dihedral_map, plugin->name, (Force::DihedralCreator) plugin->creator.v1);
  else if (style == "improper")
    enter(lmp, lmp->force->improper_map, plugin->name, (Force::ImproperCreator) plugin->creator.v1);
  else if (style == "fix")
    enter(lmp, lmp->modify->fix_map, plugin->name, (Modify::FixCreator) plugin->creator.v2);
  else if (style == "compute")
    enter(lmp, lmp->modify->compute_map, plugin->name, (Modify::ComputeCreator) plugin->creator.v2);
  else if (style == "command")
    enter(lmp, lmp->input->command_map, plugin->name, (Input::CommandCreator) plugin->creator.v1);
  else {
    if (lmp->comm->me == 0)
      lmp->error->warning(FLERR, std::string("plugin load: style kind '") + style + "' of '" + plugin->name +
                                     "' is not supported by this plugin command; skipped");
    return;
  }
  auto &mine = loaded()[lmp];
  for (auto &e : mine)
    if (e.style == style && e.name == plugin->name) {
      e.handle = plugin->handle;
      return;
    }
  mine.push_back({style, plugin->name, plugin->info ? plugin->info : "", plugin->handle});
}

void PluginCommand::command(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, std::string("plugin: missing subcommand; usage: ") + usage);
  std::string cmd = arg[0];
  if (cmd == "load") {
    if (narg < 2) error->all(FLERR, "plugin load: missing file name (plugin load <file> ...)");
    for (int i = 1; i < narg; i++) load(arg[i]);
  } else if (cmd == "unload") {
    if (narg != 3) error->all(FLERR, "plugin unload: expects 2 arguments (plugin unload <style> <name>)");
    unload(arg[1], arg[2]);
  } else if (cmd == "list") {
    if (narg != 1) error->all(FLERR, "plugin list: expects no arguments");
    list();
  } else if (cmd == "clear") {
    if (narg != 1) error->all(FLERR, "plugin clear: expects no arguments");
    clear();
  } else
    error->all(FLERR, "plugin: unknown subcommand '" + cmd + "'; usage: " + usage);
}

void PluginCommand::load(const char *file)
{
  dlerror();
  void *dso = dlopen(file, RTLD_NOW | RTLD_GLOBAL);
  if (!dso) {
    const char *why = dlerror();
    error->all(FLERR, std::string("plugin load: cannot open '") + file + "': " + (why ? why : "unknown reason"));
  }
  dlerror();
  void *init = dlsym(dso, "lammpsplugin_init");
  if (!init) {
    dlclose(dso);
    error->all(FLERR, std::string("plugin load: '") + file +
                          "' is not a LAMMPS plugin (it has no lammpsplugin_init function)");
  }
  ((lammpsplugin_initfunc) init)((void *) lmp, dso, (void *) &dmp_plugin_register);
  if (comm->me == 0) utils::logmesg(lmp, std::string("Loaded plugin file ") + file + "\n");
}

void PluginCommand::unload(const std::string &style, const std::string &name)
{
  auto &mine = loaded()[lmp];
  auto it = mine.begin();
  for (; it != mine.end(); ++it)
    if (it->style == style && it->name == name) break;
  if (it == mine.end())
    error->all(FLERR, "plugin unload: no " + style + " style '" + name + "' was loaded by a plugin");
  auto busy = [&](const char *what) {
    error->all(FLERR, "plugin unload: " + style + " style '" + name + "' is in use by " + what);
  };
  if (style == "pair") {
    if (force->pair_style && name == force->pair_style) busy("the current pair_style");
    force->pair_map->erase(name);
  } else if (style == "bond") {
    if (force->bond_style && name == force->bond_style) busy("the current bond_style");
    force->bond_map->erase(name);
  } else if (style == "angle") {
    force->angle_map->erase(name);
  } else if (style == "dihedral") {
    force->dihedral_map->erase(name);
  } else if (style == "improper") {
    force->improper_map->erase(name);
  } else if (style == "fix") {
    for (int i = 0; i < modify->nfix; i++)
      if (name == modify->fix[i]->style) busy((std::string("fix ") + modify->fix[i]->id).c_str());
    modify->fix_map->erase(name);
  } else if (style == "compute") {
    for (int i = 0; i < modify->ncompute; i++)
      if (name == modify->compute[i]->style) busy((std::string("compute ") + modify->compute[i]->id).c_str());
    modify->compute_map->erase(name);
  } else if (style == "command") {
    input->command_map->erase(name);
  }
  mine.erase(it);
  if (comm->me == 0) utils::logmesg(lmp, "Unloaded " + style + " style " + name + "\n");
}

void PluginCommand::list()
{
  if (comm->me != 0) return;
  auto &mine = loaded()[lmp];
  std::string out = "Currently loaded plugins\n";
  for (size_t i = 0; i < mine.size(); i++)
    out += std::to_string(i + 1) + ": " + mine[i].style + " style plugin " + mine[i].name + "\n";
  utils::logmesg(lmp, out);
}

void PluginCommand::clear()
{
  auto mine = loaded()[lmp];
  for (auto &e : mine) unload(e.style, e.name);
}

void dmp::forget_plugins(LAMMPS *lmp)
{
  loaded().erase(lmp);
}

Command *dmp::create_plugin_command(LAMMPS *lmp)
{
  return new PluginCommand(lmp);
}
