"""The meshes' liquid flows averaged in time, each kept as a small record, and compared
from the records.

Why: a level's average takes ~15 min (coarse) to ~2 h (fine) here, and the fields it
leaves did not outlive a session (the work folder outside the tree was lost once with two
levels averaged). So each level leaves a record small enough to commit: its torque and
Np over the window, and its mean velocity on the thesis's Eq. 66 line and on a lattice
filling the liquid, each point taking the value of the level's nearest cell centre. The
comparison (thesis §4.3.2: each coarser level against the finest, Eq. 66 on the line and
the torque) is made from the records, so levels averaged in different sessions stand side
by side, and a level already kept is not averaged again.
"""

from __future__ import annotations

import json
import os
import re
import tempfile
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from stirtank_orchestrator.case.openfoam_files import STEADY_DIV_U
from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.cost.estimate import pressure_solves
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.flow.impeller_numbers import PUBLISHED
from stirtank_orchestrator.flow.spinup import INIT_DIR
from stirtank_orchestrator.flow.time_average import (
    AVERAGE_TIME,
    SETTLE_TIME,
    average_flow,
    line_below_impeller,
    mean_velocity,
    step_for,
)
from stirtank_orchestrator.studies.interval import NRMSD_LIMIT, TORQUE_LIMIT, nrmsd
from stirtank_orchestrator.studies.mesh_independence import (
    LEVELS,
    latest_time,
    level_spec,
    steady_level,
)

#: lattice spacing [m]: 3,072 points in the thesis tank's 12.4 L, a record of ~0.1 MB
LATTICE_SPACING = 0.015
#: SIMPLE iterations of the steady flow an average starts from. On the finer meshes the
#: residuals are flat from ~400 iterations on (a steady solve there is one state of a
#: cycle), and the average lets the transient settle 0.1 s before it starts
START_ITERATIONS = 600
#: significant digits kept of each velocity: 5e-5 relative at most, which moves an
#: Eq. 66 NRMSD by ~1e-4 at most (the limits judged are 2.5e-2)
DIGITS = 5
RECORD = "{level}-averaged.json"


def liquid_lattice(spec: CaseSpec, spacing: float = LATTICE_SPACING) -> np.ndarray:
    """Cell-centred points of a cubic lattice inside the liquid (half a spacing clear of
    the wall, the bottom and the free surface), symmetric about the axis."""
    r, h = spec.tank.radius, spec.tank.liquid_height
    n = int(2 * r // spacing)
    g = (np.arange(n) - 0.5 * (n - 1)) * spacing
    z = (np.arange(int(h // spacing)) + 0.5) * spacing
    p = np.stack(np.meshgrid(g, g, z, indexing="ij"), axis=-1).reshape(-1, 3)
    return p[np.hypot(p[:, 0], p[:, 1]) <= r - 0.5 * spacing]


def nearest_values(points: np.ndarray, centres: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Each point's value: that of its nearest cell centre."""
    return u[cKDTree(centres).query(points)[1]]


def _kept(values: np.ndarray) -> list:
    return [float(f"{v:.{DIGITS}g}") for v in values.ravel()]


def settings_for(level: str, average_time: float,
                 start_iterations: int) -> dict[str, object]:
    """What a record must share to be compared with, or to stand for, a new average."""
    num = level_spec(level).numerics
    return {"div_u_start": STEADY_DIV_U, "start_iterations": start_iterations,
            "settle_s": SETTLE_TIME, "average_s": average_time,
            "lattice_spacing": LATTICE_SPACING, "n_outer_correctors": num.n_outer_correctors,
            "pressure_solves_per_outer": pressure_solves(num)}


def average_level(work: Path, row: dict[str, object], h_min_base: float, n_procs: int,
                  average_time: float) -> dict[str, object]:
    """The level's flow averaged in time from its steady start (flow.time_average), at the
    step that keeps the coarsest level's Courant number: its record, with the mean
    velocity saved beside the snapshot's."""
    level = str(row["level"])
    spec = level_spec(level)
    init = work / level / INIT_DIR
    dt = step_for(float(row["h_min"]), h_min_base)  # type: ignore[arg-type]
    record = average_flow(work / level, spec, init / latest_time(init), n_procs, dt,
                          average_time)
    np.save(work / f"{level}-Umean.npy", mean_velocity(record))
    n, d = spec.impeller.rpm / 60.0, spec.impeller.diameter  # type: ignore[union-attr]
    record["power_number"] = 2 * np.pi * n * record["torque"] / (
        spec.fluid.density * n**3 * d**5)
    return record


def level_record(work: Path, level: str, n_procs: int, average_time: float,
                 start_iterations: int, h_min_base: float | None) -> dict[str, object]:
    """Solve the level's steady start, average its flow, sample the mean velocity; the
    record (``h_min_base``: the coarsest level's smallest cell, None: this one is it)."""
    row = steady_level(work, level, n_procs, start_iterations)
    h_min = float(row["h_min"])  # type: ignore[arg-type]
    average = average_level(work, row, h_min if h_min_base is None else h_min_base,
                            n_procs, average_time)
    spec = level_spec(level)
    centres = np.load(work / f"{level}-C.npy")
    mean = np.load(work / f"{level}-Umean.npy")
    impeller = row["initial_flow"]["impeller"]  # type: ignore[index]
    return {"level": level, "cells": row["cells"], "h_min": h_min, "n_procs": n_procs,
            "settings": settings_for(level, average_time, start_iterations),
            "start": {"torque": impeller.get("torque"),
                      "residual_drop": row["initial_flow"]["check"]["residual_drop"],  # type: ignore[index]
                      "seconds": row["initial_flow"].get("seconds")},  # type: ignore[union-attr]
            "average": {k: v for k, v in average.items() if k != "from"},
            "line_Uz": _kept(nearest_values(line_below_impeller(spec), centres, mean)[:, 2]),
            "lattice_U": _kept(nearest_values(liquid_lattice(spec), centres, mean))}


def dumps(data: dict[str, object]) -> str:
    """JSON with its keys one per line and each list of numbers on one line."""
    return re.sub(r"\[[\d\s.,eE+-]+\]", lambda m: "[" + " ".join(m.group(0)[1:-1].split()) + "]",
                  json.dumps(data, indent=1)) + "\n"


def write_whole(path: Path, data: dict[str, object]) -> None:
    """Whole or not at all: a record cut short by a stop would stand for a level."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "w") as out:
        out.write(dumps(data))
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def kept_record(keep: Path, level: str, settings: dict[str, object]) -> dict | None:
    """The level's record in ``keep`` if it has these settings; None if there is none.
    One with other settings is refused, not overwritten (it is someone's result)."""
    path = keep / RECORD.format(level=level)
    if not path.is_file():
        return None
    record = json.loads(path.read_text())
    if record.get("settings") != settings:
        raise BadInput(f"{path}: kept with other settings ({record.get('settings')}) than "
                       f"this study's ({settings}); move it or name another KEEP folder")
    return record


def compare_records(record: dict, reference: dict) -> dict[str, object]:
    """Eq. 66 of one level's averaged flow against the reference level's, on the line
    and on the lattice, and the torque's relative difference."""
    lat = np.reshape(record["lattice_U"], (-1, 3))
    ref = np.reshape(reference["lattice_U"], (-1, 3))
    out: dict[str, object] = {
        "line_Uz": nrmsd(np.asarray(record["line_Uz"]), np.asarray(reference["line_Uz"])),
        "lattice_Uz": nrmsd(lat[:, 2], ref[:, 2]),
        "lattice_U": nrmsd(np.linalg.norm(lat, axis=1), np.linalg.norm(ref, axis=1)),
        "torque": abs(record["average"]["torque"] / reference["average"]["torque"] - 1)}
    out["within"] = out["line_Uz"] <= NRMSD_LIMIT and out["torque"] <= TORQUE_LIMIT
    return out


def averaged_study(work: Path, keep: Path, levels: tuple[str, ...] = LEVELS,
                   n_procs: int = 2, average_time: float = AVERAGE_TIME,
                   start_iterations: int = START_ITERATIONS) -> dict[str, object]:
    """Each level's record (from ``keep``, or averaged in ``work`` and kept), then each
    coarser level against the finest named."""
    records: dict[str, dict] = {}
    for level in levels:
        settings = settings_for(level, average_time, start_iterations)
        record = kept_record(keep, level, settings)
        if record is None:
            base = records[levels[0]]["h_min"] if records else None
            record = level_record(work, level, n_procs, average_time, start_iterations, base)
            write_whole(keep / RECORD.format(level=level), record)
        records[level] = record
    finest = levels[-1]
    table = {level: {"cells": r["cells"], "h_min": r["h_min"], "n_procs": r["n_procs"]}
             | {k: r["average"].get(k) for k in ("dt", "torque", "torque_spread",
                                                 "power_number", "steps", "seconds")}
             for level, r in records.items()}
    return {"levels": table,
            f"against_{finest}": {level: compare_records(records[level], records[finest])
                                  for level in levels[:-1]},
            "settings": settings_for(finest, average_time, start_iterations),
            "lattice_points": len(records[finest]["lattice_U"]) // 3,
            "limits": {"nrmsd": NRMSD_LIMIT, "torque": TORQUE_LIMIT, "source": "thesis §4.3.2"},
            "published": PUBLISHED}


def levels_of(arg: str | None) -> tuple[str, ...]:
    """The levels named on the command line (comma-separated, coarse to fine)."""
    if arg is None:
        return LEVELS
    named = tuple(x.strip() for x in arg.split(","))
    if not named or any(x not in LEVELS for x in named) or len(set(named)) < len(named):
        raise BadInput(f"LEVELS = {arg!r}: distinct levels from {', '.join(LEVELS)}")
    return tuple(sorted(named, key=LEVELS.index))
