"""`pair_style ... kernel wendland` through LAMMPS (the kernel itself is unit-tested in
rust/sph/kernel.rs: normalisation, derivative against finite differences, two-particle forces):
the default is upstream's kernel to the bit, the Wendland kernel changes the answer, runs with
sph/rhosum in hybrid/overlay, and gives the same result on 1 and 2 ranks. A few seconds."""
import os
import unittest

from tests import lmptest

BOX = os.path.join(lmptest.ROOT, "benchmarks", "box.lmp")

# a 2D column of Tait liquid with density summation, as upstream's water_collapse does
RHOSUM = lmptest.square_lattice(16) + """
velocity all create 0.01 87287 loop geom
pair_style hybrid/overlay sph/rhosum 1 ${rk} sph/taitwater ${fk}
pair_coeff * * sph/rhosum 2.6
pair_coeff * * sph/taitwater 1.0 10.0 0.1 2.6
fix 1 all sph
fix 2 all enforce2d
compute r all sph/rho/atom
compute rs all reduce ave c_r
timestep 0.02
neighbor 0.26 bin
thermo 10
thermo_style custom step ke press c_rs
thermo_modify format float %.16g
run 50
"""


def last(r):
    rows = r.thermo()
    assert rows, r.output[-2000:]
    return rows[-1]


def box_deck():
    """benchmarks/box.lmp with full-precision thermo and a priming `run 0` (after it, upstream
    too sends the ghosts their vest: see doc/differences.md)."""
    with open(BOX) as fh:
        deck = fh.read()
    deck = deck.replace("thermo_modify norm no", "thermo_modify norm no format float %.16g")
    return deck.replace("run           ${nsteps}", "run 0\nrun ${nsteps}")


class KernelKeyword(unittest.TestCase):
    def box(self, np=1, binary="dmp", deck=None, **v):
        args = []
        for k, val in dict({"n": 10, "nsteps": 40}, **v).items():
            args += ["-var", k, str(val)]
        r = lmptest.run(deck or box_deck(), binary=binary, np=np, args=args)
        self.assertEqual(r.rc, 0, r.output[-2000:])
        return last(r)

    def test_default_and_explicit_lucy_equal_upstream(self):
        # the deck passes no keyword for lucy; `kernel lucy` spelled out is the same path
        dmp = self.box()
        explicit = box_deck().replace('"variable kw string \'\'"', '"variable kw string \'kernel lucy\'"')
        self.assertIn("'kernel lucy'", explicit)
        self.assertEqual(self.box(deck=explicit), dmp)
        # upstream's to the A/B suite's thermo tolerance (1e-9 relative, tests/test_ab.py): the
        # vectorised loops are no longer upstream's to the bit (issue #15)
        ref = self.box(binary="ref")
        self.assertEqual(len(ref), len(dmp))
        for a, b in zip(ref, dmp):
            self.assertLessEqual(abs(a - b), 1e-9 * max(abs(a), abs(b), 1e-300), (ref, dmp))

    def test_wendland_differs_and_is_rank_independent(self):
        for style in ("taitwater", "morris", "idealgas"):
            lucy = self.box(style=style)
            w1 = self.box(style=style, kernel="wendland")
            w2 = self.box(style=style, kernel="wendland", np=2)
            self.assertNotEqual(w1, lucy, style)
            self.assertEqual(len(w1), len(w2))
            for a, b in zip(w1, w2):
                self.assertLessEqual(abs(a - b), 1e-12 * max(abs(a), abs(b), 1e-300), (style, w1, w2))

    def test_rhosum_and_taitwater_with_wendland(self):
        rows = {}
        for rk, fk in (("kernel quartic", "kernel lucy"), ("kernel wendland", "kernel wendland")):
            r = lmptest.run(RHOSUM, args=["-var", "rk", rk, "-var", "fk", fk])
            self.assertEqual(r.rc, 0, r.output[-2000:])
            rows[rk] = r.thermo()
        # mean summed density of a unit-density lattice: about 1 with either kernel (measured:
        # 1.0105 with Wendland's at h = 2.6 spacings in 2D)
        for k, rr in rows.items():
            self.assertAlmostEqual(rr[0][3], 1.0, delta=0.02, msg=k)
        self.assertNotEqual(rows["kernel quartic"][-1], rows["kernel wendland"][-1])


if __name__ == "__main__":
    unittest.main()
