"""Was the developed liquid flow any good? Residual drop of the steady solve and the
largest speed against the impeller's tip speed.

Why a verdict: a diverged MRF solve (the coarse tet mesh once gave |U| = 1445 m/s) copied
into ``0/`` would blow the coupled run up minutes later with no hint of the cause. In a
stirred tank no liquid moves much faster than the blade tips, so a speed far above
pi N D is a failed solve, whatever its residuals say.
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

#: the fastest liquid in an MRF solve stays near the tip speed (tip vortices, blade
#: edges on a coarse mesh); above this multiple the solve has failed
MAX_TIP_SPEED_MULTIPLE = 1.5
#: initial residuals must fall at least this much from the first iteration (U, p)
MIN_RESIDUAL_DROP = {"U": 100.0, "p": 10.0}

_RESIDUAL = re.compile(r"Solving for (\w+), Initial residual = ([\d.eE+-]+)")


def residual_history(log: Path) -> dict[str, list[float]]:
    """Initial residual of each field's first solve in every iteration (U: the max of Ux/y/z)."""
    out: dict[str, list[float]] = {}
    for block in re.split(r"(?m)^Time = ", log.read_text(errors="replace"))[1:]:
        first: dict[str, float] = {}
        for name, value in _RESIDUAL.findall(block):
            first.setdefault(name, float(value))
        components = [first.pop(c) for c in ("Ux", "Uy", "Uz") if c in first]
        if components:
            first["U"] = max(components)
        for key, value in first.items():
            out.setdefault(key, []).append(value)
    return out


@dataclass(frozen=True)
class FlowVerdict:
    ok: bool
    max_speed: float  # m/s
    tip_speed: float  # m/s
    residual_drop: dict[str, float]  # first / last initial residual
    iterations: int
    problem: str

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def max_speed(u_file: Path) -> float:
    from foamlib import FoamFieldFile

    u = np.asarray(FoamFieldFile(u_file).internal_field, dtype=float)
    return float(np.linalg.norm(u.reshape(-1, 3), axis=1).max()) if u.ndim else abs(float(u))


def judge(log: Path | None, u_file: Path, tip_speed: float) -> FlowVerdict:
    """Verdict on a developed flow: bounded speed and (for a steady solve) residual drop."""
    speed = max_speed(u_file)
    drops: dict[str, float] = {}
    iterations = 0
    problems = []
    if log is not None:
        hist = residual_history(log)
        iterations = len(hist.get("p", []))
        for key, need in MIN_RESIDUAL_DROP.items():
            values = hist.get(key, [])
            if not values:
                problems.append(f"no {key} residuals in {log.name}")
                continue
            drops[key] = values[0] / max(values[-1], 1e-300)
            if drops[key] < need:
                problems.append(f"{key} residual fell only {drops[key]:.3g}x (need {need:g}x)")
    if not np.isfinite(speed) or speed > MAX_TIP_SPEED_MULTIPLE * tip_speed:
        problems.append(f"max |U| = {speed:.4g} m/s is above {MAX_TIP_SPEED_MULTIPLE:g} x the "
                        f"tip speed pi N D = {tip_speed:.4g} m/s")
    return FlowVerdict(not problems, speed, tip_speed, drops, iterations, "; ".join(problems))
