"""OpenFOAM dictionaries and initial fields of a stirred-tank case, from ``case_templates/``.

Only what the scene's models use is written: MRFProperties only with an impeller,
turbulence fields only for a RAS model, couplingProperties (and constant/g) only when
there are particles. Sign convention (documented once, used by MRF and LIGGGHTS alike):
the rotation vector is ``omega * axis`` by the right-hand rule; clockwise seen from above
is ``axis (0 0 -1)`` with a positive ``omega``.
"""

from __future__ import annotations

import math
from pathlib import Path

from stirtank_orchestrator.case.insertion import batches
from stirtank_orchestrator.case_model.derived import Plan
from stirtank_orchestrator.case_model.model import CaseSpec
from stirtank_orchestrator.geometry.tank import (
    BOTTOM,
    IMPELLER,
    SHAFT,
    TOP,
    TankGeometry,
    patch_names,
)
from stirtank_orchestrator.openfoam.coupling import write_coupling_properties
from stirtank_orchestrator.openfoam.dictionaries import render_to, write_dict, write_field

#: turbulence intensity and length scale (fraction of D) of the initial k and epsilon
INITIAL_INTENSITY = 0.05
INITIAL_LENGTH = 0.07
C_MU = 0.09
GRAVITY = 9.81


def vec(v: tuple[float, float, float]) -> str:
    return " ".join(repr(float(c)) for c in v)


def patches(geo: TankGeometry) -> list[str]:
    return patch_names(geo)


def turbulent(spec: CaseSpec) -> bool:
    return spec.models.turbulence != "laminar"


def transported(spec: CaseSpec) -> str:
    return "(U|k|epsilon)" if turbulent(spec) else "U"


#: the impeller's torque is logged every this many steps (the power number's input)
TORQUE_EVERY = 10
TORQUE_FUNCTION = "impellerTorque"


def impeller_torque(spec: CaseSpec, steady: bool) -> str:
    """OpenFOAM's ``forces`` on the rotating walls (impeller + shaft), about the axis.

    Why: the power number Np = 2 pi N M / (rho N^3 D^5) is the first check a mixing
    engineer makes of a stirred-tank flow, and a torque that has stopped drifting is
    what says the liquid flow is developed. Empty without an impeller.
    """
    if spec.impeller is None:
        return ""
    every = 1 if steady else TORQUE_EVERY
    return (f"    {TORQUE_FUNCTION}\n    {{\n        type            forces;\n"
            '        libs            ("libforces.so");\n'
            f"        writeControl    timeStep;\n        writeInterval   {every};\n"
            f"        patches         ({IMPELLER} {SHAFT});\n"
            f"        rho             rhoInf;\n        rhoInf          {spec.fluid.density!r};\n"
            "        CofR            (0 0 0);\n        log             false;\n    }")


def outer_relaxation(spec: CaseSpec) -> str:
    """Under-relaxation of PIMPLE's outer correctors; the last one is never relaxed.

    Why explicit ``Final`` entries: OpenFOAM relaxes a final iteration with the plain
    factor when no ``...Final`` factor is given, which would leave every step
    under-converged.
    """
    n = spec.numerics
    if n.n_outer_correctors == 1:
        return ""
    t = transported(spec)
    return ("relaxationFactors\n{\n"
            f"    fields {{ p {n.relax_p!r}; pFinal 1; }}\n"
            f"    equations {{ \"{t}\" {n.relax_u!r}; \"{t}Final\" 1; }}\n}}")


#: the steady start's momentum convection. First order, because it is the one that
#: converges: on the thesis tank's coarse tets (2,000 SIMPLE iterations, np 2) second-order
#: schemes stall with the flow behind the baffles never settling (linearUpwind: U residual
#: 195x down, p 31x, torque drifting 1.2 %; limitedLinearV 1: ~100x; SIMPLEC: ~30x), while
#: upwind falls 3.4e4x (U) and 1.0e4x (p) with the torque steady to 0.004 %. It only starts
#: the transient run, which is second order (limitedLinearV) and re-develops the flow; its
#: Np 1.16 and Nq 0.67 differ from the transient spin-up's 1.10 and 0.69 by +5 % and -4 %.
#: On the medium mesh (262,510 cells) upwind too stalls short of 3 orders (684x / 97x in
#: 2,000 iterations), with the torque steady to 0.7 %: finer cells resolve the unsteadiness.
STEADY_DIV_U = "bounded Gauss upwind"


def write_system(case: Path, spec: CaseSpec, n_procs: int, steady: bool = False,
                 end_time: float | None = None) -> None:
    """controlDict, fvSchemes, fvSolution, decomposeParDict (transient or steady SIMPLE)."""
    n = spec.numerics
    if steady:
        write_dict(case, "system/controlDict", end_time=spec.schedule.steady_iterations,
                   delta_t=1, write_every=spec.schedule.steady_iterations, purge_write=0,
                   functions=impeller_torque(spec, steady=True))
    else:
        end = spec.schedule.end_time if end_time is None else end_time
        # a spin-up (end_time given) is written once, at its end
        interval = n.write_interval if end_time is None else end
        write_dict(case, "system/controlDict", end_time=end, delta_t=n.cfd_dt,
                   write_every=max(1, round(interval / n.cfd_dt)), purge_write=0,
                   functions=impeller_torque(spec, steady=False))
    div_turb = ""
    if turbulent(spec):
        div_turb = ("    div(phi,k)      bounded Gauss upwind;\n"
                    "    div(phi,epsilon) bounded Gauss upwind;") if steady else (
                    "    div(phi,k)      Gauss upwind;\n    div(phi,epsilon) Gauss upwind;")
    render_to(case, "system/fvSchemes", "system/fvSchemes.tank",
              ddt="steadyState" if steady else "Euler",
              div_u=STEADY_DIV_U if steady else "Gauss limitedLinearV 1",
              div_turbulence=div_turb)
    t = transported(spec)
    if steady:
        body = ("    nNonOrthogonalCorrectors 1;\n    pRefCell        0;\n"
                "    pRefValue       0;\n    residualControl { p 1e-4; U 1e-5; }")
        relax = ("relaxationFactors\n{\n    fields { p 0.3; }\n"
                 "    equations { U 0.7; \".*\" 0.7; }\n}")
        render_to(case, "system/fvSolution", "system/fvSolution.tank", p_tolerance=1e-7,
                  p_rel_tol=0.05, u_tolerance=1e-8, transported=t, transported_final=t + "Final",
                  p_final_rel_tol="0", u_final_rel_tol="0",  # SIMPLE: no final solve
                  algorithm="SIMPLE", algorithm_body=body, relaxation=relax)
    else:
        body = (f"    momentumPredictor yes;\n    nOuterCorrectors {n.n_outer_correctors};\n"
                f"    nCorrectors     {n.n_correctors};\n"
                f"    nNonOrthogonalCorrectors {n.n_non_orthogonal_correctors};\n"
                "    pRefCell        0;\n    pRefValue       0;\n"
                # the solver's checks when it runs without particles (liquid spin-up)
                f"    checks {{ maxCourant {n.max_courant!r}; }}")
        render_to(case, "system/fvSolution", "system/fvSolution.tank", p_tolerance=1e-7,
                  p_rel_tol=0.01, u_tolerance=1e-7, transported=t,
                  transported_final=t + "Final", p_final_rel_tol=f"{n.final_p_rel_tol:g}",
                  u_final_rel_tol=f"{n.final_u_rel_tol:g}", algorithm="PIMPLE", algorithm_body=body,
                  relaxation=outer_relaxation(spec))
    write_dict(case, "system/decomposeParDict", n_procs=n_procs, split=f"{n_procs} 1 1")
    if spec.models.libraries:
        control = case / "system" / "controlDict"
        control.write_text(control.read_text() + library_entry(spec.models.libraries))


def library_entry(libraries: list[str]) -> str:
    """controlDict's ``libs``: the user's model libraries, a relative path from the case
    folder (OpenFOAM expands $FOAM_CASE when it loads them)."""
    paths = [lib if lib.startswith(("/", "$")) else f"$FOAM_CASE/{lib}" for lib in libraries]
    return "\n// the user's model libraries (models.libraries)\nlibs (" + \
        " ".join(f'"{p}"' for p in paths) + ");\n"


def write_constant(case: Path, spec: CaseSpec, geo: TankGeometry, plan: Plan,
                   coupled: bool) -> None:
    """transport, turbulence, MRF (if stirred), g + coupling (if particles)."""
    write_dict(case, "constant/transportProperties", nu=f"[0 2 -1 0 0 0 0] {spec.fluid.nu!r}")
    if turbulent(spec):
        ras = (f"RAS\n{{\n    RASModel        {spec.models.turbulence};\n"
               "    turbulence      on;\n    printCoeffs     off;\n}")
        write_dict(case, "constant/turbulenceProperties", simulation_type="RAS", ras_block=ras)
    else:
        write_dict(case, "constant/turbulenceProperties", simulation_type="laminar",
                   ras_block="")
    if geo.stirred:
        write_dict(case, "constant/MRFProperties", zone_name="MRF1", cell_zone="rotor",
                   non_rotating_patches="", origin="0 0 0", axis=vec(geo.axis),
                   omega=round(plan.omega, 6))
    if coupled:
        write_coupling(case, spec, geo, plan)


def force_models(spec: CaseSpec) -> list[str]:
    """The solver's force models, exactly the ones switched on."""
    m = spec.models
    names = [n for n, on in (("pressureGradient", m.pressure_gradient),
                             ("buoyancy", m.buoyancy), ("virtualMass", m.virtual_mass),
                             ("Saffman", m.saffman), ("Magnus", m.magnus),
                             ("Basset", m.basset)) if on]
    return names


def model_coeffs(spec: CaseSpec) -> str:
    """The spin switch and the coefficients of the selected models only."""
    m = spec.models
    text = f"spinCoupling        {'true' if m.spin_coupling else 'false'};\n"
    if m.magnus:
        form = "thesis" if m.magnus_form == "thesis" else "ownSpin"
        text += f"MagnusCoeffs\n{{\n    form            {form};\n}}\n"
    if m.virtual_mass and m.virtual_mass_form == "implicit":
        text += ("virtualMassCoeffs\n{\n    implicit        true;\n}\n"
                 f"particleDensity     {spec.particles.density!r};\n")
    if m.turbulent_drag != "none":
        text += f"turbulentDrag       {m.turbulent_drag};\n"
    if m.turbulent_drag == "Brucato":
        text += (f"BrucatoCoeffs\n{{\n    K               {m.brucato_k_value!r};"
                 "\n}\n")
    for model, coeffs in sorted(m.coefficients.items()):  # a library model's constants
        body = "".join(f"    {k} {float(v)!r};\n" for k, v in sorted(coeffs.items()))
        text += f"{model}Coeffs\n{{\n{body}}}\n"
    return text


def write_coupling(case: Path, spec: CaseSpec, geo: TankGeometry, plan: Plan) -> None:
    m, n = spec.models, spec.numerics
    write_dict(case, "constant/g", gx=0.0, gy=0.0, gz=-GRAVITY)
    write_coupling_properties(
        case, dem_time_step=plan.dem_dt, rho_fluid=spec.fluid.density,
        reference_diameter=spec.particles.diameter, model_type=m.vans_form,
        implicit_particle_drag=m.implicit_particle_drag,
        drag_model=m.drag, void_fraction_model=m.void_fraction,
        voidfraction_min=m.voidfraction_min, force_models=" ".join(force_models(spec)),
        # the cell-centred drag velocity also for beds with liquid flowing through: the
        # flux-rebuilt one (dragVelocity flux, the box fluidized-bed scene's choice on hexes)
        # diverged on the generator's tetrahedra (fluidized-bed preset: Co 160 at step 2)
        model_coeffs=model_coeffs(spec),
        insertion=batches(spec, geo, plan),
        smoothing_length=m.smoothing_length,
        max_courant=n.max_courant,
        min_voidfraction_raw=0.05, max_lost_particles=max(0, plan.n_particles // 1000),
    )


def initial_turbulence(spec: CaseSpec, plan: Plan) -> tuple[float, float]:
    """(k, epsilon) from an intensity of the tip speed and a length of a fraction of D."""
    u = max(plan.tip_speed, 1e-3)
    d = spec.impeller.diameter if spec.impeller else spec.tank.diameter
    k = 1.5 * (INITIAL_INTENSITY * u) ** 2
    return k, C_MU**0.75 * k**1.5 / (INITIAL_LENGTH * d)


def write_fields(case: Path, spec: CaseSpec, geo: TankGeometry, plan: Plan) -> None:
    """0/U, 0/p and, for RAS, 0/k, 0/epsilon, 0/nut: no-slip walls, symmetry surface."""
    names = patches(geo)
    walls = [p for p in names if p not in (TOP, BOTTOM)]
    u_in = spec.tank.inflow

    def bc(wall: str, top: str = "type symmetry;", shaft: str | None = None,
           inlet: str = "type zeroGradient;", outlet: str = "type zeroGradient;"
           ) -> dict[str, str]:
        """With an inflow the bottom is the inlet and the surface an outlet, else symmetry."""
        out = {p: wall for p in walls}
        if shaft is not None and SHAFT in out:
            out[SHAFT] = shaft
        out[TOP] = outlet if geo.inflow else top
        if geo.inflow:
            out[BOTTOM] = inlet
        return out

    shaft_u = None
    if geo.stirred:
        # above the MRF zone the shaft still turns; inside it MRF sets the same velocity
        shaft_u = (f"type rotatingWallVelocity; origin (0 0 0); axis ({vec(geo.axis)}); "
                   f"omega {round(plan.omega, 6)}; value uniform (0 0 0);")
    write_field(case, "U", "volVectorField", "[0 1 -1 0 0 0 0]", "(0 0 0)",
                bc("type noSlip;", shaft=shaft_u,
                   inlet=f"type fixedValue; value uniform (0 0 {u_in!r});",
                   outlet="type inletOutlet; inletValue uniform (0 0 0); "
                          "value uniform (0 0 0);"))
    write_field(case, "p", "volScalarField", "[0 2 -2 0 0 0 0]", "0",
                bc("type zeroGradient;", outlet="type fixedValue; value uniform 0;"))
    if not turbulent(spec):
        return
    k, eps = initial_turbulence(spec, plan)
    write_field(case, "k", "volScalarField", "[0 2 -2 0 0 0 0]", repr(k),
                bc(f"type kqRWallFunction; value uniform {k!r};",
                   inlet=f"type fixedValue; value uniform {k!r};"))
    write_field(case, "epsilon", "volScalarField", "[0 2 -3 0 0 0 0]", repr(eps),
                bc(f"type epsilonWallFunction; value uniform {eps!r};",
                   inlet=f"type fixedValue; value uniform {eps!r};"))
    write_field(case, "nut", "volScalarField", "[0 2 -1 0 0 0 0]", "0",
                bc("type nutkWallFunction; value uniform 0;", inlet="type calculated; value "
                   "uniform 0;", outlet="type calculated; value uniform 0;"))


def omega_period(plan: Plan) -> float:
    """Time of one revolution [s] (LIGGGHTS move/mesh takes a period)."""
    return 2.0 * math.pi / plan.omega
