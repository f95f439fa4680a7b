#!/bin/bash
# Keeps the results of a *finished* run in runs/NAME (runs/README.md), for a sweep that spans
# sittings when the run's folder (its dumps) is too large to commit: what the sweep's tables
# and its later runs read from it, not the dumps. That is run.json, liquid.txt (gzipped),
# log.liggghts, shear_start.in, summary.txt, post/summary.json, band.csv, trend.csv and
# depletion.csv (post/deborah.py table), the first atoms dump (the grain count) and KEPT
# (what was kept, from where, the final step). With --reference also what a run that plans
# others or starts from its packing needs (post/deborah.py mu, tools/paper_runs.sh rate):
# packed.restart (gzipped) and the last atoms and bridges dumps (the network's stiffness).
# runs/restore.sh unpacks it; tools/paper_runs.sh takes a folder with KEPT as finished and
# does not post-process it again.
# usage: runs/keep.sh [--reference] RUN_DIR NAME      (RUNS_ROOT: default this folder)
set -euo pipefail
reference=0
[ "${1:-}" = --reference ] && { reference=1; shift; }
src="${1:?usage: runs/keep.sh [--reference] RUN_DIR NAME}"
name="${2:?usage: runs/keep.sh [--reference] RUN_DIR NAME}"
root="${RUNS_ROOT:-$(cd "$(dirname "$0")" && pwd)}"
die() { echo "runs/keep.sh: ERROR: $*" >&2; exit 2; }
final=$(ls "$src"/split_bottom_*.restart 2>/dev/null | head -1 || true)
[ -n "$final" ] || die "$src has no final restart (split_bottom_*.restart): not finished; use runs/pack.sh"
[ -f "$src/run.json" ] && [ -f "$src/post/summary.json" ] ||
  die "$src needs run.json and post/summary.json (run post/pipeline.py first)"
dumps() {  # kind: the run's dumps of that kind, by step
  ls "$src" | grep -E "^$1\.[0-9]+\.dump(\.gz)?$" | sort -t. -k2,2n || true
}
keep_dump() {  # file name in src
  case "$1" in *.gz) cp "$src/$1" "$dst/" ;; *) gzip -c "$src/$1" > "$dst/$1.gz" ;; esac
}
first_atoms=$(dumps atoms | head -1)
[ -n "$first_atoms" ] || die "$src has no atoms dump"
dst="$root/$name"
rm -rf "$dst"; mkdir -p "$dst/post"
for f in run.json log.liggghts shear_start.in summary.txt; do [ -f "$src/$f" ] && cp "$src/$f" "$dst/"; done
[ -f "$src/liquid.txt" ] && gzip -c "$src/liquid.txt" > "$dst/liquid.txt.gz"
for f in summary.json band.csv trend.csv depletion.csv; do [ -f "$src/post/$f" ] && cp "$src/post/$f" "$dst/post/"; done
keep_dump "$first_atoms"
if [ "$reference" = 1 ]; then
  [ -f "$src/packed.restart" ] && gzip -c "$src/packed.restart" > "$dst/packed.restart.gz"
  last_bridges=$(dumps bridges | tail -1)
  [ -n "$last_bridges" ] || die "$src has no bridges dump"
  step="${last_bridges#bridges.}"; step="${step%%.dump*}"
  keep_dump "$last_bridges"
  for f in "atoms.$step.dump" "atoms.$step.dump.gz"; do [ -f "$src/$f" ] && keep_dump "$f"; done
fi
printf 'results of a finished run, kept by runs/keep.sh%s from %s (final restart %s)\n' \
  "$([ "$reference" = 1 ] && echo " --reference")" "$(basename "$src")" "$(basename "$final")" > "$dst/KEPT"
echo "runs/keep.sh: $src -> $dst ($(du -sh "$dst" | cut -f1))"
