"""Bad input must end in a clean LAMMPS error that says what was wrong, never in a crash.

Each tests/bad_input/*.deck is one case: a deck fragment led by comment lines

    # what: <what the case is about>                       (optional)
    # expect: <text>            the ERROR line must contain this text (plain substring), or
    # expect-regex: <regex>     the ERROR line must match this Python regex (re.search)
    # preamble: sph|atomic|none (optional, default sph: tests/bad_input/preamble-<name>.lmp
    #                            is put in front of the fragment; none: the fragment alone)
    # np: <ranks>               (optional, default 1: run under mpirun on that many ranks)

The deck runs through bin/lmp-dmp with `-var plugin <target/release/libdmpplugin.so>` (so a
fragment can `plugin load ${plugin}`) and must: exit non-zero, not by a signal; print an ERROR
line matching the expectation; show no sign of a crash (Segmentation fault, Aborted, signal,
a Rust panic).

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_bad_input -v
"""
import glob
import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lmptest import PLUGIN, run  # noqa: E402

CORPUS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad_input")
ERROR_LINE = re.compile(r"^ERROR( on proc \d+)?: ")
CRASH_SIGNS = ["Segmentation fault", "Aborted", "signal", "core dumped", "panicked",
               "lammps-dmp internal error"]
HEADER = re.compile(r"^#\s*(what|expect|expect-regex|preamble|np):\s?(.*)$")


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
        f = parse(path)
        r = run(preamble(f["preamble"]) + f["body"], np=f["np"], args=["-var", "plugin", PLUGIN], timeout=120)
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
