// lammps-dmp: atom_style sph. AtomVec of this LAMMPS version packs, communicates and reads
// the fields named below generically; this class only names them and sets their defaults.
#include "atom_vec_sph.h"

#include "dmp_shim.h"
#include "lammps_compat.h"

#include "atom.h"
#include "atom_vec_hybrid.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "lmprestart.h"
#include "read_restart.h"
#include "special.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace dmp;

AtomVecSPH::AtomVecSPH(LAMMPS *lmp) :
    AtomVec(lmp), rho(nullptr), drho(nullptr), esph(nullptr), desph(nullptr), cv(nullptr), vest(nullptr), read_from(-1)
{
  molecular = Atom::ATOMIC;
  mass_type = PER_TYPE;
  forceclearflag = 1;    // drho and desph are rates, cleared with the forces

  atom->rho_flag = 1;
  atom->esph_flag = 1;
  atom->cv_flag = 1;
  atom->vest_flag = 1;

  // what each AtomVec operation carries besides the defaults (id, type, x, v, f, ...):
  // ghosts need the state the pair loops read, owners get back the rates ghosts received
  compat::set_fields(fields_grow, "rho drho esph desph cv vest");
  compat::set_fields(fields_copy, "rho drho esph desph cv vest");
  compat::set_fields(fields_comm, "rho esph vest");
  compat::set_fields(fields_comm_vel, "rho esph vest");
  compat::set_fields(fields_reverse, "drho desph");
  compat::set_fields(fields_border, "rho esph cv vest");
  compat::set_fields(fields_border_vel, "rho esph cv vest");
  compat::set_fields(fields_exchange, "rho esph cv vest");
  compat::set_fields(fields_restart, "rho esph cv vest");
  compat::set_fields(fields_create, "rho esph cv vest desph drho");
  // data file "Atoms" line: atom-ID atom-type rho esph cv x y z
  compat::set_fields(fields_data_atom, "id type rho esph cv x");
  compat::set_fields(fields_data_vel, "id v");

  setup_fields();
}

// AtomVec's own check says only "Invalid atom_style command"
void AtomVecSPH::process_args(int narg, char **)
{
  if (narg)
    error->all(FLERR, "atom_style sph: expects no arguments, got " + std::to_string(narg));
}

void AtomVecSPH::grow_pointers()
{
  rho = atom->rho;
  drho = atom->drho;
  esph = atom->esph;
  desph = atom->desph;
  cv = atom->cv;
  vest = atom->vest;
}

void AtomVecSPH::force_clear(int n, size_t nbytes)
{
  memset(&drho[n], 0, nbytes);
  memset(&desph[n], 0, nbytes);
}

void AtomVecSPH::create_atom_post(int i)
{
  cv[i] = 1.0;
}

void AtomVecSPH::data_atom_post(int i)
{
  vest[i][0] = vest[i][1] = vest[i][2] = 0.0;
  drho[i] = 0.0;
  desph[i] = 0.0;
  mark_read(i, "read_data");
}

void AtomVecSPH::unpack_restart_init(int i)
{
  mark_read(i, "read_restart");
  // with atom_style hybrid sph bond the bonds are unpacked too. LAMMPS' special-list build, which
  // read_restart runs next, looks each bond partner up in its atom map and crashes on an ID no
  // atom has (a damaged file): the bonds wait with the check, which gives them back
  if (!atom->num_bond || !atom->bond_atom) return;
  int n = atom->num_bond[i];
  if (n < 0 || n > atom->bond_per_atom)
    held_bonds.push_back({(long long) atom->tag[i], n, -1});
  else
    for (int k = 0; k < n; k++)
      held_bonds.push_back({(long long) atom->tag[i], atom->bond_type[i][k], (long long) atom->bond_atom[i][k]});
  atom->num_bond[i] = 0;
}

// Called once per atom while a file is read: only remembers where the file's atoms start and
// which file it was (the command's first argument); the check waits for init, when every rank
// takes part and the Velocities section of a data file has been read too.
void AtomVecSPH::mark_read(int i, const char *command)
{
  if (read_from >= 0) {
    if (i < read_from) read_from = i;
    return;
  }
  read_from = i;
  read_source = command;
  if (lmp->input->narg > 0) read_source += std::string(" ") + lmp->input->arg[0];
}

void AtomVecSPH::init()
{
  AtomVec::init();
  check_read_atoms();
}

void dmp::check_read_atoms(LAMMPS *lmp)
{
  AtomVec *avec = lmp->atom->avec;
  if (auto *sph = dynamic_cast<AtomVecSPH *>(avec)) sph->check_read_atoms();
  if (auto *hybrid = dynamic_cast<AtomVecHybrid *>(avec))
    for (int k = 0; k < hybrid->nstyles; k++)
      if (auto *sph = dynamic_cast<AtomVecSPH *>(hybrid->styles[k])) sph->check_read_atoms();
}

// The bonds held since read_restart: every atom ID is unique and every bond partner is an atom
// of the file; then the bonds go back to their atoms and the special lists are built again.
// Collective; when a restart with bonds was read, each rank gathers every atom ID once (8 bytes
// per atom, at read time only).
std::string AtomVecSPH::check_held_bonds()
{
  int mine = held_bonds.empty() ? 0 : 1, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return "";
  const int nprocs = comm->nprocs, nlocal = atom->nlocal;
  std::vector<int> counts(nprocs), offsets(nprocs, 0);
  std::vector<long long> local(nlocal);
  for (int i = 0; i < nlocal; i++) local[i] = atom->tag[i];
  MPI_Allgather(&nlocal, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) offsets[p] = offsets[p - 1] + counts[p - 1];
  std::vector<long long> ids(offsets[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(local.data(), nlocal, MPI_LONG_LONG, ids.data(), counts.data(), offsets.data(), MPI_LONG_LONG, world);
  std::sort(ids.begin(), ids.end());
  // the held bonds of every rank where an atom changed rank since it was read (files written
  // per rank move atoms after reading them); else each rank's own
  std::vector<std::array<long long, 3>> held;
  held.swap(held_bonds);
  int moved = 0, anymoved = 0;
  for (const auto &b : held) {
    int i = atom->map((tagint) b[0]);
    if (i < 0 || i >= nlocal) moved = 1;
  }
  MPI_Allreduce(&moved, &anymoved, 1, MPI_INT, MPI_MAX, world);
  if (anymoved) {
    int words = 3 * (int) held.size();
    MPI_Allgather(&words, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
    for (int p = 1; p < nprocs; p++) offsets[p] = offsets[p - 1] + counts[p - 1];
    std::vector<std::array<long long, 3>> all((offsets[nprocs - 1] + counts[nprocs - 1]) / 3);
    MPI_Allgatherv(held.data(), words, MPI_LONG_LONG, all.data(), counts.data(), offsets.data(), MPI_LONG_LONG, world);
    held.swap(all);
  }
  std::string why;
  for (size_t k = 1; k < ids.size() && why.empty(); k++)
    if (ids[k] == ids[k - 1]) why = "atom ID " + std::to_string(ids[k]) + " is given to more than one atom";
  for (const auto &b : held) {
    if (!why.empty()) break;
    if (b[2] == -1)
      why = "atom " + std::to_string(b[0]) + " has " + std::to_string(b[1]) + " bonds (0 to " +
          std::to_string(atom->bond_per_atom) + " expected)";
    else if (!std::binary_search(ids.begin(), ids.end(), b[2]))
      why = "atom " + std::to_string(b[0]) + " has a bond to atom " + std::to_string(b[2]) + ", which is not in the file";
  }
  int bad = why.empty() ? 0 : 1, anybad = 0;
  MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, world);
  if (anybad) return why;    // the ranks that found nothing let the lowest failing one speak
  for (const auto &b : held) {
    int i = atom->map((tagint) b[0]);
    if (i < 0 || i >= nlocal) continue;
    int k = atom->num_bond[i]++;
    atom->bond_type[i][k] = (int) b[1];
    atom->bond_atom[i][k] = (tagint) b[2];
  }
  Special special(lmp);
  special.build();
  return "";
}

namespace {
std::string num(double v)
{
  char b[32];
  snprintf(b, sizeof b, "%.17g", v);
  return b;
}
}    // namespace

// Every atom read since the last init, before its first neighbour build: the per-atom values
// a restart or data file gave it are finite, its type is one of the box's, its position lies in
// the box (with the tolerance read_data grants a non-periodic face, 1e-6 of the box length).
// LAMMPS' restart files carry no checksum, and read_restart unpacks what it finds: a damaged
// type or position otherwise reaches the neighbour binning (a segmentation fault). Collective
// (one MPI_Allreduce per init): the first bad atom of the lowest rank is named on every rank.
void AtomVecSPH::check_read_atoms()
{
  std::string why = check_held_bonds();
  if (read_from >= 0 && why.empty()) {
    const int nlocal = atom->nlocal, ntypes = atom->ntypes;
    double lo[3], hi[3];
    for (int d = 0; d < 3; d++) {
      double eps = (domain->triclinic ? 1.0 : domain->prd[d]) * 1.0e-6;
      lo[d] = (domain->triclinic ? 0.0 : domain->boxlo[d]) - eps;
      hi[d] = (domain->triclinic ? 1.0 : domain->boxhi[d]) + eps;
    }
    for (int t = 1; t <= ntypes && why.empty(); t++)
      if (atom->mass_setflag && atom->mass_setflag[t] && !(std::isfinite(atom->mass[t]) && atom->mass[t] > 0.0))
        why = "the mass of atom type " + std::to_string(t) + " is " + num(atom->mass[t]) + " (must be finite and > 0)";
    for (int i = read_from; i < nlocal && why.empty(); i++) {
      std::string atom_id = "atom " + std::to_string((long long) atom->tag[i]);
      int t = atom->type[i];
      if (t < 1 || t > ntypes) {
        why = atom_id + " has type " + std::to_string(t) + ", outside the box's atom types 1-" + std::to_string(ntypes);
        break;
      }
      struct {
        const char *name;
        const double *v;
        int n;
      } fields[] = {{"x", atom->x[i], 3}, {"v", atom->v[i], 3}, {"rho", &rho[i], 1},
                    {"esph", &esph[i], 1}, {"cv", &cv[i], 1}, {"vest", vest[i], 3}};
      for (auto &f : fields)
        for (int k = 0; k < f.n && why.empty(); k++)
          if (!std::isfinite(f.v[k]))
            why = atom_id + " has " + f.name + (f.n > 1 ? std::string("[") + "xyz"[k] + "]" : std::string()) + " = " +
                num(f.v[k]) + " (must be finite)";
      if (!why.empty()) break;
      if (atom->num_bond && atom->bond_type)
        for (int k = 0; k < atom->num_bond[i] && why.empty(); k++)
          if (atom->bond_type[i][k] > atom->nbondtypes)
            why = atom_id + " has a bond of type " + std::to_string(atom->bond_type[i][k]) + ", beyond the " +
                std::to_string(atom->nbondtypes) + " bond types of the box";
      if (!why.empty()) break;
      double lamda[3], *c = atom->x[i];
      if (domain->triclinic) {
        domain->x2lamda(atom->x[i], lamda);
        c = lamda;
      }
      for (int d = 0; d < domain->dimension && why.empty(); d++)
        if (!(c[d] >= lo[d] && c[d] <= hi[d]))
          why = atom_id + " has x[" + "xyz"[d] + "] = " + num(atom->x[i][d]) + ", outside the box (" +
              num(domain->boxlo[d]) + " to " + num(domain->boxhi[d]) + ")";
    }
  }
  DmpError err;
  snprintf(err.text, sizeof err.text, "atom_style sph: %s: %s; the file is damaged or was not written for this deck",
           read_source.c_str(), why.c_str());
  read_from = -1;
  error_all_if_any(lmp, why.empty(), err);
}

// names usable in compute property/atom (and so in dumps)
static const char *const property_names[] = {"rho", "drho", "esph", "desph", "cv"};

int AtomVecSPH::property_atom(compat::PropertyName name)
{
  for (int k = 0; k < 5; k++)
    if (strcmp(compat::c_str(name), property_names[k]) == 0) return k;
  return -1;
}

void AtomVecSPH::pack_property_atom(int index, double *buf, int nvalues, int groupbit)
{
  double *src[] = {rho, drho, esph, desph, cv};
  if (index < 0 || index > 4) return;
  double *field = src[index];
  int *mask = atom->mask;
  int nlocal = atom->nlocal;
  for (int i = 0, n = 0; i < nlocal; i++, n += nvalues) buf[n] = (mask[i] & groupbit) ? field[i] : 0.0;
}

namespace {
// The per-atom records of a restart file written as one file (no '%' or '*' in its name),
// checked on rank 0 before LAMMPS reads them: read_restart steps over the records of atoms
// outside a rank's sub-domain by the length each record gives in its first double, and a
// damaged length there never ends that loop (or reads out of bounds). The section is where a
// chain of [PERPROC flag][n][n doubles] chunks ends at LAMMPS' closing magic string; a file
// where no such chain is found is left to LAMMPS' own checks. Returns "" or what is wrong.
std::string check_restart_records(const char *file)
{
  if (strchr(file, '%') || strchr(file, '*')) return "";
  FILE *fp = fopen(file, "rb");
  if (!fp) return "";    // LAMMPS says why
  std::vector<unsigned char> data;
  unsigned char chunk[1 << 16];
  for (size_t got; (got = fread(chunk, 1, sizeof chunk, fp)) > 0;) data.insert(data.end(), chunk, chunk + got);
  fclose(fp);
  const size_t size = data.size();
  auto int_at = [&](size_t o) {
    int v;
    memcpy(&v, &data[o], sizeof v);
    return v;
  };
  // the chunks end where LAMMPS' closing magic string (a few dozen bytes) begins
  const size_t tail = 64;
  size_t start = size, end = size;
  for (size_t o = 0; o + 8 <= size && start == size; o++) {
    size_t p = o;
    while (p + 8 <= size && int_at(p) == PERPROC) {
      int n = int_at(p + 4);
      if (n < 0 || p + 8 + 8 * (size_t) n > size) break;
      p += 8 + 8 * (size_t) n;
    }
    if (p > o && size - p <= tail) start = o, end = p;
  }
  int nchunk = 0;
  for (size_t p = start; p < end; nchunk++) {
    size_t n = int_at(p + 4), m = 0;
    const unsigned char *buf = &data[p + 8];
    for (int record = 0; m < n; record++) {
      double len;
      memcpy(&len, buf + 8 * m, sizeof len);
      if (!(len >= 1.0 && len <= (double) (n - m) && len == std::floor(len)))
        return "atom record " + std::to_string(record) + " of per-atom chunk " + std::to_string(nchunk) +
            " (file offset " + std::to_string(p + 8 + 8 * m) + ") gives its length as " + num(len) + " of the " +
            std::to_string(n - m) + " values left in the chunk";
      // every record opens with x (3 doubles), the atom ID, type, mask, image (integers in the
      // bits of a double) and v (3 doubles): x and v are checked here, because read_restart
      // remaps x into a periodic box before anything else sees it, which turns a NaN into the
      // box's lower bound (LAMMPS 4 Feb 2025 and later remap always; 29 Sep 2021 only on request)
      if (len >= 11.0) {
        double r[11];
        memcpy(r, buf + 8 * m, sizeof r);
        long long id;
        memcpy(&id, &r[4], sizeof id);
        const int at[6] = {1, 2, 3, 8, 9, 10};
        for (int c = 0; c < 6; c++)
          if (!std::isfinite(r[at[c]]))
            return "atom " + std::to_string(id) + " has " + (c < 3 ? "x[" : "v[") + "xyz"[c % 3] + "] = " +
                num(r[at[c]]) + " (must be finite)";
      }
      m += (size_t) len;
    }
    p += 8 + 8 * n;
  }
  return "";
}

// read_restart, then the check of the atoms it read (and their bonds given back) at once, so
// that the commands between read_restart and the first run see the file's bonds
class ReadRestartChecked : public Command {
 public:
  ReadRestartChecked(LAMMPS *lmp) : Command(lmp) {}
  void command(int narg, char **arg) override
  {
    if (narg > 0) {
      DmpError err;
      std::string why = comm->me == 0 ? check_restart_records(arg[0]) : "";
      snprintf(err.text, sizeof err.text, "read_restart %s: %s; the file is damaged", arg[0], why.c_str());
      error_all_if_any(lmp, why.empty(), err);
    }
    ReadRestart(lmp).command(narg, arg);
    dmp::check_read_atoms(lmp);
  }
};
}    // namespace

Command *dmp::create_read_restart_checked(LAMMPS *lmp)
{
  return new ReadRestartChecked(lmp);
}

AtomVec *dmp::create_atom_vec_sph(LAMMPS *lmp)
{
  return new AtomVecSPH(lmp);
}
