"""tools/paper_runs.sh refuses bad input before it builds or runs anything: RATE_REF, the
rate sweep's reference taken from another run, must be a finished M2 run with mu = 0 at
the fast setting and the sweep's displacement (else the sweep would measure De against
another run's band and compare with the wrong limit)."""

import json
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
GOOD = {"model": "migration", "mu": 0, "disp": 2.0, "pressure": 900, "speed": 0.09}


def _rate(tmp_path, ref):
    return subprocess.run(["bash", str(ROOT / "tools" / "paper_runs.sh"), "rate", str(tmp_path / "out"), "2"],
                          capture_output=True, text=True, env={"PATH": "/usr/bin:/bin", "RATE_REF": str(ref)},
                          cwd=str(tmp_path), timeout=60)


def _ref(tmp_path, finished=True, **settings):
    ref = tmp_path / "ref"
    ref.mkdir()
    (ref / "packed.restart").write_text("")
    if finished:
        (ref / "split_bottom_linear.restart").write_text("")
    (ref / "run.json").write_text(json.dumps(dict(GOOD, **settings)))
    return ref


@pytest.mark.parametrize("settings, message", [
    ({"mu": 0.5}, "mu = 0.5 (needs 0)"),
    ({"disp": 8.0}, "disp = 8.0 (needs 2.0)"),
    ({"model": "suction", "speed": 0.015}, "model = suction (needs migration); speed = 0.015"),
])
def test_rate_ref_of_another_setting_is_refused(tmp_path, settings, message):
    p = _rate(tmp_path, _ref(tmp_path, **settings))
    assert p.returncode == 2, p.stdout + p.stderr
    assert message in p.stderr and "ERROR: RATE_REF=" in p.stderr, p.stderr
    assert not (tmp_path / "out" / "m2_mu0").exists()


def test_rate_ref_that_has_not_finished_is_refused(tmp_path):
    p = _rate(tmp_path, _ref(tmp_path, finished=False))
    assert p.returncode == 2 and "not a finished linear run" in p.stderr, p.stderr
    p = _rate(tmp_path, tmp_path / "nowhere")
    assert p.returncode == 2 and "not a finished linear run" in p.stderr, p.stderr
