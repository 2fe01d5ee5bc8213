"""Deck-level tests of `bond_style kv` (the Kelvin-Voigt bond: spring and dashpot in parallel).

(a) b = 0 is `bond_style harmonic`: the same deck through the stock binary with the built-in
    harmonic (binary "stock") and through bin/lmp-dmp with kv, per-atom forces, energies and
    stresses after `run 0` to 1e-14 of each column's largest magnitude, thermo over 1000 steps
    to 1e-10; in `atom_style hybrid sph bond` with SPH forces (the discrete multiphysics case),
    kv against harmonic, both under bin/lmp-dmp (the stock binary has no atom_style sph).
(b) two equal masses, initial stretch, no other forces, the bond across a periodic boundary
    (so the dashpot reads a ghost atom's velocity): the extension s against the analytic
    under-, critically and over-damped solutions of (m/2) s'' + b s' + 2 K s = 0 (`extension`),
    with tolerances derived from the time step (see TwoBody), and the energy lost against the
    dashpot's work.
(c) a ring of kv bonds (first and second neighbours) with random velocities, across periodic
    boundaries: total momentum conserved to round-off; thermo the same for 1, 2 and 4 MPI
    ranks, newton_bond on and off, and atom_style bond or hybrid sph bond, to 1e-10.
(d) restart round trip (write_restart mid-run, read_restart on 2 ranks, continue) and
    write_data / read_data keep the trajectory and K, r0, b exactly.
(e) bad input ends in an ERROR line naming the style and the argument, never in a crash
    (more cases in tests/bad_input/bond-kv-*.deck).

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_bond_kv -v
Needs `cargo build --release`.
"""
import math
import os
import random
import re
import sys
import unittest
from concurrent.futures import ThreadPoolExecutor

from tests import lmptest
from tests.lmptest import max_abs_diff_scaled, read_dump, run, thermo_diff

THERMO = "thermo_modify norm no format float %.17g"
POOL = ThreadPoolExecutor(max_workers=2)  # runs are short; overlap their start-up


def run_all(jobs):
    """Run (deck, kwargs) jobs concurrently; results in order."""
    return list(POOL.map(lambda job: run(job[0], **job[1]), jobs))


def check_ok(test, r, what):
    test.assertEqual(r.rc, 0, "%s failed (rc %d):\n%s" % (what, r.rc, r.output[-3000:]))
    test.assertEqual(r.errors(), [], what)


# ---------------------------------------------------------------------------------------
# (a) b = 0 against bond_style harmonic

NETWORK = """\
# a random elastic network: 125 atoms, bonds to first (type 1) and second (type 2) lattice
# neighbours, periodic, random velocities; no pair forces
units           lj
dimension       3
boundary        p p p
newton          on {newton_bond}
atom_style      bond
special_bonds   lj/coul 0.0 1.0 1.0
lattice         sc 1.0
region          box block 0 5 0 5 0 5
create_box      2 box bond/types 2 extra/bond/per/atom 20 extra/special/per/atom 80
create_atoms    1 box
set             type 1 type/fraction 2 0.4 2207
displace_atoms  all random 0.08 0.08 0.08 3417 units box
mass            1 1.0
mass            2 1.7
velocity        all create 0.5 8891 loop geom
pair_style      zero 1.6
pair_coeff      * *
comm_modify     cutoff 2.6
create_bonds    many all all 1 0.8 1.2
create_bonds    many all all 2 1.25 1.55
{bonds}
fix             1 all nve
timestep        0.002
"""

SPH_MEMBRANE = """\
# discrete multiphysics: a 2D Tait liquid (SPH) with a bonded membrane of particles in it
units           lj
dimension       2
boundary        p p p
newton          on {newton_bond}
atom_style      hybrid sph bond
special_bonds   lj/coul 0.0 1.0 1.0
lattice         sq 1.0
region          box block 0 20 0 20 -0.5 0.5
create_box      2 box bond/types 2 extra/bond/per/atom 8 extra/special/per/atom 40
create_atoms    1 box
region          membrane block 5 15 8 12 INF INF
set             region membrane type 2
displace_atoms  all random 0.05 0.05 0.0 5519 units box
mass            * 1.0
set             group all sph/rho 1.0
set             group all sph/e 1.0
velocity        all create 0.05 1234 loop geom
group           membrane type 2
pair_style      sph/taitwater
pair_coeff      * * 1.0 4.0 0.2 1.6
comm_modify     cutoff 2.6
create_bonds    many membrane membrane 1 0.8 1.2
create_bonds    many membrane membrane 2 1.3 1.5
special_bonds   lj/coul 1.0 1.0 1.0
{bonds}
fix             1 all sph
timestep        0.005
"""

RUN0_AND_THERMO = """\
compute         pe all pe/atom bond
compute         st all stress/atom NULL bond
dump            d all custom 1 peratom.dump id fx fy fz c_pe c_st[1] c_st[2] c_st[3] c_st[4] c_st[5] c_st[6]
dump_modify     d format float %.17g
run             0
undump          d
thermo_style    custom step pe ebond ke etotal press pxx pyy pzz pxy pxz pyz
{thermo}
thermo          50
run             {nsteps}
"""

HARMONIC = "bond_style harmonic\nbond_coeff 1 80.0 1.02\nbond_coeff 2 35.5 1.41"
KV_B0 = "bond_style kv\nbond_coeff * 35.5 1.41 0.0\nbond_coeff 1 80.0 1.02 0"
HYBRID = "bond_style hybrid kv harmonic\nbond_coeff 1 kv 80.0 1.02 0.0\nbond_coeff 2 harmonic 35.5 1.41"


class HarmonicLimit(unittest.TestCase):
    """(a) With b = 0 kv does what bond_style harmonic does, operation for operation."""

    def compare(self, deck, a, b, nsteps=1000):
        jobs = []
        for bonds, kw in (a, b):
            text = deck.format(bonds=bonds, newton_bond=kw.pop("newton_bond")) + RUN0_AND_THERMO.format(
                thermo=THERMO, nsteps=nsteps)
            jobs.append((text, kw))
        ra, rb = run_all(jobs)
        check_ok(self, ra, "reference")
        check_ok(self, rb, "kv")
        da, db = read_dump(ra.path("peratom.dump"))[0], read_dump(rb.path("peratom.dump"))[0]
        self.assertEqual(da["id"], db["id"])
        worst = {c: max_abs_diff_scaled(da[c], db[c]) for c in da if c != "id"}
        for c, w in worst.items():
            self.assertLessEqual(w, 1e-14, "per-atom %s differs by %.3g of its scale" % (c, w))
        self.assertGreater(max(abs(v) for v in da["fx"]), 1.0)
        ta, tb = ra.thermo(), rb.thermo()
        self.assertEqual(len(ta), nsteps // 50 + 1 + 1)  # run 0 prints one row, then the run
        d = thermo_diff(ta, tb)
        self.assertLessEqual(d, 1e-10, "thermo differs by %.3g relative" % d)
        print("\n  per-atom f, pe, stress: worst %.3g of scale; thermo over %d steps: %.3g relative"
              % (max(worst.values()), nsteps, d), file=sys.stderr)

    def test_stock_harmonic_and_kv_b0_atom_style_bond(self):
        for newton_bond, np in (("on", 1), ("off", 2)):
            with self.subTest(newton_bond=newton_bond, np=np):
                self.compare(NETWORK,
                             (HARMONIC, dict(binary="stock", np=np, newton_bond=newton_bond)),
                             (KV_B0, dict(binary="dmp", np=np, newton_bond=newton_bond)))

    def test_kv_as_a_bond_style_hybrid_sub_style(self):
        self.compare(NETWORK,
                     (HARMONIC, dict(binary="stock", newton_bond="on")),
                     (HYBRID, dict(binary="dmp", newton_bond="on")))

    def test_hybrid_sph_bond_kv_b0_equals_harmonic(self):
        for newton_bond in ("on", "off"):
            with self.subTest(newton_bond=newton_bond):
                self.compare(SPH_MEMBRANE,
                             (HARMONIC, dict(binary="dmp", newton_bond=newton_bond)),
                             (KV_B0, dict(binary="dmp", newton_bond=newton_bond)))


# ---------------------------------------------------------------------------------------
# (b) two bodies against the analytic solutions

M, K, R0, D0 = 1.0, 100.0, 1.0, 0.1
OMEGA0 = 2.0 * math.sqrt(K / M)  # of the extension s: (m/2) s'' + b s' + 2K s = 0
T_END = 1.0

# compute reduce of local data: LAMMPS 4 Feb 2025 needs `inputs local`; 29 Sep 2021 has no such
# keyword (it reduces whatever the compute gives)
REDUCE_LOCAL = " inputs local" if lmptest.lammps_version() >= 20250204 else ""

TWO_BODY = """\
# two atoms of mass {m} bonded by kv, across the periodic x boundary, stretched by {d0}, at rest
units           lj
atom_style      bond
boundary        p p p
region          box block 0 10 -5 5 -5 5
create_box      1 box bond/types 1 extra/bond/per/atom 1
create_atoms    1 single {x1} 0 0 units box
create_atoms    1 single {x2} 0 0 units box
mass            1 {m}
bond_style      kv
bond_coeff      1 {k} {r0} {b}
create_bonds    single/bond 1 1 2
comm_modify     vel yes
fix             1 all nve
timestep        {dt}
compute         bl all bond/local dist engpot force
compute         bond all reduce sum c_bl[1] c_bl[2] c_bl[3]{reduce_local}
# atom 1 sits at x1 = 0.5 r, atom 2 at 10 - 0.5 r: x1 - x2 is +r through the boundary
variable        sdot equal vx[1]-vx[2]
thermo_style    custom step time c_bond[1] v_sdot pe ke etotal c_bond[2] c_bond[3]
{thermo}
thermo          1
run             {nsteps}
"""


def extension(b, t, m=M):
    """s(t) solving (m/2) s'' + b s' + 2 K s = 0: two masses m, spring K, dashpot b, s(0) = D0,
    s'(0) = 0."""
    zeta = b / (2.0 * math.sqrt(K * m))
    w0 = 2.0 * math.sqrt(K / m)
    if abs(zeta - 1.0) < 1e-12:
        return D0 * math.exp(-w0 * t) * (1.0 + w0 * t)
    if zeta < 1.0:
        wd = w0 * math.sqrt(1.0 - zeta * zeta)
        return D0 * math.exp(-zeta * w0 * t) * (math.cos(wd * t) + zeta * w0 / wd * math.sin(wd * t))
    q = math.sqrt(zeta * zeta - 1.0)
    r1, r2 = -w0 * (zeta - q), -w0 * (zeta + q)
    return D0 * (r2 * math.exp(r1 * t) - r1 * math.exp(r2 * t)) / (r2 - r1)


class TwoBody(unittest.TestCase):
    """(b) The extension s = r - r0 of two equal masses against the solutions of `extension`.

    Error bound. LAMMPS' velocity Verlet (fix nve) evaluates forces between its two half
    kicks, so the dashpot sees the half-step velocity v(t - dt/2): b s'(t - dt/2) =
    b s' - (b dt/2) s'' + O(dt^2). The integrated equation is therefore, to first order,
    ((m - b dt)/2) s'' + b s' + 2K s = 0: the dashpot's lag acts as a mass defect b dt. The
    global error against the exact solution is first order in dt, and its leading part is
    exactly s_{m - b dt}(t) - s_m(t) (analytic). The rest is velocity Verlet's own second-order
    error, at most the phase error of a harmonic oscillator, D0 (w0 dt)^2 w0 t / 24. So:

    * |s_lammps - s_{m - b dt}| <= 2 * D0 (w0 dt)^2 w0 T / 24            (second order)
    * |s_lammps - s_m| <= 1.5 * max|s_{m - b dt} - s_m| + the above         (first order)
    * halving dt halves the error against s_m (ratio 1.8..2.2).

    Energy. With the same modified equation, d/dt[(m/4) s'^2 + K s^2] = -b s'^2 +
    (b dt/4) d(s'^2)/dt: the energy lost equals the dashpot's work W = int b s'^2 dt up to
    the boundary term (b dt/4) s'(t)^2, which does not accumulate, plus second-order terms
    (velocity Verlet's energy fluctuation and the trapezoid rule for W, together below
    (w0 dt)^2 E0). Checked: |E0 - E - W| <= 1.5 (b dt/4) max s'^2 + (w0 dt)^2 E0, and
    |E0 - E - W + (b dt/4) s'^2| <= (w0 dt)^2 E0.
    """

    DT = 5e-4
    CASES = {"under-damped": 0.5, "critically damped": 20.0, "over-damped": 40.0}

    @classmethod
    def setUpClass(cls):
        jobs = []
        for b in cls.CASES.values():
            for dt in (cls.DT, cls.DT / 2):
                r = R0 + D0
                deck = TWO_BODY.format(m=M, d0=D0, x1=0.5 * r, x2=10.0 - 0.5 * r, k=K, r0=R0, b=b, dt=dt,
                                       thermo=THERMO, nsteps=int(round(T_END / dt)), reduce_local=REDUCE_LOCAL)
                jobs.append((deck, {}))
        cls.runs = dict(zip([(b, dt) for b in cls.CASES.values() for dt in (cls.DT, cls.DT / 2)], run_all(jobs)))

    def rows(self, b, dt):
        r = self.runs[(b, dt)]
        check_ok(self, r, "two-body b=%g dt=%g" % (b, dt))
        rows = r.thermo()
        self.assertEqual(len(rows), int(round(T_END / dt)) + 1)
        return rows

    def test_extension_follows_the_analytic_solutions(self):
        for name, b in self.CASES.items():
            with self.subTest(name, b=b):
                errs = []
                for dt in (self.DT, self.DT / 2):
                    rows = self.rows(b, dt)
                    t = [row[1] for row in rows]
                    s = [row[2] - R0 for row in rows]
                    exact = [extension(b, ti) for ti in t]
                    lagged = [extension(b, ti, m=M - b * dt) for ti in t]
                    second = 2.0 * D0 * (OMEGA0 * dt) ** 2 * OMEGA0 * T_END / 24.0
                    first = max(abs(x - y) for x, y in zip(lagged, exact))
                    err_lagged = max(abs(x - y) for x, y in zip(s, lagged))
                    err = max(abs(x - y) for x, y in zip(s, exact))
                    self.assertLessEqual(err_lagged, second, "dt=%g: against the lagged-dashpot solution" % dt)
                    self.assertLessEqual(err, 1.5 * first + second, "dt=%g: against the exact solution" % dt)
                    errs.append(err)
                    if dt == self.DT:
                        print("\n  %-17s b=%-4g dt=%g: max|s-s_exact| = %.3g (bound %.3g), "
                              "max|s-s_lagged| = %.3g (bound %.3g)"
                              % (name, b, dt, err, 1.5 * first + second, err_lagged, second), file=sys.stderr)
                ratio = errs[0] / errs[1]
                self.assertTrue(1.8 <= ratio <= 2.2, "error ratio for dt/2: %.3f (first order expected)" % ratio)

    def test_energy_lost_is_the_dashpot_work(self):
        for name, b in self.CASES.items():
            with self.subTest(name, b=b):
                dt = self.DT
                rows = self.rows(b, dt)
                e0 = rows[0][6]
                self.assertAlmostEqual(e0, K * D0 * D0, delta=1e-12)
                work, worst, worst_corrected, sdot2 = 0.0, 0.0, 0.0, 0.0
                for a, c in zip(rows, rows[1:]):
                    work += 0.5 * dt * b * (a[3] ** 2 + c[3] ** 2)  # trapezoid rule for int b s'^2
                    lost = e0 - c[6]
                    worst = max(worst, abs(lost - work))
                    worst_corrected = max(worst_corrected, abs(lost - work + 0.25 * b * dt * c[3] ** 2))
                    sdot2 = max(sdot2, c[3] ** 2)
                second = (OMEGA0 * dt) ** 2 * e0
                self.assertGreater(work, 0.5 * e0)  # a good part of the energy was dissipated
                self.assertLessEqual(worst, 1.5 * 0.25 * b * dt * sdot2 + second)
                self.assertLessEqual(worst_corrected, second)
                print("\n  %-17s b=%-4g: W = %.6f, E0 - E = %.6f, max|E0 - E - W| = %.3g, corrected %.3g (bound %.3g)"
                      % (name, b, work, e0 - rows[-1][6], worst, worst_corrected, second), file=sys.stderr)

    def test_compute_bond_local_sees_spring_and_dashpot(self):
        # single(): engpot = K s^2, force = -(2K s + b s') with the velocities of the output step
        for b in self.CASES.values():
            rows = self.rows(b, self.DT)
            for row in rows[:: len(rows) // 20]:
                s, sdot, engpot, force = row[2] - R0, row[3], row[7], row[8]
                self.assertAlmostEqual(engpot, K * s * s, delta=1e-12)
                self.assertAlmostEqual(force, -(2.0 * K * s + b * sdot), delta=1e-10 * (1.0 + abs(force)))
                self.assertAlmostEqual(row[4], engpot, delta=1e-12)  # thermo pe: the spring only


# ---------------------------------------------------------------------------------------
# (c) a ring: momentum, MPI ranks, newton_bond, atom styles

def ring_data(style, n=48, seed=7):
    """A data file: a ring of n atoms (two types, masses 1 and 1.5) centred on the corner of a
    periodic 24 x 24 box, so that it crosses both periodic boundaries; bonds to first
    (type 1) and second (type 2) neighbours; random velocities with a net momentum."""
    rnd = random.Random(seed)
    box = 24.0
    radius = n / (2.0 * math.pi)
    atoms, vels = [], []
    for k in range(n):
        phi = 2.0 * math.pi * k / n
        x = radius * math.cos(phi) + rnd.uniform(-0.1, 0.1)
        y = radius * math.sin(phi) + rnd.uniform(-0.1, 0.1)
        ix, iy = math.floor(x / box), math.floor(y / box)
        x, y = x - ix * box, y - iy * box
        t = 1 + k % 2
        if style == "bond":
            atoms.append("%d 1 %d %.17g %.17g 0 %d %d 0" % (k + 1, t, x, y, ix, iy))
        else:  # hybrid sph bond: id type x y z rho esph cv molecule
            atoms.append("%d %d %.17g %.17g 0 1.0 1.0 1.0 1 %d %d 0" % (k + 1, t, x, y, ix, iy))
        vels.append("%d %.17g %.17g 0" % (k + 1, rnd.gauss(0.3, 1.0), rnd.gauss(-0.2, 1.0)))
    bonds = ["%d %d %d %d" % (2 * k + 1, 1, k + 1, (k + 1) % n + 1) for k in range(n)]
    bonds += ["%d %d %d %d" % (2 * k + 2, 2, k + 1, (k + 2) % n + 1) for k in range(n)]
    bonds.sort(key=lambda l: int(l.split()[0]))
    return "\n".join([
        "ring of kv bonds", "", "%d atoms" % n, "2 atom types", "%d bonds" % (2 * n), "2 bond types", "",
        "0 %g xlo xhi" % box, "0 %g ylo yhi" % box, "-0.5 0.5 zlo zhi", "",
        "Masses", "", "1 1.0", "2 1.5", "",
        "Atoms # %s" % ("bond" if style == "bond" else "hybrid"), "", *atoms, "",
        "Velocities", "", *vels, "",
        "Bonds", "", *bonds, ""])


RING = """\
units           lj
dimension       2
boundary        p p p
newton          on {newton_bond}
atom_style      {atom_style}
bond_style      kv
read_data       ring.data
bond_coeff      1 100.0 1.05 2.0
bond_coeff      2 30.0 1.96 0.5
comm_modify     vel yes
fix             1 all nve
fix             2d all enforce2d
timestep        0.002
variable        px equal mass(all)*vcm(all,x)
variable        py equal mass(all)*vcm(all,y)
thermo_style    custom step pe ke etotal press v_px v_py
{thermo}
thermo          50
"""


def ring_deck(atom_style="bond", newton_bond="on", tail="run 1000\n"):
    style = "bond" if atom_style == "bond" else "hybrid sph bond"
    return RING.format(atom_style=style, newton_bond=newton_bond, thermo=THERMO) + tail


class Ring(unittest.TestCase):
    """(c) Momentum, parallel decomposition and newton_bond."""

    @classmethod
    def setUpClass(cls):
        cls.variants = [("bond", "on", 1), ("bond", "on", 2), ("bond", "on", 4), ("bond", "off", 1),
                        ("bond", "off", 2), ("bond", "off", 4), ("hybrid", "on", 1), ("hybrid", "off", 2)]
        jobs = [(ring_deck(s, nb), dict(np=np, files={"ring.data": ring_data(s)})) for s, nb, np in cls.variants]
        cls.runs = dict(zip(cls.variants, run_all(jobs)))

    def test_momentum_is_conserved(self):
        r = self.runs[("bond", "on", 1)]
        check_ok(self, r, "ring")
        rows = r.thermo()
        p0 = rows[0][5:7]
        self.assertGreater(math.hypot(*p0), 1.0)  # a net momentum to conserve
        e = [row[3] for row in rows]
        self.assertLess(e[-1], 0.9 * e[0])  # and the dashpots dissipate
        worst = max(abs(row[5 + k] - p0[k]) for row in rows for k in (0, 1))
        # round-off: 48 atoms, |m v| ~ 2, 1000 steps
        self.assertLess(worst, 1e-12, "momentum drifted by %.3g" % worst)
        print("\n  |P| = %.3f, max drift %.3g over 1000 steps; E %.3f -> %.3f"
              % (math.hypot(*p0), worst, e[0], e[-1]), file=sys.stderr)

    def test_ranks_newton_and_atom_styles_agree(self):
        ref = self.runs[("bond", "on", 1)]
        check_ok(self, ref, "ring")
        for v in self.variants[1:]:
            with self.subTest(atom_style=v[0], newton_bond=v[1], np=v[2]):
                r = self.runs[v]
                check_ok(self, r, "ring %s" % (v,))
                self.assertEqual(len(r.thermo()), len(ref.thermo()))
                d = thermo_diff(ref.thermo(), r.thermo())
                self.assertLessEqual(d, 1e-10, "thermo differs by %.3g" % d)
                print("\n  atom_style %-6s newton_bond %-3s np %d: thermo %.3g relative to (bond, on, 1)"
                      % (v[0], v[1], v[2], d), file=sys.stderr)


# ---------------------------------------------------------------------------------------
# (d) restart files and data files

def bond_coeffs(path):
    """The 'Bond Coeffs' lines of a data file, as lists of words."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("Bond Coeffs"))
    out = []
    for l in lines[k + 2:]:
        if not l.strip():
            break
        out.append(l.split())
    return out


class RestartAndData(unittest.TestCase):
    """(d) The coefficients survive write_restart/read_restart and write_data/read_data."""

    COEFFS = ("bond_coeff 1 123.456789012345 1.0500000000000007 2.718281828459045\n"
              "bond_coeff 2 30.000000000000004 1.96 0.1\n")

    def test_restart_and_data_round_trips(self):
        data = ring_data("bond")
        full = ring_deck(tail=self.COEFFS + "run 500\nwrite_restart half.restart\nwrite_data half.data\nrun 500\n")
        r_full = run(full, files={"ring.data": data})
        check_ok(self, r_full, "uninterrupted run")
        rows = r_full.thermo()
        second_half = rows[len(rows) // 2:]
        self.assertEqual(second_half[0][0], 500)
        # the data file holds the coefficients exactly (compared as numbers, not text)
        self.assertEqual([[float(w) for w in l] for l in bond_coeffs(r_full.path("half.data"))],
                         [[float(w) for w in l.split()[1:]] for l in self.COEFFS.splitlines()])

        resumed = ("read_restart    half.restart\n"
                   "fix             1 all nve\nfix             2d all enforce2d\n"
                   "variable        px equal mass(all)*vcm(all,x)\nvariable        py equal mass(all)*vcm(all,y)\n"
                   "thermo_style    custom step pe ke etotal press v_px v_py\n%s\nthermo          50\n"
                   "run             500\nwrite_data      again.data\n" % THERMO)
        from_data = ring_deck().replace("ring.data", "half.data").replace("run 1000\n", "reset_timestep 500\nrun 500\n")
        # the data file's own coefficients must be used: drop the deck's bond_coeff lines
        from_data = re.sub(r"^bond_coeff.*\n", "", from_data, flags=re.M)
        from_data += "write_data      again.data\n"
        r_restart, r_data = run_all([
            # read on 2 ranks: rank 0 reads the coefficients and broadcasts them
            (resumed, dict(np=2, files={"half.restart": "@" + r_full.path("half.restart")})),
            (from_data, dict(files={"half.data": "@" + r_full.path("half.data")})),
        ])
        for r, what in ((r_restart, "read_restart"), (r_data, "read_data")):
            with self.subTest(what):
                check_ok(self, r, what)
                self.assertIn("kv", r.output)
                got = r.thermo()
                self.assertEqual([row[0] for row in got], [row[0] for row in second_half])
                d = thermo_diff(second_half, got)
                self.assertLessEqual(d, 1e-10, "%s: continued thermo differs by %.3g" % (what, d))
                print("\n  %s: continued thermo %.3g relative to the uninterrupted run" % (what, d), file=sys.stderr)
                self.assertEqual(bond_coeffs(r.path("again.data")), bond_coeffs(r_full.path("half.data")))


# ---------------------------------------------------------------------------------------
# the plugin API route

class PluginRoute(unittest.TestCase):
    """`plugin load` registers bond_style kv through LAMMPS' plugin API (upstream's own plugin
    command, tests/reference/lmp-pluginref, which does not preload our library)."""

    def test_plugin_load_gives_the_same_run(self):
        if not os.path.exists(os.path.join(lmptest.TARGET, "reference", "libpluginref.so")):
            self.skipTest("upstream plugin command not built (tests/reference/build-reference.sh)")
        deck = TWO_BODY.format(m=M, d0=D0, x1=0.55, x2=9.45, k=K, r0=R0, b=20.0, dt=1e-3, thermo=THERMO, nsteps=200,
                               reduce_local=REDUCE_LOCAL)
        r_plugin, r_dmp = run_all([("plugin load %s\nplugin list\n" % lmptest.PLUGIN + deck, dict(binary="pluginref")),
                                   (deck, dict(binary="dmp"))])
        check_ok(self, r_plugin, "plugin load")
        check_ok(self, r_dmp, "bin/lmp-dmp")
        self.assertIn("bond style plugin kv", r_plugin.output)
        self.assertEqual(r_plugin.thermo(), r_dmp.thermo())


# ---------------------------------------------------------------------------------------
# (e) bad input

BAD_PREAMBLE = """\
units           lj
atom_style      bond
region          box block 0 4 0 4 0 4
create_box      1 box bond/types 2 extra/bond/per/atom 1
create_atoms    1 single 1 1 1
create_atoms    1 single 2 1 1
mass            1 1.0
bond_style      kv
"""


class BadInput(unittest.TestCase):
    """(e) A clean ERROR line that names the style and the argument, no crash."""

    CASES = [
        ("bond_coeff 1 100 1.0", "bond_style kv: bond_coeff expects 4 arguments (N K r0 b), got 3"),
        ("bond_coeff 1 100 1.0 0.5 7", "bond_style kv: bond_coeff expects 4 arguments (N K r0 b), got 5"),
        ("bond_coeff 1 abc 1.0 0.5", "bond_style kv: bond_coeff argument 2 (K) must be a number >= 0, got 'abc'"),
        ("bond_coeff 1 100 x 0.5", "bond_style kv: bond_coeff argument 3 (r0) must be a number >= 0, got 'x'"),
        ("bond_coeff 1 100 1.0 fast", "bond_style kv: bond_coeff argument 4 (b) must be a number >= 0, got 'fast'"),
        ("bond_coeff 1 -100 1.0 0.5", "bond_style kv: bond_coeff argument 2 (K) must be a number >= 0, got '-100'"),
        ("bond_coeff 1 100 1.0 -0.5", "bond_style kv: bond_coeff argument 4 (b) must be a number >= 0, got '-0.5'"),
        ("bond_coeff 3 100 1.0 0.5",
         "bond_style kv: bond_coeff argument 1 (N) must be a bond type or type range within 1-2, got '3'"),
        ("bond_coeff 0*2 100 1.0 0.5",
         "bond_style kv: bond_coeff argument 1 (N) must be a bond type or type range within 1-2, got '0*2'"),
        ("bond_coeff * 100 1.0 0.5\ncreate_bonds single/bond 1 1 2\nfix 1 all nve\nrun 1",
         "bond_style kv: the dashpot of bond type 1 (b = 0.5) needs the velocities of ghost atoms: "
         "use 'comm_modify vel yes'"),
    ]

    def test_errors_name_style_and_argument(self):
        jobs = [(BAD_PREAMBLE + body + "\n", dict(np=2 if k % 3 == 0 else 1)) for k, (body, _) in enumerate(self.CASES)]
        for (body, want), r in zip(self.CASES, run_all(jobs)):
            with self.subTest(body.splitlines()[0]):
                out = r.output
                self.assertGreater(r.rc, 0, "no error exit:\n" + out[-2000:])
                self.assertLess(r.rc, 128, "signal-like exit %d:\n%s" % (r.rc, out[-2000:]))
                for sign in ("Segmentation fault", "Aborted", "panicked", "internal error"):
                    self.assertNotIn(sign, out)
                errors = [l for l in out.splitlines() if l.startswith("ERROR")]
                self.assertTrue(any(l.endswith(want) or (want + " (") in l for l in errors),
                                "want %r, got:\n%s" % (want, "\n".join(errors) or out[-2000:]))


if __name__ == "__main__":
    unittest.main()
