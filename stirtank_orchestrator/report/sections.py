"""Report sections of one run. Each says plainly what is missing instead of failing."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from stirtank_orchestrator.ert.experiment import DEFAULT_RPM, experiment_reference
from stirtank_orchestrator.indexes import INDEX_NAMES
from stirtank_orchestrator.report import figures
from stirtank_orchestrator.report.html import Page
from stirtank_orchestrator.report.inputs import RunData
from stirtank_orchestrator.report.table9 import fmt

RUN_KEYS = (
    ("status", "status"), ("n_procs", "MPI ranks"), ("end_time", "planned end time (s)"),
    ("simulated_time", "simulated time reached (s)"), ("wall_time_s", "wall time (s)"),
    ("core_seconds", "core-seconds"), ("solver_wall_time_s", "solver wall time (s)"),
    ("particles_final", "particles at the end"), ("lost_particles_max", "most particles lost"),
    ("max_courant", "max Courant"), ("resumed_from", "resumed from (s)"), ("error", "error"),
)


def as_text(v: Any) -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, Mapping):
        return ", ".join(f"{k} = {as_text(x)}" for k, x in v.items())
    return str(v)


#: initial-flow record key -> (label, unit)
FLOW_KEYS = (("method", "method", ""), ("seconds", "wall time", "s"),
             ("final_time", "developed to", "s or iterations"),
             ("converged", "converged", ""), ("why", "not converged because", ""),
             ("reused_from", "taken from the case (--flow-from)", ""),
             ("donor_seconds", "its wall time there", "s"))


def _unit(section: str, key: str) -> str:
    """The unit the case file's field carries (``stirtank init`` writes the same)."""
    from stirtank_orchestrator.case_model.model import CaseSpec

    info = CaseSpec.model_fields.get(section)
    model = getattr(info, "annotation", None)
    for arg in getattr(model, "__args__", ()) or (model,):
        fields = getattr(arg, "model_fields", None)
        if fields and key in fields:
            extra = fields[key].json_schema_extra
            return str(extra.get("unit", "")) if isinstance(extra, dict) else ""
    return ""


def summary(page: Page, run: RunData) -> None:
    """Case summary as a table with units: the run record, the initial flow, the case."""
    page.h(3, f"Case summary: {run.name}")
    rows: list[list[str]] = []
    if run.settings:
        rows += [[f"sweep setting {k}", as_text(v), _unit(*k.split(".", 1))]
                 for k, v in run.settings.items() if "." in k]
    if run.run is not None:
        rows += [[label, as_text(run.run[k]), ""] for k, label in RUN_KEYS if k in run.run]
        flow = run.run.get("initial_flow")
        if isinstance(flow, Mapping):
            rows += [[f"initial flow: {label}", as_text(flow[k]), unit]
                     for k, label, unit in FLOW_KEYS if flow.get(k) not in (None, "")]
    if rows:
        page.table(["item", "value", "unit"], rows)
    case_rows: list[list[str]] = []
    if run.case is not None:
        for table in ("tank", "impeller", "particles", "fluid", "models", "numerics",
                      "schedule"):
            section = run.case.get(table)
            if isinstance(section, Mapping):
                case_rows += [[f"{table}.{k}", as_text(v), _unit(table, k)]
                              for k, v in section.items()]
    if case_rows:  # every key of the case file: folded, the run's record stays in view
        page.folded_table(f"The case file: {len(case_rows)} keys (click to open)",
                          ["key", "value", "unit"], case_rows)
    page.items(run.problems)


def impeller(page: Page, run: RunData) -> None:
    """The developed liquid flow against the literature: power and pumping numbers."""
    flow = run.run.get("initial_flow") if run.run else None
    numbers = flow.get("impeller") if isinstance(flow, Mapping) else None
    if not isinstance(numbers, Mapping):
        return
    page.h(3, "Liquid flow before the beads: impeller")
    pub = numbers.get("published", {})
    page.table(["quantity", "simulated", "published"], [
        ["power number Np = 2πNM/(ρN³D⁵)", as_text(numbers.get("power_number")),
         as_text(pub.get("power_number"))],
        ["pumping number Nq = Q/(ND³)", as_text(numbers.get("pumping_number")),
         as_text(pub.get("pumping_number"))],
        ["torque M (N m)", as_text(numbers.get("torque")), "—"],
        ["torque drift over " + str(numbers.get("window")),
         f"{float(numbers.get('torque_drift', math.nan)):.2%}", "≤ 1 % (steady)"],
        ["converged", "yes" if flow.get("converged") else f"no: {flow.get('why')}", "—"],
    ])
    page.items([f"published values: {pub.get('source', '?')}"])


def _experiment(run: RunData) -> dict[str, float] | None:
    rpm = run.value("impeller.rpm")
    try:
        return experiment_reference(int(round(float(rpm))) if rpm is not None else DEFAULT_RPM)
    except ValueError:
        return None


def time_series(page: Page, run: RunData, out: Path, tag: str) -> None:
    page.h(3, "SI and DI against time, steady window")
    res = run.results
    if res is None:
        page.missing(f"No post-processing results: run `stirtank post {run.path}` first.")
        return
    ss = res["steady_state"]
    exp = _experiment(run)
    png = figures.timeseries(res, out / f"{tag}timeseries.png", exp)
    state = "steady" if ss["steady"] else "NOT steady (last window shown)"
    page.figure(png, f"{run.name}: SI and DI per frame; {state} from t = {ss['t_start']:.4g} s "
                f"to {ss['t_end']:.4g} s ({ss['n_frames']} frames; drift test over "
                f"{ss['n_window']} frames ≤ {ss['drift_tol']:g})")


def ring_profiles(page: Page, run: RunData, out: Path, tag: str,
                  experiment_rings: np.ndarray | None) -> None:
    page.h(3, "Ring concentrations per plane (Fig. 14b style)")
    if run.results is None:
        page.missing(f"No results: run `stirtank post {run.path}` first.")
        return
    xm = np.asarray(run.results["average"]["X_mean"])
    if experiment_rings is not None and experiment_rings.shape != xm.shape:
        page.missing(f"experiment rings have shape {experiment_rings.shape}, the run "
                     f"{xm.shape}: not drawn")
        experiment_rings = None
    png = figures.rings(run.results, out / f"{tag}rings.png", experiment_rings)
    page.figure(png, "Time-averaged X_{R,P}/X_t per ring, Plane 1 at the top"
                + (", against the experiment's zone means" if experiment_rings is not None
                   else ""))
    if experiment_rings is None:
        page.missing("No experimental ring concentrations: the thesis gives Fig. 14b only as "
                     "an image, so none are packaged; pass tomograms with "
                     "`stirtank report --experiment FILE.csv` (format in docs/ert.md).")


def index_table(page: Page, run: RunData, out: Path, tag: str) -> None:
    page.h(3, "All indexes with their frame scatter")
    res = run.results
    if res is None:
        page.missing(f"No results: run `stirtank post {run.path}` first.")
        return
    avg = res["average"]
    v = res.get("virtual_ert")
    rows = []
    for k in INDEX_NAMES:
        row = [k, fmt(avg["mean_of_indexes"][k], 4), fmt(avg["std_of_indexes"][k], 4),
               fmt(avg["index_of_mean"][k], 4)]
        row.append(fmt(v["mean_of_indexes"][k], 4) if v and k in v["mean_of_indexes"] else "—")
        rows.append(row)
    page.table(["index", "mean of frames", "std", "index of mean", "virtual ERT mean"], rows)
    png = figures.index_scatter(res, out / f"{tag}indexes.png")
    page.figure(png, f"Per-frame indexes over the {avg['n_frames']}-frame window, mean ± std")


def ert_images(page: Page, run: RunData, out: Path, tag: str) -> None:
    page.h(3, "Virtual ERT beside the ideal rings")
    res = run.results
    if res is None or "virtual_ert" not in res:
        page.missing("No virtual-ERT tomograms: run `stirtank post` without --no-virtual-ert."
                     if res is not None else f"No results: run `stirtank post {run.path}`.")
        return
    from stirtank_orchestrator.ert.layout import ErtLayout
    from stirtank_orchestrator.ert.tomogram import pixel_grid, zone_of_pixels

    layout = ErtLayout.from_mapping(res["layout"])
    tomo = np.asarray(res["virtual_ert"]["tomograms"], dtype=float)
    grid = pixel_grid(layout.tank_radius, int(round(math.sqrt(tomo.shape[2] * 4 / math.pi))))
    if grid.n_inside != tomo.shape[2]:
        page.missing(f"tomograms hold {tomo.shape[2]} pixels per plane; no square grid fits")
        return
    ss = res["steady_state"]
    virtual = grid.to_image(tomo[int(ss["start"]):int(ss["stop"])].mean(axis=0))
    zones = zone_of_pixels(grid, layout)
    ideal = grid.to_image(np.asarray(res["average"]["X_mean"])[:, zones])
    png = figures.ert_images(ideal, virtual, float(res["X_t"]["value"]),
                             out / f"{tag}ert.png")
    page.figure(png, "Left: time-averaged ring concentrations painted on the tomogram grid; "
                "right: the virtual ERT's back-projected tomogram (same window, X/X_t)")


def snapshots(page: Page, run: RunData, out: Path, tag: str) -> None:
    from stirtank_orchestrator.report.render3d import render_snapshots

    page.h(3, "Particle snapshot and flow-field slice (pyvista, off-screen)")
    shots = render_snapshots(run.path, out)
    speeds = shots.get("flow_range")
    flow = "Vertical slice of |U| through the tank axis, latest time" + (
        f": |U| from {speeds[0]:.4g} to {speeds[1]:.4g} m/s" if speeds else "")
    for key, caption in (("particles", "Particles of the last dump, coloured by height"),
                         ("flow", flow)):
        got = shots[key]
        if isinstance(got, Path):
            final = got.with_name(f"{tag}{got.name}")
            got.replace(final)
            page.figure(final, caption)
        else:
            page.missing(f"{caption}: {got}")
