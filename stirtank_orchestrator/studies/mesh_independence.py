"""The thesis tank's liquid flow on its three meshes: power and pumping numbers, Eq. 66.

Why: the thesis judged its CFD-DEM on the grid-independent mesh (§4.3.2: coarse ~45k,
medium ~263k, fine ~468k cells; the medium one was accepted because its velocity NRMSD
against the fine one was under 2.5 % and its torque within 1.5 %). Our thesis run uses
the coarse mesh; this study says what that costs in the liquid flow the beads see,
before any bead: the steady MRF flow of the thesis preset (no particles) on each
``mesh_level``, its impeller torque, Np and Nq beside the published values, and the
Eq. 66 NRMSD of U_z and |U| of each mesh against the finest. Since the steady solve does
not settle on the finer meshes, each level's flow is also averaged in time from its steady
start and compared as the thesis did (``averaged_levels``). In the whole-liquid comparison
of the snapshots every cell centre of the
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

from stirtank_orchestrator.case.openfoam_files import STEADY_DIV_U
from stirtank_orchestrator.case.writer import write_case
from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.ert.readers import latest_foam_time_name, read_foam_field
from stirtank_orchestrator.flow.impeller_numbers import _cell_data, impeller_numbers
from stirtank_orchestrator.flow.spinup import INIT_DIR, develop_flow
from stirtank_orchestrator.flow.time_average import line_below_impeller, min_cell_size
from stirtank_orchestrator.runner.local import ToolError
from stirtank_orchestrator.stability.scene import _merge
from stirtank_orchestrator.studies.interval import NRMSD_LIMIT, TORQUE_LIMIT, nrmsd

LEVELS = ("coarse", "medium", "fine")
#: SIMPLE iterations per mesh: the residuals must fall 3 orders (the convergence check) and the
#: torque settle over the last 20 %
ITERATIONS = 2000


def level_spec(level: str, iterations: int = ITERATIONS) -> CaseSpec:
    """The thesis preset, no particles, its liquid flow solved steady on ``level``; each
    step of a transient average solved to the absolute tolerance whatever the preset
    allows its last solves (the study judges the mesh, and its kept records were made so)."""
    data = _merge(preset_data("thesis-550rpm"), {
        "particles": {"count": 0, "weight_fraction": None},
        "schedule": {"initial_flow": "steady", "steady_iterations": iterations},
        "numerics": {"mesh_level": level, "mesh_size": None, "final_p_rel_tol": 0.0,
                     "final_u_rel_tol": 0.0},
    })
    data["name"] = f"thesis-flow-{level}"
    return CaseSpec.model_validate(data)


def latest_time(folder: Path) -> str:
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
        last = latest_time(init)
    except ToolError as err:  # a flow short of the check is still measured, and says so
        last = latest_time(init)
        numbers = impeller_numbers(init, last, spec, steady=True)
        record = {"method": "steady", "failed": str(err), "converged": False,
                  "check": {"residual_drop": {}},
                  "impeller": numbers.to_dict() if numbers else {}}
    centres, volumes = _cell_data(init, last)
    u = read_foam_field(init / last / "U").reshape(-1, 3)
    np.save(work / f"{level}-C.npy", centres)
    np.save(work / f"{level}-U.npy", u)
    return {"level": level, "cells": len(centres), "mesh_seconds": round(mesh_s, 1),
            "div_u": STEADY_DIV_U, "iterations": iterations, "h_min": min_cell_size(volumes),
            "initial_flow": record,
            "log": lines}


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


def steady_level(work: Path, level: str, n_procs: int,
                 iterations: int = ITERATIONS) -> dict[str, object]:
    """The level's steady record: the one in ``work`` if solved alike (a study stopped
    part-way picks up where it was), else solved now and written there."""
    done = work / f"{level}.json"
    if done.is_file():
        earlier = json.loads(done.read_text())
        # levels compared share one scheme; records before "iterations" had ITERATIONS
        if (earlier.get("div_u") == STEADY_DIV_U
                and earlier.get("iterations", ITERATIONS) == iterations
                and (work / f"{level}-U.npy").is_file()):
            return earlier
    work.mkdir(parents=True, exist_ok=True)
    row = solve_level(work, level, n_procs, iterations)
    done.write_text(json.dumps(row, indent=2))
    return row


def study(work: Path, n_procs: int = 2, levels: tuple[str, ...] = LEVELS,
          iterations: int = ITERATIONS) -> dict[str, object]:
    """Every level's steady snapshot, then each against the finest (Eq. 66, torque). The
    flows averaged in time are ``averaged_levels``'s."""
    rows = {level: steady_level(work, level, n_procs, iterations) for level in levels}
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
                     "failed": r["initial_flow"].get("failed")}
             for level, r in rows.items()}
    return {"levels": table, f"against_{finest}": against, "n_procs": n_procs,
            "iterations": iterations,
            "limits": {"nrmsd": NRMSD_LIMIT, "torque": TORQUE_LIMIT, "source": "thesis §4.3.2"},
            "published": rows[levels[0]]["initial_flow"]["impeller"]["published"]}
