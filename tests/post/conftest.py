"""Shared fixtures of the post-processing tests.

The tools live in <repo>/post (plain scripts, importable as modules); the test data
generator (synthetic.py) and the oracle solver (fv_oracle.py) live here. The C++
solver is taken from $LIQUID_CONTINUUM (set by CTest); without it the tests of
the binary are skipped, the Python reference solver is still tested.
"""

import os
import subprocess
import sys

import numpy as np
import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
POST = os.path.join(REPO, "post")
if POST not in sys.path:
    sys.path.insert(0, POST)

import synthetic  # noqa: E402  (needs the path above)


@pytest.fixture(scope="session")
def solver_binary():
    """Path of liquid-continuum from $LIQUID_CONTINUUM, else skip."""
    path = os.environ.get("LIQUID_CONTINUUM")
    if not path:
        pytest.skip("LIQUID_CONTINUUM not set (CTest sets it to the built liquid-continuum)")
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        pytest.fail("LIQUID_CONTINUUM=%s is not an executable" % path)
    return path


@pytest.fixture(scope="session")
def linear_run(tmp_path_factory):
    """A synthetic linear-cell run (gzip, one file per snapshot) and its facts."""
    d = tmp_path_factory.mktemp("linear_run")
    return synthetic.make_linear_run(str(d), per_file=True, gz=True)


@pytest.fixture(scope="session")
def linear_run_binned(tmp_path_factory):
    """The same with every grain at the erf velocity of its bin centre: the binned velocity
    field is known exactly (tests of binning and band fits)."""
    d = tmp_path_factory.mktemp("linear_run_binned")
    return synthetic.make_linear_run(str(d), synthetic.LinearSpec(exact_velocity=False), per_file=True, gz=True)


def run_script(name, *args, cwd=None):
    """Run post/<name> with the system python; return CompletedProcess."""
    return subprocess.run([sys.executable, os.path.join(POST, name)] + [str(a) for a in args],
                          capture_output=True, text=True, cwd=cwd)


def write_dump(path, snapshots, kind="atoms", boundary="pp pp ff", box=((0, 1), (0, 1), (0, 1))):
    """Write snapshots [(step, header names, rows array)] as a text dump."""
    with open(path, "w") as fh:
        for step, names, rows in snapshots:
            rows = np.atleast_2d(np.asarray(rows, float)) if len(rows) else np.zeros((0, len(names)))
            fh.write("ITEM: TIMESTEP\n%d\n" % step)
            fh.write("ITEM: NUMBER OF %s\n%d\n" % ("ATOMS" if kind == "atoms" else "ENTRIES", len(rows)))
            fh.write("ITEM: BOX BOUNDS %s\n" % boundary)
            for lo, hi in box:
                fh.write("%r %r\n" % (float(lo), float(hi)))
            fh.write("ITEM: %s %s\n" % ("ATOMS" if kind == "atoms" else "ENTRIES", " ".join(names)))
            for r in rows:
                fh.write(" ".join(repr(float(v)) for v in r) + "\n")
