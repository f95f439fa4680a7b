#!/bin/bash
# Goes on with this run (see runs/README.md): copies this folder to RUN_DIR (default
# /tmp/runs/sector_m1_s1), unpacks it and continues from its restart file with the
# repository's build/liggghts-liquid, one rank, reading a copy of the decks.
# usage: runs/sector_m1_s1/continue.sh [RUN_DIR]
set -e
repo="$(cd "$(dirname "$0")/../.." && pwd)"
d="${1:-/tmp/runs/sector_m1_s1}"
if [ ! -f "$d/shear.restart.1" ] && [ ! -f "$d/shear.restart.2" ]; then
  mkdir -p "$d"; cp -r "$repo/runs/sector_m1_s1/." "$d/"; gunzip -f "$d"/*.gz
  mv "$d/shear.restart" "$d/shear.restart.1"
fi
mkdir -p "$d/.decks"; cp -r "$repo/input_scripts" "$repo/tools" "$d/.decks/"
r=$(ls -t "$d"/shear.restart.[12] | head -1)
cd "$d/.decks"
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
exec mpirun -np 1 "$repo/build/liggghts-liquid" -in input_scripts/split_bottom_sector.in -log none \
  -var outdir "$d" -var model suction -var seed 15485863 -var ins_seed 67867967 -var youngs 1e6 -var period 37.5 -var ndumps 16 -var nvtk 2 -var nthermo 400 -var nrestart 80 -var python /usr/bin/python3 \
  -var from continue -var restart_file "$r" >> "$d.screen" 2>&1
