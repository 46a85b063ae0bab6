"""Where the fluid's extra time goes: linear-solver iterations per solve, from the logs.

Why: the phase split says *which* phase is slow; the iteration counts of the coupled run
against the CFD-alone run on the same mesh and settings say whether the fluid is slow
because each step does more work (harder matrices) or because it does the same work
slower.
"""

from __future__ import annotations

import re
from pathlib import Path

_SOLVE = re.compile(r"Solving for (\w+), Initial residual = [^,]+, Final residual = [^,]+, "
                    r"No Iterations (\d+)")


def mean_iterations(log: Path) -> dict[str, float]:
    """Mean linear-solver iterations per solve, by field, in an OpenFOAM log."""
    counts: dict[str, list[int]] = {}
    for field, n in _SOLVE.findall(log.read_text(errors="replace")):
        counts.setdefault(field, []).append(int(n))
    return {f: sum(v) / len(v) for f, v in sorted(counts.items())}


def iteration_note(scene: str, coupled_log: Path, cfd_log: Path) -> tuple[dict, str]:
    """({coupled, cfd_alone} iterations, one line naming the fields that grew most)."""
    c, f = mean_iterations(coupled_log), mean_iterations(cfd_log)
    grown = sorted(((c[k] / f[k], k) for k in c if k in f and f[k] > 0), reverse=True)[:3]
    text = ", ".join(f"{k} {c[k]:.1f} vs {f[k]:.1f}" for _, k in grown)
    return ({"coupled": c, "cfd_alone": f},
            f"{scene}: fluid linear-solver iterations per solve, coupled vs CFD alone on the "
            f"same mesh and settings: {text}")
