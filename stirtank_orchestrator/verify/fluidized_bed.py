"""Scene ``fluidized-bed``: a bed of particles in a column periodic in x and y, fed from below.

Above minimum fluidization the bed floats: its pressure drop must equal its buoyant
weight per cross-section (target 2 %). Below (``u_over_umf < 1``) it is a fixed bed: the
pressure drop must follow Ergun's equation, evaluated layer by layer with the void
fraction the solver itself computed (so the check is the solver's momentum balance, not
the packing). The particles rest on a distributor one cell above the inlet so the inlet
cell stays particle-free.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from stirtank_orchestrator.ert.readers import foam_time_dirs, read_foam_field
from stirtank_orchestrator.liggghts.scripts import packed_particles, write_box_script
from stirtank_orchestrator.numerical_limits import check as preflight
from stirtank_orchestrator.openfoam.dictionaries import box_block_mesh, write_field
from stirtank_orchestrator.physics.drag import DRAG_LAWS
from stirtank_orchestrator.physics.references import (
    bed_weight_per_area,
    ergun_pressure_gradient,
    minimum_fluidization_velocity,
    terminal_velocity,
)
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    SceneResult,
    area_average_function,
    periodic_column_patches,
    read_function_series,
    rel_err,
    scratch_case,
    write_common_dicts,
    write_patch_fields,
)

DEFAULTS = SceneParameters(cell_size=0.01, end_time=1.2, particles=3000,
                           void_fraction_model="divided")
TARGET = 0.02
CELLS_ACROSS = 2
EPS_MF = 0.42  # loose random packing, for sizing U_mf only
AVERAGE_WINDOW = 0.6  # fluidized: long, the bed bubbles
FIXED_WINDOW = 0.1  # fixed bed: the end, once settled
#: layers above this void fraction (less than 0.1 % solid) are not the bed
BED_LAYER_EPS = 0.999


def run(params: SceneParameters, keep: Path | None = None) -> SceneResult:
    p = params.validated()
    n = p.particles or DEFAULTS.particles
    end = p.end_time or DEFAULTS.end_time
    cell = p.cell_size
    width = CELLS_ACROSS * cell
    area = width * width
    vp = math.pi * p.dp**3 / 6
    bed_height = n * vp / ((1 - EPS_MF) * area)
    u_mf = minimum_fluidization_velocity(EPS_MF, p.dp, p.rho_p, p.rho_f, p.mu, p.g)
    u0 = p.u_over_umf * u_mf
    # beads tumble at about their terminal speed; the slip in the bed is about u_mf
    u_t = terminal_velocity(p.drag, 1.0, p.dp, p.rho_p, p.rho_f, p.mu, p.g)
    checked = preflight(p, impact_speed=u_t, slip_speed=u_mf)
    p = checked.parameters
    n_z = math.ceil((1 + 2.5 * bed_height / cell) + 4)
    lo, hi = (0.0, 0.0, 0.0), (width, width, n_z * cell)
    distributor = cell
    every = 1

    t0 = time.perf_counter()
    with scratch_case(keep) as case:
        patches = periodic_column_patches(
            bottom=(f"type fixedValue; value uniform (0 0 {u0!r});", "type zeroGradient;"),
            top=("type inletOutlet; inletValue uniform (0 0 0); value uniform (0 0 0);",
                 "type fixedValue; value uniform 0;"),
        )
        box_block_mesh(case, lo, hi, (CELLS_ACROSS, CELLS_ACROSS, n_z), patches)
        functions = "\n".join([area_average_function("pInlet", "bottom", every),
                               area_average_function("pOutlet", "top", every)])
        # The bed surface is a sharp jump in eps on a hex mesh: the particles see the
        # velocity rebuilt from the face fluxes (and the fluid the matching drag), since the
        # cell-centred U there holds odd-even modes that no flux carries
        write_common_dicts(case, replace(p, end_time=end), write_every=round(end / p.dt_cfd),
                           functions=functions, extra_coupling="dragVelocity flux;")
        write_patch_fields(case, patches)
        # Fluid enters through a distributor: no particles at the inlet face
        write_field(case, "voidfraction", "volScalarField", "[0 0 0 0 0 0 0]", "1",
                    {pt.name: ("type fixedValue; value uniform 1;" if pt.name == "bottom"
                               else pt.u if pt.mesh_type == "cyclic" else "type zeroGradient;")
                     for pt in patches})
        region_top = min(hi[2] - cell, distributor + 2.2 * bed_height)
        write_box_script(
            case / "in.liggghts", (lo[0], lo[1], distributor), hi, periodic="xy",
            dem_time_step=p.dt_dem,
            particles=packed_particles((lo[0], lo[1], distributor), (hi[0], hi[1], region_top),
                                       p.dp, p.rho_p, n),
            contact=p.contact,
            gravity=(0, 0, -p.g), dump_every=p.dem_steps * 100,
            implicit_drag=p.implicit_particle_drag,
        )
        run_tool(case, ["blockMesh"])
        solver = run_solver(case, p.n_procs)
        p_in = read_function_series(case, "pInlet")
        p_out = read_function_series(case, "pOutlet")
        eps_cells = _final_voidfraction(case, p.n_procs)

    fluidized = p.u_over_umf >= 1
    window = p_in[:, 0] >= end - (AVERAGE_WINDOW if fluidized else FIXED_WINDOW)
    dp_measured = float(np.mean(p_in[window, 1] - p_out[window, 1])) * p.rho_f
    dp_scatter = float(np.std(p_in[window, 1] - p_out[window, 1])) * p.rho_f
    layers = eps_cells.reshape(n_z, CELLS_ACROSS * CELLS_ACROSS).mean(axis=1)
    weight = bed_weight_per_area(n, p.dp, p.rho_p, p.rho_f, area, p.g)
    # Layer by layer with the solver's void fraction: Ergun where the law's dense branch
    # is Ergun (Gidaspow below eps 0.8), the law itself in the dilute top layer
    ergun = float(sum(_layer_gradient(p, u0, e) * cell for e in layers if e < 1.0 - 1e-12))
    reference = weight if fluidized else ergun
    name = "bed_weight_per_area" if fluidized else "ergun_pressure_drop"
    # a layer is part of the bed when it holds a measurable solid fraction: beads resting
    # on the distributor reach the layer below by their contact overlap (micrometres),
    # which the divided model's caps record as a trace of solid (1 - eps ~ 1e-6)
    bed = layers < BED_LAYER_EPS
    return SceneResult(
        scene="fluidized-bed",
        parameters={**asdict(p), "particles": n, "end_time": end, "superficial_velocity": u0,
                    "u_mf": u_mf, "width": width, "column_height": hi[2]},
        measured={"pressure_drop": dp_measured, "pressure_drop_std": dp_scatter},
        reference={name: reference, "bed_weight_per_area": weight, "ergun_pressure_drop": ergun},
        relative_error={"pressure_drop": rel_err(dp_measured, reference)},
        target={"pressure_drop": TARGET},
        wall_time_s=time.perf_counter() - t0,
        voidfraction={"bed_mean": float(layers[bed].mean()) if bed.any() else 1.0,
                      "bed_min": float(layers.min())},
        notes=[
            ("fluidized: Δp must carry the bed's buoyant weight" if fluidized else
             "fixed bed: Δp vs Ergun summed over the solver's own cell layers"),
            f"U_mf = {u_mf:.5f} m/s from Ergun at eps_mf = {EPS_MF}; inlet U = {u0:.5f} m/s",
            f"Δp averaged over the last {AVERAGE_WINDOW} s; solver {solver.wall_time_s:.1f} s",
            *checked.warnings,
            *checked.changes,
        ],
    )


def _layer_gradient(p: SceneParameters, u0: float, eps: float) -> float:
    """Δp/L of a uniform layer at superficial u0 (fluid: eps dp/dz = beta u0/eps)."""
    if p.drag == "Gidaspow" and eps < 0.8:
        return ergun_pressure_gradient(u0, eps, p.dp, p.rho_f, p.mu)
    beta = (1 - eps) * DRAG_LAWS[p.drag](eps, u0 / eps, p.dp, p.rho_f, p.mu)
    return beta * u0 / eps**2


def _final_voidfraction(case: Path, n_procs: int) -> np.ndarray:
    if n_procs > 1:
        run_tool(case, ["reconstructPar", "-latestTime", "-fields", "(voidfraction)"])
    return read_foam_field(foam_time_dirs(case, "voidfraction")[-1] / "voidfraction")
