#!/usr/bin/env bash
# clshade batch as a Slurm job array: task K of N renders shard K/N of the
# manifest (the jobs whose index mod N == K), K from SLURM_ARRAY_TASK_ID, N
# from CLSHADE_SHARD_COUNT or else from the array (clshade reads
# SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT itself). OUTPUT_DIR must be
# on a file system every node sees.
#
#   sbatch --array=0-7 tools/cluster/slurm_array.sh MANIFEST OUTPUT_DIR [CLSHADE]
#
# CLSHADE is the clshade binary (default $CLSHADE, else build/clshade in the
# job's working folder, which is where sbatch ran). Relative paths are read
# in that folder too. Without --array this is one unsharded run of the whole
# manifest. Options on sbatch's command line override the #SBATCH lines below
# (a node with fewer than 4 CPUs needs --cpus-per-task).
#
# The contact sheets need every shard's images: once the array is done, one
# unsharded run skips the renders (all complete) and makes them, with one
# summary of the whole batch (tools/cluster/slurm_submit.sh does both steps).
# A task that is requeued skips what it already wrote; its log keeps the
# earlier attempt's lines (--open-mode=append). Once the array's record is
# gone, one task K of N again:
#   CLSHADE_SHARD_COUNT=N sbatch --array=K tools/cluster/slurm_array.sh MANIFEST OUTPUT_DIR
#SBATCH --job-name=clshade-batch
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --output=clshade-batch-%A_%a.log
#SBATCH --open-mode=append
set -euo pipefail
usage="usage: sbatch [--array=0-(N-1)] slurm_array.sh MANIFEST OUTPUT_DIR [CLSHADE]"
manifest=${1:?$usage}
out=${2:?$usage}
clshade=${3:-${CLSHADE:-build/clshade}}
[ -x "$clshade" ] || { echo "slurm_array.sh: no clshade binary at $clshade (in $(pwd)); pass its path or set CLSHADE" >&2; exit 2; }
# PoCL's threads: the CPUs Slurm gave this task, not the whole node.
export POCL_MAX_PTHREAD_COUNT=${SLURM_CPUS_PER_TASK:-4}
# The shard: this task's ID of CLSHADE_SHARD_COUNT where that is set
# (slurm_submit.sh sets it), so that a task resubmitted alone (--array=K)
# still renders shard K of N; otherwise clshade's own reading of the array
# (ID - MIN of COUNT), right only while the whole array runs.
shard=()
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ] && [ -n "${CLSHADE_SHARD_COUNT:-}" ]; then
  shard=(--shard "$SLURM_ARRAY_TASK_ID/$CLSHADE_SHARD_COUNT")
fi
# Exit status 1 when a render failed (the summary says which), 2 for a bad manifest.
exec "$clshade" batch "$manifest" -o "$out" "${shard[@]}" --progress lines
