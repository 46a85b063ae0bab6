"""Error against run time: one row per run with the error measure that applies to it.

- a run (or experiment-backed sweep member) at a speed with thesis ERT data: Eq. 67 against
  the experiment;
- a numerical sweep (manifest ``reference`` set, ``experiment`` false): Eq. 67 with the
  reference member's SI and DI in place of the experiment's;
- a verification scene (``stirtank verify --json``): the largest |relative error| against
  its analytic reference, in percent.
The Pareto front is taken on |error| (Eq. 67 is signed: a run can miss on both sides) against
core-seconds, the fair cost when runs used different rank counts.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from stirtank_orchestrator.ert.experiment import DEFAULT_RPM, experiment_reference
from stirtank_orchestrator.indexes import relative_error
from stirtank_orchestrator.report.inputs import RunData, SweepData
from stirtank_orchestrator.report.pareto import pareto_front


@dataclass
class CostRow:
    name: str
    error: float  # percent; NaN when it cannot be computed
    measure: str  # what the error is measured against
    wall_time_s: float
    core_seconds: float
    simulated_time: float
    note: str = ""
    group: str = "runs"  # the front is taken within a group (one error measure)
    pareto: bool = False

    @property
    def abs_error(self) -> float:
        return abs(self.error)


def run_cost(run: Mapping[str, Any] | None) -> tuple[float, float, float, str]:
    """(wall s, core-seconds, simulated time s, note) from run.json (NaN where absent)."""
    if not run:
        return math.nan, math.nan, math.nan, "no run.json"
    wall = float(run.get("wall_time_s", math.nan))
    note = ""
    if "core_seconds" in run:
        core = float(run["core_seconds"])
    else:
        core = wall * float(run.get("n_procs", 1))
        note = "core-seconds = wall × n_procs (run.json has no core_seconds)"
    sim = float(run.get("simulated_time", run.get("end_time", math.nan)))
    return wall, core, sim, note


def _rpm(run: RunData) -> int | None:
    v = run.value("impeller.rpm")
    if v is None and run.results is not None:
        v = run.results.get("experiment", {}).get("rpm")
    return int(round(float(v))) if v is not None else None


def experiment_error(run: RunData) -> tuple[float, str]:
    """Eq. 67 of the run's steady means against the thesis experiment at its speed."""
    means = run.means
    rpm = _rpm(run) or DEFAULT_RPM
    try:
        ref = experiment_reference(rpm)
    except ValueError:
        return math.nan, f"no experiment at {rpm} RPM (thesis data: 550 RPM only)"
    if means is None:
        return math.nan, "no post/results.h5"
    return relative_error(means["SI"], means["DI"], ref["SI"], ref["DI"]), (
        f"Eq. 67 vs experiment {rpm} RPM")


def reference_error(run: RunData, ref: RunData) -> tuple[float, str]:
    """Eq. 67 with the reference member's SI/DI standing in for the experiment."""
    m, r = run.means, ref.means
    if m is None or r is None:
        return math.nan, "no post/results.h5" if m is None else "reference lacks results"
    if r["SI"] == 0 or r["DI"] == 0:
        return math.nan, f"reference {ref.name} has SI or DI = 0: Eq. 67 undefined"
    return relative_error(m["SI"], m["DI"], r["SI"], r["DI"]), f"Eq. 67 vs member {ref.name}"


def verify_row(record: Mapping[str, Any]) -> CostRow:
    errs = [abs(float(v)) for v in dict(record["relative_error"]).values()]
    wall = float(record["wall_time_s"])
    procs = float(dict(record.get("parameters", {})).get("n_procs", 1))
    keys = ", ".join(sorted(record["relative_error"]))
    scene = str(record["scene"])
    return CostRow(scene, 100.0 * max(errs) if errs else math.nan,
                   f"max |rel. error| vs analytic ({keys})", wall, wall * procs, math.nan,
                   group=f"verify {scene}")


def run_rows(runs: Sequence[RunData], reference: RunData | None = None) -> list[CostRow]:
    rows = []
    for run in runs:
        err, measure = reference_error(run, reference) if reference else experiment_error(run)
        wall, core, sim, note = run_cost(run.run)
        rows.append(CostRow(run.name, err, measure, wall, core, sim, note))
    return rows


def sweep_rows(sweep: SweepData) -> tuple[list[CostRow], str]:
    """Rows of every member and a sentence saying which error measure applies and why."""
    ref = sweep.member(sweep.reference) if sweep.reference else None
    if sweep.experiment or ref is None:
        why = "Eq. 67 against the thesis experiment (sweep.json: experiment = true)"
        if not sweep.experiment and sweep.reference:
            why = (f"reference member {sweep.reference!r} not found; falling back to Eq. 67 "
                   "against the experiment")
        return run_rows(sweep.members), why
    return run_rows(sweep.members, ref), (
        f"Eq. 67 against reference member {ref.name!r} (the finest; sweep.json: reference)")


def mark_pareto(rows: list[CostRow]) -> list[int]:
    """Set ``pareto`` on the rows on the front of |error| vs core-seconds within their
    group (errors of different measures are not comparable); return their positions."""
    front: list[int] = []
    for group in dict.fromkeys(r.group for r in rows):
        idx = [i for i, r in enumerate(rows) if r.group == group]
        sub = pareto_front([rows[i].core_seconds for i in idx], [rows[i].abs_error for i in idx])
        front += [idx[k] for k in sub]
    for i, r in enumerate(rows):
        r.pareto = i in front
    return front
