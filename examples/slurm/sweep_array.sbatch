#!/bin/bash
# One shard of a furrow sweep per array task: task I of an array 1-N runs `--shard I/N`.
#   sbatch --array=1-N examples/slurm/sweep_array.sbatch SWEEP.toml OUT_DIR
# Shard I writes OUT_DIR/shard-I; join them with sweep_merge.sbatch (submit_sweep.sh does both).
# FURROW names the furrow binary (default: furrow on PATH).
#SBATCH --job-name=furrow-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=furrow-sweep-%A_%a.out
set -euo pipefail
sweep=$1
out=$2
shard=${SLURM_ARRAY_TASK_ID:?submit with --array=1-N}
shards=${SLURM_ARRAY_TASK_COUNT:-${SLURM_ARRAY_TASK_MAX}}
status=0
"${FURROW:-furrow}" sweep "$sweep" --out "$out/shard-$shard" --shard "$shard/$shards" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --no-progress || status=$?
# 9: the shard finished and some of its runs failed; runs.csv records them, the merge goes on.
if [ "$status" -ne 0 ] && [ "$status" -ne 9 ]; then exit "$status"; fi
