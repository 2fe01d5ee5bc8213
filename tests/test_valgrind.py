"""Memory safety of the shim and the Rust core under Valgrind (memcheck).

Every case of tests/test_invariance.py (each SPH pair style, the hybrid combinations, bond kv
in an SPH liquid, fix sph, sph/stationary, sph/fullstationary, the computes, the viscosity
command) runs the restart test's deck on 1 rank under memcheck: 5 steps, write_restart,
write_data, 5 more steps, write_data (the atom style's pack/unpack of ghosts, restart and
data records, bond kv's restart and data records); for two cases the continuation from the
restart file (read_restart, styles re-specified) runs under memcheck as well. The stock
/usr/bin/lmp runs with the plugin preloaded, as bin/lmp-dmp does.

Required: no memcheck error of any kind (invalid read or write, use of uninitialised values,
invalid free, ...) and no leaked block (definitely, indirectly or possibly lost) with a frame
in libdmpplugin.so. Open MPI's own leaks at MPI_Init/MPI_Finalize are suppressed by
tests/valgrind/lammps-mpi.supp (each suppression is anchored on an Open MPI or loader
function; see the file); any other leak is reported on stderr as not attributable to the
package, with its stack.

The cases run in two LAMMPS processes (`clear` between cases), in parallel: about 20 s.
Needs valgrind (tools/setup.sh installs it).
Run from the repository root:  /usr/bin/python3 -m unittest tests.test_valgrind -v
"""
import os
import shutil
import subprocess
import sys
import unittest
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor

from tests import lmptest
from tests import test_invariance as inv
from tests import test_restart as rst

SUPP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "valgrind", "lammps-mpi.supp")
CONTINUED = ("taitwater", "bond-kv-in-sph-liquid")
OURS = "libdmpplugin.so"


def memcheck(deck, cwd, name):
    """Run `deck` under memcheck in `cwd`; returns (exit status, output, [errors as dicts])."""
    with open(os.path.join(cwd, name + ".in"), "w") as fh:
        fh.write(deck)
    xml = os.path.join(cwd, name + ".memcheck.xml")
    cmd = ["valgrind", "--tool=memcheck", "--leak-check=full", "--num-callers=50", "--suppressions=" + SUPP,
           "--child-silent-after-fork=yes", "--xml=yes", "--xml-file=" + xml,
           "/usr/bin/lmp", "-in", name + ".in", "-log", name + ".log"]
    env = dict(os.environ, LD_PRELOAD=lmptest.PLUGIN)
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    errors = []
    for e in ET.parse(xml).getroot().iter("error"):
        frames = [((f.findtext("obj") or "?"), (f.findtext("fn") or "?")) for f in e.find("stack").iter("frame")]
        errors.append({"kind": e.findtext("kind"), "what": e.findtext("what") or e.findtext("xwhat/text") or "",
                       "frames": frames, "ours": any(OURS in obj for obj, _ in frames)})
    return p.returncode, p.stdout + p.stderr, errors


def show(err):
    return "%s: %s\n    %s" % (err["kind"], err["what"], "\n    ".join("%s (%s)" % (fn, os.path.basename(obj))
                                                                  for obj, fn in err["frames"][:20]))


REPORT = []


def short(deck):
    """The restart test's deck with runs of 5 steps (memcheck is some 50 times slower)."""
    return deck.replace("run %d\n" % rst.HALF, "run 5\n")


def chunk_deck(cases):
    """The cases' decks one after the other in one LAMMPS process, `clear` between them (the
    preloaded plugin registers its styles again after `clear`): memcheck's start-up, several
    seconds, is paid once per chunk."""
    parts = []
    for case in cases:
        parts.append(short(rst.full_deck(case)))
        if case in CONTINUED:
            parts.append(short(rst.continued(case, "restart")))
    return "clear\n".join(parts)


CHUNKS = [list(inv.CASES)[0::2], list(inv.CASES)[1::2]]


@unittest.skipUnless(shutil.which("valgrind"), "valgrind is not installed (tools/setup.sh installs it)")
class Memcheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        def run_chunk(k):
            return memcheck(chunk_deck(CHUNKS[k]), lmptest.workdir("valgrind-%d" % k), "chunk%d" % k)
        with ThreadPoolExecutor(max_workers=2) as pool:
            cls.results = list(pool.map(run_chunk, range(len(CHUNKS))))

    def check_chunk(self, k):
        rc, out, errors = self.results[k]
        what = ", ".join(CHUNKS[k])
        self.assertEqual(rc, 0, "%s under valgrind exited %d:\n%s" % (what, rc, out[-3000:]))
        # two runs per case, one per continuation
        runs = 2 * len(CHUNKS[k]) + sum(1 for c in CHUNKS[k] if c in CONTINUED)
        self.assertEqual(out.count("Loop time of"), runs, "not every run of the chunk ran:\n" + out[-3000:])
        bad = [e for e in errors if not e["kind"].startswith("Leak_") or e["ours"]]
        self.assertEqual(bad, [], "%s: memcheck errors:\n%s" % (what, "\n".join(show(e) for e in bad)))
        for e in errors:
            REPORT.append("not attributable to the package: %s" % show(e))
        REPORT.append("%s: %d memcheck errors, %d leaks outside the package" % (what, len(bad), len(errors) - len(bad)))

    def test_chunk_0(self):
        self.check_chunk(0)

    def test_chunk_1(self):
        self.check_chunk(1)


def tearDownModule():
    if REPORT:
        sys.stderr.write("\nvalgrind memcheck:\n  " + "\n  ".join(REPORT) + "\n")


if __name__ == "__main__":
    unittest.main()
