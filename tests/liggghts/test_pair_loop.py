"""The package's own granular pair loop (src/granular_pair_liquid.h, issue 25)
against LIGGGHTS' generic one (LIQUID_PAIR_LOOP=liggghts), on the sheared wet
packing: every thermo value and every bridge (partners, point, volume, gap,
pressure, force) must be the same bit for bit, for each contact-model
combination the loop serves, with ruptures, formations and neighbour-list
rebuilds, on 1 and 2 ranks."""
import os
import re

import pytest

from harness import read_local_dump, run_deck

SHEAR = {"nsteps": 6000, "wall_speed": 1.0, "content": 0.01, "thermo_every": 200}
COMBINATIONS = {
    "hertz_history": {},
    "hooke_no_history": {"contact": "model hooke tangential no_history"},
    "hertz_history_epsd2": {"rolling": "rolling_friction epsd2"},
    "hertz_history_cdt": {"rolling": "rolling_friction cdt"},
}


def run_with(loop, nprocs, workdir, **variables):
    os.makedirs(workdir, exist_ok=True)
    env_before = os.environ.get("LIQUID_PAIR_LOOP")
    if loop:
        os.environ["LIQUID_PAIR_LOOP"] = loop
    else:
        os.environ.pop("LIQUID_PAIR_LOOP", None)
    try:
        run = run_deck("wet_shear.in", nprocs, dict(SHEAR, **variables), workdir=str(workdir))
    finally:
        if env_before is None:
            os.environ.pop("LIQUID_PAIR_LOOP", None)
        else:
            os.environ["LIQUID_PAIR_LOOP"] = env_before
    assert run.returncode == 0, run.output[-3000:]
    return run


def loop_stats(run):
    """The loop's counters (LIQUID_PAIR_LOOP_STATS): passes, listing passes,
    pairs in the lists as built, pairs visited, pairs visited in the passes
    between listing ones, summed over the ranks."""
    totals = [0, 0, 0, 0, 0]
    for line in run.output.splitlines():
        m = re.match(r"liquid pair loop: (\d+) passes \((\d+) listing\), (\d+) pairs of the "
                     r"lists, (\d+) visited \((\d+) in the passes between listings\)", line.strip())
        if m:
            totals = [t + int(v) for t, v in zip(totals, m.groups())]
    return totals


def physics_rows(run):
    # every thermo column (the deck prints no timings)
    return [tuple(sorted(row.items())) for row in run.thermo]


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("name", sorted(COMBINATIONS))
def test_own_loop_is_liggghts_loop_bit_for_bit(name, nprocs, tmp_path):
    if nprocs == 2 and name != "hertz_history":
        pytest.skip("one combination on 2 ranks is enough")
    ours = run_with(None, nprocs, tmp_path / "ours", **COMBINATIONS[name])
    theirs = run_with("liggghts", nprocs, tmp_path / "liggghts", **COMBINATIONS[name])
    assert physics_rows(ours) == physics_rows(theirs)
    assert ours.last("f_liquid[5]") > 50, "the comparison needs ruptures"
    a = [(step, sorted(map(tuple, rows)))
         for step, rows in read_local_dump(tmp_path / "ours" / "bridges.dump")]
    b = [(step, sorted(map(tuple, rows)))
         for step, rows in read_local_dump(tmp_path / "liggghts" / "bridges.dump")]
    assert a == b
    assert len(a[-1][1]) > 100


@pytest.mark.parametrize("nfirst", [10, -1])
@pytest.mark.parametrize("nprocs", [1, 2])
def test_own_loop_is_liggghts_loop_across_runs(nprocs, nfirst, tmp_path):
    """A second run after a first one whose only neighbour-list build was
    its setup's: LIGGGHTS sets neighbor->ncalls back to 0 after each run's
    setup build, so the pairs listed in the first run must not pass for the
    second run's (the stale slots broke the circular deck's pre-shear: mass
    ruptures, the liquid balance at 1e-4, bridges lost at a rebuild). With
    nfirst -1 the first run is a `run 0`: the second run's setup builds the
    list again at the same timestep, into the full list the first run's
    listing pass had shortened."""
    ours = run_with(None, nprocs, tmp_path / "ours", nfirst=nfirst)
    theirs = run_with("liggghts", nprocs, tmp_path / "liggghts", nfirst=nfirst)
    builds = [int(m) for m in re.findall(r"Neighbor list builds = (\d+)", ours.output)]
    assert builds[0] == 0, "the first run must rebuild only at its setup"
    assert physics_rows(ours) == physics_rows(theirs)
    assert abs(ours.last("f_liquid[7]")) < 1e-12


@pytest.mark.parametrize("nprocs", [1, 2])
def test_own_loop_visits_only_pairs_that_can_act(nprocs, tmp_path, monkeypatch):
    """The first pass after a rebuild lists the pairs that can touch or hold
    a bridge before the next one; the others (closed, dry, farther apart
    than the skin) are not visited again. The results are those of
    LIGGGHTS' loop (the test above); here: the saving happens."""
    monkeypatch.setenv("LIQUID_PAIR_LOOP_STATS", "1")
    run = run_with(None, nprocs, tmp_path / "ours")
    passes, listing, list_pairs, visited, _ = loop_stats(run)
    builds = [int(m) for m in re.findall(r"Neighbor list builds = (\d+)", run.output)]
    assert passes >= SHEAR["nsteps"] * nprocs
    assert 0 < listing < passes / 20, "one listing pass per rebuild"
    assert listing <= (sum(builds) + len(builds)) * nprocs, (listing, builds)
    assert visited < 0.8 * list_pairs, (visited, list_pairs)


def reach_stats(run):
    """fix liquid/bridge's reach at the end of the run (LIQUID_FIX_STATS):
    its contact_distance_factor, the largest it could grow to, and how many
    times it widened."""
    m = re.search(r"reach: contact_distance_factor ([0-9.eE+-]+) \(for bridges up to [0-9.eE+-]+ "
                  r"m\^3; at most ([0-9.eE+-]+), for max_bridge_volume [0-9.eE+-]+ m\^3\), "
                  r"widened (\d+) times", run.output)
    assert m, run.output[-2000:]
    return float(m.group(1)), float(m.group(2)), int(m.group(3))


def bridge_snapshots(path):
    return [(step, sorted(map(tuple, rows))) for step, rows in read_local_dump(path)]


@pytest.mark.parametrize("nprocs", [1, 2])
def test_reach_following_the_bridges_changes_no_result(nprocs, tmp_path, monkeypatch):
    """`reach bridges` (the neighbour lists reach the bridges present, with
    a margin) against `reach max_bridge_volume` (the default) on the sheared
    wet packing, with a max_bridge_volume far above the bridges: the lists
    lose the farther pairs, which keeps the others in their order, so every
    row and bridge is the same bit for bit (here: with primitive walls;
    LIGGGHTS' mesh walls read the same factor, doc/fix_liquid_bridge.md)."""
    monkeypatch.setenv("LIQUID_FIX_STATS", "1")
    monkeypatch.setenv("LIQUID_PAIR_LOOP_STATS", "1")
    extra = "max_bridge_volume 3e-10"
    follows = run_with(None, nprocs, tmp_path / "bridges", fix_extra=extra + " reach bridges")
    fixed = run_with(None, nprocs, tmp_path / "fixed", fix_extra=extra)
    assert physics_rows(follows) == physics_rows(fixed)
    assert follows.last("f_liquid[5]") > 50, "the comparison needs ruptures"
    a = bridge_snapshots(tmp_path / "bridges" / "bridges.dump")
    assert a == bridge_snapshots(tmp_path / "fixed" / "bridges.dump")
    assert len(a[-1][1]) > 100
    factor, limit, _ = reach_stats(follows)
    assert reach_stats(fixed)[0] == limit  # the fixed reach is the limit
    assert factor < 1.0 + 0.8 * (limit - 1.0), (factor, limit)
    # LIGGGHTS builds shorter lists; the pair loop keeps the same pairs of
    # either (the dormant ones leave the list at its first pass)
    assert loop_stats(follows)[2] < 0.7 * loop_stats(fixed)[2]
    assert loop_stats(follows)[4] == loop_stats(fixed)[4]


def reach_mode(run):
    """fix liquid/bridge's `reach` keyword and what it resolved to at init
    (LIQUID_FIX_STATS)."""
    m = re.search(r"fix liquid/bridge: reach (\S+): (follows the bridges|max_bridge_volume's "
                  r"throughout)", run.output)
    assert m, run.output[-2000:]
    return m.group(1), m.group(2) == "follows the bridges"


def test_reach_auto_follows_the_bridges_unless_walls_read_the_factor(tmp_path, monkeypatch):
    """`reach auto` (the default) follows the bridges in decks/star.in (no
    granular wall, no pair/gran/local compute), bit for bit like `reach
    bridges` and with its widening; in decks/wet_shear.in (fix wall/gran
    primitive walls, which read the contact distance factor) it keeps
    max_bridge_volume's reach throughout, like `reach max_bridge_volume`."""
    monkeypatch.setenv("LIQUID_FIX_STATS", "1")
    runs = {}
    for reach in ("auto", "bridges"):
        os.makedirs(tmp_path / reach)
        runs[reach] = run_deck("star.in", 1, {"volume": 2e-11, "nsteps": 14000, "reach": reach},
                               workdir=str(tmp_path / reach))
        assert runs[reach].returncode == 0, runs[reach].output[-3000:]
    assert reach_mode(runs["auto"]) == ("auto", True)
    assert reach_mode(runs["bridges"]) == ("bridges", True)
    assert physics_rows(runs["auto"]) == physics_rows(runs["bridges"])
    assert reach_stats(runs["auto"]) == reach_stats(runs["bridges"])
    assert reach_stats(runs["auto"])[2] == 1  # it widened, as with `reach bridges`
    walls = run_with(None, 1, tmp_path / "walls")
    assert reach_mode(walls) == ("auto", False)
    factor, limit, widened = reach_stats(walls)
    assert factor == limit and widened == 0


@pytest.mark.parametrize("nprocs", [1, 2])
def test_reach_widens_when_a_bridge_outgrows_it(nprocs, tmp_path, monkeypatch):
    """decks/star.in: five of B's six bridges rupture in one step and A-B
    takes B's halves, 3.5 V, beyond the 2 V the reach was sized for at the
    start; A is then pulled away and A-B must rupture at the rupture
    distance of 3.5 V, as with the reach of max_bridge_volume, with no
    bridge lost and the liquid conserved."""
    monkeypatch.setenv("LIQUID_FIX_STATS", "1")
    volume = 2e-11
    runs = {}
    for reach in ("bridges", "max_bridge_volume"):
        os.makedirs(tmp_path / reach)
        runs[reach] = run_deck("star.in", nprocs, {"volume": volume, "nsteps": 14000,
                                                   "reach": reach},
                               workdir=str(tmp_path / reach))
        assert runs[reach].returncode == 0, runs[reach].output[-3000:]
    follows, fixed = runs["bridges"], runs["max_bridge_volume"]
    assert physics_rows(follows) == physics_rows(fixed)
    assert bridge_snapshots(tmp_path / "bridges" / "bridges.dump") == \
        bridge_snapshots(tmp_path / "max_bridge_volume" / "bridges.dump")
    grown = max(row["c_vmax"] for row in follows.thermo)
    assert grown == pytest.approx(3.5 * volume, rel=1e-12)
    assert follows.last("f_liquid[5]") == 6  # every bridge ruptured, A-B last
    assert follows.last("f_liquid[4]") == 0
    assert abs(follows.last("f_liquid[7]")) < 1e-12
    factor, limit, widened = reach_stats(follows)
    assert widened == 1, follows.output[-2000:]
    assert factor < limit
    assert reach_stats(fixed)[2] == 0
