"""Run LIGGGHTS decks under mpirun and read their thermo output (tests only).

Paths come from the environment CTest sets (tests/liggghts/CMakeLists.txt):
LIQUID_EXE (build/liggghts-liquid), LIQUID_CALC (build/liquid-bridge-calc),
SYSTEM_LIGGGHTS (the distribution's liggghts), MPIEXEC.
"""
import functools
import os
import subprocess
import tempfile
from pathlib import Path

DECKS = Path(__file__).resolve().parent / "decks"


def env_path(name, default=None):
    value = os.environ.get(name, default)
    if not value:
        raise RuntimeError(f"environment variable {name} is not set (run through ctest)")
    return value


class Run:
    """The result of one deck run: return code, output, thermo blocks."""

    def __init__(self, returncode, output, workdir):
        self.returncode = returncode
        self.output = output
        self.workdir = Path(workdir)
        self.thermo = parse_thermo(output)

    def column(self, name):
        return [row[name] for row in self.thermo]

    def last(self, name):
        return self.thermo[-1][name]

    def error_lines(self):
        return [l for l in self.output.splitlines() if l.startswith("ERROR")]


def thermo_key(name):
    """LIGGGHTS 3.8 heads a c_/f_/v_ thermo column with at most 8 characters
    of what follows the prefix (f_liquid[1] -> liquid[1)."""
    if name[:2] in ("c_", "f_", "v_"):
        return name[2:10]
    return name


class ThermoRow(dict):
    """A thermo row that answers to the names used in the deck."""

    def __getitem__(self, name):
        return dict.__getitem__(self, thermo_key(name))


def parse_thermo(output):
    """Rows of every thermo block, as dicts keyed by the header's names."""
    rows, header = [], None
    for line in output.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            header = words
            continue
        if header and len(words) == len(header):
            try:
                rows.append(ThermoRow(zip(header, map(float, words))))
                continue
            except ValueError:
                pass
        if header and not (len(words) == len(header)):
            header = None if line.startswith("Loop time") else header
    return rows


@functools.lru_cache(maxsize=None)
def oversubscribe_flags(mpiexec):
    """['--oversubscribe'] for Open MPI (more ranks than cores on CI machines), else []."""
    try:
        version = subprocess.run([mpiexec, "--version"], capture_output=True, text=True,
                                 timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        version = ""
    return ["--oversubscribe"] if ("Open MPI" in version or "OpenRTE" in version) else []


def run_deck(deck, nprocs=1, variables=None, exe=None, workdir=None, timeout=1200, extra=None):
    """Runs `deck` (a file in decks/ or a path) and returns a Run."""
    exe = exe or env_path("LIQUID_EXE")
    mpiexec = env_path("MPIEXEC", "mpirun")
    workdir = workdir or tempfile.mkdtemp(prefix="liquid-test-")
    deck_path = deck if os.path.isabs(str(deck)) else str(DECKS / deck)
    cmd = [mpiexec, *oversubscribe_flags(mpiexec), "-np", str(nprocs), exe, "-in", deck_path, "-log", "none",
           "-echo", "none"]
    variables = dict(variables or {})
    variables.setdefault("dumpdir", str(workdir))
    for key, value in variables.items():
        cmd += ["-var", key, str(value)]
    cmd += list(extra or [])
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_btl_vader_single_copy_mechanism="none")
    proc = subprocess.run(cmd, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, errors="replace", timeout=timeout, env=env)
    return Run(proc.returncode, proc.stdout, workdir)


def write_deck(text, workdir):
    path = Path(workdir) / "deck.in"
    path.write_text(text)
    return str(path)


def read_local_dump(path):
    """Snapshots of a `dump local` file: list of (timestep, rows as float lists)."""
    snapshots, lines = [], Path(path).read_text().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            start = k + 9
            rows = [list(map(float, l.split())) for l in lines[start:start + n]]
            snapshots.append((step, rows))
            k = start + n
        else:
            k += 1
    return snapshots


def calculator(rows, args=()):
    """Runs liquid-bridge-calc on rows (R1, R2, V, s, theta_deg, gamma)."""
    text = "R1 R2 volume separation theta_deg gamma\n" + "".join(
        " ".join(repr(float(v)) for v in row) + "\n" for row in rows)
    proc = subprocess.run([env_path("LIQUID_CALC"), *args], input=text, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, check=True)
    lines = proc.stdout.strip().splitlines()
    header = lines[0].split()
    return [dict(zip(header, map(float, l.split()))) for l in lines[1:]]
