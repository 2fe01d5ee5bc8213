"""Deck-level tests of pair_style sph/nasgliquid and compute sph/nasg/atom (issue 4).

* IdealGasLimit: with b = 0, Pinf = 0, q = 0, gamma = 1.4 and alpha = 0 the style is
  upstream's sph/idealgas with viscosity 0. A/B through tests/reference/lmp-ref with the
  machinery and tolerances of tests/lmptest.py (per-atom after setup 1e-12 of each column's
  largest magnitude, thermo over 100 steps 1e-9, per-atom after the run 1e-9), deck
  tests/ab/nasg_idealgas.lmp run with `-var eos idealgas` (ref) and `-var eos nasgliquid`
  (dmp): 2D and 3D, newton on and off, 1 rank (continuity density) and 2 ranks (sph/rhosum
  + sph/nasgliquid in hybrid/overlay). One atom type and press only with newton on, for
  upstream's sph/idealgas bugs (lmptest.py, 2 and 6). The sound speeds differ (c0 here,
  sqrt(0.4 e) there) but only enter the viscous term, which alpha = 0 removes.
* TwoAtoms: two atoms of two types with different NASG coefficients, approaching: force,
  drho, desph and the compute's P and T equal the closed form computed here; 2D/3D, newton
  on/off, 1 and 2 ranks (the atoms on different ranks).
* PerAtomCompute: compute sph/nasg/atom under hybrid/overlay with sph/rhosum, on a group.
* EnergyConservation: a closed, inviscid, periodic box; KE + sum(esph) drifts by less than
  a stated bound, and the drift scales as dt^2.
* Extremes: density pushed through the covolume limit 1/b (a clean ERROR naming the atom,
  its density and 1/b, 1 and 2 ranks); Pinf = 1e9 Pa with density perturbations down to
  1e-10 (the force resolves them to the rounding the EOS itself imposes); e below q.
* CavityCollapse: examples/nasg_cavity at its coarse resolution against the cylindrical
  Rayleigh collapse.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_nasg -v
Needs `cargo build --release` and tests/reference/build-reference.sh.
"""
import json
import math
import os
import re
import subprocess
import sys
import time
import unittest
from concurrent.futures import ThreadPoolExecutor

from tests import lmptest

EPS = 2.220446049250313e-16
T_START = time.time()
MEASURED = []  # lines for the summary printed at the end


def note(msg):
    MEASURED.append(msg)
    lmptest.log("  " + msg)


# --------------------------------------------------------------------------------------------
# A/B: the ideal-gas limit against upstream sph/idealgas

AB_STYLE = "pair sph/nasgliquid (ideal-gas limit) vs upstream sph/idealgas"


def ideal_gas_limit_deck(dim, newton, np):
    skip = {}
    if newton == "off":
        skip["Press"] = "upstream sph/idealgas tallies the virial twice per pair with newton off"
    density = "rhosum" if np == 2 else "continuity"
    styles = [AB_STYLE] + (["pair sph/rhosum", "pair hybrid/overlay"] if density == "rhosum" else [])
    return lmptest.our_deck("nasg_idealgas.lmp", styles, skip, dim=dim, newton=newton, density=density)


class IdealGasLimit(lmptest.ABCase):
    def run_both(self, deck, np):
        """The deck with `-var eos idealgas` through upstream, `-var eos nasgliquid` through ours."""
        def one(binary, eos):
            d = lmptest.Deck(deck.name, deck.text, deck.styles, files=deck.files,
                             variables=dict(deck.variables, eos=eos), skip_thermo=deck.skip_thermo)
            return self.run_deck(d, binary, np)
        pairs = (("ref", "idealgas"), ("dmp", "nasgliquid"))
        if np == 1:
            with ThreadPoolExecutor(2) as pool:
                ref, dmp = pool.map(lambda a: one(*a), pairs)
        else:
            ref, dmp = (one(*a) for a in pairs)
        for name, r in (("ref sph/idealgas", ref), ("dmp sph/nasgliquid", dmp)):
            self.check_ran(r, f"{deck.label(np)} ({name})")
        return ref, dmp

    def test_equals_upstream_idealgas(self):
        combos = [(d, n, np, np) for d in (2, 3) for n in ("on", "off") for np in (1, 2)]
        self.ab_combos(ideal_gas_limit_deck, combos)


# --------------------------------------------------------------------------------------------
# two atoms: the closed form

class Nasg:
    """The NASG EOS of doc/pair_sph_nasgliquid.md, written out here independently of the Rust code."""

    def __init__(self, c0, gamma, pinf, b, q, cv, cp=1.0, qprime=0.0):
        self.c0, self.gamma, self.pinf, self.b, self.q, self.cv, self.cp, self.qprime = (
            c0, gamma, pinf, b, q, cv, cp, qprime)

    def pressure(self, rho, e):
        return (self.gamma - 1.0) * (e - self.q) / (1.0 / rho - self.b) - self.gamma * self.pinf

    def temperature(self, rho, e):
        return (e - self.q) / self.cv - (1.0 / rho - self.b) * self.pinf / self.cv

    def coeffs(self, alpha, h):
        """pair_coeff words after I J: c0 alpha h Cp Cv gamma Pinf b q qprime."""
        return " ".join(repr(v) for v in (self.c0, alpha, h, self.cp, self.cv, self.gamma, self.pinf, self.b,
                                           self.q, self.qprime))


def two_atoms_deck(dim, newton, dx, a1, a2, coeff1, coeff2, v1, v2):
    """Atoms 1 (type 1) and 2 (type 2) of sph/nasgliquid approaching, with compute sph/nasg/atom."""
    setup = [f"mass            1 {a1['m']}", f"mass            2 {a2['m']}",
             f"set             atom 1 sph/rho {a1['rho']} sph/e {a1['E']}",
             f"set             atom 2 sph/rho {a2['rho']} sph/e {a2['E']}",
             "pair_style      sph/nasgliquid", f"pair_coeff      1 * {coeff1}", f"pair_coeff      2 2 {coeff2}",
             "group           a1 id 1", "group           a2 id 2",
             "velocity        a1 set {} {} {}".format(*v1), "velocity        a2 set {} {} {}".format(*v2),
             "fix             integrate all sph"]
    return lmptest.two_atoms_deck(dim, newton, setup, dx, ntypes=2, types=(1, 2),
                                  computes=["compute         nasg all sph/nasg/atom"], columns=["c_nasg[1]", "c_nasg[2]"])


def run_ok(test, deck, np=1, label="", args=(), files=None):
    r = lmptest.run(deck, np=np, cwd=lmptest.workdir("nasg"), args=args, files=files)
    tail = "\n".join(r.output.splitlines()[-15:])
    test.assertEqual(r.rc, 0, f"{label}: exit status {r.rc} (in {r.workdir})\n{tail}")
    test.assertEqual(r.errors(), [], f"{label}: errors (in {r.workdir})\n{tail}")
    return r


def assert_close(test, got, want, tol, what):
    test.assertLessEqual(abs(got - want), tol * max(abs(want), 1e-300),
                         f"{what}: got {got!r}, expected {want!r}")


class TwoAtoms(unittest.TestCase):
    def test_two_atoms_equal_the_closed_form(self):
        """Type 1 takes the coefficients of `pair_coeff 1 *` (also the 1-2 pair's alpha and
        h), type 2 those of `pair_coeff 2 2`; the atoms approach, so Monaghan's viscosity
        acts with c0 of each type."""
        t1 = Nasg(c0=10.0, gamma=1.19, pinf=70.0, b=0.3, q=-2.0, cv=1.5, cp=2.0, qprime=0.1)
        t2 = Nasg(c0=6.0, gamma=1.4, pinf=3.0, b=0.1, q=0.5, cv=0.7, cp=1.0)
        alpha, h = 0.8, 1.0
        a1 = dict(m=1.1, rho=1.02, E=420.0)
        a2 = dict(m=0.7, rho=0.95, E=9.0)
        d = (0.4, 0.25, -0.2)
        for dim, newton, np in [(2, "on", 1), (2, "off", 2), (3, "on", 2), (3, "off", 1)]:
            with self.subTest(dim=dim, newton=newton, np=np):
                dx = (d[0], d[1], d[2] if dim == 3 else 0.0)
                v1 = (-0.3, 0.1, 0.2 if dim == 3 else 0.0)
                v2 = (0.2, -0.15, -0.1 if dim == 3 else 0.0)
                deck = two_atoms_deck(dim, newton, dx, a1, a2, t1.coeffs(alpha, h), t2.coeffs(0.1, 0.5), v1, v2)
                label = f"two atoms dim={dim} newton={newton} np={np}"
                snap = lmptest.read_dump(run_ok(self, deck, np, label).path("two.dump"))[0]
                e1, e2 = a1["E"] / a1["m"], a2["E"] / a2["m"]
                p1, p2 = t1.pressure(a1["rho"], e1), t2.pressure(a2["rho"], e2)
                r2 = sum(c * c for c in dx)
                dvdx = sum((v1[k] - v2[k]) * dx[k] for k in range(3))
                self.assertLess(dvdx, 0.0)
                mu = h * dvdx / (r2 + 0.01 * h * h)
                fvisc = -alpha * (t1.c0 + t2.c0) * mu / (a1["rho"] + a2["rho"])
                wfd = lmptest.lucy_f(math.sqrt(r2), h, dim)
                fpair = -a1["m"] * a2["m"] * (p1 / a1["rho"] ** 2 + p2 / a2["rho"] ** 2 + fvisc) * wfd
                for k, c in enumerate(("fx", "fy", "fz")[:dim]):
                    assert_close(self, snap[c][0], fpair * dx[k], 1e-12, f"{label}: {c} of atom 1")
                    assert_close(self, snap[c][1], -fpair * dx[k], 1e-12, f"{label}: {c} of atom 2")
                de = -0.5 * fpair * dvdx
                for i in (0, 1):
                    assert_close(self, snap["c_d[2]"][i], de, 1e-12, f"{label}: desph of atom {i + 1}")
                assert_close(self, snap["c_d[1]"][0], a2["m"] * dvdx * wfd, 1e-12, f"{label}: drho of atom 1")
                assert_close(self, snap["c_d[1]"][1], a1["m"] * dvdx * wfd, 1e-12, f"{label}: drho of atom 2")
                assert_close(self, snap["c_nasg[1]"][0], p1, 1e-12, f"{label}: pressure of atom 1")
                assert_close(self, snap["c_nasg[1]"][1], p2, 1e-12, f"{label}: pressure of atom 2")
                assert_close(self, snap["c_nasg[2]"][0], t1.temperature(a1["rho"], e1), 1e-12, f"{label}: T of atom 1")
                assert_close(self, snap["c_nasg[2]"][1], t2.temperature(a2["rho"], e2), 1e-12, f"{label}: T of atom 2")


# --------------------------------------------------------------------------------------------
# compute sph/nasg/atom under hybrid/overlay, on a group

COMPUTE_DECK = lmptest.square_lattice(10, ntypes=2, upper_type=2) + """\
variable        r atom 1.0+0.02*sin(2*PI*x/lx)
set             group all sph/rho v_r
variable        E atom 400.0+20.0*cos(2*PI*y/ly)
set             group all sph/e v_E
velocity        all create 0.5 4321
pair_style      hybrid/overlay sph/rhosum 1 sph/nasgliquid
pair_coeff      * * sph/rhosum 2.5
pair_coeff      * * sph/nasgliquid {coeff}
group           lower type 1
fix             integrate all sph
fix             2d all enforce2d
timestep        0.005
compute         nasg lower sph/nasg/atom
compute         rho all sph/rho/atom
compute         e all sph/e/atom
dump            d all custom 10 nasg.dump id type x c_rho c_e c_nasg[1] c_nasg[2]
dump_modify     d format float %.17g
thermo          10
run             20
"""


class PerAtomCompute(unittest.TestCase):
    def test_pressure_and_temperature_of_the_group_under_hybrid(self):
        n = Nasg(c0=12.0, gamma=1.19, pinf=70.0, b=0.3, q=-2.0, cv=1.5, cp=2.0, qprime=0.1)
        for np in (1, 2):
            with self.subTest(np=np):
                r = run_ok(self, COMPUTE_DECK.format(coeff=n.coeffs(0.1, 2.5)), np, f"compute np={np}")
                snaps = lmptest.read_dump(r.path("nasg.dump"))
                self.assertEqual(len(snaps), 3)
                inside = outside = 0
                for s in snaps:
                    for k in range(len(s["id"])):
                        p, t = s["c_nasg[1]"][k], s["c_nasg[2]"][k]
                        if s["type"][k] == 1.0:
                            inside += 1
                            e = s["c_e"][k] / 1.0
                            assert_close(self, p, n.pressure(s["c_rho"][k], e), 1e-12, f"P of atom {s['id'][k]}")
                            assert_close(self, t, n.temperature(s["c_rho"][k], e), 1e-12, f"T of atom {s['id'][k]}")
                        else:
                            outside += 1
                            self.assertEqual((p, t), (0.0, 0.0), f"atom {s['id'][k]} is outside the group")
                self.assertGreater(inside, 100)
                self.assertGreater(outside, 100)


# --------------------------------------------------------------------------------------------
# energy conservation

ENERGY_DECK = """\
# A periodic 2D box of NASG liquid (P = 10, c = 11.7, h = 2.5, 672 particles on a hex
# lattice), inviscid (alpha = 0), moving with a Taylor-Green vortex plus a standing sound
# wave (U = 1, Mach 0.085); fix sph. Run to t = 10: 4.5 sound crossings of the box, about 9
# exchanges of the wave's energy between kinetic and internal.
units           lj
atom_style      sph
dimension       2
boundary        p p p
lattice         hex 1.0
region          box block 0 24 0 14 -0.5 0.5
create_box      1 box
create_atoms    1 box
mass            1 1.0
set             group all sph/rho 1.0
variable        e0 equal -2+(10+1.19*70)*(1-0.3)/0.19
set             group all sph/e ${{e0}}
variable        Lx equal lx
variable        Ly equal ly
variable        vx atom sin(2*PI*x/v_Lx)*cos(2*PI*y/v_Ly)+0.5*sin(4*PI*x/v_Lx)
variable        vy atom -cos(2*PI*x/v_Lx)*sin(2*PI*y/v_Ly)+0.5*sin(2*PI*y/v_Ly)
velocity        all set v_vx v_vy 0.0
pair_style      sph/nasgliquid
pair_coeff      1 1 11.7 0.0 2.5 2.0 1.5 1.19 70 0.3 -2 0.1
fix             integrate all sph
fix             2d all enforce2d
compute         e all sph/e/atom
compute         esum all reduce sum c_e
thermo_style    custom step time ke c_esum
thermo_modify   norm no format float %.16g
thermo          {every}
timestep        {dt}
run             {nsteps}
"""
ENERGY_DT = 0.0025  # c dt/h = 0.012 (see EnergyConservation)
ENERGY_BOUND = 1e-4  # max |E(t) - E(0)| / KE(0) at ENERGY_DT


class EnergyConservation(unittest.TestCase):
    def drift(self, dt):
        nsteps = int(round(10.0 / dt))
        r = run_ok(self, ENERGY_DECK.format(dt=dt, nsteps=nsteps, every=nsteps // 100), 1, f"energy dt={dt}")
        rows = r.thermo()
        self.assertEqual(len(rows), 101)
        e0, ke0 = rows[0][2] + rows[0][3], rows[0][2]
        kes = [row[2] for row in rows]
        # the wave really exchanges energy: KE swings by a good fraction of itself
        self.assertGreater((max(kes) - min(kes)) / ke0, 0.3)
        return max(abs(row[2] + row[3] - e0) for row in rows) / ke0

    def test_total_energy_drift_is_small_and_second_order(self):
        """Kinetic plus internal energy, KE + sum(esph), is conserved by the pair terms exactly
        (force.v + desph sums to zero, Rust unit tests); the integrator (fix sph) conserves it
        to O(dt^2). At dt = 0.0025 (c dt/h = 0.012) the largest drift over the run is below
        1e-4 of the initial kinetic energy; halving dt divides it by 3 to 8 (4 for a
        second-order error; a little more where the growing noise of the next paragraph
        adds to it).
        dt is 1/8 of upstream's usual 0.1 h/c: fix sph integrates inviscid SPH with growing
        particle noise at larger steps, whatever the EOS (sph/taitwater alike, upstream's code
        alike): at 0.1 h/c this box's kinetic energy grows tenfold within t = 20."""
        d1, d2 = self.drift(ENERGY_DT), self.drift(ENERGY_DT / 2)
        note(f"energy conservation (inviscid periodic box, t = 10): max |dE|/KE0 = {d1:.3e} at dt = {ENERGY_DT}, "
             f"{d2:.3e} at dt/2 (ratio {d1 / d2:.2f}; bound {ENERGY_BOUND:g})")
        self.assertLess(d1, ENERGY_BOUND)
        self.assertTrue(3.0 < d1 / d2 < 8.0, f"drift {d1:.3e} at dt, {d2:.3e} at dt/2: ratio {d1 / d2:.2f}")


# --------------------------------------------------------------------------------------------
# extremes

COVOLUME_DECK = """\
# A Noble-Abel gas (Pinf = 0, b = 0.8: 1/b = 1.25) compressed by a converging flow at
# Mach 2.4 with a large time step: the density is driven through 1/b within a few steps.
units           lj
atom_style      sph
dimension       2
boundary        p p p
lattice         sq 1.0
region          box block 0 32 0 4 -0.5 0.5
create_box      1 box
create_atoms    1 box
mass            1 1.0
set             group all sph/rho 1.0
set             group all sph/e 5.0
variable        L equal lx
variable        vx atom -20.0*sin(2*PI*x/v_L)
velocity        all set v_vx 0.0 0.0
pair_style      sph/nasgliquid
pair_coeff      1 1 3.0 0.1 2.5 1.4 1.0 1.4 0 0.8 0 0
compute         rho all sph/rho/atom
compute         rmax all reduce max c_rho
fix             integrate all sph
fix             2d all enforce2d
thermo_style    custom step ke press c_rmax
thermo_modify   format float %.10g
thermo          1
timestep        0.02
run             50
"""

PERTURBATION_DECK = """\
# Water-like NASG liquid (SI) with Pinf = 1e9 Pa at rho0 = 1000, P0 = 1 bar, on a periodic
# 2D lattice; density perturbed by rho0*eps*sin(2 pi x/L), energy isentropically with it.
units           si
atom_style      sph
dimension       2
boundary        p p p
lattice         sq 1.0e-3
region          box block 0 40 0 8 -0.5 0.5
create_box      1 box
create_atoms    1 box
mass            1 1.0e-3
variable        eps index 1e-6
variable        P0 equal 1e5
variable        e0 equal {q}+(${{P0}}+{gamma}*{pinf})*(1/1000.0-{b})/({gamma}-1)
variable        drho atom 1000.0*${{eps}}*sin(2*PI*x/lx)
variable        rho atom 1000.0+v_drho
variable        E atom 1.0e-3*(${{e0}}+${{P0}}/1000.0^2*v_drho)
set             group all sph/rho v_rho
set             group all sph/e v_E
pair_style      sph/nasgliquid
pair_coeff      1 1 {coeff}
fix             integrate all sph
fix             2d all enforce2d
compute         nasg all sph/nasg/atom
dump            d all custom 1 pert.dump id x y fx fy c_nasg[1]
dump_modify     d format float %.17g
compute         rho all sph/rho/atom
compute         e all sph/e/atom
dump            s all custom 1 state.dump id c_rho c_e
dump_modify     s format float %.17g
run             0
"""


BELOW_Q_DECK = lmptest.square_lattice(10) + """\
set             group all sph/e 400.0
pair_style      sph/nasgliquid
pair_coeff      * * {coeff}
fix             integrate all sph
fix             2d all enforce2d
compute         nasg all sph/nasg/atom
dump            d all custom 1 nasg.dump id c_nasg[1] c_nasg[2]
dump_modify     d format float %.17g
"""


class Extremes(unittest.TestCase):
    def test_density_driven_through_the_covolume_ends_naming_the_atom(self):
        """The style stops at the first force evaluation that sees rho >= 1/b: an ERROR with
        the atom ID, its density and 1/b; the thermo rows before it are finite."""
        for np in (1, 2):
            with self.subTest(np=np):
                r = lmptest.run(COVOLUME_DECK, np=np, cwd=lmptest.workdir("nasg_covolume"))
                self.assertGreater(r.rc, 0, r.output[-2000:])
                self.assertLess(r.rc, 128)
                errs = r.errors()
                self.assertTrue(errs, r.output[-2000:])
                m = re.match(r"ERROR( on proc \d+)?: pair_style sph/nasgliquid: atom \d+ has a state its equation of "
                             r"state cannot represent \(rho = (\S+), esph = \S+\): rho must stay below the covolume "
                             r"limit 1/b = 1\.25 ", errs[0])
                self.assertTrue(m, errs[0])
                self.assertGreaterEqual(float(m.group(2)), 1.25)
                rows = r.thermo()
                self.assertGreater(len(rows), 1)
                self.assertTrue(all(math.isfinite(v) for row in rows for v in row), rows)
                self.assertGreater(max(row[3] for row in rows), 1.1)  # it was approaching 1/b
                for sign in ("Segmentation fault", "signal", "panicked", "internal error"):
                    self.assertNotIn(sign, r.output)

    def perturbation_run(self, eps, n):
        deck = PERTURBATION_DECK.format(q=repr(n.q), gamma=repr(n.gamma), pinf=repr(n.pinf), b=repr(n.b),
                                        coeff=n.coeffs(0.0, 2.6e-3))
        r = run_ok(self, deck, 1, f"perturbation eps={eps}", args=["-var", "eps", repr(eps)])
        f = lmptest.read_dump(r.path("pert.dump"))[0]
        s = lmptest.read_dump(r.path("state.dump"))[0]
        return f, s

    def test_large_pinf_resolves_small_perturbations(self):
        """Pinf = 1e9 Pa (gamma Pinf = 1.19e9) against P0 = 1e5 Pa and perturbations of
        rho0*eps, eps = 1e-6 and 1e-10 (dP = c^2 drho = 3.5e3 and 0.35 Pa). The force of each
        particle is compared with the SPH sum (same kernel, same pairs) of
        (a) the pressures P0 + dP computed here without cancellation (dP from the exact
            difference of the NASG form): they must agree to the rounding of the style's
            P = (gamma-1)(e-q) rho/(1-b rho) - gamma Pinf, i.e. 8 ulps of gamma Pinf per
            particle, summed over the particle's pairs with the weights of the force;
        (b) the linearized pressures P0 + c^2 drho: to 10 eps (the second-order terms) plus (a).
        The perturbation force is ~1e-9 of the force gamma Pinf alone would give a particle
        with one neighbour, so this shows the EOS's own cancellation is all there is."""
        n = Nasg(c0=1500.0, gamma=1.19, pinf=1e9, b=6.61e-4, q=-1177788.0, cv=3610.0, cp=4296.0)
        rho0, p0, m, h, L = 1000.0, 1e5, 1e-3, 2.6e-3, 0.04
        e0 = n.q + (p0 + n.gamma * n.pinf) * (1.0 / rho0 - n.b) / (n.gamma - 1.0)
        c2 = n.gamma * (p0 + n.pinf) / (rho0 * (1.0 - n.b * rho0))
        for eps in (1e-6, 1e-10):
            with self.subTest(eps=eps):
                f, s = self.perturbation_run(eps, n)
                ids = f["id"]
                self.assertEqual(ids, s["id"])
                x, y = f["x"], f["y"]
                rho, e = s["c_rho"], [E / m for E in s["c_e"]]
                # pressures: exact difference from (rho0, e0), no gamma Pinf in it
                g1 = n.gamma - 1.0
                dp_exact = [g1 * ((e[i] - e0) * rho[i] / (1.0 - n.b * rho[i])
                                  + (e0 - n.q) * (rho[i] - rho0) / ((1.0 - n.b * rho[i]) * (1.0 - n.b * rho0)))
                            for i in range(len(ids))]
                dp_lin = [c2 * (rho[i] - rho0) for i in range(len(ids))]
                dpmax = max(abs(v) for v in dp_exact)
                self.assertLess(abs(dpmax / (c2 * rho0 * eps) - 1.0), 0.01)
                # the compute's pressure: P0 + dP to the same rounding
                for i in range(len(ids)):
                    self.assertLessEqual(abs(f["c_nasg[1]"][i] - (p0 + dp_exact[i])), 8 * EPS * n.gamma * n.pinf / (1 - n.b * rho0))
                fx_ex, fx_lin, bound = [], [], []
                for i in range(len(ids)):
                    a = b = c = 0.0
                    for j in range(len(ids)):
                        if j == i:
                            continue
                        dx = x[i] - x[j]
                        dy = y[i] - y[j]
                        dx -= L * round(dx / L)
                        dy -= 8e-3 * round(dy / 8e-3)
                        r = math.hypot(dx, dy)
                        if r >= h:
                            continue
                        w = lmptest.lucy_f(r, h, 2)
                        a += -m * m * ((p0 + dp_exact[i]) / rho[i] ** 2 + (p0 + dp_exact[j]) / rho[j] ** 2) * w * dx
                        b += -m * m * ((p0 + dp_lin[i]) / rho[i] ** 2 + (p0 + dp_lin[j]) / rho[j] ** 2) * w * dx
                        c += m * m * 2 * 8 * EPS * (n.gamma * n.pinf / (1 - n.b * rho0)) / rho0**2 * abs(w * dx)
                    fx_ex.append(a)
                    fx_lin.append(b)
                    bound.append(c)
                fmax = max(abs(v) for v in fx_ex)
                worst_ex = max(abs(f["fx"][i] - fx_ex[i]) / bound[i] for i in range(len(ids)))
                rel_ex = max(abs(f["fx"][i] - fx_ex[i]) for i in range(len(ids))) / fmax
                rel_lin = max(abs(f["fx"][i] - fx_lin[i]) for i in range(len(ids))) / fmax
                tol_lin = 10 * eps + max(bound) / fmax
                note(f"Pinf = 1e9, eps = {eps:g} (dP = {dpmax:.3g} Pa): force vs exact-dP SPH sum {rel_ex:.2e} of the "
                     f"largest force (at most {worst_ex:.2f} of the rounding bound), vs c^2 drho {rel_lin:.2e} "
                     f"(tolerance {tol_lin:.2e})")
                self.assertLessEqual(worst_ex, 1.0)
                self.assertLessEqual(rel_lin, tol_lin)
                # the perturbation is resolved: the force is the gradient's, not noise
                self.assertLess(max(bound) / fmax, 1e-3 if eps < 1e-8 else 1e-7)

    def test_energy_below_q_is_not_a_state_of_the_liquid(self):
        """NASG's temperature is T = ((e - q) - (1/rho - b) Pinf)/Cv; states with T < 0 (every
        e < q, and more: P < -Pinf, where c^2 < 0) have no physical meaning and the style
        stops with an ERROR naming the atom and the least energy its density allows; just
        above that bound (liquid under tension, -Pinf < P < 0) it runs."""
        n = Nasg(c0=12.0, gamma=1.19, pinf=70.0, b=0.3, q=-2.0, cv=1.5, cp=2.0, qprime=0.1)
        e_min = n.q + (1.0 - n.b) * n.pinf  # T = 0 at rho = 1: P = -Pinf
        base = BELOW_Q_DECK.format(coeff=n.coeffs(0.1, 2.5))
        cases = [(e_min * 1.01, None), (n.q - 1.0, "its NASG temperature T = -"),
                 (e_min * 0.99, "its NASG temperature T = -")]
        for e, expect in cases:
            with self.subTest(e=e):
                deck = base + f"set atom 37 sph/rho 1.0 sph/e {e!r}\nrun 0\n"
                if expect is None:
                    r = run_ok(self, deck, 1, f"e = {e}")
                    s = lmptest.read_dump(r.path("nasg.dump"))[0]
                    k = s["id"].index(37.0)
                    self.assertLess(s["c_nasg[1]"][k], 0.0)  # tension
                    self.assertGreater(s["c_nasg[1]"][k], -n.pinf)
                    self.assertGreater(s["c_nasg[2]"][k], 0.0)
                    continue
                r = lmptest.run(deck, cwd=lmptest.workdir("nasg_below_q"))
                self.assertGreater(r.rc, 0)
                errs = r.errors()
                self.assertTrue(errs and "pair_style sph/nasgliquid: atom 37 has a state its equation of state "
                                "cannot represent (rho = 1.0, esph = " in errs[0], errs or r.output[-2000:])
                self.assertIn(expect, errs[0])
                self.assertIn(f"must be at least q + (1/rho - b) Pinf = {e_min!r}", errs[0])


# --------------------------------------------------------------------------------------------
# the cavity collapse, coarse

CAVITY_TOL = 0.05


class CavityCollapse(unittest.TestCase):
    def test_coarse_collapse_time_matches_rayleigh(self):
        """examples/nasg_cavity at R0/8 particle spacing on 2 ranks (about 1 min): the collapse
        time (SPH to R = 0.4 R0, then the analytic last tenth) and every point of the R(t)
        curve down to 0.4 R0 within 5 % of the incompressible cylindrical Rayleigh solution
        with R_inf = 10 R0; the kinetic energy never above the work of the pressure (no
        growing noise). Measured at this resolution: 3.2 % and 3.5 %; at R0/12 and R0/16 1.0 %
        and 1.1-1.2 % (doc/validation.md): resolution dominates here, alpha = 0.03 adds about 1 %."""
        out = lmptest.workdir("nasg_cavity")
        script = os.path.join(lmptest.ROOT, "examples", "nasg_cavity", "collapse.py")
        t0 = time.time()
        p = subprocess.run([lmptest.PYTHON, script, "--preset", "coarse", "--np", "2", "--out", out],
                           capture_output=True, text=True, timeout=900, stdin=subprocess.DEVNULL)
        self.assertEqual(p.returncode, 0, p.stdout[-2000:] + p.stderr[-3000:])
        with open(os.path.join(out, "collapse.json")) as fh:
            s = json.load(fh)
        note(f"cavity collapse (coarse, {time.time() - t0:.0f} s): t_c SPH/analytic = {s['t_c_sph']:.4f}, "
             f"largest deviation of R(t) {100 * s['max_dev']:.2f} % (tolerance {100 * CAVITY_TOL:g} %)")
        lmptest.log(p.stdout)
        self.assertIsNotNone(s["t_c_sph"], p.stdout)
        self.assertLess(abs(s["t_c_sph"] - 1.0), CAVITY_TOL, p.stdout)
        self.assertLess(s["max_dev"], CAVITY_TOL, p.stdout)
        self.assertLess(s["ke_max_over_work"], 1.0, p.stdout)
        if os.path.exists("/usr/lib/python3/dist-packages/matplotlib"):
            self.assertTrue(os.path.getsize(os.path.join(out, "collapse.png")) > 10000)


def setUpModule():
    global T_START
    T_START = time.time()


def tearDownModule():
    lines = [f"\nsph/nasgliquid measurements (test_nasg.py, {time.time() - T_START:.0f} s):"]
    names = {"first": "run 0 per-atom", "thermo": "thermo", "last": "after-run per-atom"}
    w = lmptest.WORST.get(AB_STYLE)
    if w:
        lines.append(f"  A/B vs upstream sph/idealgas: " + ", ".join(
            f"{names.get(k, k)} {v[0]:.2e}" for k, v in w.items())
            + f" (tolerances {lmptest.PERATOM_TOL:g}, {lmptest.THERMO_TOL:g}, {lmptest.TRAJ_TOL:g})")
    lines += ["  " + m for m in MEASURED]
    print("\n".join(lines), file=sys.stderr)


if __name__ == "__main__":
    unittest.main()
