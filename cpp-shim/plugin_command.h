// lammps-dmp: the `plugin` command (load, unload, list, clear) for a LAMMPS built without
// the PLUGIN package, such as Debian's. It speaks LAMMPS' plugin API (lammpsplugin.h), so it
// loads lammps-dmp and any other plugin built for this LAMMPS version.
#ifndef DMP_PLUGIN_COMMAND_H
#define DMP_PLUGIN_COMMAND_H

#include "command.h"

namespace dmp {

class PluginCommand : public LAMMPS_NS::Command {
 public:
  PluginCommand(LAMMPS_NS::LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;

 private:
  void load(const char *file);
  void unload(const std::string &style, const std::string &name);
  void list();
  void clear();
};

LAMMPS_NS::Command *create_plugin_command(LAMMPS_NS::LAMMPS *lmp);

// drop the record of what `plugin load` entered into this instance (its registries were rebuilt)
void forget_plugins(LAMMPS_NS::LAMMPS *lmp);

// the lammpsplugin_regfunc of this command: enters one style into the instance's registries
extern "C" void dmp_plugin_register(void *plugin, void *lmp);

}    // namespace dmp

#endif
