"""post/paper_metric.py: Fig. 3's depletion the paper's way, against hand-computed numbers.

Profile: 32 bins of 2.5 mm (centres 1.25 ... 78.75 mm from the outer wall), content 1 everywhere
except: the bin at 3.75 mm holds 2 (far field), the wall bins 1.25 and 78.75 mm hold 0 (left out
of the far field, and outside the band: not the minimum), the band bins 26.25, 28.75, 31.25 mm
hold 0.5, 0.2, 0.5. Far field: the 5 bins centred in 2-16 mm and the 11 in 50-78 mm, one of
them 2: (15 + 2) / 16 = 1.0625. Minimum 0.2: depletion 1 - 0.2 / 1.0625 = 0.8117647; three
bins: (0.5 + 0.2 + 0.5) / 3 = 0.4, 1 - 0.4 / 1.0625 = 0.6235294.
"""

import csv
import json
import math
import os

import numpy as np
import pytest

from conftest import run_script
import paper_metric as pm


def profile():
    d = 1.25 + 2.5 * np.arange(32)
    y = np.ones(32)
    y[d == 3.75] = 2.0
    y[(d == 1.25) | (d == 78.75)] = 0.0
    y[d == 26.25] = 0.5
    y[d == 28.75] = 0.2
    y[d == 31.25] = 0.5
    return d, y


def test_depletion_by_hand():
    d, y = profile()
    one = pm.paper_depletion(d, y)
    assert one["far"] == pytest.approx(1.0625, rel=1e-12)
    assert one["minimum"] == pytest.approx(0.2)
    assert one["at_mm"] == pytest.approx(28.75)
    assert one["depletion"] == pytest.approx(0.8117647, rel=1e-6)
    three = pm.paper_depletion(d, y, nbins=3)
    assert three["depletion"] == pytest.approx(0.6235294, rel=1e-6)
    # the order of the bins does not matter (fig3.csv runs from the inner wall outwards)
    rev = pm.paper_depletion(d[::-1], y[::-1], nbins=3)
    assert rev["depletion"] == pytest.approx(three["depletion"], rel=1e-12)


def test_inertial_number_by_hand():
    # gamma_dot = 0.15 * 0.1676 / (sqrt(pi) * 0.004) = 3.54593 1/s; P = 2500 * 0.6 * 9.81 * 0.0075
    # = 110.3625 Pa; I = 3.54593 * 0.0017 / sqrt(110.3625 / 2500) = 0.0286905
    i, gdot, p = pm.inertial_number(0.15, -0.1676, 0.004, 0.0017, 0.6, 0.015, 0.0075)
    assert gdot == pytest.approx(3.54593, rel=1e-5)
    assert p == pytest.approx(110.3625, rel=1e-9)
    assert i == pytest.approx(0.0286905, rel=1e-5)


def test_column_profile_rows():
    # two columns (r = 0.1, 0.11 m; r_outer 0.12: 20 and 10 mm from the wall), rows z = 3, 4, 5, 6 mm;
    # z_min 3.4 mm keeps 4, 5 and 6 mm, but no bridge above 5 mm: the 6 mm row is left out too
    r = np.array([0.1, 0.1, 0.1, 0.1, 0.11, 0.11, 0.11, 0.11])
    z = np.array([3, 4, 5, 6, 3, 4, 5, 6]) * 1e-3
    nb = np.array([100, 2, 4, 0, 100, 6, 0, 0], float)
    vol = np.array([1, 1, 3, 1, 1, 2, 2, 5], float)
    dist, prof = pm.column_profile({"r": r, "z": z, "n_bridges": nb, "bin_volume": vol}, "n_bridges",
                                   3.4e-3, 0.12)
    assert list(np.round(dist, 9)) == [20.0, 10.0]
    assert prof == pytest.approx([(2 + 4) / (1 + 3), 6 / (2 + 2)])


def test_profile_csv_cli(tmp_path):
    d, y = profile()
    p = tmp_path / "fig3.csv"
    with open(p, "w") as fh:
        fh.write("distance_from_outer_wall,content_M2\n")
        for a, b in zip(d, y):
            fh.write("%.6g,%.6g\n" % (a * 1e-3, b))
    out = tmp_path / "t.csv"
    r = run_script("paper_metric.py", "--profile-csv", p, "--csv", out)
    assert r.returncode == 0, r.stderr
    assert "81.2 %" in r.stdout and "62.4 %" in r.stdout
    rows = list(csv.DictReader(open(out)))
    assert rows[0]["column"] == "content_M2"
    assert float(rows[0]["depletion"]) == pytest.approx(0.8117647, rel=1e-5)


def test_refuses_empty_far_field():
    with pytest.raises(pm.PostError):
        pm.paper_depletion(np.array([20.0, 30.0]), np.array([1.0, 0.5]))


def test_series_from_bridge_dumps(tmp_path):
    """--series on a fake sector run: one bridge at the centre of each 2.5 mm bin from r = 100 to
    180 mm at z = 5 mm, volume proportional to r (liquid per r dr uniform) except the bin 28.75 mm
    from the outer wall (r = 151.25 mm), which holds a fifth of it and a second bridge of no
    volume; a bridge at z = 2 mm (below 3.4 mm) with a large volume is left out. Liquid:
    1 - 0.2 = 0.8. Bridge number per r dr: 1 / r_k in each bin, 2 / r_k at 151.25 mm; the
    far-field mean of 1 / r_k over its 16 bins, hand-summed below. A snapshot off the dump grid
    (step 150, dump_every 100) is skipped."""
    from conftest import write_dump
    d = tmp_path / "run"
    d.mkdir()
    with open(d / "run.json", "w") as fh:
        json.dump({"r_inner": 0.1, "r_outer": 0.18, "first_shear_step": 0, "dump_every": 100,
                   "shear_per_step": 0.01, "bridges_dump": "bridges.*.dump"}, fh)
    rc = 0.10125 + 0.0025 * np.arange(32)
    rows = []
    for r in rc:
        v = r / 0.15 * 1e-11
        if abs(r - 0.15125) < 1e-9:
            rows.append([1, 2, r, 0.0, 0.005, 0.2 * v, 0, 0, 0])
            rows.append([1, 3, 0.0, r, 0.005, 0.0, 0, 0, 0])  # on the y axis: the same r
        else:
            rows.append([1, 2, r, 0.0, 0.005, v, 0, 0, 0])
    rows.append([4, 5, 0.16, 0.0, 0.002, 1e-6, 0, 0, 0])
    names = ["c_br[%d]" % k for k in range(1, 10)]
    write_dump(str(d / "bridges.100.dump"), [(100, names, rows)], kind="local")
    write_dump(str(d / "bridges.150.dump"), [(150, names, rows[:3])], kind="local")
    out = pm.series_rows(str(d), 3.4e-3)
    assert [r["step"] for r in out] == [100.0]
    assert out[0]["shear"] == pytest.approx(1.0)
    assert out[0]["depletion_paper"] == pytest.approx(0.8, rel=1e-9)
    assert out[0]["minimum_at_mm"] == pytest.approx(28.75)
    # far field: distances 3.75 ... 13.75 mm (r = 176.25 ... 166.25 mm) and 51.25 ... 76.25 mm
    # (r = 128.75 ... 103.75 mm); the band minimum of 1 / r: the largest r in 16-50 mm, 163.75 mm
    # (16.25 mm from the wall), unless 151.25 mm with 2 / r is lower (it is not)
    far_r = [0.17625, 0.17375, 0.17125, 0.16875, 0.16625, 0.12875, 0.12625, 0.12375, 0.12125, 0.11875,
             0.11625, 0.11375, 0.11125, 0.10875, 0.10625, 0.10375]
    far = sum(1 / r for r in far_r) / 16
    assert out[0]["contact_dip_paper"] == pytest.approx(1 - (1 / 0.16375) / far, rel=1e-9)
    assert out[0]["n_bridges"] == 34


def test_band_heights_median_over_sheared_windows():
    """Three windows at two heights (1 and 7 mm): window 0 (the initial state) is left out; at
    7 mm the sheared windows' W are 4, 40 (a misfit) and 5 mm: median 5 mm; at 1 mm 2, 3, 2.5
    mm: 2.5; "last" takes window 3's own fit (5 and 2.5 mm)."""
    band = {"window": np.array([0, 0, 1, 1, 2, 2, 3, 3], float),
            "z": np.array([1, 7, 1, 7, 1, 7, 1, 7], float) * 1e-3,
            "width": np.array([9, 9, 2, 4, 3, 40, 2.5, 5], float) * 1e-3,
            "a_c": np.full(8, 0.149), "amplitude": np.full(8, -0.16), "ok": np.ones(8)}
    med = pm.band_heights(band, [0.0, 0.0075])
    assert [round(z * 1e3, 6) for z, _, _, _ in med] == [1.0, 7.0]
    assert [W * 1e3 for _, W, _, _ in med] == pytest.approx([2.5, 5.0])
    last = pm.band_heights(band, [0.0, 0.0075], which="last")
    assert [W * 1e3 for _, W, _, _ in last] == pytest.approx([2.5, 5.0])
    band["width"][6] = 7e-3
    assert pm.band_heights(band, [0.0], which="last")[0][1] == pytest.approx(7e-3)
    assert pm.band_heights(band, [0.0])[0][1] == pytest.approx(3e-3)


def test_snapshot_profiles_slab():
    """z_max leaves out the bridges above it (a heap over the band): two bridges at r = 151.25
    mm, z = 5 and 16 mm; with z_max = 14 mm only the first counts."""
    r = np.array([0.15125, 0.15125])
    z = np.array([0.005, 0.016])
    v = np.array([1.0, 3.0])
    _, liq_all, n_all = pm.snapshot_profiles(r, z, v, 0.1, 0.18, 3.4e-3)
    _, liq_slab, n_slab = pm.snapshot_profiles(r, z, v, 0.1, 0.18, 3.4e-3, z_max=0.014)
    k = 20  # the bin 150-152.5 mm
    area = 0.5 * (0.1525 ** 2 - 0.15 ** 2)
    assert liq_all[k] == pytest.approx(4.0 / area) and n_all[k] == pytest.approx(2 / area)
    assert liq_slab[k] == pytest.approx(1.0 / area) and n_slab[k] == pytest.approx(1 / area)
    assert liq_slab.sum() == pytest.approx(liq_slab[k])


def test_plot_series_draws_two_lines_per_run(tmp_path):
    rows = [{"run": run, "shear": t, "depletion_paper": d, "contact_dip_paper": c}
            for run, pts in (("a", ((0, 0.0, 0.0), (1, 0.5, 0.2))), ("b", ((0, 0.1, 0.0), (0.5, 0.3, 0.1))))
            for t, d, c in pts]
    out = tmp_path / "s.png"
    ax = pm.plot_series(rows, str(out))
    assert out.stat().st_size > 5000
    lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 1 and ln.get_linestyle() in ("-", "--")]
    data = sorted((ln.get_linestyle(), tuple(ln.get_ydata())) for ln in lines)
    assert ("-", (0.0, 50.0)) in data and ("--", (0.0, 20.0)) in data
    assert ("-", (10.0, 30.0)) in data and ("--", (0.0, 10.0)) in data


def _atoms_rows(omega_drive):
    """Grains of a fake sector (R_s = 150 mm) on the x axis (v_phi = v_y), hand-made omega:
    inner region (r = 110, 120 mm, z = 5 mm) at rest, omega = +-0.1 Omega (sd 0.1 Omega); outer
    (r = 165, 170, 172 mm) omega = Omega (1, 1 +- 0.3 sqrt(3/2)) (sd 0.3 Omega); left out: a
    grain in the band (r = 150 mm) and one below 3 mm (r = 120 mm, z = 1 mm), both with a large
    omega."""
    om = omega_drive
    grains = [(0.110, 0.005, 0.1 * om), (0.120, 0.005, -0.1 * om),
              (0.165, 0.005, om), (0.170, 0.005, om * (1 + 0.3 * math.sqrt(1.5))),
              (0.172, 0.005, om * (1 - 0.3 * math.sqrt(1.5))),
              (0.150, 0.005, 5 * om), (0.120, 0.001, 7 * om)]
    return [[k + 1, 1, r, 0.0, z, 0.0, w * r, 0.0, 8e-4, 0.0] for k, (r, z, w) in enumerate(grains)]


def test_rattling_by_hand(tmp_path):
    """The sd of omega far from the band over Omega, by hand (_atoms_rows): 0.1 inside, 0.3
    outside; the band's grain and the one below 3 mm do not count; a second region pair at
    rest without grains gives NaN. --series --rattling gives it per snapshot, the step without
    an atoms dump NaN."""
    from conftest import write_dump
    period = 150.0
    om = 2 * math.pi / period
    names = "id type x y z vx vy vz radius c_liquid".split()
    cols = {n: np.array([row[k] for row in _atoms_rows(om)]) for k, n in enumerate(names)}
    inner, outer = pm.rattling(cols, om, 0.150, 3e-3)
    assert inner == pytest.approx(0.1, rel=1e-9) and outer == pytest.approx(0.3, rel=1e-9)
    assert all(math.isnan(v) for v in pm.rattling(cols, om, 0.150, 3e-3, regions=((-5.0, -2.0),)))
    d = tmp_path / "run"
    d.mkdir()
    with open(d / "run.json", "w") as fh:
        json.dump({"r_inner": 0.1, "r_outer": 0.18, "slit": 0.150, "period": period, "first_shear_step": 0,
                   "dump_every": 100, "shear_per_step": 0.01}, fh)
    write_dump(str(d / "atoms.100.dump"), [(100, names, _atoms_rows(om))])
    bnames = ["c_br[%d]" % k for k in range(1, 10)]
    bridges = [[1, 2, r, 0.0, 0.005, 1e-11, 0, 0, 0] for r in 0.10125 + 0.0025 * np.arange(32)]
    for step in (0, 100):
        write_dump(str(d / ("bridges.%d.dump" % step)), [(step, bnames, bridges)], kind="local")
    rows = pm.series_rows(str(d), 3.4e-3, with_rattling=True)
    assert [r["step"] for r in rows] == [0.0, 100.0]
    assert math.isnan(rows[0]["rattling_inner"]) and math.isnan(rows[0]["rattling_outer"])
    assert rows[1]["rattling_inner"] == pytest.approx(0.1) and rows[1]["rattling_outer"] == pytest.approx(0.3)
    assert "rattling_inner" not in pm.series_rows(str(d), 3.4e-3)[1]
    csv_path = tmp_path / "series.csv"
    pm.main([str(d), "--series", "--rattling", "--csv", str(csv_path)])
    with open(csv_path) as fh:
        table = list(csv.DictReader(fh))
    assert float(table[1]["rattling_outer"]) == pytest.approx(0.3, rel=1e-5)


def test_run_rows_of_a_noisy_sector_with_and_without_pooled_velocities(tmp_path, solver_binary):
    """A synthetic sector (synthetic.make_circular_run, 5 snapshots) whose grains' omega carries a
    rattling of 0.2 Omega: the row's rattling is that, inside and outside (to 15 %; 2 grains per
    bin, about 250 grains per region); rate_average says which velocities the pipeline used; with
    --rate-average pooled the row's W and band centre are those of the pipeline's band.csv (the
    fits to the pooled velocities), not the median of the windows' own fits."""
    import pipeline
    import synthetic
    from postutil import read_csv
    spec = synthetic.CircularSpec(n_snapshots=5, omega_noise=0.2)
    run = tmp_path / "run"
    synthetic.make_circular_run(str(run), spec, run_json=True)
    rows = {}
    for avg in ("window", "pooled"):
        pipeline.run_pipeline(pipeline.build_parser().parse_args(
            [str(run), "--bin-width-mm", "4", "--solver", solver_binary, "--no-c-of-z", "--no-figures",
             "--rate-average", avg, "--out", str(run / ("post_" + avg))]))
        rows[avg] = pm.run_row(str(run), 3.4e-3, 2500.0, math.nan, "post_" + avg)
    for avg, row in rows.items():
        assert row["rate_average"] == avg
        assert row["rattling_inner"] == pytest.approx(0.2, rel=0.15), row
        assert row["rattling_outer"] == pytest.approx(0.2, rel=0.15), row
    band = read_csv(run / "post_pooled" / "band.csv")
    mid = np.argmin(np.abs(band["z"] - spec.lz / 2))
    assert rows["pooled"]["W_mid_mm"] == pytest.approx(band["width"][mid] * 1e3, rel=1e-9)
    assert rows["pooled"]["W_mid_mm"] != rows["window"]["W_mid_mm"]
