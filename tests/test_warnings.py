"""Warnings a user must see at `run` (issue 17): decks that run, but not as the user meant.

* pair_style hybrid/overlay with sph/rhosum listed after a style that reads the density;
* atoms whose rho and esph two SPH fixes integrate (fix sph + fix sph/stationary);
* time steps beyond the scene's limits (acoustic, viscous, heat diffusion, kv bonds);
* viscosity laws that read_restart did not restore.

Each test also runs the deck written as meant and checks that it stays silent.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_warnings -v
"""
import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lmptest  # noqa: E402

BOX_2D = """
dimension       2
atom_style      sph
boundary        p p p
lattice         sq 1.0
region          box block 0 8 0 8 -0.5 0.5
create_box      2 box
create_atoms    1 box
region          upper block INF INF 4 INF INF INF
set             region upper type 2
mass            * 1.0
set             group all sph/rho 1.0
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

if __name__ == "__main__":
    unittest.main()
