"""Error-function fit of the shear band and the literature law."""

import math

import numpy as np
import pytest

import shear_band
from conftest import run_script
from postutil import read_csv


def test_fit_recovers_centre_and_width_exactly_without_noise():
    x = np.arange(1.25e-3, 50e-3, 2.5e-3)
    v = shear_band.erf_profile(x, 24.3e-3, 3.7e-3, -0.05, 0.05)
    f = shear_band.fit_band(x, v)
    assert f.ok
    assert f.a_c == pytest.approx(24.3e-3, abs=1e-9)
    assert f.width == pytest.approx(3.7e-3, rel=1e-6)
    assert f.amplitude == pytest.approx(0.1, rel=1e-6)


def test_fit_recovers_centre_and_width_with_noise():
    """1 % noise (of V) on 20 points: centre within 0.15 mm, width within 5 %."""
    rng = np.random.default_rng(11)
    x = np.arange(1.25e-3, 50e-3, 2.5e-3)
    for trial in range(5):
        xc, w = 22e-3 + 6e-3 * rng.random(), 2.5e-3 + 4e-3 * rng.random()
        v = shear_band.erf_profile(x, xc, w, 0.0, 0.1) + 0.001 * rng.standard_normal(len(x))
        f = shear_band.fit_band(x, v)
        assert f.ok
        assert abs(f.a_c - xc) < 0.15e-3, trial
        assert abs(f.width - w) < 0.05 * w, trial
        assert f.a_c_err < 0.15e-3 and f.width_err < 0.05 * w


def test_fit_of_a_decreasing_circular_profile_and_fixed_plateaus():
    """omega(r) of the circular cell falls from Omega (inside) to 0 (outside)."""
    r = np.arange(101e-3, 180e-3, 2e-3)
    omega = 2 * math.pi / 600
    u = omega * (0.5 - 0.5 * shear_band.erf((r - 148e-3) / 5e-3))
    f = shear_band.fit_band(r, u)
    assert f.ok and f.amplitude == pytest.approx(-omega, rel=1e-6)
    assert f.a_c == pytest.approx(148e-3, abs=1e-8) and f.width == pytest.approx(5e-3, rel=1e-6)
    f2 = shear_band.fit_band(r, u, u_low=omega, u_high=0.0)
    assert f2.ok and f2.a_c == pytest.approx(148e-3, abs=1e-8) and (f2.u_low, f2.u_high) == (omega, 0.0)


def test_fit_refuses_flat_or_short_profiles():
    x = np.linspace(0, 0.05, 20)
    assert not shear_band.fit_band(x, np.full(20, 0.3)).ok
    short = shear_band.fit_band(x[:3], x[:3])
    assert not short.ok and "too few" in short.message
    with_nan = shear_band.erf_profile(x, 0.025, 0.004, 0, 1)
    with_nan[[2, 7]] = np.nan
    f = shear_band.fit_band(x, with_nan)
    assert f.ok and f.n_points == 18 and f.a_c == pytest.approx(0.025, abs=1e-8)


def test_literature_law_and_power_law():
    # H = 15 mm, R_s = 150 mm: 1 - R_c/R_s = 0.1^2.5
    assert shear_band.literature_surface_centre(0.015, 0.150) == pytest.approx(0.150 * (1 - 0.1 ** 2.5))
    assert shear_band.literature_surface_centre(0.015, 0.150) == pytest.approx(0.1495257, abs=1e-7)
    z = np.linspace(1e-3, 1e-2, 10)
    assert shear_band.power_law_exponent(z, 3.0 * z ** (2 / 3)) == pytest.approx(2 / 3, rel=1e-10)


def test_command_line_on_synthetic_bins(tmp_path, linear_run_binned):
    bins = tmp_path / "bins.csv"
    p = run_script("bin_liquid.py", "--geometry", "linear", "--atoms", linear_run_binned["atoms"],
                   "--n-windows", "2", "--csv", bins, "--png", "")
    assert p.returncode == 0, p.stderr
    p = run_script("shear_band.py", bins, "--csv", tmp_path / "band.csv", "--png", tmp_path / "band.png")
    assert p.returncode == 0, p.stderr
    t = read_csv(str(tmp_path / "band.csv"))
    spec = linear_run_binned["spec"]
    assert list(t) == list(shear_band.CSV_COLUMNS)
    assert np.all(t["ok"] == 1)
    # the generator's W(z) = W0 + W1 z / Lz at the bin centres, x_c = 25 mm, V = 0.1 m/s
    np.testing.assert_allclose(t["width"], spec["width0"] + spec["width1"] * t["z"] / spec["lz"], rtol=1e-5)
    np.testing.assert_allclose(t["a_c"], spec["x_c"], atol=1e-8)
    np.testing.assert_allclose(t["amplitude"], spec["wall_speed"], rtol=1e-5)
    assert "W ~ z^" in p.stdout
    missing = run_script("shear_band.py", tmp_path / "band.csv", "--csv", tmp_path / "x.csv")
    assert missing.returncode == 1 and "neither an x nor an r column" in missing.stderr


def _band_field_data(rng, noise):
    """A linear-cell-like field: centre 25 -> 23 mm, W 3 -> 8 mm (quadratic in z)."""
    x = np.arange(0.3125e-3, 50e-3, 0.625e-3)
    z = np.arange(0.5e-3, 19e-3, 1e-3)
    X, Z = np.meshgrid(x, z, indexing="ij")
    t = Z / z.max()
    centre = 25e-3 - 2e-3 * t ** 2
    width = 3e-3 + 5e-3 * t
    v = shear_band.erf_profile(X, centre, width, -0.045, 0.045)
    return X, Z, v + noise * rng.standard_normal(v.shape), centre, width


def test_band_field_recovers_a_smooth_band_under_noise():
    """One erf band with centre and ln W quadratic in z, fitted to the whole field with 5 %
    (of V) noise on each point: centre within 0.2 mm at every height, W within 4 % on
    average over the heights and 15 % at the ends (the least constrained: measured 11 % at the
    bottom), the plateaus within 1 % of V. Without noise the fit is exact."""
    rng = np.random.default_rng(5)
    X, Z, v, centre, width = _band_field_data(rng, 0.05 * 0.09)
    f = shear_band.fit_band_field(X, Z, v)
    assert f.ok, f.message
    np.testing.assert_allclose(f.centre(Z[0]), centre[0], atol=0.2e-3)
    rel = f.width(Z[0]) / width[0] - 1
    assert np.mean(np.abs(rel)) < 0.04 and np.max(np.abs(rel)) < 0.15, rel
    assert f.params[6] == pytest.approx(-0.045, abs=0.0009)
    assert f.params[7] == pytest.approx(0.045, abs=0.0009)


def test_band_field_gradients_are_the_derivatives_of_its_velocity():
    rng = np.random.default_rng(6)
    X, Z, v, centre, width = _band_field_data(rng, 0.0)
    f = shear_band.fit_band_field(X, Z, v)
    np.testing.assert_allclose(f.width(Z[0]), width[0], rtol=1e-6)
    np.testing.assert_allclose(f.centre(Z[0]), centre[0], atol=1e-9)
    a, z, h = np.array([22e-3, 25e-3, 31e-3]), np.array([2e-3, 9e-3, 17e-3]), 1e-7
    du_da, du_dz = f.gradients(a, z)
    np.testing.assert_allclose(du_da, (f.velocity(a + h, z) - f.velocity(a - h, z)) / (2 * h), rtol=1e-5)
    np.testing.assert_allclose(du_dz, (f.velocity(a, z + h) - f.velocity(a, z - h)) / (2 * h), rtol=1e-4,
                               atol=1e-6 * np.abs(du_da).max())


def test_band_field_refuses_a_field_without_band():
    """A field at rest (the first snapshot) has no band: ok False with a message."""
    X, Z, _, _, _ = _band_field_data(np.random.default_rng(1), 0.0)
    f = shear_band.fit_band_field(X, Z, np.zeros_like(X))
    assert not f.ok and "row" in f.message
