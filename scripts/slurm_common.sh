# Shared by scripts/slurm_localhost.sh and scripts/slurm_twonodes.sh (sourced, not run):
# munged, the controller's checks, the slurm.conf lines both clusters have, stopping a
# daemon by its pid file. The caller sets DIR, CONF, MUNGE and LOG_TAG.

log() { printf '[%s] %s\n' "$LOG_TAG" "$*" >&2; }

munge_up() { [ -S "$MUNGE/munge.socket" ] && munge -S "$MUNGE/munge.socket" -n 2>/dev/null | unmunge -S "$MUNGE/munge.socket" >/dev/null 2>&1; }
ctld_up() { [ -f "$CONF" ] && scontrol ping 2>/dev/null | grep -q "is UP"; }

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

# The settings of a root-run test cluster without systemd or accounting
conf_common() {
  cat <<EOF2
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
StateSaveLocation=$DIR/state
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmctldLogFile=$DIR/slurmctld.log
EOF2
}

stop_pid() {
  local file="$1"
  [ -f "$file" ] || return 0
  local pid; pid="$(cat "$file")"
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  fi
  rm -f "$file"
}
