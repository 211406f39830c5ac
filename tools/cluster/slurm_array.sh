#!/usr/bin/env bash
# clshade batch as a Slurm job array: task K of N renders shard K/N of the
# manifest (the jobs whose index mod N == K); clshade reads
# SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT itself.
# OUTPUT_DIR must be on a file system every node sees.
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
# A task that is requeued or resubmitted skips what it already wrote; its log
# keeps the earlier attempt's lines (--open-mode=append).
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
# Exit status 1 when a render failed (the summary says which), 2 for a bad manifest.
exec "$clshade" batch "$manifest" -o "$out" --progress lines
