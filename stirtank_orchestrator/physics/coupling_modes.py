"""One-cell linear model of the coupling sequence, for the virtual mass's two forms.

Why: on the thesis tank the explicit virtual mass diverged once the drag was made stiff
(a turbulent drag correction), with the beads' force sums alternating in sign and growing
step by step. This model shows the mechanism and is what ``models.virtual_mass_form =
"implicit"`` was designed against (``openfoam_solver/.../addedMassCoupling.H``).

One cell holds liquid and beads, per unit bead volume: bead mass rho_p, liquid mass
rho_f eps / alpha, drag coefficient rho_p / tau. A coupling step of length dt runs as
the solver does: the forces from the state (U_n, v_n) and the step before; the DEM with
the implicit particle drag (v relaxes towards U_n + F/K as exp(-dt/tau)), or with the
explicit one (the step's force held: v moves by dt/tau of the way, and overshoots where
dt > tau); then the liquid with -K (U - v_n) implicit. The step is linear in
x = (U_n, U_n-1, v_n, v_n-1); its spectral radius above 1 means a mode that grows (1 is
the neutral mode of the mixture's momentum). Gravity and contacts add no feedback and are
left out.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

Form = Literal["none", "explicit", "implicit"]
Drag = Literal["implicit", "explicit"]

RHO_P = 2500.0
RHO_F = 1000.0
DT = 1.0e-3


def step_matrix(tau: float, alpha: float, cvm: float, form: Form, dt: float = DT,
                rho_p: float = RHO_P, rho_f: float = RHO_F,
                drag: Drag = "implicit") -> np.ndarray:
    """The 4 x 4 map x_n -> x_n+1 for drag time ``tau``, solid fraction ``alpha``, the
    particle drag ``drag`` (LIGGGHTS' implicit fix, or the force held over the step)."""
    m = rho_p
    k = m / tau
    liquid = rho_f * (1 - alpha) / alpha
    ma = cvm * rho_f if form != "none" else 0.0
    u_now, u_before, v_now, v_before = np.eye(4)
    if form == "implicit":
        # the bead moves with m + m_a: drag s K, force s m_a DU/Dt; the liquid takes the
        # added mass's dU/dt on its diagonal
        s = m / (m + ma)
        k_bead, force = s * k, s * ma * (u_now - u_before) / dt
        liquid_diag, liquid_force, k_liquid = liquid + s * ma, np.zeros(4), s * k
        liquid_old = (liquid + s * ma) * u_now
    else:
        # Cvm rho_f V (DU/Dt - dv/dt), both from the last step; the liquid takes its
        # opposite as an explicit source
        k_bead = k
        force = ma * ((u_now - u_before) - (v_now - v_before)) / dt
        liquid_diag, liquid_force, k_liquid = liquid, force, k
        liquid_old = liquid * u_now
    q = 1 - np.exp(-dt * k_bead / m) if drag == "implicit" else dt * k_bead / m
    v_next = (1 - q) * v_now + q * (u_now + force / k_bead)
    u_next = (liquid_old / dt + k_liquid * v_now - liquid_force) / (liquid_diag / dt + k_liquid)
    return np.array([u_next, u_now, v_next, v_now])


def spectral_radius(tau: float, alpha: float, cvm: float, form: Form, dt: float = DT,
                    drag: Drag = "implicit") -> float:
    """Largest |eigenvalue| of one coupling step: > 1 grows, 1 is neutral."""
    return float(max(abs(np.linalg.eigvals(step_matrix(tau, alpha, cvm, form, dt,
                                                       drag=drag)))))


def growth_table(form: Form, cvm: float, taus: list[float], alphas: list[float]
                 ) -> np.ndarray:
    """spectral_radius over alphas (rows) x taus (columns)."""
    return np.array([[spectral_radius(t, a, cvm, form) for t in taus] for a in alphas])
