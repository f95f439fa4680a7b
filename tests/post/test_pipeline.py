"""End-to-end pipeline on tiny synthetic runs, log parsing, depletion definition."""

import json
import math
import os

import numpy as np
import pytest

import pipeline
import shear_band
import synthetic
from conftest import run_script
from postutil import read_csv


def test_linear_pipeline_end_to_end(tmp_path, linear_run, solver_binary):
    """Synthetic run made with C = 0.0675 mm^2: the pipeline gives back C (2 %), the log's
    conservation numbers, a depleted band centre and all the outputs."""
    run_dir = os.path.dirname(linear_run["atoms"])
    out = tmp_path / "post"
    p = run_script("pipeline.py", run_dir, "--geometry", "linear", "--out", out, "--solver", solver_binary)
    assert p.returncode == 0, p.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["continuum"]["C_mm2"] == pytest.approx(0.0675, rel=0.02)
    assert s["continuum"]["solver"] == solver_binary
    assert s["dt"] == pytest.approx(2e-4)
    cons = s["conservation"]
    assert cons["fix_id"] == "liquid" and cons["rows"] == 12
    assert cons["max_abs_relative_change"] == pytest.approx(2.5e-15, rel=1e-12)
    assert cons["final_relative_change"] == pytest.approx(2.5e-15, rel=1e-12)
    # the band centre is depleted, the initial window much less so
    assert 0.3 < s["depletion"]["value"] < 0.9
    assert s["depletion"]["initial_window_value"] < 0.5 * s["depletion"]["value"]
    assert len(s["depletion"]["per_height"]) == 7  # z = 3.5 ... 9.5 mm
    for name in ("bins.csv", "bins.png", "band.csv", "band.png", "continuum.csv", "continuum.json",
                 "fig4.png", "fig2b.png"):
        assert (out / name).stat().st_size > 100, name
    assert "C = 0.06" in p.stdout and "depletion" in p.stdout and "f_liquid" in p.stdout
    # the solution at the paper's C (the data's C) matches the data to round-off, far better
    # than no transport at all
    cmp_ = s["continuum_compare"]
    assert cmp_["C_mm2"] == pytest.approx(0.0675)
    assert cmp_["relative_rms_residual"] < 1e-6
    assert cmp_["rms_residual"] < 1e-4 * cmp_["rms_residual_no_transport"]
    assert (out / "fig4_C0.0675.png").stat().st_size > 100
    assert "continuum at C = 0.0675 mm^2" in p.stdout


def test_pipeline_python_solver_other_fix_id_single_gz_file(tmp_path):
    """Multi-snapshot gzip dumps, fix ID 'wet', no compiled solver: same C within 2 %."""
    info = synthetic.make_linear_run(str(tmp_path / "run"), synthetic.LinearSpec(seed=4), per_file=False,
                                     gz=True, fix_id="wet")
    assert info["atoms"].endswith("atoms.dump.gz")
    args = pipeline.build_parser().parse_args([str(tmp_path / "run"), "--geometry", "linear",
                                               "--python-solver", "--liquid-fix", "wet", "--no-figures"])
    s = pipeline.run_pipeline(args)
    assert s["continuum"]["C_mm2"] == pytest.approx(0.0675, rel=0.02)
    assert s["conservation"]["fix_id"] == "wet"
    assert "Python solver" in " ".join(s["notes"])
    text = pipeline.format_summary(s)
    assert "f_wet" in text and "C = " in text


def test_circular_pipeline_end_to_end(tmp_path):
    info = synthetic.make_circular_run(str(tmp_path / "run"))
    args = pipeline.build_parser().parse_args([str(tmp_path / "run"), "--geometry", "circular",
                                               "--bin-width-mm", "4", "--n-windows", "3", "--dt", "1e-4",
                                               "--sector-angle", "0.0873", "--python-solver"])
    s = pipeline.run_pipeline(args)
    spec = info["spec"]
    band = s["band"]
    assert band["heights_fitted"] == 15
    # omega falls across the band: amplitude -Omega, centre at R_c = 150 mm
    assert band["amplitude"] == pytest.approx(-spec["omega"], rel=0.05)
    assert band["surface_centre"] == pytest.approx(0.150, abs=1e-3)
    assert "law_surface_centre" in band
    assert s["conservation"] is None and any("no log" in n for n in s["notes"])
    assert s["depletion"]["value"] > 0.2  # the generator's dip of 50 %
    for name in ("fig3.png", "fig3.csv", "fig2b.png", "continuum.csv"):
        assert os.path.getsize(os.path.join(str(tmp_path / "run" / "post"), name)) > 100


def test_read_thermo_with_several_runs_and_warnings(tmp_path):
    log = tmp_path / "log"
    log.write_text(
        "LIGGGHTS (3.8.0)\ntimestep 1e-6\nStep Atoms f_fl[1] f_fl[7]\n0 10 2.0 0\n"
        "WARNING: something\n100 10 2.0 1e-16\nLoop time of 1 on 1 procs\n"
        "timestep 5e-7\nStep Atoms KinEng f_fl[1] f_fl[7]\n100 10 0.1 2.0 1e-16\n200 10 0.1 2.0000000001 -4e-14\n"
        "Loop time of 2 on 1 procs\n")
    blocks = pipeline.read_thermo_blocks(str(log))
    assert [b[1].shape for b in blocks] == [(2, 4), (2, 5)]
    c = pipeline.liquid_conservation(str(log))
    assert c["fix_id"] == "fl" and c["rows"] == 4
    assert c["max_abs_relative_change"] == 4e-14 and c["final_relative_change"] == -4e-14
    assert c["relative_change_total"] == pytest.approx(5e-11, rel=1e-6)
    assert pipeline.timestep_from_log(str(log)) == 5e-7
    with pytest.raises(pipeline.PostError, match="no thermo block has the columns f_liquid"):
        pipeline.liquid_conservation(str(log), "liquid")
    log.write_text("Step Atoms\n0 1\n")
    with pytest.raises(pipeline.PostError, match="give --liquid-fix"):
        pipeline.liquid_conservation(str(log))


def test_depletion_definition():
    """Q = 1 - d exp(-((x - xc)/W)^2) sampled finely: ratio = Q(xc) / Q(xc +- 2W) = (1 - d)/(1 - d e^-4)."""
    x = np.linspace(0, 0.05, 201)
    d, xc, w = 0.4, 0.026, 0.004
    rows = {"z": np.repeat([0.004, 0.006], len(x)), "x": np.tile(x, 2),
            "bridge_volume_mean": np.tile(1 - d * np.exp(-((x - xc) / w) ** 2), 2)}
    fits = [shear_band.BandFit(a_c=xc, width=w, ok=True)] * 2
    value, per_z = pipeline.depletion(rows, [0.004, 0.006], fits, "linear", 0.005)
    assert len(per_z) == 1 and per_z[0][0] == 0.006
    expected = 1 - (1 - d) / (1 - d * math.exp(-4))
    assert value == pytest.approx(expected, rel=1e-4)


def test_pipeline_errors(tmp_path):
    p = run_script("pipeline.py", tmp_path / "nothing", "--geometry", "linear")
    assert p.returncode == 1 and "not a folder" in p.stderr
    (tmp_path / "empty").mkdir()
    p = run_script("pipeline.py", tmp_path / "empty", "--geometry", "linear")
    assert p.returncode == 1 and "no atoms" in p.stderr


def test_fit_uses_the_conserved_bridge_liquid_when_bridges_multiply(tmp_path):
    """In the second half of the run 3 bridges per bin share the liquid of 2: Q_b falls by a third
    everywhere, the bridge liquid per volume still follows the continuum equation with
    C = 0.0675 mm^2. The default fit (bridge_liquid_content) recovers C; a fit of Q_b cannot
    follow a global fall with a conservative equation: its relative residual is many times larger."""
    spec = synthetic.LinearSpec(seed=5, bridges_per_bin_late=3)
    synthetic.make_linear_run(str(tmp_path / "run"), spec)
    base = [str(tmp_path / "run"), "--geometry", "linear", "--python-solver", "--no-figures"]
    s = pipeline.run_pipeline(pipeline.build_parser().parse_args(base + ["--out", str(tmp_path / "a")]))
    assert s["continuum"]["quantity"] == "bridge_liquid_content"
    assert s["continuum"]["C_mm2"] == pytest.approx(0.0675, rel=0.02)
    table = read_csv(str(tmp_path / "a" / "bins.csv"))
    w = table["window"].astype(int)
    qb = table["bridge_volume_mean"]
    assert np.nanmean(qb[w == w.max()]) / np.nanmean(qb[w == w.min()]) == pytest.approx(2 / 3, rel=0.02)
    s_qb = pipeline.run_pipeline(pipeline.build_parser().parse_args(
        base + ["--out", str(tmp_path / "b"), "--fit-quantity", "bridge_volume_mean"]))
    bin_volume = spec.bin_a * spec.bin_z * spec.ly
    rel_liquid = s["continuum"]["rms_residual"] / (spec.q0 * spec.bridges_per_bin / bin_volume)
    rel_qb = s_qb["continuum"]["rms_residual"] / spec.q0
    assert rel_qb > 5 * rel_liquid, (rel_qb, rel_liquid)


def test_initial_snapshot_window(tmp_path, linear_run):
    """--initial-snapshot: the first window is the first snapshot alone (t = 0), the other 11
    snapshots make 3 windows; C is still the generator's."""
    run_dir = os.path.dirname(linear_run["atoms"])
    args = pipeline.build_parser().parse_args([run_dir, "--geometry", "linear", "--python-solver", "--no-figures",
                                               "--initial-snapshot", "--out", str(tmp_path / "post")])
    s = pipeline.run_pipeline(args)
    w = s["windows"]
    assert [x["snapshots"] for x in w] == [1, 4, 4, 3]
    assert w[0]["steps"] == [linear_run["steps"][0]] * 2
    assert s["continuum"]["C_mm2"] == pytest.approx(0.0675, rel=0.02)
    assert pipeline.initial_snapshot_windows([0, 10, 20, 30, 40], 3) == "0:0,10:20,30:40"
    with pytest.raises(pipeline.PostError):
        pipeline.initial_snapshot_windows([0, 10], 3)


def test_fit_all_windows(tmp_path, linear_run, solver_binary):
    """--fit-all-windows: C fitted to the 3 later windows at once is the generator's (2 %); each
    window's residual is far below its no-transport residual; the C++ solver draws the lines."""
    run_dir = os.path.dirname(linear_run["atoms"])
    out = tmp_path / "post"
    p = run_script("pipeline.py", run_dir, "--geometry", "linear", "--fit-all-windows", "--initial-snapshot",
                   "--no-figures", "--out", out, "--solver", solver_binary)
    assert p.returncode == 0, p.stderr
    c = json.loads((out / "summary.json").read_text())["continuum"]
    assert c["fit"] == "all windows" and c["solver"] == solver_binary
    assert c["C_mm2"] == pytest.approx(0.0675, rel=0.02)
    assert [w["window"] for w in c["per_window"]] == [1, 2, 3]
    for w in c["per_window"]:
        assert w["rms_residual"] < 0.05 * w["rms_residual_no_transport"]
