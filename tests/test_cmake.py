"""cmake/LammpsDmpConfig.cmake from a source checkout: a tiny CMake project
(tests/packaging/cmake_project) finds the plugin and the wrapper with find_package(LammpsDmp),
and CTest runs a deck through what it found: the wrapper (the helper lammps_dmp_add_test and
the imported target LammpsDmp::lmp-dmp) and `plugin load` of the plugin path in upstream's
plugin command (tests/reference/lmp-pluginref). The numbers must be those of bin/lmp-dmp.
The installed package's copy is tested by tests/test_deb.py with the same project.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_cmake -v
"""
import os
import shutil
import subprocess
import unittest

from tests.lmptest import BINARIES, PLUGIN, ROOT, parse_thermo, require_reference, run, workdir

PROJECT = os.path.join(ROOT, "tests", "packaging", "cmake_project")
DECK = os.path.join(ROOT, "tests", "packaging", "in.sph")


def configure(build, *defs, expect_ok=True):
    cmd = ["cmake", "-S", PROJECT, "-B", build] + ["-D" + d for d in defs]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if expect_ok and p.returncode != 0:
        raise AssertionError("cmake failed:\n" + p.stdout + p.stderr)
    return p


def found(build):
    with open(os.path.join(build, "found.txt")) as fh:
        return dict(line.split("=", 1) for line in fh.read().splitlines() if "=" in line)


def ctest_thermo(testcase, build):
    """Run CTest in `build`; {test name: thermo rows} of each test's output."""
    p = subprocess.run(["ctest", "--test-dir", build, "-V"], capture_output=True, text=True, timeout=300)
    testcase.assertEqual(p.returncode, 0, "ctest failed:\n" + p.stdout[-4000:] + p.stderr)
    names = {}
    for line in p.stdout.splitlines():
        # "1: Test command: ..." lines name the test by number; "Test #1: name ..." the summary
        if " Test #" in line and "Passed" in line:
            k, name = line.split("Test #", 1)[1].split(":", 1)
            names[k.strip()] = name.split()[0]
    out = {}
    for k, name in names.items():
        text = "\n".join(l.split(": ", 1)[1] for l in p.stdout.splitlines()
                         if l.startswith(k + ": ") and ": " in l)
        out[name] = parse_thermo(text)
    return out


def reference_thermo():
    with open(DECK) as fh:
        deck = fh.read()
    r = run(deck)
    assert r.rc == 0, r.output[-3000:]
    return r.thermo()


@unittest.skipUnless(shutil.which("cmake") and shutil.which("ctest"), "cmake not installed (tools/setup.sh installs it)")
class CMakeFromCheckout(unittest.TestCase):
    def test_find_package_from_the_checkout_and_run_a_deck(self):
        build = workdir("cmake_checkout")
        require_reference("pluginref")
        configure(build, "LammpsDmp_DIR=" + os.path.join(ROOT, "cmake"), "PLUGIN_LAMMPS=" + BINARIES["pluginref"])
        f = found(build)
        with open(os.path.join(ROOT, "Cargo.toml")) as fh:
            version = [l.split('"')[1] for l in fh if l.startswith("version")][0]
        self.assertEqual(f["VERSION"], version)
        self.assertEqual(f["PLUGIN"], os.path.realpath(PLUGIN))
        self.assertEqual(f["TARGET_PLUGIN"], f["PLUGIN"])
        self.assertEqual(f["LMP"], os.path.join(ROOT, "bin", "lmp-dmp"))
        self.assertEqual(f["TARGET_LMP"], f["LMP"])
        self.assertEqual(f["PYTHON_DIR"], os.path.join(ROOT, "python"))
        self.assertTrue(os.path.isfile(os.path.join(f["PYTHON_DIR"], "lammps_dmp", "__init__.py")))
        self.assertEqual(f["DOC_DIR"], os.path.join(ROOT, "doc"))
        runs = ctest_thermo(self, build)
        self.assertEqual(sorted(runs), ["deck_plugin_load", "deck_target", "deck_wrapper"])
        ref = reference_thermo()
        self.assertEqual(len(ref), 6)
        for name, rows in runs.items():
            self.assertEqual(rows, ref, name)

    def test_version_requests(self):
        # the project asks for 0.1 (compatible); a newer major version is not
        with open(os.path.join(PROJECT, "CMakeLists.txt")) as fh:
            text = fh.read().replace("find_package(LammpsDmp 0.1 REQUIRED)", "find_package(LammpsDmp 99.0 REQUIRED)")
        alt = workdir("cmake_version_project")
        shutil.copytree(PROJECT, alt, dirs_exist_ok=True)
        with open(os.path.join(alt, "CMakeLists.txt"), "w") as fh:
            fh.write(text.replace('"${CMAKE_CURRENT_SOURCE_DIR}/../in.sph"', '"%s"' % DECK))
        p = subprocess.run(["cmake", "-S", alt, "-B", os.path.join(alt, "build"),
                            "-DLammpsDmp_DIR=" + os.path.join(ROOT, "cmake")], capture_output=True, text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("99.0", p.stderr)

    def test_missing_plugin_is_not_found(self):
        # a checkout without a build: find_package says what to do
        fake = workdir("cmake_unbuilt")
        for d in ("cmake", "bin"):
            shutil.copytree(os.path.join(ROOT, d), os.path.join(fake, d))
        shutil.copy(os.path.join(ROOT, "Cargo.toml"), fake)
        p = configure(os.path.join(fake, "build"), "LammpsDmp_DIR=" + os.path.join(fake, "cmake"), expect_ok=False)
        self.assertNotEqual(p.returncode, 0)
        err = " ".join(p.stderr.split())  # CMake wraps the message
        self.assertIn(os.path.join(fake, "target", "release", "libdmpplugin.so") + " does not exist", err)
        self.assertIn("cargo build --release", err)


if __name__ == "__main__":
    unittest.main()
