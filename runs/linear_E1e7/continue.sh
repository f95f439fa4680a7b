#!/bin/bash
# Goes on with this run (see runs/README.md): copies this folder to RUN_DIR (default
# /tmp/runs/linear_E1e7), unpacks it and continues from its restart file with the
# repository's build/liggghts-liquid, one rank, reading a copy of the decks.
# usage: runs/linear_E1e7/continue.sh [RUN_DIR]
set -e
repo="$(cd "$(dirname "$0")/../.." && pwd)"
d="${1:-/tmp/runs/linear_E1e7}"
if [ ! -f "$d/shear.restart.1" ] && [ ! -f "$d/shear.restart.2" ]; then
  mkdir -p "$d"; cp -r "$repo/runs/linear_E1e7/." "$d/"; gunzip -f "$d"/*.gz
  mv "$d/shear.restart" "$d/shear.restart.1"
fi
mkdir -p "$d/.decks"; cp -r "$repo/input_scripts" "$repo/tools" "$d/.decks/"
r=$(ls -t "$d"/shear.restart.[12] | head -1)
cd "$d/.decks"
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
exec mpirun -np 1 "$repo/build/liggghts-liquid" -in input_scripts/split_bottom_linear.in -log none \
  -var outdir "$d" -var disp 2 -var pressure 900 -var speed 0.09 -var youngs 1e7 -var nthermo 400 -var nrestart 40 -var python /usr/bin/python3 \
  -var from continue -var restart_file "$r" >> "$d.screen" 2>&1
