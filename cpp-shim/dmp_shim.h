// lammps-dmp: shared plumbing of the C++ shim. The shim holds LAMMPS plumbing only
// (allocation, neighbour requests, communication, error reporting); the physics is in
// Rust behind dmp_core.h (generated from rust/ffi/).
#ifndef DMP_SHIM_H
#define DMP_SHIM_H

#include "dmp_core.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
class Atom;
class NeighList;
class Pair;
class Compute;
}

namespace dmp {

// The first row of a LAMMPS 2D array (`x[0]`: the contiguous nmax × 3 block), null for none.
inline double *first(double **a) { return a ? a[0] : nullptr; }

// Views of LAMMPS' per-atom arrays for one call into Rust.
DmpAtoms atoms_view(LAMMPS_NS::Atom *atom);
DmpNeighList neigh_view(LAMMPS_NS::NeighList *list);
DmpBondAtoms bond_atoms_view(LAMMPS_NS::Atom *atom);
DmpIntegrate integrate_view(LAMMPS_NS::Atom *atom, int nlocal, int groupbit, double dtf, double dtv,
                            double dth);

// The pair styles `pair_style` computes, in that order, with their names: the sub-styles of
// pair_style hybrid (hybrid/overlay, hybrid/scaled), else the one style (none before pair_style).
struct PairInUse {
  LAMMPS_NS::Pair *pair;
  std::string keyword;
};
std::vector<PairInUse> pair_styles_in_use(LAMMPS_NS::LAMMPS *lmp);
// The Rust core of the one lammps-dmp pair style in use (alone, or once among pair_style
// hybrid's sub-styles) that the per-atom compute `which` applies to, as the core says
// (dmp_pair_serves); looked up at every use, since the deck may replace the pair style. None,
// or more than one: an ERROR "<label> requires pair_style <the styles it applies to> (alone, or
// once in pair_style hybrid), whose <reads> it uses".
DmpPair *pair_serving(LAMMPS_NS::LAMMPS *lmp, const char *label, DmpPairCompute which, const char *reads);
// Register every style and command of the package in this LAMMPS instance.
// Returns the number of registry entries made.
int register_styles(LAMMPS_NS::LAMMPS *lmp);

// The per-atom SPH fields a style reads, for require_sph_atom_style.
enum SphField { SPH_RHO = DmpSphField_Rho, SPH_ESPH = DmpSphField_Esph, SPH_VEST = DmpSphField_Vest, SPH_CV = DmpSphField_Cv };

// Names the style and the missing fields when the atom style lacks SPH fields the style reads
// (`fields`, SphField bits): "<style> requires atom_style sph (or hybrid with sph): the atom
// style has no rho esph".
void require_sph_atom_style(LAMMPS_NS::LAMMPS *lmp, const std::string &style, int fields);

// Names the style when the atom style has per-atom masses only (atom->mass is not allocated).
void require_per_type_masses(LAMMPS_NS::LAMMPS *lmp, const std::string &style);

// "fix sph", "compute meso/rho/atom": a fix or compute style as the deck named it
// (`kind` "fix" or "compute", arg[2] of its constructor).
std::string style_label(const char *kind, char **arg);

// For fix and compute styles that take nothing after `ID group style`: an error naming the
// style otherwise.
void require_no_args_after_group(LAMMPS_NS::LAMMPS *lmp, const char *kind, int narg, char **arg);

// A per-atom compute's values for LAMMPS' atom->nmax atoms, made anew when nmax grew (`nmax`
// the size they have), and set as the compute's vector_atom (or, nmax × cols, array_atom).
void grow_per_atom(LAMMPS_NS::Compute *compute, LAMMPS_NS::LAMMPS *lmp, int &nmax, double *&values, const char *name);
void grow_per_atom(LAMMPS_NS::Compute *compute, LAMMPS_NS::LAMMPS *lmp, int &nmax, double **&values, int cols,
                   const char *name);

// A pair style's setflag and cutsq, (ntypes+1)², all 0: Pair::init() or pair_style hybrid fill
// in the cutoffs of the pairs the style computes; `allocated` is set. Freed by free_pair_arrays.
void allocate_pair_arrays(LAMMPS_NS::Pair *pair, LAMMPS_NS::LAMMPS *lmp);
void free_pair_arrays(LAMMPS_NS::Pair *pair, LAMMPS_NS::LAMMPS *lmp);

// Names the style and the unit system when LAMMPS' force and energy conversions are not 1
// (units real, metal, electron): the SPH pressure forces are in mass-length-time units.
void require_mass_length_time_units(LAMMPS_NS::LAMMPS *lmp, const char *style);

// Whether a fix sets the time step during the run (fix dt/reset and the like, time_depend):
// the time step at init is then not the one the run uses, and the time-step checks stay silent.
bool time_step_is_adaptive(LAMMPS_NS::LAMMPS *lmp);

// Collective end of a per-atom check that every rank made (ok: this rank found nothing):
// returns when every rank is ok; otherwise every rank calls error->all with the message of
// the lowest rank that failed. Unlike error->one on one rank (MPI_Abort, which kills rank 0
// before it flushes its log file), the log and screen output written so far stay complete.
// Costs one MPI_Allreduce of an int.
void error_all_if_any(LAMMPS_NS::LAMMPS *lmp, bool ok, const DmpError &err);

// The outcome of a call into Rust. `same_everywhere`: every rank made the call with the same
// input (settings, coeff, init), so a failure is every rank's: error->all. Otherwise (per-atom
// work, which every rank does) the ranks agree first, through error_all_if_any, so that the
// error is collective and rank 0's log keeps what it wrote. Every rank must call it.
void check_outcome(LAMMPS_NS::LAMMPS *lmp, bool ok, const DmpError &err, bool same_everywhere = true);

// The end of a time-step check in Rust (dmp_*_dt_check, every rank with the same input):
// error->all on failure (-1), the warning from rank 0 when the check gave one (1).
void report_dt_check(LAMMPS_NS::LAMMPS *lmp, int outcome, const DmpError &warning, const DmpError &err);

// The end of a pair compute's per-atom check (ok: this rank found nothing), without a wait of
// its own: on one rank an error is raised at once; on several, this rank's outcome enters a
// non-blocking MPI_Iallreduce that the ranks complete where they wait for each other anyway,
// after LAMMPS' reverse communication (the post_force of the internal fix DMP_CHECKS, see
// require_deferred_checks), at the setup of a run, or before the next deferred check. It
// carries the batch of check_outcome_batched recorded before it. If a
// rank failed, every rank then calls error->all with the lowest failing rank's message, before
// anything of that step is integrated or printed. Every rank must call it.
void check_outcome_deferred(LAMMPS_NS::LAMMPS *lmp, bool ok, const DmpError &err);

// The end of an integrator stage's per-atom check that can wait for the next collective of
// the package (every rank calls it, for the same stages): on one rank, or without the fix
// DMP_CHECKS, as error_all_if_any; on several, this rank's outcome joins a batch that the next
// deferred or collective check carries (the next force evaluation's), or that the fix
// DMP_CHECKS settles at the end of a step with output, at the end of a run or at the next
// force evaluation, before any other check. Its error is reported before theirs.
void check_outcome_batched(LAMMPS_NS::LAMMPS *lmp, bool ok, const DmpError &err);

// Whether a check of this rank has failed and is not yet reported (its atoms may be
// non-finite, or too fast: the integrators leave them where they are until it is).
bool check_failed_here(LAMMPS_NS::LAMMPS *lmp);

// Complete this instance's deferred checks and batch (every rank calls it); see
// check_outcome_deferred and check_outcome_batched.
void settle_deferred_checks(LAMMPS_NS::LAMMPS *lmp);

// Make the internal fix DMP_CHECKS that settles the deferred checks after each force
// evaluation, unless it exists (from a pair style's init_style, so that it is made before
// Modify::init of the run).
void require_deferred_checks(LAMMPS_NS::LAMMPS *lmp);

// For an instance without a screen (-screen none): a screen that passes ERROR lines to stderr
// and drops the rest. Returns 1 if installed, 0 if the instance has a screen, -1 on failure.
int errors_to_stderr(LAMMPS_NS::LAMMPS *lmp);

}    // namespace dmp

#endif
