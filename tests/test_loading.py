"""The three ways of loading lammps-dmp into Debian's stock LAMMPS, each running the same small
SPH deck, and the results compared across routes:

1. the preload wrapper `bin/lmp-dmp` (arguments, stdin, exit status and mpirun pass through);
2. the `plugin` command: ours (under bin/lmp-dmp) and upstream's own PLUGIN package command
   (tests/reference/lmp-pluginref, which does NOT preload our library) loading
   target/release/libdmpplugin.so;
3. Python: Debian's python3-lammps plus `lammps_dmp.load(lmp)`, each test in a fresh process.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_loading -v
Needs `cargo build --release` and tests/reference/build-reference.sh.
"""
import json
import math
import os
import unittest

from tests import lmptest
from tests.lmptest import PLUGIN, run, run_python, read_thermo

# 2D Tait water in a periodic box: 256 atoms, 20 steps, thermo every 5 steps at full precision.
DECK = "variable nsteps index 20\n" + lmptest.square_lattice(16) + """\
velocity all create 0.5 4928459 loop geom
pair_style sph/taitwater
pair_coeff 1 1 1.0 10.0 0.5 2.5
compute rho all sph/rho/atom
compute rhosum all reduce sum c_rho
fix 1 all sph
fix 2 all enforce2d
timestep 0.005
thermo 5
thermo_style custom step ke pe press c_rhosum
thermo_modify format float %.15g
run ${nsteps}
"""
STEPS = [0, 5, 10, 15, 20]
# every style of the registries (the core's for pair styles, cpp-shim/register.cpp's for the
# others): one added there is checked here without a change
PAIR_STYLES = lmptest.registered_pair_styles()
FIX_STYLES = lmptest.registered_styles("fix")
COMPUTE_STYLES = lmptest.registered_styles("compute")
BOND_STYLES = lmptest.registered_styles("bond")
LOAD = "plugin load %s\n" % PLUGIN
# the upstream plugin command's runs must not inherit a preload of our library
NO_PRELOAD = {"LD_PRELOAD": ""}

_reference = {}


def reference(np=1):
    """Thermo rows of DECK under bin/lmp-dmp on `np` ranks (computed once per np)."""
    if np not in _reference:
        r = run(DECK, np=np)
        if r.rc != 0:
            raise AssertionError("bin/lmp-dmp failed on the reference deck:\n" + r.output[-3000:])
        _reference[np] = r.thermo()
    return _reference[np]


class Checks(unittest.TestCase):
    def assertRan(self, r, rows=None, nruns=1):
        """Exit 0, no ERROR, thermo rows of `nruns` runs of STEPS; equal to `rows` if given."""
        self.assertEqual(r.rc, 0, "exit status %d:\n%s" % (r.rc, r.output[-3000:]))
        self.assertEqual(r.errors(), [])
        self.assertThermo(r.thermo(), rows, nruns)

    def assertThermo(self, got, want=None, nruns=1):
        self.assertEqual([int(row[0]) for row in got], STEPS * nruns, "thermo rows: %r" % got)
        for row in got:
            self.assertEqual(len(row), 5)
            self.assertTrue(all(math.isfinite(v) for v in row), row)
        if want is not None:
            self.assertEqual(got, want * nruns)

    def assertFails(self, r, *needles):
        """Non-zero exit, not by a signal, and an ERROR line containing every needle."""
        self.assertNotEqual(r.rc, 0, r.output[-3000:])
        self.assertGreater(r.rc, 0, "killed by signal %d" % -r.rc)
        errors = r.errors()
        self.assertTrue(any(all(n in e for n in needles) for e in errors),
                        "no ERROR line containing %r in:\n%s" % (needles, "\n".join(errors) or r.output[-3000:]))


class PreloadWrapper(Checks):
    """bin/lmp-dmp: the stock lmp with the library preloaded."""

    def test_in_file(self):
        r = run(DECK)
        self.assertRan(r, reference())
        self.assertEqual(r.thermo()[0][4], 1.0)  # mean density at step 0 as set

    def test_stdin(self):
        self.assertRan(run(DECK, stdin_deck=True), reference())

    def test_arguments_pass_through(self):
        # -var overrides the deck's index variable, -screen none silences stdout, -log names the log
        r = run(DECK, args=["-var", "nsteps", "10", "-screen", "none", "-log", "my.log"])
        self.assertEqual(r.rc, 0, r.output)
        self.assertEqual(r.thermo(), [])
        self.assertNotIn("Step", r.stdout)
        self.assertFalse(os.path.exists(r.path("log.lammps")))
        self.assertEqual(read_thermo(r.path("my.log")), reference()[:3])

    def test_exit_status_of_an_error_is_that_of_stock_lmp(self):
        bad = "units lj\nno_such_command 1\n"
        stock = run(bad, binary="stock")
        dmp = run(bad)
        self.assertFails(dmp, "Unknown command: no_such_command 1")
        self.assertEqual(dmp.rc, stock.rc)
        # an error of one of our styles ends the same way
        r = run(DECK.replace("pair_style sph/taitwater", "pair_style sph/taitwater 1"))
        self.assertFails(r, "pair_style sph/taitwater: pair_style expects 0 or 2 arguments")
        self.assertEqual(r.rc, stock.rc)

    def test_an_error_with_screen_none_reaches_stderr(self):
        # with the screen off the stock lmp ends silently (the message only in a log, if any);
        # under lmp-dmp rank 0's ERROR line still reaches stderr, once with 2 ranks, and the rest
        # of the screen output stays dropped
        for line, expect in (("pair_style sph/taitwater 1",
                              "ERROR: pair_style sph/taitwater: pair_style expects 0 or 2 arguments"),
                             ("no_such_command 1", "ERROR: Unknown command: no_such_command 1")):
            for np in (1, 2):
                with self.subTest(line=line, np=np):
                    bad = DECK.replace("pair_style sph/taitwater", line)
                    r = run(bad, np=np, args=["-screen", "none", "-log", "none"])
                    self.assertNotEqual(r.rc, 0, r.output[-2000:])
                    self.assertEqual(r.stderr.count(expect), 1, r.stderr[-2000:])
                    self.assertNotIn("LAMMPS (", r.output)
                    self.assertNotIn("WARNING", r.output)
                    self.assertEqual(r.stdout, "")
        stock = run("units lj\nno_such_command 1\n", binary="stock", args=["-screen", "none", "-log", "none"])
        self.assertNotEqual(stock.rc, 0)
        self.assertNotIn("no_such_command", stock.output)

    def test_help(self):
        # -h prints the help and exits before any input is read, so it lists the styles compiled
        # into the binary only, like the stock lmp; check that it runs and exits 0 like stock
        r = run("", args=["-h"])
        stock = run("", binary="stock", args=["-h"])
        self.assertEqual(stock.rc, 0)
        self.assertEqual(r.rc, 0, r.output[-2000:])
        self.assertIn("Large-scale Atomic/Molecular Massively Parallel Simulator", r.stdout)

    def test_mpirun_np2(self):
        r = run(DECK, np=2)
        self.assertRan(r)
        self.assertIn("2 by 1 by 1 MPI processor grid", r.stdout)
        self.assertEqual(r.thermo()[0][1], reference()[0][1])  # same velocities (loop geom)
        self.assertEqual(r.thermo(), reference(np=2))  # deterministic

    def test_clear_keeps_styles(self):
        # styles behave like built-in ones: `clear` does not remove them
        self.assertRan(run(DECK + "clear\n" + DECK), reference(), nruns=2)


class OurPluginCommand(Checks):
    """`plugin ...` under bin/lmp-dmp (cpp-shim/plugin_command.cpp)."""

    def test_load_and_list(self):
        r = run(LOAD + "plugin list\n")
        self.assertEqual(r.rc, 0, r.output)
        self.assertIn("Loaded plugin file " + PLUGIN, r.stdout)
        listed = [l.split(":", 1)[1].strip() for l in r.stdout.splitlines() if l.split(":")[0].strip().isdigit()]
        want = (["pair style plugin " + s for s in PAIR_STYLES] + ["fix style plugin " + s for s in FIX_STYLES]
                + ["compute style plugin " + s for s in COMPUTE_STYLES] + ["bond style plugin " + s for s in BOND_STYLES])
        # every style of the registries (the package may add others, e.g. commands), each listed once
        self.assertEqual(sorted(set(listed) & set(want)), sorted(want))
        self.assertEqual(len(listed), len(set(listed)))

    def test_load_then_run(self):
        self.assertRan(run(LOAD + DECK), reference())

    def test_load_twice_is_harmless(self):
        r = run(LOAD + LOAD + "plugin list\n" + DECK)
        self.assertRan(r, reference())
        self.assertNotIn("WARNING", r.output)
        self.assertEqual(r.stdout.count("pair style plugin sph/taitwater\n"), 1)  # listed once

    def test_unload_then_use(self):
        r = run(LOAD + "plugin unload pair sph/taitwater\nplugin list\n" + DECK)
        self.assertIn("Unloaded pair style sph/taitwater", r.stdout)
        self.assertNotIn("pair style plugin sph/taitwater\n", r.stdout)
        self.assertFails(r, "Unrecognized pair style 'sph/taitwater'")

    def test_unload_of_a_style_in_use(self):
        for style, name, what in [("pair", "sph/taitwater", "the current pair_style"),
                                  ("fix", "sph", "fix 1"), ("compute", "sph/rho/atom", "compute rho")]:
            with self.subTest(style=style):
                r = run(LOAD + DECK + "plugin unload %s %s\n" % (style, name))
                self.assertThermo(r.thermo(), reference())
                self.assertFails(r, "plugin unload: %s style '%s' is in use by %s" % (style, name, what))

    def test_unload_of_a_style_not_loaded(self):
        self.assertFails(run(LOAD + "plugin unload pair lj/cut\n"),
                         "plugin unload: no pair style 'lj/cut' was loaded by a plugin")

    def test_clear(self):
        # `plugin clear` unloads what `plugin load` registered (atom styles are outside the
        # plugin API of this LAMMPS version, so atom_style sph stays)
        r = run(LOAD + "plugin clear\nplugin list\nprint LISTED\n" + DECK)
        listing = r.stdout.split("Currently loaded plugins\n", 1)[1].split("LISTED")[0]
        self.assertNotIn("style plugin", listing)
        self.assertFails(r, "Unrecognized pair style 'sph/taitwater'")

    def test_load_again_after_clear_command(self):
        self.assertRan(run(LOAD + DECK + "clear\n" + LOAD + DECK), reference(), nruns=2)

    def test_load_of_a_missing_file(self):
        self.assertFails(run("plugin load /nonexistent/libnothing.so\n"), "plugin load",
                         "/nonexistent/libnothing.so")

    def test_load_of_a_library_that_is_no_plugin(self):
        libm = "/usr/lib/x86_64-linux-gnu/libm.so.6"
        self.assertFails(run("plugin load %s\n" % libm), "'%s' is not a LAMMPS plugin" % libm)


class UpstreamPluginCommand(Checks):
    """Upstream's PLUGIN package `plugin` command (tests/reference/lmp-pluginref), without any
    preload of our library: proves libdmpplugin.so is a genuine LAMMPS plugin."""

    def test_styles_unknown_without_load(self):
        # a style only lammps-dmp has; and atom_style sph where the LAMMPS has no SPH built in
        r = run("atom_style atomic\npair_style sph/nasgliquid\n", binary="pluginref", env=NO_PRELOAD)
        self.assertFails(r, "Unrecognized pair style 'sph/nasgliquid'")
        if not lmptest.builtin_sph():
            r = run(DECK, binary="pluginref", env=NO_PRELOAD)
            self.assertFails(r, "Unrecognized atom style 'sph'")

    def test_load_and_run(self):
        r = run(LOAD + DECK, binary="pluginref", env=NO_PRELOAD)
        self.assertRan(r, reference())
        self.assertIn("Loading plugin: lammps-dmp", r.stdout)
        warnings = [l for l in r.output.splitlines() if "WARNING" in l]
        if lmptest.builtin_sph():
            # upstream's loader says which built-in styles lammps-dmp's replace, and nothing else
            self.assertTrue(warnings)
            for w in warnings:
                self.assertRegex(w, r"Overriding built-in (pair|fix|compute) style sph(/\S+)? from plugin", w)
        else:
            self.assertEqual(warnings, [])

    def test_list(self):
        r = run(LOAD + "plugin list\n", binary="pluginref", env=NO_PRELOAD)
        self.assertEqual(r.rc, 0, r.output)
        for s in PAIR_STYLES:
            self.assertIn("pair style plugin %s\n" % s, r.stdout)
        for s in FIX_STYLES:
            self.assertIn("fix style plugin %s\n" % s, r.stdout)
        for s in COMPUTE_STYLES:
            self.assertIn("compute style plugin %s\n" % s, r.stdout)
        for s in BOND_STYLES:
            self.assertIn("bond style plugin %s\n" % s, r.stdout)

    def test_load_twice_is_harmless(self):
        self.assertRan(run(LOAD + LOAD + DECK, binary="pluginref", env=NO_PRELOAD), reference())

    def test_clear_leaves_no_dangling_atom_style(self):
        # upstream dlcloses a plugin library when its last style is unloaded; atom_style sph is
        # entered outside the plugin API, so its creator and a live AtomVec outlive `plugin
        # clear` and must still work (they pointed into unmapped code: segfaults)
        decks = {
            "exit": LOAD + "atom_style sph\nplugin clear\n",  # AtomVec destroyed at exit
            "create": LOAD + "plugin clear\nprint CLEARED\natom_style sph\n",
            "run": LOAD + DECK + "plugin clear\nrun 5\n",  # AtomVec used by the next run
        }
        for what, deck in decks.items():
            with self.subTest(what):
                r = run(deck, binary="pluginref", env=NO_PRELOAD)
                self.assertGreaterEqual(r.rc, 0, "killed by signal %d:\n%s" % (-r.rc, r.output[-3000:]))
                self.assertNotIn("Segmentation fault", r.output)
                if what == "run":  # upstream deleted the computes in use: compute reduce fails cleanly
                    self.assertThermo(r.thermo(), reference())
                    # (4 Feb 2025 names the compute: "Compute ID rho for compute reduce ...")
                    self.assertFails(r, "Compute ID", "for compute reduce does not exist")
                else:
                    self.assertEqual(r.rc, 0, r.output[-3000:])

    def test_mpirun_np2(self):
        r = run(LOAD + DECK, binary="pluginref", np=2, env=NO_PRELOAD)
        self.assertRan(r, reference(np=2))
        self.assertIn("2 by 1 by 1 MPI processor grid", r.stdout)


PY_PRELUDE = """\
import json, lammps, lammps_dmp
DECK = %r
def new(log):
    return lammps.lammps(cmdargs=["-log", log, "-screen", "none"])
""" % DECK


class Python(Checks):
    """Debian's python3-lammps with lammps_dmp.load(); each test in a fresh process."""

    def python(self, body, env=None):
        r = run_python(PY_PRELUDE + body, env=env)
        self.assertEqual(r.rc, 0, "python exit status %d:\n%s" % (r.rc, r.output[-3000:]))
        return r, json.loads(r.stdout.strip().splitlines()[-1])

    def test_load_and_run(self):
        r, out = self.python("""
lmp = new("a.log")
n = lammps_dmp.load(lmp)
lmp.commands_string(DECK)
print(json.dumps({"n": n, "step": lmp.get_thermo("step"), "ke": lmp.get_thermo("ke"),
                  "press": lmp.get_thermo("press"), "natoms": lmp.get_natoms(),
                  "path": lammps_dmp.library_path()}))
""")
        self.assertGreater(out["n"], 0)
        self.assertEqual(out["path"], PLUGIN)
        self.assertEqual((out["step"], out["natoms"]), (20, 256))
        self.assertThermo(read_thermo(r.path("a.log")), reference())
        last = reference()[-1]
        self.assertAlmostEqual(out["ke"], last[1], delta=1e-13 * abs(last[1]))
        self.assertAlmostEqual(out["press"], last[3], delta=1e-13 * abs(last[3]))

    def test_two_instances(self):
        r, out = self.python("""
a, b = new("a.log"), new("b.log")
na, nb = lammps_dmp.load(a), lammps_dmp.load(b)
a.commands_string(DECK)
b.commands_string(DECK)
c = new("c.log")
lammps_dmp.load(c)
c.commands_string(DECK)
print(json.dumps({"styles": [x.has_style("pair", "sph/taitwater") for x in (a, b, c)], "n": [na, nb]}))
""")
        self.assertEqual(out["styles"], [True, True, True])
        for log in ("a.log", "b.log", "c.log"):
            with self.subTest(log=log):
                self.assertThermo(read_thermo(r.path(log)), reference())

    def test_clear_keeps_styles(self):
        # `clear` rebuilds LAMMPS' style registries; importing lammps_dmp before the instance
        # is created puts the library in front of LAMMPS::create(), which registers again, as
        # under bin/lmp-dmp (PreloadWrapper.test_clear_keeps_styles)
        r, out = self.python("""
lmp = new("a.log")
lammps_dmp.load(lmp)
lmp.commands_string(DECK)
lmp.command("clear")
after = {k: lmp.has_style(k, s) for k, s in [("atom", "sph"), ("pair", "sph/taitwater"), ("fix", "sph"),
                                              ("compute", "sph/rho/atom")]}
if all(after.values()):
    lmp.commands_string(DECK)
print(json.dumps(after))
""")
        self.assertEqual(out, {"atom": True, "pair": True, "fix": True, "compute": True},
                         "styles lost at `clear` in the Python route")
        self.assertThermo(read_thermo(r.path("a.log")), reference(), nruns=2)

    def test_library_choice_and_errors(self):
        _, out = self.python("""
import ctypes
res = {"default": lammps_dmp.library_path(), "explicit": lammps_dmp.library_path(%r)}
lmp = new("none")
for what, lib in [("missing", "/nonexistent/libdmpplugin.so"), ("not_a_plugin", "/usr/lib/x86_64-linux-gnu/libm.so.6")]:
    try:
        lammps_dmp.load(lmp, library=lib)
        res[what] = None
    except Exception as e:
        res[what] = [type(e).__name__, isinstance(e, OSError), str(e)]
lmp.close()
try:
    lammps_dmp.load(lmp)
except ValueError as e:
    res["closed"] = str(e)
print(json.dumps(res))
""" % PLUGIN)
        self.assertEqual(out["default"], PLUGIN)
        self.assertEqual(out["explicit"], PLUGIN)
        self.assertEqual(out["missing"][:2], ["PluginNotFound", True])
        self.assertIn("/nonexistent/libdmpplugin.so", out["missing"][2])
        self.assertTrue(out["not_a_plugin"][1], out["not_a_plugin"])
        self.assertIn("dmp_register", out["not_a_plugin"][2])
        self.assertIn("closed", out["closed"])

    def test_env_dmp_plugin(self):
        _, out = self.python("""
res = {}
try:
    lammps_dmp.library_path()
except lammps_dmp.PluginNotFound as e:
    res["missing"] = str(e)
print(json.dumps(res))
""", env={"DMP_PLUGIN": "/nonexistent/from-env.so"})
        self.assertIn("/nonexistent/from-env.so", out["missing"])
        _, out = self.python("""
lmp = new("a.log")
lammps_dmp.load(lmp)
print(json.dumps({"path": lammps_dmp.library_path(), "ok": lmp.has_style("pair", "sph/rhosum")}))
""", env={"DMP_PLUGIN": PLUGIN})
        self.assertEqual(out, {"path": PLUGIN, "ok": True})

    def test_error_raises_where_lammps_has_exceptions(self):
        """On LAMMPS versions whose errors are C++ exceptions (always since 2023: Debian 13),
        a lammps-dmp error in a command raises a Python exception that names the style and
        the argument, and the instance goes on; before (Debian 12) the error ends the process."""
        r = run_python(PY_PRELUDE + """
lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none"])
lammps_dmp.load(lmp)
res = {"exceptions": bool(lmp.has_exceptions)}
if res["exceptions"]:
    lmp.command("atom_style sph")
    try:
        lmp.command("pair_style sph/taitwater 1.0")
    except Exception as e:
        res["raised"] = str(e)
    lmp.command("pair_style sph/taitwater")
    res["went_on"] = True
else:
    lmp.command("atom_style sph")
    print(json.dumps(res), flush=True)
    lmp.command("pair_style sph/taitwater 1.0")
    res["went_on"] = True
print(json.dumps(res))
""")
        out = json.loads([l for l in r.stdout.splitlines() if l.startswith("{")][-1])
        if out["exceptions"]:
            self.assertEqual(r.rc, 0, r.output[-2000:])
            self.assertIn("pair_style sph/taitwater", out.get("raised", ""), out)
            self.assertIn("argument", out["raised"] + " " + r.output, out)
            self.assertTrue(out["went_on"])
        else:
            self.assertNotEqual(r.rc, 0, "without exceptions a LAMMPS error ends the process")
            self.assertNotIn("went_on", out)


    def test_instances_accepted_and_refused(self):
        # a lammps.lammps, or a PyLammps/IPyLammps through its .lmp; anything else is a
        # TypeError saying what is wanted (a bare address used to crash the process)
        _, out = self.python("""
import ctypes
res = {}
for what, obj in [("int", 12345), ("str", "lmp"), ("none", None), ("pointer", ctypes.c_void_p(12345))]:
    try:
        lammps_dmp.load(obj)
        res[what] = None
    except TypeError as e:
        res[what] = str(e)
plain = lammps.lammps(cmdargs=["-log", "none", "-screen", "none"])
res["version"] = plain.version()
plain.close()
for cls in ("PyLammps", "IPyLammps"):
    if not hasattr(lammps, cls):
        res[cls] = "absent"
        continue
    L = getattr(lammps, cls)(cmdargs=["-log", "none", "-screen", "none"])
    res[cls] = [lammps_dmp.load(L) > 0, L.lmp.has_style("pair", "sph/taitwater")]
    L.close()
print(json.dumps(res))
""")
        for what in ("int", "str", "none", "pointer"):
            self.assertIsNotNone(out[what], what)
            self.assertIn("lammps_dmp.load expects a lammps.lammps instance (or a lammps.PyLammps or "
                          "lammps.IPyLammps, whose .lmp is used), got", out[what])
        # LAMMPS' python module of 4 Jul 2026 (Debian testing) no longer has PyLammps and
        # IPyLammps (doc/differences.md); up to 4 Feb 2025 both wrap a lammps.lammps
        want = "absent" if out["version"] >= 20260704 else [True, True]
        self.assertEqual(out["PyLammps"], want, out)
        self.assertEqual(out["IPyLammps"], want, out)

    def test_an_error_with_screen_none_reaches_stderr(self):
        for line, expect in (("pair_style sph/taitwater extra",
                              "ERROR: pair_style sph/taitwater: pair_style expects 0 or 2 arguments"),
                             ("no_such_command", "ERROR: Unknown command: no_such_command")):
            with self.subTest(line=line):
                r = run_python(PY_PRELUDE + """
lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none"])
lammps_dmp.load(lmp)
lmp.command("atom_style sph")
print("BEFORE")
lmp.command(%r)
""" % line)
                self.assertEqual(r.rc, 1, r.output[-2000:])
                self.assertIn(expect, r.stderr)
                # the rest of the screen output stays dropped
                self.assertNotIn("LAMMPS (", r.output)
                self.assertEqual(r.stdout.strip(), "BEFORE")

    def test_unversioned_liblammps_falls_back_to_the_versioned_one(self):
        # Debian 12's python3-lammps opens liblammps.so, which only liblammps-dev ships; after
        # `import lammps_dmp` it falls back to liblammps.so.0 (on this machine, which has
        # liblammps-dev, a stand-in for ctypes' CDLL shows the fallback; tests/test_fresh_root.py
        # checks a machine without it)
        _, out = self.python("""
import lammps.core
calls = []
def fake(name, *a, **k):
    calls.append(name)
    if name != "liblammps.so.0":
        raise OSError(name + ": cannot open shared object file")
    return "opened " + name
f = lammps_dmp._versioned_library_fallback(fake)
res = {"patched": getattr(lammps.core.CDLL, "lammps_dmp_fallback", False), "opened": f("liblammps.so")}
try:
    f("libother.so")
except OSError as e:
    res["other"] = str(e)
res["calls"] = calls
print(json.dumps(res))
""")
        self.assertEqual(out, {"patched": True, "opened": "opened liblammps.so.0",
                               "other": "libother.so: cannot open shared object file",
                               "calls": ["liblammps.so", "liblammps.so.0", "libother.so"]})

if __name__ == "__main__":
    unittest.main()
