"""The small, committable record of a study run: what ran, what it cost, what it gave.

Why its own file: a thesis-scale run leaves gigabytes of fields and dumps that never go in
the repository; ``validation/<case>/summary.json`` (+ ``summary.md``) is what stands
beside the thesis's figures: simulated time with beads, numerics, lost beads, the
time-averaged SI and DI with their Eq. 67 error against the experiment and the thesis's
own CFD-DEM, the impeller's power and pumping numbers, and wall time per phase.
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case.run_record import read_run
from stirtank_orchestrator.case_model import load, plan
from stirtank_orchestrator.contracts import (
    CASE_FILE,
    FLOOR_FILE,
    REPORT_DIR,
    RESULTS_FILE,
    RUN_FILE,
)
from stirtank_orchestrator.ert.experiment import DEFAULT_RPM, thesis_data
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.runner.progress import COUPLING_PHASES, read_coupling_log


def _num(x: Any) -> float | None:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def coupled_record(case: Path, since: float | None = None) -> dict[str, Any]:
    """From coupling.dat: time with beads, lost beads, Courant, wall seconds per phase.
    ``since``: only the steps after that time (a forked member's own, not its parent's)."""
    rows = read_coupling_log(case / "postProcessing" / "coupling.dat")
    if since is not None:
        rows = [r for r in rows if r["time"] > since + 1e-9]
    if not rows:
        return {"coupled_steps": 0}
    with_beads = [r for r in rows if r.get("nParticles", 0) > 0]
    first = with_beads[0]["time"] if with_beads else rows[-1]["time"]
    phases = {name: sum(r.get(col, 0.0) for r in rows) for col, name in COUPLING_PHASES.items()}
    return {
        "coupled_steps": len(rows),
        "first_bead_time": first,
        "end_time_reached": rows[-1]["time"],
        "coupled_time": rows[-1]["time"] - first if with_beads else 0.0,
        "particles_final": int(rows[-1]["nParticles"]),
        "lost_particles": int(max(r.get("nLost", 0) for r in rows)),
        "max_courant": max(r.get("courant", 0.0) for r in rows),
        "min_raw_voidfraction": min(r.get("minVoidfractionRaw", 1.0) for r in rows),
        "phase_wall_time_s": phases,
        "coupling_share_of_dem": (
            (phases["locate"] + phases["void_fraction"] + phases["forces"]
             + phases["exchange"]) / phases["dem"] if phases["dem"] > 0 else None),
    }


def results_record(case: Path) -> dict[str, Any]:
    """From post/results.h5: the steady window's SI, DI and errors (empty if not posted)."""
    h5 = case / RESULTS_FILE
    if not h5.is_file():
        return {}
    from stirtank_orchestrator.ert.store import read_results

    res = read_results(h5)
    avg, ss = res["average"], res["steady_state"]
    out: dict[str, Any] = {
        "SI": _num(avg["mean_of_indexes"]["SI"]), "DI": _num(avg["mean_of_indexes"]["DI"]),
        "SI_std": _num(avg["std_of_indexes"]["SI"]), "DI_std": _num(avg["std_of_indexes"]["DI"]),
        "steady": bool(ss["steady"]), "steady_window_s": [_num(ss["t_start"]),
                                                         _num(ss["t_end"])],
        "frames_averaged": int(ss["n_frames"]),
        "X_t": _num(res["X_t"]["value"]),
    }
    u = res.get("uncertainty")
    if u:  # the means' 95 % half-widths, the frames' correlation counted
        for k in ("SI", "DI"):
            out[f"{k}_half_width_95"] = _num(u[k]["half_width"])
            out[f"{k}_n_eff"] = _num(u[k]["n_eff"])
        out["mser_start_time"] = _num(u["mser_start_time"])
    exp = res.get("experiment")
    if exp:
        out["relative_error_eq67_percent"] = _num(exp["relative_error"])
        out["experiment"] = {"rpm": int(exp["rpm"]), "SI": _num(exp["SI_exp"]),
                             "DI": _num(exp["DI_exp"])}
    return out


def _floor(case: Path) -> dict[str, Any] | None:
    """The run's cost floor (``cost.floor``: DEM alone, CFD alone), if it was measured."""
    path = case / FLOOR_FILE
    return json.loads(path.read_text()) if path.is_file() else None


def validation_summary(case: Path) -> dict[str, Any]:
    """Everything the summary holds, from the case's own files."""
    spec = load(case / CASE_FILE)
    run = read_run(case)
    flow = run.get("initial_flow") if isinstance(run.get("initial_flow"), dict) else {}
    numbers = flow.get("impeller") or {}
    forked = run.get("forked_from") if isinstance(run.get("forked_from"), dict) else None
    t_fork = _num(forked.get("time")) if forked else None
    coupled = coupled_record(case, since=t_fork)
    thesis = thesis_data()["base_case_1C"]
    summary: dict[str, Any] = {
        "case": spec.name,
        "status": run.get("status"),
        "n_procs": run.get("n_procs"),
        "cfd_dt": spec.numerics.cfd_dt,
        "dem_dt": plan(spec).dem_dt,  # also when given as a Rayleigh fraction
        "n_outer_correctors": spec.numerics.n_outer_correctors,
        "particles_planned": plan(spec).n_particles,  # also from a weight fraction
        **coupled,
        "initial_flow": {"method": flow.get("method"), "seconds": _num(flow.get("seconds")),
                         "converged": flow.get("converged"), "why": flow.get("why"),
                         **{k: flow[k] for k in ("reused_from", "donor_seconds") if k in flow}},
        "power_number": _num(numbers.get("power_number")),
        "pumping_number": _num(numbers.get("pumping_number")),
        "impeller": numbers,
        "wall_time_s": {"initial_flow": _num(flow.get("seconds")),
                        "coupled_solver": _num(run.get("solver_wall_time_s")),
                        "total": _num(run.get("wall_time_s"))},
        "core_seconds": _num(run.get("core_seconds")),
        **results_record(case),
        "floor": _floor(case),
        "start": ({"from": "fork", **forked} if forked else {"from": "rest"}),
        "thesis_1C": {"SI": thesis["SI"], "DI": thesis["DI"],
                      "relative_error_eq67_percent": thesis["relative_error"]},
    }
    stop = case / "stop.json"
    if stop.is_file():
        summary["stop_rule"] = json.loads(stop.read_text())
    summary["wall_time_split_s"] = _wall_split(summary, t_fork)
    return summary


def _wall_split(summary: dict[str, Any], t_fork: float | None) -> dict[str, float] | None:
    """The coupled solver's wall time split at the averaging window's start, in proportion
    to simulated time (a step costs about the same throughout a suspension); the initial
    flow counts as transient."""
    solver = summary["wall_time_s"]["coupled_solver"]
    window = summary.get("steady_window_s") or [None, None]
    start = t_fork if t_fork is not None else 0.0
    end = summary.get("end_time_reached")
    if solver is None or window[0] is None or end is None or end <= start:
        return None
    share = min(1.0, max(0.0, (window[0] - start) / (end - start)))
    flow = summary["wall_time_s"]["initial_flow"] or 0.0
    return {"transient": flow + solver * share, "averaging": solver * (1.0 - share)}


def _fmt(v: Any) -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "–".join(_fmt(x) for x in v) + " s"
    return str(v)


def _floor_line(f: dict[str, Any] | None) -> str:
    if not f:
        return "Cost floor (DEM alone, CFD alone): not measured (`stirtank bench floor CASE`)."
    return (f"Cost floor over {f['coupling_steps']} coupling steps after t = "
            f"{f['checkpoint']:g} s at np {f['n_procs']} (s per step): coupled "
            f"{f['coupled_s_per_step']:.3g}, LIGGGHTS alone "
            f"{f['dem_alone']['s_per_coupling_step']:.3g}, CFD alone "
            f"{f['cfd_alone_s_per_step']:.3g}: coupled / floor {f['coupled_over_floor']:.2f} "
            f"(goal <= {f['goal']:g}: {'met' if f['met'] else 'not met'}).")


def _pm(half_width: float | None) -> str:
    """' ± h' for a recorded 95 % half-width, else nothing."""
    return "" if half_width is None else f" ± {_fmt(half_width)}"


def summary_markdown(s: dict[str, Any]) -> str:
    """The same record for people: the answer first, then cost, then the flow."""
    exp = s.get("experiment", {})
    t = s["thesis_1C"]
    lines = [
        f"# {s['case']}: validation summary", "",
        f"Status: **{s.get('status')}**; {_fmt(s.get('coupled_time'))} s simulated with beads "
        f"({s.get('coupled_steps')} coupling steps of {s['cfd_dt']:g} s, "
        f"{s.get('particles_final')} beads, {s.get('lost_particles')} lost).", "",
        "| | SI (± 95 % half-width) | DI (± 95 % half-width) | Eq. 67 error |",
        "|---|---|---|---|",
        f"| this run (window {_fmt(s.get('steady_window_s'))}, steady: {s.get('steady')}) | "
        f"{_fmt(s.get('SI'))}{_pm(s.get('SI_half_width_95'))} | "
        f"{_fmt(s.get('DI'))}{_pm(s.get('DI_half_width_95'))} | "
        f"{_fmt(s.get('relative_error_eq67_percent'))} % |",
        f"| experiment (ERT, {exp.get('rpm', DEFAULT_RPM)} RPM) | {_fmt(exp.get('SI'))} | "
        f"{_fmt(exp.get('DI'))} | — |",
        f"| thesis CFD-DEM, case 1C | {t['SI']} | {t['DI']} | "
        f"{t['relative_error_eq67_percent']} % |", "",
        "Wall time per phase (s): " + ", ".join(
            f"{k} {_fmt(v)}" for k, v in s["wall_time_s"].items())
        + "; coupled step split (s, summed): " + ", ".join(
            f"{k} {_fmt(v)}" for k, v in s.get("phase_wall_time_s", {}).items()), "",
        _floor_line(s.get("floor")), "",
        _start_line(s), "",
        f"Impeller before the beads: Np {_fmt(s.get('power_number'))}, "
        f"Nq {_fmt(s.get('pumping_number'))} (published "
        f"{s['impeller'].get('published', {}).get('power_number', '—')}, "
        f"{s['impeller'].get('published', {}).get('pumping_number', '—')}); liquid flow "
        f"converged: {s['initial_flow'].get('converged')} {s['initial_flow'].get('why') or ''}",
        "",
    ]
    return "\n".join(lines)


def _write_series(case: Path, out: Path) -> None:
    """indexes.csv (every frame's indexes) and rings.csv (the window's mean solids
    fraction per plane and ring): the numbers behind the plots, small enough to commit."""
    h5 = case / RESULTS_FILE
    if not h5.is_file():
        return
    from stirtank_orchestrator.ert.store import read_results

    res = read_results(h5)
    frames = res["frames"]
    names = sorted(frames["indexes"])
    lines = ["time_s," + ",".join(names) + ",n_particles"]
    for i, t in enumerate(frames["time"]):
        values = ",".join(f"{float(frames['indexes'][k][i]):.6g}" for k in names)
        lines.append(f"{float(t):.6g},{values},{int(frames['n_particles'][i])}")
    (out / "indexes.csv").write_text("\n".join(lines) + "\n")
    x = res["average"]["X_mean"]
    rows = ["plane,ring,X_mean"] + [f"{p + 1},{r + 1},{float(x[p][r]):.6g}"
                                    for p in range(len(x)) for r in range(len(x[p]))]
    (out / "rings.csv").write_text("\n".join(rows) + "\n")


def _start_line(s: dict[str, Any]) -> str:
    start = s.get("start") or {}
    if start.get("from") != "fork":
        line = "Started from rest (the whole schedule)."
    else:
        changes = ", ".join(f"{k} {v[0]} → {v[1]}" for k, v in
                            (start.get("changes") or {}).items()) or "none"
        line = (f"Forked from {start.get('parent_case')} at t = {start.get('time')} s "
                f"(changes: {changes}).")
    stop = s.get("stop_rule")
    if stop:
        line += f" Stop rule: {stop.get('reason')} after {len(stop.get('judgements', []))} " \
                "judgement(s)."
    split = s.get("wall_time_split_s")
    if split:
        line += (f" Wall time: transient {_fmt(split['transient'])} s, averaging "
                 f"{_fmt(split['averaging'])} s.")
    return line


def portable(value: Any, inside: Path) -> Any:
    """A record to commit names the runs it came from (a fork's parent, a flow donor) by
    their folder name when they lie outside ``inside``: a clone has no such path."""
    if isinstance(value, dict):
        return {k: portable(v, inside) for k, v in value.items()}
    if isinstance(value, list):
        return [portable(v, inside) for v in value]
    if isinstance(value, str) and value.startswith("/") and "\n" not in value:
        path = Path(value)
        if not path.is_relative_to(inside):
            return path.name
    return value


def write_validation(case: Path, out: Path, overwrite: bool = False) -> Path:
    """summary.json, summary.md and the report's PNGs into ``out`` (the report drawn
    first where the case has none); paths outside the folder the record goes into (its
    repository) are given by their last part."""
    target = out / "summary.json"
    if target.exists() and not overwrite:
        raise BadInput(f"{target} exists; pass --overwrite to replace it")
    if not (case / RUN_FILE).is_file():
        raise BadInput(f"{case}: no {RUN_FILE}, the case has not run; a summary of it would "
                       f"hold no result. hint: stirtank run {case}, then post and report")
    summary = portable(validation_summary(case), _repository_of(out))
    out.mkdir(parents=True, exist_ok=True)
    tmp = out / "summary.json.tmp"
    tmp.write_text(json.dumps(summary, indent=2, default=str) + "\n")
    tmp.replace(target)
    (out / "summary.md").write_text(summary_markdown(summary))
    _write_series(case, out)
    report = case / REPORT_DIR
    if not (report.is_dir() and any(report.glob("*.png"))):
        # a sweep member is posted by its stop rule, never reported: the record's index
        # and ring figures come from a report drawn now (no 3-D renderings: kept small)
        from stirtank_orchestrator.report.build import build_report

        build_report(case, render=False)
    for png in sorted(report.glob("*.png")):
        shutil.copy2(png, out / png.name)
    return target


def _repository_of(folder: Path) -> Path:
    """The git work tree ``folder`` is in (where a record is committed), else itself."""
    for parent in [folder.resolve(), *folder.resolve().parents]:
        if (parent / ".git").exists():
            return parent
    return folder.resolve()
