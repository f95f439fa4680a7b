#!/usr/bin/env bash
# Benchmarks (not tests). One command, one sitting, on the machine at hand:
# the sheared decks of bench/bench_shear.in, dense (the packing settled
# under 1 kPa, issue 8) and loose (the simple-cubic lattice settled by
# gravity into upright columns, issue 25), dry with the system `liggghts`,
# with LIGGGHTS' easo/capillary/viscous, with M2 (Willett and Young-Laplace
# forces) and with M1 (every 10), each on 1 and 2 MPI ranks, at ~4 000 and
# ~20 000 grains, repeated and interleaved. bench/shear_report.py turns the
# logs into medians of particle-steps per second, ratios to dry (same deck,
# size and ranks, paired by repetition), 2-rank speedups, memory and
# neighbour pairs per grain, one table per deck, and appends a section to
# bench/RESULTS.md with the machine and the date. Timings on a shared
# machine are noisy: only the ratios within one invocation mean something.
#
# Usage: tools/bench.sh [options]
#   --quick            smoke use: 4096 grains, 1 repetition, 300 steps (M1 50),
#                      no section in RESULTS.md unless --results is given
#   --decks LIST       dense, loose or both (default dense,loose: issue 25's
#                      targets are on both; a loose case, with few contacts,
#                      takes less than half the dense one's time); each deck
#                      is settled once per size into the cache
#   --sizes LIST       lattice counts n (n^3 grains) or grain counts, comma
#                      separated (default 16,27 = 4096,19683; 4000 -> 16)
#   --reps N           repetitions (default 3)
#   --steps N          sheared steps per case (default 2000)
#   --m1-steps N       sheared steps of M1 (default: as many as the others';
#                      M1's cost per step grows as bridges form in the first
#                      few thousand steps, so a shorter run understates it
#                      against M2's: 1.31 against 1.54 times M2 at 200 and
#                      2 000 steps on the dense deck, sixth sitting)
#   --models LIST      default dry,easo,m2,m2laplace,m1
#   --ranks LIST       default 1,2
#   --exe PATH         the liggghts-liquid to measure (default: this tree's
#                      build, built first); e.g. another branch's build
#   --dry-exe PATH     the dry baseline (default: the system `liggghts`)
#   --label TEXT       heading of the RESULTS.md section (default: the branch)
#   --results FILE     append the section to FILE (default bench/RESULTS.md)
#   --no-results       print only
#   --percontact       also the per-contact Google benchmarks (bench_capillary)
#   --no-build         do not build this tree (with the default --exe it must exist)
# Environment: NICE (default 10), BUILD_DIR, BENCH_BINDING (Open MPI's binding
# policy, default core; `none` with `taskset -c 1 tools/bench.sh ...` keeps the
# runs on core 1 while another job has core 0).
set -euo pipefail
source "$(dirname "$0")/common.sh"

quick=0 decks="dense,loose" sizes="16,27" reps=3 steps=2000 m1_steps="" models="dry,easo,m2,m2laplace,m1" ranks="1,2"
exe="" dry_exe="" label="" results="$REPO_ROOT/bench/RESULTS.md" no_results=0 results_set=0
percontact=0 build=1
cmdline="tools/bench.sh"
for a in "$@"; do case "$a" in *[[:space:]]*) cmdline+=" '$a'" ;; *) cmdline+=" $a" ;; esac; done
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1; sizes=16; reps=1; steps=300; m1_steps=${m1_steps:-50} ;;
    --decks) decks=$2; shift ;;
    --sizes) sizes=$2; shift ;;
    --reps) reps=$2; shift ;;
    --steps) steps=$2; shift ;;
    --m1-steps) m1_steps=$2; shift ;;
    --models) models=$2; shift ;;
    --ranks) ranks=$2; shift ;;
    --exe) exe=$2; shift ;;
    --dry-exe) dry_exe=$2; shift ;;
    --label) label=$2; shift ;;
    --results) results=$2; results_set=1; shift ;;
    --no-results) no_results=1 ;;
    --percontact) percontact=1 ;;
    --no-build) build=0 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "tools/bench.sh: unknown option $1 (see --help)" >&2; exit 1 ;;
  esac
  shift
done
[ "$quick" = 1 ] && [ "$results_set" = 0 ] && no_results=1
[ -n "$m1_steps" ] || m1_steps=$steps

if [ -z "$exe" ] || [ "$percontact" = 1 ]; then
  if [ "$build" = 1 ]; then prepare_build; else setup_mpi_env; fi
else
  setup_mpi_env
fi
# one mpirun at a time here: ranks bound to cores, Open MPI's default, as in
# the recorded results (setup_mpi_env unbinds them for runs side by side)
export OMPI_MCA_hwloc_base_binding_policy=${BENCH_BINDING:-core}
exe=${exe:-$BUILD_DIR/liggghts-liquid}
exe=$(readlink -f "$exe")
dry_exe=${dry_exe:-$(command -v liggghts || true)}
[ -x "$exe" ] || { echo "tools/bench.sh: no executable $exe (build first or give --exe)" >&2; exit 1; }
[ -n "$dry_exe" ] && [ -x "$dry_exe" ] || { echo "tools/bench.sh: no system liggghts (apt-get install liggghts) or --dry-exe" >&2; exit 1; }
python=$(find_system_python)
deck="$REPO_ROOT/bench/bench_shear.in"
NICE=${NICE:-10}

if [ "$percontact" = 1 ]; then
  log "per-contact calls (Google Benchmark; targets: table pressure < 50 ns, Willett < 40 ns)"
  "$BUILD_DIR/bench/bench_capillary" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_format=console \
    --benchmark_out="$BUILD_DIR/bench_capillary.json" --benchmark_out_format=json
  "$python" "$REPO_ROOT/bench/summarise.py" "$BUILD_DIR/bench_capillary.json"
fi

# Where an executable comes from, without machine paths: this tree's build,
# or the branch and commit of the git tree it sits in.
describe_exe() {
  local e=$1 dir rel
  case "$e" in
    "$REPO_ROOT"/*) rel=${e#"$REPO_ROOT"/}
      echo "\`$rel\` of this tree ($(git -C "$REPO_ROOT" rev-parse --abbrev-ref HEAD 2>/dev/null) $(git -C "$REPO_ROOT" rev-parse --short HEAD 2>/dev/null))"; return ;;
  esac
  dir=$(dirname "$e")
  if git -C "$dir" rev-parse --short HEAD >/dev/null 2>&1; then
    echo "\`$(basename "$e")\` of branch $(git -C "$dir" rev-parse --abbrev-ref HEAD) $(git -C "$dir" rev-parse --short HEAD)"
  else
    echo "\`$(basename "$e")\` ($(dpkg-query -W -f='${Package} ${Version}' "$(dpkg -S "$e" 2>/dev/null | cut -d: -f1)" 2>/dev/null || echo 'outside git'))"
  fi
}

# The sizes as lattice counts n (n^3 grains): a grain count maps to the
# nearest cube.
ns=()
for s in ${sizes//,/ }; do
  if [ "$s" -gt 100 ]; then ns+=("$("$python" -c "print(round($s ** (1/3)))")"); else ns+=("$s"); fi
done
IFS=, read -r -a deck_list <<<"$decks"
for d in "${deck_list[@]}"; do
  case "$d" in dense|loose) ;; *) echo "tools/bench.sh: unknown deck $d (dense or loose)" >&2; exit 1 ;; esac
done
IFS=, read -r -a model_list <<<"$models"
IFS=, read -r -a rank_list <<<"$ranks"
for m in "${model_list[@]}"; do
  case "$m" in dry|easo|m2|m2laplace|m1) ;; *) echo "tools/bench.sh: unknown model $m" >&2; exit 1 ;; esac
done

# The settled packings: once per deck (packing), size and version of the
# deck file, dry on one rank; the deck names the file (data_file below).
cache="$BUILD_DIR/bench_cache/$(sha1sum "$deck" | cut -c1-12)"
mkdir -p "$cache"
data_file() {  # packing n
  case "$1" in dense) echo "$cache/bench_shear_n$2.data" ;; *) echo "$cache/bench_shear_$1_n$2.data" ;; esac
}
for d in "${deck_list[@]}"; do
  for n in "${ns[@]}"; do
    if [ ! -s "$(data_file "$d" "$n")" ]; then
      log "settling the $d deck, n=$n ($((n * n * n)) grains), once, dry, into the cache"
      (cd "$cache" && nice -n "$NICE" "$dry_exe" -in "$deck" -var packing "$d" -var n "$n" -var stage settle \
         -var cache "$cache" -log none -echo none > "settle_${d}_n$n.log" 2>&1) \
        || { tail -5 "$cache/settle_${d}_n$n.log"; exit 1; }
      [ -s "$(data_file "$d" "$n")" ] || { echo "tools/bench.sh: the settling wrote no $(data_file "$d" "$n")" >&2; exit 1; }
    fi
  done
done

work="$BUILD_DIR/bench_shear/$(date +%Y%m%d-%H%M%S)"
mkdir -p "$work/logs"
load_start=$(cut -d' ' -f1-3 /proc/loadavg)
total=$(( reps * ${#deck_list[@]} * ${#ns[@]} * ${#rank_list[@]} * ${#model_list[@]} ))
log "sheared decks ${decks}: sizes ${ns[*]} (n), models ${models}, ranks ${ranks}, $reps repetitions, $steps steps (M1 $m1_steps); logs in $work/logs"
log "load average at the start: $load_start"
case ",$decks," in *,loose,*)
  [ "$steps" -le 3000 ] || log "warning: the loose deck compacts under shear after about 3000 steps (bench/README.md); $steps steps measure it partly dense" ;;
esac
k=0 failed=0
for rep in $(seq 1 "$reps"); do
 for d in "${deck_list[@]}"; do
  for n in "${ns[@]}"; do
    for np in "${rank_list[@]}"; do
      # rotate the model order from one repetition to the next
      nm=${#model_list[@]}
      for i in $(seq 0 $((nm - 1))); do
        m=${model_list[$(( (i + rep - 1) % nm ))]}
        k=$((k + 1))
        e=$exe; [ "$m" = dry ] && e=$dry_exe
        st=$steps; [ "$m" = m1 ] && st=$m1_steps
        out="$work/logs/${d}_n${n}_${m}_np${np}_r${rep}.log"
        # each rank's peak RSS: appended by /usr/bin/time to a side file (one
        # short O_APPEND write per rank; on the shared stderr the two lines mix)
        rm -f "$out.rss"
        if (cd "$work" && nice -n "$NICE" mpirun -np "$np" /usr/bin/time -a -o "$out.rss" -f "BENCH_RSS_KB %M" \
              "$e" -in "$deck" -var packing "$d" -var n "$n" -var stage shear -var cache "$cache" -var model "$m" \
              -var nsteps "$st" -log none -echo none > "$out" 2>&1; rc=$?; cat "$out.rss" >> "$out" 2>/dev/null; \
              rm -f "$out.rss"; exit $rc); then
          log "[$k/$total] $d n=$n $m np=$np rep $rep: $(awk '/^Loop time/ {t=$4; s=$9; a=$12} END {if (t > 0) printf "%.3g particle-steps/s (loop %.1f s)", a * s / t, t}' "$out")"
        else
          failed=$((failed + 1))
          log "[$k/$total] $d n=$n $m np=$np rep $rep: FAILED ($(grep -m1 ERROR "$out" || tail -1 "$out"))"
        fi
      done
    done
  done
 done
done

note="dry: $(describe_exe "$(readlink -f "$dry_exe")"); the others: $(describe_exe "$exe")"
args=(--label "${label:-$(git -C "$REPO_ROOT" rev-parse --abbrev-ref HEAD 2>/dev/null || echo measurement)}"
      --load-start "$load_start" --exe-note "$note" --command "$cmdline" --json "$work/results.json")
[ "$no_results" = 1 ] || args+=(--results "$results")
rc=0
"$python" "$REPO_ROOT/bench/shear_report.py" "$work/logs" "${args[@]}" || rc=$?
[ "$no_results" = 1 ] || log "section appended to ${results#"$REPO_ROOT"/}"
log "logs and results.json in $work"
[ "$failed" = 0 ] && [ "$rc" = 0 ] || { log "$failed case(s) failed"; exit 1; }
