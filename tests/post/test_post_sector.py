"""tools/paper_runs.sh post-sector on synthetic sector runs: every run post-processed, Fig. 3
with the M2 mean, M1 and the continuum's prediction at the given C and at the paper's, the
trend and the band table by model."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import synthetic
from postutil import read_csv

ROOT = Path(__file__).resolve().parents[2]


def _sector_run(path, seed, depletion, model):
    spec = synthetic.CircularSpec(seed=seed, n_snapshots=4)
    synthetic.make_circular_run(str(path), spec, depletion=depletion)
    info = {"deck": "split_bottom_sector", "geometry": "circular", "label": "synthetic " + model,
            "model": model, "r_inner": spec.r_inner, "slit": 0.150, "r_outer": spec.r_outer,
            "height": spec.lz, "sector_angle": spec.sector, "dt": spec.dt,
            "shear_per_step": spec.dt * spec.omega / (2 * np.pi), "shear_unit": "turns",
            "first_snapshot_at_rest": False, "first_shear_step": 0,
            "atoms_dump": "atoms.*.dump", "bridges_dump": "bridges.*.dump"}
    (path / "run.json").write_text(json.dumps(info))


def test_post_sector_draws_the_prediction_at_the_given_and_the_papers_c(tmp_path, solver_binary):
    out = tmp_path / "out"
    for name, seed, dep, model in (("m2_s1", 2, 0.5, "migration"), ("m2_s2", 3, 0.5, "migration"),
                                   ("m1_s1", 4, 0.1, "suction")):
        _sector_run(out / name, seed, dep, model)
    env = dict(os.environ, LIQUID_CONTINUUM=solver_binary,
               SECTOR_POST_OPTS="--bin-width-mm 4 --n-windows 3 --no-c-of-z")
    p = subprocess.run(["bash", str(ROOT / "tools" / "paper_runs.sh"), "post-sector", str(out), "0.16"],
                       capture_output=True, text=True, env=env, cwd=str(tmp_path))
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    for name in ("m2_s1", "m2_s2", "m1_s1"):
        assert (out / name / "post" / "summary.json").is_file(), name
    # the paper's C is solved for the M2 runs only, without figures
    assert (out / "m2_s1" / "post_paperC" / "profile_C0.0675_uniform.csv").is_file()
    assert not (out / "m1_s1" / "post_paperC").exists()
    assert not (out / "m2_s1" / "post_paperC" / "fig3.png").exists()
    fig = read_csv(str(out / "fig3.csv"))
    for col in ("content_M2", "content_M1", "content_prediction", "content_prediction_2"):
        assert col in fig, col
    # the two predictions differ (C = 0.16 and 0.0675) and each is the mean of the runs' own
    a = read_csv(str(out / "m2_s1" / "post" / "profile_C0.16_uniform.csv"))
    b = read_csv(str(out / "m2_s2" / "post" / "profile_C0.16_uniform.csv"))
    np.testing.assert_allclose(fig["content_prediction"], 0.5 * (a["content"] + b["content"]), rtol=1e-6)
    assert np.nanmax(np.abs(fig["content_prediction"] - fig["content_prediction_2"])) > 0
    for name in ("fig3.png", "trend.png", "band.csv"):
        assert (out / name).stat().st_size > 100, name
    band = (out / "band.txt").read_text()
    assert "model = migration" in band and "model = suction" in band
