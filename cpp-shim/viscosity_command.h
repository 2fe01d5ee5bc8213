// lammps-dmp: the `viscosity` command (per-atom temperature-dependent viscosity laws by atom
// type). Its state belongs to the LAMMPS instance: a table keyed by instance, started afresh
// whenever the package's styles enter a fresh set of LAMMPS registries (new instance, `clear`).
#ifndef DMP_VISCOSITY_COMMAND_H
#define DMP_VISCOSITY_COMMAND_H

#include "command.h"
#include "dmp_core.h"

namespace dmp {

class ViscosityCommand : public LAMMPS_NS::Command {
 public:
  ViscosityCommand(LAMMPS_NS::LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override;
};

LAMMPS_NS::Command *create_viscosity_command(LAMMPS_NS::LAMMPS *lmp);

// the `viscosity` commands given to this instance so far; null when there were none
const DmpViscosity *viscosity_rules(LAMMPS_NS::LAMMPS *lmp);

// the same at a pair style's init: restores the laws of a restart file when the deck gave no
// viscosity command, and makes sure the next write_restart stores them
const DmpViscosity *viscosity_rules_at_init(LAMMPS_NS::LAMMPS *lmp);

// forget them (the instance's registries were rebuilt: a new instance or `clear`)
void forget_viscosity(LAMMPS_NS::LAMMPS *lmp);

}    // namespace dmp

#endif
