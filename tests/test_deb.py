"""The Debian package (tools/build-deb.sh): build it, install it on this machine with apt, use
it the three ways a user would, and remove it again.

With the package installed, a small SPH deck (tests/packaging/in.sph) must give exactly the
numbers of the source checkout's bin/lmp-dmp, and conserve kinetic plus internal energy:
  - through /usr/bin/lmp-dmp found on PATH, with no DMP_PLUGIN (1 and 2 MPI ranks),
  - through `plugin load /usr/lib/<multiarch>/lammps/plugins/libdmpplugin.so` in upstream's
    plugin command on the stock lmp (tests/reference/lmp-pluginref, which has nothing of
    lammps-dmp preloaded),
  - from Debian's python3 with no PYTHONPATH: `import lammps_dmp` finds the installed module
    and plugin, and the per-atom fields come back as NumPy arrays,
  - from CMake: find_package(LammpsDmp) with no hints finds the installed config, and CTest
    runs the deck through what it found.
Installing needs root (CI machines are throw-away). The test is skipped when lammps-dmp is
already installed from elsewhere, which it would otherwise replace and remove.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_deb -v
"""
import os
import shutil
import subprocess
import unittest

from tests.lmptest import BINARIES, PYTHON, ROOT, parse_thermo, require_reference, run, workdir

DECK = os.path.join(ROOT, "tests", "packaging", "in.sph")
PROJECT = os.path.join(ROOT, "tests", "packaging", "cmake_project")
APT_ENV = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
APT = ["apt-get", "-y", "-q", "-o", "DPkg::Lock::Timeout=300"]


def sh(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=kw.pop("timeout", 600), **kw)


def dpkg_version(pkg):
    p = sh(["dpkg-query", "-W", "-f=${Status} ${Version}", pkg])
    words = p.stdout.split()
    return words[3] if p.returncode == 0 and words[:3] == ["install", "ok", "installed"] else None


def multiarch():
    return sh(["dpkg-architecture", "-qDEB_HOST_MULTIARCH"]).stdout.strip()


def clean_env():
    """The environment of a user who has only installed the package."""
    # (and Python writes byte code: the package must remove it again)
    e = {k: v for k, v in os.environ.items()
         if k not in ("DMP_PLUGIN", "DMP_LMP", "LD_PRELOAD", "PYTHONPATH", "PYTHONDONTWRITEBYTECODE")}
    e["PATH"] = "/usr/local/bin:/usr/bin:/bin"
    return e


def energy_drift(rows):
    """Relative change of kinetic plus internal energy (columns ke and the esph sum)."""
    e0, e1 = rows[0][1] + rows[0][4], rows[-1][1] + rows[-1][4]
    return abs(e1 - e0) / abs(e0)


@unittest.skipUnless(os.geteuid() == 0, "installing the package needs root")
@unittest.skipIf(dpkg_version("lammps-dmp"), "lammps-dmp is already installed on this machine; "
                 "this test would replace and then remove it")
class DebianPackage(unittest.TestCase):
    deb = None

    @classmethod
    def setUpClass(cls):
        p = sh([os.path.join(ROOT, "tools", "build-deb.sh")], cwd=ROOT)
        if p.returncode != 0:
            raise AssertionError("tools/build-deb.sh failed:\n" + p.stdout + p.stderr)
        cls.deb = p.stdout.strip().splitlines()[-1]
        cls.plugin = "/usr/lib/%s/lammps/plugins/libdmpplugin.so" % multiarch()
        # what the source checkout prints for the deck: the installed package must print the same
        with open(DECK) as fh:
            deck = fh.read()
        r = run(deck)
        assert r.rc == 0, r.output[-3000:]
        cls.reference = r.thermo()
        p = sh(APT + ["install", cls.deb], env=APT_ENV)
        if p.returncode != 0:
            raise AssertionError("apt-get install %s failed:\n%s%s" % (cls.deb, p.stdout, p.stderr))

    @classmethod
    def tearDownClass(cls):
        if dpkg_version("lammps-dmp"):
            p = sh(APT + ["purge", "lammps-dmp"], env=APT_ENV)
            assert p.returncode == 0, p.stdout + p.stderr
        assert dpkg_version("lammps-dmp") is None
        for path in ("/usr/bin/lmp-dmp", cls.plugin, "/usr/lib/python3/dist-packages/lammps_dmp"):
            assert not os.path.exists(path), path + " is still there after removing the package"

    def check_thermo(self, rows, what):
        self.assertEqual(len(rows), 6, what)
        self.assertEqual(rows, self.reference, what)
        self.assertLess(energy_drift(rows), 1e-4, what)

    def test_package_metadata(self):
        with open(os.path.join(ROOT, "Cargo.toml")) as fh:
            version = [l.split('"')[1] for l in fh if l.startswith("version")][0]
        # the Debian release is in the version: +deb12 (bookworm), +deb13 (trixie), +deb14 (forky)
        with open("/etc/os-release") as fh:
            codename = [l.strip().split("=")[1] for l in fh if l.startswith("VERSION_CODENAME=")][0]
        version += "+deb" + {"bookworm": "12", "trixie": "13", "forky": "14"}[codename]
        self.assertEqual(os.path.basename(self.deb), "lammps-dmp_%s_amd64.deb" % version)
        self.assertEqual(os.path.dirname(self.deb), os.path.join(ROOT, "target", "deb"))
        field = lambda f: sh(["dpkg-deb", "-f", self.deb, f]).stdout.strip()
        self.assertEqual(field("Package"), "lammps-dmp")
        self.assertEqual(field("Version"), version)
        depends = [d.strip() for d in field("Depends").split(",")]
        lammps = dpkg_version("lammps")
        self.assertIn("lammps (= %s)" % lammps, depends)
        # the package that holds liblammps.so.0 (liblammps0; Debian 13: liblammps0t64)
        lib = sh(["dpkg-query", "-S", "/usr/lib/%s/liblammps.so.0" % multiarch()]).stdout.split(":")[0]
        self.assertIn(lib, ("liblammps0", "liblammps0t64"))
        self.assertIn("%s (= %s)" % (lib, lammps), depends)
        self.assertEqual(dpkg_version("lammps-dmp"), version)

    def test_installed_files(self):
        files = set(sh(["dpkg", "-L", "lammps-dmp"]).stdout.split())
        doc = "/usr/share/doc/lammps-dmp"
        for path in ["/usr/bin/lmp-dmp", self.plugin, "/usr/lib/python3/dist-packages/lammps_dmp/__init__.py",
                     "/usr/lib/%s/cmake/LammpsDmp/LammpsDmpConfig.cmake" % multiarch(),
                     doc + "/README.md", doc + "/copyright", doc + "/doc/README.md"]:
            self.assertIn(path, files)
            self.assertTrue(os.path.isfile(path), path)
        # every documentation page and every example of the checkout
        for sub in ("doc", "examples"):
            for dirpath, _, names in os.walk(os.path.join(ROOT, sub)):
                for n in names:
                    if n.endswith(".pyc"):
                        continue
                    rel = os.path.relpath(os.path.join(dirpath, n), ROOT)
                    self.assertIn(os.path.join(doc, rel), files)
        self.assertEqual(shutil.which("lmp-dmp", path=clean_env()["PATH"]), "/usr/bin/lmp-dmp")

    def test_installed_wrapper_runs_a_deck(self):
        cwd = workdir("deb_wrapper")
        for np in (1, 2):
            cmd = ["lmp-dmp", "-in", DECK, "-log", "none"]
            if np > 1:
                cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np)] + cmd
            p = sh(cmd, cwd=cwd, env=clean_env())
            self.assertEqual(p.returncode, 0, p.stdout[-3000:] + p.stderr)
            rows = parse_thermo(p.stdout)
            if np == 1:
                self.check_thermo(rows, "lmp-dmp on 1 rank")
            else:
                self.assertEqual(len(rows), len(self.reference))
                for a, b in zip(rows, self.reference):
                    for x, y in zip(a, b):
                        self.assertLessEqual(abs(x - y), 1e-12 * max(abs(x), abs(y), 1.0), "lmp-dmp on 2 ranks")

    def test_plugin_load_of_the_installed_path(self):
        cwd = workdir("deb_plugin_load")
        with open(os.path.join(cwd, "in.load"), "w") as fh:
            fh.write("plugin load %s\ninclude %s\n" % (self.plugin, DECK))
        env = clean_env()
        require_reference("pluginref")
        p = sh([BINARIES["pluginref"], "-in", "in.load", "-log", "none"], cwd=cwd, env=env)
        self.assertEqual(p.returncode, 0, p.stdout[-3000:] + p.stderr)
        self.check_thermo(parse_thermo(p.stdout), "plugin load in upstream's plugin command")

    def test_python_finds_the_installed_module_and_plugin(self):
        cwd = workdir("deb_python")
        code = (
            "import lammps, lammps_dmp\n"
            "print('MODULE', lammps_dmp.__file__)\n"
            "print('LIBRARY', lammps_dmp.library_path())\n"
            "lmp = lammps.lammps(cmdargs=['-log', 'none', '-screen', 'none'])\n"
            "lammps_dmp.load(lmp)\n"
            "lmp.file(%r)\n"
            "n = lmp.extract_setting('nlocal')  # (4 Feb 2025 appends the ghosts)\n"
            "rho = lmp.numpy.extract_atom('rho')[:n]\n"
            "esph = lmp.numpy.extract_atom('esph')[:n]\n"
            "print('SUMS %%.15g %%.15g %%d' %% (rho.sum(), esph.sum(), len(rho)))\n"
            "lmp.close()\n" % DECK)
        p = sh([PYTHON, "-c", code], cwd=cwd, env=clean_env())
        self.assertEqual(p.returncode, 0, p.stdout[-3000:] + p.stderr)
        out = dict(l.split(" ", 1) for l in p.stdout.splitlines() if " " in l)
        self.assertEqual(out["MODULE"], "/usr/lib/python3/dist-packages/lammps_dmp/__init__.py")
        self.assertEqual(out["LIBRARY"], self.plugin)
        rho_sum, e_sum, n = out["SUMS"].split()
        self.assertEqual(int(n), 256)
        last = self.reference[-1]
        self.assertLessEqual(abs(float(rho_sum) - last[3]), 1e-12 * last[3])
        self.assertLessEqual(abs(float(e_sum) - last[4]), 1e-12 * last[4])

    @unittest.skipUnless(shutil.which("cmake"), "cmake not installed (tools/setup.sh installs it)")
    def test_cmake_finds_the_installed_package(self):
        build = workdir("deb_cmake")
        env = clean_env()
        require_reference("pluginref")
        p = sh(["cmake", "-S", PROJECT, "-B", build, "-DPLUGIN_LAMMPS=" + BINARIES["pluginref"]], env=env)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(os.path.join(build, "found.txt")) as fh:
            found = dict(l.split("=", 1) for l in fh.read().splitlines())
        self.assertEqual(found["PLUGIN"], self.plugin)
        self.assertEqual(found["LMP"], "/usr/bin/lmp-dmp")
        self.assertEqual(found["PYTHON_DIR"], "/usr/lib/python3/dist-packages")
        self.assertEqual(found["DOC_DIR"], "/usr/share/doc/lammps-dmp/doc")
        self.assertTrue(os.path.isdir(found["EXAMPLES_DIR"]))
        p = sh(["ctest", "--test-dir", build, "-V"], env=env)
        self.assertEqual(p.returncode, 0, p.stdout[-4000:] + p.stderr)
        for k in ("1", "2", "3"):
            text = "\n".join(l.split(": ", 1)[1] for l in p.stdout.splitlines() if l.startswith(k + ": "))
            self.check_thermo(parse_thermo(text), "ctest test %s" % k)


if __name__ == "__main__":
    unittest.main()
