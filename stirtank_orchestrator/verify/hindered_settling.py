"""Scene ``hindered-settling``: a uniform suspension settling in a closed box, periodic in x, y.

Judged against Richardson-Zaki, u = u_t eps^n, with the lone-particle terminal velocity
u_t of the same drag law and Rowe's (1987) exponent n(Re_t); target 5 %. The closed
bottom and top make the volume flux zero, so the particles' mean velocity in the middle
of the column, before the falling top interface or the rising sediment reach it, is the
batch settling velocity Richardson and Zaki measured. The drag law's own equilibrium for a
uniform suspension is reported beside it.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from stirtank_orchestrator.ert.readers import read_liggghts_dumps
from stirtank_orchestrator.liggghts.scripts import packed_particles, write_box_script
from stirtank_orchestrator.numerical_limits import check as preflight
from stirtank_orchestrator.openfoam.dictionaries import box_block_mesh
from stirtank_orchestrator.physics.drag import drag_coefficient
from stirtank_orchestrator.physics.references import (
    richardson_zaki_exponent,
    richardson_zaki_velocity,
    terminal_velocity,
)
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    SceneResult,
    periodic_column_patches,
    rel_err,
    scratch_case,
    write_common_dicts,
    write_patch_fields,
)

DEFAULTS = SceneParameters(cell_size=0.01, end_time=0.35)
TARGET = 0.05
CELLS_ACROSS = 3
CELLS_HIGH = 20
WINDOW_START = 0.15  # s: after the particles' response time
MIDDLE = (0.3, 0.7)  # fraction of the column height that is sampled


def suspension_equilibrium(p: SceneParameters, eps: float) -> float:
    """Lab-frame settling speed at which the drag law holds a uniform suspension (model A):
    drag(slip) = eps (rho_p - rho_f) V_p g, slip = v/eps at zero volume flux."""
    vp = math.pi * p.dp**3 / 6
    load = eps * (p.rho_p - p.rho_f) * vp * p.g
    slip = brentq(lambda w: drag_coefficient(p.drag, eps, w, p.dp, p.rho_f, p.mu) * w - load,
                  1e-9, 100.0, xtol=1e-14)
    return eps * slip


def run(params: SceneParameters, keep: Path | None = None) -> SceneResult:
    p = params.validated()
    eps = p.voidfraction
    cell = p.cell_size
    width, height = CELLS_ACROSS * cell, CELLS_HIGH * cell
    vp = math.pi * p.dp**3 / 6
    n = p.particles or round((1 - eps) * width * width * height / vp)
    end = p.end_time or DEFAULTS.end_time
    lo, hi = (0.0, 0.0, 0.0), (width, width, height)
    u_t = terminal_velocity(p.drag, 1.0, p.dp, p.rho_p, p.rho_f, p.mu, p.g)
    checked = preflight(p, impact_speed=u_t, slip_speed=u_t)
    p = checked.parameters

    t0 = time.perf_counter()
    with scratch_case(keep) as case:
        patches = periodic_column_patches(bottom=("type noSlip;", "type zeroGradient;"),
                                          top=("type noSlip;", "type zeroGradient;"))
        box_block_mesh(case, lo, hi, (CELLS_ACROSS, CELLS_ACROSS, CELLS_HIGH), patches)
        write_common_dicts(case, replace(p, end_time=end), write_every=round(end / p.dt_cfd))
        write_patch_fields(case, patches)
        margin = 0.5 * p.dp
        write_box_script(
            case / "in.liggghts", lo, hi, periodic="xy", dem_time_step=p.dt_dem,
            particles=packed_particles((lo[0], lo[1], margin), (hi[0], hi[1], hi[2] - margin),
                                       p.dp, p.rho_p, n),
            contact=p.contact,
            gravity=(0, 0, -p.g), dump_every=p.dem_steps * 10,
            implicit_drag=p.implicit_particle_drag,
        )
        run_tool(case, ["blockMesh"])
        solver = run_solver(case, p.n_procs)
        frames = read_liggghts_dumps(str(case / "DEM" / "post" / "dump*.liggghts"))

    speeds = []
    for f in frames:
        if f.timestep * p.dt_dem < WINDOW_START:
            continue
        z = f.positions[:, 2]
        middle = (z > MIDDLE[0] * height) & (z < MIDDLE[1] * height)
        speeds.append(-float(np.mean(f.velocities[middle, 2])))
    measured = float(np.mean(speeds))
    re_t = p.rho_f * p.dp * u_t / p.mu
    n_rz = richardson_zaki_exponent(re_t)
    u_rz = richardson_zaki_velocity(eps, u_t, n_rz)
    u_eq = suspension_equilibrium(p, eps)
    return SceneResult(
        scene="hindered-settling",
        parameters={**asdict(p), "particles": n, "end_time": end, "width": width,
                    "height": height},
        measured={"settling_velocity": measured,
                  "settling_velocity_std": float(np.std(speeds))},
        reference={"settling_velocity": u_rz, "terminal_velocity": u_t,
                   "richardson_zaki_exponent": n_rz, "drag_law_equilibrium": u_eq},
        relative_error={"settling_velocity": rel_err(measured, u_rz),
                        "vs_drag_law_equilibrium": rel_err(measured, u_eq)},
        target={"settling_velocity": TARGET},
        wall_time_s=time.perf_counter() - t0,
        voidfraction={"initial": eps},
        notes=[
            f"Richardson-Zaki with Rowe (1987) n = {n_rz:.4f} at Re_t = {re_t:.1f} "
            f"(u_t = {u_t:.5f} m/s of the {p.drag} law for a lone particle)",
            f"mean particle velocity in z/H in {MIDDLE}, t >= {WINDOW_START} s; "
            f"solver {solver.wall_time_s:.1f} s",
            *checked.warnings,
            *checked.changes,
        ],
    )
