"""The LIGGGHTS script of a stirred-tank case, from ``liggghts_inputs/stirred_tank.in``.

Walls: the tank tube and bottom are LIGGGHTS primitives (``zcylinder``, ``zplane 0``; with
an inflow the bottom plane is the distributor that holds the bed; the cylinder is the CFD
mesh's inscribed one, ``mesh.inscribed``, so no bead centre leaves the cells); baffles
and impeller + shaft are coarse analytic meshes (``meshes/*.stl``,
``geometry.surfaces.liggghts_walls``), not the CFD boundary: LIGGGHTS' mesh fixes cost
time per triangle on every step and every ``run``. The impeller mesh turns about the same
axis, with the same sense and speed as the MRF zone (``axis`` by the right-hand rule,
``period = 2 pi / omega``). The free surface is a flat wall for the particles: the liquid
ends there, so a particle above it would be lost to the coupling.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from stirtank_orchestrator.case.contact import case_linear_contact
from stirtank_orchestrator.case.insertion import (
    INSERTION_FIX,
    SETUP_STEP,
    insertion_band,
    pack_command,
    packed_in_script,
)
from stirtank_orchestrator.case.openfoam_files import GRAVITY, omega_period, vec
from stirtank_orchestrator.case_model.derived import Plan
from stirtank_orchestrator.case_model.model import CaseSpec
from stirtank_orchestrator.geometry.stl import write_ascii_stl
from stirtank_orchestrator.geometry.surfaces import liggghts_walls
from stirtank_orchestrator.geometry.tank import TANK, TankGeometry
from stirtank_orchestrator.liggghts.scripts import (
    HERTZ,
    LINEAR,
    SEEDS,
    GranModel,
    contact_range_command,
    force_fix_options,
)
from stirtank_orchestrator.mesh.inscribed import inscribed_radius
from stirtank_orchestrator.templates import LIGGGHTS_TEMPLATES, render

#: neighbour skin over d_p, and the box's padding beyond the tank in d_p
SKIN_OVER_DIAMETER = 0.5
PAD_OVER_DIAMETER = 2.0
#: the resumed script's step count, read by the solver (bridge/liggghtsBridge.C)
RESET_STEP_VARIABLE = "stirtank_reset_step"


def neighbour_bin(diameter: float) -> float:
    """LIGGGHTS' neighbour bin: the neighbour cutoff itself (contact at d_p, plus the skin).

    Why: LIGGGHTS' default, half the cutoff, makes each bead scan a 5-bin-wide stencil,
    mostly empty bins at a few vol% of solids; bins of the cutoff scan 27. The pairs found
    are the same, in another order. On the thesis run's suspended state (62,904 beads, one
    rank, 2,000 DEM steps) the neighbour builds took 12.8 s against 7.6 s and the run 30.4 s
    against 23.2 s; bins of 0.67x, 1.17x and 1.33x the cutoff were slower (docs/scaling.md,
    "Neighbour bins as wide as the neighbour cutoff")."""
    return (1.0 + SKIN_OVER_DIAMETER) * diameter

MESH_DIR = "meshes"
#: what ``write_walls`` measured (the tube radius), beside the wall files
WALLS_FILE = "walls.json"
def bed_height(spec: CaseSpec, geo: TankGeometry, plan: Plan) -> float:
    """Height [m] of the bed packed at t = 0: the charge at ``initial_bed_fraction`` over
    the bottom annulus the band spans (0 without a bed)."""
    f = spec.schedule.initial_bed_fraction
    if f <= 0:
        return 0.0
    r_in, r_out, _, _ = insertion_band(spec, geo)
    r_in = 0.0 if geo.stirred else r_in  # the shaft ends at the hub, above the bed
    solids = plan.n_particles * math.pi * spec.particles.diameter**3 / 6.0
    return solids / (f * math.pi * (r_out**2 - r_in**2))


def _bed(spec: CaseSpec, geo: TankGeometry, plan: Plan) -> list[str]:
    """The bottom cylinder the whole charge is packed in, in before the first step.

    ``particles_in_region`` rather than ``volumefraction_region``: the count stays the
    plan's exactly, and the region's height (``bed_height``) makes it the asked fraction.
    A bed that settles is packed and settled here; one that does not is the solver's one
    set-up batch (``case.insertion``).
    """
    _, r_out, _, _ = insertion_band(spec, geo)
    top = bed_height(spec, geo, plan)
    lines = [f"region ins cylinder z 0.0 0.0 {r_out!r} 0.0 {top!r} units box"]
    if not packed_in_script(spec):
        return lines
    # random trial packs no denser than ~0.32: a dry fall under gravity, before the
    # coupling's fixes exist, settles it; the step counter restarts so t = 0 is still the
    # coupled run's first step (dumps, restarts)
    steps = round(spec.schedule.initial_bed_settle / plan.dem_dt)
    return lines + [
        pack_command(INSERTION_FIX, SEEDS[2], plan.n_particles, SETUP_STEP),
        "fix settle all nve/sphere", f"run {steps}", "unfix settle",
        f"unfix {INSERTION_FIX}", "reset_timestep 0"]


def suspension_regions(spec: CaseSpec, geo: TankGeometry) -> list[tuple[float, float]]:
    """(z0, z1) slabs of the annulus a suspended start fills: the liquid below and above
    the MRF zone (no bead inside a blade or the hub), 1.5 d_p clear of bottom and top."""
    d = spec.particles.diameter
    lo, hi = 1.5 * d, geo.liquid_height - 1.5 * d
    if spec.impeller is None or spec.mrf is None:
        return [(lo, hi)]
    gap_lo = spec.impeller.clearance - 0.5 * spec.mrf.height - 1.5 * d
    gap_hi = spec.impeller.clearance + 0.5 * spec.mrf.height + 1.5 * d
    return [(z0, z1) for z0, z1 in ((lo, gap_lo), (gap_hi, hi)) if z1 > z0]


def _suspension(spec: CaseSpec, geo: TankGeometry, plan: Plan) -> list[str]:
    """The whole charge placed once through the liquid, in before the first step."""
    r_in, r_out, _, _ = insertion_band(spec, geo)
    lines, names = [], []
    for i, (z0, z1) in enumerate(suspension_regions(spec, geo)):
        outer = f"sus{i}_out" if r_in > 0 else f"sus{i}"
        lines.append(f"region {outer} cylinder z 0.0 0.0 {r_out!r} {z0!r} {z1!r} units box")
        if r_in > 0:  # clear of the shaft
            lines += [f"region sus{i}_in cylinder z 0.0 0.0 {r_in!r} {z0!r} {z1!r} side out "
                      "units box",
                      f"region sus{i} intersect 2 sus{i}_out sus{i}_in"]
        names.append(f"sus{i}")
    if len(names) > 1:
        lines.append(f"region ins union {len(names)} {' '.join(names)}")
    else:
        lines.append(f"region ins intersect 1 {names[0]}")
    return lines


def _insertion(spec: CaseSpec, geo: TankGeometry, plan: Plan, resumed: bool = False) -> str:
    """The region the beads enter and their template; the solver defines the batches'
    fixes (``case.insertion``), so a resumed script is the same but for a settled bed."""
    p, s = spec.particles, spec.schedule
    if packed_in_script(spec) and resumed:
        # the bed packed before t = 0 is in the restart file; packing again would double it
        return "# the bed packed before t = 0 is in the restart file"
    v_one = math.pi * p.diameter**3 / 6.0
    template = [
        f"fix pts all particletemplate/sphere {SEEDS[0]} atom_type 1 density constant "
        f"{p.density!r} radius constant {0.5 * p.diameter!r} "
        # LIGGGHTS' default limit refuses beads below ~0.1 mm; a tenth of ours never binds
        f"volume_limit {0.1 * v_one!r}",
        f"fix pdd all particledistribution/discrete {SEEDS[1]} 1 pts 1.0",
    ]
    if s.initial_bed_fraction > 0:
        return "\n".join(template + _bed(spec, geo, plan))
    if s.initial_suspension:
        return "\n".join(template + _suspension(spec, geo, plan))
    r_in, r_out, z0, z1 = insertion_band(spec, geo)
    lines = [f"region ins_out cylinder z 0.0 0.0 {r_out!r} {z0!r} {z1!r} units box"]
    if r_in > 0:
        lines.append(f"region ins_in cylinder z 0.0 0.0 {r_in!r} {z0!r} {z1!r} side out "
                     "units box")
        lines.append("region ins intersect 2 ins_out ins_in")
    else:
        lines[0] = lines[0].replace("ins_out", "ins", 1)
    return "\n".join(lines + template)


def write_walls(case: Path, spec: CaseSpec, geo: TankGeometry) -> list[str]:
    """Write the DEM's mesh walls to ``case/meshes/<name>.stl``; return their names.

    From the geometry and d_p (not the mesher's triangles), so both meshers, a reused mesh
    and a resumed run get the same walls; stale wall files of an older case are removed.
    ``walls.json`` records the tube radius: the polyMesh's inscribed one when there is a
    mesh, else the tank's.
    """
    folder = case / MESH_DIR
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.glob("*.stl"):
        old.unlink()
    walls = liggghts_walls(geo, spec.particles.diameter)
    for name, triangles in walls.items():
        write_ascii_stl(folder / f"{name}.stl", name, triangles)
    meshed = (case / "constant" / "polyMesh" / "faces").is_file()
    radius = min(geo.radius, inscribed_radius(case, TANK)) if meshed else geo.radius
    (folder / WALLS_FILE).write_text(json.dumps(
        {"tube_radius": radius, "tank_radius": geo.radius,
         "triangles": {name: len(t) for name, t in walls.items()}}, indent=2))
    return sorted(walls)


def tube_radius(case: Path, geo: TankGeometry) -> float:
    """The DEM tube's radius [m]: ``write_walls``'s record, else the tank's."""
    record = case / MESH_DIR / WALLS_FILE
    if record.is_file():
        return float(json.loads(record.read_text())["tube_radius"])
    return geo.radius


def contact_commands(spec: CaseSpec) -> tuple[str, GranModel]:
    """(the material properties and pair style, the wall model) of the case's contact:
    Hertz-Mindlin from Y, nu and e, or the linear contact (``case.contact``)."""
    p = spec.particles
    friction = [f"fix m4 all property/global coefficientFriction peratomtypepair 1 "
                f"{p.sliding_friction!r}",
                f"fix m5 all property/global coefficientRollingFriction peratomtypepair 1 "
                f"{p.rolling_friction!r}"]
    if p.contact_model == "hertz":
        lines = ["# Hertz-Mindlin with Coulomb limit and rolling friction (thesis Eqs. 40-52, "
                 "Table 7)",
                 f"fix m1 all property/global youngsModulus peratomtype {p.youngs_modulus!r}",
                 f"fix m2 all property/global poissonsRatio peratomtype {p.poisson_ratio!r}",
                 f"fix m3 all property/global coefficientRestitution peratomtypepair 1 "
                 f"{p.restitution!r}",
                 *friction, HERTZ.pair_style()]
        return "\n".join(lines), HERTZ
    c = case_linear_contact(spec)
    stiffness = ("the Hertz contact's duration at the collision speed" if c.softened == 1
                 else f"{c.softened:.3g} times softer than Hertz's, to resolve the dashpot")
    lines = [f"# Linear spring-dashpot, never attractive (limitForce): {stiffness};",
             f"# e = {c.restitution_pair:.3g} between beads at this DEM step (damping ratio "
             f"{c.zeta_pair:.4g}; at a wall, sharing the beads' type, e = "
             f"{c.restitution_wall:.3g}), Coulomb limit, rolling friction",
             f"fix m1 all property/global kn peratomtypepair 1 {c.kn!r}",
             f"fix m2 all property/global kt peratomtypepair 1 {c.kt!r}",
             f"fix m3 all property/global gamman peratomtypepair 1 {c.gamman!r}",
             f"fix m6 all property/global gammat peratomtypepair 1 {c.gammat!r}",
             *friction, LINEAR.pair_style()]
    return "\n".join(lines), LINEAR


def _walls(geo: TankGeometry, plan: Plan, stl: list[str], tube: float,
           model: GranModel = HERTZ) -> str:
    lines = [f"fix {name} all mesh/surface file {MESH_DIR}/{name}.stl type 1 "
             "curvature_tolerant yes" for name in stl]
    if "impeller" in stl:
        lines.append(f"fix spin all move/mesh mesh impeller rotate origin 0.0 0.0 0.0 "
                     f"axis {vec(geo.axis)} period {omega_period(plan)!r}")
    if stl:
        lines.append(model.wall("walls", f"mesh n_meshes {len(stl)} meshes {' '.join(stl)}"))
    lines += [model.wall("tankwall", f"primitive type 1 zcylinder {tube!r} 0.0 0.0"),
              model.wall("bottom", "primitive type 1 zplane 0.0"),
              model.wall("surface", f"primitive type 1 zplane {geo.liquid_height!r}")]
    return "\n".join(lines)


def write_script(case: Path, spec: CaseSpec, geo: TankGeometry, plan: Plan,
                 stl: list[str], restart: str | None = None,
                 restart_time: float | None = None) -> Path:
    """``case/in.liggghts`` for the case; ``stl`` names the mesh wall files in ``meshes/``
    (``write_walls``).

    With ``restart`` (a LIGGGHTS restart file, relative to the case) the script reads the
    particles back instead of creating the box, and goes to ``in.liggghts.resume``. The
    insertion batches are the solver's (``case.insertion``): it skips those before the
    checkpoint's step, so nothing is inserted twice, and the others draw as they would have.
    ``restart_time`` (given for a fork onto another DEM step only: ``case.resume``): the
    checkpoint's time; the step count is set to it over this case's DEM step, so the
    dumps' times (step x DEM step) and the batches' steps hold.
    """
    p, n = spec.particles, spec.numerics
    pad = PAD_OVER_DIAMETER * p.diameter
    box = (f"region          domain block {-geo.radius - pad!r} {geo.radius + pad!r} "
           f"{-geo.radius - pad!r} {geo.radius + pad!r} {-pad!r} "
           f"{geo.liquid_height + pad!r} units box\ncreate_box      1 domain")
    if restart is not None:
        box = f"read_restart    {restart}\nnewton          off"
    every = max(1, round(n.dump_interval / plan.dem_dt))
    # the liquid's force on each bead (couple/cfd/force's per-atom dragforce) goes with it:
    # stirtank export shows it
    dump = (f"dump dmp all custom {every} DEM/post/dump*.liggghts "
            "id type x y z vx vy vz omegax omegay omegaz radius "
            "f_dragforce[1] f_dragforce[2] f_dragforce[3]")
    if n.dump_digits > 6:  # LIGGGHTS' default is %g (6 digits)
        real = f"%.{n.dump_digits}g"
        dump += f'\ndump_modify dmp format "%d %d {" ".join([real] * 13)}"'
    contact, wall_model = contact_commands(spec)
    text = render(
        LIGGGHTS_TEMPLATES / "stirred_tank.in", box=box, skin=SKIN_OVER_DIAMETER * p.diameter,
        neighbour_bin=neighbour_bin(p.diameter),
        contact_range=contact_range_command(p.youngs_modulus), contact=contact,
        dem_time_step=plan.dem_dt, g_magnitude=GRAVITY,
        walls=_walls(geo, plan, stl, tube_radius(case, geo), wall_model),
        n_particles=plan.n_particles,
        insertion_duration=spec.schedule.insertion_duration,
        insertion=_insertion(spec, geo, plan, resumed=restart is not None),
        force_variant=force_fix_options(spec.models.implicit_particle_drag,
                                        spec.models.spin_coupling),
        dump=dump,
    )
    if restart is not None and restart_time is not None:
        # LIGGGHTS takes a restart's reset_timestep only right before a run, and the
        # solver defines fixes after the script (the explicit virtual mass's kept
        # velocity): the solver issues the reset this variable asks for at its first run
        text += ("\n# the checkpoint's time in this case's DEM steps (a fork may change the "
                 "step), set by the solver right before its first run\n"
                 f"variable        {RESET_STEP_VARIABLE} string "
                 f"{round(restart_time / plan.dem_dt)}\n")
    out = case / ("in.liggghts" if restart is None else "in.liggghts.resume")
    out.write_text(text)
    (case / "DEM" / "post").mkdir(parents=True, exist_ok=True)
    (case / "DEM" / "restart").mkdir(parents=True, exist_ok=True)
    return out
