#!/usr/bin/env bash
# A one-host Slurm cluster on this machine, for trying and testing the sharded experiments
# (`vdock experiment ... --shards N --slurm --submit`, docs/scale.md): munged, slurmctld and
# slurmd of Debian's munge and slurm-wlm (scripts/setup.sh installs them), with their own
# key, configuration, state and logs in one folder, started as daemons and stopped by the
# pids they wrote. Run as root. Nothing outside the folder is changed.
#
# Usage: scripts/slurm-local.sh start|stop|status
#   VDOCK_SLURM_DIR  the folder (default /tmp/vdock-slurm); `start` writes DIR/env, to be
#                    sourced for the clients: export SLURM_CONF=DIR/slurm.conf
#   VDOCK_SLURM_PORT the controller's port (default 6817; slurmd uses it + 1)
# `start` returns once the node is idle (at most 60 s, else it stops what it started and
# fails); `stop` ends the three daemons (TERM, then KILL after 10 s).
set -euo pipefail

dir=${VDOCK_SLURM_DIR:-/tmp/vdock-slurm}
port=${VDOCK_SLURM_PORT:-6817}
conf=$dir/slurm.conf
export SLURM_CONF=$conf

die() {
  echo "slurm-local: $*" >&2
  exit 1
}

stop_pidfile() {  # name pidfile
  local pidfile=$2 pid
  [[ -f $pidfile ]] || return 0
  pid=$(cat "$pidfile" 2>/dev/null || true)
  if [[ $pid =~ ^[0-9]+$ ]] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 100); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    if kill -0 "$pid" 2>/dev/null; then
      kill -KILL "$pid" 2>/dev/null || true
      echo "slurm-local: $1 (pid $pid) killed after 10 s" >&2
    fi
  fi
  rm -f "$pidfile"
}

stop() {
  stop_pidfile slurmd "$dir/slurmd.pid"
  stop_pidfile slurmctld "$dir/slurmctld.pid"
  stop_pidfile munged "$dir/munge/munged.pid"
  rm -rf "$dir/state" "$dir/spool"
}

start() {
  [[ $(id -u) -eq 0 ]] || die "run as root (the daemons run as root here)"
  for b in munged mungekey slurmctld slurmd sbatch sinfo; do
    command -v "$b" >/dev/null || die "$b not found: run scripts/setup.sh (packages slurm-wlm munge)"
  done
  stop  # anything left from an earlier start of this folder
  mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/munge"
  chmod 0700 "$dir/munge"
  [[ -f $dir/munge/munge.key ]] || mungekey --create --keyfile="$dir/munge/munge.key"
  chmod 0600 "$dir/munge/munge.key"
  munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed"

  local host cpus mem_mb
  host=$(hostname -s)
  cpus=$(nproc)
  mem_mb=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
  cat >"$conf" <<EOF
# Written by scripts/slurm-local.sh: one host, controller and node, for tests.
ClusterName=vdocklocal
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  echo "export SLURM_CONF=$conf" >"$dir/env"
  slurmctld -c -f "$conf"
  slurmd -f "$conf"
  local state=""
  for _ in $(seq 600); do
    state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
    [[ $state == idle ]] && break
    sleep 0.1
  done
  if [[ $state != idle ]]; then
    echo "slurm-local: the node did not become idle in 60 s (state '$state'); logs in $dir/log" >&2
    tail -5 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
    stop
    exit 1
  fi
  echo "slurm-local: $host idle ($cpus CPUs); for the clients: source $dir/env"
}

status() {
  for f in "$dir/munge/munged.pid" "$dir/slurmctld.pid" "$dir/slurmd.pid"; do
    if [[ -f $f ]] && kill -0 "$(cat "$f")" 2>/dev/null; then
      echo "$(basename "$f" .pid) running (pid $(cat "$f"))"
    else
      echo "$(basename "$f" .pid) not running"
    fi
  done
  [[ -f $conf ]] && sinfo 2>/dev/null || true
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) die "usage: scripts/slurm-local.sh start|stop|status" ;;
esac
