"""What follows from the case file: liquid volume, particle count, X_t, masses, time steps.

Why derived, not typed in: the thesis states 5 wt% and quotes both a count (62,904) and a
volume fraction (2.16 %) that do not quite agree with each other; deriving both from the
geometry's own liquid volume keeps every number in a case consistent with its tank.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from stirtank_orchestrator.case_model.model import CaseSpec, Impeller, Particles

#: blade boxes start this fraction of the hub radius inside the hub (a clean fuse)
BLADE_ROOT_IN_HUB = 0.5


def rayleigh_time_step(p: Particles) -> float:
    """Rayleigh wave time step of the particle (Li et al. 2005; LIGGGHTS/EDEM guidance)."""
    shear = p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio))
    radius = 0.5 * p.diameter
    return math.pi * radius * math.sqrt(p.density / shear) / (0.1631 * p.poisson_ratio + 0.8766)


def blade_box(imp: Impeller) -> tuple[float, float, float]:
    """(radial length, chord width, thickness) of one blade box, root inside the hub."""
    r_hub = 0.5 * imp.hub_diameter
    root = BLADE_ROOT_IN_HUB * r_hub
    return 0.5 * imp.diameter - root, imp.blade_width, imp.blade_thickness


def blade_half_height(imp: Impeller) -> float:
    """Half the vertical extent of a pitched blade box."""
    phi = math.radians(imp.pitch_angle)
    return 0.5 * (imp.blade_width * math.sin(phi) + imp.blade_thickness * math.cos(phi))


def blade_tip_radius(imp: Impeller) -> float:
    """Largest radius the blade box reaches (its outer corners)."""
    _, w, t = blade_box(imp)
    return math.hypot(0.5 * imp.diameter, 0.5 * math.hypot(w, t))


def internals_volume(spec: CaseSpec) -> dict[str, float]:
    """Volumes [m3] of what stands in the liquid: baffles, shaft, hub, blades."""
    h = spec.tank.liquid_height
    b = spec.baffles
    out = {"baffles": b.count * b.width * b.thickness * h}
    imp = spec.impeller
    if imp is None:
        return out | {"shaft": 0.0, "hub": 0.0, "blades": 0.0}
    r_hub, r_shaft = 0.5 * imp.hub_diameter, 0.5 * imp.shaft_diameter
    hub_top = imp.clearance + 0.5 * imp.hub_height
    length, w, t = blade_box(imp)
    outside_hub = length - (r_hub - BLADE_ROOT_IN_HUB * r_hub)
    out["shaft"] = math.pi * r_shaft**2 * max(0.0, h - hub_top)
    out["hub"] = math.pi * r_hub**2 * imp.hub_height
    out["blades"] = imp.blades * outside_hub * w * t
    return out


def liquid_volume(spec: CaseSpec) -> float:
    """Tank volume below the free surface, less everything that stands in it."""
    tank = math.pi * spec.tank.radius**2 * spec.tank.liquid_height
    return tank - sum(internals_volume(spec).values())


@dataclass(frozen=True)
class Plan:
    """The numbers a case will run with (``stirtank check`` prints them)."""

    liquid_volume: float  # m3
    internals_volume: float  # m3
    liquid_mass: float  # kg
    n_particles: int
    particle_volume: float  # m3, all particles
    solids_mass: float  # kg
    weight_fraction: float
    x_t: float  # solids volume / liquid volume
    omega: float  # rad/s (magnitude)
    reynolds: float  # N D^2 rho / mu (Eq. 39)
    tip_speed: float  # m/s
    dem_dt: float  # s
    rayleigh_dt: float  # s
    rayleigh_fraction: float
    cfd_dt: float  # s
    dem_steps_per_cfd: float
    coupled: bool

    def to_dict(self) -> dict[str, float | int | bool]:
        return asdict(self)


def plan(spec: CaseSpec) -> Plan:
    """Every derived number of ``spec`` (assumes single-section validation passed)."""
    p, f = spec.particles, spec.fluid
    v_liq = liquid_volume(spec)
    v_one = math.pi * p.diameter**3 / 6.0
    if p.count is not None:
        count = p.count
    elif p.volume_fraction is not None:
        count = round(p.volume_fraction * v_liq / v_one)
    else:
        w = p.weight_fraction or 0.0
        solids = w * f.density * v_liq / (p.density * (1.0 - w))
        count = round(solids / v_one)
    solids_mass = count * v_one * p.density
    liquid_mass = f.density * v_liq
    t_r = rayleigh_time_step(p)
    n = spec.numerics
    if n.dem_dt is not None:
        dem_dt = n.dem_dt
    else:
        # the largest step within the fraction that divides cfd_dt a whole number of times
        dem_dt = n.cfd_dt / math.ceil(n.cfd_dt / ((n.dem_dt_rayleigh_fraction or 1.0) * t_r))
    imp = spec.impeller
    omega = imp.omega if imp else 0.0
    return Plan(
        liquid_volume=v_liq,
        internals_volume=sum(internals_volume(spec).values()),
        liquid_mass=liquid_mass,
        n_particles=count,
        particle_volume=count * v_one,
        solids_mass=solids_mass,
        weight_fraction=solids_mass / (solids_mass + liquid_mass),
        x_t=count * v_one / v_liq,
        omega=omega,
        reynolds=(imp.rpm / 60.0 * imp.diameter**2 * f.density / f.viscosity) if imp else 0.0,
        tip_speed=omega * 0.5 * imp.diameter if imp else 0.0,
        dem_dt=dem_dt,
        rayleigh_dt=t_r,
        rayleigh_fraction=dem_dt / t_r,
        cfd_dt=spec.numerics.cfd_dt,
        dem_steps_per_cfd=spec.numerics.cfd_dt / dem_dt if dem_dt > 0 else math.inf,
        coupled=count > 0,
    )
