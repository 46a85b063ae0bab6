"""Pre-flight checks: refuse a set-up that cannot hold before anything is written or run.

Each refusal names the field, its value, the limit and what to change. Some problems have
a remedy that changes nothing the user asked for physically; those are applied and said
(explicit particle drag for particles faster than the coupling interval becomes implicit).

Limits (thesis §4.2, Eq. 7, Eq. 25):
- dt_cfd/dt_dem a whole number in [10, 1000] (checked by the parameters themselves);
- dt_dem <= 0.5 of the Rayleigh step (the thesis ran at 37 %) and <= 1/10 of the Hertz
  contact time at the scene's impact speed (a contact must span ten steps or more);
- cell size / d_p: warn below 5 (Eq. 25); refuse below 3 with the centre void fraction and
  below 1.5 with the divided one, unless smoothing over >= 1 diameter is on;
- particle response time below the coupling interval with explicit particle drag: switched
  to implicit particle drag.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from stirtank_orchestrator.physics.stability import (
    hertz_contact_time,
    particle_response_time,
    rayleigh_time_step,
)

RAYLEIGH_FRACTION_MAX = 0.5
STEPS_PER_CONTACT_MIN = 10
CELL_RATIO_WARN = 5.0
CELL_RATIO_MIN = {"centre": 3.0, "divided": 1.5}
POISSON = 0.25


class PreflightError(ValueError):
    """One or more refusals; the message lists each with its fix."""


@dataclass
class PreflightReport:
    """Scene parameters (a frozen dataclass with dp, rho_p, rho_f, mu, dt_dem, dt_cfd,
    youngs_modulus, cell_size, void_fraction_model, smoothing_length,
    implicit_particle_drag), possibly remedied, with what was said about them."""

    parameters: Any
    warnings: list[str] = field(default_factory=list)
    changes: list[str] = field(default_factory=list)
    figures: dict[str, float] = field(default_factory=dict)


def check(p: Any, impact_speed: float, slip_speed: float) -> PreflightReport:
    """Judge a scene; return the (possibly remedied) parameters or raise PreflightError."""
    errors: list[str] = []
    report = PreflightReport(parameters=p)

    t_r = rayleigh_time_step(p.dp, p.rho_p, p.youngs_modulus, POISSON)
    t_c = hertz_contact_time(p.dp, p.rho_p, p.youngs_modulus, POISSON, impact_speed)
    report.figures.update(rayleigh_time_step=t_r, hertz_contact_time=t_c,
                          rayleigh_fraction=p.dt_dem / t_r)
    if p.dt_dem > RAYLEIGH_FRACTION_MAX * t_r:
        errors.append(
            f"dt_dem = {p.dt_dem:.3g} s is {p.dt_dem / t_r:.0%} of the Rayleigh step "
            f"{t_r:.3g} s (limit {RAYLEIGH_FRACTION_MAX:.0%}, Eq. 7): set dt_dem <= "
            f"{RAYLEIGH_FRACTION_MAX * t_r:.3g} s or lower youngs_modulus"
        )
    if p.dt_dem > t_c / STEPS_PER_CONTACT_MIN:
        errors.append(
            f"dt_dem = {p.dt_dem:.3g} s resolves a Hertz contact ({t_c:.3g} s at "
            f"{impact_speed:.3g} m/s) in {t_c / p.dt_dem:.1f} steps (limit "
            f"{STEPS_PER_CONTACT_MIN}): set dt_dem <= {t_c / STEPS_PER_CONTACT_MIN:.3g} s"
        )

    ratio = p.cell_size / p.dp
    report.figures["cell_to_particle"] = ratio
    smoothed = p.smoothing_length >= 1.0
    floor = CELL_RATIO_MIN[p.void_fraction_model]
    if ratio < floor and not smoothed:
        errors.append(
            f"cell_size/dp = {ratio:.2f} below {floor} for the {p.void_fraction_model} void "
            "fraction (Eq. 25): coarsen the mesh, use void_fraction_model=divided, or set "
            "smoothing_length >= 1 (diameters)"
        )
    elif ratio < CELL_RATIO_WARN:
        report.warnings.append(
            f"cell_size/dp = {ratio:.2f} below {CELL_RATIO_WARN} (Eq. 25): void fraction and "
            "drag are under-resolved per cell" + ("; smoothing is on" if smoothed else "")
        )

    tau = particle_response_time(p.dp, p.rho_p, p.rho_f, p.mu, slip_speed)
    report.figures["particle_response_time"] = tau
    if tau < p.dt_cfd and not p.implicit_particle_drag:
        report.parameters = replace(p, implicit_particle_drag=True)
        report.changes.append(
            f"particle response time {tau:.3g} s is shorter than the coupling interval "
            f"dt_cfd = {p.dt_cfd:.3g} s: explicit particle drag would overshoot, so "
            "implicit_particle_drag is switched on"
        )

    if errors:
        raise PreflightError("pre-flight refused the set-up:\n  - " + "\n  - ".join(errors))
    return report
