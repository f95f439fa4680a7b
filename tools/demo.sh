#!/usr/bin/env bash
# The main job: installs what is missing, builds, shears the paper's linear
# split-bottom cell (input_scripts/split_bottom_linear.in, model M2) on 2 MPI
# ranks, post-processes it (post/pipeline.py: bins, shear band, fit of the
# continuum equation's C, figures) and prints a short summary.
# Usage: tools/demo.sh [output folder, default ./out/demo] [shear displacement in m, default 0.1]
# (0.1 m takes about 10 minutes on 2 cores; the paper's result needs 8 m:
#  see doc/split_bottom_cells.md.)
set -euo pipefail
source "$(dirname "$0")/common.sh"

OUT="${1:-$REPO_ROOT/out/demo}"
DISP="${2:-0.1}"
prepare_build
mkdir -p "$OUT"
PY="$(find_system_python)"
log "shearing the linear split-bottom cell by $DISP m on 2 MPI ranks in $OUT"
(cd "$REPO_ROOT" && mpirun -np 2 "$BUILD_DIR/liggghts-liquid" \
   -in input_scripts/split_bottom_linear.in -var outdir "$OUT" -var disp "$DISP" \
   -var python "$PY" -log "$OUT/log.liggghts" -echo log > "$OUT/screen.txt")
DT=$(awk '/^timestep/ {dt=$2} END {print dt}' "$OUT/log.liggghts")
log "post-processing (timestep $DT s)"
"$PY" "$REPO_ROOT/post/pipeline.py" "$OUT" --geometry linear --dt "$DT" --initial-snapshot --fit-all-windows \
  --solver "$BUILD_DIR/liquid-continuum" | tee "$OUT/summary.txt"
log "done: figures, CSV and summary in $OUT/post and $OUT/summary.txt"
