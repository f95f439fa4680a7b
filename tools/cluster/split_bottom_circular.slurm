#!/bin/bash
# SLURM job for the paper's full-size circular split-bottom cell
# (input_scripts/split_bottom_circular.in at scale 1: radii 100 / 150 /
# 180 mm, 15 mm filling, about 236 000 grains, 8 turns at 75 s per turn,
# 2.53e7 steps), model M2 by default. It chains itself across wall-time
# limits (tools/cluster/chain.sh): submit it once, from the repository root:
#
#     sbatch tools/cluster/split_bottom_circular.slurm
#     MODEL=suction RUN_DIR=$PWD/runs/circular_m1 sbatch tools/cluster/split_bottom_circular.slurm
#
# Settings (environment variables at sbatch time; sbatch passes the
# environment on): RUN_DIR (runs/circular_<model>), MODEL (migration = M2 |
# suction = M1), TURNS (8), LIGGGHTS_EXE (build/liggghts-liquid; or lmp_auto
# of a LIGGGHTS source-tree build, tools/install_into_liggghts.sh),
# MPI_LAUNCH ("srun"; e.g. "mpirun -np $SLURM_NTASKS" for Open MPI's mpirun
# inside the allocation), CHAIN_MAX (20 jobs).
#
# Cost MEASURED at full size (2026-12-24 15:40, bench/ring_cost.sh,
# bench/RESULTS.md "The full ring's cost, again"; M2, the deck's defaults,
# 235 968 grains on the lattice start, 2 000 shear steps): 0.416 us of core
# time per grain and step on 1 rank (98 ms per step), 0.379 on 2 ranks (45 ms
# per step); memory per rank: LIGGGHTS 389 MB on 1 rank, 203 MB on 2, peak
# RSS 619 / 347 MB (about 55 MB plus 2.5 kB per grain: ~70 MB per rank at 64
# ranks). EXTRAPOLATED from that: 3.16e6 steps per turn -> 79 core hours per
# turn, 630 for 8 turns; LIGGGHTS 3.8 cannot balance the load, and the
# uniform 8 x 8 grid puts up to 1.8 x the mean number of grains on the ranks
# inside the annulus, so about 2.2 h per turn on 64 ranks, 18 h for 8 turns
# (9 h on 128, 4.5 h on 256; M1 with every 1000: about 35 h on 64), if the
# cost per grain-step holds at a few thousand grains per rank, which the
# measurement (1 and 2 ranks) does not show. One 24 h job, two with queue
# margins; time the first 0.05 turn.
#
# Ranks and processor grid: the deck says `processors * * 1`; LIGGGHTS
# factors the rank count over the square box: 64 -> 8 x 8 x 1, 128 -> 16 x 8,
# 256 -> 16 x 16 (about 3 700, 1 800, 900 grains per rank; below ~2 000 per
# rank LIGGGHTS stops scaling well). Use a multiple of your nodes' cores.
#
# Output cadence over the 8 turns (deck variables, set below): thermo and
# liquid.txt every 0.02 turn (nthermo 400), atoms + bridges dumps every
# 0.2 turn (ndumps 40: about 30 MB + 60 MB each, 3.6 GB in all; sizes per
# grain and bridge as measured in the linear cell), VTK every turn (nvtk 8),
# restart files every 0.05 turn (nrestart 160: ~13 min of a 64-rank job,
# about 200 MB each, two kept).
#
#SBATCH --job-name=circ_m2
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --output=%x-%j.out
#SBATCH --open-mode=append
#
# Add what your cluster needs, e.g.:
##SBATCH --partition=compute
##SBATCH --account=myproject
##SBATCH --mem-per-cpu=2G
set -euo pipefail

REPO_ROOT="${REPO_ROOT:-${SLURM_SUBMIT_DIR:-$PWD}}"
[ -f "$REPO_ROOT/input_scripts/split_bottom_circular.in" ] ||
  { echo "run sbatch from the repository root (or set REPO_ROOT)" >&2; exit 1; }
MODEL="${MODEL:-migration}"
TURNS="${TURNS:-8}"
case "$MODEL" in migration) tag=m2 ;; suction) tag=m1 ;; *) echo "MODEL: migration or suction" >&2; exit 1 ;; esac
RUN_DIR="${RUN_DIR:-$REPO_ROOT/runs/circular_$tag}"
DECK="$REPO_ROOT/input_scripts/split_bottom_circular.in"
FINAL_RESTART="$RUN_DIR/split_bottom_circular.restart"
LIGGGHTS_EXE="${LIGGGHTS_EXE:-$REPO_ROOT/build/liggghts-liquid}"
read -r -a MPI_LAUNCH <<< "${MPI_LAUNCH:-srun}"
CHAIN_SCRIPT="$REPO_ROOT/tools/cluster/split_bottom_circular.slurm"
# the same -var values in every job of the chain (the deck needs them again
# when it continues from a restart file)
DECK_VARS=(-var model "$MODEL" -var turns "$TURNS" -var scale 1
           -var nthermo 400 -var ndumps 40 -var nvtk 8 -var nrestart 160
           -var tools "$REPO_ROOT/tools" -var python "${PYTHON:-python3}")

export OMP_NUM_THREADS=1
source "$REPO_ROOT/tools/cluster/chain.sh"
cd "$RUN_DIR" 2>/dev/null || { mkdir -p "$RUN_DIR"; cd "$RUN_DIR"; }
chain_log "$SLURM_NTASKS ranks, model $MODEL, $TURNS turns, $LIGGGHTS_EXE"
chain_main
