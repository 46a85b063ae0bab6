"""The case's bead collisions: the speed they happen at, and the linear contact that
stands in for Hertz when it is asked for (``particles.contact_model``).

Why one place: the pre-flight judges the DEM step by the contacts at this speed, and the
LIGGGHTS script's linear contact takes its stiffness from the Hertz contact at the same
speed; both must read the same number.
"""

from __future__ import annotations

from stirtank_orchestrator.case_model import CaseSpec, plan
from stirtank_orchestrator.physics.contact import LinearContact, linear_contact
from stirtank_orchestrator.physics.references import terminal_velocity
from stirtank_orchestrator.physics.stability import collision_speed, impeller_dissipation


def estimated_law(spec: CaseSpec) -> str:
    """The drag law the pre-flight's estimates use: the case's, or for a model of the
    user's library (no Python copy) the default law (a warning says so)."""
    from stirtank_orchestrator.case_model import registry
    from stirtank_orchestrator.physics.drag import DRAG_LAWS

    return spec.models.drag if spec.models.drag in DRAG_LAWS else registry.default("drag")


def settling_slip(spec: CaseSpec) -> float:
    """A lone bead's settling speed in the case's liquid, at its drag law [m/s]."""
    p, f = spec.particles, spec.fluid
    rho_p = max(p.density, f.density * (1 + 1e-6))  # neutrally buoyant: no settling slip
    return terminal_velocity(estimated_law(spec), 1.0, p.diameter, rho_p, f.density,
                             f.viscosity)


def case_collision_speed(spec: CaseSpec) -> float:
    """Relative speed of neighbouring beads: settling slip plus the turbulent velocity
    difference across a diameter at the impeller's dissipation
    (``physics.stability.collision_speed``)."""
    imp = spec.impeller
    eps = impeller_dissipation(imp.rpm, imp.diameter, plan(spec).liquid_volume) if imp else 0.0
    return collision_speed(settling_slip(spec), spec.particles.diameter, eps)


def case_linear_contact(spec: CaseSpec) -> LinearContact:
    """The ``hooke/stiffness`` contact of the case's beads (``physics.contact``), its
    damping set for LIGGGHTS' integration at the case's DEM step."""
    p = spec.particles
    return linear_contact(p.diameter, p.density, p.youngs_modulus, p.poisson_ratio,
                          p.restitution, case_collision_speed(spec), plan(spec).dem_dt)
