"""Deck-level tests of pair_style sph/heatgasliquid (decks in tests/heatgasliquid/).

* A/B: one liquid phase with equal masses and densities is upstream's sph/heatconduction with
  D = kappa m/(rho Cp_l) (liquid_ab.lmp through tests/ab/ab_output.lmp, compared as
  tests/lmptest.py compares every style: run 0 per-atom to 1e-12 of each column's largest
  magnitude, thermo over 100 steps to 1e-9 relative, per-atom after the run to 1e-9).
* Conservation: the sum of the internal energies of a random liquid-gas mixture stays constant
  to round-off, for both means, 2D and 3D, newton on and off, 1, 2 and 4 ranks; and the runs
  agree with each other (decomposition independence).
* Two particles, one liquid and one gas: desph equals the closed form.
* hybrid/overlay with sph/taitwater: the two styles' desph add up, forces are sph/taitwater's.
* Two media in contact (contact.lmp): the contact temperature stays at the analytic
  T_c = (eps_l T_l + eps_g T_g)/(eps_l + eps_g); the arithmetic and harmonic means compared at
  three resolutions (the table is printed; tests/plot_contact_temperature.py plots it).
* Stability: the largest stable time step, found by bisection, equals the exact bound of the
  explicit scheme on the lattice (2/lambda_max of the discrete operator) and is compared with
  the estimate 0.1 rho c h^2/kappa the style warns at; the warning itself.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_heatgasliquid -v
"""
import itertools
import math
import os
import re
import sys
import time
import unittest
from concurrent.futures import ThreadPoolExecutor

from tests import lmptest

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "heatgasliquid")
STYLES = ["pair sph/heatgasliquid"]
CONSERVATION_TOL = 1e-13  # |sum E(t) - sum E(0)| / sum E(0), and |sum desph| / sum |desph|
T_START = [time.time()]
REPORT = []  # lines printed at the end of the module


def deck_text(name):
    with open(os.path.join(HERE, name)) as fh:
        return fh.read()


def log(msg):
    lmptest.log(msg)


# --------------------------------------------------------------------------------------------
# A/B against upstream sph/heatconduction


class OneLiquidIsHeatConduction(lmptest.ABCase):
    """liquid_ab.lmp: ref runs sph/heatconduction with D = kappa m/(rho Cp_l), dmp runs
    sph/heatgasliquid; compared with test_ab's comparisons and tolerances."""

    def ab_pair(self, dim, newton, np):
        mk = lambda impl: lmptest.Deck("heatgasliquid/liquid_ab.lmp", deck_text("liquid_ab.lmp"), STYLES,
                                       variables=dict(impl=impl, dim=dim, newton=newton))
        ref_deck, dmp_deck = mk("ref"), mk("dmp")
        label = f"liquid_ab.lmp [dim={dim} newton={newton}] np={np}: upstream sph/heatconduction vs sph/heatgasliquid"
        jobs = [(ref_deck, "ref"), (dmp_deck, "dmp")]
        if np == 1:
            with ThreadPoolExecutor(2) as pool:
                ref, dmp = pool.map(lambda d: self.run_deck(d[0], d[1], np), jobs)
        else:
            ref, dmp = (self.run_deck(d, b, np) for d, b in jobs)
        self.check_ran(ref, label + " (ref)")
        self.check_ran(dmp, label + " (dmp)")
        first = self.compare_dump(label, ref, dmp, "ab_first.dump", lmptest.PERATOM_TOL, STYLES, "first")
        thermo = self.compare_thermo(label, ref, dmp, STYLES)
        last = self.compare_dump(label, ref, dmp, "ab_last.dump", lmptest.TRAJ_TOL, STYLES, "last")
        # the comparison is not vacuous: heat flows
        d = lmptest.read_dump(dmp.path("ab_first.dump"))[0]["c_ab_d[2]"]
        self.assertGreater(max(abs(v) for v in d), 0.0, f"{label}: no heat flow")
        return first, thermo, last

    def test_one_liquid_phase(self):
        worst = [0.0, 0.0, 0.0]
        combos = [(2, "on", 1), (2, "off", 1), (3, "on", 1), (3, "off", 1),
                  (2, "on", 2), (3, "off", 2), (2, "off", 4), (3, "on", 4)]
        for dim, newton, np in combos:
            with self.subTest(dim=dim, newton=newton, np=np):
                res = self.ab_pair(dim, newton, np)
                worst = [max(w, r[0]) for w, r in zip(worst, res)]
                log(f"  A/B dim={dim} newton={newton} np={np}: run 0 per-atom {res[0][0]:.2e}, "
                    f"thermo {res[1][0]:.2e}, after run {res[2][0]:.2e}")
        REPORT.append(f"A/B one liquid vs upstream sph/heatconduction ({len(combos)} configurations): worst "
                      f"run 0 per-atom {worst[0]:.2e} (tol {lmptest.PERATOM_TOL:g}), thermo {worst[1]:.2e} "
                      f"(tol {lmptest.THERMO_TOL:g}), after 100 steps {worst[2]:.2e} (tol {lmptest.TRAJ_TOL:g})")


# --------------------------------------------------------------------------------------------
# conservation, two particles, hybrid/overlay


def thermo_column(run, name):
    """Values of thermo column `name` over all blocks of a run."""
    out = []
    for header, rows in lmptest.thermo_blocks(run.stdout):
        if name in header:
            k = header.index(name)
            out += [r[k] for r in rows]
    return out


class Conservation(lmptest.ABCase):
    def run_mixture(self, np, **variables):
        deck = lmptest.Deck("heatgasliquid/mixture.lmp", deck_text("mixture.lmp"), STYLES, variables=variables)
        r = self.run_deck(deck, "dmp", np)
        self.check_ran(r, deck.label(np))
        return r

    def test_total_energy_is_conserved(self):
        """mixture.lmp (pairs hgl): run 0 |sum desph| and, over 100 steps, |sum E(t) - sum E(0)|
        to round-off, in every configuration; every configuration's thermo agrees with the
        serial newton-on run (to test_ab's THERMO_TOL)."""
        worst_d, worst_e, worst_np = 0.0, 0.0, 0.0
        configs = [(d, m) for d in (2, 3) for m in ("arithmetic", "harmonic")]
        runs = [(n, np) for n in ("on", "off") for np in (1, 2, 4)]
        for dim, mean in configs:
            # serial runs two at a time; the parallel ones on their own
            serial = [c for c in runs if c[1] == 1]
            with ThreadPoolExecutor(2) as pool:
                done = dict(zip(serial, pool.map(lambda c: self.run_mixture(c[1], dim=dim, newton=c[0], mean=mean),
                                                 serial)))
            for c in runs:
                if c not in done:
                    done[c] = self.run_mixture(c[1], dim=dim, newton=c[0], mean=mean)
            for (newton, np), r in done.items():
                what = f"mixture.lmp dim={dim} mean={mean} newton={newton} np={np}"
                with self.subTest(run=what):
                    esum = thermo_column(r, "c_esum")
                    dsum, dabs = thermo_column(r, "c_dsum"), thermo_column(r, "c_dabs")
                    self.assertEqual(len(esum), 12, f"{what}: thermo rows")
                    self.assertGreater(dabs[0], 0.0, f"{what}: no heat flow")
                    d = max(abs(s) / a for s, a in zip(dsum, dabs))
                    e = max(abs(v - esum[0]) for v in esum) / esum[0]
                    # the energy that flowed, as a fraction of the total: what e is small against
                    moved = 0.005 * sum(dabs[1:]) * 10 / esum[0]
                    self.assertLess(d, CONSERVATION_TOL, f"{what}: |sum desph| / sum |desph| = {d:.3e}")
                    self.assertLess(e, CONSERVATION_TOL, f"{what}: sum E drifts by {e:.3e} relative")
                    worst_d, worst_e = max(worst_d, d), max(worst_e, e)
                    log(f"  {what}: |sum desph|/sum|desph| {d:.1e}, sum E drift {e:.1e} "
                        f"(energy exchanged {moved:.1e} of the total)")
                    if (newton, np) != ("on", 1):
                        w = self.compare_thermo(what + " vs newton on np=1", done[("on", 1)], r, STYLES,
                                                "dmp configurations", names=("on np=1", f"{newton} np={np}"),
                                                skip={"c_dsum": "round-off, 1e-17 of sum |desph|"})
                        worst_np = max(worst_np, w[0])
        REPORT.append(f"conservation (24 runs: 2D/3D x both means x newton on/off x np 1/2/4): worst "
                      f"|sum desph|/sum|desph| {worst_d:.1e}, sum E drift over 100 steps {worst_e:.1e} "
                      f"(tol {CONSERVATION_TOL:g}); thermo between configurations {worst_np:.1e}")

    def test_hybrid_overlay_with_taitwater(self):
        """hybrid/overlay sph/taitwater + sph/heatgasliquid: after setup, desph is the sum of
        the two styles' desph (run separately) and the forces are sph/taitwater's; the flowing
        run then goes 100 steps on 2 ranks."""
        for dim, newton, np in ((2, "on", 1), (3, "off", 2)):
            with self.subTest(dim=dim, newton=newton, np=np):
                r = {p: self.run_mixture(np, dim=dim, newton=newton, pairs=p, nsteps=0 if p != "both" else 100)
                     for p in ("both", "tait", "hgl")}
                snap = {p: lmptest.read_dump(r[p].path("first.dump"))[0] for p in r}
                for p in r:
                    self.assertEqual(snap[p]["id"], snap["both"]["id"])
                total = [a + b for a, b in zip(snap["tait"]["c_d"], snap["hgl"]["c_d"])]
                d = lmptest.max_abs_diff_scaled(snap["both"]["c_d"], total)
                self.assertLess(d, 1e-12, f"dim={dim}: desph of hybrid/overlay vs sum of the styles: {d:.2e}")
                for c in ("fx", "fy", "fz"):
                    f = lmptest.max_abs_diff_scaled(snap["both"][c], snap["tait"][c])
                    self.assertLess(f, 1e-14, f"dim={dim}: {c} of hybrid/overlay vs sph/taitwater: {f:.2e}")
                self.assertGreater(max(abs(v) for v in snap["hgl"]["c_d"]), 0.0)
                self.assertEqual(len(thermo_column(r["both"], "c_esum")), 12)
                log(f"  hybrid/overlay dim={dim} newton={newton} np={np}: desph vs sum {d:.1e}")


def two_atoms_deck(dim, newton, mean, first_type, dx, atoms, h):
    setup = [f"mass {t} {a['m']}" for t, a in atoms.items()]
    setup += [f"set type {t} sph/rho {a['rho']} sph/e {a['e']}" for t, a in atoms.items()]
    setup += [f"pair_style sph/heatgasliquid liquid 1 {atoms[1]['kappa']} 300.0 2.0 {atoms[1]['cp']} "
              f"gas 2 {atoms[2]['kappa']} gamma 1.3 molar_mass 28.0 mean {mean}",
              f"pair_coeff * * {h}", "fix hold all sph/stationary"]
    return lmptest.two_atoms_deck(dim, newton, setup, dx, ntypes=2, types=(first_type, 3 - first_type))


class TwoParticles(lmptest.ABCase):
    def test_liquid_gas_pair(self):
        """A liquid atom (T = 300 + (E - 2)/Cp_l) and a gas atom (T = M (gamma - 1)(E/m)/R) at
        distance r < h: desph = -+ m_l m_g/(rho_l rho_g) K (T_l - T_g) F(r), K = kappa_l +
        kappa_g or 4 kappa_l kappa_g/(kappa_l + kappa_g), F the Lucy (1/r) dW/dr; no force."""
        h = 1.0
        atoms = {1: dict(m=0.8, rho=1.1, e=2.5, kappa=0.6, cp=0.02),
                 2: dict(m=0.02, rho=0.05, e=7.0, kappa=0.03)}
        t_l = 300.0 + (atoms[1]["e"] - 2.0) / atoms[1]["cp"]
        t_g = 28.0 * 0.3 * (atoms[2]["e"] / atoms[2]["m"]) / 8314.33
        d = (0.37, -0.21, 0.18)
        worst = 0.0
        for dim, newton, np, mean, first in [(2, "on", 1, "arithmetic", 1), (2, "off", 2, "harmonic", 2),
                                             (3, "off", 1, "harmonic", 1), (3, "on", 2, "arithmetic", 2),
                                             (2, "on", 2, "harmonic", 1), (3, "off", 2, "arithmetic", 1)]:
            with self.subTest(dim=dim, newton=newton, np=np, mean=mean, first_type=first):
                dx = (d[0], d[1], d[2] if dim == 3 else 0.0)
                r = math.sqrt(sum(c * c for c in dx))
                run = self.run_dmp(two_atoms_deck(dim, newton, mean, first, dx, atoms, h), np,
                                   f"two atoms dim={dim} newton={newton} np={np} mean={mean}")
                snap = lmptest.read_dump(run.path("two.dump"))[0]
                kl, kg = atoms[1]["kappa"], atoms[2]["kappa"]
                k = kl + kg if mean == "arithmetic" else 4 * kl * kg / (kl + kg)
                de_l = (atoms[1]["m"] * atoms[2]["m"] / (atoms[1]["rho"] * atoms[2]["rho"]) * k * (t_l - t_g)
                        * lmptest.lucy_f(r, h, dim))
                il = 0 if first == 1 else 1
                what = f"dim={dim} newton={newton} np={np} mean={mean}"
                self.assertClose(snap["c_d[2]"][il], de_l, 1e-12, f"{what}: desph of the liquid atom")
                self.assertClose(snap["c_d[2]"][1 - il], -de_l, 1e-12, f"{what}: desph of the gas atom")
                worst = max(worst, abs(snap["c_d[2]"][il] - de_l) / abs(de_l))
                for c in ("fx", "fy", "fz", "c_d[1]"):
                    self.assertEqual(snap[c], [0.0, 0.0], f"{what}: {c} must vanish")
                log(f"  two atoms {what}: desph {snap['c_d[2]'][il]!r}, closed form {de_l!r}")
        REPORT.append(f"two particles liquid-gas: desph vs closed form, worst relative {worst:.1e} (tol 1e-12)")


# --------------------------------------------------------------------------------------------
# two media in contact

CONTACT = dict(Tl=2.0, Tg=1.0, kl=1.0, kg=0.1, rhol=1.0, rhog=0.16, cl=1.0, cg=1.0 / (1.0 * 0.4))
RESOLUTIONS = (20, 40, 80)  # particles across each slab of length 1


def contact_reference(p=CONTACT):
    """Effusivities, the contact temperature and the diffusivities of contact.lmp's media."""
    el = math.sqrt(p["kl"] * p["rhol"] * p["cl"])
    eg = math.sqrt(p["kg"] * p["rhog"] * p["cg"])
    tc = (el * p["Tl"] + eg * p["Tg"]) / (el + eg)
    return tc, p["kl"] / (p["rhol"] * p["cl"]), p["kg"] / (p["rhog"] * p["cg"])


def contact_exact(x, t, p=CONTACT):
    """The temperature of two semi-infinite media in contact at x = 0 (liquid at x < 0)."""
    tc, al, ag = contact_reference(p)
    if x < 0:
        return tc + (p["Tl"] - tc) * math.erf(-x / (2 * math.sqrt(al * t)))
    return tc + (p["Tg"] - tc) * math.erf(x / (2 * math.sqrt(ag * t)))


def run_contact(n, mean, cwd=None, **extra):
    """contact.lmp at n particles across each slab; returns the run."""
    args = ["-var", "N", str(n), "-var", "mean", mean]
    for k, v in extra.items():
        args += ["-var", k, str(v)]
    return lmptest.run(deck_text("contact.lmp"), args=args, cwd=cwd or lmptest.workdir(f"contact_{mean}_{n}"))


def contact_analysis(run, n, p=CONTACT, dtfac=0.1):
    """Per snapshot after step 0: dict(t, x (layer centres), T (layer means), exact (at the
    layer centres), tc_l and tc_g (the contact temperature extrapolated linearly from the two
    layers next to the interface on the liquid and on the gas side), prof (max |T - exact|))."""
    dx = 1.0 / n
    ml, mg = p["rhol"] * dx * dx, p["rhog"] * dx * dx
    cpl = ml * p["cl"]
    dt = dtfac * dx * dx
    out = []
    # thermo and dump share the interval, from step 0: the thermo rows give the snapshots' steps
    steps = [int(r[0]) for r in run.thermo()]
    snaps = lmptest.read_dump(run.path("contact.dump"))
    assert len(steps) == len(snaps), (len(steps), len(snaps))
    for step, s in list(zip(steps, snaps))[1:]:
        layers = {}
        for ty, x, e in zip(s["type"], s["x"], s["c_e"]):
            temp = e / cpl if ty == 1 else 0.4 * e / mg  # T_l0 = E_l0 = 0; gas: M (gamma-1)/R = 0.4
            layers.setdefault(int(round(x / dx - 0.5)), []).append(temp)
        ks = sorted(layers)
        xs = [(k + 0.5) * dx for k in ks]
        ts = [sum(layers[k]) / len(layers[k]) for k in ks]
        mean_t = dict(zip(ks, ts))
        t = step * dt
        exact = [contact_exact(x, t, p) for x in xs]
        out.append(dict(t=t, x=xs, T=ts, exact=exact,
                        tc_l=1.5 * mean_t[-1] - 0.5 * mean_t[-2], tc_g=1.5 * mean_t[0] - 0.5 * mean_t[1],
                        prof=max(abs(a - b) for a, b in zip(ts, exact))))
    return out


class ContactTemperature(unittest.TestCase):
    # tolerances on |T_c(side) - T_c| / (T_l - T_g) on both sides at every snapshot (t = 0.01,
    # 0.02, 0.03, 0.04); measured: harmonic 0.069, 0.0075, 0.0009, arithmetic 0.118, 0.069, 0.036
    TOL = {"harmonic": {20: 0.08, 40: 0.01, 80: 0.0015}, "arithmetic": {20: 0.13, 40: 0.08, 80: 0.04}}

    def test_contact_temperature_and_the_two_means(self):
        """The contact temperature, extrapolated linearly to x = 0 from the two layers next to
        the interface on each side, against T_c; the whole profile against the erf solution."""
        tc, _, ag = contact_reference()
        dT = CONTACT["Tl"] - CONTACT["Tg"]
        jobs = [(n, m) for n in RESOLUTIONS for m in ("arithmetic", "harmonic")]
        with ThreadPoolExecutor(2) as pool:
            runs = dict(zip(jobs, pool.map(lambda j: run_contact(*j), jobs)))
        table = [f"two media in contact (contact.lmp: kappa_l/kappa_g = 10, eps_l/eps_g = 5, T_c = {tc:.6f}); "
                 "errors / (T_l - T_g):",
                 f"  {'N':>4} {'mean':>10}  {'T_c at t=0.01':>13} {'T_c at t=0.04':>13}  "
                 f"{'profile t=0.04':>14}  {'gas sqrt(alpha t)/dx':>20}  {'sum E drift':>11}"]
        errs = {}
        for (n, mean), r in runs.items():
            with self.subTest(n=n, mean=mean):
                self.assertEqual(r.rc, 0, f"contact N={n} {mean}: {r.output[-2000:]}")
                self.assertEqual(r.errors(), [])
                snaps = contact_analysis(r, n)
                self.assertEqual([round(s["t"], 6) for s in snaps], [0.01, 0.02, 0.03, 0.04])
                side = [max(abs(s["tc_l"] - tc), abs(s["tc_g"] - tc)) / dT for s in snaps]
                prof = snaps[-1]["prof"] / dT
                esum = [row[2] for row in r.thermo()]
                drift = max(abs(e - esum[0]) for e in esum) / esum[0]
                errs[(n, mean)] = (max(side), prof)
                lengths = [math.sqrt(ag * s["t"]) * n for s in (snaps[0], snaps[-1])]
                table.append(f"  {n:>4} {mean:>10}  {side[0]:>13.1e} {side[-1]:>13.1e}  {prof:>14.1e}  "
                             f"{lengths[0]:>9.0f} .. {lengths[1]:<8.0f}  {drift:>11.1e}")
                tol = self.TOL[mean][n]
                self.assertLess(max(side), tol, f"N={n} {mean}: contact temperature off by {max(side):.3e} "
                                                f"of T_l - T_g (tolerance {tol})")
                self.assertLess(drift, CONSERVATION_TOL)
        # the harmonic mean is the more accurate at every resolution, and both converge
        for n in RESOLUTIONS:
            self.assertLess(errs[(n, "harmonic")][0], errs[(n, "arithmetic")][0])
            self.assertLess(errs[(n, "harmonic")][1], errs[(n, "arithmetic")][1])
        for mean in ("arithmetic", "harmonic"):
            e = [errs[(n, mean)][0] for n in RESOLUTIONS]
            self.assertLess(e[2], e[0] / 3, f"{mean}: the T_c error does not converge: {e}")
        REPORT.extend(table)


# --------------------------------------------------------------------------------------------
# stability


def lambda_max(dim, hfac, n):
    """Largest eigenvalue of the linearised exchange on a periodic lattice of n^dim cells of
    spacing 1 with rho c = 1, kappa = 1 (K = 2, particle volume 1): dT_i/dt = -sum_j 2 |F_ij|
    (T_i - T_j), lambda(k) = sum_j 2 |F(r_j)| (1 - cos k.r_j) over the wave vectors of the
    lattice, k = 2 pi m/n. fix sph/stationary is forward Euler on the states at the force
    evaluations, so dt is stable below 2/lambda_max."""
    reach = int(math.ceil(hfac))
    neighbours = []
    for d in itertools.product(range(-reach, reach + 1), repeat=dim):
        r = math.sqrt(sum(c * c for c in d))
        if 0 < r < hfac:
            neighbours.append((d, -lmptest.lucy_f(r, hfac, dim)))
    ks = [2 * math.pi * m / n for m in range(n // 2 + 1)]
    return max(sum(2 * f * (1 - math.cos(sum(a * b for a, b in zip(k, d)))) for d, f in neighbours)
               for k in itertools.product(ks, repeat=dim))


class Stability(unittest.TestCase):
    def stable(self, dim, f, hfac, n, nsteps=400):
        """Whether stability.lmp at dt = f dt_est runs nsteps with the spread of E decaying over
        the second half (an unstable mode may start tiny, but then grows; when it grows until a
        temperature goes negative, the run ends with an error)."""
        r = lmptest.run(deck_text("stability.lmp"), cwd=lmptest.workdir("stability"),
                        args=["-var", "dim", str(dim), "-var", "f", repr(f), "-var", "hfac", str(hfac),
                              "-var", "n", str(n), "-var", "nsteps", str(nsteps)])
        rows = r.thermo()
        if r.rc != 0 or len(rows) < 3:
            self.assertTrue(any("has temperature T = -" in e for e in r.errors()),
                            f"an unstable run must end with the temperature error:\n{r.output[-1500:]}")
            return False, r
        return rows[2][2] < rows[1][2] < rows[0][2], r

    def largest_stable(self, dim, hfac, n, lo=0.5, hi=1.5, iterations=7):
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            if self.stable(dim, mid, hfac, n)[0]:
                lo = mid
            else:
                hi = mid
        return lo, hi

    def test_largest_stable_time_step(self):
        """Bisection on f = dt/dt_est (dt_est = 0.1 rho c h^2/kappa) brackets the exact bound
        2/lambda_max of the scheme on the lattice to the bisection's resolution."""
        lines = ["largest stable time step / the estimate 0.1 rho c h^2/kappa (one liquid, lattice spacing dx):"]
        cases = [(2, 2.0, 16), (2, 3.0, 16), (3, 2.0, 12)]
        with ThreadPoolExecutor(2) as pool:
            found = list(pool.map(lambda c: self.largest_stable(*c), cases))
        for (dim, hfac, n), (lo, hi) in zip(cases, found):
            exact = 2.0 / lambda_max(dim, hfac, n) / (0.1 * hfac * hfac)
            infinite = 2.0 / lambda_max(dim, hfac, 48 if dim == 2 else 24) / (0.1 * hfac * hfac)
            with self.subTest(dim=dim, hfac=hfac):
                self.assertLessEqual(lo - 0.01, exact, f"{dim}D h={hfac}dx: stable at {lo}, bound {exact}")
                self.assertGreaterEqual(hi + 0.01, exact, f"{dim}D h={hfac}dx: unstable at {hi}, bound {exact}")
            lines.append(f"  {dim}D h = {hfac:g} dx, {n}^{dim} lattice: measured between {lo:.3f} and {hi:.3f}, "
                         f"exact bound {exact:.4f} (infinite lattice {infinite:.4f})")
        REPORT.extend(lines)

    def test_warning_names_the_estimate(self):
        """At setup, rank 0 warns once when dt exceeds the estimate (here 1.6), not below it."""
        for f, warn in ((0.99, False), (1.01, True)):
            for np in (1, 2):
                with self.subTest(f=f, np=np):
                    r = lmptest.run(deck_text("stability.lmp"), np=np, cwd=lmptest.workdir("stability_warning"),
                                    args=["-var", "f", str(f), "-var", "nsteps", "10"])
                    self.assertEqual(r.rc, 0, r.output[-1500:])
                    w = [l for l in r.output.splitlines() if l.startswith("WARNING: pair_style sph/heatgasliquid")]
                    if warn:
                        self.assertEqual(len(w), 1, r.output[-1500:])
                        m = re.search(r"timestep (\S+) exceeds", w[0])
                        self.assertTrue(m and abs(float(m.group(1)) - f * 1.6) < 1e-12, w[0])
                        self.assertIn("exceeds the explicit heat-conduction estimate "
                                      "dt < 0.1 rho c h^2/kappa = 1.6 for type 1 (liquid) "
                                      "(rho = 1, c = 2, h = 2, kappa = 0.5)", w[0])
                    else:
                        self.assertEqual(w, [], r.output[-1500:])

    def test_warning_at_an_interface(self):
        """Between phases the estimate uses K_ij/2: with the arithmetic mean the gas next to the
        liquid limits dt (0.1 * 0.16 * 2.5 * (2 dx)^2 / 0.55 = 0.291 dx^2 in contact.lmp);
        with the harmonic mean dt = 0.3 dx^2 is below every estimate."""
        for mean, warn in (("arithmetic", True), ("harmonic", False)):
            with self.subTest(mean=mean):
                r = run_contact(20, mean, dtfac=0.3, tend=0.01)
                self.assertEqual(r.rc, 0, r.output[-1500:])
                w = [l for l in r.output.splitlines() if l.startswith("WARNING: pair_style sph/heatgasliquid")]
                if warn:
                    self.assertEqual(len(w), 1, r.output[-1500:])
                    self.assertIn("for type 2 (gas) next to type 1 (liquid), K_ij/2 with mean arithmetic", w[0])
                    self.assertIn("dt < 0.1 rho c h^2/kappa = 0.000727273", w[0])
                else:
                    self.assertEqual(w, [])


def setUpModule():
    T_START[0] = time.time()


def tearDownModule():
    if REPORT:
        print(f"\nsph/heatgasliquid ({time.time() - T_START[0]:.0f} s):\n" + "\n".join(REPORT), file=sys.stderr)


if __name__ == "__main__":
    unittest.main()
