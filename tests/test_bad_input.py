"""Bad input must end in a clean LAMMPS error that says what was wrong, never in a crash.

Each tests/bad_input/*.deck is one case: a deck fragment led by comment lines

    # what: <what the case is about>                       (optional)
    # expect: <text>            the ERROR line must contain this text (plain substring), or
    # expect-regex: <regex>     the ERROR line must match this Python regex (re.search)
    # preamble: sph|atomic|none (optional, default sph: tests/bad_input/preamble-<name>.lmp
    #                            is put in front of the fragment; none: the fragment alone)
    # np: <ranks>               (optional, default 1: run under mpirun on that many ranks)
    # files: <name>[:<n>] ...   (optional) files the deck writes before the error, which must
    #                            be intact: `*.restart` and `*.data` files are read back by a
    #                            fresh bin/lmp-dmp (read_restart/read_data: atoms counted),
    #                            a dump (`*.dump`, dump custom) must parse with n complete
    #                            snapshots
    # log: incomplete <why>     (optional) the known cases whose log.lammps loses its last
    #                            lines (an error->one on a rank other than 0: MPI_Abort kills
    #                            rank 0 before it flushes the log)
    # lammps-before: YYYYMMDD <why>  (optional) the case is bad input only for LAMMPS versions
    #                            older than that (a later LAMMPS accepts or rewrites the line
    #                            itself, <why>); it is skipped, with the reason, on later ones

The deck runs through bin/lmp-dmp with `-var plugin <target/release/libdmpplugin.so>` (so a
fragment can `plugin load ${plugin}`) and `-var foreign <a plugin built for another LAMMPS
version, compiled at test time from foreign-version-plugin.cpp>` and must: exit non-zero, not by a signal; print an ERROR
line matching the expectation; show no sign of a crash (Segmentation fault, Aborted, signal,
a Rust panic). Whatever the deck wrote before the error stays intact: log.lammps holds every
thermo row the screen shows and, for an error every rank raised, the ERROR line itself; the
files of a `# files:` header read back (see above).

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_bad_input -v
"""
import glob
import os
import re
import subprocess
import unittest
from concurrent.futures import ThreadPoolExecutor

from tests.lmptest import OUT, PLUGIN, lammps_tree, lammps_version, parse_thermo, read_dump, read_thermo, run

CORPUS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad_input")
ERROR_LINE = re.compile(r"^ERROR( on proc \d+)?: ")
CRASH_SIGNS = ["Segmentation fault", "Aborted", "signal", "core dumped", "panicked",
               "lammps-dmp internal error"]
HEADER = re.compile(r"^#\s*(what|expect|expect-regex|preamble|np|files|log|lammps-before):\s?(.*)$")


def parse(path):
    """The header fields of a case and its fragment."""
    fields = {}
    with open(path) as fh:
        text = fh.read()
    for line in text.splitlines():
        m = HEADER.match(line)
        if not m:
            break
        key, value = m.group(1), m.group(2).rstrip()
        if key in fields:
            raise ValueError("%s: '%s' given twice" % (path, key))
        fields[key] = value
    if ("expect" in fields) == ("expect-regex" in fields):
        raise ValueError("%s: give exactly one of '# expect:' and '# expect-regex:'" % path)
    fields.setdefault("preamble", "sph")
    fields["np"] = int(fields.get("np", "1"))
    fields["body"] = text
    return fields


def preamble(name):
    if name == "none":
        return ""
    with open(os.path.join(CORPUS, "preamble-%s.lmp" % name)) as fh:
        return fh.read()


def cases():
    return sorted(glob.glob(os.path.join(CORPUS, "*.deck")))


def foreign_plugin():
    """Compile foreign-version-plugin.cpp (a plugin for another LAMMPS version) once."""
    os.makedirs(OUT, exist_ok=True)
    so = os.path.join(OUT, "foreign-version-plugin.so")
    src = os.path.join(CORPUS, "foreign-version-plugin.cpp")
    subprocess.run(["c++", "-shared", "-fPIC", "-O0", "-I", os.path.join(lammps_tree(), "src"), "-o", so, src],
                   check=True, capture_output=True)
    return so


def run_case(path, foreign):
    f = parse(path)
    return f, run(preamble(f["preamble"]) + f["body"], np=f["np"],
                  args=["-var", "plugin", PLUGIN, "-var", "foreign", foreign], timeout=120)


_RESULTS = {}


def results():
    """Every case, run two at a time (the runs are short: their start-up overlaps)."""
    if not _RESULTS:
        foreign = foreign_plugin()
        with ThreadPoolExecutor(max_workers=2) as pool:
            paths = cases()
            _RESULTS.update(zip(paths, pool.map(lambda p: run_case(p, foreign), paths)))
    return _RESULTS


class BadInput(unittest.TestCase):
    def test_corpus_is_well_formed(self):
        paths = cases()
        self.assertGreater(len(paths), 50)
        for path in paths:
            with self.subTest(case=os.path.basename(path)):
                f = parse(path)
                self.assertIn(f["preamble"], ("sph", "atomic", "none"))
                if "expect-regex" in f:
                    re.compile(f["expect-regex"])

    def check(self, path):
        before = parse(path).get("lammps-before")
        if before and lammps_version() >= int(before.split()[0]):
            self.skipTest("LAMMPS %d is not older than %s: %s" % (lammps_version(), before.split()[0],
                                                                 before.split(None, 1)[1]))
        f, r = results()[path]
        out = r.output
        self.assertGreaterEqual(r.rc, 0, "killed by signal %d:\n%s" % (-r.rc, out[-3000:]))
        self.assertNotEqual(r.rc, 0, "the deck ran without error:\n" + out[-3000:])
        self.assertLess(r.rc, 128, "exit status %d looks like a signal:\n%s" % (r.rc, out[-3000:]))
        for sign in CRASH_SIGNS:
            self.assertNotIn(sign, out, "crash sign %r in the output:\n%s" % (sign, out[-3000:]))
        errors = [l for l in out.splitlines() if ERROR_LINE.match(l)]
        if "expect" in f:
            ok = any(f["expect"] in e for e in errors)
            want = "containing %r" % f["expect"]
        else:
            ok = any(re.search(f["expect-regex"], e) for e in errors)
            want = "matching /%s/" % f["expect-regex"]
        self.assertTrue(ok, "no ERROR line %s; ERROR lines:\n%s\n--- output tail:\n%s"
                        % (want, "\n".join(errors) or "(none)", out[-2000:]))
        self.check_files(f, r, errors)

    def check_files(self, f, r, errors):
        """The log and the files of the `# files:` header are intact after the error."""
        log = r.path("log.lammps")
        self.assertTrue(os.path.exists(log), "no log.lammps")
        if f.get("log", "").startswith("incomplete"):
            # a known gap, pinned: when it is fixed this fails, and the header should go
            self.assertNotEqual(read_thermo(log), parse_thermo(r.stdout),
                                "log.lammps is complete now: remove the '# log: incomplete' header")
        else:
            self.assertEqual(read_thermo(log), parse_thermo(r.stdout), "log.lammps lost thermo rows the screen shows")
            with open(log) as fh:
                text = fh.read()
            for e in errors:
                if e.startswith("ERROR: "):
                    self.assertIn(e, text, "log.lammps lacks the ERROR line")
        for item in f.get("files", "").split():
            name, _, count = item.partition(":")
            path = r.path(name)
            self.assertTrue(os.path.exists(path) and os.path.getsize(path) > 0, "%s was not written" % name)
            if name.endswith(".dump"):
                snaps = read_dump(path)
                if count:
                    self.assertEqual(len(snaps), int(count), "%s: snapshots" % name)
                for snap in snaps:
                    self.assertEqual(len(set(len(col) for col in snap.values())), 1, "%s: ragged snapshot" % name)
            elif name.endswith(".restart") or name.endswith(".data"):
                # the preambles are 2D boxes of atom_style sph (or atomic)
                reader = "read_restart %s" % name if name.endswith(".restart") else (
                    "dimension 2\natom_style %s\nread_data %s" % ("atomic" if f["preamble"] == "atomic" else "sph", name))
                back = run('%s\nprint "natoms $(count(all))"\n' % reader, files={name: "@" + path}, timeout=60)
                self.assertEqual(back.rc, 0, "%s does not read back:\n%s" % (name, back.output[-2000:]))
                m = re.search(r"^natoms (\d+)", back.stdout, re.M)
                self.assertTrue(m and int(m.group(1)) > 0, "%s: no atoms read back:\n%s" % (name, back.stdout[-2000:]))


def _make(path):
    def test(self):
        self.check(path)
    test.__doc__ = None
    return test


for _path in cases():
    _name = "test_" + re.sub(r"\W", "_", os.path.basename(_path)[: -len(".deck")])
    setattr(BadInput, _name, _make(_path))

if __name__ == "__main__":
    unittest.main()
