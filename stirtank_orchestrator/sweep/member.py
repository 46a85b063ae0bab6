"""One member of a sweep, as a batch job or a local worker runs it.

``python -m stirtank_orchestrator.sweep.member SWEEP NAME --np N`` marks the member
running, runs ``stirtank run members/NAME --np N --resume`` (a first run starts from the
beginning, a later one continues from the last checkpoint, a complete one does nothing),
passes SIGUSR1/SIGTERM on to it, and marks the outcome from its run.json.

A member from rest takes the liquid flow of another member (or of the sweep's
``flow_from`` run) made for the same tank, speed, liquid and mesh (``sweep.spinup``). A
forked member copies the sweep's parent checkpoint (``sweep.fork``), then runs in
stretches and post-processes after each, until both half-widths meet the stop rule or the
cap is reached (``sweep.stop_rule``).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case.run_record import read_run
from stirtank_orchestrator.case_model import dumps, load
from stirtank_orchestrator.contracts import CASE_FILE, RUN_FILE
from stirtank_orchestrator.exit_status import BadInput, ExitStatus, StatusError, status_of
from stirtank_orchestrator.runner.local import DEFAULT_NP
from stirtank_orchestrator.runner.signals import forward_signals
from stirtank_orchestrator.sweep.safety import check_name, check_path
from stirtank_orchestrator.sweep.spinup import SpinupGroup, shares_flow
from stirtank_orchestrator.sweep.state import member_dir, read_manifest, read_marker, write_marker
from stirtank_orchestrator.sweep.stop_rule import judge, next_end_time

RUN_LOG = "log.stirtank-run"


def job_id() -> tuple[str, str]:
    """(backend, job id) of the process running this member."""
    array, task = os.environ.get("SLURM_ARRAY_JOB_ID"), os.environ.get("SLURM_ARRAY_TASK_ID")
    if array and task:
        return "slurm", f"{array}_{task}"
    if os.environ.get("SLURM_JOB_ID"):
        return "slurm", os.environ["SLURM_JOB_ID"]
    return "local", f"pid-{os.getpid()}"


def set_end_time(case: Path, end: float) -> None:
    """Move the member's end_time in its case file (a resume takes that change)."""
    spec = load(case / CASE_FILE)
    spec = spec.model_copy(update={"schedule": spec.schedule.model_copy(
        update={"end_time": round(end, 9)})})
    tmp = case / (CASE_FILE + ".tmp")
    tmp.write_text(dumps(spec))
    tmp.replace(case / CASE_FILE)


def _fork_if_new(case: Path, fork: dict[str, Any], n_procs: int, log: Any) -> float:
    """Fork the member from the sweep's parent unless that is done; the fork's time."""
    from stirtank_orchestrator.sweep.fork import fork_case, parent_checkpoint

    if (case / RUN_FILE).is_file():
        record = read_run(case).get("forked_from")
        if isinstance(record, dict) and isinstance(record.get("time"), (int, float)):
            return float(record["time"])
        raise BadInput(f"{case}: a forked member whose run.json records no fork; hint: "
                       "remove its folder but its case file to fork it again")
    parent = Path(fork["parent"])
    t_fork = float(parent_checkpoint(parent, fork.get("time"), n_procs))
    set_end_time(case, t_fork + float(fork["stop"]["min_time"]))
    record = fork_case(parent, case, load(case / CASE_FILE), n_procs, at=t_fork,
                       keep=(RUN_LOG,))
    log.write(f"# forked from {record['parent']} at t = {record['time']:g} s; changes "
              f"{record['changes']}\n")
    log.flush()
    return t_fork


def _launch(argv: list[str], log: Any, group: SpinupGroup | None, case: Path) -> int:
    """Run ``argv`` (a ``stirtank run``) with stop signals passed on; a spin-up lock held
    for the group is let go as soon as the run has its developed flow."""
    # forwarding is on before the child starts; a stop while it starts ends it (it has
    # not run anything to checkpoint, and its own handlers may not be set)
    with forward_signals() as signals:
        proc = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL)
        if signals.attach(proc):
            proc.kill()
            proc.wait()
            return int(ExitStatus.CHECKPOINTED)
        while True:
            try:
                return proc.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                if group is not None and group.held and group.developed(case):
                    group.release()


def _run_argv(case: Path, n_procs: int, donor: Path | None) -> list[str]:
    argv = [sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case),
            "--np", str(n_procs)]
    return argv + (["--flow-from", str(donor)] if donor is not None else ["--resume"])


def _mark_outcome(sweep: Path, name: str, case: Path, rc: int, job: str,
                  backend: str) -> None:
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


def _run_forked(case: Path, fork: dict[str, Any], n_procs: int, log: Any) -> int:
    """Fork (once), then stretches of run + post until the stop rule says enough."""
    t_fork = _fork_if_new(case, fork, n_procs, log)
    while True:
        rc = _launch(_run_argv(case, n_procs, None), log, None, case)
        if rc != 0 or read_run(case).get("status") != "complete":
            return rc
        verdict = judge(case, fork["stop"], t_fork, log)
        if verdict["done"]:
            return 0
        set_end_time(case, next_end_time(verdict["end_time"], fork["stop"], t_fork))


def _run_from_rest(sweep: Path, case: Path, manifest: dict[str, Any], n_procs: int,
                   log: Any) -> int:
    """A first run takes a donor's liquid flow, or develops the group's (lock held)."""
    spec = load(case / CASE_FILE)
    if (case / RUN_FILE).is_file() or not shares_flow(spec):  # its own run goes on
        return _launch(_run_argv(case, n_procs, None), log, None, case)
    group = SpinupGroup(sweep, manifest, spec)
    with group:
        donor = group.donor(case)
        if donor is not None:
            group.release()
            log.write(f"# liquid flow from {donor}\n")
            log.flush()
        return _launch(_run_argv(case, n_procs, donor), log, group, case)


def run_member(sweep: Path, name: str, n_procs: int) -> int:
    sweep = check_path(sweep, "sweep folder")
    check_name(name, "member name")
    case = member_dir(sweep, name)
    if not case.is_dir():
        raise BadInput(f"member {name}: no folder {case}")
    manifest = read_manifest(sweep)
    entry = next((m for m in manifest["members"] if m["name"] == name), {})
    backend, job = job_id()
    extra = {k: v for k, v in read_marker(sweep, name).items() if k == "submitted"}
    write_marker(sweep, name, "running", job_id=job, backend=backend, pid=os.getpid(),
                 host=os.uname().nodename, started=time.time(), **extra)
    with (case / RUN_LOG).open("a") as log:
        log.write(f"# {time.strftime('%Y-%m-%d %H:%M:%S')} {backend} job {job}\n")
        log.flush()
        try:
            if entry.get("start") == "fork" and manifest.get("fork"):
                rc = _run_forked(case, manifest["fork"], n_procs, log)
            else:
                rc = _run_from_rest(sweep, case, manifest, n_procs, log)
        except StatusError as exc:  # a refused fork: the member failed, with why
            write_marker(sweep, name, "failed", job_id=job, backend=backend, error=str(exc))
            raise
    _mark_outcome(sweep, name, case, rc, job, backend)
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
