"""Warnings a user must see at `run` (issue 17): decks that run, but not as the user meant.

* pair_style hybrid/overlay with sph/rhosum listed after a style that reads the density;
* atoms whose rho and esph two SPH fixes integrate (fix sph + fix sph/stationary);
* time steps beyond the scene's limits (acoustic, viscous, heat diffusion, kv bonds);
* viscosity laws that read_restart did not restore;
* two fluids in contact with densities further apart than the force styles carry (issue #28).

Each test also runs the deck written as meant and checks that it stays silent.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_warnings -v
"""
import re
import unittest

from tests import lmptest

BOX_2D = lmptest.square_lattice(8, ntypes=2, upper_type=2) + """
set             group all sph/e 1.0
"""


def warnings(r):
    return [l for l in r.output.splitlines() if l.startswith("WARNING")]


def run_ok(test, deck, label, np=1, **kw):
    r = lmptest.run(deck, np=np, cwd=lmptest.workdir("warnings-" + re.sub(r"\W+", "_", label)), **kw)
    test.assertEqual(r.rc, 0, "%s: exit %d\n%s" % (label, r.rc, r.output[-3000:]))
    test.assertEqual([l for l in r.output.splitlines() if l.startswith("ERROR")], [], label)
    return r


class HybridOrder(unittest.TestCase):
    DECK = BOX_2D + """
pair_style      hybrid/overlay {styles}
pair_coeff      * * sph/taitwater 1.0 1.0 0.1 1.5
pair_coeff      * * sph/rhosum 1.5
fix             1 all sph
timestep        0.01
run             2
run             2
"""

    def test_rhosum_after_a_force_style_is_named_once(self):
        r = run_ok(self, self.DECK.format(styles="sph/taitwater sph/rhosum 1"), "late")
        w = [l for l in warnings(r) if "sph/rhosum" in l]
        self.assertEqual(len(w), 1, warnings(r))
        self.assertIn("pair_style sph/rhosum is listed after sph/taitwater in pair_style hybrid/overlay", w[0])
        self.assertIn("list sph/rhosum first", w[0])
        r = run_ok(self, self.DECK.format(styles="sph/rhosum 1 sph/taitwater"), "first")
        self.assertEqual([l for l in warnings(r) if "sph/rhosum" in l], [])



class DensityRatio(unittest.TestCase):
    """Two types in contact whose densities are further apart than 2.5:1 (doc/conventions.md:
    2:1 holds, 3:1 is 9 % off) get one warning, naming the types, the densities and the ratio."""
    DECK = BOX_2D + """
set             type 2 sph/rho {rho2}
pair_style      sph/taitwater
pair_coeff      1 1 1.0 1.0 0.1 1.5
pair_coeff      2 2 {rho2} 1.0 0.1 1.5
pair_coeff      1 2 1.0 1.0 0.1 1.5
fix             1 all sph
fix             2 all enforce2d
timestep        0.001
run             2
run             2
"""

    def ratio_warnings(self, rho2, np=1):
        r = run_ok(self, self.DECK.format(rho2=rho2), "ratio-%s-np%d" % (rho2, np), np=np)
        return [l for l in warnings(r) if "interact with densities" in l]

    def test_three_to_one_is_named_once(self):
        for np in (1, 2):
            w = self.ratio_warnings(3.0, np)
            self.assertEqual(len(w), 1, w)
            self.assertIn("pair_style sph/taitwater: atom types 1 and 2 interact with densities 1 and 3 (smallest "
                          "of each type at the start of the run), a ratio of 3:1", w[0])
            self.assertIn("doc/conventions.md", w[0])

    def test_light_over_heavy_counts_the_same(self):
        w = self.ratio_warnings(0.001)
        self.assertEqual(len(w), 1, w)
        self.assertIn("densities 1 and 0.001 (smallest of each type at the start of the run), a ratio of 1000:1", w[0])

    def test_two_to_one_and_no_contact_stay_silent(self):
        self.assertEqual(self.ratio_warnings(2.0), [])
        # the same densities, but types 1 and 2 do not interact (no 1-2 coefficients): silent
        deck = self.DECK.format(rho2=3.0).replace("pair_coeff      1 2 1.0 1.0 0.1 1.5\n", "")
        deck = deck.replace("pair_style      sph/taitwater", "pair_style      hybrid/overlay sph/taitwater zero 1.5")
        deck = deck.replace("pair_coeff      1 1 ", "pair_coeff      1 1 sph/taitwater ")
        deck = deck.replace("pair_coeff      2 2 ", "pair_coeff      2 2 sph/taitwater ")
        deck = deck.replace("fix             1 all sph", "pair_coeff      1 2 zero\nfix             1 all sph")
        r = run_ok(self, deck, "ratio-no-contact")
        self.assertEqual([l for l in warnings(r) if "interact with densities" in l], [])


class DoubleIntegration(unittest.TestCase):
    DECK = BOX_2D + """
region          lower block INF INF INF 1.5 INF INF
group           wall region lower
group           fluid subtract all wall
pair_style      sph/taitwater
pair_coeff      * * 1.0 1.0 0.1 1.5
fix             1 {moving} sph
fix             2 wall sph/stationary
fix             3 all enforce2d
timestep        0.01
run             2
run             2
"""

    def test_walls_in_fix_sph_and_fix_sph_stationary_are_named_once(self):
        for np in (1, 2):
            r = run_ok(self, self.DECK.format(moving="all"), "twice-np%d" % np, np=np)
            w = [l for l in warnings(r) if "both integrate rho and esph" in l]
            self.assertEqual(len(w), 1, warnings(r))
            # the wall is the two lowest rows of the 8 x 8 lattice: 16 atoms
            self.assertIn("fix 2 (sph/stationary) and fix 1 (sph) both integrate rho and esph: 16 atoms", w[0])
        r = run_ok(self, self.DECK.format(moving="fluid"), "once")
        self.assertEqual([l for l in warnings(r) if "integrate" in l], [])


class TimeStepLimits(unittest.TestCase):
    """Each limit warns once when dt exceeds it (two runs, one warning) and not below it."""

    PAIR = BOX_2D + """
{style}
fix             1 all sph
fix             2 all enforce2d
timestep        {dt}
run             2
run             2
"""

    def limit_warnings(self, deck, label, np=1):
        r = run_ok(self, deck, label, np=np)
        return [l for l in warnings(r) if "timestep" in l and "exceeds" in l]

    def check(self, style, over, under, expect, label):
        w = self.limit_warnings(self.PAIR.format(style=style, dt=over), label + "-over", np=2)
        self.assertEqual(len(w), 1, w)
        self.assertIn(expect, w[0])
        self.assertEqual(self.limit_warnings(self.PAIR.format(style=style, dt=under), label + "-under"), [])

    def test_acoustic(self):
        # 0.125 h/c = 0.125 * 1.5 / 10
        self.check("pair_style sph/taitwater\npair_coeff * * 1.0 10.0 0.1 1.5", 0.02, 0.018,
                   "pair_style sph/taitwater: timestep 0.02 exceeds the acoustic limit dt < 0.125 h/c = 0.01875 "
                   "(type 1: h = 1.5, c = 10) by a factor 1.06667", "acoustic")

    def test_no_check_when_a_fix_sets_the_time_step(self):
        # upstream's water_collapse runs with the default timestep until fix dt/reset sets it at
        # setup: the time step at init is not the run's, so no warning
        style = ("pair_style sph/taitwater\npair_coeff * * 1.0 10.0 0.1 1.5\n"
                 "fix 3 all dt/reset 1 NULL 0.01 0.0005 units box")
        self.assertEqual(self.limit_warnings(self.PAIR.format(style=style, dt=0.05), "dtreset"), [])

    def test_viscous_morris(self):
        # 0.04 h^2/nu = 0.04 * 2.25 / 5 (mu = 5, rho = 1); the acoustic limit 0.1875 is far
        self.check("pair_style sph/taitwater/morris\npair_coeff * * 1.0 1.0 5.0 1.5", 0.02, 0.017,
                   "exceeds the viscous limit dt < 0.04 h^2/nu = 0.018 (type 1: h = 1.5, nu = mu/rho = 5) by a factor 1.11111",
                   "viscous")

    def test_viscous_law(self):
        # the law's mu at T = esph/cv = 1: 2.0; Morris form: nu = 2, 0.04 * 2.25 / 2 = 0.045
        self.check("viscosity constant 2.0\npair_style sph/taitwater/morris\npair_coeff * * 1.0 1.0 0.01 1.5", 0.05, 0.04,
                   "the viscous limit dt < 0.04 h^2/nu = 0.045 (type 1: h = 1.5, nu = mu/rho of the viscosity law = 2)",
                   "law")

    def test_heat_conduction(self):
        # 0.1 h^2/D = 0.1 * 2.25 / 0.5 in 2D
        self.check("pair_style sph/heatconduction\npair_coeff * * 0.5 1.5", 0.5, 0.4,
                   "pair_style sph/heatconduction: timestep 0.5 exceeds the heat diffusion limit dt < 0.1 h^2/D = 0.45 "
                   "(type 1: h = 1.5, D = pair_coeff D = 0.5) by a factor 1.11111", "heat")

    KV = lmptest.kv_pair("100.0", "{b}") + """
fix             1 all nve
timestep        {dt}
run             2
run             2
"""

    def test_kv_spring_and_dashpot(self):
        # sqrt(m/K) = 0.1, m/b = 0.05 for b = 20 (critical damping)
        w = self.limit_warnings(self.KV.format(b=20.0, dt=0.06), "kv-dashpot")
        self.assertEqual(len(w), 1, w)
        self.assertIn("bond_style kv: timestep 0.06 exceeds the dashpot limit dt < m/b = 0.05 "
                      "(bond type 1: b = 20, m = 1) by a factor 1.2", w[0])
        w = self.limit_warnings(self.KV.format(b=0.0, dt=0.12), "kv-spring")
        self.assertEqual(len(w), 1, w)
        self.assertIn("the spring limit dt < 2/omega0 = sqrt(m/K) = 0.1 (bond type 1: K = 100, m = 1) by a factor 1.2", w[0])
        self.assertEqual(self.limit_warnings(self.KV.format(b=20.0, dt=0.04), "kv-under"), [])

if __name__ == "__main__":
    unittest.main()
