"""examples/python_fields: an SPH deck run from Python (python3-lammps), its per-atom fields read
as NumPy arrays and plotted.

Runs the example's `run` script (about 3 s) and checks what it wrote: a PNG, and fields.npz
whose arrays must agree with what the same deck prints when run by bin/lmp-dmp and dumped
(a dump of computes sph/rho/atom, sph/e/atom, sph/t/atom and sph/viscosity/atom), atom by atom,
whose temperature is esph/cv and whose viscosity is the deck's Arrhenius law at that T; the water must be denser at the bottom and warmer near the heated wall.

Run from the repository root:  /usr/bin/python3 -m unittest tests.test_python_fields -v
"""
import os
import subprocess
import unittest

from tests.lmptest import PYTHON, ROOT, read_dump, run, workdir

EXAMPLE = os.path.join(ROOT, "examples", "python_fields")


class PythonFieldsExample(unittest.TestCase):
    def test_example_reads_the_fields_and_plots_them(self):
        out = workdir("python_fields")
        p = subprocess.run([os.path.join(EXAMPLE, "run"), out], capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 0, p.stdout[-3000:] + p.stderr[-3000:])
        png = os.path.join(out, "fields.png")
        with open(png, "rb") as fh:
            self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(png), 20000)

        # the same deck through bin/lmp-dmp, dumping the fields at the end
        with open(os.path.join(EXAMPLE, "in.fields")) as fh:
            deck = fh.read()
        self.assertIn("\nrun             ${steps}", deck)
        deck = deck.replace("\nrun             ${steps}", "\ndump d all custom ${steps} fields.dump id type x y c_rho c_e c_T c_mu"
                            "\ndump_modify d sort id format float %.17g\nrun ${steps}")
        r = run(deck)
        self.assertEqual(r.rc, 0, r.output[-3000:])
        dump = read_dump(r.path("fields.dump"))[-1]

        # compare in a separate Debian python3, which has NumPy
        check = r"""
import numpy as np, json, sys
d = np.load(sys.argv[1])
ref = json.load(open(sys.argv[2]))
order = np.argsort(d["id"])
out = {"n": int(len(d["id"]))}
for name, col in (("rho", "c_rho"), ("esph", "c_e"), ("T", "c_T"), ("mu", "c_mu")):
    a, b = d[name][order], np.array(ref[col])
    out[name] = float(np.max(np.abs(a - b) / np.abs(b)))
out["ids"] = bool(np.array_equal(d["id"][order], np.array(ref["id"], dtype=int)))
out["T_is_esph_over_cv"] = float(np.max(np.abs(d["T"] - d["esph"] / d["cv"])))
# the deck's law, viscosity Arrhenius 0.3 0.5, at each particle's T
out["mu_is_arrhenius"] = float(np.max(np.abs(d["mu"] / (0.3 * np.exp(0.5 / d["T"])) - 1.0)))
w = d["type"] == 1
y = d["x"][w, 1]
bottom, top = y < y.min() + 2.5, y > y.max() - 2.5
out["rho_bottom"], out["rho_top"] = float(d["rho"][w][bottom].mean()), float(d["rho"][w][top].mean())
out["T_bottom"], out["T_top"] = float(d["T"][w][bottom].mean()), float(d["T"][w][top].mean())
print(json.dumps(out))
"""
        import json
        ref_path = os.path.join(r.workdir, "ref.json")
        with open(ref_path, "w") as fh:
            json.dump(dump, fh)
        p = subprocess.run([PYTHON, "-c", check, os.path.join(out, "fields.npz"), ref_path],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        res = json.loads(p.stdout)
        self.assertEqual(res["n"], len(dump["id"]))
        self.assertEqual(res["n"], 800)
        self.assertTrue(res["ids"])
        # the same code on the same deck: the arrays are the dumped values (the dump's %.17g
        # round-trips doubles)
        for name in ("rho", "esph", "T", "mu"):
            self.assertEqual(res[name], 0.0, name)
        self.assertEqual(res["T_is_esph_over_cv"], 0.0)
        self.assertLess(res["mu_is_arrhenius"], 1e-14)
        self.assertGreater(res["rho_bottom"], res["rho_top"] + 0.005)
        self.assertGreater(res["T_bottom"], res["T_top"] + 0.3)


if __name__ == "__main__":
    unittest.main()
