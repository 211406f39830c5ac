#!/usr/bin/env bash
# Submits a batch as an array of N shards, then one dependent unsharded run
# that makes the contact sheets and the whole batch's summary.
#
#   tools/cluster/slurm_submit.sh N MANIFEST OUTPUT_DIR
set -euo pipefail
n=${1:?usage: slurm_submit.sh N MANIFEST OUTPUT_DIR}
manifest=${2:?usage: slurm_submit.sh N MANIFEST OUTPUT_DIR}
out=${3:?usage: slurm_submit.sh N MANIFEST OUTPUT_DIR}
here=$(dirname "$0")
clshade=${CLSHADE:-build/clshade}
array=$(sbatch --parsable --array=0-$((n - 1)) "$here/slurm_array.sh" "$manifest" "$out")
# afterany: the sheets of the entries whose renders all succeeded are made even
# when some other render failed; the final run's summary lists what failed.
sbatch --parsable --dependency=afterany:"$array" --job-name=clshade-batch-final \
  --output=clshade-batch-final-%j.log --wrap "$(printf '%q ' "$clshade" batch "$manifest" -o "$out" --progress lines)"
echo "array job $array (shards 0..$((n - 1))), then the final unsharded run"
