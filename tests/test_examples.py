"""The examples gallery: every examples/<name>/run works in its --check form (a few steps, or
the whole run where it takes seconds) and draws a PNG of its result, and the README's gallery
has a picture of every example (doc/gallery/<name>.png, small enough to commit).

The full forms are what the README's gallery and doc/validation.md show; examples/nasg_cavity, examples/heated_channel and
examples/membrane are also checked against their physics at a coarse resolution by
tests/test_nasg.py, tests/test_channel.py and tests/test_membrane.py.
"""
import glob
import os
import subprocess
import unittest

from tests import lmptest

EXAMPLES = sorted(os.path.basename(os.path.dirname(p)) for p in glob.glob(os.path.join(lmptest.ROOT, "examples", "*", "run")))
GALLERY = os.path.join(lmptest.ROOT, "doc", "gallery")


class Gallery(unittest.TestCase):
    def test_every_example_runs_and_draws_a_png(self):
        self.assertGreaterEqual(len(EXAMPLES), 6)
        for name in EXAMPLES:
            with self.subTest(example=name):
                out = lmptest.workdir("example_" + name)
                run = os.path.join(lmptest.ROOT, "examples", name, "run")
                # membrane and showcase take --out; the others take the output dir last
                args = ["--check", "--out", out] if name in ("membrane", "showcase") else ["--check", out]
                p = subprocess.run([run] + args, capture_output=True, text=True, timeout=600,
                                   stdin=subprocess.DEVNULL)
                self.assertEqual(p.returncode, 0, p.stdout[-2000:] + p.stderr[-2000:])
                pngs = glob.glob(os.path.join(out, "*.png"))
                self.assertTrue(pngs, f"examples/{name}/run --check wrote no PNG into {out}")
                for png in pngs:
                    with open(png, "rb") as fh:
                        self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n", png)

    def test_gallery_has_every_example(self):
        for name in EXAMPLES:
            with self.subTest(example=name):
                png = os.path.join(GALLERY, name + ".png")
                self.assertTrue(os.path.exists(png), f"no {png}: run tools/gallery.py")
                self.assertLess(os.path.getsize(png), 200_000)
