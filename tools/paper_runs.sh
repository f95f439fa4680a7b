#!/usr/bin/env bash
# The runs behind the README's results (doc/split_bottom_cells.md, "The
# README's runs"): installs what is missing, builds, runs and post-processes.
#
#   tools/paper_runs.sh linear   OUT [DISP]   linear cell, M2, DISP m of shear (8) at the
#                                             fast setting P = 900 Pa, V = 0.09 m/s (~1.2 h
#                                             on 2 cores); then post/pipeline.py and the trend
#   tools/paper_runs.sh circular OUT [TURNS]  reduced circular ring (R = 10/20/32 mm,
#                                             5 mm filling, ~3 200 grains), M2 and M1 side
#                                             by side on one rank each, TURNS turns (3) at
#                                             10 s per turn; then fig3, the trend, pipeline
#   tools/paper_runs.sh post-linear OUT       post-processing only (also of an unfinished run:
#   tools/paper_runs.sh post-circular OUT     every dump written so far is used)
#
# Environment: NP_LINEAR (2) ranks for the linear run; RUN_TIME_LIMIT (e.g. 55m,
# empty: none) stops the circular runs after that time (timeout), keeping
# their dumps for the post-processing.
set -euo pipefail
source "$(dirname "$0")/common.sh"

usage() { sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[ $# -ge 2 ] || usage
WHAT="$1"; OUT="$2"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"

# Linear cell at the fast setting: the same inertial number as the paper-like
# default at 6x the speed (P/E 9x, overlaps 0.8 % of d on average); see the doc
# for the comparison of rupture rate, band width and overlaps.
LINEAR_VARS=(-var pressure 900 -var speed 0.09 -var nthermo 400 -var nrestart 40)
# Reduced circular ring: widths and filling in proportion to a 5 mm band.
CIRC_VARS=(-var r_in_mm 10 -var r_slit_mm 20 -var r_out_mm 32 -var height_mm 5
           -var period 10 -var ndumps 60 -var nvtk 6 -var nthermo 300)
CIRC_PERIOD=10
LIN_SPEED=0.09

with_limit() {
  if [ -n "${RUN_TIME_LIMIT:-}" ]; then timeout --signal=TERM "$RUN_TIME_LIMIT" "$@" || true
  else "$@"; fi
}

timestep_of() { awk '/^timestep/ {dt=$2} END {print dt}' "$1"; }

post_linear() {
  local run="$OUT/linear_m2" dt
  dt=$(timestep_of "$run/log.liggghts")
  "$PY" "$REPO_ROOT/post/pipeline.py" "$run" --geometry linear --dt "$dt" \
    --log "$run/liquid.log" --z-range-mm 0:19 --bin-height-mm 2 --initial-snapshot \
    --fit-all-windows --n-windows 5 \
    --solver "$BUILD_DIR/liquid-continuum" \
    | tee "$run/summary.txt"
  "$PY" "$REPO_ROOT/post/figures.py" trend --geometry linear --run "M2=$run/bridges.*.dump" \
    --band-mm 20:30 --outside-mm 0:10,40:50 --z-min-mm 3.4 \
    --shear-per-step "$(awk -v dt="$dt" -v v="$LIN_SPEED" 'BEGIN {print dt*v}')" \
    --shear-label "shear displacement [m]" --out "$run/post/trend.png" --csv "$run/post/trend.csv"
}

post_circular() {
  local m2="$OUT/circular_m2" m1="$OUT/circular_m1" dt
  dt=$(timestep_of "$m2/log.liggghts")
  "$PY" "$REPO_ROOT/post/figures.py" fig3 --m2 "$m2/bridges.*.dump" --m1 "$m1/bridges.*.dump" \
    --r-inner-mm 10 --r-slit-mm 20 --r-outer-mm 32 --bin-mm 1 --z-min-mm 1 --sector-angle 6.283185307 \
    --last 5 --out "$OUT/fig3.png" --csv "$OUT/fig3.csv"
  "$PY" "$REPO_ROOT/post/figures.py" trend --geometry circular \
    --run "M2=$m2/bridges.*.dump" --run "M1=$m1/bridges.*.dump" \
    --band-mm 17:20 --outside-mm 11.5:13,24:29 --z-min-mm 1 \
    --shear-per-step "$(awk -v dt="$dt" -v T="$CIRC_PERIOD" 'BEGIN {print dt/T}')" --shear-label turns \
    --out "$OUT/trend.png" --csv "$OUT/trend.csv"
  "$PY" "$REPO_ROOT/post/pipeline.py" "$m2" --geometry circular --sector-angle 6.283185307 \
    --dt "$dt" --log "$m2/liquid.log" --a-range-mm 10:32 --z-range-mm 0:6 --bin-width-mm 1 --initial-snapshot \
    --solver "$BUILD_DIR/liquid-continuum" | tee "$m2/summary.txt"
}

case "$WHAT" in
  linear|circular) prepare_build ;;
  post-linear|post-circular) ;;
  *) usage ;;
esac
setup_mpi_env
PY="$(find_system_python)"
cd "$REPO_ROOT"

case "$WHAT" in
  linear)
    log "linear cell, M2, ${3:-8} m of shear in $OUT/linear_m2"
    mpirun -np "${NP_LINEAR:-2}" "$BUILD_DIR/liggghts-liquid" -in input_scripts/split_bottom_linear.in \
      -log none -var outdir "$OUT/linear_m2" -var disp "${3:-8}" -var python "$PY" "${LINEAR_VARS[@]}" \
      > "$OUT/linear_m2.screen"
    post_linear ;;
  circular)
    log "reduced circular ring, M2 and M1, ${3:-3} turns, in $OUT/circular_m{2,1}"
    for model in migration suction; do
      dir="$OUT/circular_m2"; [ "$model" = suction ] && dir="$OUT/circular_m1"
      with_limit mpirun -np 1 "$BUILD_DIR/liggghts-liquid" -in input_scripts/split_bottom_circular.in \
        -log none -var outdir "$dir" -var model "$model" -var turns "${3:-3}" -var python "$PY" \
        "${CIRC_VARS[@]}" > "$dir.screen" 2>&1 &
    done
    wait
    post_circular ;;
  post-linear) post_linear ;;
  post-circular) post_circular ;;
esac
log "done: $OUT"
