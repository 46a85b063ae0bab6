"""The liquid flow before any bead: developed in ``initial-flow/``, judged, copied into ``0/``.

``schedule.initial_flow``: ``steady`` solves the MRF flow with Debian's simpleFoam on the
same mesh; ``transient`` spins the liquid up with the solver itself (no couplingProperties:
it is pimpleFoam) for ``spinup_time``; ``steady-transient`` does the steady solve and spins
up from it (a first-order steady start, then the transient's second-order flow, for a
fraction of a spin-up from rest); ``none`` starts from rest.

Why a stopped spin-up continues instead of starting again: on a fine mesh the thesis's 5 s
spin-up is hours, longer than a Slurm time limit or a working session. A stop makes the
solver write its fields (``runner.solver_process.STOP_SWITCH``), and ``--resume`` goes on
from there. The steady solve is cheap and judged on its whole residual history, so it
starts again.
"""

from __future__ import annotations

import shutil
import signal
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from stirtank_orchestrator.case.openfoam_files import TORQUE_FUNCTION, turbulent, write_system
from stirtank_orchestrator.case_model import CaseSpec, plan
from stirtank_orchestrator.contracts import INIT_DIR, STEADY_INIT_DIR
from stirtank_orchestrator.ert.readers import latest_foam_time
from stirtank_orchestrator.flow.impeller_numbers import ImpellerNumbers, impeller_numbers
from stirtank_orchestrator.flow.steady_start import FlowVerdict, judge
from stirtank_orchestrator.runner.checkpoint import (
    CheckpointError,
    latest_checkpoint,
    prune_after,
)
from stirtank_orchestrator.runner.local import ToolError, run_tool, solver_path
from stirtank_orchestrator.runner.progress import Progress
from stirtank_orchestrator.runner.signals import Interrupted
from stirtank_orchestrator.runner.solver_process import run_logged

#: the methods with a transient spin-up (what a stop can continue)
TRANSIENT = ("transient", "steady-transient")
#: a converged steady solve: every initial residual down this much from the first iteration
CONVERGED_RESIDUAL_DROP = 1000.0


class FlowInterrupted(Interrupted):
    """A stop during the initial flow; ``record`` is run.json's ``initial_flow`` so far
    (method, time reached, seconds spent), which a resumed spin-up adds to."""

    def __init__(self, message: str, record: dict[str, object]):
        super().__init__(message)
        self.record = record


def flow_fields(spec: CaseSpec) -> list[str]:
    """The fields a developed liquid flow hands to the coupled run."""
    return ["U", "p"] + (["k", "epsilon", "nut"] if turbulent(spec) else [])


def copy_flow_fields(last: Path, case: Path, spec: CaseSpec) -> None:
    """A developed flow's fields (time folder ``last``) become the case's 0/."""
    for name in flow_fields(spec):
        shutil.copy2(last / name, case / "0" / name)


def liquid_constant(case: Path, dest: Path) -> None:
    """``dest/constant``: the case's, less what makes the solver couple (without
    couplingProperties and g it is pimpleFoam); the mesh linked, the files copied."""
    (dest / "constant").mkdir(parents=True)
    for item in (case / "constant").iterdir():
        if item.name in ("couplingProperties", "g"):
            continue
        target = dest / "constant" / item.name
        if item.is_dir():
            target.symlink_to(item.resolve(), target_is_directory=True)
        else:
            shutil.copy2(item, target)


def init_case(case: Path, spec: CaseSpec, n_procs: int, steady: bool,
              folder: str = INIT_DIR, start: Path | None = None,
              end_time: float | None = None) -> Path:
    """``case/folder``: the case's mesh and constant, its own system/ (to ``end_time``,
    else the spin-up's end), no particles; its 0/ the case's, with the flow fields of
    ``start`` (a steady start's last time) when given."""
    init = case / folder
    if init.exists():
        shutil.rmtree(init)
    liquid_constant(case, init)
    shutil.copytree(case / "0", init / "0")
    if start is not None:
        for name in flow_fields(spec):
            shutil.copy2(start / name, init / "0" / name)
    end = spec.schedule.spinup_time if end_time is None else end_time
    write_system(init, spec, n_procs, steady=steady, end_time=end)
    return init


def spinup_checkpoint(case: Path, spec: CaseSpec, n_procs: int) -> str | None:
    """The time a stopped transient spin-up of ``case`` can go on from on ``n_procs`` ranks
    (every field written on every rank), or None: then it starts again."""
    init = case / INIT_DIR
    if spec.schedule.initial_flow not in TRANSIENT or spec.impeller is None or \
            not (init / "system" / "controlDict").is_file():
        return None
    try:
        return latest_checkpoint(init, n_procs)
    except CheckpointError:  # decomposed for another --np: its fields do not fit
        return None


@dataclass
class _Stage:
    """One solve of the liquid alone: where, what, from where it goes on."""

    folder: str
    steady: bool
    start_name: str | None = None  # a stopped spin-up's checkpoint
    start_fields: Path | None = None  # a steady start's last fields
    earlier_s: float = 0.0


def _solve(case: Path, spec: CaseSpec, n_procs: int, echo: Callable[[str], None],
           pass_fds: tuple[int, ...], stage: _Stage, t0: float) -> tuple[Path, FlowVerdict]:
    """Run one stage to its end and judge it: its last time folder and the verdict."""
    method = spec.schedule.initial_flow
    if stage.steady:
        app = shutil.which("simpleFoam") or "simpleFoam"
        end = float(spec.schedule.steady_iterations)
        label = f"steady MRF flow (simpleFoam, {spec.schedule.steady_iterations} iterations)"
    else:
        app = str(solver_path())
        end = spec.schedule.spinup_time
        label = f"transient spin-up ({end:g} s, stirtankDemFoam without particles)"
        if stage.start_fields is not None:
            label += " from the steady flow"
    log_name = Path(app).name
    name = stage.start_name
    if name is None:
        init = init_case(case, spec, n_procs, stage.steady, stage.folder, stage.start_fields)
        echo(f"initial flow: {label}")
    else:
        init = case / stage.folder
        prune_after(init, name)  # anything later was being written at the stop
        if (init / f"log.{log_name}").is_file():
            shutil.move(init / f"log.{log_name}", init / f"log.{log_name}.{name}")
        echo(f"initial flow: {label}, going on from its checkpoint at t = {name} s")
    start = float(name) if name else 0.0
    watch = Progress(start_time=start, end_time=end, sim_time=start,
                     unit="iterations" if stage.steady else "time", with_particles=False,
                     torque_file=init / "postProcessing" / TORQUE_FUNCTION
                     / (name or "0") / "moment.dat")
    # a stopped steady solve starts again with the next run: it is ended, not checkpointed
    flow = run_logged(init, app, n_procs, end, echo, log_name=log_name, start=start,
                      decompose=name is None, pass_fds=pass_fds,
                      progress=watch, checkpoints=not stage.steady)
    if flow.signal is not None:
        then = ("it starts again with the next run" if stage.steady else
                "--resume goes on from there")
        raise FlowInterrupted(
            f"interrupted by {signal.Signals(flow.signal).name} during the initial flow at "
            f"{flow.sim_time:g} of {end:g}; {then}",
            {"method": method, "interrupted_at": flow.sim_time,
             "seconds": stage.earlier_s + time.perf_counter() - t0})
    if n_procs > 1:
        run_tool(init, ["reconstructPar", "-latestTime"])
    last = latest_foam_time(init, "U") or init / "0"
    verdict = judge(init / "log.simpleFoam" if stage.steady else None, last / "U",
                    plan(spec).tip_speed)
    drops = ", ".join(f"{k} {v:.3g}x" for k, v in verdict.residual_drop.items())
    echo(f"  max |U| {verdict.max_speed:.3g} m/s (tip speed {verdict.tip_speed:.3g} m/s)"
         + (f", initial residuals down {drops}" if stage.steady and drops else ""))
    if not verdict.ok:  # 0/ keeps its fields: nothing half-developed is copied
        raise ToolError(f"initial flow ({method}) failed its check: {verdict.problem}; log "
                        f"{init}; hint: schedule.initial_flow = \"transient\" or a finer mesh")
    return last, verdict


def develop_flow(case: Path, spec: CaseSpec, n_procs: int, echo: Callable[[str], None],
                 pass_fds: tuple[int, ...] = (), resume: bool = False,
                 earlier: dict[str, object] | None = None) -> dict[str, object]:
    """Run the chosen initial-flow method; copy its final fields into ``case/0``.

    ``steady-transient``: the steady solve (in ``initial-flow-steady/``) starts the
    transient spin-up. ``resume``: a transient spin-up stopped earlier goes on from its
    checkpoint, and ``earlier`` (run.json's ``initial_flow`` of the stopped segments)
    adds its seconds.
    """
    method = spec.schedule.initial_flow
    if method == "none" or spec.impeller is None:
        return {"method": "none", "seconds": 0.0}
    t0 = time.perf_counter()
    start_name = spinup_checkpoint(case, spec, n_procs) if resume else None
    earlier_s = 0.0
    if start_name is not None and earlier and earlier.get("method") == method:
        earlier_s = float(earlier.get("seconds") or 0.0)  # type: ignore[arg-type]
    steady_part: dict[str, object] | None = None
    start_fields = None
    if method == "steady-transient" and start_name is None:
        s_last, s_verdict = _solve(case, spec, n_procs, echo, pass_fds,
                                   _Stage(STEADY_INIT_DIR, steady=True), t0)
        start_fields = s_last
        s_numbers = impeller_numbers(case / STEADY_INIT_DIR, s_last.name, spec, steady=True)
        steady_part = {"check": s_verdict.to_dict(), "seconds": time.perf_counter() - t0,
                       "from": str(s_last),
                       "impeller": s_numbers.to_dict() if s_numbers else None}
    steady = method == "steady"
    last, verdict = _solve(case, spec, n_procs, echo, pass_fds,
                           _Stage(INIT_DIR, steady, start_name, start_fields, earlier_s), t0)
    init = case / INIT_DIR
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
    copy_flow_fields(last, case, spec)
    record: dict[str, object] = {
        "method": method, "seconds": time.perf_counter() - t0 + earlier_s, "from": str(last),
        "final_time": float(last.name), "check": verdict.to_dict(),
        "impeller": numbers.to_dict() if numbers else None, **converged}
    if steady_part is not None:
        record["steady_start"] = steady_part
    if start_name is not None:
        record["continued_from"] = float(start_name)
    return record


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
