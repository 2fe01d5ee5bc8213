// lammps-dmp: shared plumbing of the C++ shim. The shim holds LAMMPS plumbing only
// (allocation, neighbour requests, communication, error reporting); the physics is in
// Rust behind dmp_core.h (generated from rust/ffi.rs).
#ifndef DMP_SHIM_H
#define DMP_SHIM_H

#include "dmp_core.h"

namespace LAMMPS_NS {
class LAMMPS;
class Atom;
class NeighList;
}

namespace dmp {

// Views of LAMMPS' per-atom arrays for one call into Rust.
DmpAtoms atoms_view(LAMMPS_NS::Atom *atom);
DmpNeighList neigh_view(LAMMPS_NS::NeighList *list);
DmpIntegrate integrate_view(LAMMPS_NS::Atom *atom, int nlocal, int groupbit, double dtf, double dtv,
                            double dth);

// Register every style and command of the package in this LAMMPS instance.
// Returns the number of registry entries made.
int register_styles(LAMMPS_NS::LAMMPS *lmp);

// Names the style when the atom style lacks SPH fields (rho, esph, ...).
void require_sph_atom_style(LAMMPS_NS::LAMMPS *lmp, const char *style, bool need_vest, bool need_cv);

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
void check_outcome(LAMMPS_NS::LAMMPS *lmp, bool ok, const DmpError &err, bool same_everywhere);

// For an instance without a screen (-screen none): a screen that passes ERROR lines to stderr
// and drops the rest. Returns 1 if installed, 0 if the instance has a screen, -1 on failure.
int errors_to_stderr(LAMMPS_NS::LAMMPS *lmp);

}    // namespace dmp

#endif
