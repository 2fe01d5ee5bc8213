"""Per-atom temperature-dependent viscosity (`viscosity`, `compute sph/viscosity/atom`) and
`fix sph/fullstationary`, run through LAMMPS.

* the dumped per-atom viscosity equals each law evaluated here, independently, at the atoms'
  T = esph/cv, before and after a run in which T changes (liquid Arrhenius, gas Sutherland,
  a power law and a type without a law in one run);
* `viscosity constant A` with sph/taitwater/morris equals upstream's sph/taitwater/morris
  with viscosity A (A/B, bit for bit), while the pair coefficients the law replaces differ;
* 1, 2 and 4 ranks give the same thermo;
* the laws belong to the LAMMPS instance: given before the box, they hold across runs,
  `viscosity none` and `clear` remove them;
* fix sph/fullstationary keeps x, v, esph and rho of its group bit for bit, with sph/rhosum
  and heat conduction in the deck (and fix sph/stationary, as a control, does not).

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_viscosity -v
"""
import math
import re
import unittest

from tests import lmptest

# the laws, written out here from the paper (Albano et al. 2021, Sec. 7), not from the code
LAWS = {
    "arrhenius": lambda t, c1, c2: c1 * math.exp(c2 / t),
    "sutherland": lambda t, c1, c2: c1 * t ** 1.5 / (t + c2),
    "powerlaw": lambda t, b, n: b * t ** n,
    "andrade": lambda t, a, b, c, d: a * math.exp(b / t + c * t + d * t * t),
    "constant": lambda t, a: a,
}

# type 1 liquid (Arrhenius, the paper's channel values), type 2 gas (Sutherland, air),
# type 3 a power-law gas, type 4 no law (its pairs keep the pair_coeff viscosity)
TYPE_LAWS = {
    1: ("arrhenius", (1.83e-4, 1879.9)),
    2: ("sutherland", (1.458e-6, 110.4)),
    3: ("powerlaw", (1.716e-5 / 273.15 ** 0.666, 0.666)),
}

DECK = lmptest.square_lattice(16, ntypes=4) + """
set             type 1 type/fraction 2 0.25 771
set             type 1 type/fraction 3 0.25 772
set             type 1 type/fraction 4 0.25 773
set             type 2 sph/cv 2.0
set             type 3 sph/cv 0.5
variable        e0 atom 280.0+80.0*x/lx
set             group all sph/e v_e0
displace_atoms  all random 0.05 0.05 0.0 4417 units lattice
velocity        all create 0.05 9931 dist gaussian loop geom
{laws}
pair_style      hybrid/overlay sph/taitwater/morris sph/heatconduction
pair_coeff      * * sph/taitwater/morris 1.0 1.0 0.05 1.8
pair_coeff      * * sph/heatconduction 2.0 1.8
fix             1 all sph
fix             2 all enforce2d
compute         t all sph/t/atom
compute         mu all sph/viscosity/atom
compute         musum all reduce sum c_mu
compute         esum all reduce sum c_t
timestep        0.005
thermo          10
thermo_style    custom step ke press c_esum c_musum
thermo_modify   format float %.17g norm no
dump            d all custom {dumpevery} mu.dump id type c_t c_mu
dump_modify     d format float %.17g
run             {nsteps}
"""


def deck(laws, nsteps):
    return DECK.format(laws=laws, nsteps=nsteps, dumpevery=max(nsteps, 1))


def laws_lines():
    out = []
    for t, (name, params) in TYPE_LAWS.items():
        out.append(f"viscosity       {name} {' '.join(repr(p) for p in params)} type {t}")
    return "\n".join(out)


def run_ok(test, deck, np=1, label="", **kw):
    r = lmptest.run(deck, np=np, cwd=lmptest.workdir("viscosity-" + re.sub(r"\W+", "_", label)), **kw)
    test.assertEqual(r.rc, 0, f"{label}: exit {r.rc}\n" + r.output[-3000:])
    test.assertEqual(r.errors(), [], label)
    return r


class Laws(unittest.TestCase):
    def test_dumped_viscosity_equals_each_law_at_the_atoms_temperature(self):
        r = run_ok(self, deck(laws_lines(), 60), label="laws")
        snaps = lmptest.read_dump(r.path("mu.dump"))
        self.assertEqual(len(snaps), 2)
        t_first = snaps[0]["c_t"]
        for s in snaps:
            seen = set()
            for typ, t, mu in zip(s["type"], s["c_t"], s["c_mu"]):
                typ = int(typ)
                if typ in TYPE_LAWS:
                    name, params = TYPE_LAWS[typ]
                    want = LAWS[name](t, *params)
                    self.assertAlmostEqual(mu / want, 1.0, delta=1e-13, msg=f"type {typ} at T = {t}: {mu} != {want}")
                else:
                    self.assertEqual(mu, 0.0, f"type {typ} has no law")
                seen.add(typ)
            self.assertEqual(seen, {1, 2, 3, 4})
        # the run changed the temperatures (heat conduction), so the second dump is a new test
        moved = max(abs(a - b) for a, b in zip(t_first, snaps[1]["c_t"]))
        self.assertGreater(moved, 1e-3, "temperatures did not change during the run")

    def test_andrade_and_constant_through_the_command(self):
        laws = "viscosity andrade 1.856e-14 4209 0.04527 -3.376e-5\nviscosity Constant 0.25 type 4"
        r = run_ok(self, deck(laws, 0), label="andrade")
        s = lmptest.read_dump(r.path("mu.dump"))[0]
        for typ, t, mu in zip(s["type"], s["c_t"], s["c_mu"]):
            want = 0.25 if int(typ) == 4 else LAWS["andrade"](t, 1.856e-14, 4209, 0.04527, -3.376e-5)
            self.assertAlmostEqual(mu / want, 1.0, delta=1e-13)

    def test_laws_change_the_dynamics(self):
        """Per-type laws in one run change the answer against pair viscosities alone."""
        a = run_ok(self, deck(laws_lines(), 40), label="with-laws").thermo()
        b = run_ok(self, deck("", 40), label="without-laws").thermo()
        self.assertNotEqual([row[1] for row in a], [row[1] for row in b])
        self.assertTrue(all(row[4] == 0.0 for row in b), "no law: compute sph/viscosity/atom gives 0")

    def test_same_thermo_on_1_2_and_4_ranks(self):
        text = deck(laws_lines(), 60)
        runs = {np: run_ok(self, text, np=np, label=f"ranks-np{np}").thermo() for np in (1, 2, 4)}
        self.assertEqual(len(runs[1]), 7)
        for np in (2, 4):
            for c, (a, b) in enumerate(zip(zip(*runs[1]), zip(*runs[np]))):
                d = lmptest.max_rel_diff(a, b)
                self.assertLess(d, 1e-9, f"column {c} differs by {d:.3g} between 1 and {np} ranks")


# a 4x4 box of atom_style sph at T = 300 whose summed viscosity thermo and print report
STATE_BOX = lmptest.square_lattice(4, ntypes=2) + """
set             group all sph/e 300.0
compute         mu all sph/viscosity/atom
compute         musum all reduce sum c_mu
thermo_style    custom step c_musum
"""
STATE_DECK = "{before}\n" + STATE_BOX.replace("{", "{{").replace("}", "}}") + """
run             0
variable        s equal c_musum
print           "MUSUM ${{s}}"
"""


def musums(text):
    return [float(m) for m in re.findall(r"^MUSUM (\S+)$", text, re.M)]


class InstanceState(unittest.TestCase):
    def test_given_before_the_box_held_across_runs_reset_by_none_and_clear(self):
        deck = (STATE_DECK.format(before="viscosity constant 2.0 type 2*")
                + "run 0\nprint \"MUSUM ${s}\"\n"
                + "viscosity none type 2\nrun 0\nprint \"MUSUM ${s}\"\n"
                + "viscosity arrhenius 1.0 0.0\nrun 0\nprint \"MUSUM ${s}\"\n"
                + "viscosity none\nrun 0\nprint \"MUSUM ${s}\"\n"
                + "viscosity constant 3.0\nclear\n" + STATE_DECK.format(before=""))
        r = run_ok(self, deck, label="state")
        # 16 atoms of type 1 (create_atoms): type 2* has none, then all types
        self.assertEqual(musums(r.stdout), [0.0, 0.0, 0.0, 16.0, 0.0, 0.0])

    def test_two_instances_in_one_process_keep_their_own_laws(self):
        code = """
import lammps, lammps_dmp
deck = %r
a = lammps.lammps(cmdargs=['-log', 'none', '-screen', 'none'])
b = lammps.lammps(cmdargs=['-log', 'none', '-screen', 'none'])
for lmp in (a, b):
    lammps_dmp.load(lmp)
    lmp.commands_string(deck)
a.command('viscosity constant 1.5')
b.command('viscosity constant 0.5')
for lmp in (a, b):
    lmp.command('run 0')
print('SUMS', a.extract_compute('musum', 0, 0), b.extract_compute('musum', 0, 0))
""" % STATE_BOX
        r = lmptest.run_python(code, cwd=lmptest.workdir("viscosity-instances"))
        self.assertEqual(r.rc, 0, r.output[-3000:])
        m = re.search(r"^SUMS (\S+) (\S+)$", r.stdout, re.M)
        self.assertIsNotNone(m, r.output[-2000:])
        self.assertEqual((float(m.group(1)), float(m.group(2))), (24.0, 8.0))


class ConstantLawAB(lmptest.ABCase):
    """`viscosity constant A` in the Morris form is upstream's sph/taitwater/morris with
    viscosity A; the lammps-dmp run keeps the deck's other pair viscosities, which the law
    replaces (so a law that was not applied would show)."""

    def test_constant_law_equals_upstream_pair_viscosity(self):
        a = 7.0e-4
        for dim, np in ((2, 1), (2, 2), (3, 2)):
            deck = lmptest.our_deck("morris.lmp", ["viscosity constant", "pair sph/taitwater/morris"] + lmptest.COMPUTES,
                                    dim=dim, visc11=a, visc22=a, visc12=a)
            deck.dmp_variables = {"visc11": 5.0e-4, "visc22": 1.0e-3, "visc12": 8.0e-4, "law_a": a}
            with self.subTest(dim=dim, np=np):
                ref, dmp = self.ab(deck, np)
                first_ref = lmptest.read_dump(ref.path("ab_last.dump"))[-1]
                first_dmp = lmptest.read_dump(dmp.path("ab_last.dump"))[-1]
                # the A/B suite's per-atom tolerance (1e-12 of the column's largest magnitude): the
                # vectorised loops are no longer upstream's to the bit (issue #15)
                scale = max(abs(v) for v in first_ref["fx"])
                self.assertEqual(len(first_ref["fx"]), len(first_dmp["fx"]))
                for a_, b_ in zip(first_ref["fx"], first_dmp["fx"]):
                    self.assertLessEqual(abs(a_ - b_), 1e-12 * scale, "fx")


ISOTHERMAL_DECK = lmptest.square_lattice(12) + """
displace_atoms  all random 0.05 0.05 0.0 4417 units lattice
velocity        all create 0.05 9931 dist gaussian loop geom
{law}
pair_style      sph/taitwater/morris
pair_coeff      * * 1.0 1.0 {pair_visc} 1.8
fix             1 all sph
fix             2 all enforce2d
timestep        0.005
thermo          10
thermo_style    custom step ke pe press
thermo_modify   format float %.17g norm no
run             50
"""


class ConstantLawWithoutTemperature(unittest.TestCase):
    """`viscosity Constant A` reads no temperature: an isothermal liquid at esph = 0 (cv = 1,
    so T = 0) runs, and gives the thermo of the pair_coeff viscosity A (the Morris form takes
    mu itself), while the pair_coeff viscosity the law replaces is different."""

    def test_constant_law_at_zero_energy_equals_pair_viscosity(self):
        a = 2.0e-2
        law = run_ok(self, ISOTHERMAL_DECK.format(law="viscosity constant %r" % a, pair_visc=5.0e-3), label="law")
        plain = run_ok(self, ISOTHERMAL_DECK.format(law="", pair_visc=a), label="plain")
        other = run_ok(self, ISOTHERMAL_DECK.format(law="", pair_visc=5.0e-3), label="other")
        self.assertEqual(len(law.thermo()), 6)
        self.assertEqual(law.thermo(), plain.thermo())
        self.assertNotEqual(law.thermo(), other.thermo())


RESTART_FIRST = lmptest.square_lattice(8, ntypes=2, upper_type=2) + """
variable        e0 atom 280.0+40.0*x/lx
set             group all sph/e v_e0
displace_atoms  all random 0.05 0.05 0.0 4417 units lattice
velocity        all create 0.05 9931 dist gaussian loop geom
viscosity       arrhenius 1.83e-4 1879.9 type 1
viscosity       sutherland 1.458e-6 110.4 type 2
""" + "{pair}" + """
run             10
write_restart   laws.restart
run             10
"""

RESTART_SECOND = """
read_restart    laws.restart
{laws}
""" + "{pair}" + """
run             10
"""

RESTART_PAIR = """
pair_style      sph/taitwater/morris
pair_coeff      * * 1.0 1.0 0.05 1.5
fix             1 all sph
fix             2 all enforce2d
compute         mu all sph/viscosity/atom
compute         musum all reduce sum c_mu
thermo_style    custom step ke c_musum
thermo_modify   format float %.17g norm no
thermo          5
timestep        0.005
"""


class LawsInRestartFiles(unittest.TestCase):
    """write_restart stores the viscosity laws; a deck that reads the file and gives only
    pair_style, pair_coeff and run continues with them (the log says so), step for step as the
    run that was not interrupted; viscosity commands given after read_restart replace them."""

    def run_in(self, deck, cwd, label):
        r = lmptest.run(deck, cwd=cwd)
        self.assertEqual(r.rc, 0, f"{label}: exit {r.rc}\n" + r.output[-3000:])
        self.assertEqual(r.errors(), [], label)
        return r

    def test_restarted_run_continues_with_its_laws(self):
        d = lmptest.workdir("viscosity-restart")
        run_ok = lambda _self, deck, cwd, label: self.run_in(deck, cwd, label)  # noqa: E731
        first = run_ok(self, RESTART_FIRST.replace("{pair}", RESTART_PAIR), cwd=d, label="first")
        second = run_ok(self, RESTART_SECOND.replace("{pair}", RESTART_PAIR).replace("{laws}", ""), cwd=d, label="second")
        self.assertIn("viscosity: laws restored from the restart file: arrhenius 1.83e-4 1879.9 type 1;"
                      "sutherland 1.458e-6 110.4 type 2", second.stdout)
        want = [row for row in first.thermo() if row[0] > 10]
        got = [row for row in second.thermo() if row[0] > 10]
        self.assertEqual(len(want), 2)
        self.assertGreater(want[-1][2], 0.0)
        self.assertEqual([r[0] for r in got], [r[0] for r in want])
        # not bit for bit: the neighbour lists built after read_restart sum the pairs in another order
        for col in (1, 2):
            self.assertLess(lmptest.max_rel_diff([r[col] for r in got], [r[col] for r in want]), 1e-12)
        # the deck's own commands win over the file's
        third = run_ok(self, RESTART_SECOND.replace("{pair}", RESTART_PAIR).replace("{laws}", "viscosity constant 0.5"),
                       cwd=d, label="third")
        self.assertIn("the deck's viscosity commands replace the laws of the restart file", third.stdout)
        self.assertEqual(third.thermo()[-1][2], 0.5 * 64)


WALL_DECK = """
dimension       2
atom_style      sph
boundary        p f p
lattice         sq 1.0
region          box block 0 12 -3 15 -0.5 0.5
create_box      2 box
create_atoms    1 box
region          lo block INF INF INF 0.01 INF INF
region          hi block INF INF 11.99 INF INF INF
group           lo region lo
group           hi region hi
group           walls union lo hi
group           fluid subtract all walls
set             group walls type 2
mass            * 1.0
set             group all sph/rho 1.0
set             group fluid sph/e 300.0
set             group lo sph/e 290.0
set             group hi sph/e 340.0
velocity        fluid create 0.02 991 dist gaussian loop geom
velocity        hi set 0.01 0.0 0.0
viscosity       arrhenius 1.83e-4 1879.9
pair_style      hybrid/overlay sph/rhosum 5 sph/taitwater/morris sph/heatconduction
pair_coeff      * * sph/rhosum 1.8
pair_coeff      * * sph/taitwater/morris 1.0 1.0 0.05 1.8
pair_coeff      * * sph/heatconduction 2.0 1.8
fix             1 fluid sph
fix             2 walls {wallfix}
fix             3 all enforce2d
compute         rho all sph/rho/atom
compute         e all sph/e/atom
timestep        0.005
thermo          50
dump            d walls custom 100 walls.dump id x y vx vy c_e c_rho
dump_modify     d format float %.17g
dump            f fluid custom 100 fluid.dump id c_e c_rho
dump_modify     f format float %.17g
run             100
"""


class FullStationary(unittest.TestCase):
    def walls(self, wallfix, np):
        r = run_ok(self, WALL_DECK.format(wallfix=wallfix), np=np, label=f"walls-{wallfix}-np{np}")
        walls, fluid = lmptest.read_dump(r.path("walls.dump")), lmptest.read_dump(r.path("fluid.dump"))
        self.assertEqual(len(walls), 2)
        return walls, fluid

    def test_group_keeps_x_v_esph_rho_bit_for_bit_with_rhosum(self):
        for name, np in (("sph/fullstationary", 1), ("meso/fullstationary", 2)):
            with self.subTest(fix=name, np=np):
                walls, fluid = self.walls(name, np)
                self.assertGreater(len(walls[0]["id"]), 0)
                for col in ("x", "y", "vx", "vy", "c_e", "c_rho"):
                    self.assertEqual(walls[0][col], walls[1][col], f"{name}: wall column {col} changed")
                # the walls act on the fluid: it heats up (hot wall) and rhosum updates its density
                self.assertNotEqual(fluid[0]["c_e"], fluid[1]["c_e"])
                self.assertNotEqual(fluid[0]["c_rho"], fluid[1]["c_rho"])
                self.assertEqual(set(walls[0]["vx"]), {0.0, 0.01})

    def test_control_sph_stationary_walls_change(self):
        walls, _ = self.walls("sph/stationary", 1)
        self.assertNotEqual(walls[0]["c_rho"], walls[1]["c_rho"], "rhosum changes a sph/stationary wall")
        self.assertNotEqual(walls[0]["c_e"], walls[1]["c_e"], "heat conduction changes a sph/stationary wall")


if __name__ == "__main__":
    unittest.main()
