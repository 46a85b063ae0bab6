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

LOG_TAG=slurm-localhost
# shellcheck source=scripts/slurm_common.sh
. "$ROOT/scripts/slurm_common.sh"
need() { command -v "$1" >/dev/null || { log "$1 not found: install slurm-wlm munge (scripts/toolchain.sh)"; exit 1; }; }

node_idle() { sinfo -h -N -o "%T" 2>/dev/null | grep -Eq "^(idle|mixed|allocated)"; }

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
$(conf_common)
SlurmctldPort=${STIRTANK_SLURMCTLD_PORT:-6817}
SlurmdPort=${STIRTANK_SLURMD_PORT:-6818}
SlurmdSpoolDir=$DIR/spool
SlurmdPidFile=$DIR/slurmd.pid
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
