"""runs_table.py: per-run rows and the group statistics of the C and band tables."""

import json
import math

from conftest import run_script
from postutil import read_csv


def write_summary(folder, sector, centre, width, depletion, liquid_ratio, bridge_ratio, c_liquid=0.1, c_qb=0.05,
                  model="migration"):
    folder.mkdir(parents=True)
    (folder / "run.json").write_text(json.dumps({"sector_angle": sector, "model": model}))
    summary = {"run_dir": str(folder), "run_settings": str(folder / "run.json"),
               "windows": [{"index": 0, "shear_text": "0-1 turns"}],
               "band": {"surface_centre": centre, "surface_width": width},
               "depletion": {"value": depletion},
               "trend": {"liquid_ratio_last": liquid_ratio, "bridge_ratio_last": bridge_ratio},
               "continuum_by_quantity": {"bridge_liquid_content": {"C_mm2": c_liquid},
                                         "bridge_volume_mean": {"C_mm2": c_qb}},
               "conservation": {}}
    (folder / "summary.json").write_text(json.dumps(summary))
    return str(folder)


def test_band_table_groups_runs_and_gives_their_scatter(tmp_path):
    runs = [write_summary(tmp_path / "ring", 6.283, 0.0178, 0.0028, 0.10, 0.85, 0.95),
            write_summary(tmp_path / "s1", 0.785, 0.0176, 0.0026, 0.12, 0.80, 0.93),
            write_summary(tmp_path / "s2", 0.785, 0.0180, 0.0030, 0.08, 0.90, 0.97)]
    out = run_script("runs_table.py", *runs, "--band", "--by", "sector_angle",
                     "--csv", str(tmp_path / "t.csv")).stdout
    assert "sector_angle = 0.785: band centre at the surface [mm]: 17.8, sd 0.2828" in out
    assert "sector_angle = 6.283: depletion [%]: 10, sd n/a" in out
    t = read_csv(str(tmp_path / "t.csv"))
    assert list(t["group"]) == [6.283, 0.785, 0.785]
    assert [round(w, 6) for w in t["width_mm"]] == [2.8, 2.6, 3.0]
    assert math.isclose(t["liquid_ratio"][1], 0.80)


def test_c_table_mean_and_standard_error(tmp_path):
    runs = [write_summary(tmp_path / ("s%d" % k), 0.0873, 0.15, 0.006, 0.5, 0.5, 0.9, c_liquid=c)
            for k, c in enumerate((0.10, 0.12, 0.14))]
    out = run_script("runs_table.py", *runs).stdout
    # mean 0.12, sd 0.02, standard error 0.02 / sqrt(3)
    assert "C fitted to the bridge liquid per volume: 0.12 mm^2, sd 0.02, standard error 0.01155 over 3 run(s)" in out


def test_band_table_by_a_word_key(tmp_path):
    """--by model (a word, not a number): grouped and printed by name; the CSV gives the
    group's index in the printed order (migration, suction)."""
    runs = [write_summary(tmp_path / "m2a", 0.0873, 0.147, 0.004, 0.30, 0.60, 0.95),
            write_summary(tmp_path / "m1", 0.0873, 0.148, 0.004, 0.05, 0.95, 0.93, model="suction"),
            write_summary(tmp_path / "m2b", 0.0873, 0.149, 0.006, 0.40, 0.70, 0.97)]
    p = run_script("runs_table.py", *runs, "--band", "--by", "model", "--csv", str(tmp_path / "t.csv"))
    assert p.returncode == 0, p.stderr
    assert "model = migration: band/outside liquid ratio: 0.65, sd 0.07071" in p.stdout
    assert "model = suction: depletion [%]: 5, sd n/a" in p.stdout
    assert list(read_csv(str(tmp_path / "t.csv"))["group_index"]) == [0, 1, 0]


def test_rigid_extrapolation_is_the_intercept_in_p_over_e(tmp_path):
    """C linear in P/E through runs at P = 900 Pa and E = 3e6, 1e7, 3e7 (and one at P = 100 Pa,
    E = 3e6): the intercept and its standard error are numpy's least squares ones; with
    C exactly linear the intercept is exact."""
    import numpy as np
    pe, cs = [], []
    runs = []
    for k, (P, E, c) in enumerate(((900, 3e6, 0.16), (900, 1e7, 0.12), (900, 3e7, 0.105), (100, 3e6, 0.118))):
        d = tmp_path / ("r%d" % k)
        runs.append(write_summary(d, 0.0873, 0.025, 0.006, 0.5, 0.5, 0.9, c_liquid=c, c_qb=0.05 + 100 * P / E))
        rj = json.loads((d / "run.json").read_text())
        rj.update(pressure=P, youngs=E)
        (d / "run.json").write_text(json.dumps(rj))
        pe.append(P / E)
        cs.append(c)
    out = run_script("runs_table.py", *runs, "--extrapolate-rigid").stdout
    (a, c0), cov = np.polyfit(pe, cs, 1, cov="unscaled")
    res = np.array(cs) - (c0 + a * np.array(pe))
    se = math.sqrt(cov[1, 1] * np.sum(res ** 2) / (len(pe) - 2))
    assert ("C fitted to the bridge liquid per volume at P/E -> 0 (rigid grains; linear in P/E over 4 runs, "
            "P/E 3e-05..0.0003): %.4g mm^2, standard error %.4g" % (c0, se)) in out
    assert "C fitted to Q_b at P/E -> 0 (rigid grains; linear in P/E over 4 runs, P/E 3e-05..0.0003): 0.05 mm^2" \
        in out


def stiffness_runs(tmp_path, points):
    runs = []
    for k, (P, E, c, cq) in enumerate(points):
        d = tmp_path / ("E%d" % k)
        runs.append(write_summary(d, 0.0873, 0.025, 0.006, 0.5, 0.5, 0.9, c_liquid=c, c_qb=cq))
        rj = json.loads((d / "run.json").read_text())
        rj.update(pressure=P, youngs=E)
        (d / "run.json").write_text(json.dumps(rj))
    return runs


def test_rigid_extrapolation_with_the_seeds_scatter_and_its_figure(tmp_path):
    """--seed-scatter: the seeds' sd is every point's error, so the intercept's standard error
    is sd * sqrt(1/n + mean(x)^2 / Sxx) whatever the points' own scatter, and chi^2 per dof
    compares the line's residuals with it; --fit-json feeds figures.py stiffness; the CSV has
    P/E."""
    import numpy as np
    seeds = [write_summary(tmp_path / ("seed%d" % k), 0.0873, 0.025, 0.006, 0.5, 0.5, 0.9, c_liquid=c, c_qb=cq)
             for k, (c, cq) in enumerate(((0.14, 0.10), (0.16, 0.12), (0.18, 0.11)))]
    p = run_script("runs_table.py", *seeds, "--csv", str(tmp_path / "seeds.csv"))
    assert p.returncode == 0, p.stderr
    points = ((900, 3e6, 0.16, 0.11), (900, 1e7, 0.13, 0.09), (900, 3e7, 0.11, 0.085))
    runs = stiffness_runs(tmp_path, points)
    fit_json = tmp_path / "fit.json"
    p = run_script("runs_table.py", *runs, "--extrapolate-rigid", "--seed-scatter", str(tmp_path / "seeds.csv"),
                   "--fit-json", str(fit_json), "--csv", str(tmp_path / "st.csv"))
    assert p.returncode == 0, p.stderr
    x = np.array([P / E for P, E, _, _ in points])
    y = np.array([c for _, _, c, _ in points])
    sd = float(np.std([0.14, 0.16, 0.18], ddof=1))  # 0.02
    (a, c0) = np.polyfit(x, y, 1)
    se = sd * math.sqrt(1 / 3 + x.mean() ** 2 / np.sum((x - x.mean()) ** 2))
    chi2 = float(np.sum((y - c0 - a * x) ** 2)) / sd ** 2 / (3 - 2)
    fit = json.loads(fit_json.read_text())
    assert math.isclose(fit["C_liquid"]["C0_mm2"], c0, rel_tol=1e-9)
    assert math.isclose(fit["C_liquid"]["se_mm2"], se, rel_tol=1e-9)
    assert math.isclose(fit["C_liquid"]["chi2_per_dof"], chi2, rel_tol=1e-9)
    assert math.isclose(fit["C_qb"]["sigma_mm2"], 0.01, rel_tol=1e-9)
    assert "errors: the seeds' sd 0.02 mm^2 per point, chi^2 per dof %.4g" % chi2 in p.stdout
    assert [round(v, 12) for v in read_csv(str(tmp_path / "st.csv"))["p_over_e"]] == [round(v, 12) for v in x]
    png = tmp_path / "stiffness.png"
    p = run_script("figures.py", "stiffness", "--fit", str(fit_json), "--extra", "default=%s" % (tmp_path / "st.csv"),
                   "--out", str(png))
    assert p.returncode == 0, p.stderr
    assert png.stat().st_size > 10000
    # a fit without its flag, and a seeds table of one run, are refused with a message
    p = run_script("runs_table.py", *runs, "--seed-scatter", str(tmp_path / "seeds.csv"))
    assert p.returncode != 0 and "--extrapolate-rigid" in p.stderr
    p = run_script("runs_table.py", seeds[0], "--csv", str(tmp_path / "one.csv"))
    p = run_script("runs_table.py", *runs, "--extrapolate-rigid", "--seed-scatter", str(tmp_path / "one.csv"))
    assert p.returncode != 0 and "at least 2 runs" in p.stderr
