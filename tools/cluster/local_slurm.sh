#!/usr/bin/env bash
# A single-node Slurm cluster in one folder, to try the cluster path
# (slurm_submit.sh, slurm_array.sh) on one machine (docs/cluster.md):
# munged, slurmctld and slurmd, this host as controller and only node, every
# pid, log, socket, spool and state file under DIR, nothing under /etc or
# /run. Needs root (slurmd starts each job as its user) and Debian's packages
# slurmctld slurmd slurm-client munge (tools/cluster/install_slurm.sh).
#
#   tools/cluster/local_slurm.sh start DIR   # then: export SLURM_CONF=DIR/slurm.conf
#   tools/cluster/local_slurm.sh stop DIR    # cancels its jobs, stops the three daemons
#
# munged wants every folder above its socket reachable by all (mode o+x).
# Two clusters can run side by side (each picks free ports); `stop` ends only
# the daemons its own `start` recorded in DIR/*.pid.
set -euo pipefail
usage() { echo "usage: local_slurm.sh start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
mkdir -p "$2"
dir=$(cd "$2" && pwd)
conf=$dir/slurm.conf
export SLURM_CONF=$conf

log() { echo "local_slurm: $*" >&2; }

# A port nothing listens on (a connection to it is refused).
free_port() {
  local p
  for _ in $(seq 50); do
    p=$((20000 + RANDOM % 30000))
    (exec 3<> "/dev/tcp/127.0.0.1/$p") 2> /dev/null || { echo "$p"; return; }
  done
  log "no free port found"; return 1
}

# Starts a daemon in the foreground of a background job, its output in its
# log, and records its PID (not a pid file the daemon writes: the PID we can
# stop even when the daemon never got that far).
launch() {
  local name=$1; shift
  setsid "$@" < /dev/null >> "$dir/$name.out" 2>&1 &
  echo $! > "$dir/$name.pid"
  # Until the background shell has become the daemon (exec), its name is not.
  for _ in $(seq 50); do
    [ "$(cat "/proc/$!/comm" 2> /dev/null)" = "$name" ] && return
    kill -0 $! 2> /dev/null || return 0
    sleep 0.1
  done
}

# Whether the daemon recorded in DIR/NAME.pid still runs: that PID, still
# that program (a PID freed by a daemon that died may have been reused), with
# a thread that is not a zombie (the main thread may end before the others;
# a process that no init reaps has stopped too).
alive() {
  local pid t
  [ -s "$dir/$1.pid" ] || return 1
  pid=$(cat "$dir/$1.pid")
  [ "$(cat "/proc/$pid/comm" 2> /dev/null)" = "$1" ] || return 1
  for t in /proc/"$pid"/task/*/stat; do
    [ "$(sed 's/.*) \(.\).*/\1/' "$t" 2> /dev/null)" = Z ] || return 0
  done
  return 1
}

# Waits up to $2 seconds for a command to succeed while daemon $1 runs.
wait_for() {
  local daemon=$1 seconds=$2; shift 2
  local end=$((SECONDS + seconds))
  until "$@" > /dev/null 2>&1; do
    [ $SECONDS -lt $end ] || return 1
    [ "$daemon" = - ] || alive "$daemon" || return 1
    sleep 0.2
  done
}

# A start that fails stops what it started.
failed() { log "$1"; stop; exit 1; }

# SIGTERM to each named daemon at once, SIGKILL to any still there 10 s later;
# status=1 if one survives.
stop_daemons() {
  local name pid entry pids=()
  for name in "$@"; do
    if alive "$name"; then
      pid=$(cat "$dir/$name.pid")
      kill -TERM "$pid" 2> /dev/null || true
      pids+=("$name:$pid")
    fi
  done
  for entry in "${pids[@]}"; do
    name=${entry%%:*} pid=${entry#*:}
    for _ in $(seq 100); do alive "$name" || break; sleep 0.1; done
    if alive "$name"; then
      log "$name ($pid) still running 10 s after SIGTERM: SIGKILL"
      kill -KILL "$pid" 2> /dev/null || true
      sleep 1
      alive "$name" && { log "$name ($pid) survived SIGKILL"; status=1; }
    fi
  done
  for name in "$@"; do alive "$name" || rm -f "$dir/$name.pid"; done
}

start() {
  for tool in munged slurmctld slurmd sbatch; do
    command -v "$tool" > /dev/null || { log "$tool not found (tools/cluster/install_slurm.sh installs it)"; exit 3; }
  done
  [ "$(id -u)" -eq 0 ] || { log "needs root: slurmd starts each job as its user"; exit 3; }
  if alive munged || alive slurmctld || alive slurmd; then log "$dir already has a running cluster"; exit 2; fi
  # munged checks that no one else can write to its folders or read its key,
  # and that everyone can reach its socket.
  mkdir -p "$dir/munge" "$dir/ctld" "$dir/spool"
  chmod 755 "$dir" "$dir/munge"
  rm -f "$dir/munge/munge.key"
  mungekey --create --keyfile="$dir/munge/munge.key"
  chmod 400 "$dir/munge/munge.key"

  local host node ctld_port slurmd_port
  host=$(hostname -s)
  # The node as slurmd sees it (CPUs, sockets, cores, threads, memory), so
  # that slurmd registers it without draining it for a mismatch.
  node=$(slurmd -C | sed -n 1p)
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
  cat > "$conf" << EOF
# Written by tools/cluster/local_slurm.sh: one node, this host, as root.
ClusterName=clshade-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it starts again
# (default 120 s).
AuthInfo=socket=$dir/munge/munge.socket,cred_expire=10
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/ctld/slurmctld.pid
SlurmdPidFile=$dir/spool/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups (none may be delegated here): processes tracked by parent PID.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
# Schedule within a second of a job's end or begin time (defaults: 60 s, 30 s).
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1,bf_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=300
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

  launch munged munged --foreground --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"
  wait_for munged 10 munge --socket="$dir/munge/munge.socket" --string=ping ||
    failed "munged did not start: $(tail -n 5 "$dir/munged.out" 2>&1)"
  launch slurmctld slurmctld -D -i -f "$conf"
  wait_for slurmctld 20 scontrol ping ||
    failed "slurmctld did not answer: $(tail -n 5 "$dir/slurmctld.out" "$dir/slurmctld.log" 2>&1)"
  launch slurmd slurmd -D -f "$conf"
  # The node is up once it has registered and is idle.
  wait_for slurmd 30 bash -c "sinfo --noheader --nodes='$host' --format=%t | grep -qx idle" ||
    failed "node $host not idle: $(sinfo --noheader --nodes="$host" --format='%t %E' 2>&1; tail -n 5 "$dir/slurmd.out" "$dir/slurmd.log" 2>&1)"
  log "cluster up in $dir (node $host, ports $ctld_port/$slurmd_port); export SLURM_CONF=$conf"
}

no_job_running() { [ -z "$(squeue --noheader --states=RUNNING,COMPLETING,SUSPENDED --format=%i)" ]; }

stop() {
  status=0
  # Jobs first: their slurmstepd outlives slurmd.
  if alive slurmctld; then
    scancel --full --quiet --user="$(id -un)" 2> /dev/null || true
    wait_for - 30 no_job_running ||
      log "jobs still running 30 s after scancel: $(squeue --noheader 2>&1)"
  fi
  # munged last: the other two authenticate their last messages through it.
  stop_daemons slurmd slurmctld
  stop_daemons munged
  return $status
}

case $cmd in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac
