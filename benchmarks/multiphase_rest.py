#!/usr/bin/python3
"""Water under air at rest with pair_style sph/multiphase (benchmarks/multiphase_rest.lmp): for
each case, how far the interface moves (water's top and air's bottom row, in spacings) and the
largest particle speed (in sqrt(g H)) over the run, sampled every 100 steps. The table of
doc/pair_sph_multiphase.md is this script's output.

    benchmarks/multiphase_rest.py [--out DIR] [--summation]

--summation runs the cases of the page's second table instead: `density summation`, each with
its lattice, h and wall layers.
"""
import argparse
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "examples"))
import lammps_log  # noqa: E402

# (density ratio air/water, kernel, p0 / (rho_w g H), mu water, mu air, steps)
CASES = [
    (1e-3, "wendland", 10, 0.1, 1e-3, 50000),
    (1e-3, "wendland", 3, 0.1, 1e-3, 50000),
    (1e-3, "wendland", 1, 0.1, 1e-3, 10000),
    (1e-3, "wendland", 10, 0.01, 1e-4, 10000),
    (1e-3, "lucy", 10, 0.1, 1e-3, 10000),
    (1e-3, "lucy", 10, 0.1, 1e-4, 10000),
    (1e-3, "lucy", 1, 0.1, 1e-4, 10000),
    (1e-2, "lucy", 1, 0.1, 1e-3, 10000),
    (1e-1, "lucy", 1, 0.1, 1e-2, 10000),
]
# the same columns, then the lattice, h in spacings and the wall layers (twice h: summation)
SUMMED = [
    (1e-3, "wendland", 1, 0.1, 1e-3, 20000, "hex", 3.5, 7),
    (1e-3, "wendland", 1, 0.01, 1e-4, 20000, "hex", 3.5, 7),
    (1e-3, "wendland", 10, 0.1, 1e-3, 20000, "hex", 3.5, 7),
    (1e-3, "wendland", 1, 0.1, 1e-3, 20000, "hex", 3, 6),
    (1e-3, "wendland", 1, 0.1, 1e-3, 20000, "hex", 4, 8),
    (1e-3, "wendland", 1, 0.1, 1e-3, 20000, "sq", 3, 6),
    (1e-3, "wendland", 0.1, 0.1, 1e-3, 20000, "sq", 3, 6),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "target", "bench", "multiphase_rest"))
    ap.add_argument("--summation", action="store_true", help="the density-summation cases")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    n, H = 20, 1.0
    dx = H / n
    extra_head = "| lattice | h / dx " if args.summation else ""
    print("| density ratio | kernel | p0 / (rho_w g H) | nu water, air %s| steps run | interface moved (spacings) "
          "| largest speed / sqrt(gH): water, air |" % extra_head)
    print("| ---: | --- | ---: | --- %s| ---: | ---: | ---: |" % ("| --- | ---: " if args.summation else ""))
    cases = SUMMED if args.summation else [c + ("sq", 3, 3) for c in CASES]
    for k, (ratio, kernel, p0, muw, mua, steps, lattice, hfac, wl) in enumerate(cases):
        log = os.path.join(args.out, "%s%d.log" % ("summed" if args.summation else "case", k))
        cmd = [os.path.join(ROOT, "bin", "lmp-dmp"), "-in", os.path.join(ROOT, "benchmarks", "multiphase_rest.lmp"),
               "-log", log, "-screen", "none", "-var", "every", "100", "-var", "nsteps", str(steps),
               "-var", "kernel", kernel, "-var", "pa", str(p0), "-var", "rhoa", str(ratio),
               "-var", "muw", str(muw), "-var", "mua", str(mua), "-var", "n", str(n)]
        if args.summation:
            cmd += ["-var", "density", "summation", "-var", "lattice", lattice, "-var", "hfac", str(hfac), "-var", "wl", str(wl)]
        r = subprocess.run(cmd, cwd=args.out, capture_output=True, text=True)
        blocks = lammps_log.thermo_blocks(open(log).read()) if os.path.exists(log) else []
        header, values = blocks[-1] if blocks else ([], [])
        rows = [dict(zip(header, v)) for v in values]
        ran = int(rows[-1]["Step"]) if rows else 0
        # from where the rows start (the summation cases start compressed, not on the nominal rows)
        top0, bottom0 = (rows[0]["v_ywmax"], rows[0]["v_ygmin"]) if args.summation and rows else (H - dx / 2, H + dx / 2)
        moved = max((max(abs(row["v_ywmax"] - top0), abs(row["v_ygmin"] - bottom0)) / dx for row in rows),
                    default=float("nan"))
        speed = max((math.sqrt(row["c_vsq"]) for row in rows), default=float("nan"))
        water = max((math.sqrt(row["c_vsqw"]) for row in rows), default=float("nan"))
        crossed = any(row["v_ywmax"] > row["v_ygmin"] for row in rows)
        what = "%.2f" % moved + (" (the phases cross)" if crossed else "")
        if r.returncode != 0:
            what = "stopped before step %d" % (ran + 100)
        extra = "| %s | %g " % (lattice, hfac) if args.summation else ""
        print("| %g:1 | %s | %g | %g, %g %s| %d | %s | %.2g %%, %.2g %% |" % (1 / ratio, kernel, p0, muw, mua / ratio, extra,
                                                                             ran, what, 100 * water, 100 * speed))


if __name__ == "__main__":
    main()
