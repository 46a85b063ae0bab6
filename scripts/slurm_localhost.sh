#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the sweep tests (root, no systemd).
#   scripts/slurm_localhost.sh start   # idempotent: munged, slurmctld, slurmd; waits for the node
#   scripts/slurm_localhost.sh stop    # stops the daemons this script started
#   scripts/slurm_localhost.sh env     # prints: export SLURM_CONF=...
# Everything (config, munge key and socket, state, logs) lives in $STIRTANK_SLURM_DIR
# (default build/slurm); clients find it through SLURM_CONF. No accounting database:
# jobs are followed with squeue. Needs Debian's slurm-wlm and munge (scripts/toolchain.sh).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DIR="${STIRTANK_SLURM_DIR:-$ROOT/build/slurm}"
CONF="$DIR/slurm.conf"
MUNGE="$DIR/munge"
export SLURM_CONF="$CONF"

log() { printf '[slurm-localhost] %s\n' "$*" >&2; }
need() { command -v "$1" >/dev/null || { log "$1 not found: install slurm-wlm munge (scripts/toolchain.sh)"; exit 1; }; }

munge_up() { [ -S "$MUNGE/munge.socket" ] && munge -S "$MUNGE/munge.socket" -n 2>/dev/null | unmunge -S "$MUNGE/munge.socket" >/dev/null 2>&1; }
ctld_up() { [ -f "$CONF" ] && scontrol ping 2>/dev/null | grep -q "is UP"; }
node_idle() { sinfo -h -N -o "%T" 2>/dev/null | grep -Eq "^(idle|mixed|allocated)"; }

start_munge() {
  if munge_up; then return; fi
  mkdir -p "$MUNGE"
  chmod 0700 "$MUNGE"
  if [ ! -s "$MUNGE/munge.key" ]; then
    dd if=/dev/urandom of="$MUNGE/munge.key" bs=1024 count=1 status=none
    chmod 0400 "$MUNGE/munge.key"
  fi
  munged --force --socket="$MUNGE/munge.socket" --key-file="$MUNGE/munge.key" \
    --pid-file="$MUNGE/munged.pid" --seed-file="$MUNGE/munged.seed" \
    --log-file="$MUNGE/munged.log"
  for _ in $(seq 50); do munge_up && return; sleep 0.1; done
  log "munged did not come up; see $MUNGE/munged.log"; exit 1
}

write_conf() {
  local host cpus mem
  host="$(hostname -s)"
  cpus="$(slurmd -C | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' | head -1)"
  mem="$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -1)"
  mem=$(( mem * 9 / 10 ))
  mkdir -p "$DIR/state" "$DIR/spool"
  cat >"$CONF.tmp" <<EOF
# Written by scripts/slurm_localhost.sh: a one-node cluster for tests.
ClusterName=stirtank
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE/munge.socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MailProg=/bin/true
ReturnToService=2
KillWait=5
MinJobAge=600
SlurmctldPort=${STIRTANK_SLURMCTLD_PORT:-6817}
SlurmdPort=${STIRTANK_SLURMD_PORT:-6818}
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$CONF.tmp" "$CONF"
}

start() {
  need munged; need slurmctld; need slurmd
  start_munge
  if ! ctld_up; then
    write_conf
    slurmctld -f "$CONF"
    for _ in $(seq 100); do ctld_up && break; sleep 0.1; done
    ctld_up || { log "slurmctld did not come up; see $DIR/slurmctld.log"; exit 1; }
  fi
  if ! { [ -f "$DIR/slurmd.pid" ] && kill -0 "$(cat "$DIR/slurmd.pid")" 2>/dev/null; }; then
    slurmd -f "$CONF"
  fi
  for _ in $(seq 150); do node_idle && break; sleep 0.2; done
  node_idle || { log "node not ready: $(sinfo -h -N -o '%T %E' 2>&1)"; exit 1; }
  log "up: $(sinfo -h -N -o '%N %c CPUs %T')"
  echo "export SLURM_CONF=$CONF"
}

stop_pid() {
  local file="$1"
  if [ -f "$file" ]; then
    local pid; pid="$(cat "$file")"
    if kill -0 "$pid" 2>/dev/null; then
      kill "$pid"
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    fi
    rm -f "$file"
  fi
}

stop() {
  stop_pid "$DIR/slurmd.pid"
  stop_pid "$DIR/slurmctld.pid"
  stop_pid "$MUNGE/munged.pid"
  log "stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  env) echo "export SLURM_CONF=$CONF" ;;
  *) echo "usage: $0 start|stop|env" >&2; exit 2 ;;
esac
