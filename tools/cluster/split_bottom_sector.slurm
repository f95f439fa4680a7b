#!/bin/bash
# SLURM job for the paper's own simulation domain: a sector of the circular
# split-bottom cell, 0.0873 rad (5 degrees) of the full-size ring, periodic
# in the angle through `fix wedge/periodic` (input_scripts/split_bottom_sector.in,
# doc/fix_wedge_periodic.md), 8 turns. Chains itself across wall-time limits
# (tools/cluster/chain.sh):
#
#     sbatch tools/cluster/split_bottom_sector.slurm
#     MODEL=suction sbatch tools/cluster/split_bottom_sector.slurm
#     SEED=32452843 INS_SEED=86028121 RUN_DIR=$PWD/runs/sector_m2_s2 sbatch ...
#
# Environment: MODEL (migration | suction), TURNS (8), SETTING (fast: E = 1 MPa,
# 37.5 s per turn, the setting of the README's runs, doc/split_bottom_cells.md
# "The fast setting of the paper's sector"; paper: the deck's defaults, E = 5 MPa,
# 75 s per turn, 4.5 x the steps), SEED and INS_SEED (radii and insertion: the
# independent runs), RUN_DIR, DECK, LIGGGHTS_EXE, MPI_LAUNCH, PYTHON.
#
# One rank: the deck's grid is `processors 1 1 *`, and a z split leaves every
# grain on the lower rank (the box is tall for pouring; LIGGGHTS 3.8 has no
# `balance`), so more ranks give nothing; run seeds as separate jobs instead.
# Cost MEASURED on one core of the development machine (M2, fast setting,
# shear stage, 2026-12-18): about 1.8 ms per step, 5.66e6 steps for 8 turns:
# about 3 h (M1: 1.09 x); the paper setting about 13 h, two 12 h jobs of the
# chain (2026-12-24 15:40, bench/ring_cost.sh, the paper setting over the
# first 2 000 steps of a fresh packing: 0.75 ms per step, 0.227 us per
# grain-step, 18 MB in LIGGGHTS' count, 55 MB peak RSS; the full ring's
# grain-step costs 1.8 x as much; at 03:37, before issue 25's last levers,
# 1.09 ms per step). Measure the first 0.05 turn of your run and adjust --time.
#
# Output cadence: thermo and liquid.txt 400 times over the run, atom and bridge
# dumps every 0.5 turn (16 over 8 turns, as the README's runs; about 0.4 MB +
# 0.8 MB each), VTK twice, restart files 80 times (about 3 MB each).
#
#SBATCH --job-name=sector_m2
#SBATCH --ntasks=1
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
  echo "the sector deck $DECK does not exist (DECK=...)" >&2
  exit 1
fi
LIGGGHTS_EXE="${LIGGGHTS_EXE:-$REPO_ROOT/build/liggghts-liquid}"
read -r -a MPI_LAUNCH <<< "${MPI_LAUNCH:-srun}"
CHAIN_SCRIPT="$REPO_ROOT/tools/cluster/split_bottom_sector.slurm"
case "${SETTING:-fast}" in
  fast)  SETTING_VARS=(-var youngs 1e6 -var period 37.5) ;;
  paper) SETTING_VARS=() ;;
  *) echo "SETTING: fast or paper" >&2; exit 1 ;;
esac
DECK_VARS=(-var model "$MODEL" -var turns "$TURNS" "${SETTING_VARS[@]}"
           -var seed "${SEED:-15485863}" -var ins_seed "${INS_SEED:-67867967}"
           -var nthermo 400 -var ndumps "$(awk -v t="$TURNS" 'BEGIN {n = int(2 * t + 0.5); print (n < 1 ? 1 : n)}')"
           -var nvtk 2 -var nrestart 80
           -var tools "$REPO_ROOT/tools" -var python "${PYTHON:-python3}")

export OMP_NUM_THREADS=1
source "$REPO_ROOT/tools/cluster/chain.sh"
mkdir -p "$RUN_DIR"
cd "$RUN_DIR"
chain_log "$SLURM_NTASKS ranks, model $MODEL, $TURNS turns, deck $DECK"
chain_main
