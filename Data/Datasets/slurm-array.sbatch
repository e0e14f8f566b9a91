#!/usr/bin/env bash
# A dataset manifest over a Slurm job array: each array task renders its shard of the items into
# one shared output folder, and the last to finish writes index.csv (README, "Datasets beyond one
# machine"). The union is byte for byte the single run's; a task that dies or times out loses only
# its unfinished items: resubmit the same array (or just the failed indices) and finished items are
# kept.
#
#   sbatch --array=0-99 Data/Datasets/slurm-array.sbatch MANIFEST OUTPUT
#
# VDRR_DATASET names the vdrr-dataset binary (default: the one on PATH). Any array range works
# (0-99, 1-100): the shard index counts from the range's first task.
#SBATCH --job-name=vdrr-dataset
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=02:00:00
#SBATCH --output=vdrr-dataset-%A_%a.log
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: sbatch --array=0-N Data/Datasets/slurm-array.sbatch MANIFEST OUTPUT" >&2
  exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?not a Slurm array task (submit with sbatch --array=...)}"
: "${SLURM_ARRAY_TASK_COUNT:?not a Slurm array task (submit with sbatch --array=...)}"
index=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
exec "${VDRR_DATASET:-vdrr-dataset}" "$1" -o "$2" \
  --shard "$index/$SLURM_ARRAY_TASK_COUNT" --threads "${SLURM_CPUS_PER_TASK:-0}"
