"""Deck-level tests of compute sph/heatgasliquid/t/atom (the temperature of each particle by the
law of its phase in pair_style sph/heatgasliquid).

* A liquid (type 1), a gas (type 2) and a type in neither phase (type 3, moved by sph/taitwater
  only) under hybrid/overlay, 2D and 3D: the dumped temperatures equal the paper's laws evaluated
  here in Python from the dumped esph and the types' masses, liquid T_l0 + (E - E_l0)/Cp_l and
  gas M (gamma - 1) (E/m)/R, to 1e-14 relative, after setup and after 50 steps in which heat
  flows; 0 for type 3 and for atoms outside the group.
* The same deck on 2 ranks dumps the same values as on 1 (1e-12 relative: the runs differ only in
  the order of the pair sums).
* Bad input ends in an ERROR naming the compute: arguments, no sph/heatgasliquid pair style.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_heatgasliquid_t_atom -v
"""
import math
import sys
import unittest

from tests import lmptest

T_L0, E_L0, CP_L = 1.25, 0.5, 0.8  # the liquid's law
GAMMA, MOLAR_MASS, R = 1.3, 2.0, 1.5  # the gas's law
MASS = {1: 1.0, 2: 0.3, 3: 0.8}

DECK = """
units           lj
dimension       ${dim}
atom_style      sph
boundary        p p p
read_data       data.sph
velocity        all create 0.01 4711 loop geom
pair_style      hybrid/overlay sph/taitwater sph/heatgasliquid liquid 1 0.5 %(tl0)r %(el0)r %(cp)r gas 2 0.2 gamma %(g)r molar_mass %(M)r R %(R)r mean harmonic
pair_coeff      * * sph/taitwater 1.0 10.0 0.1 1.5
pair_coeff      1*2 1*2 sph/heatgasliquid 1.5
fix             1 all sph
region          left block INF 3 INF INF INF INF
group           left region left
compute         E all sph/e/atom
compute         T all sph/heatgasliquid/t/atom
compute         Tleft left sph/heatgasliquid/t/atom
dump            1 all custom 50 dump.T id type c_E c_T c_Tleft
dump_modify     1 format float %%.17g
timestep        0.002
run             50
""" % dict(tl0=T_L0, el0=E_L0, cp=CP_L, g=GAMMA, M=MOLAR_MASS, R=R)


def data_file(dim):
    """A 6^dim lattice at spacing 1 (atom_style sph columns: id type rho esph cv x y z), types
    1, 1, 2, 2, 3 in turn, energies 1 + 0.4 sin(x + 2.3 y + 0.7 z): the same atoms, with the same
    IDs, whatever the number of ranks."""
    n = 6
    sites = [(i, j, k) for k in range(n if dim == 3 else 1) for j in range(n) for i in range(n)]
    zlo, zhi = (0.0, float(n)) if dim == 3 else (-0.5, 0.5)
    lines = ["hgl t/atom test", "", "%d atoms" % len(sites), "3 atom types", "",
             "0 %d xlo xhi" % n, "0 %d ylo yhi" % n, "%g %g zlo zhi" % (zlo, zhi), "", "Masses", ""]
    lines += ["%d %r" % (t, m) for t, m in sorted(MASS.items())] + ["", "Atoms # sph", ""]
    for a, (i, j, k) in enumerate(sites, start=1):
        typ = (1, 1, 2, 2, 3)[a % 5]
        e = 1.0 + 0.4 * math.sin(i + 2.3 * j + 0.7 * k)
        lines.append("%d %d 1.0 %r 1.0 %r %r %r" % (a, typ, e, i + 0.5, j + 0.5, k + 0.5 if dim == 3 else 0.0))
    return "\n".join(lines) + "\n"




def expected(typ, e):
    """The temperature laws, written here from the paper (not from the package's code)."""
    if typ == 1:
        return T_L0 + (e - E_L0) / CP_L
    if typ == 2:
        return MOLAR_MASS * (GAMMA - 1.0) * (e / MASS[2]) / R
    return 0.0


class HeatGasLiquidTemperature(unittest.TestCase):
    def run_deck(self, dim, np):
        r = lmptest.run(DECK, np=np, args=["-var", "dim", str(dim)], files={"data.sph": data_file(dim)},
                        cwd=lmptest.workdir("hgl_t_atom_%dd_np%d" % (dim, np)))
        self.assertEqual(r.rc, 0, r.output[-3000:])
        snaps = lmptest.read_dump(r.path("dump.T"))
        self.assertEqual(len(snaps), 2)
        return snaps

    def check_laws(self, snaps, what):
        worst = 0.0
        for s in snaps:
            for typ, e, t, tleft, x in zip(s["type"], s["c_E"], s["c_T"], s["c_Tleft"], s["id"]):
                want = expected(int(typ), e)
                if want == 0.0:
                    self.assertEqual(t, 0.0, "%s: atom %d of type %d" % (what, x, typ))
                else:
                    worst = max(worst, abs(t - want) / abs(want))
                self.assertTrue(tleft in (0.0, t), "%s: atom %d: group compute %r, all %r" % (what, x, tleft, t))
        self.assertLess(worst, 1e-14, what)
        # the test is not vacuous: every type is there, some atoms lie outside the group, heat flowed
        first, last = snaps
        self.assertEqual(set(first["type"]), {1.0, 2.0, 3.0})
        self.assertIn(0.0, [v for v, t in zip(first["c_Tleft"], first["type"]) if t != 3.0])
        self.assertGreater(max(abs(a - b) for a, b in zip(first["c_E"], last["c_E"])), 1e-6)
        print("%s: temperatures equal the laws to %.1e" % (what, worst), file=sys.stderr)

    def test_laws_2d_and_3d_on_1_and_2_ranks(self):
        for dim in (2, 3):
            with self.subTest(dim=dim):
                one = self.run_deck(dim, 1)
                self.check_laws(one, "%dD, 1 rank" % dim)
                two = self.run_deck(dim, 2)
                self.check_laws(two, "%dD, 2 ranks" % dim)
                for s1, s2 in zip(one, two):
                    self.assertEqual(s1["id"], s2["id"])
                    d = lmptest.max_abs_diff_scaled(s1["c_T"], s2["c_T"])
                    self.assertLess(d, 1e-12, "%dD: 1 and 2 ranks differ by %.1e" % (dim, d))
                    print("%dD: 1 and 2 ranks differ by %.1e" % (dim, d), file=sys.stderr)

    def test_bad_input_names_the_compute(self):
        cases = [
            ("pair_style sph/taitwater\npair_coeff * * 1.0 10.0 0.1 1.5\ncompute T all sph/heatgasliquid/t/atom\nrun 0\n",
             "ERROR: compute sph/heatgasliquid/t/atom requires pair_style sph/heatgasliquid (alone, or once in "
             "pair_style hybrid), whose temperature laws it uses"),
            ("compute T all sph/heatgasliquid/t/atom 1\n",
             "ERROR: compute sph/heatgasliquid/t/atom: expects no arguments after the group "
             "(compute ID group sph/heatgasliquid/t/atom), got 1"),
        ]
        box = ("units lj\ndimension 2\natom_style sph\nlattice sq 1.0\nregion box block 0 4 0 4 -0.5 0.5\n"
               "create_box 1 box\ncreate_atoms 1 box\nmass 1 1.0\nset group all sph/rho 1.0\n")
        for tail, want in cases:
            with self.subTest(error=want):
                r = lmptest.run(box + tail, cwd=lmptest.workdir("hgl_t_atom_error"))
                self.assertNotEqual(r.rc, 0)
                self.assertTrue(any(l.startswith(want) for l in r.output.splitlines()), r.output[-2000:])


if __name__ == "__main__":
    unittest.main()
