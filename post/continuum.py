#!/usr/bin/env python3
"""The pipeline's interface to the continuum solver ``liquid-continuum``.

The solver of dQ/dt = C Laplacian(|gamma_dot| Q) (doc/physics.md section 3) is
the C++/Eigen program built from post/liquid_continuum/; this module finds it,
runs it and reads its JSON report. There is no second solver in the pipeline
(an independent Python implementation of the scheme is kept under tests/post as
the tests' oracle).

Command line: ``continuum.py [--solver PATH] ARGS...`` runs liquid-continuum
with ARGS (see ``liquid-continuum --help``).
"""

import glob
import json
import os
import shutil
import subprocess
import sys

from postutil import PostError, run_main

MM2 = 1e-6
PAPER_C_MM2 = 0.0675
REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def find_solver(explicit=None, required=True):
    """Path of liquid-continuum: explicit, $LIQUID_CONTINUUM, <repo>/build*/, PATH.

    Raises PostError when none is found and ``required``; else returns None."""
    candidates = []
    if explicit:
        candidates.append(explicit)
    if os.environ.get("LIQUID_CONTINUUM"):
        candidates.append(os.environ["LIQUID_CONTINUUM"])
    candidates += sorted(glob.glob(os.path.join(REPO_ROOT, "build*", "liquid-continuum")),
                         key=os.path.getmtime, reverse=True)
    which = shutil.which("liquid-continuum")
    if which:
        candidates.append(which)
    for c in candidates:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    if explicit:
        raise PostError("%s: not an executable liquid-continuum" % explicit)
    if required:
        raise PostError("liquid-continuum not found: build it (cmake --build build) or give "
                        "--solver PATH or set LIQUID_CONTINUUM")
    return None


def run_solver(binary, args, report_path, quiet=True):
    """Run ``binary args... --report report_path``; return the parsed report.

    A non-zero exit raises PostError carrying the program's error message.
    """
    cmd = [binary] + [str(a) for a in args] + ["--report", report_path]
    if quiet:
        cmd.append("--quiet")
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        msg = proc.stderr.strip() or proc.stdout.strip()
        raise PostError("liquid-continuum failed (exit %d): %s" % (proc.returncode, msg))
    if not quiet and proc.stdout:
        sys.stdout.write(proc.stdout)
    with open(report_path) as fh:
        rep = json.load(fh)
    rep["solver"] = binary
    return rep


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    explicit = None
    if argv[:1] == ["--solver"] and len(argv) > 1:
        explicit, argv = argv[1], argv[2:]
    binary = find_solver(explicit)
    return subprocess.call([binary] + argv)


if __name__ == "__main__":
    sys.exit(run_main(main, prog="continuum.py"))
