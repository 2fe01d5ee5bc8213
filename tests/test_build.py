"""The build's own checks: tools/lammps-src.sh (run by build.rs) stops with a message saying
what to install when LAMMPS or its -dev package is missing, or when the installed version has
no Debian source package. dpkg-query is replaced by a stub on PATH to fake those machines."""
import os
import stat
import subprocess
import tempfile
import unittest

from tests import lmptest

SCRIPT = os.path.join(lmptest.ROOT, "tools", "lammps-src.sh")

STUB = """#!/bin/sh
# fake dpkg-query: -W -f=FORMAT PACKAGE
fmt="$2"; pkg="$3"
case "$pkg" in
  lammps) status="{lammps}" ;;
  liblammps-dev) status="{dev}" ;;
  *) exit 1 ;;
esac
[ -n "$status" ] || exit 1
case "$fmt" in
  *source:Version*) echo "{version}" ;;
  *Status*Version*) echo "install ok installed {version}" ;;
  *Status*) echo "install ok installed" ;;
esac
"""


class MissingPieces(unittest.TestCase):
    def run_with(self, lammps, dev, version="20220106.git7586adbb6a+ds1-2"):
        with tempfile.TemporaryDirectory() as d:
            stub = os.path.join(d, "dpkg-query")
            with open(stub, "w") as fh:
                fh.write(STUB.format(lammps=lammps, dev=dev, version=version))
            os.chmod(stub, stat.S_IRWXU)
            env = dict(os.environ, PATH=d + ":" + os.environ["PATH"])
            p = subprocess.run([SCRIPT, os.path.join(d, "cache")], capture_output=True, text=True, env=env, timeout=300)
        return p

    def test_without_lammps_it_says_what_to_install(self):
        p = self.run_with(lammps="", dev="")
        self.assertEqual(p.returncode, 2)
        self.assertIn("'lammps' is not installed: apt-get install lammps liblammps-dev", p.stderr)

    def test_without_the_dev_package_it_says_what_to_install(self):
        p = self.run_with(lammps="x", dev="")
        self.assertEqual(p.returncode, 2)
        self.assertIn("'liblammps-dev' is not installed: apt-get install liblammps-dev", p.stderr)

    def test_a_version_without_source_package_is_named(self):
        p = self.run_with(lammps="x", dev="x", version="0.0.1-1")
        self.assertEqual(p.returncode, 2, p.stderr[-1000:])
        self.assertIn("no Debian source package for lammps=0.0.1-1", p.stderr)


if __name__ == "__main__":
    unittest.main()
