"""Run a written case: develop the liquid flow, decompose, run the coupled solver with live
progress, keep every log, and write ``run.json`` saying what was done.

Initial flow (``schedule.initial_flow``): ``steady`` solves the MRF flow with Debian's
simpleFoam in ``initial-flow/`` (same mesh) and copies the converged fields into ``0/``;
``transient`` spins the liquid up with the solver itself (no couplingProperties: it is
pimpleFoam) for ``spinup_time``; ``none`` starts from rest.
"""

from __future__ import annotations

import json
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from stirtank_orchestrator.case.impeller_numbers import ImpellerNumbers, impeller_numbers
from stirtank_orchestrator.case.initial_flow import FlowVerdict, judge
from stirtank_orchestrator.case.openfoam_files import TORQUE_FUNCTION, turbulent, write_system
from stirtank_orchestrator.case.resume import prepare_fresh, prepare_resume
from stirtank_orchestrator.case.writer import restore_initial_fields
from stirtank_orchestrator.case_model import CaseSpec, plan
from stirtank_orchestrator.contracts import DIVERGENCE_FILE, RUN_FILE
from stirtank_orchestrator.runner.checkpoint import (
    clear_results,
    coupling_rows_until,
    latest_checkpoint,
    prepend_coupling_rows,
    prune_after,
)
from stirtank_orchestrator.runner.local import (
    MPI_ROOT_FLAGS,
    DivergenceError,
    ToolError,
    divergence_error,
    foam_env,
    run_tool,
    solver_path,
)
from stirtank_orchestrator.runner.lock import case_lock, die_with_parent
from stirtank_orchestrator.runner.progress import Progress, read_coupling_log
from stirtank_orchestrator.runner.signals import (
    CHECKPOINT_SIGNAL,
    Interrupted,
    forward_signals,
    stop_signals_held,
    stop_signals_interrupt,
)

INIT_DIR = "initial-flow"
PROGRESS_EVERY = 5.0  # s of wall time between progress lines
#: SIGUSR1 makes the coupled solver write a checkpoint (fluid + DEM) and stop (Slurm
#: sends it before the time limit); OpenFOAM's own switch, set on the command line
STOP_SWITCH = ["-opt-switch", f"stopAtWriteNowSignal={int(CHECKPOINT_SIGNAL)}"]


def _fields(spec: CaseSpec) -> list[str]:
    return ["U", "p"] + (["k", "epsilon", "nut"] if turbulent(spec) else [])


def _latest_time(case: Path) -> Path:
    times = []
    for d in case.iterdir():
        try:
            times.append((float(d.name), d))
        except ValueError:
            continue
    return max(times)[1]


def _init_case(case: Path, spec: CaseSpec, n_procs: int, steady: bool) -> Path:
    """``initial-flow/``: the case's mesh, constant and 0/, its own system/, no particles."""
    init = case / INIT_DIR
    if init.exists():
        shutil.rmtree(init)
    (init / "constant").mkdir(parents=True)
    for item in (case / "constant").iterdir():
        if item.name in ("couplingProperties", "g"):
            continue  # liquid only: the solver is pimpleFoam without them
        dest = init / "constant" / item.name
        if item.is_dir():
            dest.symlink_to(item.resolve(), target_is_directory=True)
        else:
            shutil.copy2(item, dest)
    shutil.copytree(case / "0", init / "0")
    end = spec.schedule.spinup_time
    write_system(init, spec, n_procs, steady=steady, end_time=end)
    return init


def develop_flow(case: Path, spec: CaseSpec, n_procs: int, echo: Callable[[str], None],
                 pass_fds: tuple[int, ...] = ()) -> dict[str, object]:
    """Run the chosen initial-flow method; copy its final fields into ``case/0``."""
    method = spec.schedule.initial_flow
    if method == "none" or spec.impeller is None:
        return {"method": "none", "seconds": 0.0}
    t0 = time.perf_counter()
    steady = method == "steady"
    init = _init_case(case, spec, n_procs, steady)
    if steady:
        app = shutil.which("simpleFoam") or "simpleFoam"
        end = float(spec.schedule.steady_iterations)
        label = f"steady MRF flow (simpleFoam, {spec.schedule.steady_iterations} iterations)"
    else:
        app = str(solver_path())
        end = spec.schedule.spinup_time
        label = f"transient spin-up ({end:g} s, stirtankDemFoam without particles)"
    echo(f"initial flow: {label}")
    watch = Progress(start_time=0.0, end_time=end, unit="iterations" if steady else "time",
                     with_particles=False,
                     torque_file=init / "postProcessing" / TORQUE_FUNCTION / "0"
                     / "moment.dat")
    flow = _run_logged(init, app, n_procs, end, echo, log_name=Path(app).name,
                       extra=STOP_SWITCH, pass_fds=pass_fds, progress=watch)
    if flow.signal is not None:
        raise Interrupted(f"interrupted by {signal.Signals(flow.signal).name} during the "
                          f"initial flow at {flow.sim_time:g} of {end:g}; it starts again "
                          "with the next run")
    if n_procs > 1:
        run_tool(init, ["reconstructPar", "-latestTime"])
    last = _latest_time(init)
    verdict = judge(init / "log.simpleFoam" if steady else None, last / "U",
                    plan(spec).tip_speed)
    drops = ", ".join(f"{k} {v:.3g}x" for k, v in verdict.residual_drop.items())
    echo(f"  max |U| {verdict.max_speed:.3g} m/s (tip speed {verdict.tip_speed:.3g} m/s)"
         + (f", initial residuals down {drops}" if steady and drops else ""))
    if not verdict.ok:  # 0/ keeps its fields: nothing half-developed is copied
        raise ToolError(f"initial flow ({method}) failed its check: {verdict.problem}; log "
                        f"{init}; hint: schedule.initial_flow = \"transient\" or a finer mesh")
    numbers = impeller_numbers(init, last.name, spec, steady)
    converged = flow_converged(verdict, numbers, steady)
    if numbers is not None:
        echo(f"  impeller: torque {numbers.torque:.4g} N m (drift {numbers.torque_drift:.2%} "
             f"over {numbers.window}), Np {numbers.power_number:.3g}, "
             f"Nq {numbers.pumping_number:.3g} (published "
             f"{numbers.published['power_number']}, {numbers.published['pumping_number']})")
    if not converged["converged"]:
        echo(f"  warning: the liquid flow is not converged ({converged['why']}); the beads "
             "enter a flow that is still developing")
    for name in _fields(spec):
        shutil.copy2(last / name, case / "0" / name)
    return {"method": method, "seconds": time.perf_counter() - t0, "from": str(last),
            "final_time": float(last.name), "check": verdict.to_dict(),
            "impeller": numbers.to_dict() if numbers else None, **converged}


#: a converged steady solve: every initial residual down this much from the first iteration
CONVERGED_RESIDUAL_DROP = 1000.0


def flow_converged(verdict: FlowVerdict, numbers: ImpellerNumbers | None,
                   steady: bool) -> dict[str, object]:
    """Converged = residuals down 3 orders (steady) and the torque steady within 1 %."""
    why = []
    if steady:
        low = {k: v for k, v in verdict.residual_drop.items() if v < CONVERGED_RESIDUAL_DROP}
        if low:
            why.append("residuals fell only " + ", ".join(f"{k} {v:.3g}x"
                                                           for k, v in low.items())
                       + f" (need {CONVERGED_RESIDUAL_DROP:g}x)")
    if numbers is not None and not numbers.steady:
        why.append(f"impeller torque drifts {numbers.torque_drift:.2%} over {numbers.window}"
                   " (need <= 1 %)")
    return {"converged": not why, "why": "; ".join(why)}


def _run_logged(case: Path, app: str, n_procs: int, end: float,
                echo: Callable[[str], None], log_name: str, start: float = 0.0,
                decompose: bool = True, extra: list[str] | None = None,
                progress: Progress | None = None,
                heartbeat: Callable[[Progress], None] | None = None,
                pass_fds: tuple[int, ...] = ()) -> Progress:
    """Run ``app`` (decomposed if n_procs > 1), printing progress every few seconds.

    SIGUSR1 and SIGTERM sent to this process are passed on to the solver (mpirun passes
    them to the ranks), so a batch system's warning reaches the process that checkpoints.
    """
    tail_args = [*(extra or [])]
    if n_procs > 1:
        if decompose:
            run_tool(case, ["decomposePar", "-force"])
        args = ["mpirun", *MPI_ROOT_FLAGS, "-np", str(n_procs), app, "-parallel", *tail_args]
    else:
        args = [app, *tail_args]
    log = case / f"log.{log_name}"
    (case / DIVERGENCE_FILE).unlink(missing_ok=True)
    # the caller may hold the progress: it then knows the time reached also on a failure
    progress = progress or Progress(start_time=start, end_time=end, sim_time=start)
    # the handlers switch before the child starts (raised in the middle of Popen, the
    # stop was swallowed by a fork hook); a stop while it starts ends it: it has nothing
    # to checkpoint yet, and its own handler may not be set
    with log.open("w") as out, forward_signals() as signals:
        proc = subprocess.Popen(args, cwd=case, env=foam_env(), stdout=out,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                start_new_session=True, pass_fds=pass_fds,
                                preexec_fn=die_with_parent(CHECKPOINT_SIGNAL))
        if signals.attach(proc):  # stopped before the child could checkpoint
            proc.kill()
            proc.wait()
            raise Interrupted(f"interrupted by {signal.Signals(signals.received).name} as "
                              f"{Path(app).name} started")
        last = 0.0
        while proc.poll() is None:
            time.sleep(0.5)
            progress.update(log)
            if time.perf_counter() - last >= PROGRESS_EVERY:
                line = progress.fresh_line()
                if line is not None:
                    echo("  " + line)
                last = time.perf_counter()
                if heartbeat is not None:
                    heartbeat(progress)
    progress.update(log)
    line = progress.fresh_line()
    if line is not None:  # the last line once, not again when nothing moved since
        echo("  " + line)
    progress.signal = signals.received
    if signals.received_at is not None:
        progress.checkpoint_s = time.perf_counter() - signals.received_at
    # under mpirun the solver's exit status 3 can arrive as 0: trust the diagnosis file
    diverged = divergence_error(case, Path(app).name)
    if diverged is not None:
        raise diverged
    if proc.returncode != 0:
        tail = "".join(log.read_text(errors="replace").splitlines(keepends=True)[-25:])
        raise ToolError(f"{Path(app).name} failed with status {proc.returncode}; log {log}:"
                        f"\n{tail}")
    return progress


def read_run(case: Path) -> dict[str, object]:
    """The case's run.json, or {} when it has none (or an unreadable one)."""
    try:
        return json.loads((case / RUN_FILE).read_text())
    except (OSError, ValueError):
        return {}


def run_case(case: Path, spec: CaseSpec, n_procs: int,
             echo: Callable[[str], None] = print, resume: bool = False,
             lock_fd: int | None = None) -> dict[str, object]:
    """Initial flow, then the coupled (or single-phase) run; returns and writes run.json.

    ``lock_fd``: the case's run lock when the caller holds it (else taken here).
    ``resume``: continue from the latest checkpoint (fluid time + LIGGGHTS restart of the
    same time) instead of starting again; without one the run starts from the beginning.
    run.json is written also when the run fails or is interrupted, so the time reached and
    the cost so far are never lost; wall and core seconds add up over resumed segments.
    """
    t0 = time.perf_counter()
    previous = read_run(case) if resume else {}
    end = spec.schedule.end_time
    reached = _num(previous, "simulated_time")
    if resume and previous.get("status") == "complete" and \
            reached >= end - 0.5 * spec.numerics.cfd_dt:
        echo(f"already complete at t = {previous.get('simulated_time')}: nothing to resume")
        return previous
    start_name = latest_checkpoint(case, n_procs) if resume else None
    if resume and start_name is None:
        echo("no checkpoint yet: starting from the beginning")
    report: dict[str, object] = {
        "status": "failed", "n_procs": n_procs, "end_time": end, "simulated_time": 0.0,
        "resumed_from": float(start_name) if start_name else None, "error": None,
        "python": sys.version.split()[0],
    }
    seg = Segment(report=report, previous=previous, t0=t0)
    if lock_fd is not None:  # the caller holds the case's lock
        seg.lock_fds = (lock_fd,)
        return _run_locked(case, spec, n_procs, echo, start_name, seg)
    with case_lock(case) as fd:
        seg.lock_fds = (fd,)
        return _run_locked(case, spec, n_procs, echo, start_name, seg)


def _run_locked(case: Path, spec: CaseSpec, n_procs: int, echo: Callable[[str], None],
                start_name: str | None, seg: Segment) -> dict[str, object]:
    report, previous, t0 = seg.report, seg.previous, seg.t0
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
        with stop_signals_held():  # coupling.dat and run.json are rewritten whole
            _finish_report(case, report, previous, seg.progress, seg.history, t0)


@dataclass
class Segment:
    """What one ``stirtank run`` has reached so far (for run.json at any stop)."""

    report: dict[str, object]
    previous: dict[str, object]
    t0: float
    stage: list[str] = field(default_factory=lambda: ["the initial flow"])
    history: tuple[str, list[str]] = ("", [])
    progress: Progress | None = None
    lock_fds: tuple[int, ...] = ()


def _run_stages(case: Path, spec: CaseSpec, n_procs: int, echo: Callable[[str], None],
                start_name: str | None, seg: Segment) -> dict[str, object]:
    """The initial flow (fresh) or the resume set-up, then the coupled run."""
    from stirtank_orchestrator.case.cost import estimate, meshed_cells

    end = spec.schedule.end_time
    report = seg.report
    # the whole run's price before it starts, to stand beside what it really cost
    cost = estimate(spec, n_procs, cells=meshed_cells(case))
    report["estimate"] = cost.to_dict()
    echo(cost.line())
    if start_name is None:
        clear_results(case)
        restore_initial_fields(case)
        prepare_fresh(case)
        report["initial_flow"] = develop_flow(case, spec, n_procs, echo, seg.lock_fds)
        start = 0.0
    else:
        prune_after(case, start_name)
        seg.history = coupling_rows_until(case, start_name)
        prepare_resume(case, spec, start_name)
        report["initial_flow"] = seg.previous.get("initial_flow", {"method": "resumed"})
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
    _run_logged(case, str(solver_path()), n_procs, end, echo, log_name=log_name,
                start=start, decompose=start_name is None, extra=STOP_SWITCH,
                progress=progress,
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
    earlier = seg.previous if report["resumed_from"] is not None else {}
    wall = time.perf_counter() - seg.t0
    n_procs = int(_num(report, "n_procs"))
    beat = {**report, "status": "running", "error": None, "heartbeat_utc":
            time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "wall_time_s": wall + _num(earlier, "wall_time_s"),
            "core_seconds": wall * n_procs + _num(earlier, "core_seconds")}
    if progress is not None:
        beat.update(simulated_time=progress.sim_time, steps=progress.steps,
                    max_courant=max(progress.max_courant, _num(earlier, "max_courant")))
    return beat


def _write_run(case: Path, report: dict[str, object]) -> None:
    tmp = case / (RUN_FILE + ".tmp")
    tmp.write_text(json.dumps(report, indent=2))
    tmp.replace(case / RUN_FILE)


def _num(data: dict[str, object], key: str) -> float:
    value = data.get(key, 0.0)
    return float(value) if isinstance(value, (int, float)) else 0.0


def _finish_report(case: Path, report: dict[str, object], previous: dict[str, object],
                   progress: Progress | None, history: tuple[str, list[str]],
                   t0: float) -> None:
    """run.json: what this segment reached; cost summed with the segments it continues."""
    prepend_coupling_rows(case, *history)
    rows = read_coupling_log(case / "postProcessing" / "coupling.dat")
    wall = time.perf_counter() - t0
    n_procs = int(_num(report, "n_procs"))
    earlier = previous if report["resumed_from"] is not None else {}
    if progress is not None:
        report["simulated_time"] = max(progress.sim_time, _num(report, "simulated_time"))
        # steps and solver wall time over every segment, this segment's beside them
        report.update(steps=progress.steps + int(_num(earlier, "steps")),
                      solver_wall_time_s=progress.elapsed + _num(earlier, "solver_wall_time_s"),
                      segment_steps=progress.steps, segment_solver_wall_time_s=progress.elapsed,
                      max_courant=max(progress.max_courant, _num(earlier, "max_courant")))
    report.update(
        particles_final=int(rows[-1]["nParticles"]) if rows else (
            progress.particles if progress else 0),
        lost_particles_max=max((int(r["nLost"]) for r in rows), default=0),
        segment_wall_time_s=wall,
        wall_time_s=wall + _num(earlier, "wall_time_s"),
        core_seconds=wall * n_procs + _num(earlier, "core_seconds"),
    )
    _write_run(case, report)
