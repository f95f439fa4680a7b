"""Binning: liquid conservation, bridge means, |gamma_dot| convention, windows, CLI."""

import math
import os

import numpy as np
import pytest

import bin_liquid
from bin_liquid import BinSettings, Grid, bin_run, strain_rate, uniform_edges
from conftest import run_script, write_dump
from postutil import read_csv

ATOMS = ["id", "type", "x", "y", "z", "vx", "vy", "vz", "radius", "c_liquid"]
BRIDGES = ["c_br[%d]" % k for k in range(1, 10)]


def _random_atoms(rng, n, lo, hi, vy=None):
    pos = lo + rng.random((n, 3)) * (np.array(hi) - np.array(lo))
    rows = np.zeros((n, len(ATOMS)))
    rows[:, 0] = np.arange(1, n + 1)
    rows[:, 1] = 1
    rows[:, 2:5] = pos
    rows[:, 6] = 0.0 if vy is None else vy(pos)
    rows[:, 8] = 0.735e-3 + 0.19e-3 * rng.random(n)
    rows[:, 9] = rng.random(n) * 1e-10
    return rows


@pytest.mark.parametrize("geometry", ["linear", "circular"])
def test_binning_conserves_liquid(tmp_path, geometry):
    """sum_bins liquid_content * bin volume = liquid of the grains inside the binned domain."""
    rng = np.random.default_rng(7)
    snaps = []
    if geometry == "linear":
        lo, hi = (0.0, 0.0, 0.0), (0.05, 0.018, 0.019)
        for step in (0, 1000):
            snaps.append((step, ATOMS, _random_atoms(rng, 3000, lo, hi)))
        # the grid covers only part of the box and does not end on a whole bin
        s = BinSettings(geometry="linear", bin_a=2.3e-3, bin_z=0.7e-3, a_range=(0.004, 0.041),
                        z_range=(0.001, 0.0155))
        inside = lambda r: (r[:, 2] >= 0.004) & (r[:, 2] < s_grid.a_edges[-1]) & \
            (r[:, 4] >= 0.001) & (r[:, 4] < s_grid.z_edges[-1])  # noqa: E731
    else:
        for step in (0, 1000):
            rows = _random_atoms(rng, 3000, (0, 0, 0), (1, 1, 0.015))
            r = np.sqrt(0.09 ** 2 + rng.random(3000) * (0.19 ** 2 - 0.09 ** 2))
            phi = rng.random(3000) * 0.0873
            rows[:, 2], rows[:, 3] = r * np.cos(phi), r * np.sin(phi)
            snaps.append((step, ATOMS, rows))
        s = BinSettings(geometry="circular", bin_a=3e-3, bin_z=1e-3, a_range=(0.1, 0.18),
                        z_range=(0.002, 0.013), sector_angle=0.0873)
        inside = lambda rows: ((np.hypot(rows[:, 2], rows[:, 3]) >= 0.1)  # noqa: E731
                               & (np.hypot(rows[:, 2], rows[:, 3]) < s_grid.a_edges[-1])
                               & (rows[:, 4] >= 0.002) & (rows[:, 4] < s_grid.z_edges[-1]))
    write_dump(tmp_path / "atoms.dump", snaps, box=((0, 0.2), (0, 0.2), (0, 0.019)))
    s_grid, results = bin_run(s, atoms=str(tmp_path / "atoms.dump"))
    res = results[0]
    binned = np.sum(res.fields["liquid_content"] * s_grid.volumes())
    direct = np.mean([rows[inside(rows), 9].sum() for _, _, rows in snaps])
    outside = np.mean([rows[~inside(rows), 9].sum() for _, _, rows in snaps])
    assert outside > 0.05 * direct  # the test does cut grains away
    assert binned == pytest.approx(direct, rel=1e-12)
    assert res.fields["liquid_total"] == pytest.approx(direct, rel=1e-12)
    # liquid per solid: sum over bins of (liquid per solid * solid) gives the same total
    solid = res.fields["solid_fraction"] * s_grid.volumes()
    per_solid = np.nansum(res.fields["liquid_per_solid"] * solid)
    assert per_solid == pytest.approx(direct, rel=1e-12)


def test_bridge_mean_volume_and_count(tmp_path):
    grid_pts = [(0.001, 0.0005, 2e-11), (0.0015, 0.0002, 4e-11), (0.004, 0.0005, 1e-11),
                (0.001, 0.0015, 3e-11)]
    rows = [[1, 2, x, 0.001, z, v, 0, -100, 1e-4] for x, z, v in grid_pts]
    write_dump(tmp_path / "b.dump", [(0, BRIDGES, rows), (10, BRIDGES, rows[:2])], kind="local",
               box=((0, 0.005), (0, 0.002), (0, 0.002)))
    s = BinSettings(geometry="linear", bin_a=2.5e-3, bin_z=1e-3)
    grid, (res,) = bin_run(s, bridges=str(tmp_path / "b.dump"))
    f = res.fields
    assert grid.shape == (2, 2)
    # bin (0, 0): bridges of 2e-11 and 4e-11 in both snapshots
    assert f["bridge_volume_mean"][0, 0] == pytest.approx(3e-11, rel=1e-14)
    assert f["n_bridges"][0, 0] == 2.0
    # bin (1, 0) and (0, 1): only in the first snapshot -> 0.5 per snapshot, mean = its volume
    assert f["n_bridges"][1, 0] == 0.5 and f["bridge_volume_mean"][1, 0] == pytest.approx(1e-11)
    assert f["bridge_volume_mean"][0, 1] == pytest.approx(3e-11)
    assert math.isnan(f["bridge_volume_mean"][1, 1]) and f["n_bridges"][1, 1] == 0
    vol = grid.volumes()[0, 0]
    assert f["bridge_liquid_content"][0, 0] == pytest.approx(6e-11 / vol, rel=1e-14)


def _lattice_atoms(grid_lo, grid_hi, per_bin_side, bin_a, bin_z, ly, velocity):
    """Grains on a lattice placed symmetrically in every bin (bin means = bin centres)."""
    xs = np.arange(grid_lo[0] + bin_a / (2 * per_bin_side), grid_hi[0], bin_a / per_bin_side)
    zs = np.arange(grid_lo[1] + bin_z / (2 * per_bin_side), grid_hi[1], bin_z / per_bin_side)
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    n = X.size
    rows = np.zeros((n, len(ATOMS)))
    rows[:, 0] = np.arange(1, n + 1)
    rows[:, 2], rows[:, 3], rows[:, 4] = X.ravel(), 0.5 * ly, Z.ravel()
    rows[:, 6] = velocity(X.ravel(), Z.ravel())
    rows[:, 8] = 8e-4
    return rows


def test_gamma_dot_of_a_linear_shear_field(tmp_path):
    """v_y = G1 x + G2 z: |gamma_dot| = sqrt(0.5 g_ij g_ij) = sqrt(G1^2 + G2^2) in every bin."""
    G1, G2 = 3.0, -1.25
    rows = _lattice_atoms((0, 0), (0.05, 0.01), 2, 2.5e-3, 1e-3, 0.004, lambda x, z: G1 * x + G2 * z + 0.01)
    write_dump(tmp_path / "a.dump", [(0, ATOMS, rows)], box=((0, 0.05), (0, 0.004), (0, 0.01)))
    grid, (res,) = bin_run(BinSettings(geometry="linear"), atoms=str(tmp_path / "a.dump"))
    f = res.fields
    np.testing.assert_allclose(f["gamma_dot_a"], G1, rtol=1e-9)
    np.testing.assert_allclose(f["gamma_dot_z"], G2, rtol=1e-9)
    np.testing.assert_allclose(f["gamma_dot"], math.hypot(G1, G2), rtol=1e-9)
    # the convention written out with the full tensor: g_ij = dv_i/dx_j + dv_j/dx_i
    grad = np.zeros((3, 3))
    grad[1, 0], grad[1, 2] = G1, G2  # dv_y/dx, dv_y/dz
    g = grad + grad.T
    assert f["gamma_dot"][3, 4] == pytest.approx(math.sqrt(0.5 * np.sum(g * g)), rel=1e-9)


def test_gamma_dot_of_simple_shear_with_random_grains(tmp_path):
    """Random grains (bin mean positions off centre): error of |gamma_dot| below 3 %."""
    rng = np.random.default_rng(3)
    G = 2.0
    rows = _random_atoms(rng, 20000, (0, 0, 0), (0.05, 0.004, 0.01), vy=lambda p: G * p[:, 0])
    write_dump(tmp_path / "a.dump", [(0, ATOMS, rows)], box=((0, 0.05), (0, 0.004), (0, 0.01)))
    _, (res,) = bin_run(BinSettings(geometry="linear"), atoms=str(tmp_path / "a.dump"))
    g = res.fields["gamma_dot"]
    assert np.median(g) == pytest.approx(G, rel=0.01)
    assert np.max(np.abs(g - G)) < 0.03 * G * 3  # single bins, 3 sigma of the sampling error
    assert np.mean(np.abs(g - G)) < 0.03 * G


def test_gamma_dot_circular_rotation_and_couette():
    """v_phi = omega r: rigid rotation has no shear; omega = A + B/r^2 gives |r domega/dr| = 2B/r^2."""
    grid = Grid("circular", uniform_edges(0.1, 0.18, 2e-3), uniform_edges(0, 0.01, 1e-3), 0.0873)
    r = grid.a_centres[:, None] * np.ones((1, grid.shape[1]))
    g, ga, gz = strain_rate(grid, 0.3 * r, 0.3 * np.ones_like(r))
    np.testing.assert_allclose(g, 0.0, atol=1e-12)
    A, B = 0.1, 2e-3
    omega = A + B / r ** 2
    g, ga, gz = strain_rate(grid, omega * r, omega)
    exact = 2 * B / r ** 2
    interior = slice(1, -1)
    np.testing.assert_allclose(np.abs(ga[interior]), exact[interior], rtol=2e-3)
    np.testing.assert_allclose(g[interior], exact[interior], rtol=2e-3)
    np.testing.assert_allclose(gz, 0.0, atol=1e-12)
    # a height-dependent field: dv_phi/dz
    g, ga, gz = strain_rate(grid, 0.5 * (r * 0 + grid.z_centres[None, :]), None)
    np.testing.assert_allclose(gz, 0.5, rtol=1e-9)


def test_circular_velocity_from_cartesian_components():
    x, y = np.array([0.15, 0.0]), np.array([0.0, 0.12])
    om = 0.01
    cols = {"x": x, "y": y, "z": np.zeros(2), "vx": -om * y, "vy": om * x}
    r, _, vphi, omega = bin_liquid.grain_coordinates(cols, "circular")
    np.testing.assert_allclose(r, [0.15, 0.12])
    np.testing.assert_allclose(vphi, om * r, rtol=1e-14)
    np.testing.assert_allclose(omega, om, rtol=1e-14)


def test_derivative_next_to_empty_bins_is_one_sided():
    f = np.array([[1.0], [2.0], [np.nan], [4.0], [5.0], [7.0]])
    d = bin_liquid.masked_derivative(f, np.arange(6.0), 0)
    np.testing.assert_allclose(d[:, 0], [1, 1, np.nan, 1, 1.5, 2], equal_nan=True)


def test_windows_average_their_own_snapshots(tmp_path):
    snaps = []
    for step, liquid in ((0, 1e-11), (100, 2e-11), (200, 3e-11), (300, 5e-11)):
        rows = _lattice_atoms((0, 0), (0.005, 0.002), 1, 2.5e-3, 1e-3, 0.002, lambda x, z: 0 * x)
        rows[:, 9] = liquid
        snaps.append((step, ATOMS, rows))
    write_dump(tmp_path / "a.dump", snaps, box=((0, 0.005), (0, 0.002), (0, 0.002)))
    s = BinSettings(geometry="linear", windows=[(0, 100), (150, None)])
    grid, res = bin_run(s, atoms=str(tmp_path / "a.dump"))
    vol = grid.volumes()[0, 0]
    assert res[0].atom_steps == [0, 100] and res[1].atom_steps == [200, 300]
    np.testing.assert_allclose(res[0].fields["liquid_content"], 1.5e-11 / vol, rtol=1e-12)
    np.testing.assert_allclose(res[1].fields["liquid_content"], 4e-11 / vol, rtol=1e-12)
    s = BinSettings(geometry="linear", n_windows=2)
    _, res = bin_run(s, atoms=str(tmp_path / "a.dump"))
    assert [r.atom_steps for r in res] == [[0, 100], [200, 300]]


def test_command_line_writes_csv_and_png(tmp_path, linear_run_binned):
    out = tmp_path / "bins.csv"
    png = tmp_path / "bins.png"
    p = run_script("bin_liquid.py", "--geometry", "linear", "--atoms", linear_run_binned["atoms"],
                   "--bridges", linear_run_binned["bridges"], "--windows", "0:20000,80000:",
                   "--dt", "2e-4", "--wall-speed", "0.1", "--csv", out, "--png", png)
    assert p.returncode == 0, p.stderr
    t = read_csv(str(out))
    expected = [c.format(a="x") for c in bin_liquid.CSV_COLUMNS]
    assert list(t) == expected
    assert set(np.unique(t["window"])) == {0, 1}
    n_bins = 20 * 10
    assert len(t["window"]) == 2 * n_bins
    np.testing.assert_allclose(t["gamma_dot_per_disp"], t["gamma_dot"] / 0.1, rtol=1e-9)
    np.testing.assert_allclose(t["time_mean"], t["step_mean"] * 2e-4, rtol=1e-9)
    # the binned velocity is the erf of the generator at the bin centres
    last = t["window"] == 1
    np.testing.assert_allclose(t["velocity"][last], linear_run_binned["velocity"].ravel(), rtol=1e-9, atol=1e-12)
    assert os.path.getsize(png) > 10000
    bad = run_script("bin_liquid.py", "--geometry", "linear", "--atoms", linear_run_binned["atoms"],
                     "--windows", "5:1", "--csv", out)
    assert bad.returncode == 1 and "error: window '5:1': TO is before FROM" in bad.stderr


def test_refined_rate_keeps_the_peak_of_a_narrow_band(tmp_path):
    """v_y = (V/2) erf((x - x_c)/W), W = 2 mm, 2.5 mm bins with x_c on a bin edge (as at the
    slit): the bins' own central difference spans 5 mm and misses the peak (> 10 % low in
    the two bins at the band centre); from velocity bins 8 x finer, the grain-weighted
    mean over each bin of the fine rate is the bin average of dv/dx, (v(x_hi) - v(x_lo))/dx,
    within 3 %. The coarse rate is kept as gamma_dot_coarse."""
    from scipy.special import erf
    V, W, xc = 0.1, 2e-3, 0.025
    rows = _lattice_atoms((0, 0), (0.05, 0.004), 16, 2.5e-3, 1e-3, 0.004,
                          lambda x, z: 0.5 * V * erf((x - xc) / W))
    write_dump(tmp_path / "a.dump", [(0, ATOMS, rows)], box=((0, 0.05), (0, 0.004), (0, 0.004)))
    grid, (res,) = bin_run(BinSettings(geometry="linear", rate_refine=8), atoms=str(tmp_path / "a.dump"))
    f = res.fields
    e = grid.a_edges
    exact = 0.5 * V * (erf((e[1:] - xc) / W) - erf((e[:-1] - xc) / W)) / np.diff(e)
    centre = [9, 10]  # the bins 22.5-25 and 25-27.5 mm
    np.testing.assert_allclose(f["gamma_dot"][centre, 1], exact[centre], rtol=0.03)
    assert np.all(f["gamma_dot_coarse"][centre, 1] < 0.9 * exact[centre])  # 16 % low
    band = np.abs(grid.a_centres - xc) < 6e-3
    np.testing.assert_allclose(f["gamma_dot"][band, 1], exact[band], rtol=0.03)


def test_rate_from_an_erf_band_has_no_noise_floor(tmp_path):
    """v_y = (V/2) erf((x - x_c)/W(z)), W = 2.5 -> 5 mm over the height, with a noise of 5 %
    of V on each grain (the rattling measured in the paper's sector; 1.7 % in the linear
    cell), 4 x 4 grains per 2.5 x 1 mm bin and 1.25 mm velocity bins. Far from the band
    (|x - x_c| > 15 mm, where the exact rate is below 1e-4 of the peak) the binned velocity's
    differences leave a noise floor of several per cent of the peak rate; the fitted erf band
    leaves below 0.5 %, and in the band its bin-averaged rate is the exact bin average of
    |gamma_dot| within 3 % (median; 10 % at worst, measured 7 % at the bottom). The rest state (no band) falls back to the binned rate."""
    from scipy.special import erf
    rng = np.random.default_rng(3)
    V, xc, H = 0.1, 0.025, 0.008

    def width(z):
        return 2.5e-3 + 2.5e-3 * z / H

    def v_exact(x, z):
        return 0.5 * V * erf((x - xc) / width(z))

    rows = _lattice_atoms((0, 0), (0.05, H), 4, 2.5e-3, 1e-3, 0.004, v_exact)
    rows[:, 6] += 0.05 * V * rng.standard_normal(len(rows))
    rest = rows.copy()
    rest[:, 6] = 0.0
    write_dump(tmp_path / "a.dump", [(0, ATOMS, rest), (1, ATOMS, rows)], box=((0, 0.05), (0, 0.004), (0, H)))
    got = {}
    for src in ("bins", "erf"):
        grid, res = bin_run(BinSettings(geometry="linear", rate_refine=2, rate_source=src, windows=[(0, 0), (1, 1)]),
                            atoms=str(tmp_path / "a.dump"))
        got[src] = res[1].fields["gamma_dot"]
        if src == "erf":
            assert res[1].fields["band_field"].ok
            assert not res[0].fields["band_field"].ok
            assert np.all(np.isfinite(res[0].fields["gamma_dot"]))
    # exact bin average of |gamma_dot| (both components) on a fine sub-grid
    ea, ez = grid.a_edges, grid.z_edges
    xa = (np.arange(200) + 0.5) / 200
    exact = np.zeros(grid.shape)
    for i in range(grid.shape[0]):
        for k in range(grid.shape[1]):
            x = ea[i] + (ea[i + 1] - ea[i]) * xa
            zz = ez[k] + (ez[k + 1] - ez[k]) * xa[::10]
            X, Z = np.meshgrid(x, zz, indexing="ij")
            h = 1e-7
            gx = (v_exact(X + h, Z) - v_exact(X - h, Z)) / (2 * h)
            gz = (v_exact(X, Z + h) - v_exact(X, Z - h)) / (2 * h)
            exact[i, k] = np.hypot(gx, gz).mean()
    peak = exact.max()
    far = np.abs(grid.a_centres - xc) > 15e-3
    assert np.all(exact[far] < 1e-4 * peak)
    assert np.median(got["bins"][far]) > 0.02 * peak
    assert np.max(got["erf"][far]) < 0.005 * peak
    band = np.abs(grid.a_centres - xc) < 5e-3
    rel = np.abs(got["erf"][band] / exact[band] - 1)
    assert np.median(rel) < 0.03 and rel.max() < 0.10, rel


def test_off_grid_snapshots_are_found():
    """A continued run's first step (495075, 636525) is off the dump grid (multiples of
    353625, and the shear's first step 24439): found with run.json's dump_every and, without
    it, from the most common spacing; a regular series has none."""
    steps = [24439, 353625, 495075, 636525, 707250, 1060875, 1414500, 1768125]
    assert bin_liquid.off_grid_steps(steps, 24439, 353625) == [495075, 636525]
    assert bin_liquid.off_grid_steps(steps) == [495075, 636525]
    regular = [24439] + [353625 * k for k in range(1, 8)]
    assert bin_liquid.off_grid_steps(regular, 24439, 353625) == []
    assert bin_liquid.off_grid_steps(regular) == []
    assert bin_liquid.off_grid_steps([0, 10, 25]) == []  # too few spacings to tell a grid
    # an even split rounded to steps (spacings 8333 and 8334) is a grid
    even = [int(v) for v in np.rint(np.linspace(0, 100000, 13))]
    assert bin_liquid.off_grid_steps(even) == []
    assert bin_liquid.off_grid_steps(sorted(even + [54321])) == [54321]


def test_band_field_rate_of_a_circular_band_is_r_times_the_omega_gradient():
    """A band omega(r, z) with R_c = 148 - 2 t mm and W = 3 + 3 t mm (t = z / 15 mm) on the
    sector's 2.5 x 1 mm bins: each bin's rate is the r-weighted volume average of
    r sqrt((d omega/dr)^2 + (d omega/dz)^2), checked against a brute-force average on 60 x 20
    points per bin (2e-3, or 1e-4 of the peak in the tails; the function uses 12 x 4)."""
    import shear_band
    field = shear_band.BandField(params=np.array([0.148, -0.002, 0.0, 0.003, 0.003, 0.0, 0.1676, 0.0]),
                                 z_scale=0.015, ok=True)
    grid = Grid("circular", uniform_edges(0.1, 0.18, 2.5e-3), uniform_edges(0, 0.015, 1e-3), 0.0873)
    got = bin_liquid.band_field_rate(grid, field)
    ea, ez = grid.a_edges, grid.z_edges
    for i in (10, 18, 19, 20, 24):
        for k in (0, 7, 14):
            r = ea[i] + (ea[i + 1] - ea[i]) * (np.arange(60) + 0.5) / 60
            z = ez[k] + (ez[k + 1] - ez[k]) * (np.arange(20) + 0.5) / 20
            R, Z = np.meshgrid(r, z, indexing="ij")
            h = 1e-7
            dr = (field.velocity(R + h, Z) - field.velocity(R - h, Z)) / (2 * h)
            dz = (field.velocity(R, Z + h) - field.velocity(R, Z - h)) / (2 * h)
            exact = np.sum(R * R * np.hypot(dr, dz)) / np.sum(R)
            assert got[i, k] == pytest.approx(exact, rel=2e-3, abs=1e-4 * got.max()), (i, k)
