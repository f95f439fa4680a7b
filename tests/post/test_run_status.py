"""post/run_status.py: where the runs of a sweep stand (finished, kept, how far, not
started), from run folders made by hand: the shear of the last row of the fix's file
against the deck's disp, the last CPULeft of the screen, the newest restart's age."""

import json
import os
import time

import pytest

from conftest import run_script
from postutil import read_csv
from test_deborah import make_run

SCREEN = """LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)
    Step    Atoms         KinEng        CPULeft
     100      100              0              0
    Step    Atoms         KinEng       shear_di        CPULeft
     150      100          1e-06           0.05      4200.5
     200      100          1e-06            0.1      3000
Loop time of 12 on 1 procs
"""


def _set(d, **kv):
    path = os.path.join(d, "run.json")
    s = json.load(open(path))
    s.update(kv)
    json.dump(s, open(path, "w"))


def test_status_of_a_sweep(tmp_path):
    out = tmp_path / "sweep"
    done = make_run(str(out / "a_done"))
    open(os.path.join(done, "split_bottom_linear.restart"), "w").close()
    kept = make_run(str(out / "b_kept"), mu=0.0, model="suction")
    open(os.path.join(kept, "KEPT"), "w").close()
    going = make_run(str(out / "c_going"))
    # the last row of liquid.txt is step 200; shear starts at step 100: 100 x 0.004 = 0.4 of 2 m
    _set(going, shear_per_step=0.004, disp=2, shear_unit="m")
    restart = os.path.join(going, "shear.restart.2")
    open(restart, "w").close()
    os.utime(restart, (time.time() - 600, time.time() - 600))
    (out / "c_going.screen").write_text(SCREEN)
    os.makedirs(out / "d_new")
    json.dump({"model": "migration", "mu": 1e-14, "disp": 2}, open(out / "d_new" / "run.json", "w"))
    os.remove(os.path.join(going, "post", "summary.json"))
    view = make_run(str(out / "e_view"))  # a run cut at a shear: never "going on"
    _set(view, view_of=str(tmp_path / "elsewhere" / "long_run"), view_last_step=200, disp=1, shear_unit="m")

    csv = tmp_path / "status.csv"
    p = run_script("run_status.py", str(out), "--csv", str(csv))
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().split("\n")
    assert [w.split()[0] for w in lines[:5]] == ["a_done", "b_kept", "c_going", "d_new", "e_view"]
    assert "finished and post-processed" in lines[0]
    assert "kept" in lines[1] and "suction" in lines[1]
    assert "at 0.4 of 2 m (20 %), step 200" in lines[2], lines[2]
    assert "newest restart 10 min old" in lines[2] and "50 min left at its last thermo line" in lines[2], lines[2]
    assert "not started" in lines[3]
    assert "a view of long_run cut at 1 m" in lines[4], lines[4]
    assert lines[5] == "5 runs: 1 finished, 1 kept, 1 to go on, 1 not started, 1 views of other runs"
    t = read_csv(str(csv))
    assert list(t["state"]) == [0, 1, 2, 3, 4]
    assert t["shear"][2] == pytest.approx(0.4) and t["cpu_left"][2] == pytest.approx(50.0)
    assert list(t["post"]) == [1, 1, 0, 0, 1]


def test_status_of_a_folder_without_runs(tmp_path):
    p = run_script("run_status.py", str(tmp_path))
    assert p.returncode == 1 and "no run.json" in p.stderr
