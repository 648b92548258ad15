#!/usr/bin/env bash
# A sweep over a Slurm job array: task K of N runs `mgfmu sweep --shard K/N`
# (the runs whose number is K-1 modulo N) into its own CSV; a dependent job
# merges them into the CSV of the whole sweep. See docs/federation.md.
#
#   N=16 sbatch --array=1-16 docs/sweep/slurm-array.sh SYSTEM.ssp SWEEP.toml RESULTS_DIR
#   sbatch --dependency=afterok:<array job id> --wrap \
#       "mgfmu sweep-merge RESULTS_DIR/shard-*.csv --sweep SWEEP.toml --out RESULTS_DIR/sweep.csv"
#
# `mgfmu` must be on PATH on the compute nodes (or set MGFMU) and the
# system's FMUs readable there; each task unpacks them into its node's
# temporary folder.
#SBATCH --job-name=mgfmu-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=mgfmu-sweep-%A_%a.log
set -euo pipefail
SYSTEM=$1
SWEEP=$2
OUT=$3
MGFMU=${MGFMU:-mgfmu}
K=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=1-N)}
N=${N:-${SLURM_ARRAY_TASK_COUNT:?set N to the array size}}
mkdir -p "$OUT"
exec "$MGFMU" sweep "$SYSTEM" --sweep "$SWEEP" --shard "$K/$N" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet --out "$OUT/shard-$K-of-$N.csv"
