"""Pre-flight checks of a case before any process starts (``stirtank check``).

The numerical limits (DEM step, contacts, cells per particle, response time) are the ones
of ``stirtank_orchestrator.numerical_limits``, applied to the case through :func:`case_setup`.

Why separate from validation: the case file may be valid TOML and physically sane, yet
ask for a model the solver does not have yet, or need a tool that is not installed.
Those are refused here, with the same key-path format, before minutes of meshing.
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

from stirtank_orchestrator.case.contact import (
    case_collision_speed,
    estimated_law,
    settling_slip,
)
from stirtank_orchestrator.case.liggghts_script import (
    PAD_OVER_DIAMETER,
    SKIN_OVER_DIAMETER,
    neighbour_bin,
)
from stirtank_orchestrator.case_model import CaseSpec, Issue, plan
from stirtank_orchestrator.numerical_limits import Setup, judge
from stirtank_orchestrator.physics.alternation import model_growth
from stirtank_orchestrator.runner.local import ToolError, solver_path

#: spec key of a force -> (spec key of what it needs, why)
FORCE_NEEDS = {
    "models.magnus": ("models.spin_coupling", "Magnus lift reads the particle spin, which "
                      "LIGGGHTS hands over only with spin coupling (transfer_torque)"),
}


#: what OpenFOAM's fileName strips from a path (v1912 fileName::valid: whitespace and
#: quotes; it then opens a different folder), what LIGGGHTS' input parser reads as a
#: comment or a variable, and glob's wildcards (dumps are found by pattern)
PATH_BREAKERS = re.compile(r"[\s\"'#$*?\[\]]")


def mesher_tools(spec: CaseSpec) -> tuple[str, ...]:
    """The OpenFOAM tools the case's mesher runs (besides checkMesh and decomposePar)."""
    from stirtank_orchestrator.mesh.meshers import mesher

    return mesher(spec).tools

def case_path_issues(case_dir: Path) -> list[Issue]:
    """The case folder's absolute path must survive OpenFOAM and LIGGGHTS unchanged.

    Why refuse rather than quote: OpenFOAM builds the case path from the working folder
    and silently drops spaces and quotes from it, so no quoting on our side can help.
    Other non-ASCII letters pass both tools and are accepted."""
    full = str(Path(case_dir).absolute())
    bad = sorted(set(PATH_BREAKERS.findall(full)))
    if not bad:
        return []
    shown = ", ".join(repr(c) for c in bad)
    return [Issue("<case folder>", full, f"the path holds {shown}, which OpenFOAM drops "
                  "from a case path (it would open another folder) or LIGGGHTS reads as "
                  "syntax (or a dump search as a wildcard)",
                  "a path without whitespace, quotes, '#', '$', '*', '?', '[' or ']'",
                  "move or rename the folder, e.g. replace spaces by '_'")]


#: cells wider than twice the tank's narrowest span leave less than half a cell across it:
#: refused before gmsh starts. Below that, whether gmsh can mesh a span is its own matter
#: (the demo tank, MRF zone to baffle edges 28.5 mm: 30 mm cells meshed, 35 mm did not; the
#: 0.4-scale tank, 11.4 mm: 20 mm cells meshed): `stirtank mesh` and `run` refuse what
#: gmsh stops on, naming the key, with nothing written
GAP_FACTOR = 2.0


def gaps(spec: CaseSpec) -> dict[str, float]:
    """The tank's narrowest spans that the bulk cells must bridge [m], by name."""
    from stirtank_orchestrator.geometry.tank import TankGeometry

    g = TankGeometry.from_spec(spec)
    out = {"the tank's radius": g.radius, "the liquid's height": g.liquid_height}
    if g.stirred and g.mrf_radius > 0:
        low, high = g.clearance - 0.5 * g.mrf_height, g.clearance + 0.5 * g.mrf_height
        out["the MRF zone's bottom to the floor"] = low
        out["the MRF zone's top to the surface"] = g.liquid_height - high
        if g.n_baffles:
            out["the MRF zone to the baffles' inner edges"] = g.baffle_inner - g.mrf_radius
    return {k: v for k, v in out.items() if v > 0}


def mesh_size_issues(spec: CaseSpec) -> list[Issue]:
    """A gmsh cell size larger than the tank's narrowest span: gmsh would stop on it."""
    from stirtank_orchestrator.mesh.gmsh_tet import bulk_size

    if spec.numerics.mesher != "gmsh":
        return []
    size = bulk_size(spec)
    name, gap = min(gaps(spec).items(), key=lambda kv: kv[1])
    if size <= GAP_FACTOR * gap:
        return []
    key = "numerics.mesh_size" if spec.numerics.mesh_size is not None else "numerics.mesh_level"
    value = spec.numerics.mesh_size if spec.numerics.mesh_size is not None else \
        spec.numerics.mesh_level
    return [Issue(key, value, f"cells of {size:.4g} m are wider than {name} "
                  f"({gap:.4g} m): gmsh cannot mesh that span", f"a cell size <= "
                  f"{GAP_FACTOR * gap:.4g} m ({GAP_FACTOR:g} x the narrowest span)",
                  f"mesh_size = {math.floor(1000 * gap) / 1000:g}")]


def schedule_issues(spec: CaseSpec) -> list[Issue]:
    """Beads asked for but none planned; dumps too far apart to see the beads at all."""
    p, pl = spec.particles, plan(spec)
    issues = []
    asked = next(((k, v) for k, v in (("particles.weight_fraction", p.weight_fraction),
                                      ("particles.volume_fraction", p.volume_fraction))
                  if v), None)
    if asked and pl.n_particles == 0:
        v_one = math.pi * p.diameter**3 / 6.0
        fraction = (p.volume_fraction if p.volume_fraction else
                    p.weight_fraction * spec.fluid.density /
                    (p.density * (1.0 - p.weight_fraction)))  # type: ignore[operator]
        solids = fraction * pl.liquid_volume
        issues.append(Issue(asked[0], asked[1], f"{asked[1]:g} of {pl.liquid_volume:.4g} "
                            f"m3 of liquid is {solids:.3g} m3 of solids, less than half of "
                            f"one bead of d_p = {p.diameter:g} m ({v_one:.3g} m3): 0 beads "
                            "planned", f"a fraction that gives at least one bead (>= "
                            f"{0.5 * v_one / pl.liquid_volume * (1 + 1e-9):.3g} by volume)",
                            "raise the fraction, use smaller beads, or count = 0 for a "
                            "liquid-only case"))
    with_beads = spec.schedule.end_time - spec.schedule.insertion_start
    if pl.coupled and spec.numerics.dump_interval > with_beads:
        issues.append(Issue("numerics.dump_interval", spec.numerics.dump_interval,
                            f"longer than the {with_beads:g} s with beads (end_time - "
                            "insertion_start): no dump would show them",
                            f"<= {with_beads:g} s", f"dump_interval = {with_beads / 20:g}"))
    return issues


def virtual_mass_warnings(spec: CaseSpec) -> list[str]:
    """The explicit virtual mass beside what makes its lag grow in packed cells, each
    seen to diverge on the thesis tank forked at 7.1 s (Table 8): no buoyancy (the beads
    pack the bottom, 2A), the Basset force (a further lagged added mass, 2E), the explicit
    particle drag (its own lag, 2D). The base 1C and every other explicit member held,
    so only these set-ups are warned."""
    m = spec.models
    if not (m.virtual_mass and m.virtual_mass_form == "explicit" and plan(spec).coupled):
        return []
    why = ([("neither pressure_gradient nor buoyancy: the beads pack the bottom", "2A",
             "0.25 s")] if not m.pressure_gradient and not m.buoyancy else []) + \
        ([("the Basset force, whose history adds a lagged added mass", "2E", "0.25 s")]
         if m.basset else []) + \
        ([("implicit_particle_drag = false, whose lag adds its own", "2D", "0.13 s")]
         if not m.implicit_particle_drag else [])
    if not why:
        return []
    lo, hi = model_growth(m.voidfraction_min, spec.numerics.cfd_dt)
    return [f"models.virtual_mass_form = 'explicit' with {text}; at the void-fraction "
            f"bound ({m.voidfraction_min:g}) the one-cell model of the explicit form alone "
            f"grows x {lo:.3g} to {hi:.3g} a coupling step (physics/coupling_modes.py); "
            f"forked into the thesis tank so, Table 8's {case} diverged in {when}; "
            "'implicit' is the same force without the lag" for text, case, when in why]


def preflight(spec: CaseSpec, need_solver: bool = True) -> tuple[list[Issue], list[str]]:
    """(refusals, warnings) for ``spec``."""
    issues: list[Issue] = [*mesh_size_issues(spec), *schedule_issues(spec)]
    warnings: list[str] = []
    for key, (need, why) in FORCE_NEEDS.items():
        on = getattr(spec.models, key.split(".")[1])
        if on and not getattr(spec.models, need.split(".")[1]):
            issues.append(Issue(key, True, why, f"{need} = true",
                                f"set {need} = true, or switch {key} off"))
    if spec.models.spin_coupling and spec.models.implicit_particle_drag:
        issues.append(Issue("models.spin_coupling", True, "LIGGGHTS 3.8's implicit "
                            "couple/cfd/force ignores the fluid's torque",
                            "false with implicit_particle_drag = true",
                            "set implicit_particle_drag = false for spin coupling"))
    if spec.models.turbulent_drag != "none" and spec.models.turbulence == "laminar":
        issues.append(Issue("models.turbulent_drag", spec.models.turbulent_drag,
                            "the correction reads the turbulent dissipation rate, which a "
                            "laminar liquid does not have", "'none' with turbulence = "
                            "'laminar'", "set models.turbulence = 'realizableKE' or "
                            "turbulent_drag = 'none'"))
    if (spec.models.turbulent_drag != "none" and spec.models.virtual_mass
            and spec.models.virtual_mass_form == "explicit"):
        issues.append(Issue("models.virtual_mass_form", "explicit",
                            "a turbulent drag correction makes the drag stiff, and the "
                            "explicit virtual mass then diverges (the thesis tank: Brucato in "
                            "25 coupling steps, Pinelli in 482, "
                            "validation/thesis-550rpm/turbulent_drag_screen.json)",
                            "'implicit' with turbulent_drag",
                            "set models.virtual_mass_form = 'implicit', or virtual_mass = "
                            "false"))
    warnings.extend(virtual_mass_warnings(spec))
    tools = [*mesher_tools(spec), "checkMesh", "decomposePar", "mpirun"]
    if spec.schedule.initial_flow in ("steady", "steady-transient"):
        tools.append("simpleFoam")
    for tool in tools:
        if shutil.which(tool) is None:
            issues.append(Issue("<toolchain>", tool, "not found on PATH", "",
                                "run `make toolchain`"))
    if need_solver:
        try:
            solver_path()
        except ToolError as err:
            issues.append(Issue("<toolchain>", "stirtankDemFoam", str(err), "", "make solver"))
    if estimated_law(spec) != spec.models.drag:
        warnings.append(f"models.drag = {spec.models.drag!r} (models.libraries) has no Python "
                        "estimate: the time-step and response checks use "
                        f"{estimated_law(spec)} instead")
    if plan(spec).coupled:
        judged = judge(case_setup(spec))
        issues.extend(judged.refusals())
        warnings.extend(judged.warnings)
    return issues, warnings


#: Setup field -> TOML key path
KEYS = {
    "dp": "particles.diameter", "rho_p": "particles.density", "rho_f": "fluid.density",
    "mu": "fluid.viscosity", "youngs_modulus": "particles.youngs_modulus",
    "restitution": "particles.restitution",
    "dt_dem": "numerics.dem_dt", "dt_cfd": "numerics.cfd_dt",
    "cell_size": "numerics.mesh_size", "void_fraction_model": "models.void_fraction",
    "smoothing_length": "models.smoothing_length",
    "implicit_particle_drag": "models.implicit_particle_drag",
}


def case_setup(spec: CaseSpec) -> Setup:
    """The numbers of ``spec`` that pre-flight judges. Slip = settling speed u_t (single
    particle, the drag law of the case); collision speed from u_t and the impeller's
    dissipation (``physics.stability.collision_speed``)."""
    from stirtank_orchestrator.mesh.gmsh_tet import bulk_size

    p, f, m, n = spec.particles, spec.fluid, spec.models, spec.numerics
    pl = plan(spec)
    law = estimated_law(spec)
    keys = dict(KEYS)
    if n.dem_dt is None:
        keys["dt_dem"] = "numerics.dem_dt_rayleigh_fraction"
    if n.mesh_size is None:
        keys["cell_size"] = "numerics.mesh_level"
    return Setup(
        dp=p.diameter, rho_p=p.density, rho_f=f.density, mu=f.viscosity,
        youngs_modulus=p.youngs_modulus, poisson_ratio=p.poisson_ratio, dt_dem=pl.dem_dt,
        dt_cfd=n.cfd_dt, cell_size=bulk_size(spec), void_fraction_model=m.void_fraction,
        smoothing_length=m.smoothing_length, implicit_particle_drag=m.implicit_particle_drag,
        collision_speed=case_collision_speed(spec), slip_speed=settling_slip(spec),
        blade_speed=pl.tip_speed, dem_box_volume=dem_box_volume(spec),
        dem_skin=SKIN_OVER_DIAMETER * p.diameter, dem_bin=neighbour_bin(p.diameter),
        restitution=p.restitution, contact_model=p.contact_model, drag=law,
        voidfraction_min=m.voidfraction_min, keys=keys)


def dem_box_volume(spec: CaseSpec) -> float:
    """Volume of the LIGGGHTS box the generator writes: the tank padded by 2 d_p."""
    pad = PAD_OVER_DIAMETER * spec.particles.diameter
    side = spec.tank.diameter + 2 * pad
    return side * side * (spec.tank.liquid_height + 2 * pad)
