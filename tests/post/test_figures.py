"""Figures: the numbers behind Fig. 3, and that each figure command draws a PNG."""

import math
import os

import numpy as np
import pytest

import dumpio
import figures
import synthetic
from conftest import run_script, write_dump
from postutil import read_csv

BRIDGES = ["c_br[%d]" % k for k in range(1, 10)]


def test_liquid_profile_is_bridge_liquid_per_sample_volume(tmp_path):
    """Known bridges in a 0.1 rad sector: content = sum V / (ring area x height x sector)."""
    rows = []
    for r, z, v in ((0.105, 0.005, 1e-10), (0.107, 0.010, 3e-10), (0.115, 0.008, 2e-10),
                    (0.105, 0.002, 7e-10)):  # the last one is below z_min
        for phi in (0.0, 0.1):
            rows.append([1, 2, r * math.cos(phi), r * math.sin(phi), z, v, 0, 0, 0])
    write_dump(tmp_path / "b.dump", [(0, BRIDGES, rows)], kind="local")
    snaps = list(dumpio.read_bridges(str(tmp_path / "b.dump")))
    edges = np.array([0.10, 0.11, 0.12])
    content, z_top, sector = figures.liquid_profile(snaps, edges, z_min=0.0034)
    assert z_top == pytest.approx(0.010) and sector == pytest.approx(0.1)
    height = 0.010 - 0.0034
    ring = 0.5 * 0.1 * (edges[1:] ** 2 - edges[:-1] ** 2)
    np.testing.assert_allclose(content, [8e-10 / (ring[0] * height), 4e-10 / (ring[1] * height)], rtol=1e-12)


def test_fig3_m2_is_more_depleted_than_m1(tmp_path):
    """Generator dips of 50 % (M2) and 10 % (M1): the profiles show them (abs. 0.06), and the
    content far from the band is the generator's bridge density x 2e-11 m^3 (5 %)."""
    spec = synthetic.CircularSpec(n_snapshots=2, bridges_per_bin=12)
    m2a = synthetic.make_circular_run(str(tmp_path / "m2a"), spec, depletion=0.5)
    spec_b = synthetic.CircularSpec(n_snapshots=2, bridges_per_bin=12, seed=5)
    m2b = synthetic.make_circular_run(str(tmp_path / "m2b"), spec_b, depletion=0.5)
    m1 = synthetic.make_circular_run(str(tmp_path / "m1"), spec, depletion=0.1)
    out, csv = tmp_path / "fig3.png", tmp_path / "fig3.csv"
    p = run_script("figures.py", "fig3", "--m2", m2a["bridges"], "--m2", m2b["bridges"], "--m1", m1["bridges"],
                   "--last", "2", "--bin-mm", "5", "--sector-angle", "0.0873", "--z-top-mm", "15",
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
    the x axis is the shear per step times the steps."""
    spec = synthetic.CircularSpec(n_snapshots=3, bridges_per_bin=12)
    m2 = synthetic.make_circular_run(str(tmp_path / "m2"), spec, depletion=0.5)
    m1 = synthetic.make_circular_run(str(tmp_path / "m1"), spec, depletion=0.0)
    out, csv = tmp_path / "trend.png", tmp_path / "trend.csv"
    p = run_script("figures.py", "trend", "--geometry", "circular", "--run", "M2=" + m2["bridges"],
                   "--run", "M1=" + m1["bridges"], "--band-mm", "147:153", "--outside-mm", "100:130,170:180",
                   "--z-min-mm", "0", "--shear-per-step", 1e-4 / 600, "--shear-label", "turns",
                   "--out", out, "--csv", csv)
    assert p.returncode == 0, p.stderr
    assert out.stat().st_size > 20000
    t = read_csv(str(csv))
    rr = np.linspace(0.147, 0.153, 2001)
    expected = 1 - 0.5 * np.sum(rr * np.exp(-((rr - spec.r_c) / spec.dip_width) ** 2)) / np.sum(rr)
    m2_rows, m1_rows = t["run"] == 0, t["run"] == 1
    assert m2_rows.sum() == m1_rows.sum() == 3
    assert t["liquid_ratio"][m2_rows] / t["bridge_ratio"][m2_rows] == pytest.approx(
        np.full(3, expected), abs=0.02)
    assert t["liquid_ratio"][m1_rows] == pytest.approx(t["bridge_ratio"][m1_rows], rel=1e-12)
    assert t["bridge_ratio"] == pytest.approx(np.ones(6), abs=0.15)
    assert t["shear"][m2_rows][-1] == pytest.approx(spec.total_steps * 1e-4 / 600)


def test_trend_rejects_bad_ranges(tmp_path):
    m1 = synthetic.make_circular_run(str(tmp_path / "m1"), synthetic.CircularSpec(n_snapshots=1), depletion=0.0)
    for band in ("153:147", "150", "a:b"):
        p = run_script("figures.py", "trend", "--geometry", "circular", "--run", "M1=" + m1["bridges"],
                       "--band-mm", band, "--outside-mm", "100:130", "--out", tmp_path / "t.png")
        assert p.returncode != 0 and "--band-mm" in p.stderr and "Traceback" not in p.stderr, p.stderr
    p = run_script("figures.py", "trend", "--geometry", "circular", "--run", m1["bridges"],
                   "--band-mm", "147:153", "--outside-mm", "100:130", "--out", tmp_path / "t.png")
    assert p.returncode != 0 and "LABEL=GLOB" in p.stderr, p.stderr
