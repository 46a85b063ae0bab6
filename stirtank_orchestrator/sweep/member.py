"""One member of a sweep, as a batch job or a local worker runs it.

``python -m stirtank_orchestrator.sweep.member SWEEP NAME --np N`` marks the member
running, runs ``stirtank run members/NAME --np N --resume`` (a first run starts from the
beginning, a later one continues from the last checkpoint, a complete one does nothing),
passes SIGUSR1/SIGTERM on to it, and marks the outcome from its run.json.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

from stirtank_orchestrator.case.launch import read_run
from stirtank_orchestrator.exit_status import BadInput, ExitStatus, StatusError, status_of
from stirtank_orchestrator.runner.local import DEFAULT_NP
from stirtank_orchestrator.runner.signals import forward_signals
from stirtank_orchestrator.sweep.safety import check_name, check_path
from stirtank_orchestrator.sweep.state import member_dir, read_marker, write_marker

RUN_LOG = "log.stirtank-run"


def job_id() -> tuple[str, str]:
    """(backend, job id) of the process running this member."""
    array, task = os.environ.get("SLURM_ARRAY_JOB_ID"), os.environ.get("SLURM_ARRAY_TASK_ID")
    if array and task:
        return "slurm", f"{array}_{task}"
    if os.environ.get("SLURM_JOB_ID"):
        return "slurm", os.environ["SLURM_JOB_ID"]
    return "local", f"pid-{os.getpid()}"


def run_member(sweep: Path, name: str, n_procs: int) -> int:
    sweep = check_path(sweep, "sweep folder")
    check_name(name, "member name")
    case = member_dir(sweep, name)
    if not case.is_dir():
        raise BadInput(f"member {name}: no folder {case}")
    backend, job = job_id()
    extra = {k: v for k, v in read_marker(sweep, name).items() if k == "submitted"}
    write_marker(sweep, name, "running", job_id=job, backend=backend, pid=os.getpid(),
                 host=os.uname().nodename, started=time.time(), **extra)
    argv = [sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case),
            "--np", str(n_procs), "--resume"]
    with (case / RUN_LOG).open("a") as log:
        log.write(f"# {time.strftime('%Y-%m-%d %H:%M:%S')} {backend} job {job}\n")
        log.flush()
        # forwarding is on before the child starts; a stop while it starts ends it (it
        # has not run anything to checkpoint, and its own handlers may not be set)
        with forward_signals() as signals:
            proc = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL)
            if signals.attach(proc):
                proc.kill()
                proc.wait()
                rc = ExitStatus.CHECKPOINTED
            else:
                rc = proc.wait()
    try:
        run = read_run(case)
    except BadInput as err:  # the failure below names the damaged record
        run = {"status": "failed", "error": str(err)}
    if rc == 0 and run.get("status") == "complete":
        write_marker(sweep, name, "complete", job_id=job, backend=backend)
    elif rc == ExitStatus.CHECKPOINTED or run.get("status") == "interrupted":
        write_marker(sweep, name, "interrupted", job_id=job, backend=backend,
                     error=run.get("error") or "stopped on a signal")
    else:
        tail = (case / RUN_LOG).read_text(errors="replace").strip().splitlines()[-3:]
        error = run.get("error") if run.get("status") in ("failed", "diverged") else None
        write_marker(sweep, name, "failed", job_id=job, backend=backend,
                     error=error or f"stirtank run exited {rc}: " + " | ".join(tail))
    return rc


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="stirtank-sweep-member", description=__doc__)
    parser.add_argument("sweep", type=Path)
    parser.add_argument("name")
    parser.add_argument("--np", dest="n_procs", type=int, default=DEFAULT_NP)
    args = parser.parse_args(argv)
    try:
        return run_member(args.sweep, args.name, args.n_procs)
    except StatusError as exc:  # a refusal: the same status and line as stirtank's
        status, line = status_of(exc)
        print(line, file=sys.stderr)
        return int(status)


if __name__ == "__main__":
    sys.exit(main())
