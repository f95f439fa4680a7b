"""The parser and report of the sheared benchmark (bench/shear_report.py),
fed with LIGGGHTS screen output captured from bench/bench_shear.in runs."""
import importlib.util
import os
import pathlib

import pytest

_HERE = pathlib.Path(__file__).resolve().parent
_SPEC = importlib.util.spec_from_file_location("shear_report", _HERE.parents[1] / "bench" / "shear_report.py")
shear_report = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(shear_report)

# stage all on 2 ranks, model m2: the settle run, then the sheared run (the one
# that counts), then /usr/bin/time's line of each rank
SETTLE_THEN_SHEAR = """\
LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown)
Created orthogonal box = (0 0 0) to (0.0168 0.0168 0.0189)
  2 by 1 by 1 MPI processor grid
Created 4096 atoms
Setting up run at Fri Dec 18 09:16:45 2026

Memory usage per processor = 7.50176 Mbytes
    Step    Atoms         KinEng            ztw            CPU 
       0     4096              0       0.016275              0 
    7000     4096  5.8056986e-06     0.01174642      35.328989 
Loop time of 35.329 on 2 procs for 7000 steps with 4096 atoms, finish time Fri Dec 18 09:17:20 2026


Pair  time (%) = 30.1 (85.2)
Nlocal:    2048 ave 2050 max 2046 min
Histogram: 1 0 0 0 0 0 0 0 0 1

Total # of neighbors = 14301
Ave neighs/atom = 3.49146
Neighbor list builds = 40
Dangerous builds = 0
System init for write_data ...
Reading data file ...
  orthogonal box = (0 0 0) to (0.0168 0.0168 0.0189)
  2 by 1 by 1 MPI processor grid
  4096 atoms
  4096 velocities
256 atoms in group bottom
256 atoms in group top
3584 atoms in group bulk
WARNING: New thermo_style command, previous thermo_modify settings will be lost (./src/output.cpp:725)
Setting up run at Fri Dec 18 09:17:31 2026

fix liquid/bridge: 6422 initial bridges of 2.89168e-12 m^3, total liquid 1.85704e-08 m^3, new bridges 1.44584e-13 m^3
Memory usage per processor = 9.35276 Mbytes
    Step    Atoms         KinEng            ztw        bridges            CPU 
       0     4096  7.2226729e-06     0.01174642           6422              0 
     300     4096  1.3378143e-05    0.011718836           7688      11.822468 
Loop time of 11.8322 on 2 procs for 300 steps with 4096 atoms, finish time Fri Dec 18 09:17:43 2026


Pair  time (%) = 0.832403 (7.03509)
Neigh time (%) = 0.0248738 (0.210223)
Comm  time (%) = 2.24279 (18.9551)
Outpt time (%) = 0.00532517 (0.045006)
Other time (%) = 8.72676 (73.7546)

Nlocal:    2048 ave 3269 max 827 min
Histogram: 1 0 0 0 0 0 0 0 0 1
Nghost:    1280.5 ave 1646 max 915 min
Histogram: 1 0 0 0 0 0 0 0 0 1
Neighs:    18657.5 ave 30506 max 6809 min
Histogram: 1 0 0 0 0 0 0 0 0 1

Total # of neighbors = 37315
Ave neighs/atom = 9.11011
Neighbor list builds = 3
Dangerous builds = 0
BENCH_RSS_KB 33296
BENCH_RSS_KB 37344
"""

# stage shear, dry, 1 rank
DRY = """\
LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown)
Reading data file ...
  4096 atoms
Setting up run at Fri Dec 18 09:16:57 2026

Memory usage per processor = 8.23443 Mbytes
    Step    Atoms         KinEng            ztw            CPU 
       0     4096  7.2226729e-06     0.01174642              0 
     300     4096  1.3807099e-05    0.011721513     {cpu} 
Loop time of {loop} on {procs} procs for 300 steps with 4096 atoms, finish time Fri Dec 18 09:16:57 2026


Pair  time (%) = 0.498592 (85.5977)
Total # of neighbors = 14301
Ave neighs/atom = 3.49146
Neighbor list builds = 3
Dangerous builds = 0
BENCH_RSS_KB 33488
"""

FAILED = """\
LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown)
Setting up run at Fri Dec 18 09:16:47 2026

fix liquid/bridge: 50 initial bridges of 4.64934e-11 m^3, total liquid 2.32467e-09 m^3, new bridges 2.32467e-12 m^3
ERROR: Fix liquid/bridge (id liquid): bridges rupture at gaps up to 0.545512 (R_i+R_j) with the margin of one skin, beyond the neighbor list's reach 0.531202 (R_i+R_j); raise max_bridge_volume (src/fix_liquid_bridge.cpp:223)
"""


def dry_log(loop, procs=1):
    return DRY.format(loop=loop, procs=procs, cpu=loop)


def test_last_run_counts_not_the_settling():
    r = shear_report.parse_log(SETTLE_THEN_SHEAR)
    assert r["loop_time"] == 11.8322
    assert (r["procs"], r["steps"], r["atoms"]) == (2, 300, 4096)
    assert r["pss"] == pytest.approx(4096 * 300 / 11.8322)
    assert r["memory_mb"] == 9.35276          # the sheared run's, not the settle run's 7.50176
    assert r["neighbors"] == 37315 and r["neighs_per_atom"] == 9.11011
    assert r["bridges"] == 7688               # last thermo row of the sheared run
    assert r["rss_kb"] == 37344               # the larger rank


def test_dry_log_has_no_bridges():
    r = shear_report.parse_log(dry_log(0.582483))
    assert r["bridges"] is None
    assert r["memory_mb"] == 8.23443 and r["rss_kb"] == 33488
    assert r["pss"] == pytest.approx(4096 * 300 / 0.582483)


def test_failed_run_reports_its_error():
    with pytest.raises(shear_report.LogError, match="raise max_bridge_volume"):
        shear_report.parse_log(FAILED)
    with pytest.raises(shear_report.LogError, match="no 'Loop time'"):
        shear_report.parse_log("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\nSetting up run\n")


def write_case(folder, name, text):
    (folder / name).write_text(text)


def test_ratios_are_paired_by_repetition_and_medians(tmp_path):
    # dry 1 rank: loop 1, 2, 4 s; m2 1 rank: 2.5, 5, 12 s -> paired ratios 2.5, 2.5, 3 -> median 2.5
    # (the ratio of the medians would also be 2.5, but the unpaired min/max ratio would not)
    m2 = SETTLE_THEN_SHEAR.replace("on 2 procs for 300", "on {p} procs for 300").replace("11.8322", "{loop}")
    for rep, (d1, w1, d2, w2) in enumerate([(1, 2.5, 0.8, 2.0), (2, 5, 1.0, 2.0), (4, 12, 2.0, 4.0)], start=1):
        write_case(tmp_path, f"n16_dry_np1_r{rep}.log", dry_log(d1))
        write_case(tmp_path, f"n16_m2_np1_r{rep}.log", m2.format(p=1, loop=w1))
        write_case(tmp_path, f"n16_dry_np2_r{rep}.log", dry_log(d2, procs=2))
        write_case(tmp_path, f"n16_m2_np2_r{rep}.log", m2.format(p=2, loop=w2))
    write_case(tmp_path, "n16_m1_np1_r1.log", FAILED)
    write_case(tmp_path, "notes.txt", "not a case log")
    records = shear_report.read_logs(str(tmp_path))
    assert len(records) == 13
    assert {r["deck"] for r in records} == {"dense"}     # names without a deck: the dense deck
    rows = {(r["model"], r["np"]): r for r in shear_report.summarise(records)}
    assert rows[("dry", 1)]["x_dry"] == 1.0
    assert rows[("m2", 1)]["x_dry"] == pytest.approx(2.5)
    assert rows[("m2", 2)]["x_dry"] == pytest.approx(2.0)      # 2.5, 2, 2
    assert rows[("dry", 2)]["speedup"] == pytest.approx(2.0)   # 1/0.8, 2/1, 4/2
    assert rows[("m2", 2)]["speedup"] == pytest.approx(2.5)    # 1.25, 2.5, 3
    assert rows[("m2", 1)]["pss"] == pytest.approx(4096 * 300 / 5.0)
    assert rows[("m2", 1)]["bridges_per_atom"] == pytest.approx(7688 / 4096)
    assert rows[("m2", 1)]["extra_bytes_per_grain"] == pytest.approx((9.35276 - 8.23443) * 2 ** 20 / 4096)
    assert rows[("m2", 2)]["kb_per_grain"] == pytest.approx(9.35276 * 1024 / 2048)
    assert rows[("m1", 1)]["runs"] == 0 and "max_bridge_volume" in rows[("m1", 1)]["errors"][0]
    text = shear_report.table(shear_report.summarise(records))
    assert "| dense | 4096 | m2 | 1 | 300 | 2.46e+05 (1.02e+05-4.92e+05) | 2.50 |" in text
    assert "FAILED" in text


def test_main_appends_a_section(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    write_case(logs, "n16_dry_np1_r1.log", dry_log(0.5))
    results = tmp_path / "RESULTS.md"
    results.write_text("# Recorded results\n")
    assert shear_report.main([str(logs), "--results", str(results), "--label", "before",
                              "--load-start", "1.00 2.00 3.00", "--json", str(tmp_path / "r.json")]) == 0
    text = results.read_text()
    assert text.startswith("# Recorded results\n")
    assert "## Sheared deck (bench/bench_shear.in, dense): before" in text
    assert "### Dense deck" in text and "Loose deck" not in text
    assert "load average (1, 5, 15 min) 1.00 2.00 3.00 at the start" in text
    assert "| dense | 4096 | dry | 1 | 300 | 2.46e+06 | 1.00 |" in text
    assert os.path.exists(tmp_path / "r.json")


def test_log_names_carry_the_deck(tmp_path):
    write_case(tmp_path, "loose_n16_m2_np2_r3.log", dry_log(1.0, procs=2))
    write_case(tmp_path, "dense_n27_m2laplace_np1_r1.log", dry_log(1.0))
    write_case(tmp_path, "n16_dry_np1_r2.log", dry_log(1.0))
    write_case(tmp_path, "loose_n16_dry_np1.log", dry_log(1.0))        # no repetition: not a case log
    got = sorted((r["deck"], r["n"], r["model"], r["np"], r["rep"]) for r in shear_report.read_logs(str(tmp_path)))
    assert got == [("dense", 16, "dry", 1, 2), ("dense", 27, "m2laplace", 1, 1), ("loose", 16, "m2", 2, 3)]


def _two_decks(folder):
    """Dense and loose logs of the same size, models and ranks, with different
    times and memory: dense dry 1 s (8.23443 MB), m2 2.5 s; loose dry 0.25 s
    (6.5 MB), m2 1.0 s, easo 0.75 s on 1 rank; on 2 ranks only dense has a dry run."""
    m2 = SETTLE_THEN_SHEAR.replace("on 2 procs for 300", "on {p} procs for 300").replace("11.8322", "{loop}")
    write_case(folder, "dense_n16_dry_np1_r1.log", dry_log(1.0))
    write_case(folder, "dense_n16_m2_np1_r1.log", m2.format(p=1, loop=2.5))
    write_case(folder, "loose_n16_dry_np1_r1.log", dry_log(0.25).replace("8.23443", "6.5"))
    write_case(folder, "loose_n16_m2_np1_r1.log", m2.format(p=1, loop=1.0))
    write_case(folder, "loose_n16_easo_np1_r1.log", dry_log(0.75))
    write_case(folder, "dense_n16_dry_np2_r1.log", dry_log(0.6, procs=2))
    write_case(folder, "loose_n16_m2_np2_r1.log", m2.format(p=2, loop=0.8))


def test_decks_are_kept_apart_and_paired_with_their_own_dry_run(tmp_path):
    _two_decks(tmp_path)
    rows = {(r["deck"], r["model"], r["np"]): r for r in shear_report.summarise(shear_report.read_logs(str(tmp_path)))}
    assert len(rows) == 7                                   # the same (n, model, ranks) twice: two rows
    assert rows[("dense", "m2", 1)]["x_dry"] == pytest.approx(2.5)
    assert rows[("loose", "m2", 1)]["x_dry"] == pytest.approx(4.0)      # 1.0 / 0.25, not 1.0 / 1.0
    assert rows[("loose", "easo", 1)]["x_dry"] == pytest.approx(3.0)
    assert rows[("loose", "dry", 1)]["x_dry"] == 1.0
    assert rows[("loose", "m2", 2)]["x_dry"] is None                    # no loose dry run on 2 ranks
    assert rows[("loose", "m2", 2)]["speedup"] == pytest.approx(1.25)   # loose m2, 1 rank over 2 ranks
    assert rows[("loose", "m2", 1)]["extra_bytes_per_grain"] == pytest.approx((9.35276 - 6.5) * 2 ** 20 / 4096)
    assert rows[("dense", "m2", 1)]["extra_bytes_per_grain"] == pytest.approx((9.35276 - 8.23443) * 2 ** 20 / 4096)
    # the table order: the dense deck first, then the loose one
    assert [r["deck"] for r in shear_report.summarise(shear_report.read_logs(str(tmp_path)))] == ["dense"] * 3 + ["loose"] * 4


def test_section_has_one_table_per_deck(tmp_path):
    _two_decks(tmp_path)
    text = shear_report.section(shear_report.summarise(shear_report.read_logs(str(tmp_path))),
                                "two decks", "1 2 3", "", "")
    assert text.startswith("## Sheared deck (bench/bench_shear.in, dense, loose): two decks")
    dense_at, loose_at = text.index("### Dense deck"), text.index("### Loose deck")
    assert dense_at < loose_at
    dense_part, loose_part = text[dense_at:loose_at], text[loose_at:]
    assert "| dense | 4096 | m2 | 1 | 300 | 4.92e+05 | 2.50 |" in dense_part
    assert "| loose | 4096 | m2 | 1 | 300 | 1.23e+06 | 4.00 |" in loose_part
    assert "| loose |" not in dense_part and "| dense |" not in loose_part
    assert loose_part.count("| loose | 4096 |") == 4
