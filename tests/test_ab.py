"""A/B tests of every SPH style of lammps-dmp against upstream's SPH package.

The same deck runs through the upstream reference (tests/reference/lmp-ref: on Debian 12 the
stock lmp with upstream's SPH styles built from Debian's source package, on Debian 13 the
stock lmp with its built-in SPH styles; both with the pre-2020 `meso` names added) and through
lammps-dmp (bin/lmp-dmp, whose styles replace the built-in ones on Debian 13), on the same
number of MPI ranks, and the outputs are compared:

* per-atom, after setup (`run 0`): x, v, f, drho, desph, rho, e, T of every atom, sorted by
  atom id; each column's worst |ref - dmp| must be below PERATOM_TOL (1e-12) of the column's
  largest magnitude (in either run);
* thermo every 10 steps over 100 steps (step ke pe press, reduce sums of rho, e, T, and the
  upstream deck's own columns), printed with %.16g: every entry must agree to THERMO_TOL
  (1e-9) relative, with a floor relative to the column's scale (see `thermo_column_diff`);
* per-atom again at the start and the end of that run, to TRAJ_TOL (1e-9) of each column's
  largest magnitude.

Decks: upstream's example decks (examples/PACKAGES/sph/*, copied into the work directory and
changed only in run length and output: see `upstream_deck`), and our own decks in tests/ab/
(LAMMPS inputs parametrized with -var dim/newton/...; all end in tests/ab/ab_output.lmp, the
shared output protocol), which together cover every style in 2D and 3D, newton on and off,
hybrid/overlay, two atom types with different coefficients, and 1, 2 and 4 MPI ranks.

Known upstream bugs, which lammps-dmp deliberately does not reproduce; the A/B decks avoid
them and the `Analytic` tests check ours against hand-computed values instead:

1. sph/lj adds its long-range correction lrc to P/rho^2 once per neighbour (it accumulates
   in fi inside the j loop); ours adds it once per pair. lrc vanishes at h = (2/3)^(1/6),
   which the sph/lj A/B deck uses.
2. sph/idealgas calls ev_tally twice per pair (twice the virial whenever LAMMPS tallies it
   per pair: newton off, or per-atom virial), and does not mirror viscosity[j][i] (left
   uninitialized for itype > jtype). So the sph/idealgas decks have one atom type, and
   `press` is compared only with newton on (where LAMMPS computes the virial as f.r). 4 Feb
   2025 (Debian 13) tallies once: there `press` is compared with newton off too; the
   viscosity[j][i] defect remains.
3. sph/lj prints "setting cut[i][j] = ..." from pair_coeff: harmless, ignored.

Further upstream problems found by these tests (see the tests named):

4. fix sph sets vest = v in setup_pre_force on the owned atoms only; the ghosts keep the vest
   that borders() sent before, so on the first setup of a deck (and on every later setup,
   where owned vest is reset to v) pairs with a ghost use a stale velocity and the result
   depends on the decomposition. lammps-dmp sends vest to the ghosts there. ab_output.lmp
   therefore starts with a priming `run 0` (after it, borders() sends vest = v in both) and
   writes its last dump during the run instead of in a later `run 0`; the two-atom
   `Analytic` tests run on 2 ranks with the atoms on different ranks.
5. pair_style hybrid with `pair_coeff I J none`: the sub-style's neighbour list still holds
   I-J pairs at distance exactly 0 (a none pair's neighbour cutoff is 0, lists keep
   rsq <= cutneighsq), and its cutsq[I][J] is never set; upstream compares with that
   uninitialized value (its result depends on the heap: it differs between np=2 and np=4 in
   cavity_flow, whose wall and driver atoms coincide at the two top corners, and with
   MALLOC_PERTURB_); ours uses the cutsq LAMMPS set (0 for unmapped pairs), so such pairs
   do not interact. The cavity_flow A/B adds `neigh_modify exclude type 2 3` to keep
   upstream's answer deterministic; Analytic.test_hybrid_none_pairs_do_not_interact checks ours.
6. sph/idealgas with two atom types (the shock tubes): bug 2's uninitialized
   viscosity[2][1]; only the state after setup is compared with upstream, the dynamics of
   ours between 1 and 2 ranks.
7. examples/PACKAGES/sph/shock_tube/shock2d.lmp of 29 Sep 2021 misspells `compute ...
   shp/rho/atom`, so it does not run as distributed; the copy fixes the typo (mended upstream
   by 4 Feb 2025). sph_heat_conduction_2d.lmp does not run on 4 Feb 2025 (its 2D box does not
   straddle z = 0); there the copy centres the box on z = 0.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_ab -v
Needs `cargo build --release` and tests/reference/build-reference.sh. With -v, every
comparison prints its worst differences to stderr; a summary per style is printed at the end.
"""
import math
import os
import re
import sys
import time
import unittest

from tests import lmptest
from tests.lmptest import (  # the A/B harness, shared with test_heatgasliquid, test_nasg, test_viscosity
    COMPUTES,
    NSTEPS,
    PERATOM_TOL,
    THERMO_TOL,
    TRAJ_TOL,
    VERBOSE,
    WORST,
    ABCase,
    Deck,
    log,
    lucy_f,
    our_deck,
    thermo_blocks,
    two_atoms_deck,
)

# the first LAMMPS version checked whose sph/idealgas tallies the virial once per pair (bug 2's
# first half mended: 4 Feb 2025, Debian 13; 29 Sep 2021 still tallies twice)
IDEALGAS_SINGLE_TALLY = 20250204

# our decks run on every (dim, newton, np)
FULL = [(d, n, p) for d in (2, 3) for n in ("on", "off") for p in (1, 2, 4)]

T_START = time.time()


# --------------------------------------------------------------------------------------------
# decks


def tait_deck(dim, newton, density):
    """sph/taitwater alone (continuity) or after sph/rhosum in hybrid/overlay; 2 types."""
    styles = ["pair sph/taitwater", "fix sph", "fix sph/stationary"] + COMPUTES
    if density == "rhosum":
        styles += ["pair sph/rhosum", "pair hybrid/overlay"]
    return our_deck("tait.lmp", styles, dim=dim, newton=newton, density=density)


def morris_deck(dim, newton):
    """sph/taitwater/morris; 2 types."""
    styles = ["pair sph/taitwater/morris", "fix sph", "fix sph/stationary"] + COMPUTES
    return our_deck("morris.lmp", styles, morris_skip(newton), dim=dim, newton=newton)


def morris_skip(newton):
    """Thermo columns not to compare in a deck with sph/taitwater/morris (see
    test_morris_press_newton_off_equals_newton_on)."""
    if newton != "off":
        return {}
    return {"Press": "upstream sph/taitwater/morris tallies only the central part of the pair force "
                     "with newton off (with newton on LAMMPS sums f.r, viscous part included)"}


def idealgas_deck(dim, newton, density):
    """sph/idealgas, one atom type; press is not compared with newton off (upstream bug 2)."""
    styles = ["pair sph/idealgas", "fix sph"] + COMPUTES
    if density == "rhosum":
        styles += ["pair sph/rhosum", "pair hybrid/overlay"]
    skip = {}
    if newton == "off" and lmptest.lammps_version() < IDEALGAS_SINGLE_TALLY:
        skip["Press"] = "upstream sph/idealgas tallies the virial twice per pair with newton off"
    return our_deck("idealgas.lmp", styles, skip, dim=dim, newton=newton, density=density)


def lj_deck(dim, newton):
    """sph/lj at h = (2/3)^(1/6), where the long-range correction vanishes; 2 types."""
    return our_deck("lj.lmp", ["pair sph/lj", "fix sph"] + COMPUTES, dim=dim, newton=newton)


def heat_deck(dim, newton, flow):
    """sph/heatconduction at rest (fix sph/stationary), or with sph/taitwater in a flow."""
    styles = ["pair sph/heatconduction", "fix sph/stationary"] + COMPUTES
    if flow == "yes":
        styles += ["pair sph/taitwater", "pair hybrid/overlay", "fix sph"]
    return our_deck("heat.lmp", styles, dim=dim, newton=newton, flow=flow)


def alias_deck(dim, newton):
    """atom_style meso, fix meso, fix meso/stationary, compute meso/*/atom."""
    styles = ["atom_style meso", "fix meso", "fix meso/stationary", "compute meso/rho/atom",
              "compute meso/e/atom", "compute meso/t/atom", "pair sph/rhosum",
              "pair sph/taitwater/morris", "pair sph/heatconduction", "pair hybrid/overlay"]
    return our_deck("alias.lmp", styles, morris_skip(newton), dim=dim, newton=newton)


UPSTREAM_OUTPUT = re.compile(r"^\s*(dump|dump_modify|undump)\b.*$", re.M)
UPSTREAM_RUN = re.compile(r"^\s*run\s+(?!0\s*(#.*)?$)\S+.*$", re.M)
UPSTREAM_THERMO_STYLE = re.compile(r"^\s*thermo_style\s+custom\s+(.*?)\s*(#.*)?$", re.M)


def upstream_deck(subdir, filename, styles, fixes=(), setup_only=None):
    """An upstream example deck, copied with its directory's files, changed only in output
    and run length: dumps are dropped; its first run becomes `include ab_output.lmp` (a
    priming run 0, run 0 with a per-atom dump, `run 100` with our thermo columns followed by
    the deck's own and a per-atom dump); later runs (`run 0`) stay. `fixes` are (pattern,
    replacement, reason) for upstream problems the deck would otherwise run into (a typo,
    a neighbour setting); each is documented where it is used."""
    src = lmptest.upstream_example(subdir)
    with open(os.path.join(src, filename)) as fh:
        text = fh.read()
    for pattern, repl, _reason in fixes:
        text, n = re.subn(pattern, repl, text)
        assert n, f"{filename}: fix {pattern!r} did not apply"
    text = UPSTREAM_OUTPUT.sub(lambda m: "# [ab] dropped: " + m.group(0).strip(), text)
    m = UPSTREAM_THERMO_STYLE.search(text)
    own = [c for c in m.group(1).split() if c not in ("step", "ke", "pe", "press")] if m else []
    include = "".join(
        [
            f'variable abcols string "{" ".join(own)}"\n' if own else "",
            f"variable abnsteps index {NSTEPS}\n",
            "include ab_output.lmp",
        ]
    )
    first = UPSTREAM_RUN.search(text)
    assert first, f"{filename}: no run to shorten"
    text = text[: first.start()] + f"# [ab] was: {first.group(0).strip()}\n" + include + text[first.end():]
    files = {f: "@" + os.path.join(src, f) for f in os.listdir(src) if f != filename}
    return Deck(f"upstream {subdir}/{filename}", text, styles, files=files, setup_only=setup_only)


# --------------------------------------------------------------------------------------------
# upstream's example decks

# the longer comparison of upstream's examples (the Debian 13 issue's "a few hundred steps")
LONG_STEPS = 300
LONG_THERMO_TOL = 1e-8


def heat_conduction_2d_fixes():
    """The deck's 2D box spans z = 0 to 0.1 lattice spacings; LAMMPS 4 Feb 2025 requires a 2D
    box to straddle z = 0 (create_box: ERROR), so there the copy centres it on z = 0."""
    if lmptest.lammps_version() < 20250204:
        return []
    return [(r"(region\s+box\s+block\s+0 100 0 10 )0 0\.1", r"\g<1>-0.05 0.05",
             "a 2D box must straddle z = 0 on 4 Feb 2025")]



class UpstreamExamples(ABCase):
    def ab_nps(self, deck, nps):
        for np in nps:
            with self.subTest(deck=deck.label(np)):
                self.ab(deck, np)

    WATER_COLLAPSE_STYLES = ["pair sph/rhosum", "pair sph/taitwater", "pair hybrid/overlay", "fix sph",
                             "fix sph/stationary", "read_data (atom_style sph)"] + COMPUTES
    HEAT_STYLES = ["pair sph/heatconduction", "fix sph/stationary"] + COMPUTES

    def test_water_collapse(self):
        deck = upstream_deck("water_collapse", "water_collapse.lmp", self.WATER_COLLAPSE_STYLES)
        self.ab_nps(deck, (1, 2, 4))

    def test_few_hundred_steps(self):
        """water_collapse and both heat-conduction examples over LONG_STEPS steps on 1 and 2
        ranks: the thermo of lammps-dmp and of the reference agree to LONG_THERMO_TOL."""
        decks = [upstream_deck("water_collapse", "water_collapse.lmp", self.WATER_COLLAPSE_STYLES),
                 upstream_deck("heatconduction", "sph_heat_conduction_2d.lmp", self.HEAT_STYLES,
                               fixes=heat_conduction_2d_fixes()),
                 upstream_deck("heatconduction", "sph_heat_conduction_3d.lmp", self.HEAT_STYLES)]
        for deck in decks:
            self.assertIn(f"variable abnsteps index {NSTEPS}\n", deck.text)
            deck.text = deck.text.replace(f"variable abnsteps index {NSTEPS}\n", f"variable abnsteps index {LONG_STEPS}\n")
            for np in (1, 2):
                with self.subTest(deck=deck.label(np)):
                    t0 = time.time()
                    ref, dmp = self.run_both(deck, np)
                    steps = [row[0] for _, rows in thermo_blocks(dmp.stdout) for row in rows]
                    self.assertGreaterEqual(max(steps) - min(steps), LONG_STEPS)
                    worst = self.compare_thermo(deck.label(np), ref, dmp, deck.styles, f"thermo {LONG_STEPS} steps",
                                                tol=LONG_THERMO_TOL)
                    log(f"  {deck.label(np)}: thermo over {LONG_STEPS} steps {worst[0]:.2e} ({time.time() - t0:.1f} s)")

    SHOCK_STYLES = ["pair sph/rhosum", "pair sph/idealgas", "pair hybrid/overlay", "fix sph"] + COMPUTES
    SHOCK_WHY = ("upstream sph/idealgas reads viscosity[2][1], never set (uninitialized), in this "
                 "two-type deck; ours mirrors viscosity[1][2]")

    def shock(self, filename, fixes=()):
        """The shock tubes have two atom types, so upstream's sph/idealgas uses its
        uninitialized viscosity[2][1] as soon as particles approach each other (known bug 2;
        its numbers then depend on the heap contents, e.g. on MALLOC_PERTURB_). A/B: the state
        after setup (all at rest, no viscosity); the dynamics: ours' thermo on 2 ranks vs 1."""
        deck = upstream_deck("shock_tube", filename, self.SHOCK_STYLES, fixes=fixes, setup_only=self.SHOCK_WHY)
        dmp = {}
        for np in (1, 2):
            with self.subTest(deck=deck.label(np)):
                dmp[np] = self.ab(deck, np)[1]
        if len(dmp) == 2:
            label = f"{deck.name}: dmp np=1 vs dmp np=2"
            names = ("dmp np=1", "dmp np=2")
            with self.subTest(deck=label):
                # (thermo only: create_atoms numbers the atoms differently on 1 and 2 ranks)
                t = self.compare_thermo(label, dmp[1], dmp[2], self.SHOCK_STYLES, "dmp np=1 vs np=2", names=names)
                log(f"  {label}: thermo {t[0]:.2e}")

    def test_shock2d(self):
        # 29 Sep 2021's deck misspells the compute style, so it does not run as distributed
        # (4 Feb 2025's is mended)
        with open(os.path.join(lmptest.upstream_example("shock_tube"), "shock2d.lmp")) as fh:
            typo = "shp/rho/atom" in fh.read()
        self.shock("shock2d.lmp", fixes=[(r"shp/rho/atom", "sph/rho/atom",
                                          "upstream deck typo: compute style 'shp/rho/atom'")] if typo else [])

    def test_shock3d(self):
        self.shock("shock3d.lmp")

    def test_cavity_flow(self):
        # `pair_coeff 2 3 none` under pair_style hybrid: the sub-style still gets 2-3 pairs at
        # distance exactly 0 in its neighbour list (PairHybrid's skip list keeps type pairs
        # that "mixing would assign" to it; the none pair's neighbour cutoff is 0 and lists
        # keep rsq <= 0) and never gets cutsq[2][3] set; upstream compares with its
        # uninitialized cutsq[2][3] (heap contents decide), ours with h^2 (see
        # Analytic.test_hybrid_none_pairs_do_not_interact). This deck's driver and wall atoms
        # coincide at the two top corners, so such pairs exist here. Excluding 2-3 from the
        # neighbour list as well gives the physics `none` asks for.
        fix = (r"(?m)^(pair_coeff\s+2 3\s+none.*)$", r"\1\nneigh_modify exclude type 2 3",
               "pair_coeff none leaves pairs within the skin to uninitialized memory in upstream")
        deck = upstream_deck("cavity_flow", "cavity_flow.lmp",
                             ["pair sph/taitwater/morris", "pair hybrid", "fix sph", "fix sph/stationary"]
                             + COMPUTES, fixes=[fix])
        self.ab_nps(deck, (1, 2, 4))

    def test_heat_conduction_2d(self):
        deck = upstream_deck("heatconduction", "sph_heat_conduction_2d.lmp", self.HEAT_STYLES,
                             fixes=heat_conduction_2d_fixes())
        self.ab_nps(deck, (1, 2))

    def test_heat_conduction_3d(self):
        deck = upstream_deck("heatconduction", "sph_heat_conduction_3d.lmp",
                             ["pair sph/heatconduction", "fix sph/stationary"] + COMPUTES)
        self.ab_nps(deck, (1, 2, 4))


# --------------------------------------------------------------------------------------------
# our decks (tests/ab/*.lmp)


class OurDecks(ABCase):
    """Each family on every (dim, newton, np) in FULL."""

    def test_taitwater_continuity(self):
        self.ab_combos(lambda d, n: tait_deck(d, n, "continuity"), FULL)

    def test_rhosum_taitwater_hybrid(self):
        self.ab_combos(lambda d, n: tait_deck(d, n, "rhosum"), FULL)

    def test_taitwater_morris(self):
        self.ab_combos(morris_deck, FULL)

    def test_idealgas(self):
        # continuity density on 1 and 4 ranks, sph/rhosum + sph/idealgas on 2
        self.ab_combos(lambda d, n, np: idealgas_deck(d, n, "rhosum" if np == 2 else "continuity"),
                       [(d, n, np, np) for d, n, np in FULL])

    def test_lj(self):
        self.ab_combos(lj_deck, FULL)

    def test_heatconduction(self):
        self.ab_combos(lambda d, n: heat_deck(d, n, "no"), FULL)

    def test_heatconduction_taitwater_hybrid(self):
        self.ab_combos(lambda d, n: heat_deck(d, n, "yes"), FULL)

    def test_meso_aliases(self):
        self.ab_combos(alias_deck, FULL)


# --------------------------------------------------------------------------------------------
# analytic checks of ours where upstream has a bug (dmp only)

# Ree (1980), J. Chem. Phys. 73, 5401: excess Helmholtz free energy of the LJ fluid per
# particle, A_ex/(NkT) = sum over (power of beta, [coefficients of x^1, x^2, ...]), x = rho beta^(1/4)
REE_A_EX = [
    (0.0, {1: 3.629, 2: 3.632, 3: 3.4975, 4: 2.865, 10: 0.2176}),
    (0.5, {1: -5.369, 2: -6.58, 3: -6.175, 4: 4.269, 5: -1.864}),
    (1.0, {1: -3.492, 2: 9.349, 3: -11.835, 4: 7.954, 5: -2.239}),
]


def ree_pressure(rho, temperature):
    """P = rho T (1 + rho d(A_ex/NkT)/drho) = rho T (1 + x d(A_ex/NkT)/dx)."""
    beta = 1.0 / temperature
    x = rho * beta**0.25
    x_dadx = sum(beta**bp * sum(c * n * x**n for n, c in coeffs.items()) for bp, coeffs in REE_A_EX)
    return rho * temperature * (1.0 + x_dadx)


def lj_lrc(h):
    return -11.1701 * (h**-9 - 1.5 * h**-3)


class Analytic(ABCase):
    def test_lj_two_particles_long_range_correction(self):
        """sph/lj at h = 1 (lrc = 5.58505): two atoms at rest at distance r < h; the force on
        atom 1 is -m^2 (P1/rho1^2 + P2/rho2^2 + 2 lrc) F(r) dx, F the Lucy (1/r)dW/dr, P from
        Ree's EOS computed here independently; drho = desph = 0."""
        h, m = 1.0, 1.3
        atoms = {1: dict(rho=0.8, e=1.6, cv=1.0), 2: dict(rho=0.6, e=5.0, cv=2.0)}
        d = (0.31, -0.22, 0.17)
        for dim, newton, np in [(3, "on", 1), (3, "off", 2), (2, "on", 2), (2, "off", 1)]:
            with self.subTest(dim=dim, newton=newton, np=np):
                dx = (d[0], d[1], d[2] if dim == 3 else 0.0)
                r = math.sqrt(sum(c * c for c in dx))
                self.assertLess(r, h)
                setup = [f"mass * {m}", "pair_style sph/lj", f"pair_coeff 1 1 0.5 {h}"]
                for i, a in atoms.items():
                    setup += [f"set atom {i} sph/rho {a['rho']} sph/e {a['e']} sph/cv {a['cv']}"]
                deck = two_atoms_deck(dim, newton, setup, dx)
                run = self.run_dmp(deck, np, f"sph/lj two atoms dim={dim} newton={newton} np={np}")
                snap = lmptest.read_dump(run.path("two.dump"))[0]
                p_over_rho2 = sum(ree_pressure(a["rho"], a["e"] / a["cv"]) / a["rho"] ** 2 for a in atoms.values())
                fpair = -m * m * (p_over_rho2 + 2.0 * lj_lrc(h)) * lucy_f(r, h, dim)
                what = f"dim={dim} newton={newton} np={np}"
                for k, c in enumerate(("fx", "fy", "fz")[:dim]):
                    self.assertClose(snap[c][0], fpair * dx[k], 1e-12, f"{what}: {c} of atom 1")
                    self.assertClose(snap[c][1], -fpair * dx[k], 1e-12, f"{what}: {c} of atom 2")
                for c in ("c_d[1]", "c_d[2]"):
                    self.assertEqual(snap[c], [0.0, 0.0], f"{c} must vanish at rest")
                log(f"  sph/lj two atoms dim={dim} newton={newton} np={np}: fx {snap['fx'][0]!r} "
                    f"expected {fpair * dx[0]!r} (with lrc {lj_lrc(h)!r})")

    def test_idealgas_two_particles_virial_and_viscosity(self):
        """sph/idealgas, two atoms of different types approaching each other: the force
        includes Monaghan's viscosity with the 1-2 coefficient whichever type comes first, and
        press = (2 KE + r.f)/(dim V) (the pair virial counted once) with newton on and off."""
        h = 1.0
        types = {1: dict(m=0.5, rho=1.1, e=0.9), 2: dict(m=0.8, rho=0.7, e=1.7)}
        visc = {(1, 1): 0.3, (2, 2): 0.5, (1, 2): 0.7}
        d = (0.4, 0.25, -0.2)
        for dim, newton, np, first in [(3, "on", 1, 1), (3, "off", 1, 2), (2, "on", 2, 2), (2, "off", 2, 1),
                                       (3, "off", 2, 1), (2, "on", 1, 1)]:
            with self.subTest(dim=dim, newton=newton, np=np, first_type=first):
                t1, t2 = first, 3 - first
                a1, a2 = types[t1], types[t2]
                dx = (d[0], d[1], d[2] if dim == 3 else 0.0)
                v1 = (-0.3, 0.1, 0.2 if dim == 3 else 0.0)
                v2 = (0.2, -0.15, -0.1 if dim == 3 else 0.0)
                setup = [f"mass {t} {a['m']}" for t, a in types.items()]
                setup += [f"set type {t} sph/rho {a['rho']} sph/e {a['e']}" for t, a in types.items()]
                setup += ["pair_style sph/idealgas"] + [f"pair_coeff {i} {j} {v} {h}" for (i, j), v in visc.items()]
                setup += ["group a1 id 1", "group a2 id 2",
                          "velocity a1 set {} {} {}".format(*v1), "velocity a2 set {} {} {}".format(*v2),
                          "fix integrate all sph"]
                box = 4.0 ** dim
                deck = two_atoms_deck(dim, newton, setup, dx, ntypes=2, types=(t1, t2))
                run = self.run_dmp(deck, np, f"sph/idealgas two atoms dim={dim} newton={newton} np={np}")
                snap = lmptest.read_dump(run.path("two.dump"))[0]
                # expected, from the SPH equations (Monaghan 1992 artificial viscosity)
                r2 = sum(c * c for c in dx)
                dvdx = sum((v1[k] - v2[k]) * dx[k] for k in range(3))
                self.assertLess(dvdx, 0.0)
                state = [(0.4 * a["e"] / a["m"] / a["rho"], math.sqrt(0.4 * a["e"] / a["m"])) for a in (a1, a2)]
                mu = h * dvdx / (r2 + 0.01 * h * h)
                alpha = visc[(min(t1, t2), max(t1, t2))]
                fvisc = -alpha * (state[0][1] + state[1][1]) * mu / (a1["rho"] + a2["rho"])
                wfd = lucy_f(math.sqrt(r2), h, dim)
                fpair = -a1["m"] * a2["m"] * (state[0][0] + state[1][0] + fvisc) * wfd
                what = f"dim={dim} newton={newton} np={np} type of atom 1={t1}"
                for k, c in enumerate(("fx", "fy", "fz")[:dim]):
                    self.assertClose(snap[c][0], fpair * dx[k], 1e-12, f"{what}: {c} of atom 1")
                    self.assertClose(snap[c][1], -fpair * dx[k], 1e-12, f"{what}: {c} of atom 2")
                de = -0.5 * fpair * dvdx
                self.assertClose(snap["c_d[2]"][0], de, 1e-12, f"{what}: desph of atom 1")
                self.assertClose(snap["c_d[2]"][1], de, 1e-12, f"{what}: desph of atom 2")
                self.assertClose(snap["c_d[1]"][0], a2["m"] * dvdx * wfd, 1e-12, f"{what}: drho of atom 1")
                self.assertClose(snap["c_d[1]"][1], a1["m"] * dvdx * wfd, 1e-12, f"{what}: drho of atom 2")
                ke = 0.5 * (a1["m"] * sum(c * c for c in v1) + a2["m"] * sum(c * c for c in v2))
                press = (2.0 * ke + fpair * r2) / (dim * box)
                got = thermo_blocks(run.stdout)[0][1][0][2]
                self.assertClose(got, press, 1e-12, f"{what}: press")
                log(f"  sph/idealgas two atoms {what}: press {got!r} expected {press!r} "
                    f"(virial counted twice would give {(2.0 * ke + 2 * fpair * r2) / (dim * box)!r})")

    def test_idealgas_press_newton_off_equals_newton_on(self):
        """Our sph/idealgas deck: thermo (press and the rest) with newton off equals newton on,
        i.e. the virial is tallied once per pair whichever way LAMMPS computes it."""
        for dim, np, density in [(2, 1, "continuity"), (3, 2, "continuity"), (2, 4, "rhosum"), (3, 1, "rhosum")]:
            label = f"idealgas.lmp [dim={dim} density={density}] np={np}: dmp newton off vs newton on"
            with self.subTest(deck=label):
                on, off = (self.run_deck(idealgas_deck(dim, n, density), "dmp", np) for n in ("on", "off"))
                for n, r in (("on", on), ("off", off)):
                    self.check_ran(r, f"{label} (newton {n})")
                w = self.compare_thermo(label, on, off, ["pair sph/idealgas"], "dmp newton off vs on",
                                        names=("newton on", "newton off"))
                log(f"  {label}: thermo {w[0]:.2e} ({w[1]} at {w[2]})")

    def test_morris_press_newton_off_equals_newton_on(self):
        """Our sph/taitwater/morris deck: thermo (press included) with newton off equals newton
        on: the virial takes the whole pair force, viscous part included, whichever way LAMMPS
        computes it. Upstream's differs by ~1e-6 here (central part only with newton off)."""
        for dim, np in [(2, 1), (3, 2), (2, 4)]:
            label = f"morris.lmp [dim={dim}] np={np}: dmp newton off vs newton on"
            with self.subTest(deck=label):
                on, off = (self.run_deck(morris_deck(dim, n), "dmp", np) for n in ("on", "off"))
                for n, r in (("on", on), ("off", off)):
                    self.check_ran(r, f"{label} (newton {n})")
                w = self.compare_thermo(label, on, off, ["pair sph/taitwater/morris"], "dmp newton off vs on",
                                        names=("newton on", "newton off"))
                log(f"  {label}: thermo {w[0]:.2e} ({w[1]} at {w[2]})")
                # why A/B skips Press with newton off: upstream's differs from the f.r pressure
                ref_off = self.run_deck(morris_deck(dim, "off"), "ref", np)
                self.check_ran(ref_off, f"{label} (upstream, newton off)")
                (h, rows_on), (h2, rows_ref) = (thermo_blocks(r.stdout)[0] for r in (on, ref_off))
                k = h.index("Press")
                d = max(abs(a[k] - b[k]) / max(abs(a[k]), 1e-300) for a, b in zip(rows_on, rows_ref))
                log(f"  {label}: upstream newton off Press against newton on: {d:.2e}")
                self.assertGreater(d, THERMO_TOL, f"{label}: upstream's newton-off pressure agrees after all: "
                                   "the A/B test need not skip it")

    def test_hybrid_none_pairs_do_not_interact(self):
        """`pair_style hybrid` + `pair_coeff 1 2 none`: no 1-2 interaction at all. For a none
        pair, LAMMPS' neighbour cutoff is 0 and lists keep pairs with rsq <= cutneighsq, so
        1-2 atoms at exactly the same position still reach the sub-style's list (PairHybrid's
        skip list keeps type pairs that mixing would assign to the sub-style), while the
        sub-style's cutsq[1][2] is never set: the sub-style must not count 1-2 as within its
        cutoff. (Upstream's cavity_flow deck has such coincident wall/driver atoms.) A moving
        type-2 atom on top of a type-1 atom: no force, drho or desph; a coincident moving 1-1
        pair does feel Morris' viscosity (so the test is not vacuous)."""
        setup = [
            "create_atoms 1 single 0.5 1.0 0.0 units box",
            "create_atoms 1 single 0.5 1.0 0.0 units box",
            "mass * 1.0", "set group all sph/rho 1.0",
            "pair_style hybrid sph/taitwater/morris",
            "pair_coeff * * sph/taitwater/morris 1.0 1.0 0.1 1.0",
            "pair_coeff 1 2 none",
            "group moving id 2 4", "velocity moving set 0.1 0.0 0.0",
            "fix integrate all sph"]
        for newton, np in (("on", 1), ("off", 1), ("on", 2)):
            with self.subTest(newton=newton, np=np):
                deck = two_atoms_deck(2, newton, setup, at=((-0.5, -1.0, 0.0), (-0.5, -1.0, 0.0)), ntypes=2, types=(1, 2))
                run = self.run_dmp(deck, np, f"hybrid none newton={newton} np={np}")
                snap = lmptest.read_dump(run.path("two.dump"))[0]
                what = f"pair_coeff 1 2 none, newton {newton}, np={np}"
                for c in ("fx", "c_d[2]"):
                    self.assertNotEqual(snap[c][2:4], [0.0, 0.0],
                                        f"{what}: the coincident 1-1 control pair (atoms 3, 4) does not interact ({c})")
                for c in ("fx", "fy", "c_d[1]", "c_d[2]"):
                    self.assertEqual(snap[c][0:2], [0.0, 0.0],
                                     f"{what}: {c} of atom 1 (type 1) and atom 2 (type 2, moving) at the same "
                                     f"position must be 0 (1-2 is none); got {snap[c][0:2]}")


def tearDownModule():
    if not WORST:
        return
    names = {"first": "run 0 per-atom", "thermo": "thermo", "last": "after-run per-atom"}
    lines = [f"\nA/B worst differences per style (test_ab.py, {time.time() - T_START:.0f} s; "
             f"tolerances: run 0 per-atom {PERATOM_TOL:g}, thermo {THERMO_TOL:g}, after-run per-atom {TRAJ_TOL:g}):"]
    for style in sorted(WORST):
        parts = [f"{names.get(k, k)} {v[0]:.2e}" for k, v in WORST[style].items()]
        lines.append(f"  {style:30s} " + ", ".join(parts))
    if VERBOSE:
        seen = set()
        lines.append("where the largest nonzero differences occur:")
        for style in sorted(WORST):
            for k, (d, where) in WORST[style].items():
                if d > 0 and where not in seen:
                    seen.add(where)
                    lines.append(f"  {d:.2e} {names.get(k, k)}: {where}")
    print("\n".join(lines), file=sys.stderr)


if __name__ == "__main__":
    unittest.main()
