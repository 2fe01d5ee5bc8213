// lammps-dmp: plumbing of the `viscosity` command; the laws are rust/sph/viscosity.rs.
#include "viscosity_command.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "lammps.h"
#include "modify.h"
#include "utils.h"

#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace dmp;

namespace {
// the rules of each instance; at process exit the last instances' rules are freed with the
// table (no LAMMPS hook tells the package that an instance is deleted)
struct Table : std::map<LAMMPS *, DmpViscosity *> {
  ~Table()
  {
    for (auto &e : *this) dmp_viscosity_free(e.second);
  }
};

Table &table()
{
  static Table t;
  return t;
}

// The laws in restart files: an internal fix (ID and style DMP_VISCOSITY, no hooks) whose global
// restart state is the text of the viscosity commands. read_restart keeps that state; the
// first run's pair style init (or a viscosity command) recreates the fix, and LAMMPS hands it
// the state, which restores the laws, unless the deck gave its own viscosity commands first.
const char *const FIX_ID = "DMP_VISCOSITY";

std::string laws_text(LAMMPS *lmp)
{
  auto it = table().find(lmp);
  if (it == table().end()) return "";
  int n = dmp_viscosity_text(it->second, nullptr, 0);
  std::vector<char> buf(n + 1, 0);
  dmp_viscosity_text(it->second, buf.data(), n + 1);
  return std::string(buf.data());
}

class FixViscosityLaws : public Fix {
 public:
  FixViscosityLaws(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) { restart_global = 1; }
  int setmask() override { return 0; }
  void write_restart(FILE *fp) override
  {
    std::string text = laws_text(lmp);
    if (comm->me != 0) return;
    int n = text.size() + 1;
    fwrite(&n, sizeof(int), 1, fp);
    fwrite(text.c_str(), sizeof(char), n, fp);
  }
  void restart(char *buf) override
  {
    // viscosity commands given since read_restart replace the file's laws
    if (table().find(lmp) != table().end()) {
      if (comm->me == 0) utils::logmesg(lmp, "viscosity: the deck's viscosity commands replace the laws of the restart file\n");
      return;
    }
    DmpViscosity *&rules = table()[lmp];
    rules = dmp_viscosity_new();
    DmpError err;
    if (!dmp_viscosity_restore(rules, atom->ntypes, buf, &err)) error->all(FLERR, err.text);
    std::string text = buf;
    if (!text.empty() && text[0] == '#') text = text.substr(text.find('\n') + 1);    // the checksum line
    for (auto &c : text)
      if (c == '\n') c = ';';
    if (comm->me == 0 && !text.empty())
      utils::logmesg(lmp, std::string("viscosity: laws restored from the restart file: ") + text + "\n");
  }
};

Fix *create_fix_viscosity_laws(LAMMPS *lmp, int narg, char **arg)
{
  return new FixViscosityLaws(lmp, narg, arg);
}

// the fix is no user style: its creator is in the fix registry only while it is made
void ensure_laws_fix(LAMMPS *lmp)
{
  if (!lmp->domain->box_exist || lmp->modify->find_fix(FIX_ID) >= 0) return;
  auto &map = *lmp->modify->fix_map;
  map[FIX_ID] = &create_fix_viscosity_laws;
  lmp->modify->add_fix(std::string(FIX_ID) + " all " + FIX_ID);
  map.erase(FIX_ID);
}

struct ModifyPeek : public Modify {
  // whether read_restart kept laws that no fix has taken yet
  static bool holds_laws(Modify *m)
  {
    auto *p = static_cast<ModifyPeek *>(m);
    for (int i = 0; i < p->nfix_restart_global; i++)
      if (strcmp(p->id_restart_global[i], FIX_ID) == 0 && strcmp(p->style_restart_global[i], FIX_ID) == 0 &&
          !p->used_restart_global[i])
        return true;
    return false;
  }
};
}    // namespace

void ViscosityCommand::command(int narg, char **arg)
{
  DmpViscosity *&rules = table()[lmp];
  if (!rules) rules = dmp_viscosity_new();
  int ntypes = domain->box_exist ? atom->ntypes : 0;
  DmpError err;
  if (!dmp_viscosity_command(rules, ntypes, narg, arg, &err)) error->all(FLERR, err.text);
  ensure_laws_fix(lmp);
}

const DmpViscosity *dmp::viscosity_rules_at_init(LAMMPS *lmp)
{
  bool have = table().find(lmp) != table().end();
  if (!have && ModifyPeek::holds_laws(lmp->modify)) have = true;
  if (have) ensure_laws_fix(lmp);    // restores laws from a restart file, if any
  return viscosity_rules(lmp);
}

Command *dmp::create_viscosity_command(LAMMPS *lmp)
{
  return new ViscosityCommand(lmp);
}

const DmpViscosity *dmp::viscosity_rules(LAMMPS *lmp)
{
  auto it = table().find(lmp);
  return it == table().end() ? nullptr : it->second;
}

void dmp::forget_viscosity(LAMMPS *lmp)
{
  auto it = table().find(lmp);
  if (it == table().end()) return;
  dmp_viscosity_free(it->second);
  table().erase(it);
}
