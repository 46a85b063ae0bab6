"""Time and length scales that decide whether a CFD-DEM set-up can hold (thesis §2.3, §4.2).

Pure functions; the pre-flight checks (``stirtank_orchestrator.numerical_limits``) turn them into
refusals and warnings.
"""

from __future__ import annotations

import math


def shear_modulus(youngs_modulus: float, poisson_ratio: float) -> float:
    return youngs_modulus / (2.0 * (1.0 + poisson_ratio))


def rayleigh_time_step(dp: float, rho_p: float, youngs_modulus: float,
                       poisson_ratio: float) -> float:
    """Rayleigh time step (thesis Eq. 7): pi R sqrt(rho/G) / (0.1631 nu + 0.8766)."""
    g = shear_modulus(youngs_modulus, poisson_ratio)
    return math.pi * (dp / 2) * math.sqrt(rho_p / g) / (0.1631 * poisson_ratio + 0.8766)


def _equal_sphere_pair(dp: float, rho_p: float, youngs_modulus: float,
                       poisson_ratio: float) -> tuple[float, float, float]:
    """Effective mass, radius and modulus of two equal spheres in Hertz contact."""
    m = rho_p * math.pi * dp**3 / 6
    return m / 2, dp / 4, youngs_modulus / (2 * (1 - poisson_ratio**2))


def hertz_contact_time(dp: float, rho_p: float, youngs_modulus: float, poisson_ratio: float,
                       impact_speed: float) -> float:
    """Duration of a Hertzian impact of two equal spheres at ``impact_speed`` (Johnson 1985):
    t_c = 2.87 (m*^2 / (R* Y*^2 v))^(1/5), m* = m/2, R* = R/2, Y* = Y / (2 (1 - nu^2))."""
    m_eff, r_eff, y_eff = _equal_sphere_pair(dp, rho_p, youngs_modulus, poisson_ratio)
    return 2.87 * (m_eff**2 / (r_eff * y_eff**2 * max(impact_speed, 1e-6))) ** 0.2


def hertz_max_overlap(dp: float, rho_p: float, youngs_modulus: float, poisson_ratio: float,
                      impact_speed: float) -> float:
    """Deepest overlap of a Hertzian impact of two equal spheres (Johnson 1985):
    delta = (15 m* v^2 / (16 Y* sqrt(R*)))^(2/5), same m*, R*, Y* as the contact time.
    Soft contacts are cheap (long steps) until the spheres overlap so much that the
    void fraction and the contact law stop meaning anything."""
    m_eff, r_eff, y_eff = _equal_sphere_pair(dp, rho_p, youngs_modulus, poisson_ratio)
    return (15 * m_eff * impact_speed**2 / (16 * y_eff * math.sqrt(r_eff))) ** 0.4


def particle_response_time(dp: float, rho_p: float, rho_f: float, mu: float,
                           slip_speed: float) -> float:
    """Drag relaxation time with the Schiller-Naumann correction: how fast a particle forgets
    its slip. rho_p d^2 / (18 mu (1 + 0.15 Re^0.687))."""
    re = rho_f * dp * slip_speed / mu
    return rho_p * dp**2 / (18 * mu * (1 + 0.15 * re**0.687))


#: turbulent power number of a 4-blade 45 deg pitched-blade turbine (Chapple et al. 2002)
POWER_NUMBER_PBT = 1.27
#: dissipation in the impeller region over the tank mean (Wu & Patterson 1989: 5-10)
IMPELLER_DISSIPATION_RATIO = 10.0


def impeller_dissipation(rpm: float, diameter: float, liquid_volume: float,
                         power_number: float = POWER_NUMBER_PBT) -> float:
    """Turbulent dissipation rate near the impeller [W/kg]: ratio x Po N^3 D^5 / V."""
    n = rpm / 60.0
    return IMPELLER_DISSIPATION_RATIO * power_number * n**3 * diameter**5 / liquid_volume


def collision_speed(settling_speed: float, dp: float, dissipation: float) -> float:
    """Relative speed of two neighbouring particles carried by a turbulent liquid: the
    settling slip plus the inertial-range velocity difference across one diameter,
    (eps d)^(1/3). It sets the particle-particle Hertz contact time; the impeller tip
    speed only applies to the few particles that meet a blade edge."""
    return settling_speed + (max(dissipation, 0.0) * dp) ** (1.0 / 3.0)
