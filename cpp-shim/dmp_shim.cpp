// lammps-dmp: views of LAMMPS' arrays and common checks.
#include "dmp_shim.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "modify.h"
#include "lammps.h"
#include "memory.h"
#include "neigh_list.h"
#include "output.h"
#include "pair.h"
#include "pair_hybrid.h"
#include "update.h"

#include <climits>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <mpi.h>
#include <string>
#include <sys/types.h>
#include <vector>

using namespace LAMMPS_NS;

namespace dmp {

namespace {
// the sub-styles of pair_style hybrid (and hybrid/overlay, hybrid/scaled), in the order hybrid
// computes them
struct HybridPeek : public PairHybrid {
  static int count(PairHybrid *h) { return static_cast<HybridPeek *>(h)->nstyles; }
  static Pair *style(PairHybrid *h, int k) { return static_cast<HybridPeek *>(h)->styles[k]; }
  static const char *keyword(PairHybrid *h, int k) { return static_cast<HybridPeek *>(h)->keywords[k]; }
};
}    // namespace

std::vector<PairInUse> pair_styles_in_use(LAMMPS *lmp)
{
  std::vector<PairInUse> in_use;
  Pair *pair = lmp->force->pair;
  if (!pair) return in_use;
  if (auto *hybrid = dynamic_cast<PairHybrid *>(pair)) {
    for (int k = 0; k < HybridPeek::count(hybrid); k++)
      in_use.push_back({HybridPeek::style(hybrid, k), HybridPeek::keyword(hybrid, k)});
  } else {
    in_use.push_back({pair, lmp->force->pair_style ? lmp->force->pair_style : ""});
  }
  return in_use;
}

DmpPair *pair_serving(LAMMPS *lmp, const char *label, DmpPairCompute which, const char *reads)
{
  DmpPair *found = nullptr;
  int count = 0;
  DmpError err;
  for (const PairInUse &s : pair_styles_in_use(lmp)) {
    int dim = 0;
    auto *core = static_cast<DmpPair *>(s.pair->extract("dmp_pair", dim));
    if (!core) continue;
    int serves = dmp_pair_serves(core, which, &err);
    if (serves < 0) lmp->error->all(FLERR, err.text);
    if (serves) {
      found = core;
      count++;
    }
  }
  if (count == 1) return found;
  const char *styles = dmp_pair_compute_styles(which, &err);
  if (!styles) lmp->error->all(FLERR, err.text);
  lmp->error->all(FLERR, std::string(label) + " requires pair_style " + styles +
                             " (alone, or once in pair_style hybrid), whose " + reads + " it uses");
  return nullptr;
}

DmpAtoms atoms_view(Atom *atom)
{
  DmpAtoms a;
  a.nlocal = atom->nlocal;
  a.nall = atom->nlocal + atom->nghost;
  a.x = first(atom->x);
  a.vest = first(atom->vest);
  a.f = first(atom->f);
  a.rho = atom->rho;
  a.drho = atom->drho;
  a.esph = atom->esph;
  a.desph = atom->desph;
  a.cv = atom->cv;
  a.type_ = atom->type;
  a.tag = atom->tag;
  a.mass = atom->mass;
  a.ntypes = atom->ntypes;
  return a;
}

DmpNeighList neigh_view(NeighList *list)
{
  return {list->inum, list->ilist, list->numneigh, list->firstneigh};
}

DmpBondAtoms bond_atoms_view(Atom *atom)
{
  DmpBondAtoms a;
  a.nlocal = atom->nlocal;
  a.nall = atom->nlocal + atom->nghost;
  a.x = first(atom->x);
  a.v = first(atom->v);
  a.f = first(atom->f);
  a.tag = atom->tag;
  return a;
}

DmpIntegrate integrate_view(Atom *atom, int nlocal, int groupbit, double dtf, double dtv, double dth)
{
  DmpIntegrate a;
  a.nlocal = nlocal;
  a.groupbit = groupbit;
  a.mask = atom->mask;
  a.x = first(atom->x);
  a.v = first(atom->v);
  a.f = first(atom->f);
  a.vest = first(atom->vest);
  a.rho = atom->rho;
  a.drho = atom->drho;
  a.esph = atom->esph;
  a.desph = atom->desph;
  a.type_ = atom->type;
  a.mass = atom->mass;
  a.ntypes = atom->ntypes;
  a.rmass = atom->rmass_flag ? atom->rmass : nullptr;
  a.dtf = dtf;
  a.dtv = dtv;
  a.dth = dth;
  a.tag = atom->tag;
  a.ntimestep = -1;    // set by the caller when it knows the step
  a.max_move = 0.0;    // no limit unless the caller sets one
  return a;
}

void require_sph_atom_style(LAMMPS *lmp, const std::string &style, int fields)
{
  Atom *atom = lmp->atom;
  std::string missing;
  if ((fields & SPH_RHO) && !atom->rho_flag) missing += " rho";
  if ((fields & SPH_ESPH) && !atom->esph_flag) missing += " esph";
  if ((fields & SPH_VEST) && !atom->vest_flag) missing += " vest";
  if ((fields & SPH_CV) && !atom->cv_flag) missing += " cv";
  if (missing.empty()) return;
  // the temperature computes, which read esph and cv only, have always said "esph and cv"
  if (missing == " esph cv") missing = " esph and cv";
  lmp->error->all(FLERR, style + " requires atom_style sph (or hybrid with sph): the atom style has no" + missing);
}

void require_per_type_masses(LAMMPS *lmp, const std::string &style)
{
  if (!lmp->atom->mass) lmp->error->all(FLERR, style + " requires per-type masses");
}

std::string style_label(const char *kind, char **arg)
{
  return std::string(kind) + " " + arg[2];
}

void require_no_args_after_group(LAMMPS *lmp, const char *kind, int narg, char **arg)
{
  if (narg == 3) return;
  lmp->error->all(FLERR, style_label(kind, arg) + ": expects no arguments after the group (" + kind + " ID group " +
                             arg[2] + "), got " + std::to_string(narg - 3));
}

void grow_per_atom(Compute *compute, LAMMPS *lmp, int &nmax, double *&values, const char *name)
{
  if (lmp->atom->nmax <= nmax) return;
  lmp->memory->destroy(values);
  nmax = lmp->atom->nmax;
  lmp->memory->create(values, nmax, name);
  compute->vector_atom = values;
}

void grow_per_atom(Compute *compute, LAMMPS *lmp, int &nmax, double **&values, int cols, const char *name)
{
  if (lmp->atom->nmax <= nmax) return;
  lmp->memory->destroy(values);
  nmax = lmp->atom->nmax;
  lmp->memory->create(values, nmax, cols, name);
  compute->array_atom = values;
}

void allocate_pair_arrays(Pair *pair, LAMMPS *lmp)
{
  int n = lmp->atom->ntypes;
  lmp->memory->create(pair->setflag, n + 1, n + 1, "pair:setflag");
  lmp->memory->create(pair->cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) pair->setflag[i][j] = 0, pair->cutsq[i][j] = 0.0;
  pair->allocated = 1;
}

void free_pair_arrays(Pair *pair, LAMMPS *lmp)
{
  if (!pair->allocated) return;
  lmp->memory->destroy(pair->setflag);
  lmp->memory->destroy(pair->cutsq);
}

void require_mass_length_time_units(LAMMPS *lmp, const char *style)
{
  Force *force = lmp->force;
  if (force->ftm2v == 1.0 && force->mvv2e == 1.0) return;
  char factors[128];
  snprintf(factors, sizeof factors, "ftm2v = %.9g, mvv2e = %.9g", force->ftm2v, force->mvv2e);
  lmp->error->all(FLERR, std::string(style) + ": units " + lmp->update->unit_style +
                             " is not supported: the SPH pressure forces and energy rates are in mass-length-time "
                             "units, LAMMPS' force and energy units only where its conversions are 1 (here " +
                             factors + "); use units lj, si, cgs, micro or nano");
}

bool time_step_is_adaptive(LAMMPS *lmp)
{
  for (int k = 0; k < lmp->modify->nfix; k++)
    if (lmp->modify->fix[k]->time_depend) return true;
  return false;
}

namespace {
// per instance: the deferred checks begun and not yet settled, in the order all ranks began
// them, and the batch of checks recorded since the last collective (check_outcome_batched)
struct Deferred {
  MPI_Request request = MPI_REQUEST_NULL;
  // [0]: the batch it carries, [1]: its own check; this rank's outcome (its rank if it
  // failed) and the lowest failing rank once it is known
  int mine[2] = {INT_MAX, INT_MAX}, first[2] = {INT_MAX, INT_MAX};
  DmpError err[2];
};

struct Checks {
  std::deque<Deferred> queue;
  bool batch_open = false;    // the same on every rank: the same stages recorded into it
  int batch_mine = INT_MAX;    // this rank's rank if one of the batch's checks failed here
  DmpError batch_err;          // the first failure's text
};

Checks &checks(LAMMPS *lmp)
{
  static std::map<LAMMPS *, Checks> d;
  return d[lmp];
}

// Every rank: end with the text of rank `first` (the lowest failing one), which `err` holds
// on that rank.
void report(LAMMPS *lmp, int first, const DmpError &err)
{
  char text[sizeof err.text];
  if (lmp->comm->me == first) memcpy(text, err.text, sizeof text);
  MPI_Bcast(text, sizeof text, MPI_CHAR, first, lmp->world);
  text[sizeof text - 1] = 0;
  lmp->error->all(FLERR, std::string(text) + " (found on proc " + std::to_string(first) + ")");
}

// The batch's outcome for a collective that carries it (INT_MAX: none failed here); closes it.
int take_batch(Checks &c, DmpError &err)
{
  int mine = c.batch_open ? c.batch_mine : INT_MAX;
  if (mine != INT_MAX) err = c.batch_err;
  c.batch_open = false;
  c.batch_mine = INT_MAX;
  return mine;
}
}    // namespace

void error_all_if_any(LAMMPS *lmp, bool ok, const DmpError &err)
{
  // one rank: nothing to agree on
  if (lmp->comm->nprocs == 1) {
    if (!ok) lmp->error->all(FLERR, err.text);
    return;
  }
  // the collective carries the batch recorded before it, which is reported first
  Checks &c = checks(lmp);
  DmpError batch;
  int mine[2] = {take_batch(c, batch), ok ? INT_MAX : lmp->comm->me}, first[2];
  MPI_Allreduce(mine, first, 2, MPI_INT, MPI_MIN, lmp->world);
  if (first[0] != INT_MAX) report(lmp, first[0], batch);
  if (first[1] != INT_MAX) report(lmp, first[1], err);
}

void check_outcome(LAMMPS *lmp, bool ok, const DmpError &err, bool same_everywhere)
{
  if (!same_everywhere)
    error_all_if_any(lmp, ok, err);
  else if (!ok)
    lmp->error->all(FLERR, err.text);
}

void report_dt_check(LAMMPS *lmp, int outcome, const DmpError &warning, const DmpError &err)
{
  check_outcome(lmp, outcome >= 0, err);
  if (outcome != 1 || lmp->comm->me != 0) return;
  // one WARNING line per line of the text (a style may give two warnings at once)
  const char *line = warning.text;
  for (const char *nl; (nl = strchr(line, '\n')) != nullptr; line = nl + 1)
    lmp->error->warning(FLERR, std::string(line, nl - line));
  lmp->error->warning(FLERR, line);
}

// ---------------------------------------------------------------------------------------
// deferred per-atom checks

namespace {
const char *const CHECKS_FIX_ID = "DMP_CHECKS";

// The internal fix that settles the deferred checks: after the forces of every step (and
// minimizer iteration) and at the setup of every run. No user style: see require_deferred_checks.
class FixDeferredChecks : public Fix {
 public:
  FixDeferredChecks(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {}
  int setmask() override { return FixConst::POST_FORCE | FixConst::MIN_POST_FORCE | FixConst::END_OF_STEP; }
  void setup(int) override { settle_deferred_checks(lmp); }
  void min_setup(int) override { settle_deferred_checks(lmp); }
  void post_force(int) override { settle_deferred_checks(lmp); }
  void min_post_force(int) override { settle_deferred_checks(lmp); }
  // the batch of this step's integrator checks, before anything of this step is written
  void end_of_step() override
  {
    if (update->ntimestep == output->next) settle_deferred_checks(lmp);
  }
  void post_run() override { settle_deferred_checks(lmp); }
};

Fix *create_fix_deferred_checks(LAMMPS *lmp, int narg, char **arg)
{
  return new FixDeferredChecks(lmp, narg, arg);
}
}    // namespace

void require_deferred_checks(LAMMPS *lmp)
{
  if (lmp->comm->nprocs == 1 || lmp->modify->find_fix(CHECKS_FIX_ID) >= 0) return;
  auto &map = *lmp->modify->fix_map;
  map[CHECKS_FIX_ID] = &create_fix_deferred_checks;
  lmp->modify->add_fix(std::string(CHECKS_FIX_ID) + " all " + CHECKS_FIX_ID);
  map.erase(CHECKS_FIX_ID);
}

namespace {
bool have_checks_fix(LAMMPS *lmp)
{
  return lmp->comm->nprocs > 1 && lmp->modify->find_fix(CHECKS_FIX_ID) >= 0;
}
}    // namespace

void check_outcome_deferred(LAMMPS *lmp, bool ok, const DmpError &err)
{
  // one rank: nothing to wait for; without the fix (unfix'ed) nothing would settle it
  if (!have_checks_fix(lmp)) {
    error_all_if_any(lmp, ok, err);
    return;
  }
  Checks &c = checks(lmp);
  c.queue.emplace_back();
  Deferred &d = c.queue.back();
  d.mine[0] = take_batch(c, d.err[0]);
  if (!ok) {
    d.mine[1] = lmp->comm->me;
    d.err[1] = err;
  }
  MPI_Iallreduce(d.mine, d.first, 2, MPI_INT, MPI_MIN, lmp->world, &d.request);
}

void check_outcome_batched(LAMMPS *lmp, bool ok, const DmpError &err)
{
  if (!have_checks_fix(lmp)) {
    error_all_if_any(lmp, ok, err);
    return;
  }
  Checks &c = checks(lmp);
  c.batch_open = true;
  if (!ok && c.batch_mine == INT_MAX) {
    c.batch_mine = lmp->comm->me;
    c.batch_err = err;
  }
}

bool check_failed_here(LAMMPS *lmp)
{
  if (lmp->comm->nprocs == 1) return false;
  const Checks &c = checks(lmp);
  if (c.batch_open && c.batch_mine != INT_MAX) return true;
  for (const Deferred &d : c.queue)
    if (d.mine[0] != INT_MAX || d.mine[1] != INT_MAX) return true;
  return false;
}

void settle_deferred_checks(LAMMPS *lmp)
{
  if (lmp->comm->nprocs == 1) return;
  Checks &c = checks(lmp);
  while (!c.queue.empty()) {
    Deferred &d = c.queue.front();
    MPI_Wait(&d.request, MPI_STATUS_IGNORE);
    for (int k = 0; k < 2; k++) {
      if (d.first[k] == INT_MAX) continue;
      // the rest were begun after the failure: drop them (every rank does) and report it
      int first = d.first[k];
      DmpError err = d.err[k];
      c.queue.clear();
      c.batch_open = false;
      report(lmp, first, err);
    }
    c.queue.pop_front();
  }
  // a batch no deferred check has carried: one collective of its own
  if (c.batch_open) {
    DmpError batch;
    int mine = take_batch(c, batch), first = INT_MAX;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, lmp->world);
    if (first != INT_MAX) report(lmp, first, batch);
  }
}

// A screen for an instance that has none (-screen none): lines that start with "ERROR" go to
// stderr, everything else is dropped. Without it an error in such an instance (Python's
// lammps.lammps(cmdargs=["-log", "none", "-screen", "none"])) ends the process silently.
namespace {
struct ErrorFilter {
  std::string line;
};

ssize_t filter_write(void *cookie, const char *buf, size_t size)
{
  auto *f = static_cast<ErrorFilter *>(cookie);
  for (size_t k = 0; k < size; k++) {
    f->line += buf[k];
    if (buf[k] != '\n') continue;
    if (f->line.compare(0, 5, "ERROR") == 0) fputs(f->line.c_str(), stderr);
    f->line.clear();
  }
  return size;
}

int filter_close(void *cookie)
{
  auto *f = static_cast<ErrorFilter *>(cookie);
  if (f->line.compare(0, 5, "ERROR") == 0) fprintf(stderr, "%s\n", f->line.c_str());
  fflush(stderr);
  delete f;
  return 0;
}
}    // namespace

int errors_to_stderr(LAMMPS *lmp)
{
  if (lmp->screen) return 0;
  cookie_io_functions_t io = {nullptr, filter_write, nullptr, filter_close};
  FILE *fp = fopencookie(new ErrorFilter, "w", io);
  if (!fp) return -1;
  setvbuf(fp, nullptr, _IOLBF, 0);
  lmp->screen = fp;
  return 1;
}

}    // namespace dmp

extern "C" int dmp_shim_errors_to_stderr(void *lmp)
{
  return lmp ? dmp::errors_to_stderr(static_cast<LAMMPS *>(lmp)) : -1;
}
