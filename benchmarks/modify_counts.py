#!/usr/bin/python3
"""Instructions of LAMMPS' Modify section per upstream deck, lammps-dmp against upstream, by
valgrind's callgrind (deterministic on 1 rank, unlike times on a shared machine): everything
the fixes do inside Modify's per-step calls (initial_integrate, post_force, final_integrate,
end_of_step, ...), the same calls LAMMPS' `timer` charges to Modify, and the share of each fix.

    benchmarks/modify_counts.py                    # the four upstream decks, 100 steps, 1 rank
    benchmarks/modify_counts.py --steps 50 --np 2  # 2 ranks: per rank, and the MPI calls' share

On 2 ranks the counts include what the MPI calls execute, spinning while a rank waits, which
depends on the machine; the table gives it apart ("in MPI"). Prints a Markdown table.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run  # noqa: E402  (benchmarks/run.py: the cases and binaries)

# Modify's per-step entries, as Verlet::run calls them between its timer stamps of MODIFY
ENTRIES = ("initial_integrate", "post_integrate", "pre_exchange", "pre_neighbor", "post_neighbor", "pre_force",
           "pre_reverse", "post_force", "final_integrate", "end_of_step")
TOGGLES = [f"--toggle-collect=LAMMPS_NS::Modify::{e}*" for e in ENTRIES]
DECKS = ("water_collapse", "shock3d", "cavity_flow", "heat_conduction_3d")
# a function line of callgrind_annotate --inclusive=yes: "12,345 (1.2%)  file:function [object]"
LINE = re.compile(r"^\s*([\d,]+)\s+\([^)]*\)\s+(\S.*?)(?:\s+\[[^]]*\])?$")
FIX = re.compile(r"(?:LAMMPS_NS|dmp)::(Fix\w+)::(\w+)\(")


def count(case, binary, np, wd):
    os.makedirs(wd, exist_ok=True)
    for name, src in case.files.items():
        if os.path.isfile(src):
            subprocess.run(["cp", src, os.path.join(wd, name)], check=True)
    with open(os.path.join(wd, "in.deck"), "w") as fh:
        fh.write(case.text)
    cmd = ["valgrind", "--tool=callgrind", "--trace-children=yes"] + TOGGLES + [
        "--callgrind-out-file=" + os.path.join(wd, "cg.%p"), run.BINARIES[binary], "-log", "none", "-in", "in.deck"]
    if np > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np)] + cmd
    p = subprocess.run(cmd, cwd=wd, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    if p.returncode != 0:
        raise SystemExit(f"{case.name} {binary} np={np}: exit {p.returncode}\n{p.stderr[-2000:]}")
    ranks = []
    for f in sorted(os.listdir(wd)):
        if not f.startswith("cg."):
            continue
        path = os.path.join(wd, f)
        with open(path) as fh:
            total = next((int(line.split()[1]) for line in fh if line.startswith(("summary:", "totals:"))), 0)
        if not total:
            continue  # a wrapper process (the shell of bin/lmp-dmp, mpirun's helpers)
        ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--auto=no", "--threshold=100", path], capture_output=True,
                             text=True).stdout
        entries, mpi = {}, 0
        for line in ann.splitlines():
            m = LINE.match(line)
            if not m:
                continue
            ir, fn = int(m.group(1).replace(",", "")), m.group(2)
            fm = FIX.search(fn)
            if fm and fm.group(2) in ENTRIES and "::stage" not in fn:
                # a function can have several lines (its inlined parts by source file): the
                # largest inclusive count is the function's
                key = (fm.group(1), fm.group(2))
                entries[key] = max(entries.get(key, 0), ir)
            # the outermost MPI entries (PMPI_* call the rest)
            if re.search(r":PMPI_\w+$", fn):
                mpi += ir
        fixes = {}
        for (cls, _), ir in entries.items():
            fixes[cls] = fixes.get(cls, 0) + ir
        ranks.append({"ir": total, "fixes": fixes, "mpi": mpi})
    if len(ranks) != np:
        raise SystemExit(f"{case.name} {binary} np={np}: {len(ranks)} callgrind outputs with counts, expected {np}")
    return ranks


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--only", action="append", help="decks whose name contains this (repeatable)")
    args = ap.parse_args()
    cases = {c.name: c for c in run.cases("full")}
    print("| deck | ranks | steps | upstream, Modify (M instr. per rank) | lammps-dmp | **ratio** | "
          "upstream in MPI | lammps-dmp in MPI | lammps-dmp by fix (M) | upstream by fix (M) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | --- |")
    with tempfile.TemporaryDirectory(prefix="dmp-modify-") as tmp:
        for name in DECKS:
            if args.only and not any(o in name for o in args.only):
                continue
            base = cases[name]
            # the same deck, its run shortened
            case = run.Case(name, base.family, re.sub(r"(?m)^run \d+", f"run {args.steps}", base.text, count=1),
                            base.files, base.variables, args.steps)
            res = {b: count(case, b, args.np, os.path.join(tmp, f"{name}.{b}")) for b in ("upstream", "dmp")}
            mean = {b: sum(r["ir"] for r in res[b]) / args.np for b in res}
            mpi = {b: sum(r["mpi"] for r in res[b]) / args.np for b in res}

            def by_fix(b):
                tot = {}
                for r in res[b]:
                    for k, v in r["fixes"].items():
                        tot[k] = tot.get(k, 0) + v / args.np
                return ", ".join(f"{k} {v / 1e6:.1f}" for k, v in sorted(tot.items(), key=lambda kv: -kv[1]))

            print(f"| {name} | {args.np} | {args.steps} | {mean['upstream'] / 1e6:.1f} | {mean['dmp'] / 1e6:.1f} | "
                  f"**{mean['dmp'] / mean['upstream']:.2f}** | {mpi['upstream'] / 1e6:.2f} | {mpi['dmp'] / 1e6:.2f} | "
                  f"{by_fix('dmp')} | {by_fix('upstream')} |", flush=True)


if __name__ == "__main__":
    main()
