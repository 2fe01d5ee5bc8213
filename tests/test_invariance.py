"""Parallel invariance of every style: the same thermo on 1, 2, 3 and 4 MPI ranks.

Each case (a style, or a combination of styles, with fix sph and the computes) runs 100 steps
in two geometries:

- bulk: a periodic box filled with particles that flow diagonally through the periodic
  boundaries (a uniform drift on top of random thermal velocities), so atoms migrate between
  ranks and the neighbour lists are rebuilt during the run;
- blob: a block of particles in one corner of a box 3-4 times larger, drifting across it, so
  that at the start most ranks own no atoms and later receive some.

and on 1 rank (the reference) and 2, 2 (`processors 1 2 1`), 3 (`3 1 1`), 4 (`4 1 1`) and 4
(`2 2 1` in 2D, `2 1 2` in 3D) ranks. Every thermo entry (kinetic and potential energy,
pressure, mean squared displacement, and the sums of the per-atom computes) must agree with the
single-rank run to 1e-9 relative (entries passing through zero: relative to 1e-12 of the
column's largest magnitude). The 4 1 1 runs also dump each atom's owning rank (`compute
property/atom proc`) at the first and the last step: the test requires that in the blob
geometry some rank owned no atoms at the start, and in both geometries that atoms changed
rank during the run.

The largest difference measured per case is printed (stderr) at the end:
    /usr/bin/python3 -m unittest tests.test_invariance -v
"""
import re
import sys
import unittest
from concurrent.futures import ThreadPoolExecutor

from tests import lmptest

TOL = 1e-9
STEPS = 100
POOL = ThreadPoolExecutor(max_workers=2)

TEMPLATE = """\
units           lj
dimension       {dim}
atom_style      {atom_style}
boundary        p p p
newton          {newton}
processors      {grid}
lattice         {lattice} 1.0
region          box block 0 {L} 0 {L} {zlo} {zhi}
create_box      {ntypes} box {box_extra}
region          fill block {flo} {fhi} {flo} {fhi} {zflo} {zfhi}
create_atoms    1 region fill
{types}
mass            * 1.0
set             group all sph/rho {rho}
set             group all sph/e {e}
set             group all sph/cv 1.0
{state}
displace_atoms  all random 0.05 0.05 {dz} 12345 units box
velocity        all create {temp} 4928459 dist gaussian loop geom
velocity        all set {ux} {uy} {uz} sum yes
{body}
{enforce}
compute         msd all msd
thermo_style    custom step ke pe press c_msd[4] {columns}
thermo_modify   norm no format float %.17g
thermo          10
timestep        {dt}
{owners}
run             {steps}
"""

OWNERS = """\
compute         own all property/atom proc
dump            own all custom {steps} owners.dump id c_own
"""

# The settings of the cases with a wall: 2D, the atoms below y = {wall} of type 2 (group wall),
# the others group fluid, no drift across the wall.
WALLED = dict(
    dim=2, ntypes=2, uy=0.0,
    types="region wall block INF INF INF {wall} INF INF\nset region wall type 2\ngroup fluid type 1\ngroup wall type 2")

# Per case: dimension, atom style, number of types, the lines that set up the styles, the thermo
# columns they add, drift velocity (per unit: lattice spacings per time unit), and state lines.
CASES = {
    "taitwater": dict(
        dim=2, body="pair_style sph/taitwater\npair_coeff * * 1.0 10.0 0.1 2.5\nfix 1 all sph\n"
                    "compute rho all sph/rho/atom\ncompute e all sph/e/atom\n"
                    "compute rs all reduce sum c_rho\ncompute es all reduce sum c_e",
        columns="c_rs c_es"),
    "taitwater-morris-3d-newton-off": dict(
        dim=3, newton="off", body="pair_style sph/taitwater/morris\npair_coeff * * 1.0 10.0 0.05 2.1\n"
                                  "fix 1 all meso\ncompute rho all meso/rho/atom\n"
                                  "compute rs all reduce sum c_rho",
        columns="c_rs"),
    "idealgas": dict(
        dim=2, e=100.0, body="pair_style sph/idealgas\npair_coeff * * 0.2 2.5\nfix 1 all sph\n"
                             "compute e all sph/e/atom\ncompute es all reduce sum c_e",
        columns="c_es"),
    "lj-3d": dict(
        dim=3, rho=0.8, e=2.0, body="pair_style sph/lj\npair_coeff * * 0.2 2.1\nfix 1 all sph\n"
                                    "compute t all sph/t/atom\ncompute ts all reduce sum c_t",
        columns="c_ts"),
    "hybrid-rhosum-taitwater-heatconduction-stationary": dict(
        **WALLED,
        state="set type 2 sph/e 2.0",
        body="pair_style hybrid/overlay sph/rhosum 5 sph/taitwater sph/heatconduction\n"
             "pair_coeff * * sph/rhosum 2.5\npair_coeff * * sph/taitwater 1.0 10.0 0.2 2.5\n"
             "pair_coeff * * sph/heatconduction 0.05 2.5\n"
             "fix 1 fluid sph\nfix 2 wall sph/stationary\n"
             "compute rho all sph/rho/atom\ncompute e all sph/e/atom\ncompute t all sph/t/atom\n"
             "compute rs all reduce sum c_rho\ncompute es all reduce sum c_e\ncompute ts all reduce sum c_t",
        columns="c_rs c_es c_ts"),
    # sph/rhosum sums over a half list: ghost sums reach their owners by reverse communication
    # with newton on, each rank sums its own pairs with newton off; walls keep their density
    "rhosum-types-fullstationary": dict(
        **WALLED,
        body="pair_style hybrid/overlay sph/rhosum 1 sph/taitwater\n"
             "pair_coeff 1 1 sph/rhosum 2.5\npair_coeff * * sph/taitwater 1.0 10.0 0.2 2.5\n"
             "fix 1 fluid sph\nfix 2 wall sph/fullstationary\n"
             "compute rho all sph/rho/atom\ncompute rs all reduce sum c_rho",
        columns="c_rs"),
    "rhosum-3d-newton-off": dict(
        dim=3, newton="off",
        body="pair_style hybrid/overlay sph/rhosum 2 sph/taitwater\n"
             "pair_coeff * * sph/rhosum 2.1\npair_coeff * * sph/taitwater 1.0 10.0 0.1 2.1\n"
             "fix 1 all sph\ncompute rho all sph/rho/atom\ncompute rs all reduce sum c_rho",
        columns="c_rs"),
    "nasgliquid-newton-off": dict(
        dim=2, newton="off", e=304.9,
        body="pair_style sph/nasgliquid\npair_coeff * * 12.0 0.1 2.5 2.0 1.5 1.19 70 0.3 -2 0.1\n"
             "fix 1 all sph\ncompute n all sph/nasg/atom\n"
             "compute ns all reduce sum c_n[1] c_n[2]",
        columns="c_ns[1] c_ns[2]"),
    "hybrid-taitwater-heatgasliquid": dict(
        dim=2, ntypes=2, types="set type 1 type/fraction 2 0.3 8811", state="set type 2 sph/e 1.5",
        body="pair_style hybrid/overlay sph/taitwater sph/heatgasliquid liquid 1 1.0 1.0 1.0 0.8 "
             "gas 2 0.1 R 1.0 molar_mass 1.0 mean harmonic\n"
             "pair_coeff * * sph/taitwater 1.0 10.0 0.1 2.5\npair_coeff * * sph/heatgasliquid 2.5\n"
             "fix 1 all sph\ncompute e all sph/e/atom\ncompute es all reduce sum c_e",
        columns="c_es"),
    "bond-kv-in-sph-liquid": dict(
        dim=2, atom_style="hybrid sph bond", box_extra="bond/types 1 extra/bond/per/atom 8 extra/special/per/atom 40",
        body="special_bonds lj/coul 0.0 1.0 1.0\npair_style sph/taitwater\npair_coeff * * 1.0 10.0 0.1 2.5\n"
             "comm_modify vel yes cutoff 3.0\ncreate_bonds many all all 1 0.8 1.2\n"
             "bond_style kv\nbond_coeff 1 50.0 1.0 2.0\nfix 1 all sph\n"
             "compute rho all sph/rho/atom\ncompute rs all reduce sum c_rho",
        columns="ebond c_rs"),
    "viscosity-morris-per-type-heatconduction-fullstationary": dict(
        **WALLED,
        state="set type 2 sph/e 2.0",
        body="viscosity powerlaw 0.05 0.7 type 1\nviscosity sutherland 0.08 1.0 type 2\n"
             "pair_style hybrid/overlay sph/taitwater/morris sph/heatconduction\n"
             "pair_coeff * * sph/taitwater/morris 1.0 10.0 0.01 2.5\npair_coeff * * sph/heatconduction 0.05 2.5\n"
             "fix 1 fluid sph\nfix 2 wall sph/fullstationary\n"
             "compute mu all sph/viscosity/atom\ncompute mus all reduce sum c_mu\n"
             "compute e all sph/e/atom\ncompute es all reduce sum c_e",
        columns="c_mus c_es"),
    # sph/multiphase: a layer of ideal gas in Tait liquid, the density summed (its reverse and
    # forward communication before the forces) and surface tension between them (three passes)
    "multiphase-summation-sigma-idealgas": dict(
        dim=2, ntypes=2, types="region gas block INF INF INF {wall} INF INF\nset region gas type 2",
        state="set type 2 sph/e 2.5",
        body="pair_style sph/multiphase kernel wendland density summation\n"
             "pair_coeff 1 1 tait 1.0 10.0 1.0 0.05 2.5\npair_coeff 2 2 idealgas 1.4 0.05 2.5\n"
             "pair_coeff 1 2 0.05 2.5 sigma 0.1\nfix 1 all sph\n"
             "compute rho all sph/rho/atom\ncompute e all sph/e/atom\n"
             "compute rs all reduce sum c_rho\ncompute es all reduce sum c_e",
        columns="c_rs c_es"),
    "viscosity-monaghan-idealgas-3d": dict(
        dim=3, e=100.0,
        body="pair_style sph/idealgas\npair_coeff * * 0.2 2.1\nviscosity arrhenius 0.01 50.0\nfix 1 all sph\n"
             "compute mu all sph/viscosity/atom\ncompute mus all reduce sum c_mu",
        columns="c_mus"),
}

# (ranks, processors grid in 2D, in 3D)
LAYOUTS = [
    (2, "* * *", "* * *"),
    (2, "1 2 1", "1 2 1"),
    (3, "3 1 1", "3 1 1"),
    (4, "4 1 1", "4 1 1"),
    (4, "2 2 1", "2 1 2"),
]


def deck(case, geometry, grid, owners=False):
    c = dict(dim=2, atom_style="sph", ntypes=1, newton="on", box_extra="", types="", state="",
             rho=1.0, e=1.0, temp=0.05, ux=10.0, uy=10.0)
    c.update(CASES[case])
    dim = c["dim"]
    if geometry == "bulk":
        L, flo, fhi = (16, 0, 16) if dim == 2 else (7, 0, 7)
        # the whole box: the region's upper face is excluded so no two atoms coincide
        fhi = fhi - 0.5
    else:
        L, flo, fhi = (40, 2, 11.5) if dim == 2 else (20, 1, 6.5)
    if dim == 2:
        zlo, zhi, zflo, zfhi, dz, uz, enforce = -0.5, 0.5, -0.5, 0.5, 0.0, 0.0, "fix 2d all enforce2d"
    else:
        zlo, zhi, zflo, zfhi, dz, uz, enforce = 0, L, flo, fhi, 0.05, c["ux"], ""
    types = c["types"].format(wall=flo + 1.5)
    return TEMPLATE.format(
        dim=dim, atom_style=c["atom_style"], newton=c["newton"], grid=grid, lattice="sq" if dim == 2 else "sc",
        L=L, zlo=zlo, zhi=zhi, ntypes=c["ntypes"], box_extra=c["box_extra"], flo=flo, fhi=fhi, zflo=zflo,
        zfhi=zfhi, types=types, rho=c["rho"], e=c["e"], state=c["state"], dz=dz, temp=c["temp"],
        ux=c["ux"], uy=c["uy"], uz=uz, body=c["body"], enforce=enforce, columns=c["columns"],
        dt=0.01, owners=OWNERS.format(steps=STEPS) if owners else "", steps=STEPS)


def owners(path):
    """{atom id: rank} of each snapshot of an owners.dump."""
    return [dict(zip((int(i) for i in s["id"]), (int(p) for p in s["c_own"]))) for s in lmptest.read_dump(path)]


MEASURED = {}


class ParallelInvariance(unittest.TestCase):
    def check_case(self, case):
        dim = CASES[case].get("dim", 2)
        for geometry in ("bulk", "blob"):
            jobs = [(1, "* * *")] + [(np, g2 if dim == 2 else g3) for np, g2, g3 in LAYOUTS]
            tags = [re.sub(r"\W", "", "%s-%s-np%d-%s" % (case, geometry, np, grid)) for np, grid in jobs]
            runs = list(POOL.map(
                lambda job: lmptest.run(deck(case, geometry, job[0][1], owners=job[0][1] == "4 1 1"),
                                        np=job[0][0], cwd=lmptest.workdir("inv-" + job[1]), timeout=300),
                zip(jobs, tags)))
            for (np, grid), r in zip(jobs, runs):
                self.assertEqual(r.rc, 0, "%s %s np %d grid %s:\n%s" % (case, geometry, np, grid, r.output[-3000:]))
                self.assertEqual(r.errors(), [])
                self.assertEqual(len(r.thermo()), STEPS // 10 + 1)
                builds = re.search(r"Neighbor list builds = (\d+)", r.stdout)
                self.assertTrue(builds and int(builds.group(1)) > 0, "%s %s: no reneighbouring" % (case, geometry))
            ref = runs[0].thermo()
            worst = 0.0
            for (np, grid), r in zip(jobs[1:], runs[1:]):
                d = lmptest.thermo_diff(ref, r.thermo())
                worst = max(worst, d)
                with self.subTest(geometry=geometry, np=np, grid=grid):
                    self.assertLess(d, TOL, "%s %s: %d ranks (processors %s) differ from 1 rank by %.3g"
                                    % (case, geometry, np, grid, d))
                if grid == "4 1 1":
                    first, last = owners(r.path("owners.dump"))
                    moved = sum(1 for i in first if first[i] != last[i])
                    self.assertGreater(moved, 0, "%s %s: no atom changed rank" % (case, geometry))
                    if geometry == "blob":
                        self.assertLess(len(set(first.values())), 4, "%s blob: every rank owned atoms" % case)
            MEASURED[(case, geometry)] = worst


def _make(case):
    def test(self):
        self.check_case(case)
    return test


for _case in CASES:
    setattr(ParallelInvariance, "test_" + re.sub(r"\W", "_", _case), _make(_case))


def tearDownModule():
    if MEASURED:
        sys.stderr.write("\nparallel invariance, largest relative thermo difference to 1 rank over %d steps:\n" % STEPS)
        for (case, geometry), d in sorted(MEASURED.items()):
            sys.stderr.write("  %-52s %-5s %.3g\n" % (case, geometry, d))


if __name__ == "__main__":
    unittest.main()
