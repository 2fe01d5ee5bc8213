#!/usr/bin/python3
"""Instruction, branch-misprediction and L1-miss counts of the SPH pair computes, lammps-dmp
against upstream, by valgrind's callgrind (counts do not depend on the machine's load, unlike
times). Short runs of benchmarks/box.lmp (4096 particles) and of upstream's water_collapse;
only the pair styles' compute() functions are counted.

    benchmarks/counts.py                 # the table of README "Where the time goes"
    benchmarks/counts.py --steps 10

Prints a Markdown table; "weighted" is instructions + 15 x mispredicted branches + 10 x L1 data
misses, a rough cycle count for this CPU (a mispredict costs ~15 cycles, an L1 miss that hits
L2 ~10), and its ratio to upstream's for the same case.
"""
import argparse
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run  # noqa: E402  (benchmarks/run.py: the cases and binaries)

# the pair computes of both binaries: dmp::PairSPH::compute, dmp::PairSPHRhoSum::compute,
# LAMMPS_NS::PairSPHTaitwater::compute, ...
TOGGLE = "--toggle-collect=*PairSPH*::compute*"


def cases(steps):
    box = {"n": 16, "nsteps": steps}
    wc = run.upstream_case("water_collapse", "water_collapse", "water_collapse.lmp", steps)
    with open(os.path.join(HERE, "box.lmp")) as fh:
        box_text = fh.read()
    return [
        (f"box, 4096 particles, {steps} steps", box_text, {}, [("upstream", box), ("lammps-dmp", box),
         ("lammps-dmp, `viscosity arrhenius`", dict(box, law="arrhenius")),
         ("lammps-dmp, `kernel wendland`", dict(box, kernel="wendland")),
         ("upstream, inviscid", dict(box, vscale=0)), ("lammps-dmp, inviscid", dict(box, vscale=0))]),
        (f"water_collapse, {steps} steps", wc.text, wc.files, [("upstream", {}), ("lammps-dmp", {})]),
    ]


def count(text, files, variables, binary, wd):
    os.makedirs(wd, exist_ok=True)
    for name, src in files.items():
        if os.path.isfile(src):
            subprocess.run(["cp", src, os.path.join(wd, name)], check=True)
    with open(os.path.join(wd, "in.deck"), "w") as fh:
        fh.write(text)
    cmd = ["valgrind", "--tool=callgrind", "--trace-children=yes", "--branch-sim=yes", "--cache-sim=yes",
           TOGGLE, "--callgrind-out-file=" + os.path.join(wd, "cg.%p"), run.BINARIES[binary], "-log", "none",
           "-in", "in.deck"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    p = subprocess.run(cmd, cwd=wd, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    if p.returncode != 0:
        raise SystemExit(f"{binary} {variables}: exit {p.returncode}\n{p.stderr[-2000:]}")
    best = None
    for f in os.listdir(wd):
        if not f.startswith("cg."):
            continue
        events, totals = None, None
        with open(os.path.join(wd, f)) as fh:
            for line in fh:
                if line.startswith("events:"):
                    events = line.split()[1:]
                elif line.startswith(("summary:", "totals:")):
                    totals = [int(x) for x in line.split()[1:]]
        if events and totals:
            c = dict(zip(events, totals + [0] * (len(events) - len(totals))))
            if best is None or c.get("Ir", 0) > best.get("Ir", 0):
                best = c  # the LAMMPS process (not the wrapper shell)
    if not best or not best.get("Ir"):
        raise SystemExit(f"{binary} {variables}: no callgrind counts (is the toggle pattern right?)")
    return {"ir": best["Ir"], "mispredicts": best.get("Bcm", 0) + best.get("Bim", 0),
            "l1": best.get("D1mr", 0) + best.get("D1mw", 0)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=20)
    args = ap.parse_args()
    print("| case | binary | instructions | mispredicted branches | L1 data misses | weighted (ratio to upstream) |")
    print("| --- | --- | ---: | ---: | ---: | ---: |")
    with tempfile.TemporaryDirectory(prefix="dmp-counts-") as tmp:
        for k, (name, text, files, variants) in enumerate(cases(args.steps)):
            up = {}
            for j, (label, variables) in enumerate(variants):
                binary = "upstream" if label.startswith("upstream") else "dmp"
                c = count(text, files, variables, binary, os.path.join(tmp, f"{k}.{j}"))
                w = c["ir"] + 15 * c["mispredicts"] + 10 * c["l1"]
                key = "inviscid" if "inviscid" in label else ""
                if binary == "upstream":
                    up[key] = w
                ratio = f" ({w / up[key]:.2f})" if binary == "dmp" and key in up else ""
                print(f"| {name if j == 0 else ''} | {label} | {c['ir'] / 1e6:.1f} M | {c['mispredicts'] / 1e6:.2f} M "
                      f"| {c['l1'] / 1e6:.2f} M | {w / 1e6:.1f} M{ratio} |", flush=True)


if __name__ == "__main__":
    main()
