#!/bin/bash
# SLURM job for the paper's own simulation domain: a sector of the circular
# split-bottom cell, 0.0873 rad (5 degrees) of the full-size ring, periodic
# in the angle through `fix wedge/periodic`, 8 turns. For use once the sector
# deck exists: it runs input_scripts/split_bottom_sector.in (override with
# DECK=...), which is expected to take the decks' common variables (outdir,
# model, turns, from fill|continue, restart_file, nthermo, ndumps, nvtk,
# nrestart, tools, python) and to end with ${outdir}/split_bottom_sector.restart
# (override with FINAL_RESTART=...). Until then the job stops at once with a
# message. Chains itself across wall-time limits (tools/cluster/chain.sh):
#
#     sbatch tools/cluster/split_bottom_sector.slurm
#     MODEL=suction sbatch tools/cluster/split_bottom_sector.slurm
#
# Cost, EXTRAPOLATED from the ring measurement (0.72 us of core time per
# grain and step, M2, 21 000 grains, 2 ranks; doc/split_bottom_cells.md),
# assuming the sector costs the same per grain: 236 000 x 0.0873 / (2 pi)
# = 3 300 grains, 3.16e6 steps per turn -> about 2.1 core hours per turn,
# 17 core hours for 8 turns: about 4.5 h on 4 ranks (8 ranks: ~2.5 h; with
# only ~800 grains per rank more ranks hardly help). Measure the first
# 0.05 turn of your run and adjust --time.
#
# Ranks and processor grid: 4 ranks by default, so the chain fits one 12 h
# job with a margin; the sector deck chooses its grid (a thin wedge splits
# best along the radius and the angle, not in z).
#
# Output cadence: as the ring (tools/cluster/split_bottom_circular.slurm):
# liquid.txt every 0.02 turn, dumps every 0.2 turn (about 0.4 MB + 0.8 MB
# each), VTK every turn, restart files every 0.05 turn (about 3 MB each).
#
#SBATCH --job-name=sector_m2
#SBATCH --ntasks=4
#SBATCH --cpus-per-task=1
#SBATCH --time=12:00:00
#SBATCH --output=%x-%j.out
#SBATCH --open-mode=append
##SBATCH --partition=compute
##SBATCH --account=myproject
set -euo pipefail

REPO_ROOT="${REPO_ROOT:-${SLURM_SUBMIT_DIR:-$PWD}}"
MODEL="${MODEL:-migration}"
TURNS="${TURNS:-8}"
case "$MODEL" in migration) tag=m2 ;; suction) tag=m1 ;; *) echo "MODEL: migration or suction" >&2; exit 1 ;; esac
RUN_DIR="${RUN_DIR:-$REPO_ROOT/runs/sector_$tag}"
DECK="${DECK:-$REPO_ROOT/input_scripts/split_bottom_sector.in}"
FINAL_RESTART="${FINAL_RESTART:-$RUN_DIR/split_bottom_sector.restart}"
if [ ! -f "$DECK" ]; then
  echo "the sector deck $DECK does not exist (yet): this job script is for use once it does" >&2
  echo "(the full ring runs with tools/cluster/split_bottom_circular.slurm)" >&2
  exit 1
fi
LIGGGHTS_EXE="${LIGGGHTS_EXE:-$REPO_ROOT/build/liggghts-liquid}"
read -r -a MPI_LAUNCH <<< "${MPI_LAUNCH:-srun}"
CHAIN_SCRIPT="$REPO_ROOT/tools/cluster/split_bottom_sector.slurm"
DECK_VARS=(-var model "$MODEL" -var turns "$TURNS"
           -var nthermo 400 -var ndumps 40 -var nvtk 8 -var nrestart 160
           -var tools "$REPO_ROOT/tools" -var python "${PYTHON:-python3}")

export OMP_NUM_THREADS=1
source "$REPO_ROOT/tools/cluster/chain.sh"
mkdir -p "$RUN_DIR"
cd "$RUN_DIR"
chain_log "$SLURM_NTASKS ranks, model $MODEL, $TURNS turns, deck $DECK"
chain_main
