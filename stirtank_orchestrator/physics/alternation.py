"""Which coupling mode a diverged run died of, read from its coupling log.

Why: the solver's checks trip on the symptom (a Courant number, a void fraction) some
steps after the cause, and their advice is the symptom's ("reduce deltaT"). A lagged
exchange shows itself earlier and unmistakably: the beads' total force from the liquid
flips sign every coupling step and grows by a fixed factor, the unstable eigenvalue of
the coupling step (``physics.coupling_modes``); ``runner.divergence_mode`` reads it
from a diverged run's folder. Table 8's 2A (no pressure gradient,
so no buoyancy) died so at t = 7.351 s: from 6 N to 715 N in 29 steps, x 1.17 a step,
in the packed bottom corner (void fraction 0.30) where the explicit virtual mass's
reaction outweighs the liquid; a smaller deltaT does not help there, the implicit form
does. The diagnosis names the mode, the step it began and what cures it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from stirtank_orchestrator.physics.coupling_modes import Drag, spectral_radius

#: consecutive sign flips of the total force that make an alternation: a healthy run's
#: total is the beads' weight carried by the liquid and keeps its direction from step to
#: step; six flips in a row with growth is no noise (2A showed 25 before the Courant trip)
MIN_FLIPS = 6
#: and the force's rise over them: a settled bed's total is near zero and flips sign on
#: most steps without growing (the stability matrix's dense bed on the explicit virtual
#: mass without buoyancy, 0.1 s: 88 % of its steps, 28 in a row, never above 1.3 N)
MIN_RISE = 10.0
#: Odar and Hamilton's coefficient never falls below 0.5 (thesis Eq. 21), the drag time
#: of a 2 mm bead spans a packed cell's 0.2 ms to a dilute one's 0.1 s: the one-cell
#: model's growth is quoted over that range
CVM_FLOOR = 0.5
DRAG_TIMES = (2e-4, 5e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1)
FORCE_COLUMNS = ("sumFx", "sumFy", "sumFz")


def alternating_growth(rows: Sequence[Mapping[str, float]],
                       min_flips: int = MIN_FLIPS) -> dict[str, float] | None:
    """The tail of the coupling log where the total force flips sign every step and grows:
    its first time, steps, growth per step and force at both ends; None when the tail
    does not alternate ``min_flips`` times in a row or does not grow."""
    if len(rows) < min_flips + 1 or any(c not in rows[0] for c in FORCE_COLUMNS):
        return None
    force = np.array([[r[c] for c in FORCE_COLUMNS] for r in rows])
    first = len(force) - 1
    while first > 0 and float(force[first] @ force[first - 1]) < 0.0:
        first -= 1
    flips = len(force) - 1 - first
    mags = np.linalg.norm(force[first:], axis=1)
    if flips < min_flips or mags[0] <= 0.0:
        return None
    # the median step ratio: blind to the healthy force the mode starts from and to the
    # saturation where the check trips (2A: 1.169 against the lag's 1.167)
    growth = float(np.median(mags[1:] / mags[:-1]))
    if growth <= 1.0 or mags.max() < MIN_RISE * mags[0]:
        return None
    return {"start_time": float(rows[first]["time"]), "end_time": float(rows[-1]["time"]),
            "steps": flips, "growth_per_step": growth,
            "force_start_N": float(mags[0]), "force_end_N": float(mags[-1])}


def model_growth(min_void_fraction: float, dt: float, cvm: float = CVM_FLOOR,
                 drag: Drag = "implicit") -> tuple[float, float]:
    """The one-cell model's growth per step of the explicit virtual mass at this packing,
    over the drag times of ``DRAG_TIMES``, with the particle drag ``drag``: (least,
    most)."""
    alpha = min(max(1.0 - min_void_fraction, 1e-6), 0.95)
    radii = [spectral_radius(tau, alpha, cvm, "explicit", dt, drag=drag)
             for tau in DRAG_TIMES]
    return min(radii), max(radii)


#: what else lags in the same exchange, and why it adds to the virtual mass's mode
ALSO = {
    "explicit particle drag": (
        "the explicit particle drag lags too, its force held over the coupling step, and "
        "the model's range counts it (Table 8's 2D diverged so)"),
    "Basset history force": (
        "the Basset history force lags too: over a coupling step it acts as a further "
        "added mass of about 3 d^2 sqrt(pi rho_f mu dt), a third of the virtual mass's "
        "for 2 mm beads in water at 1 ms, which the model leaves out (Table 8's 2E "
        "diverged so)"),
}


def _other_lags(models: Mapping[str, Any]) -> list[str]:
    """The lagged terms beside the explicit virtual mass that the case has on."""
    return (["explicit particle drag"] if not models.get("implicit_particle_drag", True)
            else []) + (["Basset history force"] if models.get("basset") else [])


def explain(rows: Sequence[Mapping[str, float]], models: Mapping[str, Any],
            dt: float) -> dict[str, Any] | None:
    """The mechanism and its cure when the log ends in an alternation (else None).
    ``models``: the case's models section (virtual mass and its form, the drag's
    implicitness), ``dt`` the coupling interval [s]."""
    mode = alternating_growth(rows)
    if mode is None:
        return None
    eps = min(float(r.get("minVoidfractionRaw", math.nan)) for r in rows
              if r["time"] >= mode["start_time"])
    seen = (f"the beads' total force from the liquid flipped sign every coupling step "
            f"from t = {mode['start_time']:g} s and grew x {mode['growth_per_step']:.3g} a "
            f"step ({mode['force_start_N']:.3g} N to {mode['force_end_N']:.3g} N in "
            f"{mode['steps']} steps)")
    out: dict[str, Any] = {**mode, "min_void_fraction_raw": eps}
    if models.get("virtual_mass") and models.get("virtual_mass_form", "explicit") == "explicit":
        also = _other_lags(models)
        drag: Drag = "explicit" if "explicit particle drag" in also else "implicit"
        lo, hi = model_growth(eps, dt, drag=drag) if math.isfinite(eps) else \
            (math.nan, math.nan)
        out.update(mechanism=" and ".join(["explicit virtual mass", *also]),
                   model_growth_per_step=[lo, hi])
        out["advice"] = (
            f"{seen}: the explicit virtual mass's one-step lag. In cells packed to void "
            f"fraction {eps:.2f} its reaction outweighs the liquid there, and the one-cell "
            f"model of the coupling step grows x {lo:.3g} to {hi:.3g} a step over drag "
            "times of 0.2 ms to 0.1 s (physics/coupling_modes.py, Cvm 0.5), and a "
            "smaller deltaT does not cure it" + "".join(f"; {ALSO[a]}" for a in also) +
            ". Set models.virtual_mass_form = 'implicit' (the same force, its added mass "
            "moved with the bead), or models.virtual_mass = false")
    elif not models.get("implicit_particle_drag", True):
        out.update(mechanism="explicit particle drag")
        out["advice"] = (f"{seen}: the explicit particle drag's lag, a coupling interval "
                         "longer than the beads' response time in dense cells. Set "
                         "models.implicit_particle_drag = true, or reduce numerics.cfd_dt")
    else:
        out.update(mechanism="a coupling mode")
        out["advice"] = (f"{seen}: a lagged exchange between beads and liquid "
                         "(physics/coupling_modes.py shows the mechanisms), set off before "
                         "the criterion that stopped the run")
    return out
