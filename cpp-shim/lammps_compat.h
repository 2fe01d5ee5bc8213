// lammps-dmp: the one place where the shim meets the differences between the LAMMPS versions it
// is built against. Each LAMMPS API that changed between them has one small helper here; the
// style files call the helpers and read as if there were one version.
//
// DMP_LAMMPS_VERSION is the date of the LAMMPS version the shim is compiled against, as
// YYYYMMDD; build.rs derives it from src/version.h of that version's source tree. Supported
// (tested) versions, one entry each:
//   20210929  LAMMPS 29 Sep 2021 (Debian 12 bookworm, lammps 20220106.git7586adbb6a+ds1-2)
//   20250204  LAMMPS 4 Feb 2025  (Debian 13 trixie, lammps 20250204+dfsg.1-2)
//   20260704  LAMMPS 4 Jul 2026  (Debian testing forky, lammps 20260704+dfsg-2)
// The 17 Feb 2022 feature release changed the APIs below (neighbour requests, communication
// calls named by overload, AtomVec field lists as string vectors, property_atom's argument);
// DMP_LAMMPS_2022_API marks the side of that change a version is on. A new version: add its
// entry above, build, and add a helper here for each compile error that names a LAMMPS API.
#ifndef DMP_LAMMPS_COMPAT_H
#define DMP_LAMMPS_COMPAT_H

#include "atom_vec.h"
#include "bond.h"
#include "comm.h"
#include "domain.h"
#include "neighbor.h"
#include "output.h"
#include "pair.h"

#include <string>
#include <vector>

#ifndef DMP_LAMMPS_VERSION
#error "DMP_LAMMPS_VERSION (YYYYMMDD of the LAMMPS version) must be defined by the build"
#endif

#if DMP_LAMMPS_VERSION >= 20220217
#define DMP_LAMMPS_2022_API 1
#else
#define DMP_LAMMPS_2022_API 0
#endif

namespace dmp {
namespace compat {

// ---- neighbour lists: the default list of a pair style (half, newton-dependent);
// instance_me is the pair's own (protected) Pair::instance_me
inline void request_neighbor_list(LAMMPS_NS::Pair *pair, LAMMPS_NS::Neighbor *neighbor, int instance_me)
{
#if DMP_LAMMPS_2022_API
  (void) instance_me;    // add_request reads it from the pair
  neighbor->add_request(pair);
#else
  neighbor->request(pair, instance_me);
#endif
}

// ---- communication of a style's per-atom data to ghosts (forward) and back (reverse)
inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
{
#if DMP_LAMMPS_2022_API
  comm->forward_comm(pair);
#else
  comm->forward_comm_pair(pair);
#endif
}

inline void reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Pair *pair)
{
#if DMP_LAMMPS_2022_API
  comm->reverse_comm(pair);
#else
  comm->reverse_comm_pair(pair);
#endif
}

inline void forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::Fix *fix)
{
#if DMP_LAMMPS_2022_API
  comm->forward_comm(fix);
#else
  comm->forward_comm_fix(fix);
#endif
}

// ---- AtomVec: the per-atom fields each AtomVec operation carries, given as one
// space-separated list; fields_grow etc. are `char *` before 2022, string vectors after
inline void set_fields(char *&fields, const char *list)
{
  fields = const_cast<char *>(list);
}

inline void set_fields(std::vector<std::string> &fields, const char *list)
{
  fields.clear();
  std::string word;
  for (const char *c = list;; c++) {
    if (*c == ' ' || *c == 0) {
      if (!word.empty()) fields.push_back(word);
      word.clear();
      if (*c == 0) break;
    } else {
      word += *c;
    }
  }
}

// ---- AtomVec::property_atom's argument: the name of a per-atom property
#if DMP_LAMMPS_2022_API
typedef const std::string &PropertyName;
inline const char *c_str(PropertyName name) { return name.c_str(); }
#else
typedef char *PropertyName;
inline const char *c_str(PropertyName name) { return name; }
#endif

// ---- Domain::minimum_image: since (at the latest) 4 Jul 2026 it takes the caller's file and
// line (FLERR) to name them in its error; 4 Feb 2025 and before take the vector alone
inline void minimum_image(LAMMPS_NS::Domain *domain, const char *file, int line, double *delta)
{
#if DMP_LAMMPS_VERSION >= 20260704
  domain->minimum_image(file, line, delta);
#else
  (void) file;
  (void) line;
  domain->minimum_image(delta);
#endif
}

// ---- BondHarmonic::extract: its K is "kappa" on 29 Sep 2021, "k" on 4 Feb 2025 and later
inline double *harmonic_bond_k(LAMMPS_NS::Bond *bond)
{
  int dim = 0;
#if DMP_LAMMPS_VERSION >= 20250204
  return static_cast<double *>(bond->extract("k", dim));
#else
  return static_cast<double *>(bond->extract("kappa", dim));
#endif
}

// ---- Output::reset_dt: a new time step reaches the outputs scheduled by simulation time (dump
// and restart every/time); 4 Feb 2025 and later have it, 29 Sep 2021 has no time-based output
inline void output_reset_dt(LAMMPS_NS::Output *output)
{
#if DMP_LAMMPS_VERSION >= 20250204
  output->reset_dt();
#else
  (void) output;
#endif
}

}    // namespace compat
}    // namespace dmp

#endif
