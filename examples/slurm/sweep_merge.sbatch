#!/bin/bash
# Joins the shards of a sweep run by sweep_array.sbatch into OUT_DIR/merged (runs.csv,
# summary.json, summary.md equal to what the whole sweep on one machine writes).
#   sbatch --dependency=afterok:ARRAY_JOB_ID examples/slurm/sweep_merge.sbatch OUT_DIR
#SBATCH --job-name=furrow-sweep-merge
#SBATCH --output=furrow-sweep-merge-%j.out
set -euo pipefail
out=$1
"${FURROW:-furrow}" sweep merge "$out"/shard-* --out "$out/merged"
