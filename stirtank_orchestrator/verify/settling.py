"""Scene ``settling``: one particle settling in a closed, quiescent column.

Judged against the same drag law's equation of motion at the same void fraction: the
terminal velocity to 1 %. The column is sized from that ODE so the particle reaches its
terminal speed well before the bottom, and the particle falls through the middle of a
column of cells (3 x 3 across) so no cell face or wall is near it.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

from stirtank_orchestrator.ert.readers import read_liggghts_dumps
from stirtank_orchestrator.exit_status import RunFailed
from stirtank_orchestrator.liggghts.scripts import single_particles, write_box_script
from stirtank_orchestrator.numerical_limits import check as preflight
from stirtank_orchestrator.openfoam.dictionaries import BOX_FACES, Patch, box_block_mesh
from stirtank_orchestrator.physics.references import settling_history, terminal_velocity
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    SceneResult,
    rel_err,
    scratch_case,
    write_common_dicts,
    write_flow_fields,
)

DEFAULTS = SceneParameters(cell_size=0.02, end_time=0.0)
TARGET = 0.01
CELLS_ACROSS = 3
AVERAGE_WINDOW = 0.15  # s of terminal motion averaged


def run(params: SceneParameters, keep: Path | None = None) -> SceneResult:
    p = params.validated()
    cell = p.cell_size
    vp = math.pi * p.dp**3 / 6
    eps_seen = 1.0 - vp / cell**3
    u_t = terminal_velocity(p.drag, eps_seen, p.dp, p.rho_p, p.rho_f, p.mu, p.g)
    checked = preflight(p, impact_speed=u_t, slip_speed=u_t)
    p = checked.parameters

    # Time to within 1e-4 of terminal speed, from the ODE itself
    t_probe = np.linspace(0, 5.0, 5001)
    v_probe = settling_history(p.drag, eps_seen, p.dp, p.rho_p, p.rho_f, p.mu, t_probe, p.g)
    t_settle = float(t_probe[np.argmax(v_probe >= (1 - 1e-4) * u_t)])
    end = p.end_time if p.end_time > 0 else round(t_settle + AVERAGE_WINDOW + 0.05, 3)
    n_z = math.ceil((u_t * end + 3 * cell) / cell)
    width = CELLS_ACROSS * cell
    lo, hi = (0.0, 0.0, 0.0), (width, width, n_z * cell)
    start = (width / 2, width / 2, hi[2] - 1.5 * cell)

    t0 = time.perf_counter()
    with scratch_case(keep) as case:
        patches = [Patch("walls", "wall", "type noSlip;", "type zeroGradient;",
                         " ".join(BOX_FACES.values()))]
        box_block_mesh(case, lo, hi, (CELLS_ACROSS, CELLS_ACROSS, n_z), patches)
        p_run = _with_end(p, end)
        write_common_dicts(case, p_run, write_every=10**9)
        write_flow_fields(case, {"walls": "type noSlip;"}, {"walls": "type zeroGradient;"})
        dump_every = p.dem_steps * 10
        write_box_script(
            case / "in.liggghts", lo, hi, periodic="", dem_time_step=p.dt_dem,
            particles=single_particles([start], p.dp, p.rho_p),
            contact=p.contact,
            gravity=(0, 0, -p.g), dump_every=dump_every,
            implicit_drag=p.implicit_particle_drag,
        )
        run_tool(case, ["blockMesh"])
        solver = run_solver(case, p.n_procs)
        frames = read_liggghts_dumps(str(case / "DEM" / "post" / "dump*.liggghts"))

    times = np.array([f.timestep * p.dt_dem for f in frames])
    vz = np.array([-f.velocities[0, 2] for f in frames])
    z = np.array([f.positions[0, 2] for f in frames])
    window = times >= times[-1] - AVERAGE_WINDOW
    measured = float(vz[window].mean())
    if z[-1] < p.dp:
        raise RunFailed("settling: the particle reached the bottom; the column is too short")
    result = SceneResult(
        scene="settling",
        parameters={**asdict(p), "end_time": end, "column_height": hi[2], "start": start},
        measured={"terminal_velocity": measured, "final_height": float(z[-1])},
        reference={"terminal_velocity": u_t},
        relative_error={"terminal_velocity": rel_err(measured, u_t)},
        target={"terminal_velocity": TARGET},
        wall_time_s=time.perf_counter() - t0,
        voidfraction={"seen_by_particle": eps_seen},
        notes=[
            f"reference: terminal slip of the {p.drag} law at eps = {eps_seen:.6f} "
            "(one particle in its cell), from the same law's ODE",
            f"averaged over the last {AVERAGE_WINDOW} s; ODE says terminal speed is reached "
            f"by t = {t_settle:.3f} s; solver wall time {solver.wall_time_s:.1f} s",
            *checked.warnings,
            *checked.changes,
        ],
    )
    return result


def _with_end(p: SceneParameters, end: float) -> SceneParameters:
    from dataclasses import replace

    return replace(p, end_time=end)
