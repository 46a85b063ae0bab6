"""Analytic references: terminal velocity, Ergun, minimum fluidization, Richardson-Zaki."""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from stirtank_orchestrator.physics.drag import drag_coefficient

G = 9.81


def terminal_velocity(law: str, eps: float, dp: float, rho_p: float, rho_f: float, mu: float,
                      g: float = G) -> float:
    """Slip speed at which the drag law balances weight minus buoyancy [m/s]."""
    vp = math.pi * dp**3 / 6.0
    weight = (rho_p - rho_f) * vp * g

    def balance(w: float) -> float:
        return drag_coefficient(law, eps, w, dp, rho_f, mu) * w - weight

    return brentq(balance, 1e-9, 100.0, xtol=1e-14, rtol=1e-13)


def settling_history(law: str, eps: float, dp: float, rho_p: float, rho_f: float, mu: float,
                     t: np.ndarray, g: float = G, cvm: float = 0.0,
                     start: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Speed of a particle in still fluid, (m + cvm m_f) dv/dt = (m - m_f) g - K v (the
    added mass of a fixed coefficient), from ``start`` = (time, speed): at rest at 0 unless
    given."""
    vp = math.pi * dp**3 / 6.0
    m = (rho_p + cvm * rho_f) * vp

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        w = max(y[0], 0.0)
        return [((rho_p - rho_f) * vp * g - drag_coefficient(law, eps, w, dp, rho_f, mu) * w) / m]

    sol = solve_ivp(rhs, (start[0], float(t[-1])), [start[1]], t_eval=t, rtol=1e-10,
                    atol=1e-12)
    return sol.y[0]


def ergun_pressure_gradient(u0: float, eps: float, dp: float, rho: float, mu: float) -> float:
    """Ergun (1952): pressure drop per bed length [Pa/m] at superficial velocity u0."""
    return (
        150.0 * mu * (1 - eps) ** 2 / (eps**3 * dp**2) * u0
        + 1.75 * rho * (1 - eps) / (eps**3 * dp) * u0 * abs(u0)
    )


def bed_weight_per_area(n: int, dp: float, rho_p: float, rho_f: float, area: float,
                        g: float = G) -> float:
    """Buoyant weight of a bed per cross-section [Pa]: what a fluidized bed's Δp must be."""
    return n * math.pi * dp**3 / 6.0 * (rho_p - rho_f) * g / area


def minimum_fluidization_velocity(eps_mf: float, dp: float, rho_p: float, rho_f: float,
                                  mu: float, g: float = G) -> float:
    """Superficial velocity where Ergun's Δp/L equals the bed's buoyant weight per volume."""
    target = (1 - eps_mf) * (rho_p - rho_f) * g
    return brentq(lambda u: ergun_pressure_gradient(u, eps_mf, dp, rho_f, mu) - target,
                  1e-9, 10.0, xtol=1e-14)


def richardson_zaki_exponent(re_t: float) -> float:
    """Rowe (1987) fit of the Richardson-Zaki exponent over all regimes:
    n = (4.7 + 0.41 Re_t^0.75)/(1 + 0.175 Re_t^0.75), Re_t of the lone terminal velocity."""
    x = re_t**0.75
    return (4.7 + 0.41 * x) / (1.0 + 0.175 * x)


def richardson_zaki_velocity(eps: float, u_t: float, n: float) -> float:
    """Batch settling velocity of a uniform suspension (lab frame): u_t eps^n."""
    return u_t * eps**n
