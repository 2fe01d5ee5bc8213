"""LAMMPS commands that build a new Atom or a new LAMMPS instance must see lammps-dmp's atom
styles: `replicate` (a new Atom, whose registry LAMMPS fills with its built-in styles only),
`-restart2data` (a new instance reading a restart file), through bin/lmp-dmp on 1 and 2 ranks
and through Python. Each replicated atom must carry its SPH fields (rho, esph, cv).

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_atom_commands -v
"""
import os
import unittest

from tests import lmptest

# a 4 x 4 lattice of particles whose rho, esph and cv are set from their ids, replicated 2 x 2
BOX = """
dimension 2
atom_style {style}
lattice sq 1.0
region box block 0 4 0 4 -0.5 0.5
create_box {create_box} box{create_extra}
create_atoms 1 box
mass * 1.0
variable r atom 1.0+0.01*id
variable e atom 2.0+0.1*id
variable c atom 3.0+0.001*id
set group all sph/rho v_r
set group all sph/e v_e
set group all sph/cv v_c
"""
STYLES = {
    "sph": dict(style="sph", create_box="1", create_extra=""),
    "meso": dict(style="meso", create_box="1", create_extra=""),
    "hybrid sph bond": dict(style="hybrid sph bond", create_box="1",
                            create_extra=" bond/types 1 extra/bond/per/atom 2"),
}
SUMS = """
compute rho all property/atom rho
compute esph all property/atom esph
compute cv all property/atom cv
compute srho all reduce sum c_rho
compute sesph all reduce sum c_esph
compute scv all reduce sum c_cv
thermo_style custom step atoms c_srho c_sesph c_scv
thermo_modify norm no format float %.15g
run 0
"""


def expected_sums(n=16, copies=4):
    ids = range(1, n + 1)
    return (copies * sum(1.0 + 0.01 * i for i in ids), copies * sum(2.0 + 0.1 * i for i in ids),
            copies * sum(3.0 + 0.001 * i for i in ids))


class Replicate(unittest.TestCase):
    def check_sums(self, row, label):
        self.assertEqual(int(row[1]), 64, f"{label}: atoms after replicate 2 2 1")
        for got, want, name in zip(row[2:5], expected_sums(), ("rho", "esph", "cv")):
            self.assertAlmostEqual(got, want, delta=1e-9 * want, msg=f"{label}: sum of {name}")

    def test_replicate_keeps_the_sph_fields(self):
        for name, fmt in STYLES.items():
            for np in (1, 2):
                with self.subTest(atom_style=name, np=np):
                    deck = BOX.format(**fmt) + "replicate 2 2 1\n" + SUMS
                    r = lmptest.run(deck, np=np)
                    self.assertEqual(r.rc, 0, f"atom_style {name}, np={np}:\n{r.output[-1500:]}")
                    self.assertEqual(r.errors(), [])
                    self.check_sums(r.thermo()[-1], f"atom_style {name}, np={np}")

    def test_replicate_then_run(self):
        """A replicated SPH box runs: the same thermo on 1 and 2 ranks (velocities from the
        positions and a uniform density: create_atoms numbers the atoms by rank)."""
        deck = BOX.format(**STYLES["sph"]) + """set group all sph/rho 1.0
replicate 2 2 1
pair_style sph/taitwater
pair_coeff * * 1.0 1.0 1.0 1.5
fix 1 all sph
velocity all create 0.1 4928 dist gaussian loop geom
thermo 10
thermo_style custom step ke pe press
thermo_modify format float %.15g
run 50
"""
        rows = {}
        for np in (1, 2):
            r = lmptest.run(deck, np=np)
            self.assertEqual(r.rc, 0, r.output[-1500:])
            rows[np] = r.thermo()
        self.assertEqual(len(rows[1]), 6)
        for a, b in zip(rows[1], rows[2]):
            self.assertLess(lmptest.max_rel_diff(a, b), 1e-9, f"np 1 vs 2: {a} {b}")

    def test_replicate_from_python(self):
        code = """
import lammps_dmp, lammps
lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none"])
lammps_dmp.load(lmp)
lmp.commands_string('''%s''')
lmp.command("replicate 2 2 1")
lmp.command("run 0")
rho = lmp.numpy.extract_atom("rho")[:lmp.extract_setting("nlocal")]  # (4 Feb 2025 appends the ghosts)
print("ATOMS", lmp.get_natoms(), "SUMRHO %%.15g" %% float(sum(rho)))
""" % BOX.format(**STYLES["sph"])
        r = lmptest.run_python(code)
        self.assertEqual(r.rc, 0, r.output[-1500:])
        words = [l for l in r.stdout.splitlines() if l.startswith("ATOMS")][0].split()
        self.assertEqual(int(words[1]), 64)
        self.assertAlmostEqual(float(words[3]), expected_sums()[0], delta=1e-9 * expected_sums()[0])


class RestartToData(unittest.TestCase):
    def test_restart2data_writes_the_sph_columns(self):
        """`lmp -restart2data` reads a restart file of atom_style sph in a new instance and
        writes a data file whose Atoms lines hold rho, esph and cv."""
        wd = lmptest.workdir("restart2data")
        r = lmptest.run(BOX.format(**STYLES["sph"]) + "write_restart box.restart\n", cwd=wd)
        self.assertEqual(r.rc, 0, r.output[-1500:])
        r = lmptest.run("", cwd=wd, stdin_deck=True, args=["-restart2data", "box.restart", "box.data"])
        self.assertEqual(r.rc, 0, r.output[-1500:])
        with open(os.path.join(wd, "box.data")) as fh:
            text = fh.read()
        self.assertIn("Atoms # sph", text)
        atoms = text.split("Atoms # sph")[1].strip().split("\n\n")[0].splitlines()
        self.assertEqual(len(atoms), 16)
        for line in atoms:
            w = line.split()
            i = int(w[0])
            # id type rho esph cv x y z (image flags may follow)
            self.assertAlmostEqual(float(w[2]), 1.0 + 0.01 * i, delta=1e-12)
            self.assertAlmostEqual(float(w[3]), 2.0 + 0.1 * i, delta=1e-12)
            self.assertAlmostEqual(float(w[4]), 3.0 + 0.001 * i, delta=1e-12)


if __name__ == "__main__":
    unittest.main()
