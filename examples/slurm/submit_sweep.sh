#!/bin/bash
# Submits a sweep as a Slurm job array of SHARDS shards and its merge, run after all of them.
#   examples/slurm/submit_sweep.sh SWEEP.toml OUT_DIR SHARDS
# Prints the two job ids; the result lands in OUT_DIR/merged.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
sweep=$1
out=$2
shards=$3
mkdir -p "$out"
array=$(sbatch --parsable --array="1-$shards" "$here/sweep_array.sbatch" "$sweep" "$out")
merge=$(sbatch --parsable --dependency="afterok:${array%%;*}" "$here/sweep_merge.sbatch" "$out")
echo "array job $array, merge job $merge"
