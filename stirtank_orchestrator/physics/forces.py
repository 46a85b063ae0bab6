"""The thesis's fluid-particle forces beyond drag (Table 3, Eqs. 20-24, 53-62), in NumPy.

Why here: the verification scenes compare what the solver computed with these, written
independently of the C++ (vectors as length-3 arrays, SI units). The Basset force also
has a direct quadrature of its full history integral, the reference for the solver's
window + tail method.
"""

from __future__ import annotations

import math

import numpy as np

#: van Hinsberg window + tail: window steps and the thesis's Appendix D tail coefficients
BASSET_WINDOW = 5
BASSET_TAIL_T = (0.1, 0.3, 1.0, 3.0, 10.0, 40.0, 190.0, 1000.0, 6500.0, 50000.0)
BASSET_TAIL_A = (0.23477481312586, 0.28549576238194, 0.28479416718255, 0.26149775537574,
                 0.32056200511938, 0.35354490689146, 0.39635904496921, 0.42253908596514,
                 0.48317384225265, 0.63661146557001)


def sphere_volume(d: float) -> float:
    return math.pi * d**3 / 6


def saffman(d: float, rho: float, mu: float, u: np.ndarray, v: np.ndarray,
            curl_u: np.ndarray) -> np.ndarray:
    """Eq. 23: 1.61 d^2 (mu rho)^0.5 |w|^-0.5 (u - v) x w; zero without vorticity."""
    w = np.asarray(curl_u, float)
    mag = float(np.linalg.norm(w))
    if mag == 0:
        return np.zeros(3)
    return 1.61 * d**2 * math.sqrt(mu * rho) / math.sqrt(mag) * np.cross(u - v, w)


def magnus_thesis(d: float, rho: float, mu: float, u: np.ndarray, v: np.ndarray,
                  omega: np.ndarray, curl_u: np.ndarray) -> np.ndarray:
    """Eq. 24 on the relative rotation W = 0.5 curl u - omega."""
    ur = np.asarray(u, float) - v
    w = 0.5 * np.asarray(curl_u, float) - omega
    mag_w, mag_ur = float(np.linalg.norm(w)), float(np.linalg.norm(ur))
    if mag_w == 0 or mag_ur == 0:
        return np.zeros(3)
    re = rho * mag_ur * d / mu
    re_w = rho * mag_w * d**2 / mu
    ratio = re / re_w
    cl = 0.45 + (ratio - 0.45) * math.exp(-0.05684 * re**0.3 * re_w**0.4)
    return math.pi / 8 * d**3 * rho * ratio * cl * np.cross(w, ur)


def magnus_own_spin(d: float, rho: float, u: np.ndarray, v: np.ndarray,
                    omega: np.ndarray) -> np.ndarray:
    """Rubinow-Keller: pi/8 d^3 rho omega x (v - u), the particle's own spin alone."""
    return math.pi / 8 * d**3 * rho * np.cross(omega, np.asarray(v, float) - u)


def rotational_drag_torque(d: float, mu: float, omega: np.ndarray,
                           curl_u: np.ndarray) -> np.ndarray:
    """Stokes torque pi mu d^3 (0.5 curl u - omega) (spin coupling, thesis section 5.2.2)."""
    return math.pi * mu * d**3 * (0.5 * np.asarray(curl_u, float) - omega)


def spin_decay_time(d: float, rho_p: float, mu: float) -> float:
    """e-folding time of a sphere's spin under the Stokes torque: I/(pi mu d^3)."""
    inertia = rho_p * sphere_volume(d) * d**2 / 10
    return inertia / (math.pi * mu * d**3)


def virtual_mass_coefficient(ur: float, dur_dt: float, d: float) -> float:
    """Eq. 21 as Cvm (force = Cvm Vp rho (Du/Dt - dv/dt)): 0.5 at Ac = 0 up to 1.05."""
    ac = ur**2 / (d * abs(dur_dt)) if dur_dt != 0 else math.inf
    return 0.5 * (2.1 - 0.132 / (0.12 + ac**2))


def basset_constant(d: float, rho: float, mu: float) -> float:
    """c_B = 3/2 d^2 sqrt(pi rho mu) (Eq. 22)."""
    return 1.5 * d**2 * math.sqrt(math.pi * rho * mu)


def basset_direct(f: np.ndarray, dt: float, c_b: float) -> np.ndarray:
    """The full history integral c_B int_0^t g(tau)/sqrt(t - tau) dtau at every sample.

    ``f``: samples (n, 3) of u - v at t_k = k dt. The slope g takes the solver's nodal
    values g_k = (f_k - f_k-1)/dt (g_0 = 0, history starts at rest), linear between
    nodes; each linear piece is integrated against the kernel exactly, over the whole
    history, with no window and no tail: O(n^2), the reference only.
    """
    f = np.atleast_2d(np.asarray(f, float))
    n = len(f)
    g = np.zeros_like(f)
    g[1:] = np.diff(f, axis=0) / dt
    out = np.zeros_like(f)
    for m in range(1, n):
        # piece between nodes k-1 and k, at distances s in [(m-k) dt, (m-k+1) dt] from t_m
        k = np.arange(1, m + 1)
        s0 = (m - k) * dt
        s1 = s0 + dt
        r0, r1 = np.sqrt(s0), np.sqrt(s1)
        # g(s) linear from g_k at s0 to g_k-1 at s1: int g/sqrt(s) ds over [s0, s1]
        w_int = 2 * (r1 - r0)
        w_lin = (2.0 / 3.0) * (r1**3 - r0**3) - s0 * w_int  # int (s - s0)/sqrt(s) ds
        gk, gk1 = g[k], g[k - 1]
        out[m] = c_b * ((gk * w_int[:, None]).sum(0)
                        + ((gk1 - gk) / dt * w_lin[:, None]).sum(0))
    return out


def basset_window_tail(f: np.ndarray, dt: float, c_b: float) -> np.ndarray:
    """The van Hinsberg window + tail recursion of Eqs. 53-62, as the solver runs it."""
    f = np.atleast_2d(np.asarray(f, float))
    n_win = BASSET_WINDOW
    t_win = n_win * dt

    def part(k: float, s: float) -> float:
        return (k + s * 4 / 3) / ((k + s) ** 1.5 + (k + s * 1.5) * math.sqrt(k))

    weights = [4 / 3] + [part(k, 1) + part(k, -1) for k in range(1, n_win)]
    weights.append(part(n_win, -1))
    g = np.zeros((n_win + 2, 3))
    tails = np.zeros((len(BASSET_TAIL_T), 3))
    out = np.zeros_like(f)
    for m in range(len(f)):
        g[1:] = g[:-1].copy()
        g[0] = (f[m] - f[m - 1]) / dt if m > 0 else 0.0
        window = c_b * math.sqrt(dt) * sum(w * g[k] for k, w in enumerate(weights))
        tail = np.zeros(3)
        for i, (tt, a) in enumerate(zip(BASSET_TAIL_T, BASSET_TAIL_A, strict=True)):
            ti = tt * t_win
            z = dt / (2 * ti)
            phi_p, phi_m = math.expm1(z) / z, math.expm1(-z) / -z
            di = (2 * c_b * math.sqrt(math.e * ti) * math.exp(-t_win / (2 * ti))
                  * (g[n_win] * (1 - phi_m) + g[n_win + 1] * math.exp(-z) * (phi_p - 1)))
            tails[i] = di + math.exp(-z) * tails[i]
            tail += a * tails[i]
        out[m] = window + tail
    return out


def basset_ramp(a: float, t: float, c_b: float) -> float:
    """Exact Basset force for u - v = a t from rest: c_B a 2 sqrt(t)."""
    return 2 * c_b * a * math.sqrt(t)


def accelerating_fluid_response(law: str, eps: float, d: float, rho_p: float, rho: float,
                                mu: float, a: float, t: np.ndarray, lag: float = 0.0,
                                virtual_mass: bool = True) -> np.ndarray:
    """Velocity of a particle released at rest in a fluid accelerating uniformly at ``a``.

    m dv/dt = K (u - v) + rho V a + Cvm rho V (a - dv/dt): drag of ``law`` at ``eps``, the
    pressure gradient that drives the fluid (-grad p = rho a) and the virtual mass of
    Eq. 21 (Cvm from the acceleration number, solved with dv/dt by fixed point). The fluid
    seen is u = a (t - lag) (the solver samples the fluid one step behind).
    """
    from stirtank_orchestrator.physics.drag import drag_coefficient

    vol = sphere_volume(d)
    m = rho_p * vol
    v = np.zeros(len(t))
    for n in range(1, len(t)):
        dt = t[n] - t[n - 1]
        # midpoint (RK2) step of the scalar ODE
        def rate(time_: float, vel: float) -> float:
            ur = a * max(time_ - lag, 0.0) - vel
            k = drag_coefficient(law, eps, abs(ur), d, rho, mu)
            acc = (k * ur + rho * vol * a) / m
            if not virtual_mass:
                return acc
            for _ in range(50):
                cvm = virtual_mass_coefficient(abs(ur), a - acc, d)
                acc = (k * ur + rho * vol * a * (1 + cvm)) / (m + cvm * rho * vol)
            return acc
        half = v[n - 1] + 0.5 * dt * rate(t[n - 1], v[n - 1])
        v[n] = v[n - 1] + dt * rate(t[n - 1] + 0.5 * dt, half)
    return v
