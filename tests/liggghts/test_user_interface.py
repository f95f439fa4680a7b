"""Issue 10: what a LIGGGHTS user meets first.

- `liggghts-liquid -h` lists the package's styles after LIGGGHTS' own lists,
  in LIGGGHTS' format, and LIGGGHTS' lists are unchanged.
- compute liquid/bridge/local honours its group (bridges with both grains in
  it), on 1 and 2 ranks; the computes' errors name the compute ID.
- input_scripts/example_wet_shear.in writes only into its output folder,
  which it creates, and conserves liquid; its dumps convert to ParaView
  polydata (post/bridges_vtk.py).
"""
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from harness import DECKS, env_path, read_local_dump, run_deck, write_deck

REPO = Path(__file__).resolve().parents[2]
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def help_sections(text):
    """{title: [names]} of the `* title` sections of a -h output, in order,
    as a list of (title, names) (titles may repeat: LIGGGHTS' and ours)."""
    sections, current = [], None
    for line in text.splitlines():
        if line.startswith("* "):
            current = (line[2:].strip(), [])
            sections.append(current)
        elif current is not None and line.strip() and not line.startswith("Styles of"):
            current[1].extend(line.split())
    return sections


@pytest.mark.parametrize("flag", ["-h", "-help"])
def test_help_lists_the_package_styles(flag, tmp_path):
    proc = subprocess.run([env_path("LIQUID_EXE"), flag], cwd=tmp_path, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=120, env=MPI_ENV)
    assert proc.returncode == 0, proc.stdout[-2000:]
    text = proc.stdout
    assert "Command line options" in text
    head, sep, package = text.partition("Styles of the liquid-bridge package")
    assert sep, text[-2000:]
    ours = dict(help_sections(package))
    assert ours["Cohesion models for pair gran:"] == ["liquid/bridge"]
    assert "liquid/bridge" in ours["Fix styles"]
    assert {"liquid/atom", "liquid/bridge/local"} <= set(ours["Compute styles:"])
    # only styles the package added: no stock style in its section
    assert "nve/sphere" not in ours["Fix styles"] and "sjkr" not in ours["Cohesion models for pair gran:"]
    # LIGGGHTS' own lists are all there and untouched (titles as LAMMPS::help() prints them)
    theirs = dict(help_sections(head))
    assert "sjkr" in theirs["Cohesion models for pair gran:"]
    assert "liquid/bridge" not in theirs["Cohesion models for pair gran:"]
    assert "wall/gran" in theirs["Fix styles"] and "nve/sphere" in theirs["Fix styles"]
    assert "pair/gran/local" in theirs["Compute styles:"]
    # same column layout: names padded to 32 characters
    line = next(l for l in package.splitlines() if l.startswith("liquid/atom"))
    assert line.startswith("liquid/atom".ljust(32) + "liquid/bridge/local")
    # -h runs no input and writes no log file
    assert os.listdir(tmp_path) == []


def group_deck(workdir):
    """wet_shear.in with a second compute on the grains of x < 3.5 mm."""
    text = (DECKS / "wet_shear.in").read_text()
    extra = """
region          half block 0 0.0035 INF INF INF INF units box
group           half region half
compute         brhalf half liquid/bridge/local
dump            bhalf all local ${nsteps} ${dumpdir}/bridges_half.dump c_brhalf[1] c_brhalf[2] c_brhalf[3] c_brhalf[4] c_brhalf[5] c_brhalf[6] c_brhalf[7] c_brhalf[8] c_brhalf[9]
dump_modify     bhalf format "%.0f %.0f %.15e %.15e %.15e %.15e %.15e %.15e %.15e"
dump            members half custom ${nsteps} ${dumpdir}/half.dump id
"""
    text = text.replace("run             ${nsteps}", extra + "run             ${nsteps}")
    return write_deck(text, workdir)


def members(path):
    lines = Path(path).read_text().splitlines()
    last = max(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    step = max(k for k, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP"))
    n = int(lines[step + 3])
    return {int(l.split()[0]) for l in lines[last + 1:last + 1 + n]}


@pytest.mark.parametrize("nprocs", [1, 2])
def test_bridge_local_honours_its_group(nprocs):
    workdir = tempfile.mkdtemp(prefix="liquid-group-")
    run = run_deck(group_deck(workdir), nprocs, {"nsteps": 2000, "lx": 6, "ly": 6, "nz": 6,
                                                  "dumpdir": workdir}, workdir=workdir)
    assert run.returncode == 0, run.output[-2000:]
    step_all, all_rows = read_local_dump(Path(workdir) / "bridges.dump")[-1]
    step_half, half_rows = read_local_dump(Path(workdir) / "bridges_half.dump")[-1]
    assert step_all == step_half == 2000
    group = members(Path(workdir) / "half.dump")
    assert 0 < len(group)
    both = [r for r in all_rows if int(r[0]) in group and int(r[1]) in group]
    either = [r for r in all_rows if (int(r[0]) in group) != (int(r[1]) in group)]
    assert len(both) > 0 and len(either) > 0  # the test can tell 'both' from 'either'
    key = lambda r: (min(r[0], r[1]), max(r[0], r[1]))
    assert sorted(map(key, half_rows)) == sorted(map(key, both))
    by_key = {key(r): r for r in both}
    for r in half_rows:
        assert r[2:] == by_key[key(r)][2:]  # same values as the group-all compute


BAD_COMPUTES = [
    ("compute liq all liquid/atom extra", "liq", "takes no arguments"),
    ("compute brx all liquid/bridge/local 3", "brx", "takes no arguments"),
]


@pytest.mark.parametrize("line,cid,message", BAD_COMPUTES)
def test_compute_errors_name_the_compute(line, cid, message):
    workdir = tempfile.mkdtemp(prefix="liquid-bad-")
    text = (DECKS / "wet_shear.in").read_text().replace(
        "run             ${nsteps}", line + "\nrun             ${nsteps}")
    run = run_deck(write_deck(text, workdir), 1, {"nsteps": 10}, workdir=workdir)
    assert run.returncode != 0
    errors = run.error_lines()
    assert errors, run.output[-2000:]
    assert re.match(r"ERROR: Compute liquid/(atom|bridge/local) \(id %s\): .*%s" % (cid, message),
                    errors[0]), errors


@pytest.mark.parametrize("style", ["liquid/atom", "liquid/bridge/local"])
def test_compute_without_the_fix_names_the_compute(style):
    workdir = tempfile.mkdtemp(prefix="liquid-bad-")
    text = (DECKS / "stock_pack.in").read_text().replace(
        "run             ${nsteps}", "compute nofix all %s\nrun             ${nsteps}" % style)
    run = run_deck(write_deck(text, workdir), 1, {"nsteps": 10}, workdir=workdir)
    assert run.returncode != 0
    assert any(l.startswith("ERROR: Compute %s (id nofix): requires a fix liquid/bridge" % style)
               for l in run.error_lines()), run.output[-2000:]


def test_example_deck_is_self_contained(tmp_path):
    """The example deck, shortened, creates its output folder and writes only there."""
    deck = REPO / "input_scripts" / "example_wet_shear.in"
    run = run_deck(str(deck), 2, {"nsteps": 600, "every": 300, "n": 8}, workdir=str(tmp_path))
    assert run.returncode == 0, run.output[-3000:]
    # nothing but the output folder (and the default log, turned off here) in the current folder
    assert sorted(os.listdir(tmp_path)) == ["example_wet_shear"]
    out = tmp_path / "example_wet_shear"
    names = set(os.listdir(out))
    for step in (0, 300, 600):
        assert "atoms.%d.dump" % step in names and "bridges.%d.dump" % step in names
        assert (out / "vtk" / ("atoms_%d.vtk" % step)).is_file()
    assert run.last("f_liquid[4]") > 0  # bridges exist
    assert max(abs(r["f_liquid[7]"]) for r in run.thermo) < 1e-12  # liquid conserved
    # the dumps make ParaView polydata: one line per bridge of the dump
    proc = subprocess.run([sys.executable, str(REPO / "post" / "bridges_vtk.py"),
                           "--atoms", str(out / "atoms.*.dump"), "--bridges",
                           str(out / "bridges.*.dump"), "--out", str(out / "vtk_bridges"),
                           "--dt", "2e-6"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    nrows = len(read_local_dump(out / "bridges.600.dump")[-1][1])
    text = (out / "vtk_bridges" / "bridges_600.vtp").read_text()
    assert 'NumberOfLines="%d"' % nrows in text
    assert "(0 left out" in proc.stdout


def test_example_deck_output_folder_variable(tmp_path):
    deck = REPO / "input_scripts" / "example_wet_shear.in"
    run = run_deck(str(deck), 1, {"nsteps": 100, "every": 100, "n": 6, "out": "mine"},
                   workdir=str(tmp_path))
    assert run.returncode == 0, run.output[-3000:]
    assert sorted(os.listdir(tmp_path)) == ["mine"]
    assert (tmp_path / "mine" / "vtk" / "atoms_100.vtk").is_file()


FIX_FILE_HEADER = ("# step time total_liquid bridge_liquid film_liquid bridges ruptures formations balance "
                   "suction_pressure added removed lost_bridges\n")


def demo_folder(path, liquid):
    """A finished demo's folder: the pipeline's summary, run.json (first shear step 100,
    the fix's file liquid.txt) and the liquid rows given as (step, bridges, ruptures, balance)."""
    import json
    (path / "post").mkdir()
    (path / "post" / "summary.json").write_text(json.dumps({
        "band": {"surface_centre": 0.0251, "width_min": 0.0041, "width_max": 0.0093},
        "depletion": {"value": 0.021}}))
    (path / "run.json").write_text(json.dumps({
        "geometry": "linear", "dt": 2.9e-5, "shear_per_step": 4.35e-7, "first_shear_step": 100,
        "fix_id": "liquid", "liquid_file": "liquid.txt"}))
    (path / "liquid.txt").write_text(FIX_FILE_HEADER + "".join(
        "%d %g 1e-7 1e-7 0 %d %d %d %g 0 0 0 0\n" % (st, st * 2.9e-5, b, r, r + 1000, bal)
        for st, b, r, bal in liquid))


def demo_rows(tmp_path, disp="0.1"):
    proc = subprocess.run([sys.executable, str(REPO / "tools" / "demo_expected.py"), str(tmp_path),
                           disp], stdout=subprocess.PIPE, text=True, check=True)
    rows = {l.split("  ")[1].strip(): l for l in proc.stdout.splitlines() if l.startswith("  ") and
            len(l.split("  ")) > 2}
    return proc.stdout, rows


def test_demo_prints_expected_next_to_obtained(tmp_path):
    """tools/demo_expected.py reads the pipeline's summary, run.json and the fix's file:
    ruptures and conservation from the first shear step on (the wet pre-shear's rows
    before it are left out)."""
    # pre-shear rows (steps 0, 50: 5e-13 is out of range, before the shear), then the shear
    demo_folder(tmp_path, [(0, 9000, 0, 0.0), (50, 11000, 9000, 5e-13), (100, 12000, 15000, -2e-15),
                           (200, 12850, 60000, 4e-15)])
    out, rows = demo_rows(tmp_path)
    assert rows["shear band centre at the surface (slit at 25 mm)"].rstrip().endswith("25.1 mm")
    assert rows["band width W at the surface"].rstrip().endswith("9.3 mm")
    assert rows["depletion of Q_b in the band centre vs its edges"].rstrip().endswith("2.1 %")
    assert rows["bridges at the end"].rstrip().endswith("12850")
    assert rows["total liquid, max relative change"].rstrip().endswith("4.0e-15")
    assert "45000  <- outside the expected range" in out  # 45 000 ruptures during the shear: too many
    assert "Why 0.1 m shows little depletion" in out
    other = subprocess.run([sys.executable, str(REPO / "tools" / "demo_expected.py"), str(tmp_path),
                            "0.3"], stdout=subprocess.PIPE, text=True, check=True).stdout
    assert "for the default 0.1 m only" in other and "outside" not in other


def test_demo_expected_reads_an_old_liquid_log(tmp_path):
    """An older demo folder: no run.json, the deck's fix print liquid.log."""
    demo_folder(tmp_path, [])
    (tmp_path / "run.json").unlink()
    (tmp_path / "liquid.txt").unlink()
    (tmp_path / "liquid.log").write_text(
        "timestep 2.9e-05\nStep v_shear_disp f_liquid[1] f_liquid[2] f_liquid[3] f_liquid[4] "
        "f_liquid[5] f_liquid[6] f_liquid[7] f_liquid[8]\n"
        "100 0 1e-7 1e-7 0 12000 15000 16000 -2e-15 0\n"
        "200 0.1 1e-7 1e-7 0 12850 47000 46000 4e-15 0\n")
    out, rows = demo_rows(tmp_path)
    assert rows["bridges at the end"].rstrip().endswith("12850")
    assert rows["bridge ruptures during the shear (325 per mm)"].rstrip().endswith("32000")
    assert rows["total liquid, max relative change"].rstrip().endswith("4.0e-15")


def test_demo_progress_line_from_run_json_and_the_fix_file(tmp_path):
    """tools/demo.sh --progress: the shear done from the step, run.json's first shear step
    and shear per step (the fix's file has no displacement column); ruptures since then."""
    demo = str(REPO / "tools" / "demo.sh")

    def progress():
        return subprocess.run(["bash", demo, "--progress", str(tmp_path), "0.1"], stdout=subprocess.PIPE,
                              text=True, check=True).stdout.strip()
    assert progress().startswith("before the shear")
    demo_folder(tmp_path, [(0, 9000, 0, 0.0), (50, 11000, 9000, 0.0), (100, 12000, 15000, 0.0),
                           (40100, 12850, 30000, 0.0)])
    (tmp_path / "run.json").rename(tmp_path / "run.later")
    assert progress() == "wet pre-shear: step 40100"  # run.json comes at the start of the shear
    (tmp_path / "run.later").rename(tmp_path / "run.json")
    # (40100 - 100) x 4.35e-7 m = 0.0174 m
    assert progress() == "shear 0.0174 of 0.1 m (17 %), bridges 12850, ruptures 15000"
