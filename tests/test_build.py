"""The build's own checks: tools/lammps-src.sh (run by build.rs) stops with a message saying
what to install when LAMMPS or its -dev package is missing, or when the installed version has
no Debian source package; and that it extracts src/ and the SPH examples from either shape of
Debian's orig tarball. dpkg-query is replaced by a stub on PATH to fake those machines."""
import io
import os
import stat
import subprocess
import tarfile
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
    def run_with(self, lammps, dev, version="20220106.git7586adbb6a+ds1-2", orig=None):
        """orig: (tarball name, {member: text}) put into the cache's dl/ as if apt had fetched
        it; returns the finished process and, then, the extracted tree's files"""
        with tempfile.TemporaryDirectory() as d:
            stub = os.path.join(d, "dpkg-query")
            with open(stub, "w") as fh:
                fh.write(STUB.format(lammps=lammps, dev=dev, version=version))
            os.chmod(stub, stat.S_IRWXU)
            cache = os.path.join(d, "cache")
            if orig:
                name, members = orig
                os.makedirs(os.path.join(cache, "dl"))
                with tarfile.open(os.path.join(cache, "dl", name), "w:" + name.rsplit(".", 1)[1]) as t:
                    for m, text in members.items():
                        info = tarfile.TarInfo(m)
                        info.size = len(text.encode())
                        t.addfile(info, io.BytesIO(text.encode()))
            env = dict(os.environ, PATH=d + ":" + os.environ["PATH"])
            p = subprocess.run([SCRIPT, cache], capture_output=True, text=True, env=env, timeout=300)
            p.files = []
            if p.returncode == 0:
                tree = p.stdout.strip()
                p.tree = os.path.relpath(tree, cache)
                p.files = sorted(os.path.relpath(os.path.join(r, f), tree)
                                 for r, _, fs in os.walk(tree) for f in fs)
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


class OrigTarball(unittest.TestCase):
    """Debian's orig tarballs up to 2025 (xz) hold lammps-<version>/src/...; 20260704's
    (Debian testing, gzip) holds src/... at its root: both give the same tree"""
    run_with = MissingPieces.run_with
    MEMBERS = {"src/pair.h": "pair", "src/SPH/pair_sph_taitwater.cpp": "tait", "doc/x.rst": "doc",
               "examples/PACKAGES/sph/dambreak/in.x": "deck", "examples/melt/in.melt": "melt"}
    WANT = [".complete", "examples/PACKAGES/sph/dambreak/in.x", "src/SPH/pair_sph_taitwater.cpp", "src/pair.h"]

    def test_a_tarball_without_a_top_level_folder(self):
        p = self.run_with("x", "x", "20260704+dfsg-2", ("lammps_20260704+dfsg.orig.tar.gz", self.MEMBERS))
        self.assertEqual(p.returncode, 0, p.stderr[-1000:])
        self.assertEqual((p.tree, p.files), ("lammps-20260704+dfsg-2", self.WANT))

    def test_a_tarball_with_a_top_level_folder(self):
        members = {"lammps-20250204/" + m: t for m, t in self.MEMBERS.items()}
        p = self.run_with("x", "x", "20250204+dfsg.1-2", ("lammps_20250204+dfsg.1.orig.tar.xz", members))
        self.assertEqual(p.returncode, 0, p.stderr[-1000:])
        self.assertEqual((p.tree, p.files), ("lammps-20250204+dfsg.1-2", self.WANT))

    def test_a_tarball_without_src_is_named(self):
        p = self.run_with("x", "x", "20260704+dfsg-2", ("lammps_20260704+dfsg.orig.tar.gz", {"doc/x.rst": "doc"}))
        self.assertEqual(p.returncode, 2)
        self.assertIn("has no src/pair.h (at its root or under one folder)", p.stderr)


if __name__ == "__main__":
    unittest.main()
