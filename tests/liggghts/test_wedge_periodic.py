"""Issue 11: fix wedge/periodic, an angular-periodic sector about z.

Every comparison is against an independent reference: the same grains run in
open space (no sector) or elsewhere in the sector, rotated onto the run under
test with numpy, so that a grain that crossed a face must match the reference
after one rotation by the sector angle."""
import math
import os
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


def match_rotated(reference, test, turn, fields=(POS, VEL, SPIN, FORCE), tol=1e-9):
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
            assert tst["c_liq"][a] == pytest.approx(ref["c_liq"][a], rel=1e-12, abs=1e-24)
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


def test_pair_across_a_face_feels_what_it_feels_inside_the_sector():
    _, inside = pair(0.5 * ALPHA, 1.2, 1)
    _, across = pair(ALPHA - 0.04, 1.2, 1)
    match_rotated(inside, across, ALPHA - 0.04 - 0.5 * ALPHA)
