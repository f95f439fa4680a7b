"""Issue 11: fix wedge/periodic, an angular-periodic sector about z.

Every comparison is against an independent reference: the same grains run in
open space (no sector) or elsewhere in the sector, rotated onto the run under
test with numpy, so that a grain that crossed a face must match the reference
after one rotation by the sector angle.

The tests marked `sanitize` (the pair, the cluster, the grain on a wall:
a few thousand steps of two to four grains) also run in the sanitizer build
(ctest liggghts_wedge_periodic_small, pytest -m sanitize); the ring and the
sheared sectors are too long for it."""
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from harness import run_deck, write_deck, DECKS

ALPHA = 0.3  # sector angle of the small decks [rad]


def rot(phi):
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def read_dump(path):
    """Snapshots of a `dump custom` file: list of (step, {column: array})."""
    lines = Path(path).read_text().splitlines()
    snaps, k = [], 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            cols = lines[k + 8].split()[2:]
            rows = np.array([[float(v) for v in l.split()] for l in lines[k + 9:k + 9 + n]])
            snaps.append((step, {c: rows[:, j] for j, c in enumerate(cols)}))
            k += 9 + n
        else:
            k += 1
    return snaps


def vectors(snap, names):
    return np.stack([snap[n] for n in names], axis=1)


POS, VEL, SPIN, FORCE = ("x", "y", "z"), ("vx", "vy", "vz"), ("omegax", "omegay", "omegaz"), (
    "fx", "fy", "fz")


def pair_variables(centre_phi, drift, radius=0.03, z=0.0005):
    """A bridged pair centred at angle centre_phi: in contact (overlap 5 um),
    separating slowly, sliding, spinning, and drifting along phi at `drift`
    [m/s]: 1.2 m/s carries its leading grain through a face 0.04 rad ahead
    after about 400 steps and the other one after about 1600, both while
    the grains still touch."""
    R = rot(centre_phi)
    e_r = R @ np.array([1.0, 0.0, 0.0])
    centre = radius * e_r + np.array([0.0, 0.0, z])
    # the pair's axis: mostly along phi, tilted out of the plane
    axis = R @ np.array([0.3, 0.9, 0.3])
    axis /= np.linalg.norm(axis)
    d = 0.00085 + 0.00075 - 5e-6
    x1, x2 = centre - 0.5 * d * axis, centre + 0.5 * d * axis
    axis *= math.copysign(1.0, drift)
    flight = R @ np.array([0.0, drift, 0.05])
    slide = R @ np.array([0.0, 0.0, 0.08])
    v1, v2 = flight - 0.0005 * axis - slide, flight + 0.0005 * axis + slide
    w1, w2 = R @ np.array([10.0, -20.0, 30.0]), R @ np.array([-40.0, 5.0, 15.0])
    out = {}
    for name, vec in (("x1", x1), ("x2", x2), ("v1", v1), ("v2", v2), ("w1", w1), ("w2", w2)):
        for c, value in zip(("x", "y", "z"), vec):
            key = name + c if name[0] in "vw" else {"x1": "", "x2": ""}[name] + c + name[1]
            out[key] = repr(float(value))
    return out


def run_pair(centre_phi, drift, wedge, nprocs=1, nsteps=4000):
    variables = dict(pair_variables(centre_phi, drift), wedge=wedge, phi_lo=0.0, phi_hi=ALPHA,
                     nsteps=nsteps, every=100)
    run = run_deck("wedge_pair.in", nprocs, variables)
    assert run.returncode == 0, run.output[-3000:]
    return run, read_dump(run.workdir / "grains.dump")


def match_rotated(reference, test, turn, fields=(POS, VEL, SPIN, FORCE), tol=1e-9, liquid_tol=1e-12):
    """Every grain of `test` equals the reference grain rotated by `turn` and
    then by k sector angles, k in {-1, 0, 1} (crossings); returns the k's."""
    ks = []
    for (step_r, ref), (step_t, tst) in zip(reference, test):
        assert step_r == step_t
        xr = vectors(ref, POS) @ rot(turn).T
        xt = vectors(tst, POS)
        k_step = []
        for a in range(len(xr)):
            best = min((-1, 0, 1), key=lambda k: np.linalg.norm(rot(k * ALPHA) @ xr[a] - xt[a]))
            R = rot(turn + best * ALPHA)
            for names in fields:
                scale = max(np.abs(vectors(ref, names)).max(), 1e-30)
                want, got = R @ vectors(ref, names)[a], vectors(tst, names)[a]
                assert np.allclose(got, want, rtol=0, atol=tol * scale), (step_t, a, names, got,
                                                                         want)
            assert tst["c_liq"][a] == pytest.approx(ref["c_liq"][a], rel=liquid_tol, abs=1e-24), (
                step_t, a)
            k_step.append(best)
        ks.append(k_step)
    return ks


_pairs = {}


def pair(centre_phi, drift, wedge, nprocs=1):
    key = (centre_phi, drift, wedge, nprocs)
    if key not in _pairs:
        _pairs[key] = run_pair(centre_phi, drift, wedge, nprocs)
    return _pairs[key]


def crossings(ks):
    """Per grain, the first dump where it is seen through a face."""
    return [next((n for n, k in enumerate(ks) if k[a] != 0), None) for a in range(len(ks[0]))]


@pytest.mark.sanitize
@pytest.mark.parametrize("centre,drift,turn", [(ALPHA - 0.04, 1.2, -1), (0.04, -1.2, +1)])
def test_pair_through_a_face_feels_what_it_feels_in_open_space(centre, drift, turn):
    """A bridged pair in contact, sliding, separating and spinning, flying
    through a face: at every dump each grain has the position, velocity, spin,
    force (normal, tangential, capillary) and liquid of the same pair in open
    space, rotated by the sector angle once it has crossed; the tangential
    springs of both contacts cross with them."""
    _, open_space = pair(centre, drift, 0)
    run, sector = pair(centre, drift, 1)
    ks = match_rotated(open_space, sector, 0.0)
    first = crossings(ks)
    assert None not in first, "both grains must cross the face"
    assert first[0] != first[1], "the pair must straddle the face for a while"
    assert all(turn in k or 0 in k for k in ks)
    assert run.last("f_liquid[4]") == 1, "the bridge survives the crossing"
    assert abs(run.last("f_liquid[7]")) < 1e-12
    # the grains still touch after both crossed: normal and tangential forces
    # act across the face, not only the bridge
    x = vectors(open_space[max(first) + 1][1], POS)
    assert np.linalg.norm(x[0] - x[1]) < 0.00085 + 0.00075


@pytest.mark.sanitize
def test_pair_across_a_face_feels_what_it_feels_inside_the_sector():
    _, inside = pair(0.5 * ALPHA, 1.2, 1)
    _, across = pair(ALPHA - 0.04, 1.2, 1)
    match_rotated(inside, across, ALPHA - 0.04 - 0.5 * ALPHA)


def write_ring_packing(path, alpha=ALPHA, radii_mm=(21.0, 22.2, 23.4, 24.6, 25.8, 27.0, 28.2),
                       layers=4):
    """Rings about z of grains touching along phi and up z (overlap 0.1 %):
    ring k holds n_k grains of chord spacing c_k = 2 r sin(alpha / 2 n_k),
    diameter 1.001 c_k, at phi = (j + 1/2) alpha / n_k, so that the packing
    is periodic under the rotation by alpha. Returns the number of grains."""
    lines, tag = [], 0
    for r_mm in radii_mm:
        r = r_mm * 1e-3
        n = math.ceil(r * alpha / 0.00095)
        chord = 2 * r * math.sin(alpha / (2 * n))
        d = 1.001 * chord
        for m in range(layers):
            z = 0.0006 + m * 0.999 * d
            for j in range(n):
                phi = (j + 0.5) * alpha / n
                tag += 1
                lines.append(f"create_atoms 1 single {r * math.cos(phi)!r} {r * math.sin(phi)!r} "
                             f"{z!r} units box")
                lines.append(f"set atom {tag} density 2500 diameter {d!r}")
    Path(path).write_text("\n".join(lines) + "\n")
    return tag


def test_rigidly_rotating_ring_keeps_its_energy_and_bridges(tmp_path):
    """Periodic in phi the sector's packing is a closed ring; turning it
    rigidly about z (v = Omega x r, spin Omega) through two sector angles,
    every grain crossing the faces twice, it must stay a rigid body: the
    kinetic energy of the rigid rotation (computed here from the grains),
    every bridge, the liquid, each grain's radius and the angle it turned by."""
    alpha, omega, nsteps, dt = 0.2, 5.0, 40000, 2e-6
    n = write_ring_packing(tmp_path / "rings.in", alpha=alpha,
                           radii_mm=(22.0, 23.2, 24.4, 25.6, 26.8, 28.0))
    run = run_deck("wedge_rigid.in", 1, {"grains": tmp_path / "rings.in", "alpha": alpha,
                                         "omega_z": omega, "nsteps": nsteps,
                                         "thermo_every": 1000}, workdir=tmp_path)
    assert run.returncode == 0, run.output[-3000:]
    (_, start), (_, end) = read_dump(tmp_path / "rigid.dump")
    r0 = np.hypot(start["x"], start["y"])
    inertia = 0.4 * start["mass"] * start["radius"] ** 2
    ke_rigid = 0.5 * np.sum(start["mass"] * (omega * r0) ** 2 + inertia * omega ** 2)
    assert run.thermo[0]["KinEng"] + run.thermo[0]["c_rke"] == pytest.approx(ke_rigid, rel=1e-12)
    for row in run.thermo:
        # the ring breathes under its centrifugal load: a few 1e-3 of the energy
        assert row["KinEng"] + row["c_rke"] == pytest.approx(ke_rigid, rel=5e-3), row
        assert row["f_liquid[4]"] == run.thermo[0]["f_liquid[4]"] > 150, row
        assert row["f_liquid[5]"] == 0, row
        assert abs(row["f_liquid[7]"]) < 1e-12
    assert run.last("f_wedge[1]") == 2 * n, "every grain crosses a face twice"
    # Each ring contracts a little under its bridges' pull and turns a little
    # faster (angular momentum): the same for all its grains, wherever they
    # crossed, as rotational symmetry demands.
    r1 = np.hypot(end["x"], end["y"])
    assert np.abs(r1 - r0).max() < 5e-5
    turned = omega * nsteps * dt
    dphi = np.arctan2(end["y"], end["x"]) - np.arctan2(start["y"], start["x"])
    dphi = (dphi - turned + 0.5 * alpha) % alpha - 0.5 * alpha  # modulo the sector
    assert np.abs(dphi).max() < 2e-3
    rings = np.round(r0 * 1e4)
    assert len(set(rings)) == 6
    for ring in set(rings):
        grains = rings == ring
        assert np.ptp(r1[grains]) < 1e-9, ring
        assert np.ptp(dphi[grains]) < 1e-7, ring
    spins = vectors(end, SPIN)
    assert np.abs(spins[:, 2] - omega).max() < 0.05 * omega


STL = Path(__file__).resolve().parents[2] / "tools" / "make_split_bottom_stl.py"
SHEAR = {"nsettle": 3000, "nshear": 12000, "wall_speed": 0.5, "thermo_every": 1000}


def sheared_sector(workdir, nprocs, **extra):
    subprocess.run([sys.executable, str(STL), "circular", "--r-in-mm", "20", "--r-slit-mm", "25",
                    "--r-out-mm", "30", "--wall-height-mm", "6", "--segments", "120",
                    "--outdir", str(workdir)], check=True, stdout=subprocess.DEVNULL)
    run = run_deck("wedge_shear.in", nprocs, dict(SHEAR, stl_dir=workdir, **extra),
                   workdir=workdir)
    assert run.returncode == 0, run.output[-3000:]
    return run


def assert_liquid_conserved(run, total0):
    for row in run.thermo:
        assert abs(row["f_liquid[1]"] - total0) <= 1e-12 * total0, row
        assert abs(row["f_liquid[7]"]) < 1e-12, row
        assert row["f_liquid[1]"] == pytest.approx(row["f_liquid[2]"] + row["f_liquid[3]"],
                                                  rel=1e-14)


_sheared = {}


def sheared(nprocs, tmp_path_factory):
    if nprocs not in _sheared:
        _sheared[nprocs] = sheared_sector(tmp_path_factory.mktemp(f"shear{nprocs}"), nprocs)
    return _sheared[nprocs]


@pytest.mark.parametrize("nprocs", [1, 2])
def test_sheared_sector_conserves_liquid(nprocs, tmp_path_factory):
    """The sector sheared by its rotating inner cylinder and bottom ring
    (meshes moved by fix move/mesh) under gravity, with grains crossing the
    faces and bridges across them forming and rupturing: liquid conserved to
    1e-12 on 1 and 2 ranks (split along z)."""
    run = sheared(nprocs, tmp_path_factory)
    assert_liquid_conserved(run, run.thermo[0]["f_liquid[1]"])
    assert run.last("f_wedge[1]") > 20, "grains must cross the faces"
    assert run.last("f_liquid[5]") > 100 and run.last("f_liquid[6]") > 300
    assert run.last("f_wedge[2]") > 50, "images across the faces"


def test_sheared_sector_one_and_two_ranks_agree(tmp_path_factory):
    one, two = sheared(1, tmp_path_factory), sheared(2, tmp_path_factory)
    assert one.last("f_liquid[1]") == pytest.approx(two.last("f_liquid[1]"), rel=1e-12)
    # the same dynamics until round-off differences grow (chaos): the first
    # thousands of steps agree to round-off
    for k in range(1, 4):
        assert one.thermo[k]["KinEng"] == pytest.approx(two.thermo[k]["KinEng"], rel=1e-9)
        assert one.thermo[k]["f_liquid[4]"] == two.thermo[k]["f_liquid[4]"]
        assert one.thermo[k]["f_wedge[1]"] == two.thermo[k]["f_wedge[1]"]
    assert one.last("f_liquid[4]") == pytest.approx(two.last("f_liquid[4]"), rel=0.1)


def test_events_reach_the_images_as_whole_rows(tmp_path, tmp_path_factory, monkeypatch):
    """With the images of fix wedge/periodic, the events, weight sums and
    formation supplies reach the ghosts only for the grains that have them
    and the images as whole rows turned into their frame: every thermo row
    of the sheared sector on 2 ranks as with whole rows to the ghosts too
    (LIQUID_DENSE_EXCHANGE)."""
    sparse = sheared(2, tmp_path_factory)
    monkeypatch.setenv("LIQUID_DENSE_EXCHANGE", "1")
    dense = sheared_sector(tmp_path, 2)
    assert [tuple(sorted(r.items())) for r in sparse.thermo] == \
        [tuple(sorted(r.items())) for r in dense.thermo]
    assert sparse.last("f_liquid[5]") > 100 and sparse.last("f_wedge[2]") > 50


def test_pair_loop_contact_list_across_the_faces(tmp_path, monkeypatch):
    """The fix walks the contact list the pair loop recorded (images across
    the faces included); on 2 ranks, with grains crossing the faces and
    neighbour rebuilds, it must be the fix's own neighbour pass bit for bit
    (LIQUID_FIX_CHECK_CONTACTS stops the run at the first difference)."""
    monkeypatch.setenv("LIQUID_FIX_CHECK_CONTACTS", "1")
    monkeypatch.setenv("LIQUID_FIX_STATS", "1")
    run = sheared_sector(tmp_path, 2, nshear=4000)
    found = re.findall(r"contact lists: (\d+) steps from the pair loop, (\d+) by a pass", run.output)
    assert found and not run.error_lines(), run.output[-2000:]
    assert int(found[-1][0]) > 0.9 * 4000, found
    assert run.last("f_wedge[1]") > 0 and run.last("f_wedge[2]") > 0, "faces crossed, images"


@pytest.mark.parametrize("nprocs", [1, 2])
def test_restart_of_a_sheared_sector_keeps_its_liquid(nprocs, tmp_path_factory):
    """Continued from the restart file the sheared run wrote (grains just
    outside the sector at that moment are brought back at setup): every
    bridge and film as before, liquid conserved relative to the first start,
    grains still crossing."""
    first = sheared(nprocs, tmp_path_factory)
    total0 = first.thermo[0]["f_liquid[1]"]
    second = sheared_sector(first.workdir, nprocs, nshear=5000, **{"from": "restart"})
    assert_liquid_conserved(second, total0)
    start, end = second.thermo[0], first.thermo[-1]
    assert start["f_liquid[1]"] == pytest.approx(end["f_liquid[1]"], rel=1e-14)
    assert start["f_liquid[4]"] == end["f_liquid[4]"]
    assert start["f_liquid[3]"] == pytest.approx(end["f_liquid[3]"], rel=1e-12, abs=1e-25)
    assert second.last("f_wedge[1]") > 0, "grains cross the faces after the restart"


def test_paper_sector_deck_smoke(tmp_path):
    """input_scripts/split_bottom_sector.in, the paper's sector (radii
    100/150/180 mm, 0.0873 rad) with 5 mm filling instead of 15 and a few
    thousand steps of pour, relaxation and shear, on 2 ranks: every grain
    inserted and kept, liquid conserved to 1e-12 while bridges form and
    rupture."""
    repo = Path(__file__).resolve().parents[2]
    run = run_deck(repo / "input_scripts" / "split_bottom_sector.in", 2,
                   {"outdir": tmp_path / "out", "tools": repo / "tools", "python": sys.executable,
                    "height_mm": 5, "pour_time": 0.05, "relax_time": 0.01, "turns": 0.0003,
                    "preshear_disp": 2e-5,  # a short wet pre-shear (about 70 steps)
                    "ndumps": 2, "nvtk": 1, "nthermo": 6, "nrestart": 2}, workdir=tmp_path)
    assert run.returncode == 0, run.output[-3000:]
    assert "Less insertions than requested" not in run.output
    wet = [row for row in run.thermo if "liquid[7" in row]
    assert len(wet) > 8
    n = wet[0]["Atoms"]
    assert n > 1000
    total0 = wet[0]["f_liquid[1]"]
    for row in wet:
        assert row["Atoms"] == n
        assert abs(row["f_liquid[7]"]) < 1e-12, row
        assert abs(row["f_liquid[1]"] - total0) <= 1e-12 * total0
    assert wet[-1]["f_liquid[6]"] > 100, "bridges form"
    assert (tmp_path / "out" / "split_bottom_sector.restart").exists()
    # run.json for the post tools (the sector's own arc and radii) and the fix's file
    import json
    rs = json.loads((tmp_path / "out" / "run.json").read_text())
    assert rs["geometry"] == "circular" and rs["sector_angle"] == pytest.approx(0.0873, rel=1e-12)
    assert (rs["r_inner"], rs["slit"], rs["r_outer"]) == pytest.approx((0.1, 0.15, 0.18), rel=1e-12)
    assert rs["shear_per_step"] == pytest.approx(rs["dt"] / rs["period"], rel=1e-12)
    assert rs["first_snapshot_at_rest"] is False and rs["preshear"] == pytest.approx(2e-5)
    assert rs["preshear_mode"] == "wet"
    assert "split_bottom_sector: pre-sheared wet for 2e-05 m at the slit" in run.output
    lines = (tmp_path / "out" / rs["liquid_file"]).read_text().splitlines()
    assert lines[0].split()[:4] == ["#", "step", "time", "total_liquid"]
    rows = np.array([[float(w) for w in l.split()] for l in lines[1:]])
    assert np.all(np.abs(rows[:, 8]) < 1e-12)  # balance
    turns = (rows[:, 0] - rs["first_shear_step"]) * rs["shear_per_step"]
    assert np.sum(turns >= 0) >= 3 and turns.max() <= 0.0003 * (1 + 1e-9)
    assert not (tmp_path / "out" / "liquid.log").exists()
    # -var from packing (the rate sweep's sector points, doc/split_bottom_cells.md): the
    # same poured packing, wet again, with film flow (mu > 0), into another folder
    mu = 2e-14
    again = run_deck(repo / "input_scripts" / "split_bottom_sector.in", 2,
                     {"outdir": tmp_path / "again", "tools": repo / "tools", "python": sys.executable,
                      "height_mm": 5, "relax_time": 0.01, "turns": 0.0003, "preshear_disp": 2e-5,
                      "ndumps": 2, "nvtk": 1, "nthermo": 6, "nrestart": 2, "from": "packing",
                      "packing": tmp_path / "out" / "packed.restart", "mu": mu}, workdir=tmp_path)
    assert again.returncode == 0, again.output[-3000:]
    wet2 = [row for row in again.thermo if "liquid[7" in row]
    assert len(wet2) > 8 and all(row["Atoms"] == n for row in wet2)
    assert wet2[0]["Step"] == wet[0]["Step"], "no new pour: the wet stages start at the packing's step"
    for row in wet2:
        assert abs(row["f_liquid[7]"]) < 1e-12, row
        assert abs(row["f_liquid[1]"] - total0) <= 1e-12 * total0
    rs2 = json.loads((tmp_path / "again" / "run.json").read_text())
    assert rs2["mu"] == pytest.approx(mu, rel=1e-12) and rs["mu"] == 0
    assert rs2["first_shear_step"] == rs["first_shear_step"], "the same stages after the packing"


def write_cluster(path, centre_phi, radius=0.03, z=0.001):
    """A wet star of four grains drifting at 1.2 m/s along +phi: B with
    touching, bridged neighbours A (behind it, flying off at 0.5 m/s so that
    their bridge ruptures after about 1300 steps), C (ahead, the first to
    cross a face 0.09 rad ahead of B) and D (above, ahead). B's ruptured liquid goes to
    its bridges with C and D, weighted by their directions from the rupture
    point, while B-C straddles the face."""
    R = rot(centre_phi)
    e_r, e_phi, e_z = R[:, 0], R[:, 1], R[:, 2]
    rad = {"A": 0.0008, "B": 0.00085, "C": 0.00075, "D": 0.0008}
    gap = -5e-6
    xb = radius * e_r + z * e_z
    tilt = (0.97 * e_phi + 0.243 * e_r)
    pos = {"B": xb,
           "A": xb - (rad["A"] + rad["B"] + gap) * tilt,
           "C": xb + (rad["C"] + rad["B"] + gap) * (0.97 * e_phi - 0.243 * e_r),
           "D": xb + (rad["D"] + rad["B"] + gap) * (0.9 * e_z + 0.436 * e_phi)}
    drift = 1.2 * e_phi
    vel = {k: drift.copy() for k in pos}
    vel["A"] = drift - 0.5 * tilt
    spin = {"A": R @ [0, 0, 20.0], "B": R @ [5.0, 0, 0], "C": R @ [0, -8.0, 3.0], "D": R @ [0, 0, 0]}
    lines = []
    for tag, k in enumerate("ABCD", start=1):
        lines.append("create_atoms 1 single %r %r %r units box" % tuple(pos[k]))
        lines.append(f"set atom {tag} density 2500 diameter {2 * rad[k]!r}")
        lines.append(f"group g{tag} id {tag}")
        lines.append("velocity g%d set %r %r %r units box" % ((tag,) + tuple(vel[k])))
        lines.append("set atom %d omegax %r omegay %r omegaz %r" % ((tag,) + tuple(spin[k])))
    Path(path).write_text("\n".join(lines) + "\n")


def run_cluster(tmp_path, centre_phi, wedge):
    workdir = tmp_path / f"cluster_{wedge}"
    workdir.mkdir()
    write_cluster(workdir / "grains.in", centre_phi)
    run = run_deck("wedge_cluster.in", 1, {"grains": workdir / "grains.in", "wedge": wedge,
                                           "phi_lo": 0.0, "phi_hi": ALPHA, "nsteps": 4000,
                                           "every": 100}, workdir=workdir)
    assert run.returncode == 0, run.output[-3000:]
    return run, read_dump(workdir / "grains.dump")


@pytest.mark.sanitize
def test_rupture_next_to_a_face_redistributes_as_in_open_space(tmp_path):
    """A bridge ruptures while the grain's other bridges straddle the face:
    its liquid reaches them with the same weights as in open space (the
    rupture directions forwarded to the images are rotated), grain by grain."""
    centre = ALPHA - 0.09
    open_run, open_space = run_cluster(tmp_path, centre, 0)
    run, sector = run_cluster(tmp_path, centre, 1)
    assert open_run.last("f_liquid[5]") == 1, "the A-B bridge ruptures"
    assert run.last("f_liquid[5]") == 1
    # four grains in contact amplify round-off more than two: 1e-7
    ks = match_rotated(open_space, sector, 0.0, tol=1e-7, liquid_tol=1e-9)
    # at the rupture (the dump after it), C is across the face and B is not
    n_rupture = next(n for n, row in enumerate(open_run.thermo) if row["f_liquid[5]"] == 1)
    assert ks[n_rupture][1] == 0 and ks[n_rupture][2] == -1, ks[n_rupture]
    liquid_b = [snap["c_liq"][1] for _, snap in open_space]
    assert liquid_b[-1] != pytest.approx(liquid_b[0], rel=1e-3), "B's bridges took A-B's liquid"


WALL_HISTORY = ("f_history_walls[1]", "f_history_walls[2]", "f_history_walls[3]")
GRAIN_RADIUS = 0.0008  # of decks/wedge_wall.in


def wall_variables(centre_phi, speed, slip, radius=0.03):
    """A grain at angle centre_phi on the bottom wall, moving along phi at
    `speed` [m/s] and nearly rolling: its spin leaves the contact point
    sliding at `slip` [m/s] along the motion."""
    R = rot(centre_phi)
    x = R @ np.array([radius, 0.0, 0.0])
    e = R @ np.array([0.0, math.copysign(1.0, speed), 0.0])
    v = abs(speed) * e
    # v + w x (-a e_z) = slip e  for  w = (|v| - slip) / a  (e_z x e)
    w = (abs(speed) - slip) / GRAIN_RADIUS * np.cross([0.0, 0.0, 1.0], e)
    return {"x": repr(float(x[0])), "y": repr(float(x[1])), "vx": repr(float(v[0])),
            "vy": repr(float(v[1])), "wx": repr(float(w[0])), "wy": repr(float(w[1]))}


def run_wall(tmp_path, centre_phi, speed, slip, wedge):
    workdir = tmp_path / f"wall_{wedge}"
    workdir.mkdir()
    run = run_deck("wedge_wall.in", 1, dict(wall_variables(centre_phi, speed, slip), wedge=wedge,
                                            phi_lo=0.0, phi_hi=ALPHA, nsettle=5000, nsteps=600,
                                            every=1), workdir=workdir)
    assert run.returncode == 0, run.output[-3000:]
    return read_dump(workdir / "grain.dump")


def contact_slip(snap):
    """Velocity of each grain's contact point with the wall z = 0 [m/s]: LIGGGHTS
    puts it halfway into the overlap, at R - delta / 2 = (R + z) / 2 below the
    centre."""
    a = 0.5 * (snap["radius"] + snap["z"])[:, None] * np.array([0.0, 0.0, -1.0])
    return vectors(snap, VEL) + np.cross(vectors(snap, SPIN), a)


@pytest.mark.sanitize
@pytest.mark.parametrize("centre,speed,turn", [(ALPHA - 0.01, 1.2, -1), (0.01, -1.2, +1)])
def test_grain_through_a_face_drops_its_wall_history(tmp_path, centre, speed, turn):
    """A grain sliding on a flat wall (fix wall/gran, tangential history)
    through a face is rotated by the sector angle: its wall contact must
    start afresh, as a new contact (fix wedge/periodic drops the wall
    histories of the grains it rotates: doc/fix_wedge_periodic.md), not
    carry the tangential spring of its old frame. Until the rotation the
    grain is the open-space grain exactly; in the step of the rotation the
    wall's spring (fix property/atom history_walls) is one step of slip of
    a fresh contact, slip * dt, whereas the open-space grain's spring sits
    at the Coulomb limit, a dozen such steps; then the spring reloads and
    the grain slides on as in open space, rotated."""
    dt, slip = 1e-6, 0.02
    open_space = run_wall(tmp_path, centre, speed, slip, 0)
    sector = run_wall(tmp_path, centre, speed, slip, 1)
    assert len(open_space) == len(sector) == 601
    remapped = None
    for n, ((step_o, o), (step_s, s)) in enumerate(zip(open_space, sector)):
        assert step_o == step_s
        x_o, x_s = vectors(o, POS)[0], vectors(s, POS)[0]
        if np.linalg.norm(rot(turn * ALPHA) @ x_o - x_s) < 1e-9:
            remapped = n
            break
        # not yet rotated (it may be beyond the face until the next neighbour
        # build): the open-space grain, wall spring included
        for names in (POS, VEL, SPIN, FORCE, WALL_HISTORY):
            scale = max(np.abs(vectors(o, names)).max(), 1e-30)
            assert np.allclose(vectors(s, names), vectors(o, names), rtol=0, atol=1e-9 * scale), (
                step_s, names)
    assert remapped is not None and remapped > 0, "the grain must be rotated through the face"
    R = rot(turn * ALPHA)
    h_open = [vectors(o, WALL_HISTORY)[0] for _, o in open_space]
    h_sector = [vectors(s, WALL_HISTORY)[0] for _, s in sector]
    # (the first dump is the set-up, before the first slip)
    assert all(np.linalg.norm(h) > 0 for h in h_open[1:]), "the open-space grain keeps its contact"
    one_step = contact_slip(sector[remapped][1])[0] * dt
    one_step[2] = 0.0
    # the test's premise: the open-space spring is far from a fresh one
    assert np.linalg.norm(h_open[remapped]) > 5 * np.linalg.norm(one_step)
    assert np.allclose(h_sector[remapped], one_step, rtol=0, atol=0.02 * np.linalg.norm(one_step)), (
        "the wall spring of the rotated grain is not that of a fresh contact (a stale wall "
        "history kept through the face?)", h_sector[remapped], one_step, h_open[remapped])
    # The spring reloads to the Coulomb limit, and the grain slides on as in
    # open space, rotated, but for the friction it missed while the spring
    # reloaded (measured: 4e-4 m/s of its 1.2 m/s), a difference that stays
    # as it was once the spring is loaded.
    reloaded = remapped + 40
    dv = [vectors(s, VEL)[0] - R @ vectors(o, VEL)[0] for (_, s), (_, o) in zip(sector, open_space)]
    for n in range(reloaded, len(sector)):
        assert np.allclose(h_sector[n], R @ h_open[n], rtol=0, atol=0.02 * np.linalg.norm(h_open[n])), n
        assert np.linalg.norm(dv[n]) < 1e-3 * abs(speed), n
        assert np.allclose(dv[n], dv[reloaded], rtol=0, atol=1e-9), n
