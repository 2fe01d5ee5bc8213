"""Parallel invariance of lammps-dmp: the same deck gives the same thermo on 1, 2 and 4 ranks.

The decks start with random velocities, which is where upstream's fix sph depends on the
decomposition: it sets vest = v before the first force evaluation on owned atoms only, so
ghost atoms keep the vest that borders() sent earlier. lammps-dmp sends vest to the ghosts
(cpp-shim/fix_sph.cpp), so its first step, and everything after, is decomposition-independent.
Velocities use `loop geom` so that they do not depend on the atom IDs create_atoms assigns.
"""
import unittest

from tests import lmptest

DECK = """
dimension {dim}
atom_style sph
boundary p p p
newton {newton}
lattice {lattice} {density}
region box block 0 {n} 0 {n} {zlo} {zhi}
create_box 2 box
create_atoms 1 box
set type 1 type/fraction 2 0.3 8811
mass * 0.01
set group all sph/rho 1.0
set group all sph/e 1.0
displace_atoms all random 0.01 0.01 {dz} 12345 units box
velocity all create 0.002 4928459 dist gaussian loop geom
pair_style hybrid/overlay sph/taitwater sph/heatconduction
pair_coeff * * sph/taitwater 1.0 3.0 0.5 0.25
pair_coeff 1 2 sph/taitwater 1.0 3.0 0.3 0.22
pair_coeff * * sph/heatconduction 0.01 0.25
fix 1 all sph
{enforce}
compute e all sph/e/atom
compute rho all sph/rho/atom
compute esum all reduce sum c_e
compute rhosum all reduce sum c_rho
timestep 0.001
thermo 5
thermo_style custom step ke press c_esum c_rhosum
thermo_modify format float %.17g norm no
run 40
"""


def deck(dim, newton):
    if dim == 2:
        return DECK.format(dim=2, newton=newton, lattice="sq", density=100.0, n=20, zlo=-0.5, zhi=0.5, dz=0,
                           enforce="fix 2 all enforce2d")
    return DECK.format(dim=3, newton=newton, lattice="sc", density=1000.0, n=8, zlo=0, zhi=8, dz=0.01, enforce="")


class RankInvariance(unittest.TestCase):
    def test_thermo_is_the_same_on_1_2_and_4_ranks(self):
        for dim in (2, 3):
            for newton in ("on", "off"):
                runs = {}
                for np in (1, 2, 4):
                    r = lmptest.run(deck(dim, newton), np=np, cwd=lmptest.workdir("parallel-%dd-%s-np%d" % (dim, newton, np)))
                    self.assertEqual(r.rc, 0, r.output[-2000:])
                    runs[np] = r.thermo()
                    self.assertEqual(len(runs[np]), 9)
                for np in (2, 4):
                    with self.subTest(dim=dim, newton=newton, np=np):
                        cols = list(zip(*runs[1]))
                        other = list(zip(*runs[np]))
                        for c, (a, b) in enumerate(zip(cols, other)):
                            d = lmptest.max_rel_diff(a, b)
                            self.assertLess(d, 1e-9, "%dD newton %s: column %d differs by %.3g between 1 and %d ranks"
                                            % (dim, newton, c, d, np))


if __name__ == "__main__":
    unittest.main()
