#!/usr/bin/env python3
"""Mutation testing of the liquid rules, ledger, exchange and wedge fix
(issue 24; run by tools/mutation.sh, doc/testing.md "Mutation testing").

Each mutation is an exact-string replacement in one file of src/ that must
match exactly once, or a tuple of them in one file, each matching once (else
it is reported `stale`: the code moved on and the mutation needs
updating). It is applied, the build folder is rebuilt incrementally (build
failure: `stillborn`), the tests meant to kill it are run (first failure
ends them), and the file is restored, whatever happens (try/finally,
SIGINT/SIGTERM; tools/mutation.sh also restores the backups on exit). A
mutation is `killed` when one of its tests fails or times out, `survived`
when all pass, `no-test` when none of its tests exists (a gtest filter
matching nothing).

Usage: tools/mutation.py --build DIR [--only NAME,NAME] [--list] [--no-baseline] [--all]
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent

# Test selections: ("pytest", file in tests/liggghts, -k expression) or
# ("gtest", --gtest_filter of build/tests/test_capillary).
ACC_TOTALS = ("pytest", "test_liquid_accounting.py", "sum_over_grains")
ACC_TOTALS_2 = ("pytest", "test_liquid_accounting.py", "sum_over_grains and 2")
ACC_M1 = ("pytest", "test_liquid_accounting.py", "suction")
ACC_DELETE = ("pytest", "test_liquid_accounting.py", "delete_atoms_removes")
ACC_DEFAULT_VF = ("pytest", "test_liquid_accounting.py", "default_formation")
ACC_DELETE_SLAB = ("pytest", "test_liquid_accounting.py", "sheared_packing_removes")
ACC_M1_RUPTURE = ("pytest", "test_liquid_accounting.py", "between_solves")
CONSERVE_SMALL = ("pytest", "test_conservation.py", "small_periodic_box and 1")
WEIGHTS = ("pytest", "test_bridge_mechanics.py", "paper_weights")
HANDOFF = ("pytest", "test_bridge_mechanics.py", "film_handoff")
RUPTURE_DISTANCE = ("pytest", "test_bridge_mechanics.py", "rupture_at_the_rupture_distance")
QUARTER_CAP = ("pytest", "test_bridge_mechanics.py", "quarter_cap")
FILM_FLOW = ("pytest", "test_bridge_mechanics.py", "film_flow_equalises or film_flow_rate")
FILM_FLOW_2 = ("pytest", "test_bridge_mechanics.py", "film_flow_equalises and 2")
SUCTION = ("pytest", "test_bridge_mechanics.py", "suction")
WF_DELETE = ("pytest", "test_workflows.py", "delete_atoms_keeps")
WF_INSERT = ("pytest", "test_workflows.py", "insert")
WEDGE_FACE = ("pytest", "test_wedge_periodic.py", "rupture_next_to_a_face")
WEDGE_PAIR = ("pytest", "test_wedge_periodic.py", "through_a_face or across_a_face")
WEDGE_RING = ("pytest", "test_wedge_periodic.py", "rigidly_rotating_ring")
WEDGE_WALL = ("pytest", "test_wedge_periodic.py", "wall_histor")
# the lead's unit tests of the rules (tests/capillary/test_migration_stages.cpp,
# test_suction_stage.cpp, test_liquid_ledger.cpp; filters by suite name)
U_STAGES = ("gtest", "MigrationStages*")
U_SUCTION = ("gtest", "SuctionStage*")
U_LEDGER = ("gtest", "LiquidLedger*")
U_FORMATION = ("gtest", "FormationDraw.*")
U_BALANCE = ("gtest", "LiquidBalance.*")
U_TABLE_SCAN = ("gtest", "LaplaceTableTest.VolumeScan*")
U_TABLE_HINT = ("gtest", "LaplaceTableTest.AHint*:LaplaceTableTest.AnEstimate*")
U_SUCTION_ROOT = ("gtest", "SuctionRoot.*")
U_REACH = ("gtest", "Reach.*")
U_REACH_MODE = ("gtest", "ReachMode.*")
U_WILLETT = ("gtest", "WillettFullFit.*")
REACH_AUTO = ("pytest", "test_pair_loop.py", "reach_auto")
EVENTS_SPARSE = ("pytest", "test_conservation.py", "events_sent")
BRIDGE_COUNT = ("pytest", "test_conservation.py", "bridge_count_follows")

MS = "src/capillary/migration_stages.cpp"
SS = "src/capillary/suction_stage.cpp"
MG = "src/capillary/migration.cpp"
LL = "src/capillary/liquid_ledger.cpp"
LB = "src/capillary/liquid_balance.cpp"
BK = "src/liquid_bookkeeping.cpp"
CA = "src/liquid_contact_access.cpp"
EX = "src/liquid_exchange.cpp"
WP = "src/fix_wedge_periodic.cpp"
FX = "src/fix_liquid_bridge.cpp"
PL = "src/granular_pair_liquid.h"
CN = "src/capillary/contact_network.h"
LW = "src/liquid_bridge_law.h"
LT = "src/capillary/laplace_table.cpp"
NR = "src/liquid_neighbour_reach.cpp"
EXC = "src/liquid_exchange.cpp"
SC = "src/step_contacts.h"
PAIR_LOOP = ("pytest", "test_pair_loop.py", "bit_for_bit and hertz_history and 1")
WF_REBUILD = ("pytest", "test_workflows.py", "dropped_by_a_rebuild_is_counted")
PAIR_LOOP_RUNS = ("pytest", "test_pair_loop.py", "across_runs")
REACH = ("pytest", "test_pair_loop.py", "reach")

# (name, file, old, new, tests): what it breaks is in the name.
MUTATIONS = [
    # --- M2 rules: rupture and redistribution
    ("rupture_kth_direction_is_the_first", MS,
     "events(g).direction(k), pressure)", "events(g).direction(0), pressure)",
     [U_STAGES, WEIGHTS, WEDGE_FACE]),
    ("rupture_gives_whole_volume_to_each_end", MS,
     "record_event(c.i, toward_j, 0.5 * V);", "record_event(c.i, toward_j, V);",
     [U_STAGES, WEIGHTS, HANDOFF]),
    ("rupture_direction_sign", CN,
     "    for (int k = 0; k < 3; ++k) t[k] = -(d[k] / r);",
     "    for (int k = 0; k < 3; ++k) t[k] = d[k] / r;",
     [U_STAGES, WEIGHTS]),
    ("rupture_distance_times_1_2", CN,
     "    return c.gap >= rupture_distance(c, volume);", "    return c.gap >= 1.2 * rupture_distance(c, volume);",
     [U_STAGES, U_SUCTION]),
    ("liquid_law_ruptures_at_1_2_s_c", LW,
     "radius_[c.j], volume,\n                                    c.gap);",
     "radius_[c.j], volume,\n                                    c.gap / 1.2);",
     [RUPTURE_DISTANCE, ACC_M1_RUPTURE, SUCTION]),
    ("events_forward_skipped", MS,
     "  exchange_.forward_rows(events_.data(), kEventStride, &GrainEvents::used_length,\n"
     "                         event_vector_offsets());\n", "",
     [U_STAGES, ACC_TOTALS_2, WEDGE_FACE]),
    ("weight_sums_forward_skipped", MS,
     "  exchange_.forward_rows(weight_sums_.data(), kMaxEvents, &length_through_last_value, kNoVectors);\n",
     "",
     [U_STAGES, ACC_TOTALS_2]),
    ("lone_rupture_half_not_kept_as_film", MS,
     "grains.film[g] += ev.half_volume(k);", "grains.film[g] += 0.0 * ev.half_volume(k);",
     [U_STAGES, HANDOFF]),
    ("redistribution_from_the_first_end_only", MS,
     "for (int end = 0; end < 2; ++end) {", "for (int end = 0; end < 1; ++end) {",
     [U_STAGES, WEIGHTS, ACC_TOTALS]),
    # --- M2 rules: formation
    ("formation_leaves_the_film", MS,
     "    grains.film[g] = 0.0;\n    formation_[2 * g] = d.supply;",
     "    formation_[2 * g] = d.supply;",
     [U_STAGES, HANDOFF]),
    ("formation_without_bridge_sums", MS,
     "  if (counts[1] > 0.0) sum_bridges_per_grain(contacts, grains);\n", "",
     [U_STAGES, ACC_TOTALS, CONSERVE_SMALL]),
    ("formation_bridge_sums_of_the_first_end_only", MS,
     "if (!(flagged(c.i, kNewContacts) || (c.j_owned && flagged(c.j, kNewContacts)))) continue;",
     "if (!flagged(c.i, kNewContacts)) continue;",
     [U_STAGES, ACC_TOTALS, CONSERVE_SMALL]),
    ("formation_flags_owned_grains_only", MS,
     "  for (int g = 0; g < grains.n_all; ++g)  // the grains (owned or ghosts) that supply or draw",
     "  for (int g = 0; g < grains.n_owned; ++g)  // the grains (owned or ghosts) that supply or draw",
     [U_STAGES, ACC_TOTALS_2, EVENTS_SPARSE]),
    # --- M2 stages: the per-grain scratch from step to step (issue 25)
    ("begin_keeps_the_recorded_rows", MS,
     "  for (int g : recorded_) events(g).clear();\n", "",
     [U_STAGES, ACC_TOTALS]),
    ("begin_keeps_the_forwarded_ghost_rows", MS,
     "  for (int g = forwarded_from_; g < forwarded_to_; ++g) events(g).clear();\n", "",
     [U_STAGES, ACC_TOTALS_2]),
    ("ghost_event_flags_not_set", MS,
     "    if (events(g).any()) grain_flags_[static_cast<size_t>(g)] |= kEvents;",
     "    if (false && events(g).any()) grain_flags_[static_cast<size_t>(g)] |= kEvents;",
     [U_STAGES, ACC_TOTALS_2, WEDGE_FACE]),
    ("formation_draw_cap_removed", MG,
     "std::min(rest / bridge_sum, kMaxDrawFraction)", "rest / bridge_sum",
     [U_FORMATION, U_STAGES, QUARTER_CAP]),
    ("formation_volume_default_times_ten", "src/capillary/migration.h",
     "  return 0.05 * (initial_bridge_volume > 0.0", "  return 0.5 * (initial_bridge_volume > 0.0",
     [("gtest", "MigrationStages.DefaultFormationVolume"), ACC_DEFAULT_VF]),
    # --- M2 rules: film flow
    ("film_flow_sign", MS,
     "    *c.volume = V + dV;", "    *c.volume = V - dV;",
     [U_STAGES, FILM_FLOW]),
    ("film_flow_j_end_pressure_dropped", MS,
     "      pressure_sums_[2 * c.j] += P;\n", "",
     [U_STAGES, FILM_FLOW]),
    ("film_flow_forward_skipped", MS,
     "  exchange_.forward(pressure_sums_.data(), 2, kNoVectors);\n  for (Contact& c : contacts) {\n"
     "    const double V = *c.volume;",
     "  for (Contact& c : contacts) {\n    const double V = *c.volume;",
     [U_STAGES, FILM_FLOW_2]),
    # --- M1
    ("m1_solve_ends_weight_dropped", SS,
     "    sums[0] += V * c.ends();", "    sums[0] += V;",
     [U_SUCTION, ACC_M1]),
    ("m1_excess_ends_weight_dropped", SS,
     "        sums[0] += c.ends() * V;", "        sums[0] += V;",
     [U_SUCTION, ACC_M1, SUCTION]),
    ("m1_rupture_whole_volume_to_film", SS,
     "    grains.film[c.i] += 0.5 * V;", "    grains.film[c.i] += V;",
     [U_SUCTION, ACC_M1]),
    ("m1_rupture_decision_inverted", SS,
     "    if (!law_.ruptured(c, V)) continue;", "    if (law_.ruptured(c, V)) continue;",
     [U_SUCTION, ACC_M1_RUPTURE, SUCTION, ACC_M1]),
    # --- ledger and bookkeeping
    ("ledger_removed_sign", LL,
     "  removed += gone;", "  removed -= gone;",
     [U_LEDGER, ACC_DELETE, WF_DELETE]),
    ("balance_removed_sign", LB,
     "(total - initial - added + removed) / reference", "(total - initial - added - removed) / reference",
     [U_BALANCE, U_LEDGER, ACC_DELETE]),
    ("before_rebuild_ends_weight_dropped", BK,
     "    if (*c.volume > 0.0) sums[0] += *c.volume * c.ends();\n  });\n  exchange_.sum(sums, 2);",
     "    if (*c.volume > 0.0) sums[0] += *c.volume;\n  });\n  exchange_.sum(sums, 2);",
     [U_LEDGER, ACC_DELETE, WF_DELETE]),
    ("added_films_not_in_the_ledger", BK,
     "  ledger_.add(sums[2]);\n", "",
     [U_LEDGER, WF_INSERT]),
    ("inserted_film_from_r_squared", BK,
     "insert_content * 4.0 / 3.0 * M_PI * std::pow(atom->radius[i], 3)",
     "insert_content * 4.0 / 3.0 * M_PI * std::pow(atom->radius[i], 2)",
     [WF_INSERT]),
    ("deleted_partner_whole_bridge_to_film", CA,
     "if (values[volume_offset_] > 0.0) film[i] += 0.5 * values[volume_offset_];",
     "if (values[volume_offset_] > 0.0) film[i] += values[volume_offset_];",
     [ACC_DELETE_SLAB, ACC_DELETE, WF_DELETE]),
    ("totals_ends_weight_dropped", BK,
     "    sums[0] += *c.volume * c.ends();\n    sums[2] += c.ends();",
     "    sums[0] += *c.volume;\n    sums[2] += c.ends();",
     [ACC_TOTALS]),
    # --- exchange
    ("exchange_sum_is_a_max", EX,
     "MPI_DOUBLE, MPI_SUM, world_", "MPI_DOUBLE, MPI_MAX, world_",
     [ACC_TOTALS_2]),
    ("exchange_pack_row_stride_dropped", EX,
     "    const double* row = rows_ + static_cast<size_t>(list[k]) * stride_;\n"
     "    for (int e = 0; e < stride_; ++e) buf[m++] = row[e];",
     "    const double* row = rows_ + static_cast<size_t>(list[k]);\n"
     "    for (int e = 0; e < stride_; ++e) buf[m++] = row[e];",
     [FILM_FLOW_2]),
    ("exchange_rows_in_use_stride_dropped", EX,
     "    const double* row = rows_ + static_cast<size_t>(list[k]) * stride_;\n"
     "    const int length = length_(row, stride_);",
     "    const double* row = rows_ + static_cast<size_t>(list[k]);\n"
     "    const int length = length_(row, stride_);",
     [EVENTS_SPARSE, ACC_TOTALS_2]),
    ("exchange_images_not_forwarded", EX,
     "  if (images_) images_->forward_images(fix_, vector_offsets);\n", "",
     [WEDGE_FACE]),
    # --- the package's pair loop (issue 25)
    ("pair_loop_dormant_without_margin", PL,
     "return 1.0001 * neighbor->skin;", "return 0.0 * neighbor->skin;",
     [PAIR_LOOP]),
    # Both guards against the last run's listed pairs at once: each alone is
    # enough (a same-timestep rebuild only happens at a run's setup, which
    # follows its init and has ago == 0), so either one mutated alone is an
    # equivalent mutant (it survived, 2026-12-24).
    ("pair_loop_keeps_the_last_runs_pairs", PL,
     ("skip_dormant && neighbor->ago > 0 && active_.valid_for",
      "    cmodel_.connectToProperties(force->registry);\n    active_.invalidate();\n"),
     ("skip_dormant && active_.valid_for",
      "    cmodel_.connectToProperties(force->registry);\n"),
     [WF_REBUILD, PAIR_LOOP_RUNS]),
    # dormant pairs leave the neighbour list: the kept pairs move up with
    # their history (a pair would otherwise take another's)
    ("pair_loop_compaction_leaves_history_behind", PL,
     "          for (int d = 0; d < dnum; ++d) history_i[dnum * kept + d] = history_i[dnum * jj + d];\n",
     "", [PAIR_LOOP]),
    # M2's formations summed over the ranks when read, not every step
    ("formations_not_summed_for_a_restart", FX,
     "  access_.store_history_with_grains();\n  flush_formations();\n",
     "  access_.store_history_with_grains();\n",
     [("pytest", "test_conservation.py", "restart_written_in_a_run")]),
    ("formations_not_summed_for_thermo", FX,
     "    case FORMATIONS: flush_formations(); return ledger_.formations;",
     "    case FORMATIONS: return ledger_.formations;",
     [BRIDGE_COUNT, HANDOFF]),
    ("formations_summed_twice", MS,
     "  return formed;  // (a count in halves: any sum of shares is exact)",
     "  exchange_.sum(&formed, 1);\n  return formed;",
     [BRIDGE_COUNT]),
    # the reach that follows the bridges (fix liquid/bridge `reach bridges`)
    ("reach_never_widens", FX,
     "  if (outgrown_volume <= 0.0) return;\n", "  return;\n",
     [REACH]),
    ("reach_outgrowth_not_counted", MS,
     "  sums[index] = outgrowth.count;\n", "  sums[index] = 0.0;\n",
     [REACH]),
    ("volume_point_step_taken_unchecked", LT,
     "      if (std::fabs(step) < kLastStep) return result(next, scan->point_slope);",
     "      if (std::fabs(step) < 1e-3) return result(next, scan->point_slope);",
     [U_TABLE_SCAN]),
    ("volume_kept_root_stale_point", LT,
     "  const double V = std::exp(next) * scan.R * scan.R * scan.R;",
     "  const double V = std::exp(scan.point_L) * scan.R * scan.R * scan.R;",
     [U_TABLE_SCAN]),
    # (the rising branch checks dP/dL > 0 at each evaluation and at the
    # root: either one mutated alone is an equivalent mutant)
    ("rising_branch_takes_a_falling_root", LT,
     ("  return slope > 0.0 && next >= L_bottom && next <= L_top && next >= floor &&",
      "    if (!g.pressure(L, &P, &slope, &floor) || !(slope > 0.0)) return 0.0;"),
     ("  return slope != 0.0 && next >= L_bottom && next <= L_top && next >= floor &&",
      "    if (!g.pressure(L, &P, &slope, &floor) || slope == 0.0) return 0.0;"),
     [U_TABLE_SCAN, U_TABLE_HINT]),
    ("rising_kept_volume_not_stepped", LT,
     "  if (V_ref > 0.0 && std::fabs(d) < kLastStep) return V_ref * (1.0 + d * (1.0 + 0.5 * d));",
     "  if (V_ref > 0.0 && std::fabs(d) < kLastStep) return V_ref;",
     [U_TABLE_SCAN]),
    ("estimate_curvature_sign", LT,
     "  const double next = L + h - 0.5 * curvature * h * h;",
     "  const double next = L + h + 0.5 * curvature * h * h;",
     [U_TABLE_HINT, U_SUCTION]),
    ("search_ends_on_the_side_holding_more", MG,
     "  return v.f <= 0.0 && v.f >= tolerance * v.df;  // (df < 0: f >= -|df| tolerance)",
     "  return std::fabs(v.f) <= -tolerance * v.df;",
     [U_SUCTION_ROOT, U_SUCTION]),
    ("willett_gap_term_unbounded", "src/capillary/willett.cpp",
     "  return std::exp(f1 - (drop > 0.0 ? drop : 0.0));", "  return std::exp(f1 - drop);",
     [U_WILLETT]),
    ("reach_auto_ignores_walls", NR,
     '  return style.compare(0, 9, "wall/gran") == 0 || style == "pair/gran/local" ||',
     '  return style == "pair/gran/local" ||',
     [U_REACH_MODE, REACH_AUTO]),
    ("sparse_rows_leave_stale_ghost_rows", EXC,
     "    zero_rows(next, k);\n", "    (void)next;\n",
     [EVENTS_SPARSE]),
    ("reach_working_factor_below_the_floor", NR,
     "  set_ = std::min(std::max(floor_, 1.0 + gap_factor_), limit_);",
     "  set_ = std::min(1.0 + gap_factor_, limit_);",
     [U_REACH]),
    ("contact_force_cache_ignores_volume", SC,
     "    if (e.volume != volume) {", "    if (e.volume < 0.0) {",
     [PAIR_LOOP]),
    # --- fix wedge/periodic
    ("wedge_wall_histories_kept", WP,
     "    drop_wall_histories(i);\n", "",
     [WEDGE_WALL, WEDGE_RING]),
    ("wedge_pair_history_not_rotated", WP,
     "for (int offset : pair_history_vectors_) rotate(r, h + offset);",
     "for (int offset : pair_history_vectors_) (void)(h + offset);",
     [WEDGE_PAIR]),
    ("wedge_image_vectors_not_turned", WP,
     "    for (int offset : vector_offsets) rotate(r, one + offset);\n", "",
     [WEDGE_FACE]),
    ("wedge_turns_sign", WP,
     "    pending_turns_[i] += turns;", "    pending_turns_[i] -= turns;",
     [WEDGE_PAIR]),
    ("wedge_image_velocity_not_refreshed", WP,
     "    rotate(r, x[g]);\n    rotate(r, v[g]);\n    rotate(r, omega[g]);\n    radius[g] = radius[i];",
     "    rotate(r, x[g]);\n    rotate(r, omega[g]);\n    radius[g] = radius[i];",
     [WEDGE_PAIR]),
]


def log(msg):
    print("[%s] %s" % (time.strftime("%H:%M:%S"), msg), flush=True)


class Restorer:
    """Keeps a backup of the file being mutated (also on disk, for mutation.sh's trap)."""

    def __init__(self, backup_dir):
        self.backup_dir = Path(backup_dir)
        self.backup_dir.mkdir(parents=True, exist_ok=True)
        self.current = None

    def apply(self, rel, text):
        path = REPO / rel
        backup = self.backup_dir / rel.replace("/", "__")
        shutil.copy2(path, backup)
        (self.backup_dir / (backup.name + ".path")).write_text(str(path))
        self.current = (path, backup)
        path.write_text(text)

    def restore(self):
        if not self.current:
            return
        path, backup = self.current
        shutil.copyfile(backup, path)  # new mtime: the next build recompiles it
        os.utime(path)
        backup.unlink()
        Path(str(backup) + ".path").unlink()
        self.current = None


def build(build_dir, targets, timeout=1800):
    cmd = ["cmake", "--build", str(build_dir), "-j", os.environ.get("JOBS", "1")]
    for t in targets:
        cmd += ["--target", t]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=timeout)
    return p.returncode == 0, p.stdout[-3000:]


def test_env(build_dir):
    env = dict(os.environ)
    env.update(LIQUID_EXE=str(build_dir / "liggghts-liquid"),
               LIQUID_CALC=str(build_dir / "liquid-bridge-calc"),
               MPIEXEC=shutil.which("mpirun") or "mpirun",
               SYSTEM_LIGGGHTS=shutil.which("liggghts") or "",
               PYTHONDONTWRITEBYTECODE="1")
    env.setdefault("LIQUID_TABLE_CACHE", str(build_dir / "table-cache"))
    return env


def describe(t):
    return "gtest %s" % t[1] if t[0] == "gtest" else "%s -k '%s'" % (t[1], t[2])


def run_test(t, build_dir, timeout):
    """'pass', 'fail', 'timeout' or 'absent'; and the tail of the output."""
    if t[0] == "gtest":
        cmd = [str(build_dir / "tests" / "test_capillary"), "--gtest_filter=" + t[1],
               "--gtest_brief=1"]
        cwd = str(build_dir)
    else:
        python = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
        cmd = [python, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
               str(REPO / "tests" / "liggghts" / t[1]), "-k", t[2]]
        cwd = str(REPO / "tests" / "liggghts")
    try:
        p = subprocess.run(cmd, cwd=cwd, env=test_env(build_dir), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, errors="replace", timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout", ""
    out = p.stdout
    if t[0] == "gtest":
        ran = re.search(r"\[==========\] (\d+) tests? from", out)
        if ran is None or int(ran.group(1)) == 0:
            return "absent", out[-500:]
    else:
        if p.returncode == 5 or re.search(r"\b0 selected\b|no tests ran", out):
            return "absent", out[-500:]
    return ("pass" if p.returncode == 0 else "fail"), out[-1500:]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", required=True, help="build folder (configured, built)")
    ap.add_argument("--only", default="", help="comma-separated mutation names")
    ap.add_argument("--list", action="store_true", help="list the mutations and their tests")
    ap.add_argument("--no-baseline", action="store_true",
                    help="skip running the selected tests on the unmutated build first")
    ap.add_argument("--all", action="store_true",
                    help="run every selection of a mutation, not only up to the first that kills it "
                         "(shows which tests catch what)")
    ap.add_argument("--timeout", type=float, default=900, help="per test selection [s]")
    ap.add_argument("--report", default="", help="write the results as JSON here")
    args = ap.parse_args()
    build_dir = Path(args.build).resolve()
    chosen = [m for m in MUTATIONS if not args.only or m[0] in args.only.split(",")]
    if args.list:
        for name, rel, _, _, tests in chosen:
            print("%-50s %-36s %s" % (name, rel, "; ".join(map(describe, tests))))
        return 0
    restorer = Restorer(build_dir / "mutation-backup")

    def on_signal(signum, frame):
        raise KeyboardInterrupt("signal %d" % signum)
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGHUP, on_signal)

    started = time.time()
    targets = ["liggghts-liquid", "test_capillary", "liquid-bridge-calc"]
    log("build of the unmutated sources")
    ok, out = build(build_dir, targets)
    if not ok:
        print(out)
        log("the unmutated sources do not build")
        return 2
    baseline = {}
    if not args.no_baseline:
        for t in sorted({t for m in chosen for t in m[4]}):
            status, out = run_test(t, build_dir, args.timeout)
            baseline[t] = status
            log("baseline %-60s %s" % (describe(t), status))
            if status in ("fail", "timeout"):
                print(out)
    results = []
    try:
        for name, rel, old, new, tests in chosen:
            t0 = time.time()
            text = (REPO / rel).read_text()
            # one site, or several of one file (tuples): each must match once
            sites = list(zip(old, new)) if isinstance(old, tuple) else [(old, new)]
            counts = [text.count(o) for o, _ in sites]
            if counts != [1] * len(sites):
                results.append(dict(name=name, file=rel, status="stale",
                                    detail="matches %s times" % counts, seconds=0.0))
                log("%-50s stale (old text matches %s times)" % (name, counts))
                continue
            mutated = text
            for o, n in sites:
                mutated = mutated.replace(o, n)
            status, killer, detail = "survived", "", ""
            try:
                restorer.apply(rel, mutated)
                ok, out = build(build_dir, targets)
                if not ok:
                    status, detail = "stillborn", out[-400:]
                else:
                    present = 0
                    for t in tests:
                        if baseline.get(t) in ("fail", "timeout"):
                            continue  # fails without the mutation: says nothing
                        s, out = run_test(t, build_dir, args.timeout)
                        if s == "absent":
                            continue
                        present += 1
                        if s in ("fail", "timeout"):
                            what = describe(t) + (" (timeout)" if s == "timeout" else "")
                            status, killer = "killed", (killer + ", " if killer else "") + what
                            if not args.all:
                                break
                    if status == "survived" and present == 0:
                        status = "no-test"
            finally:
                restorer.restore()
            results.append(dict(name=name, file=rel, status=status, killed_by=killer,
                                tests=[describe(t) for t in tests], detail=detail,
                                seconds=round(time.time() - t0, 1)))
            log("%-50s %-9s %s (%.0f s)" % (name, status, killer, time.time() - t0))
    except KeyboardInterrupt as e:
        log("interrupted (%s): file restored" % e)
    finally:
        restorer.restore()
    log("rebuild of the restored sources")
    build(build_dir, targets)
    # table and score
    print()
    print("| mutation | file | result | killed by |")
    print("|---|---|---|---|")
    for r in results:
        print("| %s | %s | %s | %s |" % (r["name"], r["file"].replace("src/", ""), r["status"],
                                         r.get("killed_by", "") or "; ".join(r.get("tests", []))))
    valid = [r for r in results if r["status"] in ("killed", "survived", "no-test")]
    killed = sum(r["status"] == "killed" for r in valid)
    print()
    print("score: %d killed of %d (%.0f %%); stale %d, stillborn %d; baseline failures: %s; %.0f min" % (
        killed, len(valid), 100.0 * killed / max(len(valid), 1),
        sum(r["status"] == "stale" for r in results), sum(r["status"] == "stillborn" for r in results),
        ", ".join(describe(t) for t, s in baseline.items() if s in ("fail", "timeout")) or "none",
        (time.time() - started) / 60))
    if args.report:
        Path(args.report).write_text(json.dumps(dict(results=results, baseline={describe(t): s for t, s in baseline.items()},
                                                     minutes=(time.time() - started) / 60), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
