"""A liquid flow averaged in time: the transient solver run on from a steady start, with
OpenFOAM's ``fieldAverage`` giving the mean velocity and the torque logged every step.

Why: on finer meshes the steady MRF solve of the thesis tank never settles (medium mesh:
residuals flat at ~1e-3 from iteration ~400; the flow behind the baffles is unsteady), so
a snapshot of it is one state of a cycle, not the flow. The thesis compared its meshes on
the *time-averaged* axial velocity (§4.3.2, Eq. 66); this is that average, on each mesh,
over the same simulated time.
"""

from __future__ import annotations

import json
import math
import re
import signal
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from stirtank_orchestrator.case.openfoam_files import TORQUE_FUNCTION
from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.case_model.derived import blade_half_height
from stirtank_orchestrator.ert.readers import latest_foam_time, read_foam_field
from stirtank_orchestrator.flow.impeller_numbers import torque_history
from stirtank_orchestrator.flow.spinup import init_case
from stirtank_orchestrator.runner.checkpoint import (
    CheckpointError,
    latest_checkpoint,
    prune_after,
)
from stirtank_orchestrator.runner.local import ToolError, run_tool, solver_path
from stirtank_orchestrator.runner.progress import Progress
from stirtank_orchestrator.runner.signals import Interrupted
from stirtank_orchestrator.runner.solver_process import run_logged

#: simulated time averaged over [s]: ~4.6 impeller turns at 550 RPM
AVERAGE_TIME = 0.5
#: the averaging starts this long after the steady start [s] (the transient's second
#: order convection moves the flow off the first-order steady one first)
SETTLE_TIME = 0.1
#: the thesis preset's step [s], and the largest Courant number it gives on the coarse mesh
#: (measured, at the blade tips): finer meshes get a step that keeps that Courant number
BASE_DT = 1.0e-3
MEAN_FIELD = "UMean"
AVERAGE_DIR = "average"
AVERAGE_LOG = "average"
#: the average's settings and cost so far, beside its fields (what a stopped one resumes)
AVERAGE_STATE = "average.json"
_AVERAGE = """    UAverage
    {{
        type            fieldAverage;
        libs            ("libfieldFunctionObjects.so");
        timeStart       {start!r};
        writeControl    writeTime;
        fields          ( U {{ mean on; prime2Mean off; base time; }} );
    }}
"""


def min_cell_size(volumes: np.ndarray) -> float:
    """Edge [m] of the regular tetrahedron as large as the smallest cell."""
    return float(np.cbrt(6.0 * math.sqrt(2.0) * np.min(volumes)))


def step_for(h_min: float, h_min_base: float) -> float:
    """The step that gives a mesh with smallest cell ``h_min`` the Courant number the
    base step gives the base mesh, rounded down to one significant digit (1e-3, 5e-4,
    ...), never above the base step."""
    dt = BASE_DT * min(1.0, h_min / h_min_base)
    scale = 10.0 ** math.floor(math.log10(dt))
    return math.floor(dt / scale) * scale


def averaged(t: np.ndarray, settle: float, dt: float) -> np.ndarray:
    """The steps fieldAverage takes in: those from ``settle`` less half a step on (its
    ``timeStart`` is met half a step early, as OpenFOAM's time controls are)."""
    return t >= settle - 0.5 * dt


def with_average(control: str, start: float) -> str:
    """A controlDict whose ``functions`` block gains the mean of U from ``start`` on."""
    out, n = re.subn(r"^functions\s*\{\n", lambda m: m.group(0) + _AVERAGE.format(start=start),
                     control, count=1, flags=re.M)
    if n != 1:
        raise ToolError("the transient controlDict has no functions block for fieldAverage")
    return out


def average_flow(case: Path, spec: CaseSpec, start_fields: Path, n_procs: int,
                 dt: float, average_time: float = AVERAGE_TIME,
                 settle: float = SETTLE_TIME,
                 echo: Callable[[str], None] = print) -> dict[str, object]:
    """Run the liquid alone in ``case/average`` from the fields in ``start_fields`` for
    ``settle`` + ``average_time`` s at step ``dt``; the torque's mean and spread over
    the averaging window, and where the mean velocity is.

    A stop signal makes the solver write its fields and the running mean (OpenFOAM's
    fieldAverage keeps its sums in ``uniform/``) and raises :class:`Interrupted`; called
    again with the same settings, it goes on from there. Why: on the fine mesh this
    average is over an hour here, longer than what is left of many a working session."""
    t0 = time.perf_counter()
    avg = case / AVERAGE_DIR
    settings = {"dt": dt, "settle_s": settle, "average_s": average_time,
                "start_fields": str(start_fields), "n_procs": n_procs}
    name, earlier_s = _checkpoint(avg, settings, n_procs)
    end = settle + average_time
    if name is None:
        timed = spec.model_copy(update={"numerics": spec.numerics.model_copy(
            update={"cfd_dt": dt})})
        avg = init_case(case, timed, n_procs, steady=False, folder=AVERAGE_DIR,
                        start=start_fields, end_time=end)
        control = avg / "system" / "controlDict"
        control.write_text(with_average(control.read_text(), settle))
    else:
        prune_after(avg, name)  # anything later was being written at the stop
        log = avg / f"log.{AVERAGE_LOG}"
        if log.is_file():
            log.rename(avg / f"log.{AVERAGE_LOG}.{name}")
        echo(f"  the average goes on from its checkpoint at t = {name} s")
    _write_state(avg, settings, earlier_s, name)
    start = float(name or 0.0)
    watch = Progress(start_time=start, end_time=end, sim_time=start, with_particles=False,
                     torque_file=avg / "postProcessing" / TORQUE_FUNCTION / (name or "0")
                     / "moment.dat")
    flow = run_logged(avg, str(solver_path()), n_procs, end, echo, log_name=AVERAGE_LOG,
                      start=start, decompose=name is None, progress=watch)
    seconds = earlier_s + time.perf_counter() - t0
    if flow.signal is not None:
        _write_state(avg, settings, seconds, name, flow.sim_time)
        raise Interrupted(f"interrupted by {signal.Signals(flow.signal).name} during the "
                          f"averaged flow in {avg} at {flow.sim_time:g} of {end:g} s; "
                          "the same call goes on from there")
    if n_procs > 1:
        run_tool(avg, ["reconstructPar", "-latestTime"])
    last = latest_foam_time(avg, MEAN_FIELD)
    if last is None or float(last.name) < end - 0.5 * dt:
        raise ToolError(f"{avg}: no {MEAN_FIELD} written at the end, {end:g} s")
    t, torque = torque_history(avg)
    window = averaged(t, settle, dt)
    mean = float(np.mean(np.abs(torque[window])))
    record: dict[str, object] = {
        "dt": dt, "settle_s": settle, "average_s": average_time, "torque": mean,
        "torque_spread": float(np.ptp(torque[window]) / mean), "steps": int(window.sum()),
        "from": str(last), "seconds": seconds}
    if name is not None:
        record["continued_from"] = float(name)
    return record


def _checkpoint(avg: Path, settings: dict[str, object],
                n_procs: int) -> tuple[str | None, float]:
    """The time a stopped average with these settings goes on from, and the seconds it
    has cost so far; (None, 0) when it starts afresh (none, other settings, no time)."""
    state = avg / AVERAGE_STATE
    if not state.is_file():
        return None, 0.0
    earlier = json.loads(state.read_text())
    if earlier.get("settings") != settings:
        return None, 0.0
    try:
        name = latest_checkpoint(avg, n_procs)
    except CheckpointError:
        return None, 0.0
    return (name, float(earlier.get("seconds", 0.0))) if name else (None, 0.0)


def _write_state(avg: Path, settings: dict[str, object], seconds: float,
                 continued_from: str | None, reached: float | None = None) -> None:
    state = {"settings": settings, "seconds": seconds, "continued_from": continued_from,
             "interrupted_at": reached}
    (avg / AVERAGE_STATE).write_text(json.dumps(state, indent=2) + "\n")


def mean_velocity(record: dict[str, object]) -> np.ndarray:
    """The averaged run's mean velocity, one row per cell."""
    return read_foam_field(Path(str(record["from"])) / MEAN_FIELD).reshape(-1, 3)


def line_below_impeller(spec: CaseSpec, n: int = 101) -> np.ndarray:
    """Points of the thesis's Eq. 66 line: 0.025 m below the impeller (its blades' lower
    edge), parallel to x, wall to wall (y = 0)."""
    assert spec.impeller is not None
    r = spec.tank.radius
    z = spec.impeller.clearance - blade_half_height(spec.impeller) - 0.025
    x = np.linspace(-r, r, n + 2)[1:-1]
    return np.column_stack([x, np.zeros_like(x), np.full_like(x, z)])
