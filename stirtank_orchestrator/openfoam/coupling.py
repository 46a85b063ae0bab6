"""``constant/couplingProperties``: what the coupled solver reads (``openfoam_solver/README.md``).

Why one writer: the stirred-tank case (``case.openfoam_files``) and the verification scenes
(``verify.common``) both write this file; each once spelled its keywords itself, so a key the
solver gained could reach one and not the other. Every keyword of the template is a
parameter here, named as in ``case_templates/constant/couplingProperties``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Protocol

from stirtank_orchestrator.openfoam.dictionaries import write_dict


class InsertionBatch(Protocol):
    """What the solver needs of one insertion batch (``case.insertion.Batch``)."""

    @property
    def fix(self) -> str: ...
    @property
    def step(self) -> int: ...
    @property
    def count(self) -> int: ...
    @property
    def command(self) -> str: ...

#: the LIGGGHTS input script the solver runs, in the case folder
LIGGGHTS_SCRIPT = "in.liggghts"


def write_coupling_properties(
    case: Path, *, dem_time_step: float, rho_fluid: float, reference_diameter: float,
    model_type: str, implicit_particle_drag: bool, drag_model: str, void_fraction_model: str,
    voidfraction_min: float, force_models: str, model_coeffs: str,
    insertion: Sequence[InsertionBatch], smoothing_length: float, max_courant: float,
    min_voidfraction_raw: float, max_lost_particles: int, ddt_voidfraction: bool = True,
    liggghts_script: str = LIGGGHTS_SCRIPT,
) -> Path:
    """Write ``case/constant/couplingProperties``.

    ``force_models``: the force models' names, space-separated; ``model_coeffs``: lines for
    the models' switches and coefficients (``spinCoupling``, ``MagnusCoeffs``,
    ``dragVelocity``, ``forceLog``), written as given; ``insertion``: the batches the solver
    inserts (none when the script creates every particle); the last three are the
    solver's stability checks (``checks { ... }``).
    """
    if not insertion:
        block = "// no insertion batches: the particles are created in the script"
    else:
        entries = "".join(
            f"    {b.fix}\n    {{\n        step            {b.step};\n"
            f"        count           {b.count};\n        command         \"{b.command}\";\n"
            "    }\n" for b in insertion)
        block = ("// LIGGGHTS fixes the solver defines just before the DEM run that reaches\n"
                 "// their step and drops after it (stirtank_orchestrator/case/insertion.py)\n"
                 f"insertion\n{{\n{entries}}}")
    return write_dict(
        case, "constant/couplingProperties",
        liggghts_script=liggghts_script, dem_time_step=dem_time_step, rho_fluid=rho_fluid,
        reference_diameter=reference_diameter, model_type=model_type,
        ddt_voidfraction=ddt_voidfraction, implicit_particle_drag=implicit_particle_drag,
        drag_model=drag_model, void_fraction_model=void_fraction_model,
        voidfraction_min=voidfraction_min, force_models=force_models,
        model_coeffs=model_coeffs, insertion=block, smoothing_length=smoothing_length,
        max_courant=max_courant, min_voidfraction_raw=min_voidfraction_raw,
        max_lost_particles=max_lost_particles,
    )
