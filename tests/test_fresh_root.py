"""The .deb on a fresh Debian machine (issue 17 item 9d): install it with apt into a minimal
debootstrap'd root of this machine's suite that has nothing else of LAMMPS (in particular not
liblammps-dev, whose unversioned liblammps.so Debian 12's python3-lammps opens), then use it
as a new user would: Python (lammps.lammps() after `import lammps_dmp`, an error with
-screen none on stderr), bin/lmp-dmp serially and on 2 ranks.

Opt-in, because it is expensive for CI: debootstrap (about a minute, 200 MB, cached under
target/fresh-root/) plus an apt-get install of lammps, Open MPI and python3-lammps from the
network in a copy of that root (one to two minutes) per run. Enable with DMP_FRESH_ROOT=1; needs
root, debootstrap and bubblewrap. The root is entered with bubblewrap only (its mounts vanish
with it; nothing of the host is mounted into the folder).

Run from the repository root:  DMP_FRESH_ROOT=1 /usr/bin/python3 -m unittest tests.test_fresh_root -v
"""
import os
import shutil
import subprocess
import unittest

from tests.lmptest import ROOT, TARGET, square_lattice

CACHE = os.path.join(TARGET, "fresh-root")
MIRROR = os.environ.get("DMP_DEBIAN_MIRROR", "http://deb.debian.org/debian")

INSIDE = r"""
set -e
cd /root
export DEBIAN_FRONTEND=noninteractive
apt-get update -q >/dev/null
apt-get install -y -q ./lammps-dmp.deb >/dev/null
echo "DEV $(dpkg-query -W -f='${Status}' liblammps-dev 2>/dev/null || echo absent)"
python3 -c "import lammps; lammps.lammps(cmdargs=['-log','none','-screen','none'])" 2>&1 | tail -n1 | sed 's/^/BARE /'
python3 - <<'PY'
import lammps, lammps_dmp
lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none"])
print("LOADED", lammps_dmp.load(lmp) > 0)
lmp.commands_string(open("/root/deck.lmp").read())
print("RAN", lmp.get_natoms(), int(lmp.get_thermo("step")))
PY
python3 -c "import lammps, lammps_dmp
lmp = lammps.lammps(cmdargs=['-log','none','-screen','none'])
lammps_dmp.load(lmp)
lmp.command('no_such_command')" 2>/tmp/err || true
sed 's/^/STDERR /' /tmp/err
lmp-dmp -in /root/deck.lmp -log none | grep -c '^Loop time' | sed 's/^/SERIAL /'
mpirun --allow-run-as-root --oversubscribe -np 2 lmp-dmp -in /root/deck.lmp -log none | grep -c '^Loop time' | sed 's/^/NP2 /'
"""

DECK = square_lattice(8) + """\
pair_style sph/taitwater
pair_coeff * * 1.0 10.0 0.1 1.5
fix 1 all sph
run 10
"""


def bwrap(root, *cmd, timeout=900):
    return subprocess.run(["bwrap", "--bind", root, "/", "--proc", "/proc", "--dev", "/dev", "--ro-bind", "/sys", "/sys",
                           "--perms", "1777", "--tmpfs", "/tmp", "--ro-bind", "/etc/resolv.conf", "/etc/resolv.conf",
                           "--unshare-pid", "--die-with-parent",
                           "--setenv", "PATH", "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"] + list(cmd),
                          capture_output=True, text=True, timeout=timeout)


def suite():
    with open("/etc/os-release") as fh:
        for line in fh:
            if line.startswith("VERSION_CODENAME="):
                return line.split("=", 1)[1].strip()
    raise RuntimeError("no VERSION_CODENAME in /etc/os-release")


@unittest.skipUnless(os.environ.get("DMP_FRESH_ROOT") == "1", "opt-in: DMP_FRESH_ROOT=1 (needs root, network, ~3 min)")
class FreshRoot(unittest.TestCase):
    def test_deb_alone_on_a_fresh_machine(self):
        for tool in ("debootstrap", "bwrap", "dpkg-deb"):
            self.assertTrue(shutil.which(tool), "%s not found" % tool)
        self.assertEqual(os.getuid(), 0, "debootstrap needs root")
        name = suite()
        base = os.path.join(CACHE, name + "-base")
        if not os.path.exists(os.path.join(base, ".complete")):
            shutil.rmtree(base, ignore_errors=True)
            os.makedirs(CACHE, exist_ok=True)
            p = subprocess.run(["debootstrap", "--variant=minbase", name, base, MIRROR], capture_output=True, text=True,
                               timeout=1800)
            self.assertEqual(p.returncode, 0, p.stdout[-2000:] + p.stderr[-2000:])
            open(os.path.join(base, ".complete"), "w").close()
        p = subprocess.run(["tools/build-deb.sh"], cwd=ROOT, capture_output=True, text=True, timeout=1800,
                           env=dict(os.environ, DMP_DEB_NO_BUILD="1"))
        self.assertEqual(p.returncode, 0, p.stdout[-2000:] + p.stderr[-2000:])
        deb = p.stdout.strip().splitlines()[-1]
        work = os.path.join(CACHE, name + "-run")
        shutil.rmtree(work, ignore_errors=True)
        subprocess.run(["cp", "-a", base, work], check=True)
        try:
            shutil.copy(deb, os.path.join(work, "root", "lammps-dmp.deb"))
            with open(os.path.join(work, "root", "deck.lmp"), "w") as fh:
                fh.write(DECK)
            with open(os.path.join(work, "root", "inside.sh"), "w") as fh:
                fh.write(INSIDE)
            r = bwrap(work, "/bin/bash", "/root/inside.sh")
            out = r.stdout + r.stderr
            self.assertEqual(r.returncode, 0, out[-3000:])
            lines = dict(l.split(" ", 1) for l in r.stdout.splitlines() if " " in l)
            # the platform fact the fallback mends: liblammps-dev is not installed, and Debian's
            # python3-lammps alone cannot open its library
            self.assertNotIn("install ok installed", lines.get("DEV", ""), out[-3000:])
            self.assertIn("liblammps.so: cannot open shared object file", lines.get("BARE", ""), out[-3000:])
            self.assertEqual(lines.get("LOADED"), "True", out[-3000:])
            self.assertEqual(lines.get("RAN"), "64 10", out[-3000:])
            self.assertIn("ERROR: Unknown command: no_such_command", lines.get("STDERR", ""), out[-3000:])
            self.assertEqual(lines.get("SERIAL"), "1", out[-3000:])
            self.assertEqual(lines.get("NP2"), "1", out[-3000:])
        finally:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
