"""c_intervals.py: C fitted over successive intervals of the shear. On a synthetic run made
with one C, every interval must give that C back (the tool adds nothing of its own), and the
intervals must be cut at the run's snapshots as documented."""

import json

import pytest

import c_intervals
import synthetic
from conftest import run_script
from postutil import read_csv


def test_every_interval_of_a_constant_c_run_gives_that_c(tmp_path, solver_binary):
    """A run made with C = 0.0675 mm^2 over 2 m (13 snapshots; depletion 39 % at the end): the
    two 1 m intervals, each solved from its own first snapshot, give C within 12 % of it and
    of each other (measured: 0.0717 and 0.0710, 6 % above the generator as the whole-run
    fit), and the table has both definitions."""
    spec = synthetic.LinearSpec(seed=11, bin_a=1.25e-3, grains_per_bin=4, bridges_per_bin=6,
                                width0=4e-3, width1=3e-3, n_snapshots=13, total_steps=100000)
    run = tmp_path / "run"
    synthetic.make_linear_run(str(run), spec)
    shear = spec.total_steps * spec.dt * spec.wall_speed  # 2 m
    csv = tmp_path / "ci.csv"
    p = run_script("c_intervals.py", str(run), "--every", "%g" % (shear / 2), "--windows-per-interval", "4",
                   "--csv", str(csv), "--", "--solver", solver_binary)
    assert p.returncode == 0, p.stderr
    print(p.stdout)
    t = read_csv(str(csv))
    assert list(t["shear_from"]) == pytest.approx([0.0, shear / 2])
    for c in t["C_liquid"]:
        assert c == pytest.approx(0.0675, rel=0.12)
    assert t["C_liquid"][1] / t["C_liquid"][0] == pytest.approx(1.0, abs=0.12)
    assert all(r < 1.0 for r in t["res_liquid"])
    # each interval's own pipeline output, solved from the interval's first snapshot
    s = json.loads((run / "post_intervals" / ("%g_%g" % (shear / 2, shear)) / "summary.json").read_text())
    assert s["windows"][0]["steps"] == [6 * 100000 // 12, 6 * 100000 // 12]


def test_intervals_are_cut_at_the_snapshots():
    rs = {"first_shear_step": 100, "shear_per_step": 0.01}
    steps = [100 + 10 * k for k in range(21)]  # 0 .. 2.0 m every 0.1 m
    assert c_intervals.intervals(rs, steps, 0.5) == [(0.0, 0.5), (0.5, 1.0), (1.0, 1.5), (1.5, 2.0)]
    # a last dump one spacing short of the end still closes the last interval
    assert c_intervals.intervals(rs, steps[:-1], 1.0) == [(0.0, 1.0), (1.0, 2.0)]
    w = c_intervals.interval_windows(steps, rs, 0.5, 1.0, 3)
    assert w.split(",")[0] == "150:150"  # the interval's first snapshot alone
    assert c_intervals.interval_windows(steps, rs, 0.5, 0.6, 3) is None  # 2 snapshots only


def test_a_run_without_first_shear_step_is_refused(tmp_path):
    run = tmp_path / "r"
    run.mkdir()
    (run / "run.json").write_text(json.dumps({"geometry": "linear"}))
    p = run_script("c_intervals.py", str(run), "--every", "1")
    assert p.returncode != 0 and "first_shear_step" in p.stderr


def test_c_intervals_figure_gives_the_runs_mean_and_sd(tmp_path):
    """figures.py c-intervals: per interval the mean and sd over the runs' CSVs (a run
    without an interval does not count there)."""
    from postutil import write_csv
    import numpy as np
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    write_csv(str(a), {"shear_from": np.array([0.0, 2.0]), "shear_to": np.array([2.0, 4.0]),
                       "C_liquid": np.array([0.15, 0.07]), "C_qb": np.array([0.11, 0.05])})
    write_csv(str(b), {"shear_from": np.array([0.0]), "shear_to": np.array([2.0]),
                       "C_liquid": np.array([0.13]), "C_qb": np.array([0.09])})
    drawn = tmp_path / "drawn.csv"
    p = run_script("figures.py", "c-intervals", "--csv", str(a), str(b), "--out", str(tmp_path / "ci.png"),
                   "--table-out", str(drawn))
    assert p.returncode == 0, p.stderr
    t = read_csv(str(drawn))
    assert list(t["C_liquid"]) == pytest.approx([0.14, 0.07])
    assert t["C_qb_sd"][0] == pytest.approx(np.std([0.11, 0.09], ddof=1))
    assert list(t["C_liquid_runs"]) == [2, 1]
    assert (tmp_path / "ci.png").stat().st_size > 10000


def test_cost_range_interpolates_the_residual_in_log_c(tmp_path):
    """The C range where the residual stays within 5 % of its minimum: a parabola in log C
    with its minimum 0.5 at C = 0.1 mm^2 and r = 0.5 + 0.5 u^2 (u = log10(C / 0.1)) crosses
    0.525 at u = +-sqrt(0.05); a profile that never rises enough ends at its edge."""
    import numpy as np
    from postutil import write_csv
    c = np.logspace(-3, 1, 33)
    u = np.log10(c / 0.1)
    p = tmp_path / "cost.csv"
    write_csv(str(p), {"C_mm2": c, "relative_rms_residual": 0.5 + 0.5 * u * u})
    lo, hi = c_intervals.cost_range(str(p), 0.05)
    w = np.sqrt(0.05)
    assert lo == pytest.approx(0.1 * 10 ** -w, rel=0.03) and hi == pytest.approx(0.1 * 10 ** w, rel=0.03)
    write_csv(str(p), {"C_mm2": c, "relative_rms_residual": np.where(c < 0.1, 0.5, 0.5 + 0.5 * u * u)})
    assert c_intervals.cost_range(str(p), 0.05)[0] == pytest.approx(1e-3)
    assert c_intervals.cost_range(None, 0.05) == (None, None)


def test_bad_interval_options_are_refused(tmp_path):
    for opts, word in ((["--windows-per-interval", "1"], "at least 2"), (["--tolerance", "-0.1"], "negative")):
        p = run_script("c_intervals.py", str(tmp_path), "--every", "1", *opts)
        assert p.returncode != 0 and word in p.stderr, p.stderr
