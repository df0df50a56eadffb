#!/bin/bash
# A Slurm job array over a pipeline: each array task runs one shard and writes its own manifest.
#   sbatch --array=0-15 examples/batch/slurm.sh examples/batch/shared_orbit.toml
# then, when every task has ended:
#   zahir manifest merge out/manifest-*.jsonl -o out/manifest.jsonl   (exit 3 names missing or failed jobs)
# Re-submitting the same array with RESUME=1 redoes only what is missing or failed.
#SBATCH --job-name=zahir
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=01:00:00
#SBATCH --output=zahir-%A_%a.log
set -eu
pipeline=${1:?usage: sbatch --array=0-N slurm.sh PIPELINE.toml}
zahir=${ZAHIR:-zahir}
resume=()
[ "${RESUME:-0}" = 1 ] && resume=(--resume)
mkdir -p out
exec "$zahir" run "$pipeline" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
    --manifest "out/manifest-$SLURM_ARRAY_TASK_ID.jsonl" --progress json "${resume[@]}"
