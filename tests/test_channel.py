"""The heated-channel validation (examples/heated_channel, the paper's Sec. 7.2) in its coarse
form: 20 particle spacings across, m = mu(Tc)/mu(Th) = 1, 2, 5, on 2 ranks.

Tolerances: the errors are first order in the spacing (doc/validation.md: 0.033/0.038/0.045 at 20
spacings, about half at 40), so the bounds below sit ~1.5x above what 20 spacings give and
fail for a flow without the temperature dependence (m = 5 against the m = 1 profile: 0.23) or
a slip wall (the zero-velocity walls placed half a spacing off: 0.14).
"""
import json
import os
import subprocess
import unittest

from tests import lmptest

SCRIPT = os.path.join(lmptest.ROOT, "examples", "heated_channel", "channel.py")
MAX_ERROR_U = 0.07  # max |U_sph - U|/U_max over the rows
MAX_ERROR_T = 0.015  # max |T_sph - T|/(Th - Tc)
MAX_ERROR_MU = 0.03  # max |mu_sph/mu - 1|


class HeatedChannel(unittest.TestCase):
    def test_coarse_profiles_match_the_base_flow(self):
        out = lmptest.workdir("heated_channel")
        p = subprocess.run(["/usr/bin/python3", SCRIPT, "--preset", "coarse", "--np", "2", "--out", out],
                           capture_output=True, text=True, timeout=900)
        self.assertEqual(p.returncode, 0, p.stdout[-3000:] + p.stderr[-3000:])
        print("\n" + p.stdout)
        with open(os.path.join(out, "channel.json")) as fh:
            results = {r["m"]: r for r in json.load(fh)}
        self.assertEqual(sorted(results), [1.0, 2.0, 5.0])
        for m, r in results.items():
            with self.subTest(m=m):
                self.assertLess(r["error_U"], MAX_ERROR_U)
                self.assertLess(r["error_T"], MAX_ERROR_T)
                self.assertLess(r["error_mu"], MAX_ERROR_MU)
        # the maximum moves toward the hot wall as m grows (analytic: 0, 0.11, 0.25 of L)
        self.assertLess(results[1.0]["ymax_sph"], results[2.0]["ymax_sph"])
        self.assertLess(results[2.0]["ymax_sph"], results[5.0]["ymax_sph"])
        self.assertTrue(os.path.exists(os.path.join(out, "channel.png")))


if __name__ == "__main__":
    unittest.main()
