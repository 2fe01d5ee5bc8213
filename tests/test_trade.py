"""Smoke test of the speed/accuracy trade script (benchmarks/trade.py): not a timing test, and
not the study itself (doc/performance.md, *Speed and accuracy*). It runs each case on a tiny grid, 1 rank,
and checks that the reports hold what the script promises: cost as particle-steps (the LAMMPS
log's steps times atoms), CPU and wall time, and errors that are the example's own (the heated
channel's comparison is channel.py's) and sensible: below the coarse-resolution bounds of the
examples' tests, with the hydrostatic slope of a liquid under gravity. Then the plot, one panel
per case. About 20 s.
"""
import json
import os
import subprocess
import unittest

from tests import lmptest

SCRIPT = os.path.join(lmptest.ROOT, "benchmarks", "trade.py")


class TradeScript(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = lmptest.workdir("trade-smoke")

    def trade(self, *args):
        p = subprocess.run([lmptest.PYTHON, SCRIPT, "--out", self.out, *args], capture_output=True, text=True,
                           timeout=300, stdin=subprocess.DEVNULL)
        self.assertEqual(p.returncode, 0, p.stdout[-3000:] + p.stderr[-3000:])
        case = args[args.index("--case") + 1]
        with open(os.path.join(self.out, f"trade_{case}.json")) as fh:
            rows = json.load(fh)
        with open(os.path.join(self.out, f"trade_{case}.md")) as fh:
            md = fh.read()
        table = [l for l in md.splitlines() if l.startswith("| ") and not l.startswith(("| kernel", "| ---"))]
        self.assertEqual(len(table), len(rows), md)
        for r in rows:
            self.assertTrue(r["ok"], r)
            self.assertGreater(r["cpu"], 0.0)
            self.assertGreater(r["wall"], 0.0)
            self.assertGreater(r["steps"], 10)
            self.assertEqual(r["np"], 1)
        return rows

    def test_cases_and_plot(self):
        # the cavity for a third of its collapse time: only R = 0.95 R0 is reached
        (cav,) = self.trade("--case", "cavity", "--nr", "6", "--cfl", "0.05", "--kernel", "lucy", "--tend", "0.3")
        self.assertEqual(cav["particle_steps"], cav["steps"] * cav["atoms"])  # run 0, then the collapse
        self.assertIsNone(cav["t_c_ratio"])  # never reached 0.4 R0
        self.assertLess(cav["max_dev"], 0.1)
        chan = self.trade("--case", "channel", "--ny", "20", "--fdiff", "0.03", "--kernel", "lucy", "wendland")
        for r in chan:
            self.assertEqual(r["particle_steps"], r["steps"] * r["atoms"])
            self.assertEqual((r["ny"], r["m"]), (20, 2.0))
            self.assertLess(r["error_U"], 0.07)  # tests/test_channel.py's bound at 20 spacings
            self.assertEqual(r["error"], r["error_U"])
        hyd = self.trade("--case", "hydrostatic", "--n", "20", "--rhosum", "0", "5", "--kernel", "lucy",
                         "--tend", "0.5")
        self.assertEqual([r["label"] for r in hyd], ["continuity", "every 5"])
        for r in hyd:
            self.assertEqual(r["particle_steps"], r["steps"] * r["atoms"])
            # the pressure rises downward at rho g: without gravity the slope would be 0
            self.assertLess(abs(r["slope_ratio"] - 1.0), 0.1, r)
            self.assertLess(r["error_p"], 0.3, r)
        p = subprocess.run([lmptest.PYTHON, SCRIPT, "--out", self.out, "--plot"], capture_output=True, text=True,
                           timeout=120, stdin=subprocess.DEVNULL)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        png = os.path.join(self.out, "trade.png")
        self.assertGreater(os.path.getsize(png), 10000)
        self.assertLess(os.path.getsize(png), 200 * 1024)


if __name__ == "__main__":
    unittest.main()
