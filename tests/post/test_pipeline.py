"""End-to-end pipeline on tiny synthetic runs, run.json, the fix's liquid file, depletion."""

import json
import math
import os

import numpy as np
import pytest

import pipeline
import runinfo
import shear_band
import synthetic
from conftest import run_script
from postutil import read_csv


def test_linear_pipeline_end_to_end(tmp_path, linear_run, solver_binary):
    """Synthetic run made with C = 0.0675 mm^2 and described by its run.json (no options):
    the pipeline gives back C (6 %) for the bridge liquid per volume and for Q_b (the same here,
    the bridge number is constant), the log's conservation numbers, a depleted band centre,
    the cost profile, C(z) and all the outputs."""
    run_dir = os.path.dirname(linear_run["atoms"])
    out = tmp_path / "post"
    p = run_script("pipeline.py", run_dir, "--out", out, "--solver", solver_binary)
    assert p.returncode == 0, p.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["geometry"] == "linear" and s["slit"] == pytest.approx(0.025)
    assert s["continuum"]["C_mm2"] == pytest.approx(0.0675, rel=0.06)
    assert s["continuum"]["solver"] == solver_binary
    byq = s["continuum_by_quantity"]
    assert set(byq) == {"bridge_liquid_content", "bridge_volume_mean"}
    assert byq["bridge_volume_mean"]["C_mm2"] == pytest.approx(0.0675, rel=0.06)
    assert s["dt"] == pytest.approx(2e-4)
    # the first window is the snapshot at t = 0, the rest split into 4
    assert [w["snapshots"] for w in s["windows"]] == [1, 3, 3, 3, 2]
    assert s["windows"][-1]["shear_text"] == "1.82-2 m of shear"
    cons = s["conservation"]
    assert cons["fix_id"] == "liquid" and cons["rows"] == 12
    assert cons["max_abs_relative_change"] == pytest.approx(2.5e-15, rel=1e-12)
    # the band centre is depleted, the initial window not
    assert 0.3 < s["depletion"]["value"] < 0.9
    assert abs(s["depletion"]["initial_window_value"]) < 0.05
    for name in ("bins.csv", "bins.png", "band.csv", "band.png", "continuum.csv", "continuum.json",
                 "cost_bridge_liquid_content.csv", "cost_bridge_volume_mean.csv", "cost.png",
                 "c_of_z_bridge_liquid_content.csv", "c_of_z.png", "trend.csv", "trend.png",
                 "fig4.png", "fig4_Qb.png", "fig2b.png", "fig4_C0.0675.png"):
        assert (out / name).stat().st_size > 100, name
    assert "C fitted to Q_b" in p.stdout and "C fitted to bridge liquid per volume" in p.stdout
    assert "mm^2" in p.stdout and "depletion" in p.stdout and "f_liquid" in p.stdout
    # C(z): every row above 3 mm, each near the generator's C
    cz = s["c_of_z"]
    assert [round(z * 1e3, 1) for z in cz["z"]] == [3.5, 4.5, 5.5, 6.5, 7.5, 8.5, 9.5]
    assert np.median(cz["C_mm2"]) == pytest.approx(0.0675, rel=0.15)
    # the fit compared at z >= 3 mm only
    assert s["continuum"]["target_cells"] == 4 * 20 * 7
    cmp_ = s["continuum_compare"]
    assert cmp_["residual_over_no_transport"] < 0.5
    # depletion by window: made with one C, the continuum at the fitted C follows the simulation;
    # run on at the last rate it depletes further, towards its steady state
    dep = read_csv(out / "depletion.csv")
    win = dep["window"] >= 0
    assert list(dep["window"][win]) == [0, 1, 2, 3, 4]
    assert dep["continuum"][0] == dep["simulation"][0]
    assert np.max(np.abs(dep["continuum"][win] - dep["simulation"][win])) < 0.03
    assert dep["simulation"][4] > 0.3
    held = dep["continuum"][dep["window"] == -1]
    steady = dep["continuum"][dep["window"] == -2][0]
    assert dep["simulation"][4] < held[0] < held[1] < steady < 1.0
    last_mid = 0.5 * (dep["shear_from"][4] + dep["shear_to"][4])  # the fit's time, from the snapshot at rest
    assert dep["shear_to"][dep["window"] == -1] == pytest.approx([2 * last_mid, 4 * last_mid], rel=1e-6)
    assert (out / "depletion.png").stat().st_size > 100
    assert "depletion by window" in p.stdout and "steady state" in p.stdout


def _c_of(run, out, solver, *opts):
    s = pipeline.run_pipeline(pipeline.build_parser().parse_args(
        [str(run), "--no-figures", "--no-c-of-z", "--solver", solver, "--out", str(out)] + list(opts)))
    return s["continuum"]["C_mm2"]


def test_c_from_the_erf_band_does_not_depend_on_the_bin_size_or_the_grains_rattling(tmp_path, solver_binary):
    """As below, |gamma_dot| from the erf band fitted to the 1.25 mm velocity bins (the
    default): C from 1.25 and 2.5 mm bins agrees within 6 % and with the generator's within
    9 % (measured 6 %). With a noise of 5 % of V on each grain's velocity (the rattling
    measured in the paper's sector at its fast setting; 1.7 % in the linear cell) C stays
    within 10 % of the generator's (measured 7 %), while from the bins' differences it
    collapses below a fifth of it (measured 0.0014 mm^2: their noise floor outside the band
    draws liquid to the quieter bins, which the fit can only avoid with C -> 0)."""
    spec = synthetic.LinearSpec(seed=7, bin_a=1.25e-3, grains_per_bin=4, bridges_per_bin=6,
                                width0=4e-3, width1=3e-3, n_snapshots=9)
    synthetic.make_linear_run(str(tmp_path / "run"), spec)
    c125 = _c_of(tmp_path / "run", tmp_path / "p125", solver_binary, "--bin-width-mm", "1.25")
    c25 = _c_of(tmp_path / "run", tmp_path / "p25", solver_binary)
    assert c25 / c125 == pytest.approx(1.0, abs=0.06), (c25, c125)
    assert c25 == pytest.approx(0.0675, rel=0.09) and c125 == pytest.approx(0.0675, rel=0.09), (c25, c125)
    spec.velocity_noise = 0.05
    synthetic.make_linear_run(str(tmp_path / "noisy"), spec)
    assert _c_of(tmp_path / "noisy", tmp_path / "n_erf", solver_binary) == pytest.approx(0.0675, rel=0.10)
    assert _c_of(tmp_path / "noisy", tmp_path / "n_bins", solver_binary, "--rate-from", "bins") < 0.2 * 0.0675


def test_pooled_velocities_give_back_c_where_the_rattling_hides_each_snapshots_band(tmp_path, solver_binary):
    """A slow run's symptom (doc/results/fig3_level.md, section 5): each grain's velocity carries
    a rattling noise of the drive's size (sd = V, where the band's flow is the erf profile of
    LinearSpec), every snapshot its own window. From each window's own velocities the fitted C
    collapses (measured 0.0011 mm^2 at 0.99 of the no-transport residual: the noisy bands put
    the rate where the liquid did not move); with --rate-average pooled every window takes the
    band of all 8 sheared snapshots pooled (also those between the windows given; the state
    at rest left out), whose noise is sqrt(8) times smaller, and C comes back within 10 % of
    the generator's (measured 0.064 mm^2), the band's centre within 1.5 mm of the slit (measured
    24.0 mm for 25 mm). At a third of that noise both give C (measured 0.075 and 0.071 mm^2)."""
    spec = synthetic.LinearSpec(seed=7, bin_a=1.25e-3, grains_per_bin=4, bridges_per_bin=6,
                                width0=4e-3, width1=3e-3, n_snapshots=9, velocity_noise=1.0)
    synthetic.make_linear_run(str(tmp_path / "run"), spec)
    steps = spec.steps()
    every_snapshot = ["--n-windows", str(len(steps))]
    c_own = _c_of(tmp_path / "run", tmp_path / "own", solver_binary, *every_snapshot)
    assert c_own < 0.2 * 0.0675, c_own
    c_pooled = _c_of(tmp_path / "run", tmp_path / "pooled", solver_binary, "--rate-average", "pooled", *every_snapshot)
    assert c_pooled == pytest.approx(0.0675, rel=0.10), (c_own, c_pooled)
    s = json.loads((tmp_path / "pooled" / "summary.json").read_text())
    assert s["rate_average"] == "pooled"
    assert s["rate_pooled"]["snapshots"] == len(steps) - 1          # the state at rest left out
    assert s["rate_pooled"]["steps"] == [int(steps[1]), int(steps[-1])]
    assert s["rate_pooled"]["band_field"]["params"][0] == pytest.approx(spec.x_c, abs=1.5e-3)
    # two windows given, the pool still holds every sheared snapshot from the first to the last
    two = "%d:%d,%d:%d" % (steps[0], steps[0], steps[-1], steps[-1])
    _c_of(tmp_path / "run", tmp_path / "two", solver_binary, "--rate-average", "pooled", "--windows", two)
    s2 = json.loads((tmp_path / "two" / "summary.json").read_text())
    assert s2["rate_pooled"]["snapshots"] == len(steps) - 1
    bins = read_csv(tmp_path / "two" / "bins.csv")  # every window holds the pooled rate
    g0, g1 = (bins["gamma_dot"][bins["window"] == w] for w in (0, 1))
    ok = np.isfinite(g0) & np.isfinite(g1)
    assert ok.sum() > 100 and np.allclose(g0[ok], g1[ok])


def test_c_does_not_depend_on_the_bin_size(tmp_path, solver_binary):
    """Grains at the erf velocity of their own position, Q made on a grid 8 x finer with the
    exact rate (W = 4..7 mm, as in the linear cell). With |gamma_dot| from the differences of
    1.25 mm velocity bins (--rate-from bins), C from 1.25 and 2.5 mm bins agrees within 6 % (measured:
    5 %, what is left comes from binning Q itself) and with the generator's (6 %); from the
    2.5 mm bins' own velocity differences (the old rate) C comes out a further 5 % or more
    higher, its difference to the 1.25 mm bins more than twice as large (measured: 7 % more,
    12 % over the 1.25 mm bins): the coarse central difference smooths the band's peak."""
    spec = synthetic.LinearSpec(seed=7, bin_a=1.25e-3, grains_per_bin=4, bridges_per_bin=6,
                                width0=4e-3, width1=3e-3, n_snapshots=9)
    synthetic.make_linear_run(str(tmp_path / "run"), spec)
    C = {}
    for bw, rate_bin in (("1.25", "1.25"), ("2.5", "1.25"), ("2.5", "2.5")):
        s = pipeline.run_pipeline(pipeline.build_parser().parse_args(
            [str(tmp_path / "run"), "--no-figures", "--no-c-of-z", "--bin-width-mm", bw, "--rate-bin-mm", rate_bin,
             "--rate-from", "bins",
             "--solver", solver_binary, "--out", str(tmp_path / ("p%s_%s" % (bw, rate_bin)))]))
        C[bw, rate_bin] = s["continuum"]["C_mm2"]
    assert C["2.5", "1.25"] / C["1.25", "1.25"] == pytest.approx(1.0, abs=0.06), C
    for k in (("1.25", "1.25"), ("2.5", "1.25")):
        assert C[k] == pytest.approx(0.0675, rel=0.06), C
    ref = C["1.25", "1.25"]
    assert C["2.5", "2.5"] > 1.05 * C["2.5", "1.25"], C
    assert C["2.5", "2.5"] / ref - 1 > 2 * abs(C["2.5", "1.25"] / ref - 1), C


def test_run_json_gives_the_slit_and_options_override(tmp_path, solver_binary):
    """The slit of run.json (here 20 mm, like the reduced ring's R_s) is the band's reference
    and fig2b's line; --slit-mm overrides it; no run.json: the cell default and a note."""
    spec = synthetic.LinearSpec(seed=3, x_c=0.020, n_snapshots=5)
    info = synthetic.make_linear_run(str(tmp_path / "run"), spec)
    base = [str(tmp_path / "run"), "--no-figures", "--no-c-of-z", "--solver", solver_binary]
    s = pipeline.run_pipeline(pipeline.build_parser().parse_args(base + ["--out", str(tmp_path / "a")]))
    assert s["slit"] == pytest.approx(0.020) and s["band"]["slit"] == pytest.approx(0.020)
    assert s["band"]["surface_centre"] == pytest.approx(0.020, abs=1e-3)
    assert s["trend"]["band"] == [pytest.approx((0.015, 0.025))]
    s = pipeline.run_pipeline(pipeline.build_parser().parse_args(base + ["--out", str(tmp_path / "b"),
                                                                          "--slit-mm", "22"]))
    assert s["slit"] == pytest.approx(0.022)
    os.remove(os.path.join(str(tmp_path / "run"), "run.json"))
    with pytest.raises(pipeline.PostError, match="give --geometry"):
        pipeline.run_pipeline(pipeline.build_parser().parse_args(base + ["--out", str(tmp_path / "c")]))
    s = pipeline.run_pipeline(pipeline.build_parser().parse_args(base + ["--out", str(tmp_path / "c"),
                                                                          "--geometry", "linear"]))
    assert s["slit"] == pytest.approx(0.025) and any("no run.json" in n for n in s["notes"])
    assert info["spec"]["x_c"] == 0.020


def test_q_b_and_bridge_liquid_fits_differ_when_bridges_multiply(tmp_path, solver_binary):
    """In the second half of the run 3 bridges per bin share the liquid of 2 (the bridge-count
    transient): Q_b falls by a third everywhere, the bridge liquid per volume still follows
    the continuum equation with C = 0.0675 mm^2. Both fits are reported side by side: the
    liquid fit recovers C (6 %), the Q_b fit explains far less of the change."""
    spec = synthetic.LinearSpec(seed=5, bridges_per_bin=2, bridges_per_bin_late=3)
    synthetic.make_linear_run(str(tmp_path / "run"), spec)
    s = pipeline.run_pipeline(pipeline.build_parser().parse_args(
        [str(tmp_path / "run"), "--no-figures", "--no-c-of-z", "--solver", solver_binary,
         "--out", str(tmp_path / "a")]))
    byq = s["continuum_by_quantity"]
    assert s["continuum"]["quantity"] == "bridge_liquid_content"
    assert byq["bridge_liquid_content"]["C_mm2"] == pytest.approx(0.0675, rel=0.06)
    table = read_csv(str(tmp_path / "a" / "bins.csv"))
    w = table["window"].astype(int)
    qb = table["bridge_volume_mean"]
    assert np.nanmean(qb[w == w.max()]) / np.nanmean(qb[w == w.min()]) == pytest.approx(2 / 3, rel=0.02)
    assert byq["bridge_volume_mean"]["residual_over_no_transport"] > \
        2 * byq["bridge_liquid_content"]["residual_over_no_transport"]


def test_fig4_lines_are_the_continuums_own_prediction(tmp_path, linear_run, solver_binary):
    """fig4 draws the fitted q as Q_b with the initial window's bridge density: changing the
    simulation's Q_b (and bridge count) in the shown window leaves the lines unchanged."""
    import figures
    run_dir = os.path.dirname(linear_run["atoms"])
    out = tmp_path / "post"
    pipeline.run_pipeline(pipeline.build_parser().parse_args(
        [run_dir, "--no-figures", "--no-c-of-z", "--solver", solver_binary, "--out", str(out)]))
    bins = read_csv(str(out / "bins.csv"))
    cont = read_csv(str(out / "continuum.csv"))
    last = int(bins["window"].max())
    m = cont["window"].astype(int) == last
    dens = figures.bridge_density(bins, 0)
    lines = figures.to_bridge_volume(cont["q_end"][m], cont["x"][m], cont["z"][m], dens)
    first = bins["window"].astype(int) == 0
    n0 = {(round(x * 1e7), round(z * 1e7)): nb / v for x, z, nb, v in
          zip(bins["x"][first], bins["z"][first], bins["n_bridges"][first], bins["bin_volume"][first])}
    expect = [q / n0[(round(x * 1e7), round(z * 1e7))] for q, x, z in zip(cont["q_end"][m], cont["x"][m], cont["z"][m])]
    np.testing.assert_allclose(lines, expect, rtol=1e-12)
    # the shown window's own Q_b and bridge count do not enter
    bins2 = {k: v.copy() for k, v in bins.items()}
    lw = bins2["window"].astype(int) == last
    bins2["n_bridges"][lw] *= 3.0
    bins2["bridge_volume_mean"][lw] *= 0.1
    np.testing.assert_array_equal(figures.to_bridge_volume(cont["q_end"][m], cont["x"][m], cont["z"][m],
                                                           figures.bridge_density(bins2, 0)), lines)


# ------------------------------------------------------- the liquid file ---

FIX_FILE_HEADER = ("# step time total_liquid bridge_liquid film_liquid bridges ruptures formations balance "
                   "suction_pressure added removed lost_bridges\n")


def test_fix_file_is_read_by_column_name(tmp_path):
    """The 'file' output of fix liquid/bridge: header '# step time <full names>', extra columns
    after suction_pressure tolerated; a cut last row skipped."""
    path = tmp_path / "liquid.txt"
    rows = [(1000, 0.0, 2.0e-9, 1.9e-9, 1.0e-10, 9800, 0, 0, 0.0, 0.0, 0, 0, 0),
            (2000, 1e-3, 2.0e-9, 1.8e-9, 2.0e-10, 11000, 120, 1320, 3e-16, 0.0, 0, 0, 0),
            (3000, 2e-3, 2.0e-9 * (1 - 4e-16), 1.85e-9, 1.5e-10, 13800, 300, 4300, -4e-16, 0.0, 0, 0, 0)]
    path.write_text(FIX_FILE_HEADER + "".join(" ".join(repr(float(v)) for v in r) + "\n" for r in rows)
                    + "4000 3e-3 2.0e-9\n")
    d = runinfo.read_fix_file(str(path))
    assert list(d["bridges"]) == [9800, 11000, 13800] and list(d["step"]) == [1000, 2000, 3000]
    assert "lost_bridges" in d and "time" in d
    c = runinfo.liquid_conservation(str(path))
    assert c["form"] == "file" and c["rows"] == 3
    assert c["max_abs_relative_change"] == 4e-16 and c["final_relative_change"] == -4e-16
    assert c["relative_change_total"] == pytest.approx(-4e-16, rel=1e-3)
    assert (c["bridges_first"], c["bridges_last"], c["bridges_max"]) == (9800, 13800, 13800)
    # rows before the measured shear (a pre-shear) are left out with from_step
    c = runinfo.liquid_conservation(str(path), from_step=2000)
    assert c["rows"] == 2 and c["bridges_first"] == 11000
    bad = tmp_path / "bad.txt"
    bad.write_text("# step time bridges\n1 0 5\n")
    with pytest.raises(runinfo.PostError, match="no column total_liquid"):
        runinfo.read_fix_file(str(bad))


def test_fix_file_of_a_continued_run_keeps_the_continued_rows(tmp_path):
    """A run stopped at step 3000 after its restart at 2000, continued from that restart:
    the file holds 1000..3000, then (appended) 2000..4000; the continued rows replace the
    earlier ones of the same steps, and the result is one increasing series."""
    path = tmp_path / "liquid.txt"
    def row(step, bridges):
        return "%d %g 2e-9 1.9e-9 1e-10 %d 0 0 0 0 0 0 0\n" % (step, step * 1e-6, bridges)
    path.write_text(FIX_FILE_HEADER + row(1000, 1) + row(2000, 2) + row(3000, 3)
                    + row(2000, 20) + row(3000, 30) + row(4000, 40))
    d = runinfo.read_fix_file(str(path))
    assert list(d["step"]) == [1000, 2000, 3000, 4000]
    assert list(d["bridges"]) == [1, 20, 30, 40]


def test_old_liquid_log_of_fix_print_is_still_read(tmp_path):
    """liquid.log of the older decks (fix print, title 'Step v_shear_disp f_liquid[1..8]',
    a 'timestep' line first)."""
    path = tmp_path / "liquid.log"
    path.write_text("timestep 1e-6\nStep v_shear_disp f_liquid[1] f_liquid[2] f_liquid[3] f_liquid[4] "
                    "f_liquid[5] f_liquid[6] f_liquid[7] f_liquid[8]\n"
                    "100 0 2e-9 2e-9 0 9800 0 0 0 0\n200 1e-4 2e-9 1.9e-9 1e-10 9900 5 105 1e-16 0\n")
    c = runinfo.liquid_conservation(str(path))
    assert c["form"] == "fix print" and c["fix_id"] == "liquid" and c["rows"] == 2
    assert c["max_abs_relative_change"] == 1e-16 and c["bridges_last"] == 9900


def test_liquid_source_of_a_run_folder(tmp_path):
    """runinfo.find_liquid_source: run.json's liquid_file (the decks' liquid.txt), else the
    liquid_log key of older run folders, else liquid.txt, then liquid.log; empty files skipped."""
    find = runinfo.find_liquid_source
    assert find(str(tmp_path), {}) is None
    (tmp_path / "liquid.log").write_text("Step v_shear_disp f_liquid[1]\n")
    assert find(str(tmp_path), {}) == str(tmp_path / "liquid.log")
    (tmp_path / "liquid.txt").write_text("")
    assert find(str(tmp_path), {}) == str(tmp_path / "liquid.log")  # empty: not yet written
    (tmp_path / "liquid.txt").write_text(FIX_FILE_HEADER)
    assert find(str(tmp_path), {}) == str(tmp_path / "liquid.txt")
    (tmp_path / "old.log").write_text("Step v_shear_disp f_liquid[1]\n")
    assert find(str(tmp_path), {"liquid_log": "old.log"}) == str(tmp_path / "old.log")
    (tmp_path / "mine.txt").write_text(FIX_FILE_HEADER)
    assert find(str(tmp_path), {"liquid_file": "mine.txt", "liquid_log": "old.log"}) == str(tmp_path / "mine.txt")
    assert find(str(tmp_path), {"liquid_file": "missing.txt"}) == str(tmp_path / "liquid.txt")


def test_pipeline_takes_the_liquid_file_named_in_run_json(tmp_path, solver_binary):
    """run.json's liquid_file wins over the log (the synthetic log's thermo says 100 bridges)."""
    info = synthetic.make_linear_run(str(tmp_path / "run"), synthetic.LinearSpec(seed=2, n_snapshots=5))
    run = tmp_path / "run"
    (run / "liquid.txt").write_text(FIX_FILE_HEADER + "0 0 1e-9 1e-9 0 9800 0 0 0 0 1 2 3\n"
                                    "100 1 1e-9 1e-9 0 13800 0 0 -2e-16 0 1 2 3\n")
    rs = json.loads((run / "run.json").read_text())
    rs["liquid_file"] = "liquid.txt"
    (run / "run.json").write_text(json.dumps(rs))
    s = pipeline.run_pipeline(pipeline.build_parser().parse_args(
        [str(run), "--no-figures", "--no-c-of-z", "--solver", solver_binary, "--out", str(tmp_path / "p")]))
    c = s["conservation"]
    assert c["form"] == "file" and c["bridges_first"] == 9800 and c["bridges_last"] == 13800
    assert "bridges: 9800 at the start, 13800 at the end" in pipeline.format_summary(s)
    assert info["log"]


def test_pipeline_other_fix_id_single_gz_file(tmp_path, solver_binary):
    """Multi-snapshot gzip dumps, fix ID 'wet' (from run.json): same C within 6 %."""
    info = synthetic.make_linear_run(str(tmp_path / "run"), synthetic.LinearSpec(seed=4), per_file=False,
                                     gz=True, fix_id="wet")
    assert info["atoms"].endswith("atoms.dump.gz")
    args = pipeline.build_parser().parse_args([str(tmp_path / "run"), "--no-figures", "--no-c-of-z",
                                               "--solver", solver_binary])
    s = pipeline.run_pipeline(args)
    assert s["continuum"]["C_mm2"] == pytest.approx(0.0675, rel=0.06)
    assert s["conservation"]["fix_id"] == "wet"
    assert "f_wet" in pipeline.format_summary(s)


def test_circular_pipeline_end_to_end(tmp_path, solver_binary):
    info = synthetic.make_circular_run(str(tmp_path / "run"))
    args = pipeline.build_parser().parse_args([str(tmp_path / "run"), "--geometry", "circular",
                                               "--bin-width-mm", "4", "--n-windows", "3", "--dt", "1e-4",
                                               "--sector-angle", "0.0873", "--solver", solver_binary,
                                               "--no-c-of-z"])
    s = pipeline.run_pipeline(args)
    spec = info["spec"]
    band = s["band"]
    assert band["heights_fitted"] == 15
    # omega falls across the band: amplitude -Omega, centre at R_c = 150 mm
    assert band["amplitude"] == pytest.approx(-spec["omega"], rel=0.05)
    assert band["surface_centre"] == pytest.approx(0.150, abs=1e-3)
    assert "law_surface_centre" in band
    assert s["conservation"] is None and any("no liquid file" in n for n in s["notes"])
    assert s["depletion"]["value"] > 0.2  # the generator's dip of 50 %
    for name in ("fig3.png", "profile.csv", "fig2b.png", "continuum.csv", "trend.csv"):
        assert os.path.getsize(os.path.join(str(tmp_path / "run" / "post"), name)) > 100
    prof = read_csv(os.path.join(str(tmp_path / "run" / "post"), "profile.csv"))
    k = int(np.argmin(prof["content"]))
    assert prof["r"][k] == pytest.approx(0.150, abs=4e-3)
    # the continuum's own Fig. 3 profile at the compared C (0.0675 mm^2 by default): on the
    # simulation's grid, conserving the start's liquid over the profile's rows to a few %
    pred = read_csv(s["outputs"]["profile_compare"])
    np.testing.assert_allclose(pred["distance_from_outer_wall"], prof["distance_from_outer_wall"], rtol=1e-12)
    # and from a uniform start: one Q in every solved cell, the same liquid
    sol = read_csv(os.path.join(str(tmp_path / "run" / "post"), "continuum_C0.0675_uniform.csv"))
    q0 = sol["q0"][np.isfinite(sol["q_end"]) & (sol["q0"] > 0)]
    assert len(q0) > 100 and np.ptp(q0) <= 1e-9 * q0.mean()
    uni = read_csv(s["outputs"]["profile_compare_uniform"])
    np.testing.assert_allclose(uni["distance_from_outer_wall"], prof["distance_from_outer_wall"], rtol=1e-12)
    held = np.isfinite(pred["content"])
    assert held.sum() >= len(held) - 3
    w = pred["r"][held]  # ring areas
    assert np.sum(w * pred["content"][held]) == pytest.approx(np.sum(w * pred["content_initial"][held]),
                                                              rel=0.05)


def test_read_thermo_with_several_runs_and_warnings(tmp_path):
    log = tmp_path / "log"
    log.write_text(
        "LIGGGHTS (3.8.0)\ntimestep 1e-6\nStep Atoms f_fl[1] f_fl[7]\n0 10 2.0 0\n"
        "WARNING: something\n100 10 2.0 1e-16\nLoop time of 1 on 1 procs\n"
        "timestep 5e-7\nStep Atoms KinEng f_fl[1] f_fl[7]\n100 10 0.1 2.0 1e-16\n200 10 0.1 2.0000000001 -4e-14\n"
        "Loop time of 2 on 1 procs\n")
    blocks = runinfo.read_thermo_blocks(str(log))
    assert [b[1].shape for b in blocks] == [(2, 4), (2, 5)]
    c = runinfo.liquid_conservation(str(log))
    assert c["fix_id"] == "fl" and c["rows"] == 4 and c["form"] == "thermo"
    assert c["max_abs_relative_change"] == 4e-14 and c["final_relative_change"] == -4e-14
    assert c["relative_change_total"] == pytest.approx(5e-11, rel=1e-6)
    assert runinfo.timestep_from_log(str(log)) == 5e-7
    with pytest.raises(pipeline.PostError, match="no thermo block has the columns f_liquid"):
        runinfo.liquid_conservation(str(log), "liquid")
    log.write_text("Step Atoms\n0 1\n")
    with pytest.raises(pipeline.PostError, match="give --liquid-fix"):
        runinfo.liquid_conservation(str(log))


def test_truncated_thermo_names():
    assert runinfo.untruncated_names(["Step", "liquid[1", "liquid[7", "c_x[2]"]) == \
        ["Step", "f_liquid[1]", "f_liquid[7]", "c_x[2]"]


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


def test_depletion_by_window_and_the_equations_steady_state():
    """Each window's depletion from the table (simulation) and from the solver's q_end (continuum);
    the initial window is the continuum's start, so both are the table's. The steady state of a
    Gaussian rate g: Q ~ 1/g, so Q(xc) / Q(xc +- 2W) = g(xc +- 2W) / g(xc) = exp(-2) for
    g ~ exp(-(x - xc)^2 / (2 W^2))."""
    x = np.linspace(0, 0.05, 401)
    xc, w, z = 0.026, 0.004, 0.006
    fits = [shear_band.BandFit(a_c=xc, width=w, ok=True)]

    def profile(d):
        return 1 - d * np.exp(-((x - xc) / w) ** 2)
    n = len(x)
    table = {"window": np.repeat([0, 1, 2], n), "x": np.tile(x, 3), "z": np.full(3 * n, z),
             "bridge_volume_mean": np.concatenate([profile(0.0), profile(0.2), profile(0.4)])}
    solution = {"window": np.repeat([1, 2], n), "x": np.tile(x, 2), "z": np.full(2 * n, z),
                "q_end": np.concatenate([profile(0.1), profile(0.5)]),
                "rate": np.tile(np.exp(-0.5 * ((x - xc) / w) ** 2), 2)}
    rows = pipeline.depletion_by_window(table, solution, [z], fits, "linear", 0.0, 2.0)
    expect = [1 - (1 - d) / (1 - d * math.exp(-4)) for d in (0.0, 0.2, 0.4, 0.1, 0.5)]
    assert [r[0] for r in rows] == [0, 1, 2]
    assert rows[0][1] == pytest.approx(0.0, abs=1e-12) and rows[0][2] == rows[0][1]
    assert rows[1][1] == pytest.approx(expect[1], rel=1e-4) and rows[2][1] == pytest.approx(expect[2], rel=1e-4)
    assert rows[1][2] == pytest.approx(expect[3], rel=1e-4) and rows[2][2] == pytest.approx(expect[4], rel=1e-4)
    steady = pipeline.steady_state_depletion(solution, [z], fits, "linear", 0.0, 2.0)
    assert steady == pytest.approx(1 - math.exp(-2), rel=1e-3)


def test_pipeline_errors(tmp_path, solver_binary):
    p = run_script("pipeline.py", tmp_path / "nothing", "--geometry", "linear")
    assert p.returncode == 1 and "not a folder" in p.stderr
    (tmp_path / "empty").mkdir()
    p = run_script("pipeline.py", tmp_path / "empty", "--geometry", "linear", "--solver", solver_binary)
    assert p.returncode == 1 and "no atoms" in p.stderr


def test_initial_snapshot_windows():
    assert pipeline.initial_snapshot_windows([0, 10, 20, 30, 40], 3) == "0:0,10:20,30:40"
    with pytest.raises(pipeline.PostError):
        pipeline.initial_snapshot_windows([0, 10], 3)


def test_every_option_shows_its_default():
    """Issue 10: help texts with defaults (ArgumentDefaultsHelpFormatter)."""
    text = pipeline.build_parser().format_help()
    assert "(default: 2.5)" in text and "(default: 3.0)" in text and "(default: 5)" in text


def test_progress_falls_back_silently_without_tqdm(capsys):
    """Long fits iterate through postutil.progress_iter: the same items with or without tqdm."""
    import postutil
    assert list(postutil.progress_iter([1, 2, 3], "fits", True)) == [1, 2, 3]
    assert list(postutil.progress_iter([1, 2, 3], "fits", False)) == [1, 2, 3]
    assert capsys.readouterr().out == ""
