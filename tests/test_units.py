"""Unit systems (issue 17 item 2). The SPH pressure forces and energy rates are computed in the
deck's mass, length and time units; they are LAMMPS' force and energy only where its conversion
factors ftm2v and mvv2e are 1 (units lj, si, cgs, micro, nano; LAMMPS' update.cpp). Checked:

* units metal, real and electron are refused at init by every force style (the corpus of
  tests/bad_input has the messages), the other five run;
* sph/heatconduction has no force: its energy rate is unit-free, and a units metal run gives the
  units lj run's energies bit for bit;
* bond_style kv's dashpot b (force/velocity) is consistent in every unit system: in units metal
  with K and b divided by ftm2v the two-body extension is the units lj run's.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_units -v
"""
import re
import unittest

from tests import lmptest

FTM2V_METAL = 1.0 / 1.0364269e-4  # LAMMPS' update.cpp, units metal

TAIT = """
units           {units}
dimension       2
atom_style      sph
atom_modify     map array
neighbor        0.3 bin
lattice         sq 1.0
region          box block 0 8 0 8 -0.5 0.5
create_box      1 box
create_atoms    1 box
mass            1 1.0
set             group all sph/rho 1.0
displace_atoms  all random 0.05 0.05 0.0 4417 units lattice
{style}
fix             1 all sph
fix             2 all enforce2d
compute         e all sph/e/atom
compute         esum all reduce sum c_e
compute         emax all reduce max c_e
timestep        0.005
thermo          5
thermo_style    custom step c_esum ke c_emax
thermo_modify   format float %.17g norm no
run             20
"""

TAITWATER = "pair_style sph/taitwater\npair_coeff * * 1.0 1.0 0.1 1.5"

HEAT = """variable        e0 atom 1.0+x/lx
set             group all sph/e v_e0
pair_style      sph/heatconduction
pair_coeff      * * 0.5 1.5"""

KV = lmptest.kv_pair("{k!r}", "{b!r}", units="{units}") + """
fix             1 all nve
timestep        5e-4
compute         bl all bond/local dist engpot
compute         bond all reduce sum c_bl[1]{reduce_local}
thermo_style    custom step c_bond
thermo_modify   format float %.17g norm no
thermo          100
run             2000
"""


# compute reduce of local data: LAMMPS 4 Feb 2025 needs `inputs local` (as in test_bond_kv)
REDUCE_LOCAL = " inputs local" if lmptest.lammps_version() >= 20250204 else ""


def run_deck(test, deck, label):
    r = lmptest.run(deck, cwd=lmptest.workdir("units-" + re.sub(r"\W+", "_", label)))
    return r


class UnitSystems(unittest.TestCase):
    def test_force_styles_run_where_conversions_are_1_and_are_refused_elsewhere(self):
        for units in ("lj", "si", "cgs", "micro", "nano"):
            r = run_deck(self, TAIT.format(units=units, style=TAITWATER), units)
            self.assertEqual(r.rc, 0, "%s: %s" % (units, r.output[-2000:]))
            self.assertEqual(len(r.thermo()), 5, units)
        for units in ("metal", "real", "electron"):
            r = run_deck(self, TAIT.format(units=units, style=TAITWATER), units)
            self.assertNotEqual(r.rc, 0, units)
            self.assertTrue(any("pair_style sph/taitwater: units %s is not supported" % units in e for e in r.errors()),
                            r.output[-2000:])

    def test_heat_conduction_is_unit_free(self):
        lj = run_deck(self, TAIT.format(units="lj", style=HEAT), "heat-lj")
        metal = run_deck(self, TAIT.format(units="metal", style=HEAT), "heat-metal")
        for r in (lj, metal):
            self.assertEqual(r.rc, 0, r.output[-2000:])
        self.assertEqual(len(lj.thermo()), 5)
        self.assertEqual(lj.thermo(), metal.thermo())
        # the largest energy falls by conduction (the sum does not)
        self.assertGreater(abs(lj.thermo()[0][3] - lj.thermo()[-1][3]), 1e-3)

    def test_kv_dashpot_is_consistent_in_units_metal(self):
        k, b = 100.0, 5.0
        lj = run_deck(self, KV.format(units="lj", k=k, b=b, reduce_local=REDUCE_LOCAL), "kv-lj")
        metal = run_deck(self, KV.format(units="metal", k=k / FTM2V_METAL, b=b / FTM2V_METAL, reduce_local=REDUCE_LOCAL), "kv-metal")
        for r in (lj, metal):
            self.assertEqual(r.rc, 0, r.output[-2000:])
        a, m = [row[1] for row in lj.thermo()], [row[1] for row in metal.thermo()]
        self.assertEqual(len(a), 21)
        # the dashpot damps: the oscillation's amplitude falls by far more than round-off
        self.assertLess(max(abs(s - a[-1]) for s in a[-5:]), 0.05 * abs(a[0] - a[-1]))
        for s, t in zip(a, m):
            self.assertAlmostEqual(s, t, delta=1e-12)


if __name__ == "__main__":
    unittest.main()
