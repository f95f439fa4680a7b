"""Issue 3: liquid is conserved exactly while a dense wet packing is sheared,
on 1, 2 and 4 ranks, through a restart, and in a box so small that grains
meet periodic images of their neighbours; 1- and 2-rank runs agree."""
import re
from pathlib import Path

import pytest

from harness import DECKS, read_local_dump, run_deck, write_deck

SHEAR = {"nsteps": 50000, "wall_speed": 1.0, "content": 0.001, "thermo_every": 2000}
TOLERANCE = 1e-12  # relative change of total liquid


def assert_conserved(run):
    assert run.returncode == 0, run.output[-3000:]
    total0 = run.thermo[0]["f_liquid[1]"]
    for row in run.thermo:
        assert abs(row["f_liquid[7]"]) < TOLERANCE, row
        assert abs(row["f_liquid[1]"] - total0) <= TOLERANCE * total0, row
        assert row["f_liquid[1]"] == pytest.approx(row["f_liquid[2]"] + row["f_liquid[3]"],
                                                  rel=1e-14)


_runs = {}


def sheared(nprocs):
    if nprocs not in _runs:
        _runs[nprocs] = run_deck("wet_shear.in", nprocs, SHEAR)
    return _runs[nprocs]


@pytest.mark.parametrize("nprocs", [1, 2, 4])
def test_sheared_packing_conserves_liquid(nprocs):
    run = sheared(nprocs)
    assert_conserved(run)
    assert run.last("f_liquid[5]") > 2000, "the test needs thousands of ruptures"
    assert run.last("f_liquid[6]") > 2000


def test_one_and_two_ranks_agree():
    one, two = sheared(1), sheared(2)
    assert one.last("f_liquid[1]") == pytest.approx(two.last("f_liquid[1]"), rel=TOLERANCE)
    # the two runs are different realisations of the same shear flow once
    # round-off has made their trajectories diverge: counts agree to noise
    assert one.last("f_liquid[4]") == pytest.approx(two.last("f_liquid[4]"), rel=0.1)
    assert one.last("f_liquid[5]") == pytest.approx(two.last("f_liquid[5]"), rel=0.25)
    per_bridge = [r.last("f_liquid[2]") / r.last("f_liquid[4]") for r in (one, two)]
    assert per_bridge[0] == pytest.approx(per_bridge[1], rel=0.1)
    # identical until the chaotic divergence of the dynamics sets in
    assert one.thermo[1]["f_liquid[4]"] == two.thermo[1]["f_liquid[4]"]


@pytest.mark.parametrize("nprocs", [2, 4])
def test_events_sent_only_for_the_grains_that_have_them(nprocs, monkeypatch):
    """The fix sends a step's rupture events, weight sums and formation
    supplies to the ghosts only for the grains that have them
    (forward_comm_variable_fix); LIQUID_DENSE_EXCHANGE sends every border
    grain's whole rows. Both runs give every thermo row bit for bit, on 2
    ranks and on 4 (where rows go on to ghosts of ghosts)."""
    runs = {}
    for mode in ("sparse", "dense"):
        if mode == "dense":
            monkeypatch.setenv("LIQUID_DENSE_EXCHANGE", "1")
        else:
            monkeypatch.delenv("LIQUID_DENSE_EXCHANGE", raising=False)
        runs[mode] = run_deck("wet_shear.in", nprocs, dict(SHEAR, nsteps=10000))
        assert_conserved(runs[mode])
    rows = [[tuple(sorted(row.items())) for row in runs[m].thermo] for m in ("sparse", "dense")]
    assert rows[0] == rows[1]
    assert runs["sparse"].last("f_liquid[5]") > 100 and runs["sparse"].last("f_liquid[6]") > 100


@pytest.mark.parametrize("nprocs", [1, 2])
def test_bridge_count_follows_formations_and_ruptures(nprocs, tmp_path):
    """Bridges come only by formation and go only by rupture or a dropped
    history: at every thermo row, bridges = initial + formations - ruptures -
    lost, exactly (counts in halves of pairs held in two copies). M2 sums its
    formations over the ranks only when they are read (fix liquid/bridge's
    flush_formations): the counters stand first in the row here, so that no
    other column's sum comes before them."""
    text = (DECKS / "wet_shear.in").read_text()
    old = [line for line in text.splitlines() if line.startswith("thermo_style")]
    assert len(old) == 1
    text = text.replace(old[0], "variable lost equal f_liquid[11]\n"
                        "thermo_style    custom step f_liquid[6] f_liquid[5] v_lost f_liquid[4] f_liquid[1]")
    run = run_deck(write_deck(text, tmp_path), nprocs, dict(SHEAR, nsteps=10000, thermo_every=500),
                   workdir=str(tmp_path))
    assert run.returncode == 0, run.output[-3000:]
    rows = run.thermo
    assert rows[-1]["f_liquid[6]"] > 100 and rows[-1]["f_liquid[5]"] > 100, rows[-1]
    initial = rows[0]["f_liquid[4]"]
    for r in rows:
        assert r["f_liquid[4]"] == initial + r["f_liquid[6]"] - r["f_liquid[5]"] - r["v_lost"], r


@pytest.mark.parametrize("nprocs", [1, 2])
def test_restart_keeps_every_bridge_and_film(nprocs):
    first = run_deck("wet_shear.in", nprocs, dict(SHEAR, nsteps=10000))
    assert_conserved(first)
    second = run_deck("wet_shear_restart.in", nprocs,
                      {"nsteps": 10000, "wall_speed": 1.0, "thermo_every": 2000},
                      workdir=first.workdir)
    assert_conserved(second)
    start = second.thermo[0]
    end = first.thermo[-1]
    for name in ("f_liquid[1]", "f_liquid[2]", "f_liquid[3]"):  # summed in a new order
        assert start[name] == pytest.approx(end[name], rel=1e-14), name
    for name in ("f_liquid[4]", "f_liquid[5]", "f_liquid[6]"):
        assert start[name] == end[name], name
    assert second.last("f_liquid[5]") > end["f_liquid[5]"]  # it went on rupturing


@pytest.mark.parametrize("nprocs", [1, 2, 4])
def test_small_periodic_box_conserves_liquid(nprocs):
    # 3 x 3 grains across a periodic box: a grain's neighbours and their
    # periodic images are all within its neighbour list, also on 4 ranks.
    run = run_deck("wet_shear.in", nprocs, dict(SHEAR, lx=3, ly=3, nsteps=20000))
    assert_conserved(run)
    assert run.last("f_liquid[5]") > 50


# --- bridge by bridge (issue 13) ---------------------------------------------
# A short sheared run, dumped bridge by bridge (compute liquid/bridge/local:
# tag_i tag_j x y z volume gap pressure force) at its last step.
SHORT = {"wall_speed": 1.0, "thermo_every": 50, "content": 0.001}
N_FIRST = 2000
BRIDGE_DUMP = ('compute br all liquid/bridge/local\n'
               'dump bridges all local {every} ${{dumpdir}}/continued_{n}.dump c_br[1] c_br[2] '
               'c_br[3] c_br[4] c_br[5] c_br[6] c_br[7] c_br[8] c_br[9]\n'
               'dump_modify bridges format "%.0f %.0f %.15e %.15e %.15e %.15e %.15e %.15e %.15e"\n')


def bridges_at_end(path):
    step, rows = read_local_dump(path)[-1]
    return step, {(int(min(r[0], r[1])), int(max(r[0], r[1]))): r for r in rows}


_uninterrupted, _first = {}, {}


def uninterrupted(nprocs, n_continue):
    key = (nprocs, n_continue)
    if key not in _uninterrupted:
        run = run_deck("wet_shear.in", nprocs, dict(SHORT, nsteps=N_FIRST + n_continue))
        assert run.returncode == 0, run.output[-3000:]
        _uninterrupted[key] = run, bridges_at_end(Path(run.workdir) / "bridges.dump")
    return _uninterrupted[key]


def first_part(nprocs):
    if nprocs not in _first:
        _first[nprocs] = run_deck("wet_shear.in", nprocs, dict(SHORT, nsteps=N_FIRST))
        assert _first[nprocs].returncode == 0, _first[nprocs].output[-3000:]
    return _first[nprocs]


def assert_same_bridges(a, b, rel):
    (step_a, ba), (step_b, bb) = a, b
    assert step_a == step_b
    assert set(ba) == set(bb), (sorted(set(ba) - set(bb))[:10], sorted(set(bb) - set(ba))[:10])
    assert len(ba) > 500
    worst = max(abs(ba[k][5] - bb[k][5]) / ba[k][5] for k in ba)
    assert worst <= rel, worst
    return worst


# (ranks writing, ranks reading, steps continued, volume tolerance, the
# counter that must have grown in the window)
RESTART_CASES = [(1, 1, 100, 1e-10, "f_liquid[6]"), (1, 1, 300, 1e-6, "f_liquid[5]"),
                 (2, 2, 300, 1e-6, "f_liquid[5]"), (2, 1, 300, 1e-6, "f_liquid[5]")]


@pytest.mark.parametrize("written,read,n_continue,rel,counter", RESTART_CASES)
def test_restart_continues_bridge_by_bridge(written, read, n_continue, rel, counter):
    # The continued run must be the uninterrupted one: the same bridges, the
    # same ruptures and formations, the same volumes. LIGGGHTS' own restart
    # is not bit-exact (the dry deck with the system liggghts differs by 1e-5
    # in kinetic energy 500 steps after a restart; here the gaps differ by
    # ~1e-10 m after 100 steps), and the chaotic shear flow amplifies that.
    # Bridges that only form keep their volumes exactly (100 steps: within
    # 1e-10, with formations in the window); a rupture shares its liquid by
    # the contact geometry, so after the ruptures of 300 steps the volumes
    # agree to the geometry's ~3e-7 (bound 1e-6).
    first = first_part(written)
    text = (DECKS / "wet_shear_restart.in").read_text()
    assert "run             ${nsteps}" in text
    text = text.replace("run             ${nsteps}",
                        BRIDGE_DUMP.format(every=N_FIRST + n_continue, n=n_continue) + "run ${nsteps}")
    path = Path(first.workdir) / f"continue_{n_continue}_on_{read}.in"
    path.write_text(text)
    second = run_deck(str(path), read, {"nsteps": n_continue, "wall_speed": 1.0, "thermo_every": 50},
                      workdir=first.workdir)
    assert second.returncode == 0, second.output[-3000:]
    reference, reference_bridges = uninterrupted(written, n_continue)
    assert_same_bridges(reference_bridges,
                        bridges_at_end(Path(first.workdir) / f"continued_{n_continue}.dump"), rel)
    for name in ("f_liquid[4]", "f_liquid[5]", "f_liquid[6]"):
        assert second.last(name) == reference.last(name), name
    assert second.last("f_liquid[1]") == pytest.approx(reference.last("f_liquid[1]"), rel=1e-14)
    # the window saw events, else the comparison would be trivial
    assert second.last(counter) > first.last(counter)


def test_one_and_two_ranks_agree_bridge_by_bridge():
    # After 2300 sheared steps with about 180 ruptures, 1 and 2 ranks hold the
    # same bridges; their volumes differ only by the round-off of a different
    # summation order (measured 1e-11).
    one, two = uninterrupted(1, 300), uninterrupted(2, 300)
    assert one[0].last("f_liquid[5]") == two[0].last("f_liquid[5]") > 50
    assert one[0].last("f_liquid[6]") == two[0].last("f_liquid[6]")
    assert_same_bridges(one[1], two[1], 1e-9)


CONTACT_LISTS = re.compile(r"contact lists: (\d+) steps from the pair loop, (\d+) by a pass of the fix")
EXCHANGES = re.compile(r"exchanges on rank 0 so far: (\d+) forwards (\S+) s, (\d+) sums and maxima (\S+) s")


def assert_pair_lists_checked(run, nsteps):
    """The run compared the pair loop's contact list with the fix's own pass
    at every step that used it (LIQUID_FIX_CHECK_CONTACTS: an ERROR on the
    first difference) and used it on nearly every step."""
    assert run.returncode == 0, run.output[-3000:]
    assert not run.error_lines(), run.error_lines()
    found = CONTACT_LISTS.findall(run.output)
    assert found, run.output[-2000:]
    from_pair, by_fix = (sum(int(f[k]) for f in found) for k in (0, 1))
    assert from_pair + by_fix >= nsteps
    assert from_pair > 0.9 * nsteps, (from_pair, by_fix)


@pytest.mark.parametrize("model,nprocs", [("migration", 1), ("migration", 2), ("suction", 2)])
def test_pair_loop_contact_list_is_the_fix_pass(model, nprocs, monkeypatch):
    """cohesion liquid/bridge records the step's bridged and touching pairs in
    the pair loop; the fix walks that list instead of a second neighbour pass.
    It must be the fix's own pass bit for bit (pairs, order, geometry, history
    slot), through ruptures, formations and neighbour rebuilds."""
    monkeypatch.setenv("LIQUID_FIX_CHECK_CONTACTS", "1")
    monkeypatch.setenv("LIQUID_FIX_STATS", "1")
    nsteps = 6000
    extra = {"every": 5} if model == "suction" else {}
    run = run_deck("wet_shear.in", nprocs, dict(SHEAR, nsteps=nsteps, model=model, **extra))
    assert_pair_lists_checked(run, nsteps)
    assert run.last("f_liquid[5]") > 100, "the check needs ruptures"
    # LIQUID_FIX_STATS also times the fix's exchanges: M2 sums its step's
    # counts every step and forwards rows on the steps with events; M1
    # sums at least once per solve (a few per pass)
    forwards, forward_s, reductions, reduction_s = EXCHANGES.findall(run.output)[-1]
    assert int(reductions) >= (nsteps if model == "migration" else nsteps // 5), reductions
    assert float(forward_s) >= 0.0 and float(reduction_s) > 0.0
    if model == "migration":
        assert int(forwards) > 0, forwards


# --- restart files written during a run ---------------------------------------
# LIGGGHTS writes `restart N` files at the end of a step, but its per-grain copy
# of the contact history dates from the rebuild at the step's start: until
# 2026-12-21 such a file held the bridges of the step before, next to the films
# and positions of its own step (an M1 run continued from one stopped with
# "liquid was lost unaccounted"). Every file of a window with ruptures must hold
# exactly the bridges the run had at its step.
N_WRITE, WINDOW = 500, 20  # (ruptures on most steps there)
READ_AT_SETUP = ('compute br all liquid/bridge/local\n'
                 'dump bridges all local 1 ${{dumpdir}}/read_{step}.dump c_br[1] c_br[2] c_br[3] c_br[4] '
                 'c_br[5] c_br[6] c_br[7] c_br[8] c_br[9]\n'
                 'dump_modify bridges format "%.0f %.0f %.15e %.15e %.15e %.15e %.15e %.15e %.15e"\n'
                 'run 0\n')


def volumes(path):
    step, rows = read_local_dump(path)[-1]
    return step, {(int(min(r[0], r[1])), int(max(r[0], r[1]))): r[5] for r in rows if r[5] > 0}


@pytest.mark.parametrize("nprocs", [1, 2])
def test_restart_written_in_a_run_holds_its_own_steps_bridges(nprocs, tmp_path):
    text = (DECKS / "wet_shear.in").read_text()
    run_line = "run             ${nsteps}"
    assert text.count(run_line) == 1
    text = text.replace(run_line, run_line + "\n"
                        "undump bridges\n"
                        "dump each all local 1 ${dumpdir}/run_*.dump c_br[1] c_br[2] c_br[3] c_br[4] c_br[5] "
                        "c_br[6] c_br[7] c_br[8] c_br[9]\n"
                        'dump_modify each format "%.0f %.0f %.15e %.15e %.15e %.15e %.15e %.15e %.15e"\n'
                        "restart 1 ${dumpdir}/in_run.*\n"
                        "thermo 1\n"
                        "run " + str(WINDOW) + "\n")
    first = run_deck(write_deck(text, tmp_path), nprocs, dict(SHORT, nsteps=N_WRITE),
                     workdir=str(tmp_path))
    assert first.returncode == 0, first.output[-3000:]
    rows = [r for r in first.thermo if r["Step"] >= N_WRITE]
    # the window moved liquid: ruptures and formations happened in it
    assert rows[-1]["f_liquid[5]"] > rows[0]["f_liquid[5]"] and rows[-1]["f_liquid[6]"] > rows[0]["f_liquid[6]"]
    reader = (DECKS / "wet_shear_restart.in").read_text()
    assert "read_restart    ${dumpdir}/wet_shear.restart" in reader
    changed = 0
    for step in range(N_WRITE + 1, N_WRITE + WINDOW + 1):
        deck = reader.replace("${dumpdir}/wet_shear.restart", "${dumpdir}/in_run.%d" % step)
        deck = deck.replace("run             ${nsteps}", READ_AT_SETUP.format(step=step))
        path = tmp_path / ("read_%d.in" % step)
        path.write_text(deck)
        back = run_deck(str(path), nprocs, {"wall_speed": 1.0, "thermo_every": 1}, workdir=str(tmp_path))
        assert back.returncode == 0, back.output[-3000:]
        s_run, run_bridges = volumes(tmp_path / ("run_%d.dump" % step))
        s_read, read_bridges = volumes(tmp_path / ("read_%d.dump" % step))
        assert s_run == s_read == step
        assert set(read_bridges) == set(run_bridges), (step, sorted(set(read_bridges) ^ set(run_bridges))[:6])
        assert all(read_bridges[k] == run_bridges[k] for k in run_bridges), step  # bit for bit
        # and the counters of its own step (M2 sums its formations over the
        # ranks when a restart is written, not at every step)
        want = [r for r in first.thermo if r["Step"] == step][-1]
        got = [r for r in back.thermo if r["Step"] == step][0]
        assert (got["f_liquid[5]"], got["f_liquid[6]"]) == (want["f_liquid[5]"], want["f_liquid[6]"]), step
        _, before = volumes(tmp_path / ("run_%d.dump" % (step - 1)))
        changed += before != run_bridges
    assert changed >= 3, changed  # steps whose bridges differed from the step before
