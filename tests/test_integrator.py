"""fix sph and fix sph/stationary in units other than lj.

The rates drho and desph are per unit time in every unit system, so rho and esph advance by
dt/2 per half step. Upstream's fix sph uses dt*ftm2v/2 (the velocity kick's factor), which is
right only where ftm2v = 1 (lj, si): in metal units its densities and energies change ftm2v
(about 9649) times too fast. lammps-dmp uses dt/2.

The check: heat conduction between stationary particles involves no unit conversion, so the
same numbers in `units lj` and `units metal` must give the same energies step by step.
"""
import unittest

from tests import lmptest

DECK = lmptest.square_lattice(16, units="{units}") + """
set group all sph/cv 1.0
variable e atom 1.0+0.5*sin(2*PI*x/16)
set group all sph/e v_e
pair_style sph/heatconduction
pair_coeff 1 1 0.1 2.5
fix 1 all sph/stationary
compute e all sph/e/atom
compute emax all reduce max c_e
compute esum all reduce sum c_e
timestep 0.01
thermo 20
thermo_style custom step c_emax c_esum
thermo_modify format float %.17g norm no
run 200
"""


class Units(unittest.TestCase):
    def thermo(self, binary, units):
        r = lmptest.run(DECK.format(units=units), binary=binary, cwd=lmptest.workdir("units-%s-%s" % (binary, units)))
        self.assertEqual(r.rc, 0, r.output[-2000:])
        rows = r.thermo()
        self.assertEqual(len(rows), 11)
        return rows

    def test_energy_half_steps_do_not_depend_on_the_unit_system(self):
        lj, metal = self.thermo("dmp", "lj"), self.thermo("dmp", "metal")
        self.assertLess(lmptest.max_rel_diff([r[1] for r in lj], [r[1] for r in metal]), 1e-13)
        # the peak decays (heat flows) and the total is conserved
        self.assertLess(lj[-1][1], lj[0][1] - 1e-3)
        self.assertLess(lmptest.max_rel_diff([r[2] for r in lj], [lj[0][2]] * len(lj)), 1e-13)

    def test_upstream_advances_energy_ftm2v_times_too_fast(self):
        # documents why lammps-dmp differs from upstream here: in lj units the two agree bit
        # for bit; upstream's metal run of the same numbers changes its energies far faster
        # (with this time step the explicit diffusion becomes unstable and grows)
        lj, metal = self.thermo("ref", "lj"), self.thermo("ref", "metal")
        self.assertEqual(lmptest.max_rel_diff([r[1] for r in lj], [r[1] for r in self.thermo("dmp", "lj")]), 0.0)
        change_lj, change_metal = abs(lj[1][1] - lj[0][1]), abs(metal[1][1] - metal[0][1])
        self.assertGreater(change_metal, 100 * change_lj)


if __name__ == "__main__":
    unittest.main()
