#!/usr/bin/env python3
"""The split-bottom decks give the same results before and after their
refactor into shared `include` blocks (issue 26).

Runs a small, short configuration of a deck twice on the same number of
ranks: the deck as it was at a reference commit (``git show COMMIT:PATH``,
a self-contained file) and the deck of the working tree (which includes
input_scripts/include/*.in), and compares what the post-processing reads:

* every atom and bridge dump (``atoms.*.dump``, ``bridges.*.dump``) byte for
  byte, and the same set of them;
* the fix's file ``liquid.txt`` byte for byte;
* ``run.json`` parsed, key for key;
* the thermo lines of the log, every column but ``CPU`` and ``CPULeft``
  (timing), exactly.

``--new-var NAME VALUE`` sets a variable for the new run only: an output
that does not change the physics (``nvtk 0``: no VTK) must leave the compared
files identical; ``--expect-no-vtk`` then checks that the new run wrote no VTK.
Restart files are not such an output: LIGGGHTS re-neighbours on the steps it
writes one, which reorders the sums, so a run without them departs in
round-off (seen on the sector deck: the thermo from the step after the first
restart on). ``--no-restart-run`` therefore runs the new deck once more with
``nrestart 0`` and checks only that it finishes and writes no restart file of
the shear.

Usage (tests/decks/CMakeLists.txt runs it for each deck):

    /usr/bin/python3 tests/decks/compare_refactor.py --exe build/liggghts-liquid \\
        --deck input_scripts/split_bottom_linear.in --commit 2ce11a9 --outdir /tmp/cmp \\
        --var ly_mm 9 --var height_mm 8 ...

Exit 0 when identical, 1 with the first difference, 77 (and ``SKIPPED:``)
when the reference commit is not available (a source tarball without git).
"""

import argparse
import glob
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_deck import mpi_command  # noqa: E402 (the same mpirun line as the deck tests)

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))

TIMING_COLUMNS = {"CPU", "CPULeft", "cpuremain"}


def old_deck(commit, relpath, dest):
    """Write the deck of COMMIT to dest: from git, or where git or the commit
    is missing (a shallow clone, a source tarball) from the copy kept in
    tests/decks/reference/ (the decks of 2ce11a9); None if neither has it."""
    try:
        text = subprocess.run(["git", "-C", REPO, "show", f"{commit}:{relpath}"],
                              capture_output=True, text=True, check=True, timeout=60).stdout
    except (OSError, subprocess.SubprocessError):
        kept = os.path.join(HERE, "reference", os.path.basename(relpath))
        if commit != "2ce11a9" or not os.path.exists(kept):
            return None
        with open(kept) as f:
            text = f.read()
    with open(dest, "w") as f:
        f.write(text)
    return dest


def run(args, deck, outdir, variables):
    if os.path.isdir(outdir):
        shutil.rmtree(outdir)
    os.makedirs(outdir)
    log = os.path.join(outdir, "log.liggghts")
    cmd = mpi_command(args.mpiexec, args.np) + [
        os.path.abspath(args.exe), "-in", os.path.abspath(deck), "-log", log, "-echo", "none",
        "-var", "outdir", outdir, "-var", "tools", os.path.join(REPO, "tools"),
        "-var", "python", args.python]
    for name, value in variables:
        cmd += ["-var", name, value]
    print(" ".join(cmd), flush=True)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    proc = subprocess.run(cmd, cwd=outdir, env=env, capture_output=True, text=True,
                          timeout=args.timeout)
    if proc.returncode != 0:
        raise SystemExit("compare_refactor.py: %s failed (exit %d):\n%s"
                         % (deck, proc.returncode, (proc.stdout + proc.stderr)[-3000:]))
    return log


def thermo_lines(log):
    """Thermo rows of a log as lists of strings, timing columns dropped."""
    rows, header = [], None
    with open(log, errors="replace") as f:
        for line in f:
            words = line.split()
            if words and words[0] == "Step":
                header = words
                rows.append(["#"] + [w for w in words if w not in TIMING_COLUMNS])
                continue
            if header is None:
                continue
            if line.startswith("Loop time"):
                header = None
                continue
            if len(words) != len(header):
                continue
            try:
                [float(w) for w in words]
            except ValueError:
                continue
            rows.append([w for h, w in zip(header, words) if h not in TIMING_COLUMNS])
    return rows


def compare(old, new, expect_no_vtk):
    problems = []
    names = lambda d: sorted(os.path.basename(p) for p in glob.glob(os.path.join(d, "*.dump")))
    if names(old) != names(new):
        problems.append("dump files differ: %s against %s" % (names(old), names(new)))
    if not names(old):
        problems.append("the reference run wrote no dumps")
    for name in names(old) + ["liquid.txt"]:
        a, b = os.path.join(old, name), os.path.join(new, name)
        if not os.path.exists(b):
            problems.append(f"{name}: missing in the new run")
            continue
        if open(a, "rb").read() != open(b, "rb").read():
            problems.append(f"{name}: differs")
    ja, jb = (json.load(open(os.path.join(d, "run.json"))) for d in (old, new))
    for key in sorted(set(ja) | set(jb)):
        if ja.get(key) != jb.get(key):
            problems.append(f"run.json {key}: {ja.get(key)!r} against {jb.get(key)!r}")
    ta, tb = thermo_lines(os.path.join(old, "log.liggghts")), thermo_lines(os.path.join(new, "log.liggghts"))
    if ta != tb:
        first = next((i for i, (x, y) in enumerate(zip(ta, tb)) if x != y), min(len(ta), len(tb)))
        problems.append("thermo differs from line %d (%d against %d lines): %s | %s"
                        % (first, len(ta), len(tb), ta[first] if first < len(ta) else "-",
                           tb[first] if first < len(tb) else "-"))
    if len(ta) < 5:
        problems.append(f"only {len(ta)} thermo lines")
    if expect_no_vtk:
        vtk = glob.glob(os.path.join(new, "vtk", "*"))
        if vtk:
            problems.append(f"nvtk 0 wrote {len(vtk)} VTK files")
        if not glob.glob(os.path.join(old, "vtk", "*")):
            problems.append("the reference run wrote no VTK files (the check would be empty)")
    return problems


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--exe", required=True)
    p.add_argument("--deck", required=True, help="the deck of the working tree")
    p.add_argument("--commit", default="2ce11a9", help="reference commit (before the refactor)")
    p.add_argument("--outdir", required=True)
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("--np", type=int, default=2)
    p.add_argument("--python", default=sys.executable)
    p.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    p.add_argument("--new-var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                   help="a variable of the new run only (outputs that leave the physics alone)")
    p.add_argument("--expect-no-vtk", action="store_true", help="the new run wrote no VTK (nvtk 0)")
    p.add_argument("--no-restart-run", action="store_true",
                   help="also run the new deck with nrestart 0: it finishes, writes no restart file")
    p.add_argument("--timeout", type=float, default=900.0)
    args = p.parse_args(argv)

    outdir = os.path.abspath(args.outdir)
    os.makedirs(outdir, exist_ok=True)
    rel = os.path.relpath(os.path.abspath(args.deck), REPO)
    ref = old_deck(args.commit, rel, os.path.join(outdir, "reference_" + os.path.basename(rel)))
    if ref is None:
        print(f"SKIPPED: no git history with commit {args.commit} (a source tarball?)")
        return 77
    old = os.path.join(outdir, "old")
    new = os.path.join(outdir, "new")
    run(args, ref, old, args.var)
    override = dict(args.new_var)  # (LIGGGHTS keeps the first -var of a name: replace, not append)
    run(args, args.deck, new, [(k, override.pop(k, v)) for k, v in args.var] + list(override.items()))
    problems = compare(old, new, args.expect_no_vtk)
    if args.no_restart_run:
        norestart = os.path.join(outdir, "new_nrestart0")
        override = dict(args.var + args.new_var, nrestart="0")
        run(args, args.deck, norestart, list(override.items()))
        if glob.glob(os.path.join(norestart, "shear.restart.*")):
            problems.append("nrestart 0 wrote restart files of the shear")
        if not glob.glob(os.path.join(old, "shear.restart.*")):
            problems.append("the reference run wrote no restart files (the check would be empty)")
    if problems:
        print("compare_refactor.py: the refactored deck differs from %s:%s" % (args.commit, rel))
        for line in problems:
            print("  " + line)
        return 1
    print("compare_refactor.py: %s gives the same dumps, liquid.txt, run.json and thermo as at %s"
          % (rel, args.commit))
    return 0


if __name__ == "__main__":
    sys.exit(main())
