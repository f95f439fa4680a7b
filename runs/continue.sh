#!/bin/bash
# Goes on with a run committed under runs/NAME (runs/README.md): copies the folder to
# RUN_DIR (default /tmp/runs/NAME), unpacks it and continues from its restart file with
# the repository's build/liggghts-liquid on one rank, reading a copy of the decks.
# The deck and the run's variables come from runs/NAME/continue.vars (DECK=..., VARS=...).
# Called again on the same RUN_DIR it goes on from the newer of its restart files.
# usage: runs/continue.sh NAME [RUN_DIR]
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
name="${1:?usage: runs/continue.sh NAME [RUN_DIR]}"
src="$repo/runs/$name"
[ -f "$src/continue.vars" ] || { echo "runs/continue.sh: no $src/continue.vars" >&2; exit 2; }
DECK="" VARS=""
# shellcheck disable=SC1091
source "$src/continue.vars"
if [ -z "$VARS" ]; then
  echo "runs/continue.sh: ERROR: $src was packed from a sweep (no VARS in continue.vars): restore it with" \
       "runs/restore.sh and run the sweep's tools/paper_runs.sh command again (runs/README.md)" >&2
  exit 2
fi
d="${2:-/tmp/runs/$name}"
if [ ! -f "$d/shear.restart.1" ] && [ ! -f "$d/shear.restart.2" ]; then
  "$repo/runs/restore.sh" "$name" "$d"
fi
mkdir -p "$d/.decks"; cp -r "$repo/input_scripts" "$repo/tools" "$d/.decks/"
r=$(ls -t "$d"/shear.restart.[12] | head -1)
cd "$d/.decks"
export OMPI_ALLOW_RUN_AS_ROOT="${OMPI_ALLOW_RUN_AS_ROOT:-1}" OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}"
# unbound (tools/common.sh setup_mpi_env): two runs side by side use both cores
export OMPI_MCA_hwloc_base_binding_policy="${OMPI_MCA_hwloc_base_binding_policy:-none}"
# shellcheck disable=SC2086
exec mpirun -np 1 "$repo/build/liggghts-liquid" -in "input_scripts/$DECK" -log none \
  -var outdir "$d" $VARS -var python /usr/bin/python3 \
  -var from continue -var restart_file "$r" >> "$d.screen" 2>&1
