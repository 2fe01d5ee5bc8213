"""Damaged restart files end in exit 0 or a clean ERROR (exit 1), never a signal or a hang.

Restart files are binary and carry no checksum: LAMMPS unpacks whatever it finds. For every
lammps-dmp style family a restart is written after 10 steps of the corresponding case of
tests/test_invariance.py (bulk geometry):

  taitwater                 an SPH force style without viscosity laws
  viscosity-morris-...      per-type viscosity laws (their section of the restart file, the
                            internal fix DMP_VISCOSITY, is read back: the continuation gives no
                            `viscosity` command of its own)
  bond-kv-in-sph-liquid     bond_style kv with atom_style hybrid sph bond
  hybrid-...-heatgasliquid  sph/heatgasliquid

and damaged in seeded ways: a third of the cases truncated at a random length, the others with
1, 4 or 16 random bytes changed. Each damaged file is read by the continuation deck of
tests/test_restart.py (styles re-specified) and run for 5 steps, on 1 or 2 ranks (cases
alternate). Every case must end with exit status 0, or 1 with an `ERROR:` line; a signal, any
other status or a hang (timeout) fails the test. The outcomes are counted by the check that
caught them and printed (stderr).

Bounded form (tests/run-all): DMP_CORRUPTION_CASES cases, default 48 (12 per family). The long
form: DMP_CORRUPTION_CASES=1000 (or more) /usr/bin/python3 -m unittest tests.test_restart_corruption
(about 20 min on 2 cores). DMP_CORRUPTION_SEED changes the seed (default 29).

Before the fix of issue #29 (main at c8ed8bf) these 48 cases gave 5 segmentation faults (LAMMPS'
special-list build and bond_style kv's init on damaged bonds and types) and 1 hang (LAMMPS'
read_restart stepping over records by a damaged length field on 2 ranks).

Beside the random cases, targeted ones, for atom_style sph and hybrid sph bond: an atom's type,
a position (not finite, or far outside the box), a velocity and a bond count replaced in the
file name the atom, the field, the value and the file; a digit of the viscosity section changed
is caught by that section's checksum (every one-byte change: rust/sph/viscosity/tests.rs).

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_restart_corruption -v
"""
import collections
import os
import random
import re
import struct
import subprocess
import sys
import unittest
from concurrent.futures import ThreadPoolExecutor

from tests import lmptest
from tests import test_invariance as inv
from tests import test_restart as tr

FAMILIES = [
    "taitwater",
    "viscosity-morris-per-type-heatconduction-fullstationary",
    "bond-kv-in-sph-liquid",
    "hybrid-taitwater-heatgasliquid",
]
CASES = int(os.environ.get("DMP_CORRUPTION_CASES", "48"))
SEED = int(os.environ.get("DMP_CORRUPTION_SEED", "29"))
TIMEOUT = 40  # seconds per case; a healthy case takes one or two
POOL = ThreadPoolExecutor(max_workers=2)

# Families whose damaged restarts still end in a signal or a hang on a LAMMPS version, printed but
# not asserted until they are mended (none now). Until 2026-12-20 on LAMMPS 4 Feb 2025, seed 29:
# kv-bond restarts with a damaged bond count (case 26 segfaulted in AtomVec::unpack_restart on 1
# rank, case 6 hung on 2); the record walk now reads each record's counts against the header.
KNOWN_FAILURES = {}

# the checks that catch damage, by the text of their ERROR line (first match wins)
CHECKS = [
    ("read_restart record walk (record length field)", r"read_restart \S+: atom record"),
    ("read_restart record walk (x, v finite; x near the box)", r"read_restart \S+: atom \d+ has [xv]\["),
    ("read_restart record walk (bond counts, record fields)", r"read_restart \S+: atom \d+ (has num_|'s record)"),
    ("atom_style sph read check (type, non-finite field, position, mass)", r"atom_style sph: read_restart"),
    ("viscosity section check", r"viscosity: the restart file's viscosity laws"),
    ("LAMMPS: file ends early", r"Unexpected end of|end of restart file|Unexpected end"),
    ("LAMMPS: atoms not assigned", r"Did not assign all restart atoms"),
    ("LAMMPS: invalid flag or header", r"Invalid flag|Invalid .* in restart|restart file|Invalid"),
    ("LAMMPS: allocation", r"Failed to (re)?allocate"),
    ("lammps-dmp per-atom run checks (pair styles, fix sph)", r"atom \d+"),
]


def writer_deck(case):
    d = inv.deck(case, "bulk", "* * *").replace("compute         msd all msd\n", "").replace(" c_msd[4]", "")
    return d.replace("run             %d\n" % inv.STEPS, "run 10\nwrite_restart base.restart\n")


def reader_deck(case):
    """The continuation of tests/test_restart.py, 5 steps; the viscosity laws come from the file."""
    head = "newton %s\nread_restart damaged.restart\n" % inv.CASES[case].get("newton", "on")
    body = "".join(l + "\n" for l in tr.restyle(case).splitlines() if not l.startswith("viscosity "))
    return head + body + "run 5\n"


_BASES = {}


def bases():
    """The undamaged restart file of each family (bytes), written once per test process."""
    if not _BASES:
        runs = list(POOL.map(lambda c: lmptest.run(writer_deck(c), cwd=lmptest.workdir("corrupt-base-" + c)), FAMILIES))
        for case, r in zip(FAMILIES, runs):
            if r.rc != 0:
                raise AssertionError("%s: writing the restart failed:\n%s" % (case, r.output[-3000:]))
            with open(r.path("base.restart"), "rb") as fh:
                _BASES[case] = fh.read()
    return _BASES


def damage(data, rng):
    """A damaged copy of `data` and a word on how it was damaged."""
    if rng.random() < 1 / 3:
        n = rng.randrange(0, len(data))
        return data[:n], "truncated at %d of %d bytes" % (n, len(data))
    k = rng.choice([1, 4, 16])
    b = bytearray(data)
    where = sorted(rng.randrange(len(b)) for _ in range(k))
    for w in where:
        b[w] = (b[w] + rng.randrange(1, 256)) % 256
    return bytes(b), "%d byte(s) changed at %s" % (k, where[:4] + (["..."] if k > 4 else []))


def run_damaged(case, data, np, name):
    cwd = lmptest.workdir("corrupt-" + name)
    with open(os.path.join(cwd, "damaged.restart"), "wb") as fh:
        fh.write(data)
    try:
        r = lmptest.run(reader_deck(case), np=np, cwd=cwd, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return None
    return r


def classify(r):
    """The outcome: 'ran', the check that caught it, or a failure ('signal ...', 'hang', ...)."""
    if r is None:
        return "FAIL: hang (timeout %d s)" % TIMEOUT
    if r.rc == 0:
        return "ran"
    if r.rc < 0 or r.rc > 128:
        return "FAIL: signal/status %d" % r.rc
    errors = r.errors()
    if r.rc != 1 or not errors or any(s in r.output for s in ["Segmentation fault", "panicked", "internal error"]):
        return "FAIL: exit %d, ERROR lines %r" % (r.rc, errors[:1])
    for name, pattern in CHECKS:
        if re.search(pattern, errors[0]):
            return name
    return "other ERROR"


class RandomDamage(unittest.TestCase):
    def test_damaged_restarts_end_in_exit_0_or_an_error(self):
        base = bases()
        rng = random.Random(SEED)
        jobs = []
        for n in range(CASES):
            case = FAMILIES[n % len(FAMILIES)]
            np = 1 + (n // len(FAMILIES)) % 2
            data, how = damage(base[case], rng)
            jobs.append((n, case, np, data, how))
        outcomes = list(POOL.map(lambda j: (j, classify(run_damaged(j[1], j[3], j[2], "%d" % j[0]))), jobs))
        counts = collections.Counter(o for _, o in outcomes)
        per_family = collections.Counter((j[1], o) for j, o in outcomes)
        print("\n[restart corruption] %d cases (seed %d), %d families, 1 and 2 ranks:" % (CASES, SEED, len(FAMILIES)),
              file=sys.stderr)
        for o, c in counts.most_common():
            print("  %5d  %s" % (c, o), file=sys.stderr)
        for case in FAMILIES:
            print("  %s: %s" % (case, ", ".join("%s %d" % (o[:48], c) for (f, o), c in sorted(per_family.items())
                                               if f == case)), file=sys.stderr)
        failed = ["case %d (%s, %d ranks, %s): %s, in %s" % (j[0], j[1], j[2], j[4], o, lmptest.OUT) for j, o in outcomes
                  if o.startswith("FAIL")]
        known = KNOWN_FAILURES.get(lmptest.lammps_version(), set())
        for f in failed:
            if any("(%s," % k in f for k in known):
                print("  KNOWN, not yet mended (issue #29 stays open): %s" % f, file=sys.stderr)
        self.assertEqual([f for f in failed if not any("(%s," % k in f for k in known)], [])


# ---- targeted damage: the per-atom section of a restart file holds, per atom, its record length,
# x (3 doubles), tag, type, mask, image (integers stored in the bits of a double), v (3 doubles),
# then the fields of the atom style (AtomVec::pack_restart): for atom_style sph rho, esph, cv,
# vest; for hybrid sph bond these and then molecule, num_bond, bond_type[num_bond],
# bond_atom[num_bond]. An atom's record is found by its x (from a dump written beside the
# restart), so that one value can be replaced.


class TargetedDamage(unittest.TestCase):
    CASE = "taitwater"

    @classmethod
    def setUpClass(cls):
        deck = writer_deck(cls.CASE).replace("write_restart base.restart\n",
                                                "write_restart base.restart\nwrite_dump all custom atoms.dump id type "
                                                "x y z vx vy vz modify format float %.17g\n")
        r = lmptest.run(deck, cwd=lmptest.workdir("corrupt-targeted-base-" + cls.CASE))
        assert r.rc == 0, r.output[-3000:]
        with open(r.path("base.restart"), "rb") as fh:
            cls.base = fh.read()
        cls.atoms = lmptest.read_dump(r.path("atoms.dump"))[0]

    def record(self, k):
        """Offset of atom k's (index in the dump) x in the file: its three doubles."""
        x = struct.pack("<3d", self.atoms["x"][k], self.atoms["y"][k], self.atoms["z"][k])
        at = self.base.find(x)
        self.assertGreater(at, 0, "atom %d's position not found in the restart file" % k)
        self.assertEqual(self.base.find(x, at + 1), -1)
        return at

    def read_with(self, data, np=1):
        r = run_damaged(self.CASE, data, np, "targeted-" + self.CASE)
        self.assertIsNotNone(r, "hang")
        self.assertEqual(r.rc, 1, r.output[-3000:])
        self.assertEqual(len(set(r.errors())), 1, r.errors())
        return r.errors()[0]

    def replace(self, at, value, fmt="<d"):
        b = bytearray(self.base)
        b[at:at + 8] = struct.pack(fmt, value)
        return bytes(b)

    def test_type_out_of_range_is_named(self):
        k = 7
        at = self.record(k)
        tag = int(self.atoms["id"][k])
        self.assertEqual(struct.unpack("<q", self.base[at + 24:at + 32])[0], tag)
        for np in (1, 2):
            err = self.read_with(self.replace(at + 32, 9, "<q"), np)
            self.assertIn("atom_style sph: read_restart damaged.restart: atom %d has type 9, outside the box's atom "
                          "types 1-1" % tag, err)

    def test_non_finite_velocity_is_named(self):
        k = 11
        at = self.record(k)
        tag = int(self.atoms["id"][k])
        for np in (1, 2):
            err = self.read_with(self.replace(at + 64, float("nan")), np)
            self.assertIn("read_restart damaged.restart: atom %d has v[y] = nan (must be finite)" % tag, err)

    def test_position_far_outside_the_box_is_named(self):
        # read_restart's remap steps a periodic coordinate back by a box length at a time: for
        # x = 1e300 that never ends (a hang on 2 ranks on LAMMPS 4 Feb 2025 before this check)
        k = 9
        at = self.record(k)
        tag = int(self.atoms["id"][k])
        for np in (1, 2):
            err = self.read_with(self.replace(at + 8, 1e300), np)
            self.assertRegex(err, r"read_restart damaged.restart: atom %d has x\[y\] = %s, more than a box length "
                                  r"outside the file's box \(\S+ to \S+\)" % (tag, re.escape("%.17g" % 1e300)))

    def test_non_finite_position_is_named_before_lammps_remaps_it(self):
        # read_restart remaps x into a periodic box as it unpacks (always since 2022), which turns
        # a NaN into the box's lower bound: the record walk before it names the atom
        k = 3
        at = self.record(k)
        tag = int(self.atoms["id"][k])
        for np in (1, 2):
            err = self.read_with(self.replace(at, float("nan")), np)
            self.assertIn("read_restart damaged.restart: atom %d has x[x] = nan (must be finite)" % tag, err)


class TargetedBondDamage(TargetedDamage):
    """A damaged bond count: LAMMPS unpacks as many bonds as the record says, past the atom's rows
    of bond_type and bond_atom (a segfault on LAMMPS 4 Feb 2025 before the record walk knew it)."""
    CASE = "bond-kv-in-sph-liquid"
    NUM_BOND = 17 * 8  # bytes from x: x[3] tag type mask image v[3] rho esph cv vest[3] molecule

    def test_bond_count_beyond_the_files_maximum_is_named(self):
        k = 5
        at = self.record(k)
        tag = int(self.atoms["id"][k])
        nbond = struct.unpack("<q", self.base[at + self.NUM_BOND:at + self.NUM_BOND + 8])[0]
        self.assertTrue(0 <= nbond <= 4, "atom %d's num_bond read as %d: the record layout moved" % (tag, nbond))
        for np in (1, 2):
            for bad in (1000, -1):
                err = self.read_with(self.replace(at + self.NUM_BOND, bad, "<q"), np)
                self.assertRegex(err, r"read_restart damaged.restart: atom %d has num_bond = %d, outside 0 to the "
                                      r"file's \d+ per atom" % (tag, bad))
