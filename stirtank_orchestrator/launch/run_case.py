"""Run a written case: develop the liquid flow, decompose, run the coupled solver with live
progress, keep every log, and write ``run.json`` saying what was done.

The liquid flow before the beads is ``flow.spinup``'s; a stop there or in the coupled
run is a checkpoint that ``resume`` goes on from, and run.json sums the segments' cost.
"""

from __future__ import annotations

import json
import shutil
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

from stirtank_orchestrator.case.openfoam_files import TORQUE_FUNCTION
from stirtank_orchestrator.case.resume import prepare_fresh, prepare_resume
from stirtank_orchestrator.case.run_record import number, read_run, run_complete
from stirtank_orchestrator.case.writer import restore_initial_fields
from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.contracts import RUN_FILE
from stirtank_orchestrator.flow.reuse import reuse_flow
from stirtank_orchestrator.flow.spinup import (
    FlowInterrupted,
    develop_flow,
    spinup_checkpoint,
)
from stirtank_orchestrator.runner.checkpoint import (
    clear_results,
    cut_logs_after,
    latest_checkpoint,
    prune_after,
)
from stirtank_orchestrator.runner.disk import (
    RESERVE_FILE,
    is_no_space,
    keep_reserve,
    release_reserve,
)
from stirtank_orchestrator.runner.local import DivergenceError, ToolError, solver_path
from stirtank_orchestrator.runner.lock import case_lock
from stirtank_orchestrator.runner.progress import Progress, read_coupling_log
from stirtank_orchestrator.runner.signals import (
    Interrupted,
    stop_signals_held,
    stop_signals_interrupt,
)
from stirtank_orchestrator.runner.solver_process import run_logged


def run_case(case: Path, spec: CaseSpec, n_procs: int,
             echo: Callable[[str], None] = print, resume: bool = False,
             lock_fd: int | None = None, flow_donor: Path | None = None) -> dict[str, object]:
    """Initial flow, then the coupled (or single-phase) run; returns and writes run.json.

    ``lock_fd``: the case's run lock when the caller holds it (else taken here).
    ``resume``: continue from the latest checkpoint (fluid time + LIGGGHTS restart of the
    same time) instead of starting again; without one the run starts from the beginning.
    run.json is written also when the run fails or is interrupted, so the time reached and
    the cost so far are never lost; wall and core seconds add up over resumed segments.
    ``flow_donor``: a fresh run takes that case's developed liquid flow
    (``flow.reuse``) instead of developing its own.
    """
    t0 = time.perf_counter()
    previous = read_run(case) if resume else {}
    end = spec.schedule.end_time
    if resume and run_complete(previous, spec):
        echo(f"already complete at t = {previous.get('simulated_time')}: nothing to resume")
        return previous
    start_name = latest_checkpoint(case, n_procs) if resume else None
    flow_from = spinup_checkpoint(case, spec, n_procs) if resume and not start_name else None
    if resume and start_name is None and flow_from is None:
        echo("no checkpoint yet: starting from the beginning")
    report: dict[str, object] = {
        "status": "failed", "n_procs": n_procs, "end_time": end, "simulated_time": 0.0,
        "resumed_from": float(start_name) if start_name else None, "error": None,
        "python": sys.version.split()[0],
    }
    if flow_from is not None:  # the spin-up stopped before the beads: it goes on
        report["initial_flow_resumed_from"] = float(flow_from)
    seg = Segment(report=report, previous=previous, t0=t0,
                  flow_donor=None if resume else flow_donor)
    if lock_fd is not None:  # the caller holds the case's lock
        seg.lock_fds = (lock_fd,)
        return _run_locked(case, spec, n_procs, echo, start_name, seg)
    with case_lock(case) as fd:
        seg.lock_fds = (fd,)
        return _run_locked(case, spec, n_procs, echo, start_name, seg)


def _run_locked(case: Path, spec: CaseSpec, n_procs: int, echo: Callable[[str], None],
                start_name: str | None, seg: Segment) -> dict[str, object]:
    report, previous, t0 = seg.report, seg.previous, seg.t0
    keep_reserve(case)
    try:
        with stop_signals_interrupt(seg.stage):
            _write_run(case, _heartbeat_report(seg, None))
            return _run_stages(case, spec, n_procs, echo, start_name, seg)
    except DivergenceError as err:
        report.update(status="diverged", error=str(err))
        raise
    except Interrupted as err:
        report.update(status="interrupted", error=str(err))
        raise
    except (ToolError, RuntimeError, OSError) as err:
        report.update(status="failed", error=str(err))
        raise
    finally:
        with stop_signals_held():  # run.json is rewritten whole
            _finish_report(case, report, previous, seg.progress, t0)
            release_reserve(case)


@dataclass
class Segment:
    """What one ``stirtank run`` has reached so far (for run.json at any stop)."""

    report: dict[str, object]
    previous: dict[str, object]
    t0: float
    stage: list[str] = field(default_factory=lambda: ["the initial flow"])
    progress: Progress | None = None
    lock_fds: tuple[int, ...] = ()
    flow_donor: Path | None = None  # the case whose developed liquid flow this one takes


def _run_stages(case: Path, spec: CaseSpec, n_procs: int, echo: Callable[[str], None],
                start_name: str | None, seg: Segment) -> dict[str, object]:
    """The initial flow (fresh) or the resume set-up, then the coupled run."""
    from stirtank_orchestrator.cost.estimate import estimate, meshed_cells

    end = spec.schedule.end_time
    report = seg.report
    # the whole run's price before it starts, to stand beside what it really cost
    cost = estimate(spec, n_procs, cells=meshed_cells(case))
    if seg.flow_donor is not None and start_name is None:  # no liquid flow to develop
        cost = replace(cost, initial_flow_s=0.0, core_hours=cost.coupled_s * n_procs / 3600)
    report["estimate"] = cost.to_dict()
    echo(cost.line())
    if start_name is None:
        clear_results(case)
        restore_initial_fields(case)
        prepare_fresh(case)
        go_on = report.get("initial_flow_resumed_from") is not None
        earlier = seg.previous.get("initial_flow") if go_on else None
        try:
            if seg.flow_donor is not None:
                report["initial_flow"] = reuse_flow(case, spec, seg.flow_donor)
                echo(f"initial flow: the developed flow of {seg.flow_donor} "
                     f"({report['initial_flow']['method']}, t = "
                     f"{report['initial_flow']['final_time']})")
            else:
                report["initial_flow"] = develop_flow(
                    case, spec, n_procs, echo, seg.lock_fds, resume=go_on,
                    earlier=earlier if isinstance(earlier, dict) else None)
        except FlowInterrupted as err:  # what it reached, for the next --resume
            report["initial_flow"] = err.record
            raise
        start = 0.0
    else:
        prune_after(case, start_name)
        cut_logs_after(case, start_name)  # the solver appends its rows to these
        prepare_resume(case, spec, start_name, seg.previous.get("forked_from"))
        report["initial_flow"] = seg.previous.get("initial_flow", {"method": "resumed"})
        if "forked_from" in seg.previous:  # where a forked member came from stays said
            report["forked_from"] = seg.previous["forked_from"]
        start = float(start_name)
        echo(f"resuming from the checkpoint at t = {start_name} s")
    report["simulated_time"] = start
    seg.stage[0] = "the coupled run"
    echo(f"coupled run: {start:g} -> {end:g} s on {n_procs} rank(s)")
    log_name = "stirtankDemFoam"
    if start_name is not None and (case / f"log.{log_name}").is_file():
        shutil.move(case / f"log.{log_name}", case / f"log.{log_name}.{start_name}")
    torque = case / "postProcessing" / TORQUE_FUNCTION / (start_name or "0") / "moment.dat"
    progress = seg.progress = Progress(start_time=start, end_time=end, sim_time=start,
                                       torque_file=torque if spec.impeller else None)
    if start_name is not None:  # the beads already in, until the solver's first report
        progress.particles = int(seg.previous.get("particles_final") or 0)
    run_logged(case, str(solver_path()), n_procs, end, echo, log_name=log_name,
               start=start, decompose=start_name is None, progress=progress,
               heartbeat=lambda p: _write_run(case, _heartbeat_report(seg, p)),
               pass_fds=seg.lock_fds)
    done = progress.sim_time >= end - 0.5 * spec.numerics.cfd_dt
    report["status"] = "complete" if done else "interrupted"
    if not done:
        by = f" by {signal.Signals(progress.signal).name}" if progress.signal else ""
        report["error"] = (f"stopped{by} at t = {progress.sim_time:g} s before {end:g} s "
                           "(checkpoint written; continue with --resume)")
        if progress.checkpoint_s is not None:  # Slurm's signal lead is sized from it
            report["checkpoint_seconds"] = round(progress.checkpoint_s, 2)
    return report


def _heartbeat_report(seg: Segment, progress: Progress | None) -> dict[str, object]:
    """run.json while running: a kill leaves the last of these (status ``running``), and a
    resume then counts the lost segment's wall time up to it."""
    report = seg.report
    earlier = seg.previous if _continues(report) else {}
    wall = time.perf_counter() - seg.t0
    n_procs = int(number(report, "n_procs"))
    beat = {**report, "status": "running", "error": None, "heartbeat_utc":
            time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "wall_time_s": wall + number(earlier, "wall_time_s"),
            "core_seconds": wall * n_procs + number(earlier, "core_seconds")}
    if progress is not None:  # a kill leaves these: the next segment adds its own to them
        beat.update(simulated_time=progress.sim_time, steps=progress.steps,
                    solver_wall_time_s=progress.elapsed + number(earlier, "solver_wall_time_s"),
                    max_courant=max(progress.max_courant, number(earlier, "max_courant")))
    return beat


def _continues(report: dict[str, object]) -> bool:
    """This segment goes on from an earlier one (a coupled checkpoint or a stopped
    spin-up): its cost adds to the earlier segments'."""
    return report["resumed_from"] is not None or \
        report.get("initial_flow_resumed_from") is not None


def _write_run(case: Path, report: dict[str, object]) -> None:
    """Whole or not at all; on a full disk the run's reserve makes room for it."""
    tmp = case / (RUN_FILE + ".tmp")
    text = json.dumps(report, indent=2)
    try:
        tmp.write_text(text)
    except OSError as err:
        tmp.unlink(missing_ok=True)
        if not is_no_space(err) or not (case / RESERVE_FILE).is_file():
            raise
        release_reserve(case)
        tmp.write_text(text)
    tmp.replace(case / RUN_FILE)


def _steps(report: dict[str, object], rows: list[dict[str, float]], counted: int) -> int:
    """The run's coupling steps: the log's rows after where it began (a fork starts with
    its parent's rows up to the fork); ``counted`` where there is no coupling log."""
    if not rows:
        return counted
    forked = report.get("forked_from")
    origin = float(forked.get("time", 0.0)) if isinstance(forked, dict) else 0.0
    return sum(r["time"] > origin * (1 + 1e-12) for r in rows)


def _finish_report(case: Path, report: dict[str, object], previous: dict[str, object],
                   progress: Progress | None, t0: float) -> None:
    """run.json: what this segment reached; cost summed with the segments it continues.
    Steps are the coupling log's rows (the whole history: a killed segment's steps after
    its checkpoint were done again); wall and core seconds count every segment's."""
    rows = read_coupling_log(case / "postProcessing" / "coupling.dat")
    wall = time.perf_counter() - t0
    n_procs = int(number(report, "n_procs"))
    earlier = previous if _continues(report) else {}
    if progress is not None:
        report["simulated_time"] = max(progress.sim_time, number(report, "simulated_time"))
        # steps and solver wall time over every segment, this segment's beside them
        report.update(steps=_steps(report, rows, progress.steps + int(number(earlier, "steps"))),
                      solver_wall_time_s=progress.elapsed + number(earlier, "solver_wall_time_s"),
                      segment_steps=progress.steps, segment_solver_wall_time_s=progress.elapsed,
                      max_courant=max(progress.max_courant, number(earlier, "max_courant")))
    report.update(
        particles_final=int(rows[-1]["nParticles"]) if rows else (
            progress.particles if progress else 0),
        lost_particles_max=max((int(r["nLost"]) for r in rows), default=0),
        segment_wall_time_s=wall,
        wall_time_s=wall + number(earlier, "wall_time_s"),
        core_seconds=wall * n_procs + number(earlier, "core_seconds"),
    )
    _write_run(case, report)
