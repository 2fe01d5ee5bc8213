"""Helpers for the deck-level tests: run a LAMMPS deck through lammps-dmp (bin/lmp-dmp), the
upstream reference (tests/reference/lmp-ref), or the stock binary, serially or under mpirun,
and read back thermo output and per-atom dumps.

Standard library only; run with Debian's /usr/bin/python3 (which also has python3-lammps).
"""
import glob
import os
import re
import shutil
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = os.path.join(ROOT, "target")
PLUGIN = os.path.join(TARGET, "release", "libdmpplugin.so")
BINARIES = {
    "dmp": os.path.join(ROOT, "bin", "lmp-dmp"),
    "ref": os.path.join(ROOT, "tests", "reference", "lmp-ref"),
    "pluginref": os.path.join(ROOT, "tests", "reference", "lmp-pluginref"),
    "stock": "/usr/bin/lmp",
}
OUT = os.path.join(ROOT, "target", "test-out")
PYTHON = "/usr/bin/python3"  # Debian's, which has python3-lammps
PYTHON_DIR = os.path.join(ROOT, "python")  # holds the lammps_dmp module


def lammps_tree():
    """The extracted Debian source tree of the installed lammps (fetched by the build)."""
    trees = sorted(glob.glob(os.path.join(TARGET, "lammps-src", "lammps-*")))
    trees = [t for t in trees if os.path.exists(os.path.join(t, ".complete"))]
    if not trees:
        raise RuntimeError("no LAMMPS source tree under target/lammps-src: run cargo build --release")
    return trees[-1]


MONTHS = ["Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"]


def lammps_version():
    """The installed LAMMPS version as YYYYMMDD (20210929 on Debian 12, 20250204 on Debian 13),
    from src/version.h of its source tree, as build.rs reads it."""
    with open(os.path.join(lammps_tree(), "src", "version.h")) as fh:
        date = re.search(r'#define LAMMPS_VERSION "(\d+) (\w+) (\d+)"', fh.read())
    day, month, year = date.groups()
    return int(year) * 10000 + (MONTHS.index(month) + 1) * 100 + int(day)


_BUILTIN_SPH = []


def builtin_sph():
    """Whether the stock /usr/bin/lmp has LAMMPS' SPH styles built in (Debian 13: then
    lammps-dmp's styles replace them when it is loaded)."""
    if not _BUILTIN_SPH:
        p = subprocess.run([BINARIES["stock"], "-h"], capture_output=True, text=True, stdin=subprocess.DEVNULL)
        _BUILTIN_SPH.append("sph/taitwater" in p.stdout)
    return _BUILTIN_SPH[0]


def upstream_example(*parts):
    return os.path.join(lammps_tree(), "examples", "PACKAGES", "sph", *parts)


class Run:
    def __init__(self, rc, stdout, stderr, workdir):
        self.rc, self.stdout, self.stderr, self.workdir = rc, stdout, stderr, workdir

    @property
    def output(self):
        return self.stdout + self.stderr

    def errors(self):
        return [l for l in self.output.splitlines() if "ERROR" in l]

    def thermo(self):
        """All thermo rows of all runs as lists of floats (header lines start with 'Step')."""
        return parse_thermo(self.stdout)

    def path(self, name):
        return os.path.join(self.workdir, name)


def workdir(name):
    """A fresh directory under target/test-out for one test run."""
    os.makedirs(OUT, exist_ok=True)
    return tempfile.mkdtemp(prefix=re.sub(r"[^A-Za-z0-9_.-]", "_", name) + ".", dir=OUT)


def run(deck, binary="dmp", np=1, cwd=None, files=None, args=(), stdin_deck=False, timeout=900, env=None):
    """Run `deck` (text) with `binary` on `np` ranks in `cwd` (a new work dir by default).
    `files` maps file names to their contents, or to "@path" to copy a file into the work dir."""
    cwd = cwd or workdir("run")
    for name, content in (files or {}).items():
        dst = os.path.join(cwd, name)
        if content.startswith("@"):  # "@/path/to/file": copy that file
            shutil.copy(content[1:], dst)
        else:
            with open(dst, "w") as fh:
                fh.write(content)
    with open(os.path.join(cwd, "in.deck"), "w") as fh:
        fh.write(deck)
    cmd = [BINARIES.get(binary, binary), "-log", "log.lammps", "-echo", "screen"] + list(args)
    if not stdin_deck:
        cmd += ["-in", "in.deck"]
    if np > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np)] + cmd
    e = dict(os.environ)
    e.update(env or {})
    stdin = open(os.path.join(cwd, "in.deck")) if stdin_deck else subprocess.DEVNULL
    try:
        p = subprocess.run(cmd, cwd=cwd, stdin=stdin, capture_output=True, text=True, timeout=timeout, env=e)
    finally:
        if stdin_deck:
            stdin.close()
    return Run(p.returncode, p.stdout, p.stderr, cwd)


def run_python(code, cwd=None, files=None, timeout=900, env=None):
    """Run the Python program `code` (text) with Debian's python3 in a fresh process, in `cwd`
    (a new work dir by default), with python/ (the lammps_dmp module) first on sys.path.
    `files` as for run(). Thermo output of LAMMPS goes wherever the program sends it."""
    cwd = cwd or workdir("python")
    for name, content in (files or {}).items():
        dst = os.path.join(cwd, name)
        if content.startswith("@"):
            shutil.copy(content[1:], dst)
        else:
            with open(dst, "w") as fh:
                fh.write(content)
    with open(os.path.join(cwd, "script.py"), "w") as fh:
        fh.write(code)
    e = dict(os.environ)
    e["PYTHONPATH"] = PYTHON_DIR + (os.pathsep + e["PYTHONPATH"] if e.get("PYTHONPATH") else "")
    e.update(env or {})
    p = subprocess.run([PYTHON, "script.py"], cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True,
                       text=True, timeout=timeout, env=e)
    return Run(p.returncode, p.stdout, p.stderr, cwd)


def read_thermo(path):
    """Thermo rows of a log file (see parse_thermo)."""
    with open(path) as fh:
        return parse_thermo(fh.read())


NUM = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def parse_thermo(text):
    rows, in_block = [], False
    for line in text.splitlines():
        words = line.split()
        if words and words[0] == "Step":
            in_block = True
            continue
        if in_block:
            if words and all(NUM.match(w) for w in words):
                rows.append([float(w) for w in words])
            elif line.startswith("Loop time"):
                in_block = False
    return rows


def read_dump(path):
    """A LAMMPS `dump custom` text file: list of snapshots, each {column: [values]} sorted by id."""
    snaps = []
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            n = int(lines[k + 3])
            cols = lines[k + 8].split()[2:]
            body = [l.split() for l in lines[k + 9 : k + 9 + n]]
            idcol = cols.index("id") if "id" in cols else None
            if idcol is not None:
                body.sort(key=lambda r: int(r[idcol]))
            snaps.append({c: [float(r[i]) for r in body] for i, c in enumerate(cols)})
            k += 9 + n
        else:
            k += 1
    return snaps


def max_abs_diff_scaled(a, b):
    """max |a - b| / max(|a|, |b|) over a column (0 when both are all zero)."""
    scale = max([abs(v) for v in a] + [abs(v) for v in b] + [0.0])
    if scale == 0.0:
        return 0.0
    return max(abs(x - y) for x, y in zip(a, b)) / scale


def max_rel_diff(a, b, floor=1e-300):
    """max over entries of |a - b| / max(|a|, |b|) (0 where both are 0)."""
    worst = 0.0
    for x, y in zip(a, b):
        s = max(abs(x), abs(y))
        if s > floor:
            worst = max(worst, abs(x - y) / s)
    return worst
