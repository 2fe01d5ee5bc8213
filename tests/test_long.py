"""Long-run stability: closed inviscid boxes per equation of state, and upstream's
water_collapse, with no NaN and the energy drift inside a stated bound.

(a) A closed periodic 2D box (16 x 16 particles, h = 2.5 spacings) of each EOS — Tait
    (sph/taitwater), ideal gas (sph/idealgas), Lennard-Jones (sph/lj), NASG (sph/nasgliquid)
    — with random velocities (Mach about 0.1), no viscosity (alpha = 0), dt = 0.01 h/c. The
    total energy KE + sum(esph) is conserved by the equations; the time integration changes it.
    Required: every thermo value finite, and |E(t) - E(0)| <= 1e-3 KE(0) at every output, over
    BOX_CROSSINGS sound crossings of the box (2 in CI; `DMP_LONG=1`: 20, but 6 for sph/lj: its
    inviscid box ends at step 4794 of 12800, 7.5 crossings, with the error for an atom whose
    energy the growing particle noise drained below zero, while the total is still conserved;
    halving dt, twice, does not keep it going to 20 crossings; see doc/pair_sph_nasgliquid.md's note on
    inviscid runs).
(b) Upstream's water_collapse (Debian's source package, the deck's physics unchanged: only its
    dump is dropped, its thermo printed every 100 steps (500 in the long form) at full precision, and the run shortened
    to WATER_STEPS steps in CI, 1000; `DMP_LONG=1`: the deck's full 50 000 steps, 15 time
    units) on 2 ranks: every thermo value finite, and the deck's own total energy v_etot
    (kinetic + internal + gravitational) stays within WATER_BOUND of its initial value
    relative to the gravitational energy released so far (the flow is driven by gravity and
    damped by artificial viscosity, which turns kinetic into internal energy: the sum is
    conserved up to the time integration and the density summation).

The measured drifts are printed (stderr). The full forms: `DMP_LONG=1 /usr/bin/python3 -m
unittest tests.test_long -v` (about 5 min on 2 cores), or tools/long-runs.
"""
import math
import os
import re
import sys
import unittest
from concurrent.futures import ThreadPoolExecutor

from tests import lmptest

LONG = os.environ.get("DMP_LONG", "") not in ("", "0")
BOX_CROSSINGS = 20 if LONG else 2
BOX_BOUND = 1e-3
WATER_STEPS = None if LONG else 1000
WATER_BOUND = 0.05
MEASURED = []

BOX = lmptest.square_lattice(16, rho="{rho}") + """\
set             group all sph/e {e}
set             group all sph/cv 1.0
displace_atoms  all random 0.05 0.05 0.0 4471 units box
velocity        all create {temp} 80221 dist gaussian loop geom
pair_style      {style}
pair_coeff      * * {coeff}
fix             1 all sph
fix             2 all enforce2d
compute         e all sph/e/atom
compute         es all reduce sum c_e
variable        etot equal ke+c_es
timestep        {dt}
thermo          {every}
thermo_style    custom step ke c_es v_etot press
thermo_modify   norm no format float %.17g
run             {steps}
"""

H = 2.5
# style, pair_coeff (alpha = 0), density, energy per particle, sound speed c (at that state)
EOS = {
    "taitwater": ("sph/taitwater", "1.0 10.0 0.0 %g" % H, 1.0, 1.0, 10.0),
    "idealgas": ("sph/idealgas", "0.0 %g" % H, 1.0, 100.0, math.sqrt(1.4 * 0.4 * 100.0)),
    "lj": ("sph/lj", "0.0 %g" % H, 0.6, 2.0, None),
    # the small NASG set of doc/pair_sph_nasgliquid.md's example at P = 0: c^2 = gamma Pinf / (rho (1 - b rho)) = 119
    "nasgliquid": ("sph/nasgliquid", "12.0 0.0 %g 2.0 1.5 1.19 70 0.3 -2 0.1" % H, 1.0, 304.9, math.sqrt(119.0)),
}


def box_deck(name):
    style, coeff, rho, e, c = EOS[name]
    if c is None:  # sph/lj: the Ree EOS sound speed is of order sqrt(T) a few times; take 4
        c = 4.0
    dt = 0.01 * H / c
    crossings = min(BOX_CROSSINGS, 6) if name == "lj" else BOX_CROSSINGS
    steps = int(round(crossings * 16.0 / c / dt))
    temp = (0.1 * c) ** 2  # velocities of about a tenth of the sound speed
    return BOX.format(rho=rho, e=e, temp=temp, style=style, coeff=coeff, dt=dt, every=max(steps // 50, 1), steps=steps)


def water_deck():
    with open(lmptest.upstream_example("water_collapse", "water_collapse.lmp")) as fh:
        deck = fh.read()
    deck = re.sub(r"^dump.*$", "", deck, flags=re.M)
    deck = re.sub(r"^thermo +10$", "thermo %d" % (500 if LONG else 100), deck, flags=re.M)
    deck = re.sub(r"^thermo_modify +norm no$", "thermo_modify norm no format float %.17g", deck, flags=re.M)
    if WATER_STEPS:
        deck = re.sub(r"^run +\$\{nrun\}$", "run %d" % WATER_STEPS, deck, flags=re.M)
    return deck


class LongRuns(unittest.TestCase):
    def test_closed_inviscid_boxes_conserve_energy(self):
        with ThreadPoolExecutor(max_workers=2) as pool:
            runs = dict(zip(EOS, pool.map(lambda n: lmptest.run(box_deck(n), cwd=lmptest.workdir("long-box-" + n)), EOS)))
        for name, r in runs.items():
            with self.subTest(eos=name):
                self.assertEqual(r.rc, 0, r.output[-3000:])
                rows = r.thermo()
                self.assertGreater(len(rows), 40)
                self.assertTrue(all(math.isfinite(v) for row in rows for v in row), "%s: a non-finite thermo value" % name)
                ke0, e0 = rows[0][1], rows[0][3]
                drift = max(abs(row[3] - e0) for row in rows) / ke0
                MEASURED.append("closed box %-10s %6d steps: max |E - E0| / KE0 = %.2g" % (name, rows[-1][0], drift))
                self.assertLess(drift, BOX_BOUND, "%s: energy drift %.3g of KE0" % (name, drift))
                # the box is not frozen: kinetic energy moves in and out of internal energy
                self.assertGreater(max(abs(row[1] - ke0) for row in rows) / ke0, 10 * drift)

    def test_water_collapse(self):
        r = lmptest.run(water_deck(), np=2, cwd=lmptest.workdir("long-water-collapse"),
                        files={"data.initial": "@" + lmptest.upstream_example("water_collapse", "data.initial")},
                        timeout=1800)
        self.assertEqual(r.rc, 0, r.output[-3000:])
        rows = r.thermo()
        self.assertGreater(len(rows), 3)
        self.assertTrue(all(math.isfinite(v) for row in rows for v in row), "a non-finite thermo value")
        # columns: step ke c_esph v_etot f_gfix press time f_dtfix
        e0, g0 = rows[0][3], rows[0][4]
        worst = max(abs(row[3] - e0) / max(abs(row[4] - g0), 1e-300) for row in rows[1:])
        MEASURED.append("water_collapse %6d steps (t = %.3g): max |etot - etot0| / (gravitational energy released) = %.2g"
                        % (rows[-1][0], rows[-1][6], worst))
        self.assertLess(worst, WATER_BOUND)


def tearDownModule():
    if MEASURED:
        sys.stderr.write("\nlong runs:\n  " + "\n  ".join(MEASURED) + "\n")


if __name__ == "__main__":
    unittest.main()
