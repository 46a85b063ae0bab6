"""Scene ``magnus``: the two Magnus forms on frozen particles in the saffman scene's shear.

Two particles: one not spinning (moving through the shear) and one spinning in place.
Run once per form with Saffman on and spin coupling on. Judged against Eq. 24 (thesis
form) and Rubinow-Keller (own-spin form) at the cell centres, and the solver's spin
torque against the Stokes rotational drag. The thesis's section 5.2.2 finding is shown
by numbers: on the non-spinning particle the thesis form gives a force against
Saffman's, the own-spin form exactly none.
"""

from __future__ import annotations

import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

from stirtank_orchestrator.physics import forces as phys
from stirtank_orchestrator.verify.common import SceneParameters, SceneResult, rel_err
from stirtank_orchestrator.verify.common import scratch_case as _scratch
from stirtank_orchestrator.verify.saffman import (
    SHEAR_RATE,
    Frozen,
    cell_centre,
    column,
    run_frozen_in_shear,
    shear_u,
)

DEFAULTS = SceneParameters(cell_size=0.004, g=0.0)
TARGET = 1e-6
SPIN_UP_STEPS = 100
SPIN_UP_TARGET = 0.02
SPIN = 30.0  # [1/s] about y, the particle that spins
PARTICLES = (Frozen(cell=(2, 2, 2), v=(0.0, 0.0, -0.05)),
             Frozen(cell=(2, 2, 3), v=(0.0, 0.0, 0.0), omega=(0.0, SPIN, 0.0)))


def run(params: SceneParameters, keep: Path | None = None) -> SceneResult:
    p = params.validated()
    t0 = time.perf_counter()
    curl = np.array([0.0, SHEAR_RATE, 0.0])
    measured: dict[str, float] = {}
    reference: dict[str, float] = {}
    for form in ("thesis", "ownSpin"):
        sub = None if keep is None else keep / form
        with _scratch(sub) as case:
            names, rows = run_frozen_in_shear(
                case, p, PARTICLES, "Saffman Magnus",
                coeffs=f"MagnusCoeffs\n{{\n    form {form};\n}}\n", spin=True)
        for atom, fz in enumerate(PARTICLES, start=1):
            u = shear_u(float(cell_centre(p, fz.cell)[2]))
            v, omega = np.array(fz.v), column(names, rows, atom, "omega")
            if form == "thesis":
                ref = phys.magnus_thesis(p.dp, p.rho_f, p.mu, u, v, omega, curl)
            else:
                ref = phys.magnus_own_spin(p.dp, p.rho_f, u, v, omega)
            got = column(names, rows, atom, "Magnus")
            key = f"{form}_p{atom}"
            big = int(np.argmax(np.abs(ref))) if np.any(ref) else 2
            measured[f"{key}_magnus_{'xyz'[big]}"] = float(got[big])
            reference[f"{key}_magnus_{'xyz'[big]}"] = float(ref[big])
            measured[f"{key}_spin_omega_y"] = float(omega[1])
            torque = phys.rotational_drag_torque(p.dp, p.mu, omega, curl)
            measured[f"{key}_torque_y"] = float(column(names, rows, atom, "torque")[1])
            reference[f"{key}_torque_y"] = float(torque[1])
            if atom == 1:
                saff = column(names, rows, atom, "Saffman")
                measured[f"{key}_magnus_along_saffman"] = float(
                    np.dot(got, saff) / np.dot(saff, saff))
    # spin-up: a free bead at rest in the shear takes the fluid's torque through LIGGGHTS
    # (hdtorque): omega_y -> G/2 (1 - exp(-t/tau)), tau = rho_p d^2 / (60 mu)
    with _scratch(None if keep is None else keep / "spin-up") as case:
        names, rows = run_frozen_in_shear(case, p, [Frozen(cell=(2, 2, 2), v=(0, 0, 0))],
                                          "", spin=True, steps=SPIN_UP_STEPS, free=True)
    t_end = float(rows[-1, names.index("time")])
    tau = phys.spin_decay_time(p.dp, p.rho_p, p.mu)
    # the spin pulled at t_n is the DEM's at t_n; the torque of step 1 acts from t = dt
    spun = 0.5 * SHEAR_RATE * -np.expm1(-(t_end - p.dt_cfd) / tau)
    measured["spin_up_omega_y"] = float(column(names, rows, 1, "omega")[1])
    reference["spin_up_omega_y"] = float(spun)
    errors: dict[str, float] = {}
    for k, ref_value in reference.items():
        errors[k] = (rel_err(measured[k], ref_value) if ref_value != 0
                     else measured[k] - ref_value)
    # the own-spin form on the non-spinning particle: zero (absolute, in units of Saffman)
    errors["ownSpin_p1_magnus_along_saffman"] = measured["ownSpin_p1_magnus_along_saffman"]
    return SceneResult(
        scene="magnus",
        parameters={**asdict(p), "shear_rate": SHEAR_RATE, "spin": SPIN},
        measured=measured, reference=reference, relative_error=errors,
        target={k: SPIN_UP_TARGET if k == "spin_up_omega_y" else TARGET for k in errors},
        wall_time_s=time.perf_counter() - t0,
        notes=["p1: not spinning, v = (0, 0, -0.05) m/s; p2: spinning in place at "
               f"(0, {SPIN}, 0) 1/s (fix move rotate); u = ({SHEAR_RATE} z, 0, 0)",
               "<form>_p1_magnus_along_saffman: Magnus force projected on Saffman's, in "
               "units of Saffman's: the thesis form opposes it (< 0), own spin gives 0",
               "spin torque: pi mu d^3 (0.5 curl u - omega) (Stokes), pushed as hdtorque"],
    )
