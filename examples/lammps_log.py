"""Reading LAMMPS' log files, for the examples' plot scripts (standard library only; the
examples do not import the test harness)."""
import re


def thermo(path):
    """Columns of the thermo rows of the (first) run in a log: {column name: [values]}."""
    head, rows = None, []
    with open(path) as fh:
        for line in fh:
            w = line.split()
            if w and w[0] == "Step":
                head = w
            elif head and len(w) == len(head) and re.match(r"^\d+$", w[0]):
                rows.append([float(v) for v in w])
            elif line.startswith("Loop time"):
                break
    return {n: [r[k] for r in rows] for k, n in enumerate(head)}


def dump_frames(path):
    """Snapshots of a `dump custom` file: [(step, {column name: [values]})], values as floats."""
    frames = []
    with open(path) as fh:
        lines = fh.read().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[i + 1]), int(lines[i + 3])
            cols = lines[i + 8].split()[2:]
            rows = [[float(v) for v in line.split()] for line in lines[i + 9:i + 9 + n]]
            frames.append((step, {c: [r[k] for r in rows] for k, c in enumerate(cols)}))
            i += 9 + n
        else:
            i += 1
    return frames
