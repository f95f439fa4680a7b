"""Figures: the numbers behind Fig. 3, and that each figure command draws a PNG."""

import math
import os

import numpy as np
import pytest

import bin_liquid
import figures
import synthetic
from conftest import run_script, write_dump
from postutil import read_csv, write_csv

BRIDGES = ["c_br[%d]" % k for k in range(1, 10)]


def bridge_records(bridges, geometry="circular", a_range=(0.100, 0.180), bin_a=4e-3, z_range=(0.0, 0.015),
                   sector=0.0873):
    """Per-snapshot bridge sums of a run's bridge dumps on a bin_liquid grid (one read)."""
    st = bin_liquid.BinSettings(geometry=geometry, bin_a=bin_a, bin_z=1e-3, a_range=a_range, z_range=z_range,
                                sector_angle=sector)
    recs = {}
    grid, _ = bin_liquid.bin_run(st, None, bridges, bridge_records_out=recs)
    return grid, recs


def test_radial_profile_is_bridge_liquid_per_sample_volume(tmp_path):
    """Known bridges in a 0.1 rad sector: content = sum V / (ring area x height x sector), over
    the rows above z_min up to the highest row with a bridge (3..11 mm here)."""
    rows = []
    for r, z, v in ((0.105, 0.005, 1e-10), (0.107, 0.0105, 3e-10), (0.115, 0.008, 2e-10),
                    (0.105, 0.002, 7e-10)):  # the last one is below z_min
        for phi in (0.0, 0.1):
            rows.append([1, 2, r * math.cos(phi), r * math.sin(phi), z, v, 0, 0, 0])
    write_dump(tmp_path / "b.dump", [(0, BRIDGES, rows)], kind="local")
    grid, recs = bridge_records([str(tmp_path / "b.dump")], a_range=(0.10, 0.12), bin_a=0.01,
                                z_range=(0.0, 0.012), sector=0.1)
    t = bin_liquid.radial_profile_table(grid, recs, z_min=0.0034)
    height = 0.011 - 0.003
    edges = np.array([0.10, 0.11, 0.12])
    ring = 0.5 * 0.1 * (edges[1:] ** 2 - edges[:-1] ** 2)
    np.testing.assert_allclose(t["content"], [8e-10 / (ring[0] * height), 4e-10 / (ring[1] * height)], rtol=1e-12)
    np.testing.assert_allclose(t["distance_from_outer_wall"], [0.015, 0.005], rtol=1e-12)


def test_fig3_m2_is_more_depleted_than_m1(tmp_path):
    """Generator dips of 50 % (M2) and 10 % (M1): the profiles show them (abs. 0.06), and the
    content far from the band is the generator's bridge density x 2e-11 m^3 (5 %); two M2
    runs are drawn as their mean with error bars."""
    spec = synthetic.CircularSpec(n_snapshots=2, bridges_per_bin=12)
    spec_b = synthetic.CircularSpec(n_snapshots=2, bridges_per_bin=12, seed=5)
    csvs = {}
    for name, sp_, dep in (("m2a", spec, 0.5), ("m2b", spec_b, 0.5), ("m1", spec, 0.1)):
        info = synthetic.make_circular_run(str(tmp_path / name), sp_, depletion=dep)
        grid, recs = bridge_records([info["bridges"]], bin_a=5e-3)
        csvs[name] = str(tmp_path / (name + ".csv"))
        write_csv(csvs[name], bin_liquid.radial_profile_table(grid, recs, z_min=0.0, last=2))
    out, csv = tmp_path / "fig3.png", tmp_path / "fig3.csv"
    p = run_script("figures.py", "fig3", "--m2", csvs["m2a"], csvs["m2b"], "--m1", csvs["m1"],
                   "--out", out, "--csv", csv)
    assert p.returncode == 0, p.stderr
    assert out.stat().st_size > 20000
    t = read_csv(str(csv))
    d = t["distance_from_outer_wall"]
    band = np.abs(d - 0.030) < 0.003  # the two 5 mm bins next to the slit
    far = np.abs(d - 0.030) > 0.015
    # expected dip of those bins: depletion x the area-weighted bin mean of exp(-((r - R_c)/w)^2)
    rr = np.linspace(0.145, 0.155, 2001)
    shape = np.sum(rr * np.exp(-((rr - spec.r_c) / spec.dip_width) ** 2)) / np.sum(rr)

    def dip(col):
        return 1 - t[col][band].mean() / t[col][far].mean()
    assert dip("content_M2") == pytest.approx(0.5 * shape, abs=0.06)
    assert dip("content_M1") == pytest.approx(0.1 * shape, abs=0.06)
    n_total = spec.bridges_per_bin * 20 * 15  # per bin x (80 mm / 4 mm) x (15 mm / 1 mm) bins
    density = n_total / (0.5 * spec.sector * (spec.r_outer ** 2 - spec.r_inner ** 2) * spec.lz)
    assert t["content_M1"][far].mean() == pytest.approx(density * 2e-11, rel=0.05)


def test_fig4_and_fig2b_draw_pngs(tmp_path, linear_run):
    bins = tmp_path / "bins.csv"
    p = run_script("bin_liquid.py", "--geometry", "linear", "--atoms", linear_run["atoms"], "--bridges",
                   linear_run["bridges"], "--n-windows", "2", "--csv", bins, "--png", "")
    assert p.returncode == 0, p.stderr
    p = run_script("figures.py", "fig4", "--bins", bins, "--z-mm", "2,5,8", "--normalize", "--out",
                   tmp_path / "fig4.png")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "fig4.png").stat().st_size > 20000
    args = figures.build_parser().parse_args(["fig2b", "--geometry", "linear", "--bridges", linear_run["bridges"],
                                              "--atoms", linear_run["atoms"], "--grains", "--slit-mm", "25",
                                              "--out", str(tmp_path / "fig2b.png")])
    r = figures.fig2b(args)
    assert r["bridges"] > 100 and r["segments"] >= 1.5 * r["bridges"]
    assert r["segments"] <= 2 * r["bridges"]
    args = figures.build_parser().parse_args(["fig2b", "--geometry", "linear", "--bridges", linear_run["bridges"],
                                              "--out", str(tmp_path / "fig2b_markers.png")])
    r2 = figures.fig2b(args)
    assert r2["segments"] == 0 and r2["markers"] == r2["bridges"] == r["bridges"]
    for name in ("fig2b.png", "fig2b_markers.png"):
        assert (tmp_path / name).stat().st_size > 20000
    p = run_script("figures.py", "fig4", "--bins", linear_run["atoms"].replace("*", "0") + ".gz",
                   "--out", tmp_path / "x.png")
    assert p.returncode == 1 and "error:" in p.stderr


def test_fig2b_circular_slice(tmp_path):
    info = synthetic.make_circular_run(str(tmp_path / "c"), synthetic.CircularSpec(n_snapshots=1))
    args = figures.build_parser().parse_args(["fig2b", "--geometry", "circular", "--bridges", info["bridges"],
                                              "--atoms", info["atoms"], "--slab-mm", "3", "--slit-mm", "150",
                                              "--out", str(tmp_path / "c.png")])
    r = figures.fig2b(args)
    assert r["bridges"] > 50 and r["segments"] > r["bridges"]
    assert os.path.getsize(str(tmp_path / "c.png")) > 20000


def test_trend_ratios_follow_the_dip_and_the_bridge_number(tmp_path):
    """A run with a 50 % dip at R_c (M2) and a uniform one (M1): the band/outside liquid ratio
    over the bridge-number ratio is the area-weighted dip of the generator in the band (M2,
    0.02) and exactly 1 (M1, equal volumes); the bridge-number ratio is 1 within counting noise;
    figures.py trend draws the tables."""
    spec = synthetic.CircularSpec(n_snapshots=3, bridges_per_bin=12)
    tabs = {}
    for name, dep in (("M2", 0.5), ("M1", 0.0)):
        info = synthetic.make_circular_run(str(tmp_path / name), spec, depletion=dep)
        grid, recs = bridge_records([info["bridges"]], bin_a=2e-3)
        t = bin_liquid.band_ratio_table(grid, recs, [(0.146, 0.154)], [(0.100, 0.130), (0.170, 0.180)], 0.0)
        t["shear"] = t["step"] * 1e-4 / 600
        tabs[name] = t
        write_csv(str(tmp_path / (name + ".csv")), t)
    # the bins whose centres lie in 146..154 mm: 146..154 mm
    rr = np.linspace(0.146, 0.154, 2001)
    expected = 1 - 0.5 * np.sum(rr * np.exp(-((rr - spec.r_c) / spec.dip_width) ** 2)) / np.sum(rr)
    m2, m1 = tabs["M2"], tabs["M1"]
    assert len(m2["step"]) == len(m1["step"]) == 3
    assert m2["liquid_ratio"] / m2["bridge_ratio"] == pytest.approx(np.full(3, expected), abs=0.02)
    assert m1["liquid_ratio"] == pytest.approx(m1["bridge_ratio"], rel=1e-12)
    assert np.concatenate([m1["bridge_ratio"], m2["bridge_ratio"]]) == pytest.approx(np.ones(6), abs=0.15)
    out = tmp_path / "trend.png"
    p = run_script("figures.py", "trend", "--run", "M2=%s" % (tmp_path / "M2.csv"),
                   "--run", "M1=%s" % (tmp_path / "M1.csv"), "--shear-label", "shear [turns]", "--out", out)
    assert p.returncode == 0, p.stderr
    assert out.stat().st_size > 20000


def test_trend_and_ranges_reject_bad_input(tmp_path):
    for band in ("153:147", "150", "a:b"):
        with pytest.raises(figures.PostError, match="--band-mm"):
            figures.parse_ranges(band, "--band-mm")
    p = run_script("figures.py", "trend", "--run", "no_label.csv", "--out", tmp_path / "t.png")
    assert p.returncode != 0 and "LABEL=trend.csv" in p.stderr, p.stderr
    grid = bin_liquid.Grid("linear", np.linspace(0, 0.05, 21), np.linspace(0, 0.01, 11), 0.01)
    with pytest.raises(figures.PostError, match="holds no bin centre"):
        bin_liquid.band_ratio_table(grid, {}, [(0.06, 0.07)], [(0.0, 0.01)], 0.0)


def test_cost_and_c_of_z_figures(tmp_path):
    c = np.logspace(-4, 1, 21)
    write_csv(str(tmp_path / "cost.csv"), {"C_mm2": c, "cost": (np.log10(c / 0.1)) ** 2,
                                           "rms_residual": np.abs(np.log10(c / 0.1)),
                                           "relative_rms_residual": np.minimum(1, np.abs(np.log10(c / 0.1)))})
    write_csv(str(tmp_path / "cz.csv"), {"z": np.array([0.0035, 0.0045]), "C_mm2": np.array([0.1, 0.2]),
                                         "at_range_edge": np.array([0.0, 1.0])})
    p = run_script("figures.py", "cost", "--profile", "Q_b=%s" % (tmp_path / "cost.csv"), "--out", tmp_path / "c.png")
    assert p.returncode == 0, p.stderr
    p = run_script("figures.py", "c-of-z", "--csv", tmp_path / "cz.csv", "--out", tmp_path / "z.png")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "c.png").stat().st_size > 10000 and (tmp_path / "z.png").stat().st_size > 10000


def test_solution_profile_is_the_row_mean_above_z_min():
    """Fig. 3's profile of a continuum solution: the last window's q_end averaged over the
    rows above z_min up to the highest solved row, a cell without a solution counting 0;
    q0 likewise (by hand: two radii, rows at 2.5, 3.5, 4.5, 5.5 mm, the top one unsolved
    at r = 11 mm and nowhere solved above 4.5 mm at r = 13 mm)."""
    nan = float("nan")
    rows = []  # window, r, z, q0, q_end
    for w, f in ((1, 1.0), (2, 2.0)):
        rows += [(w, 0.011, 0.0025, 9.0, 9.0), (w, 0.011, 0.0035, 1.0, 1.0 * f),
                 (w, 0.011, 0.0045, 1.0, 3.0 * f), (w, 0.011, 0.0055, 1.0, 5.0 * f),
                 (w, 0.013, 0.0025, 9.0, 9.0), (w, 0.013, 0.0035, 2.0, 4.0 * f),
                 (w, 0.013, 0.0045, 2.0, 2.0 * f), (w, 0.013, 0.0055, nan, nan)]
    cols = list(zip(*rows))
    sol = {k: np.array(v, dtype=float) for k, v in zip(("window", "r", "z", "q0", "q_end"), cols)}
    p = bin_liquid.solution_radial_profile(sol, "r", 0.032, z_min=0.0034)
    np.testing.assert_allclose(p["r"], [0.011, 0.013])
    np.testing.assert_allclose(p["distance_from_outer_wall"], [0.021, 0.019])
    np.testing.assert_allclose(p["content"], [(2 + 6 + 10) / 3, (8 + 4 + 0) / 3], rtol=1e-14)
    np.testing.assert_allclose(p["content_initial"], [1.0, 4.0 / 3], rtol=1e-14)
    first = bin_liquid.solution_radial_profile(sol, "r", 0.032, z_min=0.0034, window=1)
    np.testing.assert_allclose(first["content"], [3.0, 2.0], rtol=1e-14)
    # on the simulation's columns: one the solution does not hold is NaN
    on_grid = bin_liquid.solution_radial_profile(sol, "r", 0.032, z_min=0.0034, a_centres=[0.009, 0.011, 0.013])
    assert np.isnan(on_grid["content"][0])
    np.testing.assert_allclose(on_grid["content"][1:], p["content"], rtol=1e-14)


def test_fig3_draws_the_continuum_prediction(tmp_path):
    """--prediction: the mean of the runs' solution profiles, on the simulation's grid (an
    other grid is an error)."""
    d = np.array([0.021, 0.019, 0.017])
    sim, pa, pb, bad = (str(tmp_path / n) for n in ("sim.csv", "pa.csv", "pb.csv", "bad.csv"))
    write_csv(sim, {"distance_from_outer_wall": d, "content": np.array([0.010, 0.006, 0.010])})
    write_csv(pa, {"distance_from_outer_wall": d, "content": np.array([0.011, 0.007, 0.009])})
    write_csv(pb, {"distance_from_outer_wall": d, "content": np.array([0.009, 0.005, 0.011])})
    write_csv(bad, {"distance_from_outer_wall": d[:2], "content": np.array([0.01, 0.01])})
    out, csv = tmp_path / "fig3.png", tmp_path / "fig3.csv"
    p = run_script("figures.py", "fig3", "--m2", sim, "--prediction", pa, pb, "--out", out, "--csv", csv)
    assert p.returncode == 0, p.stderr
    np.testing.assert_allclose(read_csv(str(csv))["content_prediction"], [0.010, 0.006, 0.010], rtol=1e-9)
    p = run_script("figures.py", "fig3", "--m2", sim, "--prediction", bad, "--out", out)
    assert p.returncode != 0 and "another radial grid" in p.stderr


def test_trend_groups_runs_of_one_label(tmp_path):
    """Runs under one LABEL: the mean and the standard deviation over them (by hand), one
    curve per group; runs of a group at other snapshots are an error."""
    sh = np.array([0.0, 0.5, 1.0])
    paths = []
    for k, (lq, br) in enumerate((([1.0, 0.8, 0.6], [1.0, 1.1, 1.2]), ([1.0, 0.6, 0.4], [1.0, 0.9, 1.0]))):
        paths.append(str(tmp_path / ("t%d.csv" % k)))
        write_csv(paths[-1], {"shear": sh, "liquid_ratio": np.array(lq), "bridge_ratio": np.array(br)})
    ring = str(tmp_path / "ring.csv")
    write_csv(ring, {"shear": sh, "liquid_ratio": np.array([1.0, 0.9, 0.9]), "bridge_ratio": np.ones(3)})
    out, csv = tmp_path / "trend.png", tmp_path / "trend.csv"
    p = run_script("figures.py", "trend", "--run", "ring=" + ring, "--run", "sector=" + paths[0],
                   "--run", "sector=" + paths[1], "--out", out, "--csv", csv)
    assert p.returncode == 0, p.stderr
    t = read_csv(str(csv))
    np.testing.assert_allclose(t["sector liquid_ratio"], [1.0, 0.7, 0.5])
    np.testing.assert_allclose(t["sector liquid_ratio sd"], [0.0, 0.2 / math.sqrt(2), 0.2 / math.sqrt(2)])
    np.testing.assert_allclose(t["ring liquid_ratio"], [1.0, 0.9, 0.9])
    assert "ring liquid_ratio sd" not in t
    other = str(tmp_path / "other.csv")
    write_csv(other, {"shear": sh * 2, "liquid_ratio": np.ones(3), "bridge_ratio": np.ones(3)})
    p = run_script("figures.py", "trend", "--run", "sector=" + paths[0], "--run", "sector=" + other, "--out", out)
    assert p.returncode != 0 and "other snapshots" in p.stderr


def test_depletion_figure_draws_runs_and_refuses_a_table_without_its_columns(tmp_path):
    """figures.py depletion: windows, the run-on rows (window -1) and the steady state (-2) of
    each run's depletion.csv; a CSV without the continuum column is refused by name."""
    rows = {"window": np.array([0, 1, 2, -1, -1, -2], float),
            "shear_from": np.array([0, 0.1, 1.1, 4, 8, np.nan]), "shear_to": np.array([0, 1, 2, 4, 8, np.nan]),
            "simulation": np.array([0, 0.2, 0.3, np.nan, np.nan, np.nan]),
            "continuum": np.array([0, 0.15, 0.35, 0.6, 0.8, 0.97])}
    for k in (1, 2):
        write_csv(str(tmp_path / ("d%d.csv" % k)), rows)
    p = run_script("figures.py", "depletion", "--run", "seed 1=%s" % (tmp_path / "d1.csv"),
                   "--run", "seed 2=%s" % (tmp_path / "d2.csv"), "--out", tmp_path / "d.png")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "d.png").stat().st_size > 10000
    del rows["continuum"]
    write_csv(str(tmp_path / "bad.csv"), rows)
    p = run_script("figures.py", "depletion", "--run", "x=%s" % (tmp_path / "bad.csv"), "--out", tmp_path / "b.png")
    assert p.returncode != 0 and "continuum" in p.stderr, p.stderr


def test_labelled_table_takes_the_path_after_the_last_equals_sign(tmp_path):
    write_csv(str(tmp_path / "t.csv"), {"shear": np.array([0.0, 1.0])})
    label, path, t = figures.labelled_table("E = 3 MPa=%s" % (tmp_path / "t.csv"), "--run", "LABEL=CSV", ["shear"])
    assert label == "E = 3 MPa" and path == str(tmp_path / "t.csv") and list(t["shear"]) == [0.0, 1.0]
    with pytest.raises(figures.PostError, match="expected LABEL=CSV"):
        figures.labelled_table("no_label.csv", "--run", "LABEL=CSV", ["shear"])
