"""runs/keep.sh and runs/restore.sh: a sweep that spans sittings keeps its finished runs'
results (not their dumps) in runs/, and a later sitting on a fresh machine restores them.
The restored folders must give the same rate table (post/deborah.py table) and, for the
reference, the same plan of mu (deborah.py mu: network, band, stiffness of the last
bridges dump) as the originals; unfinished runs are refused (they are runs/pack.sh's)."""

import gzip
import os
import shutil
import subprocess

import pytest

from conftest import REPO, run_script
from test_deborah import make_run, stub  # noqa: F401  (stub: a fixture)

KEEP = os.path.join(REPO, "runs", "keep.sh")
RESTORE = os.path.join(REPO, "runs", "restore.sh")


def _sh(script, *args, root):
    return subprocess.run(["bash", script] + [str(a) for a in args], capture_output=True, text=True,
                          timeout=60, env={"PATH": "/usr/bin:/bin", "RUNS_ROOT": str(root)})


def _finished(d, extra_step=100):
    """make_run's folder as a finished run: its final restart, a packing, a second snapshot."""
    for f, text in (("split_bottom_linear.restart", "final"), ("packed.restart", "the packing")):
        with open(os.path.join(d, f), "w") as fh:
            fh.write(text)
    for kind in ("atoms", "bridges"):
        shutil.copy(os.path.join(d, "%s.200.dump" % kind), os.path.join(d, "%s.%d.dump" % (kind, extra_step)))
    return d


def _sweep(out):
    runs = {"m2_mu0": make_run(str(out / "m2_mu0"), mu=0.0, depletion=0.45, ratios=(0.55, 0.9)),
            "m1": make_run(str(out / "m1"), mu=0.0, model="suction", depletion=0.05, ratios=(0.92, 0.9)),
            "de_1": make_run(str(out / "de_1"), mu=2e-14, depletion=0.30, ratios=(0.70, 0.9)),
            "de_10": make_run(str(out / "de_10"), mu=2e-15, depletion=0.42, ratios=(0.60, 0.9))}
    for d in runs.values():
        _finished(d)
    return runs


def _table(dirs, ref, calc, csv):
    p = run_script("deborah.py", "table", *dirs, "--reference", ref, "--calc", calc, "--csv", csv)
    assert p.returncode == 0, p.stderr
    return open(csv).read()


def test_kept_sweep_restores_to_the_same_table_and_plan(tmp_path, stub):  # noqa: F811
    runs = _sweep(tmp_path / "out")
    root = tmp_path / "runs"
    for name, d in runs.items():
        opts = ["--reference"] if name == "m2_mu0" else []
        p = _sh(KEEP, *opts, d, "rate/" + name, root=root)
        assert p.returncode == 0, p.stderr
    kept = root / "rate"
    # results, not dumps: one atoms dump per run, the reference also its last atoms and bridges
    assert sorted(os.listdir(kept / "de_1")) == ["KEPT", "atoms.100.dump.gz", "liquid.txt.gz", "post", "run.json"]
    assert sorted(f for f in os.listdir(kept / "m2_mu0") if "dump" in f) == [
        "atoms.100.dump.gz", "atoms.200.dump.gz", "bridges.200.dump.gz"]
    assert gzip.open(kept / "m2_mu0" / "packed.restart.gz").read() == b"the packing"
    assert "/" not in (kept / "de_1" / "KEPT").read_text().split(" from ")[1].split(" ")[0]

    p = _sh(RESTORE, "rate", tmp_path / "restored", root=root)
    assert p.returncode == 0, p.stderr
    back = tmp_path / "restored"
    assert sorted(os.listdir(back)) == sorted(runs)
    assert (back / "m2_mu0" / "packed.restart").read_text() == "the packing"
    assert not list(back.rglob("*.gz"))
    order = ["m2_mu0", "m1", "de_1", "de_10"]
    a = _table([runs[n] for n in order], runs["m2_mu0"], stub, tmp_path / "a.csv")
    b = _table([str(back / n) for n in order], str(back / "m2_mu0"), stub, tmp_path / "b.csv")
    assert a == b
    plan = [run_script("deborah.py", "mu", d, "--calc", stub, "--de", "0.1,1,10", "--plain").stdout
            for d in (runs["m2_mu0"], str(back / "m2_mu0"))]
    assert plan[0] and plan[0] == plan[1]


def test_keep_refuses_an_unfinished_run(tmp_path):
    d = make_run(str(tmp_path / "running"))
    p = _sh(KEEP, d, "x", root=tmp_path / "runs")
    assert p.returncode == 2 and "ERROR" in p.stderr and "runs/pack.sh" in p.stderr, p.stderr
    assert not (tmp_path / "runs" / "x").exists()
    _finished(d)
    os.remove(os.path.join(d, "post", "summary.json"))
    p = _sh(KEEP, d, "x", root=tmp_path / "runs")
    assert p.returncode == 2 and "post/summary.json" in p.stderr, p.stderr


def test_restore_of_a_packed_run_and_of_a_run_going_on(tmp_path):
    packed = tmp_path / "runs" / "one"
    packed.mkdir(parents=True)
    (packed / "run.json").write_text("{}")
    with gzip.open(packed / "shear.restart.gz", "wb") as fh:
        fh.write(b"restart")
    p = _sh(RESTORE, "one", tmp_path / "here", root=tmp_path / "runs")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "here" / "shear.restart.1").read_bytes() == b"restart"
    # the second time DEST holds the run (which may be going on): left alone
    (tmp_path / "here" / "shear.restart.1").write_bytes(b"newer")
    p = _sh(RESTORE, "one", tmp_path / "here", root=tmp_path / "runs")
    assert p.returncode == 0 and "left as it is" in p.stdout
    assert (tmp_path / "here" / "shear.restart.1").read_bytes() == b"newer"
    p = _sh(RESTORE, "nothing", tmp_path / "there", root=tmp_path / "runs")
    assert p.returncode == 2 and "ERROR" in p.stderr


def test_continue_refuses_a_run_packed_from_a_sweep(tmp_path):
    # a sweep's run is continued by the sweep's command (its variables are the tool's), not
    # by runs/continue.sh, which would run the deck with its defaults
    runs = tmp_path / "runs"
    (runs / "sweep" / "de_1").mkdir(parents=True)
    (runs / "sweep" / "de_1" / "continue.vars").write_text('DECK=split_bottom_linear.in\nVARS=""\n')
    shutil.copy(os.path.join(REPO, "runs", "continue.sh"), runs / "continue.sh")
    p = subprocess.run(["bash", str(runs / "continue.sh"), "sweep/de_1", str(tmp_path / "d")],
                       capture_output=True, text=True, timeout=60, env={"PATH": "/usr/bin:/bin"})
    assert p.returncode == 2 and "packed from a sweep" in p.stderr, p.stderr
    assert not (tmp_path / "d").exists()
