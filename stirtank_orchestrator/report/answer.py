"""The first panel of a run's report: the answer before the evidence.

Why first: a user opens a report to learn how well the simulated suspension matches the
experiment and whether that number can be trusted. So the panel shows simulated SI and DI
beside the ERT experiment's, the Eq. 67 error, whether the averaging window is steady (in
words and colour), and what the run cost against what was estimated. The ranges of the
indexes are said here too: SI > 1 and DI < 0 are possible by definition.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from html import escape
from typing import Any

from stirtank_orchestrator.cost.estimate import duration_text
from stirtank_orchestrator.ert.experiment import DEFAULT_RPM
from stirtank_orchestrator.report.html import Page
from stirtank_orchestrator.report.inputs import RunData

#: the thesis's own CFD-DEM for its base case (Table 9, 1C at 550 RPM)
THESIS_1C = {"SI": 0.571, "DI": 0.024, "error": 68.1}

RANGES = ("SI (Eq. 35) is the mean concentration seen in the ERT rings over the true "
          "fraction X_t: 1 when the rings see the charge as it is mixed; above 1 when beads "
          "crowd the sensed slabs (a suspension that skips the bottom and the surface), "
          "0 when none is seen. DI (Eq. 36) is 1 minus the relative standard deviation of "
          "the ring concentrations: 1 for a uniform suspension, falling below 0 when the "
          "scatter exceeds the mean (beads gathered in a few rings). Eq. 67 is the mean of "
          "the SI and DI relative errors against the experiment.")


def _num(value: Any) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _f(value: float, digits: int = 3, unit: str = "") -> str:
    return "—" if not math.isfinite(value) else f"{value:.{digits}g}{unit}"


def headline_numbers(run: RunData) -> dict[str, float]:
    """SI, DI (steady-window means), their std and the Eq. 67 error, as the panel shows."""
    res = run.results or {}
    avg = res.get("average", {})
    means, stds = avg.get("mean_of_indexes", {}), avg.get("std_of_indexes", {})
    exp = res.get("experiment", {})
    return {"SI": _num(means.get("SI")), "DI": _num(means.get("DI")),
            "SI_std": _num(stds.get("SI")), "DI_std": _num(stds.get("DI")),
            "error": _num(exp.get("relative_error")),
            "SI_exp": _num(exp.get("SI_exp")), "DI_exp": _num(exp.get("DI_exp"))}


def answer(page: Page, run: RunData) -> None:
    """The lead panel: indexes against the experiment, steadiness, run time and cost."""
    page.h(2, "The answer")
    if run.results is None:
        page.missing(f"No post-processing results yet: run `stirtank post {run.path}` (the "
                     "answer panel needs the indexes over the steady window).")
        _cost(page, run)
        return
    n = headline_numbers(run)
    exp = run.results.get("experiment", {})
    rpm = exp.get("rpm")
    thesis = rpm == DEFAULT_RPM
    header = ["", "simulated (mean ± std over the window)",
              f"experiment (ERT, {rpm} RPM)" if rpm else "experiment"]
    if thesis:
        header.append("thesis CFD-DEM (Table 9, 1C)")
    rows = []
    for key in ("SI", "DI"):
        row = [key, f"{_f(n[key], 3)} ± {_f(n[key + '_std'], 2)}", _f(n[key + "_exp"], 3)]
        rows.append(row + ([_f(THESIS_1C[key], 3)] if thesis else []))
    rows.append(["error (Eq. 67)", _f(n["error"], 3, " %"), "—"]
                + ([_f(THESIS_1C["error"], 3, " %")] if thesis else []))
    page.table(header, rows)
    if not exp:
        page.missing("No experiment at this impeller speed: the thesis measured 550 RPM "
                     "(and the speeds of its Fig. 7); the error cannot be given.")
    _steadiness(page, run.results["steady_state"])
    _cost(page, run)
    page.p(RANGES)


def _drift_text(value: Any) -> str:
    """A fitted change as a number, or why there is none (never inf or NaN on the page)."""
    v = _num(value)
    return f"{v:.3g}" if math.isfinite(v) else "not defined (a frame where the index is not)"


def _steadiness(page: Page, ss: Mapping[str, Any]) -> None:
    window = (f"t = {_num(ss.get('t_start')):.4g}–{_num(ss.get('t_end')):.4g} s "
              f"({ss.get('n_frames')} frames)")
    drift = ss.get("drift", {})
    moved = ", ".join(f"{k} {_drift_text(v)}" for k, v in drift.items())
    tol = _num(ss.get("drift_tol"))
    if ss.get("steady"):
        text = (f"Steady: the indexes stopped drifting over {window} (fitted change across "
                f"the window {moved}, each ≤ {tol:g}); the means above are over it.")
        cls = "steady"
    else:
        text = (f"NOT steady: the means above are over the last window, {window}, where the "
                f"indexes still drift (fitted change {moved}; steady needs ≤ {tol:g}). Run "
                "longer: raise schedule.end_time and `stirtank run --resume`.")
        cls = "unsteady"
    page.parts.append(f'<p class="{cls}"><b>{escape(text)}</b></p>')


def _cost(page: Page, run: RunData) -> None:
    rec = run.run or {}
    wall = _num(rec.get("wall_time_s"))
    flow = _num((rec.get("initial_flow") or {}).get("seconds"))
    solver = _num(rec.get("solver_wall_time_s"))
    core = _num(rec.get("core_seconds"))
    est = rec.get("estimate") or {}
    parts = [f"simulated {_f(_num(rec.get('simulated_time')), 4, ' s')} of "
             f"{_f(_num(rec.get('end_time')), 4, ' s')} ({rec.get('status', '?')}) on "
             f"{rec.get('n_procs', '?')} rank(s)",
             f"wall {duration_text(wall)} (initial flow {duration_text(flow)}, coupled solver "
             f"{duration_text(solver)})",
             f"{_f(core / 3600, 3)} core-hours"]
    if est:
        parts.append(f"estimated beforehand: wall {duration_text(_num(est.get('wall_s')))}, "
                     f"{_f(_num(est.get('core_hours')), 3)} core-hours")
    page.p("Run time and cost: " + "; ".join(parts) + ".")
