#!/usr/bin/env bash
# The main job: installs what is missing, builds, shears the paper's linear
# split-bottom cell (input_scripts/split_bottom_linear.in, model M2) on 2 MPI
# ranks, post-processes it (post/pipeline.py: bins, shear band, fit of the
# continuum equation's C, figures) and prints a short summary, with the
# values expected for the default displacement next to those obtained.
# Usage: tools/demo.sh [output folder, default ./out/demo] [shear displacement in m, default 0.1]
# (0.1 m takes about 10 minutes on 2 idle cores; the paper's result needs 8 m:
#  see doc/split_bottom_cells.md.)
# While it runs it prints one progress line every DEMO_PROGRESS_EVERY seconds
# (default 30): the stage, the shear done of the total, the elapsed time and
# an estimate of the time left.
set -euo pipefail
source "$(dirname "$0")/common.sh"

OUT="${1:-$REPO_ROOT/out/demo}"
DISP="${2:-0.1}"
EVERY="${DEMO_PROGRESS_EVERY:-30}"
prepare_build
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
PY="$(find_system_python)"
LOG="$OUT/log.liggghts"
# liquid.log is appended to by the deck (so that a continued run extends it);
# the demo starts a fresh run, so a previous demo's rows must go.
rm -f "$OUT/liquid.log" "$LOG" "$OUT/screen.txt"

fmt_time() {  # seconds -> 1h02m03s / 2m03s / 3s
  local s=$1
  if [ "$s" -ge 3600 ]; then printf '%dh%02dm%02ds' $((s / 3600)) $((s % 3600 / 60)) $((s % 60))
  elif [ "$s" -ge 60 ]; then printf '%dm%02ds' $((s / 60)) $((s % 60))
  else printf '%ds' "$s"; fi
}

# Follows the run: before the shear, the step column of LIGGGHTS' screen
# output (pour and press); during the shear, the deck's liquid.log (step,
# shear displacement, liquid figures), with the time left from the shear
# rate so far.
follow_progress() {
  local start=$1 shear_t0="" shear_d0="" now elapsed line step done pct rate left
  while sleep "$EVERY"; do
    now=$(date +%s); elapsed=$((now - start))
    line=$(awk '$1 ~ /^[0-9]+$/ && NF >= 10 {l = $0} END {print l}' "$OUT/liquid.log" 2>/dev/null || true)
    if [ -n "$line" ]; then
      done=$(awk '{print $2}' <<<"$line")
      if [ -z "$shear_t0" ]; then shear_t0=$now; shear_d0=$done; fi
      pct=$(awk -v d="$done" -v t="$DISP" 'BEGIN {printf "%.0f", 100 * d / t}')
      left=$(awk -v d="$done" -v d0="$shear_d0" -v t="$DISP" -v dt=$((now - shear_t0)) \
        'BEGIN { if (dt > 0 && d > d0) printf "%d", (t - d) * dt / (d - d0); else print "" }')
      log "shear $(printf '%.4f' "$done") of $DISP m ($pct %), elapsed $(fmt_time $elapsed)$(
        [ -n "$left" ] && echo ", about $(fmt_time "$left") left" || echo ", estimating time left"
      ), bridges $(awk '{printf "%d", $6}' <<<"$line"), ruptures $(awk '{printf "%d", $7}' <<<"$line")"
    else
      step=$(awk '/^ *Step/ {t = 1; next} /^Loop time/ {t = 0} t && $1 ~ /^[0-9]+$/ {s = $1}
                  END {print s}' "$OUT/screen.txt" 2>/dev/null || true)
      log "preparing the packing (insert, pour, press): step ${step:-0}, elapsed $(fmt_time $elapsed)"
    fi
  done
}

log "shearing the linear split-bottom cell by $DISP m on 2 MPI ranks in $OUT"
log "LIGGGHTS log: $LOG (follow it with: tail -f $LOG); screen output: $OUT/screen.txt"
START=$(date +%s)
follow_progress "$START" &
FOLLOWER=$!
trap 'kill "$FOLLOWER" 2>/dev/null || true' EXIT
status=0
# LIGGGHTS' screen output line by line (stdbuf), so that the progress lines
# see the thermo steps as they come (its log file is written in blocks)
LINEBUF=()
command -v stdbuf >/dev/null 2>&1 && LINEBUF=(stdbuf -oL)
(cd "$REPO_ROOT" && "${LINEBUF[@]}" mpirun -np 2 "$BUILD_DIR/liggghts-liquid" \
   -in input_scripts/split_bottom_linear.in -var outdir "$OUT" -var disp "$DISP" \
   -var python "$PY" -log "$LOG" -echo log > "$OUT/screen.txt") || status=$?
kill "$FOLLOWER" 2>/dev/null || true
wait "$FOLLOWER" 2>/dev/null || true
if [ "$status" -ne 0 ]; then
  log "LIGGGHTS stopped with status $status; the end of $LOG:"
  tail -n 20 "$LOG" >&2 || true
  exit "$status"
fi
log "LIGGGHTS done in $(fmt_time $(($(date +%s) - START)))"

DT=$(awk '/^timestep/ {dt=$2} END {print dt}' "$LOG")
log "post-processing (timestep $DT s)"
"$PY" "$REPO_ROOT/post/pipeline.py" "$OUT" --geometry linear --dt "$DT" --initial-snapshot --fit-all-windows \
  --solver "$BUILD_DIR/liquid-continuum" | tee "$OUT/summary.txt"

"$PY" "$REPO_ROOT/tools/demo_expected.py" "$OUT" "$DISP" | tee -a "$OUT/summary.txt"
log "done: figures, CSV and summary in $OUT/post and $OUT/summary.txt; log in $LOG"
