"""The thesis tank's liquid flow on its three meshes: power and pumping numbers, Eq. 66.

Why: the thesis judged its CFD-DEM on the grid-independent mesh (§4.3.2: coarse ~45k,
medium ~263k, fine ~468k cells; the medium one was accepted because its velocity NRMSD
against the fine one was under 2.5 % and its torque within 1.5 %). Our thesis run uses
the coarse mesh; this study says what that costs in the liquid flow the beads see,
before any bead: the steady MRF flow of the thesis preset (no particles) on each
``mesh_level``, its impeller torque, Np and Nq beside the published values, and the
Eq. 66 NRMSD of U_z and |U| of each mesh against the finest. Since the steady solve does
not settle on the finer meshes, each level's flow is also averaged in time from its steady
start (``flow_average``) and compared as the thesis did: U_z along the line 0.025 m below
the impeller, and the torque. In the whole-liquid comparison every cell centre of the
coarser mesh takes the finest mesh's value of its nearest cell centre (the fine cells are
2.3x smaller than the coarse ones, so the nearest-centre error is far below the
differences judged).
"""

from __future__ import annotations

import io
import json
import time
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from stirtank_orchestrator.case.cost import pressure_solves
from stirtank_orchestrator.case.impeller_numbers import _cell_data, impeller_numbers
from stirtank_orchestrator.case.liquid_flow import INIT_DIR, develop_flow
from stirtank_orchestrator.case.openfoam_files import STEADY_DIV_U
from stirtank_orchestrator.case.writer import write_case
from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.ert.readers import latest_foam_time_name, read_foam_field
from stirtank_orchestrator.exit_status import BadInput, ExitStatus
from stirtank_orchestrator.runner.local import ToolError
from stirtank_orchestrator.runner.signals import Interrupted
from stirtank_orchestrator.stability.flow_average import (
    AVERAGE_TIME,
    average_flow,
    line_below_impeller,
    mean_velocity,
    min_cell_size,
    step_for,
)
from stirtank_orchestrator.stability.interval import NRMSD_LIMIT, TORQUE_LIMIT, nrmsd
from stirtank_orchestrator.stability.scene import _merge

LEVELS = ("coarse", "medium", "fine")
#: SIMPLE iterations per mesh: the residuals must fall 3 orders (issue 12) and the
#: torque settle over the last 20 %
ITERATIONS = 2000


def level_spec(level: str, iterations: int = ITERATIONS) -> CaseSpec:
    """The thesis preset, no particles, its liquid flow solved steady on ``level``."""
    data = _merge(preset_data("thesis-550rpm"), {
        "particles": {"count": 0, "weight_fraction": None},
        "schedule": {"initial_flow": "steady", "steady_iterations": iterations},
        "numerics": {"mesh_level": level, "mesh_size": None},
    })
    data["name"] = f"thesis-flow-{level}"
    return CaseSpec.model_validate(data)


def _latest(folder: Path) -> str:
    return latest_foam_time_name(folder, "U", ToolError(
        f"{folder}: the level's flow wrote no time folder"))


def solve_level(work: Path, level: str, n_procs: int, iterations: int) -> dict[str, object]:
    """Write, mesh and solve one level; its record and (cell centres, U)."""
    spec = level_spec(level, iterations)
    case = work / level
    t0 = time.perf_counter()
    with redirect_stdout(io.StringIO()):
        write_case(case, spec, n_procs)
    mesh_s = time.perf_counter() - t0
    lines: list[str] = []
    init = case / INIT_DIR
    try:
        record = develop_flow(case, spec, n_procs, lines.append)
        last = _latest(init)
    except ToolError as err:  # a flow short of the check is still measured, and says so
        last = _latest(init)
        numbers = impeller_numbers(init, last, spec, steady=True)
        record = {"method": "steady", "failed": str(err), "converged": False,
                  "check": {"residual_drop": {}},
                  "impeller": numbers.to_dict() if numbers else {}}
    centres, volumes = _cell_data(init, last)
    u = read_foam_field(init / last / "U").reshape(-1, 3)
    np.save(work / f"{level}-C.npy", centres)
    np.save(work / f"{level}-U.npy", u)
    return {"level": level, "cells": len(centres), "mesh_seconds": round(mesh_s, 1),
            "div_u": STEADY_DIV_U, "h_min": min_cell_size(volumes), "initial_flow": record,
            "log": lines}


def h_min_of(work: Path, row: dict[str, object]) -> float:
    """The level's smallest cell (an earlier record without it: from its volumes)."""
    if "h_min" in row:
        return float(row["h_min"])  # type: ignore[arg-type]
    init = work / str(row["level"]) / INIT_DIR
    return min_cell_size(read_foam_field(init / _latest(init) / "V"))


def average_level(work: Path, row: dict[str, object], h_min_base: float, n_procs: int,
                  average_time: float) -> dict[str, object]:
    """The level's flow averaged in time from its steady start (flow_average): its
    record, with the mean velocity saved beside the snapshot's."""
    level = str(row["level"])
    spec = level_spec(level)
    case = work / level
    init = case / INIT_DIR
    dt = step_for(h_min_of(work, row), h_min_base)
    record = average_flow(case, spec, init / _latest(init), n_procs, dt, average_time)
    np.save(work / f"{level}-Umean.npy", mean_velocity(record))
    n, d = spec.impeller.rpm / 60.0, spec.impeller.diameter  # type: ignore[union-attr]
    record["power_number"] = 2 * np.pi * n * record["torque"] / (
        spec.fluid.density * n**3 * d**5)
    # how the transient solved it (the preset's PIMPLE settings at the time)
    record["pressure_solves_per_outer"] = pressure_solves(spec.numerics)
    record["n_outer_correctors"] = spec.numerics.n_outer_correctors
    return record


def compare_to(ref_centres: np.ndarray, ref_u: np.ndarray, centres: np.ndarray,
               u: np.ndarray) -> dict[str, float]:
    """Eq. 66 NRMSD of U_z and |U| on ``centres``, the reference taken at the nearest of
    its own cell centres."""
    _, nearest = cKDTree(ref_centres).query(centres)
    ref = ref_u[nearest]
    return {"nrmsd_Uz": nrmsd(u[:, 2], ref[:, 2]),
            "nrmsd_U": nrmsd(np.linalg.norm(u, axis=1), np.linalg.norm(ref, axis=1))}


def line_nrmsd(spec: CaseSpec, ref_c: np.ndarray, ref_u: np.ndarray, centres: np.ndarray,
               u: np.ndarray) -> float:
    """The thesis's own Eq. 66: the axial velocity along the line below the impeller,
    each mesh's value at its cell centre nearest each point of the line."""
    line = line_below_impeller(spec)
    _, mine = cKDTree(centres).query(line)
    _, ref = cKDTree(ref_c).query(line)
    return nrmsd(u[mine, 2], ref_u[ref, 2])


def study(work: Path, n_procs: int = 2, levels: tuple[str, ...] = LEVELS,
          iterations: int = ITERATIONS,
          average_time: float | None = AVERAGE_TIME) -> dict[str, object]:
    """Every level, then each against the finest (Eq. 66, torque): the steady snapshots,
    and (``average_time`` s, None: not) the flows averaged in time from them."""
    work.mkdir(parents=True, exist_ok=True)
    rows = {}
    for level in levels:
        done = work / f"{level}.json"
        if done.is_file():  # a study stopped part-way picks up where it was
            earlier = json.loads(done.read_text())
            if earlier.get("div_u") == STEADY_DIV_U:  # levels compared share one scheme
                rows[level] = earlier
        if level not in rows:
            rows[level] = solve_level(work, level, n_procs, iterations)
            done.write_text(json.dumps(rows[level], indent=2))
        kept = rows[level].get("average") or {}
        if average_time is not None and (kept.get("average_s") != average_time
                                         or not (work / f"{level}-Umean.npy").is_file()):
            h_base = h_min_of(work, rows[levels[0]])
            rows[level]["average"] = average_level(work, rows[level], h_base, n_procs,
                                                   average_time)
            done.write_text(json.dumps(rows[level], indent=2))
    finest = levels[-1]
    ref_c, ref_u = np.load(work / f"{finest}-C.npy"), np.load(work / f"{finest}-U.npy")
    ref_torque = rows[finest]["initial_flow"]["impeller"]["torque"]
    against = {}
    for level in levels[:-1]:
        centres, u = np.load(work / f"{level}-C.npy"), np.load(work / f"{level}-U.npy")
        diff = compare_to(ref_c, ref_u, centres, u)
        # the thesis's own line (U_z 0.025 m below the impeller) on the snapshots too
        diff["line_Uz"] = line_nrmsd(level_spec(level), ref_c, ref_u, centres, u)
        diff["torque"] = abs(rows[level]["initial_flow"]["impeller"]["torque"] / ref_torque - 1)
        diff["within"] = (diff["nrmsd_Uz"] <= NRMSD_LIMIT and diff["nrmsd_U"] <= NRMSD_LIMIT
                          and diff["torque"] <= TORQUE_LIMIT)
        if average_time is not None:  # the flows averaged in time, as the thesis did
            mean_ref = np.load(work / f"{finest}-Umean.npy")
            mean = np.load(work / f"{level}-Umean.npy")
            avg = compare_to(ref_c, mean_ref, centres, mean)
            avg["line_Uz"] = line_nrmsd(level_spec(level), ref_c, mean_ref, centres, mean)
            avg["torque"] = abs(rows[level]["average"]["torque"]
                                / rows[finest]["average"]["torque"] - 1)
            avg["within"] = (avg["line_Uz"] <= NRMSD_LIMIT and avg["torque"] <= TORQUE_LIMIT)
            diff["time_averaged"] = avg
        against[level] = diff
    table = {level: {"cells": r["cells"],
                     "power_number": r["initial_flow"]["impeller"]["power_number"],
                     "pumping_number": r["initial_flow"]["impeller"]["pumping_number"],
                     "torque": r["initial_flow"]["impeller"]["torque"],
                     "torque_drift": r["initial_flow"]["impeller"]["torque_drift"],
                     "residual_drop": r["initial_flow"]["check"]["residual_drop"],
                     "converged": r["initial_flow"].get("converged"),
                     "div_u": r["div_u"],
                     "solve_seconds": r["initial_flow"].get("seconds"),
                     "failed": r["initial_flow"].get("failed"),
                     "time_averaged": {k: r["average"][k] for k in
                                       ("dt", "average_s", "torque", "torque_spread",
                                        "power_number", "seconds")}
                     | {k: r["average"].get(k) for k in ("n_outer_correctors",
                                                           "pressure_solves_per_outer")}
                     if r.get("average") else None}
             for level, r in rows.items()}
    return {"levels": table, f"against_{finest}": against, "n_procs": n_procs,
            "iterations": iterations,
            "limits": {"nrmsd": NRMSD_LIMIT, "torque": TORQUE_LIMIT, "source": "thesis §4.3.2"},
            "published": rows[levels[0]]["initial_flow"]["impeller"]["published"]}


def average_time_of(arg: str | None) -> float | None:
    """The study's averaging time from its command line: absent, the default; ``none``,
    the steady snapshots alone (a level's average is 1-2 h on the finer meshes)."""
    if arg is None:
        return AVERAGE_TIME
    if arg.lower() == "none":
        return None
    try:
        value = float(arg)
    except ValueError:
        value = -1.0
    if not value > 0:
        raise BadInput(f"AVERAGE_S = {arg!r}: a time in seconds > 0, or none")
    return value


def main(argv: list[str]) -> int:
    """``python -m stirtank_orchestrator.stability.mesh_independence WORK [OUT.json
    [AVERAGE_S | none]]``: 0 with the study's table, 2 for a bad AVERAGE_S, 4 when a stop
    signal ended it (the average in progress checkpointed; the same command goes on)."""
    work_dir = Path(argv[0])
    try:
        average_time = average_time_of(argv[2] if len(argv) > 2 else None)
    except BadInput as err:
        print(err)
        return int(ExitStatus.BAD_INPUT)
    try:
        result = study(work_dir, average_time=average_time)
    except Interrupted as stop:
        print(f"{stop}; the levels done are kept in {work_dir}")
        return int(ExitStatus.CHECKPOINTED)
    text = json.dumps(result, indent=2)
    print(text)
    if len(argv) > 1:
        Path(argv[1]).write_text(text + "\n")
    return int(ExitStatus.DONE)


if __name__ == "__main__":
    import sys

    sys.exit(main(sys.argv[1:]))
