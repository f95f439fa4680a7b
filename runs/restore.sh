#!/bin/bash
# Unpacks runs/NAME into DEST (runs/README.md): a run kept by runs/keep.sh or packed by
# runs/pack.sh, or a folder of such runs (a sweep: each subfolder holding a run.json goes to
# DEST/subfolder). Copies and gunzips; a packed run's restart becomes shear.restart.1, the
# name runs/continue.sh and tools/paper_runs.sh continue from. A DEST that already holds a
# run.json is left as it is (it may hold a run going on).
# usage: runs/restore.sh NAME DEST     (RUNS_ROOT: default this folder)
set -euo pipefail
root="${RUNS_ROOT:-$(cd "$(dirname "$0")" && pwd)}"
name="${1:?usage: runs/restore.sh NAME DEST}" dest="${2:?usage: runs/restore.sh NAME DEST}"
src="$root/$name"
[ -d "$src" ] || { echo "runs/restore.sh: ERROR: no $src" >&2; exit 2; }
restore_one() {  # src dst
  if [ -f "$2/run.json" ]; then echo "runs/restore.sh: $2 holds a run already, left as it is"; return 0; fi
  mkdir -p "$2"; cp -r "$1/." "$2/"
  find "$2" -name '*.gz' -exec gunzip -f {} +
  [ -f "$2/shear.restart" ] && mv "$2/shear.restart" "$2/shear.restart.1"
  echo "runs/restore.sh: $1 -> $2"
}
if [ -f "$src/run.json" ]; then
  restore_one "$src" "$dest"
else
  n=0
  for d in "$src"/*/; do
    d="${d%/}"; [ -f "$d/run.json" ] || continue
    restore_one "$d" "$dest/$(basename "$d")"; n=$((n + 1))
  done
  [ "$n" -gt 0 ] || { echo "runs/restore.sh: ERROR: $src holds no run (no run.json in it or its subfolders)" >&2; exit 2; }
fi
