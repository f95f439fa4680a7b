"""Issue 3, small exact decks: force curve, rupture at s_c, rupture weights,
film handoff, film flow and the suction model."""
import math
from pathlib import Path

import pytest

from harness import calculator, read_local_dump, run_deck

GAMMA = 0.05


@pytest.mark.parametrize("force_law,column", [
    ("willett", "force_willett"),
    ("willett/simple", "force_willett_simple"),
    ("laplace", "force_laplace"),
])
def test_two_grains_follow_the_library_force_curve(force_law, column):
    theta, volume, r1, r2 = 20.0, 1e-10, 0.00085, 0.0007
    run = run_deck("two_grains.in", 1, {"force": force_law, "theta": theta, "volume": volume,
                                        "r1": r1, "r2": r2})
    assert run.returncode == 0, run.output[-3000:]
    rows = [r for r in run.thermo if r["v_gap"] > 0.0 and r["f_liquid[4]"] == 1.0]
    assert len(rows) > 50
    expected = calculator([(r1, r2, volume, r["v_gap"], theta, GAMMA) for r in rows])
    compared = 0
    for row, ref in zip(rows, expected):
        if ref[column] == 0.0:  # beyond the Young-Laplace bridge's existence
            assert row["v_fx1"] == 0.0
            continue
        assert row["v_fx1"] == pytest.approx(ref[column], rel=1e-8)
        compared += 1
    assert compared > 50
    forces = [r["v_fx1"] for r in rows]
    assert all(a >= b for a, b in zip(forces, forces[1:]))  # decreasing with the gap


@pytest.mark.parametrize("rupture", ["lian", "willett"])
def test_two_grains_rupture_at_the_rupture_distance(rupture):
    theta, volume, r = 20.0, 1e-10, 0.00085
    run = run_deck("two_grains.in", 1, {"rupture": rupture, "theta": theta, "volume": volume,
                                        "nsteps": 7000})
    assert run.returncode == 0, run.output[-3000:]
    calc_args = ["--rupture", rupture]
    s_c = calculator([(r, r, volume, 0.0, theta, GAMMA)], calc_args)[0]["rupture_distance"]
    bridged = [r["f_liquid[4]"] for r in run.thermo]
    assert bridged[0] == 1.0 and bridged[-1] == 0.0
    for row in run.thermo:
        assert row["f_liquid[4]"] == (1.0 if row["v_gap"] < s_c else 0.0), row
        if row["v_gap"] >= s_c:
            assert row["v_fx1"] == 0.0
    # the liquid is not lost: both halves are films now
    assert run.last("f_liquid[1]") == pytest.approx(volume, rel=1e-14)
    assert run.last("f_liquid[5]") == 1.0


def chain_run():
    run = run_deck("chain.in", 1, {"volume": 2e-11})
    assert run.returncode == 0, run.output[-3000:]
    return run


def test_rupture_hands_liquid_to_the_other_bridges_with_the_paper_weights():
    run = chain_run()
    V0, theta = 2e-11, 10.0
    radius = {1: 0.0008, 2: 0.00085, 3: 0.00085, 4: 0.0009, 5: 0.00085}
    final = {(int(r[0]), int(r[1])): r for r in read_local_dump(Path(run.workdir) / "bridges.dump")[-1][1]}
    assert set(final) == {(1, 2), (2, 4), (3, 5)}
    # B (atom 2) ruptured towards +x; its other bridges: A-B at -x, B-D at +y
    RB = radius[2]
    L = {1: RB * 2.0, 4: RB * math.sqrt(2.0)}
    pressures = {k: calculator([(RB, radius[k], V0, 0.0, theta, GAMMA)])[0]["pressure_laplace"]
                 for k in (1, 4)}
    weights = {k: (GAMMA / RB - pressures[k]) / L[k] for k in (1, 4)}
    total = sum(weights.values())
    assert final[(1, 2)][5] == pytest.approx(V0 + 0.5 * V0 * weights[1] / total, rel=1e-12)
    assert final[(2, 4)][5] == pytest.approx(V0 + 0.5 * V0 * weights[4] / total, rel=1e-12)
    assert weights[1] != pytest.approx(weights[4], rel=1e-3)  # the weights matter


def test_film_handoff_to_the_next_bridge():
    run = chain_run()
    rows = run.thermo
    ruptured = [r for r in rows if r["f_liquid[5]"] == 1.0]
    before_handoff = [r for r in ruptured if r["f_liquid[6]"] == 0.0]
    assert before_handoff, "C should travel as a film before touching E"
    # C's half of the ruptured bridge waits as film, then forms the bridge C-E
    assert before_handoff[-1]["f_liquid[3]"] == pytest.approx(1e-11, rel=1e-14)
    assert before_handoff[-1]["v_liqC"] == pytest.approx(1e-11, rel=1e-14)
    assert rows[-1]["f_liquid[6]"] == 1.0
    assert rows[-1]["f_liquid[3]"] == 0.0
    final = {(int(r[0]), int(r[1])): r for r in read_local_dump(Path(run.workdir) / "bridges.dump")[-1][1]}
    assert final[(3, 5)][5] == pytest.approx(1e-11, rel=1e-14)
    assert rows[-1]["v_liqC"] == pytest.approx(0.5e-11, rel=1e-14)
    for r in rows:
        assert r["f_liquid[1]"] == pytest.approx(6e-11, rel=1e-14)


def pressure_spread(rows):
    pressures = [r[7] for r in rows]
    mean = sum(pressures) / len(pressures)
    return math.sqrt(sum((p - mean) ** 2 for p in pressures) / len(pressures)) / abs(mean)


@pytest.mark.parametrize("nprocs", [1, 2])
def test_film_flow_equalises_pressures_and_conserves(nprocs):
    start = run_deck("static_packing.in", nprocs, {"mu": 0.0, "nsteps": 1})
    assert start.returncode == 0, start.output[-3000:]
    spread0 = pressure_spread(read_local_dump(Path(start.workdir) / "bridges.dump")[-1][1])
    run = run_deck("static_packing.in", nprocs, {"mu": 3e-10, "nsteps": 2000})
    assert run.returncode == 0, run.output[-3000:]
    rows = read_local_dump(Path(run.workdir) / "bridges.dump")[-1][1]
    assert spread0 > 0.05
    assert pressure_spread(rows) < spread0 / 20.0
    for r in run.thermo:
        assert abs(r["f_liquid[7]"]) < 1e-12


def test_film_flow_stops_when_unstable():
    run = run_deck("static_packing.in", 1, {"mu": 1e-5, "nsteps": 100})
    assert run.returncode != 0
    assert any("film flow" in l and "unstable" in l for l in run.error_lines()), run.output[-2000:]


@pytest.mark.parametrize("nprocs", [1, 2])
def test_suction_model_gives_one_pressure_and_conserves(nprocs):
    run = run_deck("wet_shear.in", nprocs, {"model": "suction", "nsteps": 2000, "wall_speed": 1.0,
                                            "content": 0.002, "thermo_every": 500, "every": 10})
    assert run.returncode == 0, run.output[-3000:]
    rows = read_local_dump(Path(run.workdir) / "bridges.dump")[-1][1]
    P = run.last("f_liquid[8]")
    assert P < 0.0
    assert len(rows) > 100
    for r in rows:  # the dump is written on a solve step (2000 = 200 x every)
        assert r[7] == pytest.approx(P, rel=1e-9)
    for r in run.thermo:
        assert abs(r["f_liquid[7]"]) < 1e-12


def test_no_young_laplace_table_node_is_built_inside_the_run(monkeypatch):
    # Bidisperse grains (radii 0.5 and 0.45 mm): init prepares the nodes of
    # every radius ratio in [rmin, rmax]; a sheared M2 run whose ruptures need
    # bridge pressures of unlike pairs must find them all built (a node costs
    # 0.2-0.9 s of Young-Laplace solves). The cache is off: nodes really built.
    monkeypatch.setenv("LIQUID_FIX_STATS", "1")
    monkeypatch.setenv("LIQUID_TABLE_CACHE", "off")
    run = run_deck("wet_shear.in", 1, {"nsteps": 3000, "wall_speed": 1.0, "content": 0.002,
                                       "thermo_every": 1000})
    assert run.returncode == 0, run.output[-3000:]
    assert run.last("f_liquid[5]") > 10, "bridges ruptured (their pressures were looked up)"
    assert "fix liquid/bridge: 0 Young-Laplace table nodes built during the run" in run.output


# --- M1 against independent references (issue 13) ---------------------------

@pytest.mark.parametrize("r2", [0.00085, 0.0007])
def test_suction_two_touching_grains_take_the_calculators_contact_pressure(r2, tmp_path):
    # One bridge holds all the liquid: its pressure is the Young-Laplace
    # pressure of the total volume at s = 0 (liquid-bridge-calc), and no
    # liquid stays as film.
    from harness import DECKS, write_deck
    theta, volume, r1 = 20.0, 1e-10, 0.00085
    text = (DECKS / "two_grains.in").read_text()
    for old, new in [("initial_volume ${volume}", "initial_volume ${volume} model suction"),
                     ("f_liquid[4] f_liquid[1] f_liquid[5]",
                      "f_liquid[4] f_liquid[1] f_liquid[5] f_liquid[8] f_liquid[3]")]:
        assert old in text
        text = text.replace(old, new)
    run = run_deck(write_deck(text, tmp_path), 1, {"nsteps": 0, "r2": r2, "theta": theta,
                                                    "volume": volume}, workdir=str(tmp_path))
    assert run.returncode == 0, run.output[-3000:]
    row = run.thermo[0]
    assert row["v_gap"] < 0.0 and row["f_liquid[4]"] == 1.0
    expected = calculator([(r1, r2, volume, 0.0, theta, GAMMA)])[0]["pressure_laplace"]
    assert expected < 0.0
    assert row["f_liquid[8]"] == pytest.approx(expected, rel=1e-6)
    assert abs(row["f_liquid[3]"]) <= 1e-9 * volume  # film share about 0
    assert row["f_liquid[1]"] == pytest.approx(volume, rel=1e-14)


def independent_volumes(rows, radius, theta, P):
    """V_i with pressure_laplace(V_i, s_i) = P for every dumped bridge, from
    liquid-bridge-calc alone: each round evaluates the pressure on a grid of
    volumes per bridge (one calculator call for all bridges), keeps the grid
    interval where it crosses P and refines it; the last round interpolates
    linearly in ln V."""
    lo = [math.log(0.5 * r[5]) for r in rows]
    hi = [math.log(2.0 * r[5]) for r in rows]
    points = 16
    for round_ in range(4):
        grids = [[a + (b - a) * k / points for k in range(points + 1)] for a, b in zip(lo, hi)]
        out = calculator([(radius[int(r[0])], radius[int(r[1])], math.exp(x), r[6], theta, GAMMA)
                          for r, grid in zip(rows, grids) for x in grid])
        for n, grid in enumerate(grids):
            p = [o["pressure_laplace"] for o in out[n * (points + 1):(n + 1) * (points + 1)]]
            # suction falls as the volume grows (stable branch); 0 = no bridge
            k = next(k for k in range(points) if p[k] != 0.0 and p[k] < P <= p[k + 1])
            if round_ < 3:
                lo[n], hi[n] = grid[k], grid[k + 1]
            else:
                w = (P - p[k]) / (p[k + 1] - p[k])
                lo[n] = hi[n] = grid[k] + w * (grid[k + 1] - grid[k])
    return [math.exp(x) for x in lo]


def test_suction_packing_pressure_passes_an_independent_root_check(tmp_path):
    # The fix's P must make the Young-Laplace volumes of all dumped bridges
    # (found here independently, from their gaps, by bisection over the
    # calculator) plus the films add up to the total liquid; the film share
    # stays small.
    from harness import DECKS, write_deck
    text = (DECKS / "wet_shear.in").read_text()
    text = text.replace("run             ${nsteps}",
                        "dump grains all custom ${nsteps} ${dumpdir}/grains.dump id radius\n"
                        "run             ${nsteps}")
    run = run_deck(write_deck(text, tmp_path), 1,
                   {"model": "suction", "nsteps": 1000, "wall_speed": 1.0, "content": 0.002,
                    "thermo_every": 500, "every": 10}, workdir=str(tmp_path))
    assert run.returncode == 0, run.output[-3000:]
    rows = read_local_dump(Path(run.workdir) / "bridges.dump")[-1][1]
    grains = read_local_dump(Path(run.workdir) / "grains.dump")[-1][1]
    radius = {int(g[0]): g[1] for g in grains}
    P, total, films = run.last("f_liquid[8]"), run.last("f_liquid[1]"), run.last("f_liquid[3]")
    assert P < 0.0 and len(rows) > 300
    volumes = independent_volumes(rows, radius, 10.0, P)
    for r, v in zip(rows, volumes):
        assert v == pytest.approx(r[5], rel=1e-5)
    assert sum(volumes) + films == pytest.approx(total, rel=1e-5)
    assert 0.0 <= films < 0.02 * total


# --- formation from bridges and film flow, hand computed (issue 13) ---------
# Three equal grains on a line: A and B touch from the start (one bridge of
# V0), C is dry and meets B at about step 200. All three move prescribed
# (fix move), so the gaps are known.
THREE_GRAINS = """atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region box block -0.004 0.008 -0.004 0.004 -0.004 0.004 units box
create_box 1 box
neighbor 0.0002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5.e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global surfaceTension scalar 0.05
fix m6 all property/global contactAngle peratomtype 20
pair_style gran model hertz tangential history cohesion liquid/bridge
pair_coeff * *
timestep 1e-6
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 0.0016999 0 0 units box
create_atoms 1 single 0.003402 0 0 units box
set group all density 2500 diameter 0.0017
group held id 1 2
group moving id 3
fix liquid all liquid/bridge initial_volume 2e-11 formation_volume ${vf} mu ${mu}
fix hold held move linear 0 0 0
fix push moving move linear -0.01 0 0
compute br all liquid/bridge/local
dump bridges all local 1 ${dumpdir}/bridges.dump c_br[1] c_br[2] c_br[3] c_br[4] c_br[5] c_br[6] c_br[7] c_br[8] c_br[9]
dump_modify bridges format "%.0f %.0f %.15e %.15e %.15e %.15e %.15e %.15e %.15e"
thermo_style custom step f_liquid[1] f_liquid[4] f_liquid[6]
thermo_modify format float %.15e
thermo 10
run ${nsteps}
"""
V0, R3 = 2e-11, 0.00085


def formation_snapshot(run):
    """The first dumped step with two bridges, as {(i, j): row}."""
    for step, rows in read_local_dump(Path(run.workdir) / "bridges.dump"):
        if len(rows) == 2:
            return step, {(int(min(r[0], r[1])), int(max(r[0], r[1]))): r for r in rows}
    raise AssertionError("no second bridge formed")


@pytest.mark.parametrize("vf,share", [(8e-12, 0.2), (4e-11, 0.25)])
def test_formation_draws_from_the_grains_bridges_with_the_quarter_cap(vf, share, tmp_path):
    # B has no film: its half of the new bridge, Vf/2, comes from its bridge
    # A-B, at most a quarter of it per step; the dry grain C gives nothing.
    # Vf = 8e-12: B gives 4e-12 = 0.2 V0; Vf = 4e-11: B would give 2e-11 but
    # gives 0.25 V0 = 5e-12 (the cap).
    from harness import write_deck
    run = run_deck(write_deck(THREE_GRAINS, tmp_path), 1, {"vf": vf, "mu": 0.0, "nsteps": 300},
                   workdir=str(tmp_path))
    assert run.returncode == 0, run.output[-3000:]
    step, bridges = formation_snapshot(run)
    assert 150 < step < 300
    assert bridges[(2, 3)][5] == pytest.approx(share * V0, rel=1e-12)
    assert bridges[(1, 2)][5] == pytest.approx((1.0 - share) * V0, rel=1e-12)
    assert run.last("f_liquid[6]") == 1.0
    for r in run.thermo:
        assert r["f_liquid[1]"] == pytest.approx(V0, rel=1e-14)


def test_film_flow_rate_on_two_bridges(tmp_path):
    # In the step it forms, the small bridge B-C (0.2 V0) and A-B (0.8 V0)
    # share grain B; film flow moves dV = mu dt (P_AB - P_BC) into B-C, the
    # pressures being the Young-Laplace ones at the dumped gaps (calculator).
    from harness import write_deck
    mu, dt = 1e-10, 1e-6
    run = run_deck(write_deck(THREE_GRAINS, tmp_path), 1, {"vf": 8e-12, "mu": mu, "nsteps": 300},
                   workdir=str(tmp_path))
    assert run.returncode == 0, run.output[-3000:]
    step, bridges = formation_snapshot(run)
    ab, bc = bridges[(1, 2)], bridges[(2, 3)]
    P_ab, P_bc = (calculator([(R3, R3, v, row[6], 20.0, GAMMA)])[0]["pressure_laplace"]
                  for v, row in ((0.8 * V0, ab), (0.2 * V0, bc)))
    dV = mu * dt * (P_ab - P_bc)
    assert dV > 1e-4 * V0  # a visible flow, into the smaller (more suctioned) bridge
    assert bc[5] == pytest.approx(0.2 * V0 + dV, rel=1e-9)
    assert ab[5] == pytest.approx(0.8 * V0 - dV, rel=1e-9)
    # and on: the next step moves liquid the same way, less as P_BC rises
    later = {(int(min(r[0], r[1])), int(max(r[0], r[1]))): r
             for s, rows in read_local_dump(Path(run.workdir) / "bridges.dump") if s == step + 1
             for r in rows}
    assert 0.0 < later[(2, 3)][5] - bc[5] < dV


def test_film_flow_guard_stops_a_run_that_turns_unstable(tmp_path):
    # Stable at the start (one bridge), but the tiny new bridge B-C (5e-16
    # m^3) makes the explicit film flow unstable: the per-step guard stops
    # the run with the fix's ERROR instead of producing a negative volume.
    from harness import write_deck
    run = run_deck(write_deck(THREE_GRAINS, tmp_path), 1, {"vf": 1e-15, "mu": 3e-10, "nsteps": 300},
                   workdir=str(tmp_path), timeout=120)
    assert run.returncode != 0
    errors = run.error_lines()
    assert errors and "Fix liquid/bridge (id liquid): film flow is unstable" in errors[0], \
        run.output[-2000:]
    assert run.thermo[0]["f_liquid[4]"] == 1.0  # it passed the start-of-run check
