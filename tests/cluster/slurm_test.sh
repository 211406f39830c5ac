#!/usr/bin/env bash
# ctest "cluster" (docs/cluster.md): a batch through a real Slurm scheduler.
# Starts a single-node cluster in a temporary folder (tools/cluster/
# local_slurm.sh), submits tests/cluster/manifest.json as a user would
# (tools/cluster/slurm_submit.sh: an array of 3 shards, then the dependent
# unsharded run), requeues array task 0 while it renders, and checks that:
#   - every job ends COMPLETED, task 0 after one restart;
#   - the requeued task skipped exactly the outputs its first attempt had
#     completed and rendered the others; its log keeps both attempts;
#   - the shards left the contact sheets, the final run wrote both and one
#     summary of the whole batch;
#   - the outputs equal an unsharded `clshade batch` byte for byte (PNG only:
#     EXR stores a time), with no temporaries left;
#   - every daemon it started has stopped (by PID), on failure too.
# Exit 77 (ctest's SKIP_RETURN_CODE) when not root, saying why.
#
#   tests/cluster/slurm_test.sh CLSHADE
set -euo pipefail
clshade=$(realpath "${1:?usage: slurm_test.sh CLSHADE}")
src=$(cd "$(dirname "$0")/../.." && pwd)
manifest=$src/tests/cluster/manifest.json
skip=77
deadline=$((SECONDS + 120))  # well below ctest's TIMEOUT (240 s), so that the stop runs

say() { echo "slurm_test: $*"; }
fail() { echo "slurm_test: FAIL: $*" >&2; exit 1; }

if [ "$(id -u)" -ne 0 ]; then
  missing=()
  for p in slurmctld slurmd slurm-client munge jq; do
    dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    say "SKIP: needs root, and the packages ${missing[*]} (as root, tools/cluster/install_slurm.sh installs them)"
  else
    say "SKIP: needs root (slurmd starts each job as its user)"
  fi
  exit $skip
fi
"$src/tools/cluster/install_slurm.sh"

tmp=$(mktemp -d /tmp/clshade-slurm-test.XXXXXX)
chmod 755 "$tmp"  # munged wants its socket's folders reachable by all
cluster=$tmp/cluster
export SLURM_CONF=$cluster/slurm.conf
pids=()  # NAME:PID of each daemon started

# Whether process PID is still program NAME with a thread that is not a
# zombie (a stopped daemon may wait a while for init to reap it).
running() {
  local states
  [ "$(cat "/proc/$2/comm" 2> /dev/null)" = "$1" ] || return 1
  states=$(grep -h '^State:' /proc/"$2"/task/*/status 2> /dev/null || true)
  grep -qv 'Z (zombie)' <<< "$states"
}

# Stops the cluster and checks that each daemon it started is gone; keeps the
# folder (its logs) when the test failed.
finish() {
  local status=$? entry
  trap - EXIT INT TERM
  "$src/tools/cluster/local_slurm.sh" stop "$cluster" || status=1
  for entry in "${pids[@]}"; do
    if running "${entry%%:*}" "${entry#*:}"; then echo "slurm_test: FAIL: $entry still running" >&2; status=1; fi
  done
  if [ $status -eq 0 ]; then
    rm -rf "$tmp"
  else
    for f in "$cluster"/slurmctld.log "$cluster"/slurmd.log "$tmp"/jobs/*.log; do
      [ -f "$f" ] && { echo "--- $f (end)"; tail -n 15 "$f"; }
    done
    echo "slurm_test: logs kept in $tmp" >&2
  fi
  exit $status
}
trap finish EXIT
trap 'exit 1' INT TERM

# Waits until a command succeeds; fails naming $1 past the deadline.
wait_until() {
  local what=$1; shift
  until "$@"; do
    [ $SECONDS -lt $deadline ] || fail "timed out waiting for $what"
    sleep 0.1
  done
}

job_state() { scontrol show job "$1" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
job_field() { scontrol show job "$1" | tr ' ' '\n' | sed -n "s/^$2=//p"; }
is_done() { case $(job_state "$1") in COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) return 0 ;; esac; return 1; }
all_exist() { local f; for f in "$@"; do [ -f "$f" ] || return 1; done; }
left_running() { case $(job_state "$1") in RUNNING | COMPLETING) return 1 ;; esac; return 0; }

start=$SECONDS
"$src/tools/cluster/local_slurm.sh" start "$cluster"
for d in munged slurmctld slurmd; do pids+=("$d:$(cat "$cluster/$d.pid")"); done
say "cluster up (daemons ${pids[*]}) in $((SECONDS - start)) s"

# The reference: the same manifest, unsharded, outside Slurm.
"$clshade" batch "$manifest" -o "$tmp/ref" --progress quiet

# Submitted from a folder of its own, where the jobs' logs go. One CPU a task:
# two of the three tasks run at once on a two-core machine.
out=$tmp/out
mkdir "$tmp/jobs"
cd "$tmp/jobs"
ids=$(CLSHADE=$clshade "$src/tools/cluster/slurm_submit.sh" --cpus-per-task=1 --mem=1G --time=5 3 "$manifest" "$out")
read -r array final <<< "$ids"
say "submitted array $array, final run $final"

# Task 0 renders indices 0, 3, 6 (small), then 9, 12, 15 (large, about a
# second each). Requeue it once the small ones are written.
small=("$out/grid/ks0.1_n3.png" "$out/grid/ks0.5_n3.png" "$out/orbit/frame_0.png")
large=("$out/sizes/9_3200.png" "$out/sizes/12_3200.png" "$out/sizes/15_3200.png")
wait_until "task 0's first outputs" all_exist "${small[@]}"
scontrol requeue "${array}_0"
wait_until "task 0 to stop after the requeue" left_running "${array}_0"
before=()
for f in "${large[@]}"; do [ -f "$f" ] && before+=("$(basename "$f")"); done
say "task 0 requeued after its 3 small renders and ${#before[@]} of its 3 large ones"
[ ${#before[@]} -lt 3 ] || fail "task 0 finished before the requeue took effect: nothing was interrupted"
[ ! -e "$out/batch_summary.shard-0-of-3.json" ] || fail "task 0 wrote its summary before it was requeued"

wait_until "the final run (job $final)" is_done "$final"
for job in "${array}_0" "${array}_1" "${array}_2" "$final"; do
  [ "$(job_state "$job")" = COMPLETED ] || fail "job $job ended $(job_state "$job") (exit $(job_field "$job" ExitCode))"
done
[ "$(job_field "${array}_0" Restarts)" = 1 ] || fail "task 0 restarted $(job_field "${array}_0" Restarts) times, not once"
[ "$(job_field "${array}_1" Restarts)" = 0 ] || fail "task 1 restarted"
say "all 4 jobs COMPLETED, task 0 after 1 restart, $((SECONDS - start)) s"

# The requeued attempt: the small renders and those of `before` skipped, the rest rendered.
shard0=$out/batch_summary.shard-0-of-3.json
for k in 0 1 2; do [ -f "$out/batch_summary.shard-$k-of-3.json" ] || fail "task $k wrote no summary"; done
[ "$(jq -c .shard "$shard0")" = '{"index":0,"count":3,"from":"--shard"}' ] || fail "$shard0: shard $(jq -c .shard "$shard0")"
expected=$(for f in "${small[@]}" "${large[@]}"; do
  name=$(basename "$f")
  status=rendered
  case " ${before[*]} " in *" $name "*) status=skipped ;; esac
  case $f in */grid/* | */orbit/*) status=skipped ;; esac
  echo "${f#"$out"/} $status"
done | sort)
actual=$(jq -r '.renders[] | "\(.output) \(.status)"' "$shard0" | sed "s|^$out/||" | sort)
[ "$actual" = "$expected" ] || fail "task 0's second attempt: expected
$expected
got
$actual"
[ "$(grep -c 'here of 16 in the manifest' "clshade-batch-${array}_0.log")" = 2 ] ||
  fail "clshade-batch-${array}_0.log does not hold both attempts of task 0"

# Shards leave the sheets; the final run renders nothing and writes both.
for k in 1 2; do
  s=$out/batch_summary.shard-$k-of-3.json
  [ "$(jq -c '.counts | [.shard, .rendered, .skipped, .failed]' "$s")" = '[5,5,0,0]' ] || fail "$s: counts $(jq -c .counts "$s")"
done
for k in 0 1 2; do
  s=$out/batch_summary.shard-$k-of-3.json
  [ "$(jq -r '[.contact_sheets[].status] | join(" ")' "$s")" = "left_to_an_unsharded_run left_to_an_unsharded_run" ] ||
    fail "$s: sheets $(jq -c '[.contact_sheets[].status]' "$s")"
done
summary=$out/batch_summary.json
[ "$(jq -c '[.shard.count, .counts.rendered, .counts.skipped, .counts.failed, .ok]' "$summary")" = '[1,0,16,0,true]' ] ||
  fail "$summary: $(jq -c '[.shard, .counts, .ok]' "$summary")"
[ "$(jq -r '[.contact_sheets[].status] | join(" ")' "$summary")" = "written written" ] ||
  fail "$summary: sheets $(jq -c '[.contact_sheets[].status]' "$summary")"
[ "$(cd "$out" && ls batch_summary*.json | tr '\n' ' ')" = \
  "batch_summary.json batch_summary.shard-0-of-3.json batch_summary.shard-1-of-3.json batch_summary.shard-2-of-3.json " ] ||
  fail "summaries: $(cd "$out" && ls batch_summary*.json)"
ls "clshade-batch-final-$final.log" > /dev/null

# Byte for byte against the unsharded run: the same files (but the shards'
# summaries), the same bytes, no temporary left.
images() { (cd "$1" && find . -type f ! -name 'batch_summary*.json' | sort); }
[ "$(images "$out")" = "$(images "$tmp/ref")" ] || fail "files differ from the unsharded run's:
$(diff <(images "$tmp/ref") <(images "$out"))"
[ "$(images "$out" | wc -l)" = 18 ] || fail "expected 16 renders and 2 sheets, found $(images "$out" | wc -l) files"
while read -r f; do
  cmp "$tmp/ref/$f" "$out/$f" || fail "$f differs from the unsharded run's"
done < <(images "$out")
say "18 files (16 renders, 2 contact sheets) identical to the unsharded run, $((SECONDS - start)) s"

# One task resubmitted alone, as slurm_array.sh says, renders its own shard
# (here: skips its 5 complete renders), not the whole manifest.
rm "$out/batch_summary.shard-1-of-3.json"
again=$(CLSHADE_SHARD_COUNT=3 sbatch --parsable --cpus-per-task=1 --mem=1G --array=1 \
  "$src/tools/cluster/slurm_array.sh" "$manifest" "$out" "$clshade")
wait_until "the resubmitted task (job $again)" is_done "${again}_1"
[ "$(job_state "${again}_1")" = COMPLETED ] || fail "resubmitted task 1 ended $(job_state "${again}_1")"
s=$out/batch_summary.shard-1-of-3.json
[ -f "$s" ] || fail "resubmitted task 1 wrote no $s (its log: $(tail -n 1 "clshade-batch-${again}_1.log"))"
[ "$(jq -c '.counts | [.shard, .rendered, .skipped]' "$s")" = '[5,0,5]' ] ||
  fail "resubmitted task 1: $s: $(jq -c .counts "$s")"
say "task 1 resubmitted alone skipped its 5 renders; total $((SECONDS - start)) s"
