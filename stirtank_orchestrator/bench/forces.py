"""Added cost of each fluid-particle force: its share of the coupling step.

One small coupled scene (the momentum-balance box: 40 settling beads) is run with drag
alone and with each extra force alone; the solver's coupling log times every phase of
every step, so the rows are read from it, not timed around the process.
"""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np

from stirtank_orchestrator.verify import momentum_balance
from stirtank_orchestrator.verify.common import SceneParameters

#: row name -> (forceModels, spin coupling)
FORCE_RUNS: dict[str, tuple[str, bool]] = {
    "none": ("", False),
    "pressureGradient": ("pressureGradient", False),
    "virtualMass": ("virtualMass", False),
    "Saffman": ("Saffman", False),
    "Magnus": ("Magnus", True),
    "Basset": ("Basset", False),
    "spinCoupling": ("", True),
}
PHASES = ("tDEM", "tLocate", "tVoidfraction", "tForces", "tExchange", "tFluid")
SKIP_STEPS = 2  # set-up and first-touch costs


def force_cost_rows(work_dir: Path, n_procs: int = 1,
                    params: SceneParameters | None = None) -> list[dict]:
    """Rows {"force", "coupling_step_s", "forces_phase_s", "share_of_step"}: mean seconds
    of a whole step (all phases, fluid included) and of its force phase, per force alone."""
    p = replace(params or momentum_balance.DEFAULTS, n_procs=n_procs).validated()
    rows = []
    for name, (models, spin) in FORCE_RUNS.items():
        case = Path(work_dir) / f"forces-{name}"
        if case.exists():
            shutil.rmtree(case)  # a fresh case: an old one would resume at its end
        case.mkdir(parents=True)
        coeffs = "MagnusCoeffs\n{\n    form ownSpin;\n}\n" if name == "Magnus" else ""
        log = momentum_balance.run_box(case, p, models, extra=coeffs, spin=spin)
        kept = log[SKIP_STEPS:] or log
        step = float(np.mean([sum(r[k] for k in PHASES) for r in kept]))
        forces = float(np.mean([r["tForces"] for r in kept]))
        rows.append({"force": name, "coupling_step_s": step, "forces_phase_s": forces,
                     "share_of_step": forces / step if step > 0 else 0.0})
    return rows
