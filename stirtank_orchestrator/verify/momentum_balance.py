"""Scene ``momentum-balance``: what the particles get, the fluid gives back, to round-off.

A few dozen beads settle in a closed box with every force on (pressure gradient, virtual
mass, Saffman, Magnus in its own-spin form, Basset, spin coupling; the thesis Magnus form
diverges as the relative rotation goes to zero, see Magnus.H). Every coupling step the
solver logs, at the same fluid velocity, the sum over particles of the forces whose
reaction the VANS form gives the fluid (drag and the reacting models; in model B also
the pressure gradient) and the sum over cells of the fluid's momentum source. Judged:
their sum over their size, worst step, in model A with the cell velocity and model B
with the flux velocity.
"""

from __future__ import annotations

import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from stirtank_orchestrator.liggghts.scripts import packed_particles, write_box_script
from stirtank_orchestrator.openfoam.dictionaries import BOX_FACES, Patch, box_block_mesh
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.runner.progress import read_coupling_log
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    SceneResult,
    scratch_case,
    write_common_dicts,
    write_flow_fields,
)

DEFAULTS = SceneParameters(cell_size=0.01, particles=40, end_time=0.05)
TARGET = 1e-9
ALL_FORCES = "pressureGradient virtualMass Saffman Magnus Basset"
CELLS = (3, 3, 6)
VARIANTS = {"A_cell": ("A", "cell"), "B_flux": ("B", "flux")}


def run_box(case: Path, p: SceneParameters, force_models: str, extra: str = "",
            spin: bool = True) -> list[dict[str, float]]:
    """Settling beads in a closed box; the coupling log's rows back."""
    h = p.cell_size
    hi = tuple(n * h for n in CELLS)
    patches = [Patch("walls", "wall", "type noSlip;", "type zeroGradient;",
                     " ".join(BOX_FACES.values()))]
    box_block_mesh(case, (0.0, 0.0, 0.0), hi, CELLS, patches)
    write_common_dicts(case, p, write_every=10**9, force_models=force_models,
                       extra_coupling=f"spinCoupling {str(spin).lower()};\n" + extra)
    write_flow_fields(case, {"walls": "type noSlip;"}, {"walls": "type zeroGradient;"})
    margin = 2 * p.dp
    particles = packed_particles((margin,) * 3, (hi[0] - margin, hi[1] - margin,
                                                 hi[2] - margin), p.dp, p.rho_p, p.particles)
    write_box_script(case / "in.liggghts", (0.0, 0.0, 0.0), hi, periodic="",
                     dem_time_step=p.dt_dem, particles=particles, contact=p.contact,
                     gravity=(0, 0, -p.g), dump_every=p.dem_steps * 10, spin_coupling=spin,
                     implicit_drag=p.implicit_particle_drag)
    run_tool(case, ["blockMesh"])
    run_solver(case, p.n_procs)
    return read_coupling_log(case / "postProcessing" / "coupling.dat")


def imbalance(rows: list[dict[str, float]]) -> tuple[float, float]:
    """(worst |particles + fluid| / |particles| over the steps, largest |particles| [N])."""
    worst, size = 0.0, 0.0
    for r in rows:
        fp = np.array([r[f"sumReactingF{c}"] for c in "xyz"])
        ff = np.array([r[f"sumFluidSource{c}"] for c in "xyz"])
        mag = float(np.linalg.norm(fp))
        size = max(size, mag)
        if mag > 0:
            worst = max(worst, float(np.linalg.norm(fp + ff)) / mag)
    return worst, size


def implicit_lag(rows: list[dict[str, float]]) -> float:
    """Worst |source at U_new - source at the U the particles saw| / |particle sum|."""
    worst = 0.0
    for r in rows:
        fp = np.linalg.norm([r[f"sumReactingF{c}"] for c in "xyz"])
        d = np.linalg.norm([r[f"sumFluidSolved{c}"] - r[f"sumFluidSource{c}"] for c in "xyz"])
        if fp > 0:
            worst = max(worst, float(d / fp))
    return worst


def run(params: SceneParameters, keep: Path | None = None) -> SceneResult:
    p = params.validated()
    t0 = time.perf_counter()
    measured: dict[str, float] = {}
    errors: dict[str, float] = {}
    for name, (model, velocity) in VARIANTS.items():
        pv = replace(p, model_type=model)
        with scratch_case(None if keep is None else keep / name) as case:
            rows = run_box(case, pv, ALL_FORCES, extra=f"dragVelocity {velocity};\n"
                           "MagnusCoeffs\n{\n    form ownSpin;\n}\n")
        worst, size = imbalance(rows)
        measured[f"{name}_max_particle_sum_N"] = size
        measured[f"{name}_steps"] = float(len(rows))
        measured[f"{name}_implicit_lag"] = implicit_lag(rows)
        errors[f"{name}_imbalance"] = worst
    # control: smoothing spreads Ksl and Ksl v separately, so at a non-uniform U the
    # fluid's sum no longer matches: shows the check can see a mismatch (not judged)
    with scratch_case(None if keep is None else keep / "A_smoothed") as case:
        rows = run_box(case, replace(p, smoothing_length=3.0), ALL_FORCES,
                       extra="MagnusCoeffs\n{\n    form ownSpin;\n}\n")
    measured["A_smoothed_imbalance"] = imbalance(rows)[0]
    return SceneResult(
        scene="momentum-balance",
        parameters={**asdict(p), "forces": ALL_FORCES, "variants": list(VARIANTS)},
        measured=measured, reference={k: 0.0 for k in errors}, relative_error=errors,
        target={k: TARGET for k in errors},
        wall_time_s=time.perf_counter() - t0,
        notes=["imbalance: max over steps of |sum particle reacting forces + sum fluid "
               "source| / |sum particle reacting forces|, both at the velocity the "
               "particles saw (postProcessing/coupling.dat)",
               "the fluid then solves with Ksl U implicit: over a step it takes "
               "-K (U_new - v), the particles K (U_old - v); <variant>_implicit_lag is "
               "that difference over the particle sum (sumFluidSolved, not judged)"],
    )
