#!/bin/bash
# stirtank-orchestrator: one element of a sweep's Slurm array (a fixed file; sbatch gets
# its options on the command line). Arguments: SWEEP_DIR LIST_FILE NP PYTHON.
# The member is line (SLURM_ARRAY_TASK_ID + 1) of LIST_FILE; names are checked again by
# the member runner. Slurm's warning signal (USR1, --signal=B:USR1@s) is passed on, so
# the solver writes a checkpoint and stops before the time limit.
set -u
sweep_dir="$1"
list_file="$2"
n_procs="$3"
python="$4"
name="$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$list_file")"
if [ -z "$name" ]; then
  echo "no member on line $((SLURM_ARRAY_TASK_ID + 1)) of $list_file" >&2
  exit 2
fi
"$python" -m stirtank_orchestrator.sweep.member "$sweep_dir" "$name" --np "$n_procs" &
child=$!
trap 'kill -USR1 "$child" 2>/dev/null' USR1
trap 'kill -TERM "$child" 2>/dev/null' TERM
status=0
while :; do
  wait "$child"
  status=$?
  # wait returns early (status > 128) when a trapped signal arrives: wait again
  kill -0 "$child" 2>/dev/null || break
done
exit "$status"
