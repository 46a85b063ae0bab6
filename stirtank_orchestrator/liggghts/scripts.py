"""Write LIGGGHTS input scripts from ``liggghts_inputs/``.

The scripts end without a ``run``: the coupled solver issues every run itself (the first,
a one-step set-up, right after reading the script).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from stirtank_orchestrator.templates import LIGGGHTS_TEMPLATES, render

WALL_MODEL = "model hertz tangential history rolling_friction cdt"


@dataclass(frozen=True)
class GranModel:
    """A granular contact as LIGGGHTS takes it: the model words, then keyword settings,
    which a pair style reads after every model and a wall after its mesh or primitive."""

    models: str
    settings: str = ""

    def _tail(self) -> str:
        return f" {self.settings}" if self.settings else ""

    def pair_style(self) -> str:
        return f"pair_style      gran {self.models}{self._tail()}"

    def wall(self, name: str, where: str) -> str:
        return f"fix {name} all wall/gran {self.models} {where}{self._tail()}"


HERTZ = GranModel(WALL_MODEL)
#: the linear contact (``physics.contact``): stiffness and damping given, not derived;
#: its normal force never attractive (the dashpot would pull as a contact parts)
LINEAR = GranModel("model hooke/stiffness tangential history rolling_friction cdt",
                   "limitForce on")
# LIGGGHTS wants large primes as seeds
SEEDS = (15485863, 32452843, 49979693)


@dataclass(frozen=True)
class Contact:
    """Hertz-Mindlin material (thesis Table 7 defaults)."""

    youngs_modulus: float = 1.0e7
    poisson_ratio: float = 0.25
    restitution: float = 0.9
    sliding_friction: float = 0.3
    rolling_friction: float = 0.1


def plane_walls(lo: Sequence[float], hi: Sequence[float], axes: str) -> str:
    """Flat walls on both faces of each axis in ``axes`` (e.g. "z" or "xyz")."""
    lines = []
    for axis in axes:
        i = "xyz".index(axis)
        for side, value in (("lo", lo[i]), ("hi", hi[i])):
            lines.append(
                f"fix wall{axis}{side} all wall/gran {WALL_MODEL} primitive type 1 "
                f"{axis}plane {value!r}"
            )
    return "\n".join(lines)


def single_particles(positions: Sequence[Sequence[float]], diameter: float, density: float) -> str:
    """Particles at given positions (for the lone-particle scenes)."""
    lines = [f"create_atoms 1 single {x!r} {y!r} {z!r} units box" for x, y, z in positions]
    lines.append(f"set group all diameter {diameter!r} density {density!r}")
    lines.append("velocity all set 0 0 0 units box")
    return "\n".join(lines)


def packed_particles(
    region_lo: Sequence[float],
    region_hi: Sequence[float],
    diameter: float,
    density: float,
    count: int,
) -> str:
    """``count`` non-overlapping particles at random in a box region, inserted at once."""
    (x0, y0, z0), (x1, y1, z1) = region_lo, region_hi
    return "\n".join(
        [
            f"region ins block {x0!r} {x1!r} {y0!r} {y1!r} {z0!r} {z1!r} units box",
            f"fix pts all particletemplate/sphere {SEEDS[0]} atom_type 1 density constant "
            f"{density!r} radius constant {diameter / 2!r}",
            f"fix pdd all particledistribution/discrete {SEEDS[1]} 1 pts 1.0",
            f"fix ins all insert/pack seed {SEEDS[2]} distributiontemplate pdd "
            f"insert_every once overlapcheck yes all_in yes particles_in_region {count} "
            "region ins",
        ]
    )


def force_fix_options(implicit_drag: bool, spin_coupling: bool) -> str:
    """What follows ``couple/cfd/force`` in the fix line: the implicit variant, and the
    spin exchange (omega out, hdtorque in) asked for by name when the fluid needs it.

    LIGGGHTS 3.8 registers omega and hdtorque by default; without spin coupling the solver
    never pulls omega nor pushes a torque, so the default line is kept (hdtorque stays 0).
    Its ``/implicit`` variant ignores the pushed torque: spin coupling needs the explicit
    particle drag (refused at pre-flight and by the solver otherwise).
    """
    return ("/implicit" if implicit_drag else "") + (" transfer_torque yes" if spin_coupling
                                                     else "")


#: LIGGGHTS 3.8's own bounds on Young's modulus in SI units; outside them the run stops
#: unless the script says it means it (``soft_particles yes`` / ``hard_particles yes``)
LIGGGHTS_Y_SOFT = 5e6
LIGGGHTS_Y_HARD = 1e9


def contact_range_command(youngs_modulus: float) -> str:
    """The override LIGGGHTS needs for a modulus outside 5 MPa - 1 GPa, else a comment.

    Why: the guard exists to catch unit mistakes; our moduli are validated SI values, and
    the thesis itself runs 1 MPa (case 3F). The pre-flight judges the step and the
    overlap instead (Rayleigh, Hertz contact time, Hertz overlap).
    """
    if youngs_modulus < LIGGGHTS_Y_SOFT:
        return "soft_particles  yes  # Y below LIGGGHTS' 5 MPa guard, on purpose"
    if youngs_modulus > LIGGGHTS_Y_HARD:
        return "hard_particles  yes  # Y above LIGGGHTS' 1 GPa guard, on purpose"
    return "# Y inside LIGGGHTS' 5 MPa - 1 GPa guard: no override"


def write_box_script(
    path: Path,
    lo: Sequence[float],
    hi: Sequence[float],
    periodic: str,
    particles: str,
    dem_time_step: float,
    contact: Contact,
    gravity: Sequence[float],
    dump_every: int,
    implicit_drag: bool = False,
    skin: float | None = None,
    spin_coupling: bool = False,
    integrate: bool = True,
) -> Path:
    """The box scene: walls on non-periodic axes, given particles, dumps every N steps.

    ``spin_coupling``: omega to the fluid, the fluid's torque back (transfer_torque);
    ``integrate=False`` freezes the particles at their set position, velocity and spin
    (no integrator), for scenes that prescribe the particle motion.
    """
    g = sum(c * c for c in gravity) ** 0.5
    direction = " ".join(repr(c / g) for c in gravity) if g > 0 else "0 0 -1"
    boundary = " ".join("p" if axis in periodic else "f" for axis in "xyz")
    walls = plane_walls(lo, hi, "".join(a for a in "xyz" if a not in periodic))
    dump = (
        f"dump dmp all custom {dump_every} DEM/post/dump*.liggghts "
        "id type x y z vx vy vz omegax omegay omegaz radius"
    )
    text = render(
        LIGGGHTS_TEMPLATES / "box.in",
        boundary=boundary,
        x0=lo[0], y0=lo[1], z0=lo[2], x1=hi[0], y1=hi[1], z1=hi[2],
        skin=skin if skin is not None else 0.001,
        dem_time_step=dem_time_step,
        g_magnitude=g,
        g_direction=direction,
        walls=walls,
        particles=particles,
        force_variant=force_fix_options(implicit_drag, spin_coupling),
        integrator="fix integr all nve/sphere" if integrate else
        "# particles frozen: no integrator (prescribed motion)",
        dump=dump,
        contact_range=contact_range_command(contact.youngs_modulus),
        **contact.__dict__,
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    (path.parent / "DEM" / "post").mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path
