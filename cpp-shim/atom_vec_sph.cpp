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
#include <vector>

using namespace LAMMPS_NS;
using namespace dmp;

// what a restart file holds of an atom of this style after LAMMPS' fixed part (x, id, type,
// mask, image, v); the record walk of read_restart below reads the same list
static const char *const SPH_RESTART_FIELDS = "rho esph cv vest";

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
  compat::set_fields(fields_restart, SPH_RESTART_FIELDS);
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
// ---- the per-atom records of a restart file, checked on rank 0 before LAMMPS reads them ----
//
// A restart file is LAMMPS' magic string, an endian and a format-revision int, then a header of
// [int flag][value] entries (flags of lmprestart.h, whose order LAMMPS keeps across versions),
// ..., and at its end a chain of [PERPROC flag][n][n doubles] chunks of atom records before a
// closing magic string. Each record is its length (a double), x, the atom ID, type, mask, image
// (integers in the bits of a double), v, then the fields of the atom style in order
// (AtomVec::pack_restart). read_restart steps over the records of atoms outside a rank's
// sub-domain by the length each gives, and unpacks the others trusting their counts of bonds,
// angles, ...: a damaged length never ends that loop, a damaged count writes past the atom's
// rows of bond_type and bond_atom. Both are checked here first.

// the fields a record holds after its fixed part for LAMMPS' molecular and charged styles (as
// their AtomVecs list them, the same from 29 Sep 2021 to 4 Jul 2026) and for atom_style sph
const std::string BOND_FIELDS = "molecule num_bond bond_type bond_atom";
const std::string ANGLE_FIELDS = " num_angle angle_type angle_atom1 angle_atom2 angle_atom3";
const std::string MOLECULAR_FIELDS = BOND_FIELDS + ANGLE_FIELDS +
    " num_dihedral dihedral_type dihedral_atom1 dihedral_atom2 dihedral_atom3 dihedral_atom4"
    " num_improper improper_type improper_atom1 improper_atom2 improper_atom3 improper_atom4";
const struct {
  const char *style;
  std::string fields;
} STYLE_FIELDS[] = {{"atomic", ""},
                    {"charge", "q"},
                    {"bond", BOND_FIELDS},
                    {"angle", BOND_FIELDS + ANGLE_FIELDS},
                    {"molecular", MOLECULAR_FIELDS},
                    {"full", "q " + MOLECULAR_FIELDS},
                    {"sph", SPH_RESTART_FIELDS},
                    {"meso", SPH_RESTART_FIELDS}};

// One field of a record: `cols` values, or (cols == 0) a count of bonds, angles, ... bounded by
// the header's per-atom maximum `max`, or (cols < 0) one value per unit of the count at `count`.
struct RecordField {
  std::string name;
  int cols;
  int count;
  long long max;
};

// What the header tells of the records: their layout (`known` false when the header is not read
// to its per-atom maxima or names a style not listed above), and the box (`box` false when not
// read). Files whose header this walk cannot read are left to LAMMPS' checks.
struct RecordLayout {
  bool known = false;
  std::vector<RecordField> fields;
  bool box = false;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, tilt[3] = {0, 0, 0};    // tilt: xy, xz, yz
};

class HeaderReader {
 public:
  HeaderReader(const std::vector<unsigned char> &d) : data(d) {}
  bool ok() const { return good; }
  template <class T> T get()
  {
    T v{};
    if (pos + sizeof v > data.size()) {
      good = false;
      return v;
    }
    memcpy(&v, &data[pos], sizeof v);
    pos += sizeof v;
    return v;
  }
  std::string string()
  {
    int n = get<int>();
    if (!good || n < 1 || (size_t) n > data.size() - pos) return good = false, std::string();
    std::string s((const char *) &data[pos], (size_t) n - 1);
    pos += (size_t) n;
    return s;
  }
  void skip_vector(size_t each)
  {
    int n = get<int>();
    if (!good || n < 0 || (size_t) n * each > data.size() - pos) good = false;
    else pos += (size_t) n * each;
  }
  bool skip_magic()
  {
    const size_t n = strlen(MAGIC_STRING) + 1;
    if (data.size() < n || memcmp(&data[0], MAGIC_STRING, n) != 0) return false;
    pos = n;
    get<int>();    // endian
    get<int>();    // format revision
    return good;
  }

 private:
  const std::vector<unsigned char> &data;
  size_t pos = 0;
  bool good = true;
};

RecordLayout record_layout(const std::vector<unsigned char> &data)
{
  RecordLayout layout;
  HeaderReader in(data);
  if (!in.skip_magic()) return layout;
  std::vector<std::string> styles;
  long long per_atom[4] = {-1, -1, -1, -1};    // bonds, angles, dihedrals, impropers
  bool have_style = false, have_lo = false, have_hi = false, have_yz = false;
  // the header's entries up to the box's tilt factors, which LAMMPS writes after the atom style,
  // the per-atom maxima and the box bounds; an entry this walk does not know ends it
  bool known_entry = true;
  while (in.ok() && known_entry && !have_yz) {
    int flag = in.get<int>();
    switch (flag) {
      case VERSION:
      case UNITS:
        in.string();
        break;
      case SMALLINT:
      case IMAGEINT:
      case TAGINT:
      case BIGINT:
      case DIMENSION:
      case NPROCS:
      case NEWTON_PAIR:
      case NEWTON_BOND:
      case XPERIODIC:
      case YPERIODIC:
      case ZPERIODIC:
      case NTYPES:
      case NBONDTYPES:
      case NANGLETYPES:
      case NDIHEDRALTYPES:
      case NIMPROPERTYPES:
      case TRICLINIC:
        in.get<int>();
        break;
      case NTIMESTEP:
      case NATOMS:
      case NBONDS:
      case NANGLES:
      case NDIHEDRALS:
      case NIMPROPERS:
        in.get<long long>();
        break;
      case PROCGRID:
      case BOUNDARY:
        in.skip_vector(sizeof(int));
        break;
      case BOUNDMIN:
        in.skip_vector(sizeof(double));
        break;
      case ATOM_STYLE: {
        std::string style = in.string();
        int nargs = in.get<int>();
        std::vector<std::string> args;
        for (int k = 0; k < nargs && in.ok(); k++) args.push_back(in.string());
        if (style == "hybrid") styles = args;
        else styles = {style};
        have_style = true;
        break;
      }
      case BOND_PER_ATOM:
      case ANGLE_PER_ATOM:
      case DIHEDRAL_PER_ATOM:
      case IMPROPER_PER_ATOM:
        per_atom[flag == BOND_PER_ATOM ? 0 : flag == ANGLE_PER_ATOM ? 1 : flag == DIHEDRAL_PER_ATOM ? 2 : 3] =
            in.get<int>();
        break;
      case BOXLO:
      case BOXHI: {
        double *to = flag == BOXLO ? layout.lo : layout.hi;
        if (in.get<int>() != 3) return layout;
        for (int d = 0; d < 3; d++) to[d] = in.get<double>();
        (flag == BOXLO ? have_lo : have_hi) = true;
        break;
      }
      case XY:
      case XZ:
      case YZ:
        layout.tilt[flag == XY ? 0 : flag == XZ ? 1 : 2] = in.get<double>();
        have_yz = flag == YZ;
        break;
      default:
        known_entry = false;
    }
  }
  if (!in.ok()) return layout;
  layout.box = have_lo && have_hi;
  for (int d = 0; d < 3; d++)
    if (!(std::isfinite(layout.lo[d]) && std::isfinite(layout.hi[d]) && layout.lo[d] < layout.hi[d]))
      layout.box = false;
  if (!have_style) return layout;
  // the fields of each (sub-)style in order, a field named twice kept at its first place (as
  // AtomVecHybrid merges them)
  std::vector<std::string> names;
  for (const auto &s : styles) {
    const std::string *list = nullptr;
    for (const auto &e : STYLE_FIELDS)
      if (s == e.style) list = &e.fields;
    if (!list) return layout;
    size_t b = 0;
    while ((b = list->find_first_not_of(' ', b)) != std::string::npos) {
      size_t e = list->find(' ', b);
      std::string f = list->substr(b, e == std::string::npos ? std::string::npos : e - b);
      if (std::find(names.begin(), names.end(), f) == names.end()) names.push_back(f);
      b = e;
    }
  }
  const char *const counted[4] = {"bond", "angle", "dihedral", "improper"};
  int count_at[4] = {-1, -1, -1, -1};
  std::vector<RecordField> fields;
  for (const auto &f : names) {
    RecordField field{f, 1, -1, 0};
    if (f == "vest") field.cols = 3;
    for (int c = 0; c < 4; c++) {
      const std::string unit = counted[c];
      if (f == "num_" + unit) {
        field.cols = 0;
        field.max = per_atom[c];
        count_at[c] = (int) fields.size();
      } else if (f.compare(0, unit.size() + 1, unit + "_") == 0) {
        field.cols = -1;
        field.count = count_at[c];
      }
    }
    if (field.cols == 0 && field.max < 0) return layout;
    if (field.cols < 0 && field.count < 0) return layout;
    fields.push_back(field);
  }
  layout.fields = fields;
  layout.known = true;
  return layout;
}

// What is wrong with one atom record (`len` >= 11 values at `r`), or "" when its fields fit.
std::string check_record(const double *r, size_t len, const RecordLayout &layout)
{
  long long id;
  memcpy(&id, &r[4], sizeof id);
  const std::string atom = "atom " + std::to_string(id);
  // x and v: read_restart remaps x into a periodic box before anything else sees it, which turns
  // a NaN into the box's lower bound (LAMMPS 4 Feb 2025 and later always; 29 Sep 2021 on request)
  const int at[6] = {1, 2, 3, 8, 9, 10};
  for (int c = 0; c < 6; c++)
    if (!std::isfinite(r[at[c]]))
      return atom + " has " + (c < 3 ? "x[" : "v[") + "xyz"[c % 3] + "] = " + num(r[at[c]]) + " (must be finite)";
  // x within a box length of the box: LAMMPS writes atoms inside it (write_restart) or at most a
  // neighbour skin outside (the restart command during a run), and read_restart's remap steps a
  // periodic coordinate back by one box length at a time, which for x far outside never ends
  if (layout.box) {
    const double xy = layout.tilt[0], xz = layout.tilt[1], yz = layout.tilt[2];
    const double slack[3] = {std::fabs(xy) + std::fabs(xz), std::fabs(yz), 0.0};
    for (int d = 0; d < 3; d++) {
      double len = layout.hi[d] - layout.lo[d] + slack[d];
      if (!(r[1 + d] >= layout.lo[d] - len && r[1 + d] <= layout.hi[d] + len))
        return atom + " has x[" + "xyz"[d] + "] = " + num(r[1 + d]) + ", more than a box length outside the file's box (" +
            num(layout.lo[d]) + " to " + num(layout.hi[d]) + ")";
    }
  }
  if (!layout.known) return "";
  std::vector<long long> counts(layout.fields.size(), 0);
  size_t m = 11;
  for (size_t k = 0; k < layout.fields.size(); k++) {
    const RecordField &f = layout.fields[k];
    size_t n = f.cols > 0 ? (size_t) f.cols : f.cols == 0 ? 1 : (size_t) counts[f.count];
    if (m + n > len)
      return atom + "'s record (" + std::to_string(len) + " values) ends before its field " + f.name + " (values " +
          std::to_string(m) + " to " + std::to_string(m + n - 1) + ")";
    if (f.cols == 0) {
      long long c;
      memcpy(&c, &r[m], sizeof c);
      if (c < 0 || c > f.max)
        return atom + " has " + f.name + " = " + std::to_string(c) + ", outside 0 to the file's " + std::to_string(f.max) +
            " per atom";
      counts[k] = c;
    }
    m += n;
  }
  return "";
}

// The record walk: "" or what is wrong, naming the record or the atom. A file written as many
// (a '%' or '*' in its name), or where no chain of chunks is found, is left to LAMMPS' checks.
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
  const RecordLayout layout = record_layout(data);
  int nchunk = 0;
  for (size_t p = start; p < end; nchunk++) {
    size_t n = int_at(p + 4), m = 0;
    const unsigned char *buf = &data[p + 8];
    for (int record = 0; m < n; record++) {
      double len;
      memcpy(&len, buf + 8 * m, sizeof len);
      if (!(len >= 11.0 && len <= (double) (n - m) && len == std::floor(len)))
        return "atom record " + std::to_string(record) + " of per-atom chunk " + std::to_string(nchunk) +
            " (file offset " + std::to_string(p + 8 + 8 * m) + ") gives its length as " + num(len) +
            " (a record holds at least 11 values, at most the " + std::to_string(n - m) + " left in the chunk)";
      std::vector<double> r((size_t) len);
      memcpy(r.data(), buf + 8 * m, 8 * (size_t) len);
      std::string why = check_record(r.data(), (size_t) len, layout);
      if (!why.empty()) return why;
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
