"""post/run_view.py: a run cut at a shear holds exactly the dumps and fix rows up to the cut.

A fake sector run: first shear step 100, 0.001 turns per step, dumps on multiples of 250
(steps 100 (the first), 250, 500, 750, 1000, one of them gzipped), fix rows every 50 steps
to step 1100. Cut at 0.65 turns: step 100 + 650 = 750, so dumps 100, 250, 500, 750 and the
rows up to 750; at 1.1 turns (step 1200) the run has not got there.
"""

import gzip
import json
import os

import pytest

from conftest import run_script


def make_run(d):
    os.makedirs(d)
    settings = {"deck": "split_bottom_sector", "geometry": "circular", "first_shear_step": 100, "shear_per_step": 0.001, "shear_unit": "turns",
                "turns": 1.0, "liquid_file": "liquid.txt", "atoms_dump": "atoms.*.dump",
                "bridges_dump": "bridges.*.dump", "dump_every": 250}
    with open(os.path.join(d, "run.json"), "w") as fh:
        json.dump(settings, fh)
    with open(os.path.join(d, "liquid.txt"), "w") as fh:
        fh.write("# step time total_liquid\n")
        for step in range(0, 1101, 50):
            fh.write("%d %g 1e-7\n" % (step, step * 1e-5))
    for step in (100, 250, 500, 750, 1000):
        for kind in ("atoms", "bridges"):
            path = os.path.join(d, "%s.%d.dump" % (kind, step))
            text = "ITEM: TIMESTEP\n%d\n" % step
            if step == 500 and kind == "atoms":
                with gzip.open(path + ".gz", "wt") as fh:
                    fh.write(text)
            else:
                with open(path, "w") as fh:
                    fh.write(text)


def test_view_up_to_a_shear(tmp_path):
    src, dst = str(tmp_path / "run"), str(tmp_path / "view")
    make_run(src)
    p = run_script("run_view.py", src, dst, "--shear", "0.65")
    assert p.returncode == 0, p.stderr
    names = sorted(os.listdir(dst))
    assert names == sorted(["run.json", "liquid.txt", "atoms.100.dump", "atoms.250.dump", "atoms.500.dump.gz",
                            "atoms.750.dump", "bridges.100.dump", "bridges.250.dump", "bridges.500.dump",
                            "bridges.750.dump"])
    assert os.path.islink(os.path.join(dst, "atoms.750.dump"))
    assert os.path.realpath(os.path.join(dst, "atoms.750.dump")) == os.path.realpath(os.path.join(src, "atoms.750.dump"))
    rows = [l.split() for l in open(os.path.join(dst, "liquid.txt")) if not l.startswith("#")]
    assert [int(r[0]) for r in rows] == list(range(0, 751, 50))
    view = json.loads(open(os.path.join(dst, "run.json")).read())
    assert view["turns"] == pytest.approx(0.65) and view["view_last_step"] == 750
    assert view["view_of"] == os.path.abspath(src) and view["dump_every"] == 250
    # again, to a shorter cut in the same folder: the earlier view's later links go
    p = run_script("run_view.py", src, dst, "--step", "300")
    assert p.returncode == 0, p.stderr
    assert sorted(n for n in os.listdir(dst) if ".dump" in n) == sorted(
        ["atoms.100.dump", "atoms.250.dump", "bridges.100.dump", "bridges.250.dump"])
    assert json.loads(open(os.path.join(dst, "run.json")).read())["view_last_step"] == 300


def test_a_run_that_has_not_got_there_is_refused(tmp_path):
    src, dst = str(tmp_path / "run"), str(tmp_path / "view")
    make_run(src)
    p = run_script("run_view.py", src, dst, "--shear", "1.1")
    assert p.returncode != 0
    assert "not at the cut yet" in p.stderr and "1100" in p.stderr and "1200" in p.stderr
    assert not os.path.exists(dst)


def test_a_finished_run_reaches_its_whole_shear(tmp_path):
    """Its fix file ends at step 1100 and its last dump at 1000, but with its final restart
    file (split_bottom_sector.restart) it ran its whole 1 turn: a cut at 1 turn (step 1100)
    is fine, and one just past it is not."""
    src = str(tmp_path / "run")
    make_run(src)
    p = run_script("run_view.py", src, str(tmp_path / "v1"), "--step", "1150")
    assert p.returncode != 0
    open(os.path.join(src, "split_bottom_sector.restart"), "w").close()
    lines = open(os.path.join(src, "liquid.txt")).readlines()
    open(os.path.join(src, "liquid.txt"), "w").writelines(l for l in lines if l.startswith("#") or int(l.split()[0]) <= 1050)
    p = run_script("run_view.py", src, str(tmp_path / "v2"), "--shear", "1.0")
    assert p.returncode == 0, p.stderr
    assert json.loads(open(str(tmp_path / "v2" / "run.json")).read())["view_last_step"] == 1100
    p = run_script("run_view.py", src, str(tmp_path / "v3"), "--step", "1101")
    assert p.returncode != 0 and "not at the cut yet" in p.stderr
