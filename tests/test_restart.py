"""Restart and data files with every style.

What LAMMPS stores (cpp-shim/): `atom_style sph` keeps rho, esph, cv and vest in restart files
(`fields_restart`) and rho, esph, cv, x, v in data files; `bond_style kv` keeps K, r0 and b of
every bond type in restart and data files. The SPH pair styles, like upstream's, do not store
their coefficients (`restartinfo = 0`; `pair_style hybrid` then stores nothing either), and no
fix stores anything.

(a) For every case of tests/test_invariance.py (bulk geometry: atoms flowing through the
    periodic boundaries): `run 50`, `write_restart` + `write_data`, `run 50`, against
    `read_restart` of that file, the styles re-specified (bond_style kv and its coefficients
    are not: they come from the restart file), `run 50`, on 1 and on 2 ranks. The thermo of the
    continuation must equal the uninterrupted run's to 1e-12 relative. (It is not bit-equal:
    the continuation's first force evaluation sums the pairs in another order; measured
    differences are a few 1e-16, see the printed table.) Note that read_restart keeps the
    deck's `newton` setting, not the file's: the continuation repeats it.
(b) The same continuation from the data file (read_data, `reset_timestep 50`): its thermo
    equals the uninterrupted run's exactly, and its final write_data equals the uninterrupted
    run's final write_data (header line aside). read_data + write_data of atom_style sph gives
    back the same file. On LAMMPS 4 Feb 2025 write_data prints numbers with 16 significant
    digits (`{:.16}`), one short of what a double needs to read back unchanged: there the data
    continuation starts from a state rounded in its last bit and must agree to 1e-12, as the
    restart continuation does, and the final data files to 1e-12 in every number.
(c) Reading the restart without re-specifying the pair style ends in LAMMPS' error naming the
    style that was not stored ("Must re-specify non-restarted pair style (sph/taitwater) after
    read_restart"); re-specifying the style without its coefficients ends in LAMMPS' "All pair
    coeffs are not set" (read_restart has printed "pair style sph/taitwater stores no restart
    info" before).

The largest differences measured are printed (stderr).
Run from the repository root:  /usr/bin/python3 -m unittest tests.test_restart -v
"""
import re
import sys
import unittest
from concurrent.futures import ThreadPoolExecutor

from tests import lmptest
from tests import test_invariance as inv

POOL = ThreadPoolExecutor(max_workers=2)
HALF = 50
# lines of a case's setup that a restart file keeps (bonds, special bonds, bond coefficients)
STORED = re.compile(r"^(create_bonds|bond_style|bond_coeff|special_bonds)\b")
MEASURED = {}


def full_deck(case):
    """The case's deck, run 50 + write_restart/write_data + run 50, without msd (its reference
    positions are not in the restart file)."""
    d = inv.deck(case, "bulk", "* * *").replace("compute         msd all msd\n", "").replace(" c_msd[4]", "")
    return d.replace("run             %d\n" % inv.STEPS,
                     "run %d\nwrite_restart half.restart\nwrite_data half.data\nrun %d\nwrite_data end.data\n" % (HALF, HALF))


def restyle(case):
    """The lines the continuation re-specifies: the case's styles, fixes, computes, thermo."""
    c = inv.CASES[case]
    lines = [l for l in c["body"].splitlines() if not STORED.match(l)]
    if c.get("dim", 2) == 2:
        lines.append("fix 2d all enforce2d")
    lines += ["thermo_style custom step ke pe press %s" % c["columns"],
              "thermo_modify norm no format float %.17g", "thermo 10"]
    return "\n".join(lines) + "\n"


def continued(case, source):
    if source == "restart":
        # read_restart keeps the deck's newton setting (default on), not the file's
        head = "newton %s\nread_restart half.restart\n" % inv.CASES[case].get("newton", "on")
    else:
        c = dict(atom_style="sph", box_extra="")
        c.update(inv.CASES[case])
        head = "units lj\ndimension %d\natom_style %s\nboundary p p p\nnewton %s\n" % (
            c.get("dim", 2), c["atom_style"], c.get("newton", "on"))
        if "bond" in c["atom_style"]:
            # the bond coefficients come from the data file's Bond Coeffs section
            head += "special_bonds lj/coul 0.0 1.0 1.0\nbond_style kv\n"
        head += "read_data half.data\nreset_timestep %d\ntimestep 0.01\n" % HALF
        # groups are not in data files
        head += "".join(l + "\n" for l in c.get("types", "").splitlines() if l.startswith("group"))
    return head + restyle(case) + "run %d\nwrite_data again.data\n" % HALF


def rows_from(rows, step):
    return [r for r in rows if r[0] >= step]


_FULL = {}


def full_runs():
    """The uninterrupted run of every case (run once per test process)."""
    if not _FULL:
        _FULL.update(zip(inv.CASES, POOL.map(
            lambda case: lmptest.run(full_deck(case), cwd=lmptest.workdir("restart-full-" + case)), inv.CASES)))
    return _FULL


# write_data prints doubles that read back unchanged (17 significant digits) before 4 Feb 2025
DATA_ROUND_TRIPS = lmptest.lammps_version() < 20250204


def data_diff(a, b):
    """Worst difference of two data files' numbers, relative to max(1, |a|, |b|); the words
    that are not numbers must be equal (inf where they are not, or the layouts differ)."""
    wa, wb = a.split(), b.split()
    if len(wa) != len(wb):
        return float("inf")
    worst = 0.0
    for x, y in zip(wa, wb):
        if x == y:
            continue
        try:
            fx, fy = float(x), float(y)
        except ValueError:
            return float("inf")
        worst = max(worst, abs(fx - fy) / max(1.0, abs(fx), abs(fy)))
    return worst


class RestartContinuation(unittest.TestCase):
    def check_case(self, case):
        full = full_runs()[case]
        self.assertEqual(full.rc, 0, full.output[-3000:])
        blocks = full.stdout.split("Step ")
        ref = rows_from(lmptest.parse_thermo("Step " + blocks[-1]), HALF)
        self.assertEqual(len(ref), HALF // 10 + 1)
        files = {"half.restart": "@" + full.path("half.restart"), "half.data": "@" + full.path("half.data")}
        jobs = [("restart", 1), ("restart", 2), ("data", 1)]
        runs = list(POOL.map(lambda j: lmptest.run(continued(case, j[0]), np=j[1], files=files,
                                                   cwd=lmptest.workdir("restart-%s-%s-np%d" % (case, j[0], j[1]))), jobs))
        for (source, np), r in zip(jobs, runs):
            self.assertEqual(r.rc, 0, "%s from %s on %d ranks:\n%s" % (case, source, np, r.output[-3000:]))
            self.assertEqual(r.errors(), [])
            got = r.thermo()
            self.assertEqual([row[0] for row in got], [row[0] for row in ref])
            d = lmptest.thermo_diff(ref, got)
            MEASURED[(case, source, np)] = d
            with self.subTest(source=source, np=np):
                if source == "data" and DATA_ROUND_TRIPS:
                    self.assertEqual(got, ref, "%s: the continuation from the data file differs by %.3g" % (case, d))
                else:
                    self.assertLess(d, 1e-12, "%s: continuation from %s on %d ranks differs by %.3g" % (case, source, np, d))
        # the data continuation ends in exactly the uninterrupted run's final state (header aside)
        with open(full.path("end.data")) as a, open(runs[2].path("again.data")) as b:
            ra, rb = a.read().split("\n", 1)[1], b.read().split("\n", 1)[1]
        if DATA_ROUND_TRIPS:
            self.assertEqual(ra, rb, "%s: the data continuation ends elsewhere than the uninterrupted run" % case)
        else:
            self.assertLess(data_diff(ra, rb), 1e-12, "%s: the data continuation ends elsewhere than the "
                            "uninterrupted run" % case)


def _make(case):
    def test(self):
        self.check_case(case)
    return test


for _case in inv.CASES:
    setattr(RestartContinuation, "test_" + re.sub(r"\W", "_", _case), _make(_case))


class DataFileRoundTrip(unittest.TestCase):
    def test_read_data_write_data_gives_the_same_file(self):
        deck = inv.deck("hybrid-rhosum-taitwater-heatconduction-stationary", "bulk", "* * *")
        deck = deck.replace("run             %d\n" % inv.STEPS, "run 20\nwrite_data one.data\n")
        r = lmptest.run(deck, cwd=lmptest.workdir("data-roundtrip"))
        self.assertEqual(r.rc, 0, r.output[-3000:])
        again = ("units lj\ndimension 2\natom_style sph\nboundary p p p\nread_data one.data\nwrite_data two.data\n")
        r2 = lmptest.run(again, files={"one.data": "@" + r.path("one.data")})
        self.assertEqual(r2.rc, 0, r2.output[-3000:])
        with open(r.path("one.data")) as a, open(r2.path("two.data")) as b:
            one, two = a.read().split("\n", 1)[1], b.read().split("\n", 1)[1]
        self.assertIn("Atoms # sph", one)
        self.assertIn("Velocities", one)
        self.assertEqual(one, two)


# pair styles that the restart file names but does not store, with the lines that re-specify
# the style alone (no pair_coeff) and the error that must follow at `run`
UNSTORED = {
    "taitwater": ("sph/taitwater", "pair_style sph/taitwater", "All pair coeffs are not set"),
    "nasgliquid-newton-off": ("sph/nasgliquid", "pair_style sph/nasgliquid", "All pair coeffs are not set"),
    "hybrid-taitwater-heatgasliquid": (
        "hybrid/overlay",
        "pair_style hybrid/overlay sph/taitwater sph/heatgasliquid liquid 1 1.0 1.0 1.0 0.8 gas 2 0.1",
        "All pair coeffs are not set"),
}


class UnstoredCoefficients(unittest.TestCase):
    def test_restart_without_the_pair_style_or_its_coefficients_is_an_error(self):
        for case, (style, alone, coeff_error) in UNSTORED.items():
            full = full_runs()[case]
            files = {"half.restart": "@" + full.path("half.restart")}
            fix = "fix 1 all sph\n"
            no_style = lmptest.run("read_restart half.restart\n" + fix + "run 10\n", files=files)
            no_coeff = lmptest.run("read_restart half.restart\n" + alone + "\n" + fix + "run 10\n", files=files)
            with self.subTest(case=case, what="no pair_style"):
                self.assertEqual(no_style.rc, 1, no_style.output[-2000:])
                self.assertTrue(any("Must re-specify non-restarted pair style (%s) after read_restart" % style in e
                                    for e in no_style.errors()), no_style.output[-2000:])
            with self.subTest(case=case, what="no pair_coeff"):
                self.assertEqual(no_coeff.rc, 1, no_coeff.output[-2000:])
                self.assertTrue(any(coeff_error in e for e in no_coeff.errors()), no_coeff.output[-2000:])


def tearDownModule():
    if MEASURED:
        sys.stderr.write("\nrestart/data continuation, largest relative thermo difference to the uninterrupted run:\n")
        for (case, source, np), d in sorted(MEASURED.items()):
            sys.stderr.write("  %-52s %-7s np %d  %.3g\n" % (case, source, np, d))


if __name__ == "__main__":
    unittest.main()
