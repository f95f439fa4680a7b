#!/usr/bin/env bash
# The full ring's cost measured (issue 25): the circular split-bottom deck
# (input_scripts/split_bottom_circular.in, about 236 000 grains at scale 1)
# started on a lattice and settled briefly (-var from lattice, settle_time,
# dry; cached), then its liquid and shear stages for N sheared steps with M2
# on 1 and on 2 ranks, and the paper's sector (split_bottom_sector.in, 3 281
# grains, poured once and cached) the same way. Reports a small table: ms per
# step, core time per grain and step (us), LIGGGHTS' "Memory usage per
# processor", the peak RSS per rank (/usr/bin/time -v), neighbour pairs and
# bridges per grain, and the cost of 8 turns at the measured rate.
#
# Usage: bench/ring_cost.sh [options]      (from anywhere; bench/README.md)
#   --steps N        sheared steps per run (default 2000)
#   --sector-steps N sheared steps of the sector runs (default: --steps)
#   --scale S        the ring's -var scale (default 1: the full ring)
#   --ranks LIST     rank counts, comma separated (default 1,2)
#   --model M        migration (M2, default) or suction (M1)
#   --relax-time T   wet relaxation before the shear [s] (default 0.005)
#   --settle-time T  the lattice's dry settle [s] (default: the deck's 0.1)
#   --var NAME VALUE a further deck variable for the ring and the sector
#                    (e.g. --var youngs 1e6); repeatable; part of the cache key
#   --no-sector      the ring only
#   --exe PATH       liggghts-liquid (default: build/liggghts-liquid of this tree)
#   --cache DIR      settled packings (default build/ring_cache of this tree)
#   --out DIR        run folders and table.md (default build/ring_cost)
#   --cpus1 LIST     taskset CPU list of the settle and the 1-rank runs
#   --cpus2 LIST     taskset CPU list of the multi-rank runs
#   --pause-pid PIDS stop these processes (comma separated; kill -STOP) during
#                    the multi-rank runs and resume them (kill -CONT) right
#                    after, also on error or interrupt (trap); those runs then
#                    get a time limit
#   --pause-pattern P  the same for the processes `pgrep -f P` finds at the
#                    moment of the pause (e.g. a chain of runs that moves on)
#   --pause-max-min M  that limit in minutes (default 25)
#   --pause-single   pause for the single-rank runs too (e.g. to run one on the
#                    core the paused process frees: --cpus1 0)
# Environment: NICE (default 0), PYTHON (default /usr/bin/python3).
# Open MPI's binding is switched off (OMPI_MCA_hwloc_base_binding_policy=none)
# so that --cpus1/--cpus2 decide where the ranks run.
set -euo pipefail

HERE="$(cd "$(dirname "$0")" && pwd)"
REPO="$(dirname "$HERE")"
STEPS=2000
SECTOR_STEPS=""
SCALE=1
RANKS=1,2
MODEL=migration
RELAX=0.005
SETTLE=""
SECTOR=1
EXE="$REPO/build/liggghts-liquid"
CACHE="$REPO/build/ring_cache"
OUT="$REPO/build/ring_cost"
CPUS1=""
CPUS2=""
PAUSE_PID=""
PAUSE_PATTERN=""
PAUSE_SINGLE=0
PAUSE_MAX=25
EXTRA=()
PY="${PYTHON:-/usr/bin/python3}"
NICE="${NICE:-0}"

while [ $# -gt 0 ]; do
  case "$1" in
    --steps) STEPS="$2"; shift 2 ;;
    --sector-steps) SECTOR_STEPS="$2"; shift 2 ;;
    --scale) SCALE="$2"; shift 2 ;;
    --ranks) RANKS="$2"; shift 2 ;;
    --model) MODEL="$2"; shift 2 ;;
    --relax-time) RELAX="$2"; shift 2 ;;
    --settle-time) SETTLE="$2"; shift 2 ;;
    --var) EXTRA+=(-var "$2" "$3"); shift 3 ;;
    --no-sector) SECTOR=0; shift ;;
    --exe) EXE="$2"; shift 2 ;;
    --cache) CACHE="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    --cpus1) CPUS1="$2"; shift 2 ;;
    --cpus2) CPUS2="$2"; shift 2 ;;
    --pause-pid) PAUSE_PID="$2"; shift 2 ;;
    --pause-pattern) PAUSE_PATTERN="$2"; shift 2 ;;
    --pause-single) PAUSE_SINGLE=1; shift ;;
    --pause-max-min) PAUSE_MAX="$2"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    *) echo "ring_cost.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
SECTOR_STEPS="${SECTOR_STEPS:-$STEPS}"
[ -x "$EXE" ] || { echo "ring_cost.sh: no executable $EXE (--exe)" >&2; exit 1; }
EXTRA_SETTLE=()
if [ -n "$SETTLE" ]; then EXTRA_SETTLE=(-var settle_time "$SETTLE"); fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_hwloc_base_binding_policy=none OMP_NUM_THREADS=1
mkdir -p "$CACHE" "$OUT"

log() { printf '[%s] ring_cost: %s\n' "$(date -u '+%F %T')" "$*"; }

# the paused process is always resumed: at the end of the paused block, and
# on any exit (error, interrupt) in between
PAUSED=0
resume() {
  if [ "$PAUSED" = 1 ] && [ -n "$PAUSE_PID" ]; then
    local pid
    for pid in ${PAUSE_PID//,/ }; do kill -CONT "$pid" 2>/dev/null || true; done
    PAUSED=0
    log "resumed $PAUSE_PID"
  fi
}
trap resume EXIT
trap 'resume; exit 130' INT TERM HUP

# run_deck NP CPUS LIMIT_MIN DECK OUTDIR -var ...: one deck run, every rank
# under /usr/bin/time -v (OUTDIR/time.RANK); LIMIT_MIN 0: no time limit
run_deck() {
  local np="$1" cpus="$2" limit="$3" deck="$4" dir="$5"
  shift 5
  rm -rf "$dir"
  mkdir -p "$dir"
  local pre=(nice -n "$NICE")
  if [ -n "$cpus" ]; then pre+=(taskset -c "$cpus"); fi
  if [ "$limit" != 0 ]; then pre=(timeout --signal=TERM --kill-after=30 "${limit}m" "${pre[@]}"); fi
  local mpi=(mpirun -np "$np")
  if mpirun --version 2>/dev/null | grep -q "Open MPI"; then mpi+=(--oversubscribe); fi
  log "$(basename "$deck") np $np in $dir"
  "${pre[@]}" "${mpi[@]}" sh -c 'exec /usr/bin/time -v -o "$0.${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-0}}" "$@"' \
      "$dir/time" "$EXE" -in "$deck" -log none -var tools "$REPO/tools" -var python "$PY" \
      -var outdir "$dir" "$@" > "$dir/stdout" 2>&1 || {
    log "FAILED ($dir/stdout):"; grep -m3 ERROR "$dir/stdout" >&2 || tail -5 "$dir/stdout" >&2; return 1; }
  if grep -q "^ERROR" "$dir/stdout"; then grep -m3 ERROR "$dir/stdout" >&2; return 1; fi
}

RING="$REPO/input_scripts/split_bottom_circular.in"
SECT="$REPO/input_scripts/split_bottom_sector.in"
KEY=$(printf '%s|' "$SCALE" "$SETTLE" "${EXTRA[@]}" | sha1sum | cut -c1-10)
RING_PACK="$CACHE/ring_s${SCALE}_${KEY}.restart"
SECT_KEY=$(printf '%s|' "${EXTRA[@]}" | sha1sum | cut -c1-10)
SECT_PACK="$CACHE/sector_${SECT_KEY}.restart"
SHEAR=(-var model "$MODEL" -var relax_time "$RELAX" -var preshear_disp 0
       -var ndumps 0 -var nvtk 0 -var nrestart 0 -var nthermo 4)

# 1. the settled lattice ring and the poured sector (cached)
if [ ! -f "$RING_PACK" ]; then
  run_deck 1 "$CPUS1" 0 "$RING" "$OUT/ring_settle" -var scale "$SCALE" -var from lattice \
      -var settle_only 1 "${EXTRA_SETTLE[@]}" "${EXTRA[@]}"
  cp "$OUT/ring_settle/packed.restart" "$RING_PACK"
  cp "$OUT/ring_settle/log.liggghts" "${RING_PACK%.restart}.log"
  log "settled ring cached: $RING_PACK"
else
  log "settled ring from the cache: $RING_PACK"
fi
if [ "$SECTOR" = 1 ] && [ ! -f "$SECT_PACK" ]; then
  run_deck 1 "$CPUS1" 0 "$SECT" "$OUT/sector_pour" -var from fill "${SHEAR[@]}" \
      -var shear_steps 1 "${EXTRA[@]}"
  cp "$OUT/sector_pour/packed.restart" "$SECT_PACK"
  log "poured sector cached: $SECT_PACK"
fi

# 2. the sheared runs: single-rank ones first, then the multi-rank ones
#    (paused block)
IFS=, read -r -a RANK_LIST <<< "$RANKS"
RUNS=()
measure() {  # measure NP CPUS LIMIT
  local np="$1" cpus="$2" limit="$3"
  run_deck "$np" "$cpus" "$limit" "$RING" "$OUT/ring_np$np" -var scale "$SCALE" -var from packing \
      -var packing "$RING_PACK" -var shear_steps "$STEPS" "${SHEAR[@]}" "${EXTRA[@]}"
  RUNS+=("ring:$OUT/ring_np$np")
  if [ "$SECTOR" = 1 ]; then
    run_deck "$np" "$cpus" "$limit" "$SECT" "$OUT/sector_np$np" -var from packing \
        -var packing "$SECT_PACK" -var shear_steps "$SECTOR_STEPS" "${SHEAR[@]}" "${EXTRA[@]}"
    RUNS+=("sector:$OUT/sector_np$np")
  fi
}
for np in "${RANK_LIST[@]}"; do
  if [ "$np" = 1 ] && [ "$PAUSE_SINGLE" = 0 ]; then measure 1 "$CPUS1" 0; fi
done
for np in "${RANK_LIST[@]}"; do
  if [ "$np" = 1 ] && [ "$PAUSE_SINGLE" = 0 ]; then continue; fi
  cpus="$CPUS2"
  if [ "$np" = 1 ]; then cpus="$CPUS1"; fi
  limit=0
  if [ -n "$PAUSE_PATTERN" ]; then
    # (not this script, nor its subshells: their command line holds the pattern)
    PAUSE_PID=""
    found=$(pgrep -f "$PAUSE_PATTERN" || true)
    for pid in $found; do
      cmd=$( { tr '\0' ' ' < "/proc/$pid/cmdline"; } 2>/dev/null || true)
      case "$cmd" in ""|*ring_cost.sh*) continue ;; esac
      PAUSE_PID="${PAUSE_PID:+$PAUSE_PID,}$pid"
    done
    [ -n "$PAUSE_PID" ] || log "nothing matches --pause-pattern: no pause"
  fi
  if [ -n "$PAUSE_PID" ]; then
    PAUSED=1
    for pid in ${PAUSE_PID//,/ }; do kill -STOP "$pid" 2>/dev/null || log "could not stop $pid"; done
    limit="$PAUSE_MAX"
    log "paused $PAUSE_PID (at most $PAUSE_MAX min per run)"
  fi
  measure "$np" "$cpus" "$limit"
  resume
done

# 3. the table
"$PY" - "$OUT/table.md" "$RING_PACK" "${RUNS[@]}" <<'EOF'
import os, re, sys

out, ring_pack, runs = sys.argv[1], sys.argv[2], sys.argv[3:]

def last(pattern, text, cast=float):
    found = re.findall(pattern, text)
    return cast(found[-1]) if found else None

rows = []
for run in runs:
    deck, folder = run.split(":", 1)
    text = open(os.path.join(folder, "log.liggghts")).read()
    loop = re.findall(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    t, np_, steps, atoms = float(loop[-1][0]), int(loop[-1][1]), int(loop[-1][2]), int(loop[-1][3])
    mem = last(r"Memory usage per processor = (\S+) Mbytes", text)
    neigh = last(r"Ave neighs/atom = (\S+)", text)
    dt = last(r"dt = (\S+) s = ", text)
    period = last(r"period (\S+) s, slit speed", text)
    bridges = balance = None
    with open(os.path.join(folder, "liquid.txt")) as f:
        header, data = None, []
        for line in f:
            if line.startswith("#"):
                header = line[1:].split()
            elif line.strip():
                data = line.split()
        if header and data:
            bridges = float(data[header.index("bridges")])
            balance = float(data[header.index("balance")])
    rss, cpu = [], []
    for rank in range(np_):
        path = os.path.join(folder, f"time.{rank}")
        if os.path.exists(path):
            tv = open(path).read()
            kb = last(r"Maximum resident set size \(kbytes\): (\d+)", tv, int)
            if kb:
                rss.append(kb / 1024.0)
            pc = last(r"Percent of CPU this job got: (\d+)%", tv, int)
            if pc is not None:
                cpu.append(pc)
    ms = 1e3 * t / steps
    us = 1e6 * t * np_ / (steps * atoms)
    steps8 = 8 * period / dt if dt and period else None
    core_h8 = us * 1e-6 * atoms * steps8 / 3600 if steps8 else None
    rows.append(dict(deck=deck, atoms=atoms, np=np_, steps=steps, ms=ms, us=us, mem=mem,
                     rss=max(rss) if rss else None, neigh=neigh,
                     bridges=bridges / atoms if bridges is not None else None,
                     balance=balance, steps8=steps8, core_h8=core_h8,
                     cpu=min(cpu) if cpu else None))

def f(x, fmt):
    return "-" if x is None else format(x, fmt)

lines = ["| deck | grains | ranks | steps | ms per step | core us per grain-step | "
         "LIGGGHTS MB per rank | peak RSS MB per rank (max) | neighbours per grain | "
         "bridges per grain | liquid balance | 8 turns: core hours | CPU % (least rank) |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    lines.append(f"| {r['deck']} | {r['atoms']} | {r['np']} | {r['steps']} | {f(r['ms'], '.1f')} | "
                 f"{f(r['us'], '.3f')} | {f(r['mem'], '.0f')} | {f(r['rss'], '.0f')} | "
                 f"{f(r['neigh'], '.2f')} | {f(r['bridges'], '.2f')} | {f(r['balance'], '.1e')} | "
                 f"{f(r['core_h8'], '.0f')} | {f(r['cpu'], 'd')} |")
settle_log = ring_pack[:-len(".restart")] + ".log"
notes = []
if os.path.exists(settle_log):
    s = open(settle_log).read()
    m = re.search(r"lattice start: (\d+) grains \(the deck: (\S+)\), (\d+) layers .*?dry settle (\d+) steps", s)
    if m:
        notes.append(f"ring packing: {m.group(1)} grains on {m.group(3)} lattice layers "
                     f"(the deck's count {m.group(2)}), settled dry for {m.group(4)} steps")
    loop = re.findall(r"Loop time of (\S+) on (\d+) procs for (\d+) steps", s)
    if loop:
        notes.append(f"settle: {float(loop[0][0]):.0f} s on {loop[0][1]} rank(s)")
text = "\n".join(lines) + "\n"
if notes:
    text += "\n" + "; ".join(notes) + ".\n"
text += ("\nneighbours per grain: LIGGGHTS' Ave neighs/atom (half list, newton off: a pair "
         "across ranks counts on both); 8 turns: 8 x period / dt steps at the measured core "
         "time per grain-step; CPU %: the share of a core the least served rank got over its whole "
         "run (/usr/bin/time), below about 95 the wall times include waiting for a shared core.\n")
open(out, "w").write(text)
print(text)
EOF
log "table: $OUT/table.md"
