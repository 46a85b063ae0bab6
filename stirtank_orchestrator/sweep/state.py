"""Where each member of a sweep stands: marker files, run.json and the batch queue.

Why markers plus run.json and no accounting database: a one-node Slurm (or a laptop)
has none. The marker (``state/<member>.json`` in the sweep folder) says what was last
asked (queued with a job id, running on a pid); run.json, written by ``stirtank run`` on
every exit, says what happened; ``squeue`` says whether a queued or running job is still
alive. A member whose job vanished without a complete run.json is failed (it can resume).
"""

from __future__ import annotations

import getpass
import json
import os
import shutil
import subprocess
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case.run_record import read_run
from stirtank_orchestrator.contracts import MARKERS_DIR, MEMBERS_DIR, SWEEP_FILE
from stirtank_orchestrator.exit_status import BadInput, RunFailed

MANIFEST = SWEEP_FILE  # the names of contracts.py under this module's older names
STATE_DIR = MARKERS_DIR
#: a forked member's stop-rule record (``sweep.stop_rule``)
STOP_FILE = "stop.json"
STATES = ("pending", "queued", "running", "complete", "interrupted", "failed")
#: states a re-run of ``stirtank sweep`` leaves alone
LIVE_OR_DONE = ("queued", "running", "complete")
_SLURM_STATE = {"PENDING": "queued", "CONFIGURING": "queued", "REQUEUED": "queued",
                "RUNNING": "running", "COMPLETING": "running", "SUSPENDED": "running"}


@dataclass(frozen=True)
class MemberStatus:
    """One row of ``stirtank status``."""

    name: str
    state: str
    simulated_time: float | None
    end_time: float | None
    wall_time_s: float | None
    job_id: str | None
    error: str | None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def member_dir(sweep: Path, name: str) -> Path:
    return sweep / MEMBERS_DIR / name


def marker_path(sweep: Path, name: str) -> Path:
    return sweep / STATE_DIR / f"{name}.json"


def read_marker(sweep: Path, name: str) -> dict[str, Any]:
    try:
        return json.loads(marker_path(sweep, name).read_text())
    except (OSError, ValueError):
        return {}


def write_marker(sweep: Path, name: str, state: str, **fields: Any) -> None:
    """Replace the marker atomically (a reader never sees half a file)."""
    if state not in STATES:
        raise ValueError(f"marker state {state!r} not one of {STATES}")
    path = marker_path(sweep, name)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = {"state": state, "job_id": None, "error": None, **fields,
            "updated": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(data, indent=2))
    tmp.replace(path)


def read_manifest(sweep: Path) -> dict[str, Any]:
    path = sweep / MANIFEST
    if not path.is_file():
        raise FileNotFoundError(f"{sweep}: no {MANIFEST}; hint: create the sweep with "
                                "`stirtank sweep FILE --out DIR`")
    return json.loads(path.read_text())


def slurm_queue(job_ids: set[str]) -> dict[str, str] | None:
    """Array element id ('123_4') -> our state, from squeue; None when squeue is absent.

    The user's whole queue, not ``-j`` with our ids: squeue exits 1 on ids it no longer
    knows, and that must not read as the controller being out of reach. A squeue that
    fails is RunFailed: with the queue unknown, a live job would read as ended, and a
    re-run sweep would launch a second job into the same member."""
    exe = shutil.which("squeue")
    if exe is None:
        return None
    arrays = {j.split("_")[0] for j in job_ids}
    if not arrays:
        return {}
    proc = subprocess.run([exe, "-h", "-r", "-o", "%i %T", "-u", getpass.getuser()],
                          capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        said = (proc.stderr.strip().splitlines() or ["no message"])[-1]
        raise RunFailed(f"squeue failed (exit {proc.returncode}: {said}); without the queue "
                        "a queued or running member cannot be told from an ended one; "
                        "hint: set SLURM_CONF to the cluster's slurm.conf, or check that "
                        "slurmctld is up")
    out = {}
    for line in proc.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0].split("_")[0] in arrays:
            out[parts[0]] = _SLURM_STATE.get(parts[1], "failed")
    return out


def _pid_alive(pid: object) -> bool:
    if not isinstance(pid, int):
        return False
    try:
        os.kill(pid, 0)
    except (ProcessLookupError, PermissionError):
        return False
    return True


def _last_time(case: Path) -> float | None:
    """The latest simulated time of a running member (last row of its coupling log)."""
    log = case / "postProcessing" / "coupling.dat"
    try:
        with log.open("rb") as fh:
            fh.seek(max(0, log.stat().st_size - 4096))
            lines = fh.read().decode(errors="replace").splitlines()
    except OSError:
        return None
    for line in reversed(lines):
        try:
            return float(line.split()[0])
        except (ValueError, IndexError):
            continue
    return None


def _num(value: object) -> float | None:
    return float(value) if isinstance(value, (int, float)) else None


def _stop_done(case: Path) -> bool:
    """A forked member is done when its stop rule says so (stop.json), not when a
    stretch's run is complete."""
    try:
        return bool(json.loads((case / STOP_FILE).read_text()).get("done"))
    except (OSError, ValueError):
        return False


def _finished(case: Path, run: dict[str, Any], state: str, error: object, forked: bool
              ) -> tuple[str, object] | None:
    """(state, error) of a member whose run.json says complete; None otherwise. A forked
    member is complete only when its stop rule says so."""
    if run.get("status") != "complete":
        return None
    if not forked or _stop_done(case):
        return "complete", None
    if state in ("queued", "running"):  # a stretch is going on: the queue says
        return None
    if state == "failed":  # the stop rule failed: the marker says why
        return state, error
    return "interrupted", error or "the stop rule has not judged the last stretch; re-run " \
        "the sweep"


def _live(marker: dict[str, Any], run: dict[str, Any], state: str, error: object,
          queue: dict[str, str] | None) -> tuple[str, object]:
    """A queued or running marker against the queue (Slurm) or the worker's pid (local)."""
    if marker.get("backend") == "slurm" and queue is not None:
        alive = queue.get(str(marker.get("job_id")))
        if alive is not None:
            return alive, error
        return ("interrupted" if run.get("status") == "interrupted" else "failed",
                run.get("error") or "the job ended without a complete run (cancelled, killed "
                "or out of time); re-run the sweep to resume it")
    if marker.get("backend") == "local" and not _pid_alive(marker.get("pid")):
        return "failed", run.get("error") or "the worker process is gone"
    return state, error


def member_status(sweep: Path, name: str, queue: dict[str, str] | None,
                  forked: bool = False) -> MemberStatus:
    """State of one member, reconciling its marker, its run.json and the queue."""
    case = member_dir(sweep, name)
    marker = read_marker(sweep, name)
    state, error = str(marker.get("state", "pending")), marker.get("error")
    try:
        run = read_run(case)
    except BadInput as err:  # a damaged record: the member is named failed, with why
        run, state, error = {}, "failed", str(err)
    finished = _finished(case, run, state, error, forked)
    if finished is not None:
        state, error = finished
    elif state in ("queued", "running"):
        state, error = _live(marker, run, state, error, queue)
    elif state == "complete":  # marker says so, run.json does not: do not trust it
        state, error = "failed", "run.json is not complete"
    sim, wall = _num(run.get("simulated_time")), _num(run.get("wall_time_s"))
    if state == "running":
        sim = _last_time(case) or sim
        if isinstance(marker.get("started"), (int, float)):
            wall = time.time() - float(marker["started"])
    job = marker.get("job_id")
    return MemberStatus(name, state, sim, _num(run.get("end_time")), wall,
                        str(job) if job else None, str(error) if error else None)


def to_launch(rows: list[MemberStatus]) -> list[str]:
    """Members a (re-)run of the sweep starts: missing, pending, failed or interrupted."""
    return [r.name for r in rows if r.state not in LIVE_OR_DONE]


def sweep_status(sweep: Path) -> list[MemberStatus]:
    manifest = read_manifest(sweep)
    names = [m["name"] for m in manifest["members"]]
    markers = [read_marker(sweep, n) for n in names]
    # only a queued or running marker asks the queue (the others say what happened)
    jobs = {str(m.get("job_id")) for m in markers
            if m.get("backend") == "slurm" and m.get("state") in ("queued", "running")}
    queue = slurm_queue(jobs - {"None"}) if jobs - {"None"} else {}
    forked = {m["name"] for m in manifest["members"] if m.get("start") == "fork"}
    return [member_status(sweep, n, queue, n in forked) for n in names]
