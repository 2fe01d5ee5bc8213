// lammps-dmp: plumbing of bond_style kv; the physics is rust/bond/kv.rs.
#include "bond_kv.h"

#include "atom_vec_sph.h"
#include "dmp_shim.h"
#include "lammps_compat.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <cstdio>
#include <mpi.h>
#include <cstdlib>
#include <vector>

using namespace LAMMPS_NS;
using namespace dmp;

namespace {

const char *const NAME = "bond_style kv";

// the shortest of %.15g and %.17g that reads back as the same double, so that a data file
// keeps the coefficients exactly
void print_exact(FILE *fp, double v)
{
  char buf[32];
  snprintf(buf, sizeof(buf), "%.15g", v);
  if (strtod(buf, nullptr) != v) snprintf(buf, sizeof(buf), "%.17g", v);
  fputs(buf, fp);
}

}    // namespace

Bond *dmp::create_bond_kv(LAMMPS *lmp)
{
  return new BondKV(lmp);
}

BondKV::BondKV(LAMMPS *lmp) : Bond(lmp), core(dmp_bond_kv_new()), nsetflag(0)
{
  reinitflag = 0;    // the coefficients live in the Rust core: no fix adapt
  writedata = 1;
}

BondKV::~BondKV()
{
  dmp_bond_kv_free(core);
  if (allocated) memory->destroy(setflag);
}

// setflag for bond types 1..nbondtypes, grown (keeping what is set) should the number of bond
// types have grown since, so that it always has the nbondtypes + 1 entries the core marks
void BondKV::allocate()
{
  int n = atom->nbondtypes;
  if (allocated && nsetflag >= n) return;
  memory->grow(setflag, n + 1, "bond:setflag");
  for (int i = allocated ? nsetflag + 1 : 0; i <= n; i++) setflag[i] = 0;
  nsetflag = n;
  allocated = 1;
}

void BondKV::coeff(int narg, char **arg)
{
  allocate();
  DmpError err;
  check_outcome(lmp, dmp_bond_kv_coeff(core, atom->nbondtypes, narg, arg, setflag, &err), err);
}

void BondKV::init_style()
{
  check_read_atoms(lmp);    // the atoms of a restart or data file, before this init reads their types
  DmpError err;
  check_outcome(lmp, dmp_bond_kv_init(core, comm->ghost_velocity, &err), err);
  check_timestep();
}

// warn (from rank 0) when dt exceeds the spring's or the dashpot's stability limit, which needs
// the smallest mass of an atom with a bond of each type over all ranks
void BondKV::check_timestep()
{
  if (time_step_is_adaptive(lmp)) return;
  int n1 = atom->nbondtypes + 1;
  std::vector<double> local(n1, INFINITY), global(n1, INFINITY);
  if (atom->num_bond && atom->bond_type) {
    for (int i = 0; i < atom->nlocal; i++) {
      double m = atom->rmass_flag ? atom->rmass[i] : (atom->mass ? atom->mass[atom->type[i]] : INFINITY);
      for (int k = 0; k < atom->num_bond[i]; k++) {
        int t = atom->bond_type[i][k];
        if (t > 0 && t < n1 && m < local[t]) local[t] = m;
      }
    }
  }
  MPI_Allreduce(local.data(), global.data(), n1, MPI_DOUBLE, MPI_MIN, world);
  DmpError err, warning;
  int warned = dmp_bond_kv_dt_check(core, atom->nbondtypes, global.data(), update->dt, &warning, &err);
  report_dt_check(lmp, warned, warning, err);
}

void *BondKV::extract(const char *str, int &dim)
{
  dim = 0;
  return (strcmp(str, "dmp_bond_kv") == 0) ? (void *) core : nullptr;
}

double BondKV::equilibrium_distance(int btype)
{
  double k, r0, b;
  return dmp_bond_kv_coefficients(core, btype, &k, &r0, &b) ? r0 : 0.0;
}

void BondKV::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  DmpBondAtoms a = bond_atoms_view(atom);
  DmpBondTally t;
  t.energy = eflag_global ? &energy : nullptr;
  t.virial = vflag_global ? virial : nullptr;
  t.eatom = eflag_atom ? eatom : nullptr;
  t.vatom = vflag_atom ? first(vatom) : nullptr;
  int **bondlist = neighbor->bondlist;
  DmpError err;
  check_outcome(lmp, dmp_bond_kv_compute(core, &a, neighbor->nbondlist, bondlist ? bondlist[0] : nullptr, force->newton_bond,
                            &t, &err),
        err, false);
}

// the restart file holds K, r0 and b of bond types 1..N as three arrays of doubles
void BondKV::write_restart(FILE *fp)
{
  int n = atom->nbondtypes;
  std::vector<double> k(n, 0.0), r0(n, 0.0), b(n, 0.0);
  for (int t = 1; t <= n; t++) dmp_bond_kv_coefficients(core, t, &k[t - 1], &r0[t - 1], &b[t - 1]);
  fwrite(k.data(), sizeof(double), n, fp);
  fwrite(r0.data(), sizeof(double), n, fp);
  fwrite(b.data(), sizeof(double), n, fp);
}

void BondKV::read_restart(FILE *fp)
{
  allocate();
  int n = atom->nbondtypes;
  std::vector<double> k(n), r0(n), b(n);
  if (comm->me == 0) {
    utils::sfread(FLERR, k.data(), sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, r0.data(), sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, b.data(), sizeof(double), n, fp, nullptr, error);
  }
  MPI_Bcast(k.data(), n, MPI_DOUBLE, 0, world);
  MPI_Bcast(r0.data(), n, MPI_DOUBLE, 0, world);
  MPI_Bcast(b.data(), n, MPI_DOUBLE, 0, world);
  DmpError err;
  check_outcome(lmp, dmp_bond_kv_restore(core, n, k.data(), r0.data(), b.data(), &err), err);
  for (int t = 1; t <= n; t++) setflag[t] = 1;
}

// the "Bond Coeffs" section of a data file: N K r0 b
void BondKV::write_data(FILE *fp)
{
  for (int t = 1; t <= atom->nbondtypes; t++) {
    double c[3];
    if (!dmp_bond_kv_coefficients(core, t, &c[0], &c[1], &c[2])) continue;
    fprintf(fp, "%d", t);
    for (double v : c) {
      fputc(' ', fp);
      print_exact(fp, v);
    }
    fputc('\n', fp);
  }
}

// compute bond/local passes the two atoms' indices as i and j; bond_write passes atom types
// there, so the Rust side applies the dashpot only when Δx of i and j is the bond asked about
double BondKV::single(int btype, double rsq, int i, int j, double &fforce)
{
  double del[3], dv[3];
  bool atoms = i >= 0 && j >= 0 && i != j && i < atom->nlocal + atom->nghost && j < atom->nlocal + atom->nghost &&
      atom->x && atom->v;
  if (atoms) {
    double **x = atom->x, **v = atom->v;
    for (int k = 0; k < 3; k++) {
      del[k] = x[i][k] - x[j][k];
      dv[k] = v[i][k] - v[j][k];
    }
    compat::minimum_image(domain, FLERR, del);
  }
  double e = 0.0;
  fforce = 0.0;
  DmpError err;
  // single() runs on one rank for one bond (compute bond/local): not collective
  if (!dmp_bond_kv_single(core, btype, rsq, atoms ? del : nullptr, atoms ? dv : nullptr, &e, &fforce, &err))
    error->one(FLERR, err.text);
  return e;
}
