#!/usr/bin/env bash
# A two-node Slurm cluster on this machine, for the multi-node sweep test (root, Linux).
#   scripts/slurm_twonodes.sh start   # bridge + two network namespaces, munged, slurmctld,
#                                     # one slurmd per namespace; waits for both nodes
#   scripts/slurm_twonodes.sh stop    # stops the daemons and removes the namespaces
#   scripts/slurm_twonodes.sh env     # prints the exports a client (and mpirun) needs
# Each node is a network namespace (stn1, stn2: 10.77.0.11/.12 on bridge stbr0, the
# controller on 10.77.0.1) with a hostname of its own (a UTS namespace), so Slurm and
# Open MPI see two hosts that reach each other only over TCP. The file system is shared,
# as a cluster's is. Config, munge, state and logs live in $STIRTANK_SLURM2_DIR (default
# build/slurm2); ports differ from scripts/slurm_localhost.sh's, so both can run.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DIR="${STIRTANK_SLURM2_DIR:-$ROOT/build/slurm2}"
CONF="$DIR/slurm.conf"
MUNGE="$DIR/munge"
NET=10.77.0
BRIDGE=stbr0
NODES=(stn1 stn2)
export SLURM_CONF="$CONF"

LOG_TAG=slurm-twonodes
# shellcheck source=scripts/slurm_common.sh
. "$ROOT/scripts/slurm_common.sh"
nodes_idle() { [ "$(sinfo -h -N -o '%T' 2>/dev/null | grep -Ec '^(idle|mixed|allocated)')" = 2 ]; }

network() {
  ip link show "$BRIDGE" >/dev/null 2>&1 || {
    ip link add "$BRIDGE" type bridge
    ip addr add "$NET.1/24" dev "$BRIDGE"
    ip link set "$BRIDGE" up
  }
  local i=0
  for n in "${NODES[@]}"; do
    i=$((i + 1))
    ip netns list | grep -qw "$n" && continue
    ip netns add "$n"
    ip link add "v$n" type veth peer name eth0 netns "$n"
    ip link set "v$n" master "$BRIDGE" up
    ip netns exec "$n" ip addr add "$NET.1$i/24" dev eth0
    ip netns exec "$n" ip link set eth0 up
    ip netns exec "$n" ip link set lo up
    ip netns exec "$n" ip route add default via "$NET.1"
  done
}

write_conf() {
  local host mem
  host="$(hostname -s)"
  mem="$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -1)"
  mem=$(( mem / 4 ))
  mkdir -p "$DIR/state" "$DIR/spool"
  cat >"$CONF.tmp" <<EOF
# Written by scripts/slurm_twonodes.sh: two nodes in network namespaces, for tests.
ClusterName=stirtank2
SlurmctldHost=$host($NET.1)
$(conf_common)
SlurmdTimeout=10
SlurmctldPort=${STIRTANK_SLURM2_CTLD_PORT:-6827}
SlurmdPort=${STIRTANK_SLURM2_SLURMD_PORT:-6828}
SlurmdSpoolDir=$DIR/spool/%n
SlurmdPidFile=$DIR/slurmd.%n.pid
SlurmdLogFile=$DIR/slurmd.%n.log
NodeName=stn1 NodeAddr=$NET.11 CPUs=1 RealMemory=$mem State=UNKNOWN
NodeName=stn2 NodeAddr=$NET.12 CPUs=1 RealMemory=$mem State=UNKNOWN
PartitionName=two Nodes=stn1,stn2 Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$CONF.tmp" "$CONF"
}

start_slurmd() {
  local n="$1"
  if [ -f "$DIR/slurmd.$n.pid" ] && kill -0 "$(cat "$DIR/slurmd.$n.pid")" 2>/dev/null; then
    return
  fi
  mkdir -p "$DIR/spool/$n"
  # its own hostname: Open MPI tells hosts apart by name
  # nsenter, not ip netns exec: that remounts /sys, and slurmd needs its cgroup mount
  nsenter --net="/run/netns/$n" unshare --uts sh -c "hostname $n && exec slurmd -f '$CONF' -N $n"
}

start() {
  network
  start_munge
  if ! ctld_up; then
    write_conf
    slurmctld -f "$CONF"
    for _ in $(seq 100); do ctld_up && break; sleep 0.1; done
    ctld_up || { log "slurmctld did not come up; see $DIR/slurmctld.log"; exit 1; }
  fi
  for n in "${NODES[@]}"; do start_slurmd "$n"; done
  for _ in $(seq 150); do nodes_idle && break; sleep 0.2; done
  nodes_idle || { log "nodes not ready: $(sinfo -h -N -o '%N %T %E' 2>&1)"; exit 1; }
  log "up: $(sinfo -h -N -o '%N %T' | tr '\n' ' ')"
  env_lines
}

env_lines() {
  echo "export SLURM_CONF=$CONF"
  # Open MPI over TCP on the nodes' network only (no shared memory between hosts); a
  # waiting rank yields its core (both nodes share this machine's cores)
  echo "export OMPI_MCA_btl=self,tcp OMPI_MCA_btl_tcp_if_include=$NET.0/24" \
       "OMPI_MCA_oob_tcp_if_include=$NET.0/24 OMPI_MCA_mpi_yield_when_idle=1"
}

stop() {
  for n in "${NODES[@]}"; do stop_pid "$DIR/slurmd.$n.pid"; done
  stop_pid "$DIR/slurmctld.pid"
  stop_pid "$MUNGE/munged.pid"
  for n in "${NODES[@]}"; do ip netns del "$n" 2>/dev/null || true; done
  ip link del "$BRIDGE" 2>/dev/null || true
  log "stopped"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  env) env_lines ;;
  *) echo "usage: $0 start|stop|env" >&2; exit 2 ;;
esac
