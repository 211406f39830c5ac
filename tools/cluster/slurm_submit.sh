#!/usr/bin/env bash
# Submits a batch as an array of N shards (tools/cluster/slurm_array.sh), then
# one dependent unsharded run of the same script that makes the contact
# sheets and the whole batch's summary (docs/cluster.md).
#
#   tools/cluster/slurm_submit.sh [SBATCH_OPTION...] N MANIFEST OUTPUT_DIR
#
# SBATCH_OPTIONs, each one word (--cpus-per-task=2, not -c 2), go to both
# sbatch calls and override slurm_array.sh's #SBATCH lines (4 CPUs, 4G, 1 h):
#   tools/cluster/slurm_submit.sh --cpus-per-task=2 --mem=1G --partition=short 8 m.json out
# Each job's log is written where this script runs (clshade-batch-ARRAY_K.log,
# clshade-batch-final-FINAL.log). Prints "ARRAY_ID FINAL_ID" on stdout.
# The clshade binary: $CLSHADE, default this checkout's build/clshade.
set -euo pipefail
usage="usage: slurm_submit.sh [SBATCH_OPTION...] N MANIFEST OUTPUT_DIR"
here=$(cd "$(dirname "$0")" && pwd)
options=()
while [ $# -gt 0 ] && [ "${1#-}" != "$1" ]; do options+=("$1"); shift; done
[ $# -eq 3 ] || { echo "$usage" >&2; exit 2; }
n=$1
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "slurm_submit.sh: N must be a positive integer (got \"$n\"); $usage" >&2; exit 2; }
[ -f "$2" ] || { echo "slurm_submit.sh: no manifest at $2" >&2; exit 2; }
# Absolute paths: the jobs may start in another folder (--chdir).
manifest=$(realpath "$2")
out=$(realpath -m "$3")
clshade=$(realpath -m "${CLSHADE:-$here/../../build/clshade}")
[ -x "$clshade" ] || { echo "slurm_submit.sh: no clshade binary at $clshade (build it, or set CLSHADE)" >&2; exit 2; }
job=("$here/slurm_array.sh" "$manifest" "$out" "$clshade")
# A request no node can meet would stay pending for ever: let sbatch refuse it now.
sbatch --test-only --quiet "${options[@]}" --array=0-$((n - 1)) "${job[@]}" 2> /dev/null ||
  { sbatch --test-only "${options[@]}" --array=0-$((n - 1)) "${job[@]}" 2>&1 | sed 's/^/slurm_submit.sh: /' >&2 || true
    echo "slurm_submit.sh: Slurm cannot run these tasks; pass SBATCH_OPTIONs the nodes can meet (--cpus-per-task=, --mem=)" >&2
    exit 2; }
array=$(CLSHADE_SHARD_COUNT=$n sbatch --parsable "${options[@]}" --array=0-$((n - 1)) "${job[@]}")
array=${array%%;*}  # --parsable prints "id;cluster" on a multi-cluster set-up
# afterany: the sheets of the entries whose renders all succeeded are made even
# when some other render failed; the final run's summary lists what failed
# (and it renders again whatever a failed task left).
final=$(sbatch --parsable "${options[@]}" --dependency=afterany:"$array" --job-name=clshade-batch-final \
  --output=clshade-batch-final-%j.log "${job[@]}")
final=${final%%;*}
echo "slurm_submit.sh: array job $array (shards 0..$((n - 1))), then job $final, the final unsharded run" >&2
echo "$array $final"
