"""A diverged run's coupling mode, read from its case folder (``physics.alternation``).

Why here: the runner turns the solver's diagnosis file into the error a user reads, and
the case folder holds what the mode needs: the coupling log, the case file's models and
coupling interval, and the checkpoints to say where a resume goes on from.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from stirtank_orchestrator.case_model import SpecError
from stirtank_orchestrator.case_model.io import load
from stirtank_orchestrator.contracts import CASE_FILE
from stirtank_orchestrator.physics.alternation import explain
from stirtank_orchestrator.runner.checkpoint import dem_restarts
from stirtank_orchestrator.runner.progress import read_coupling_log

COUPLING_LOG = Path("postProcessing") / "coupling.dat"
#: the coupling log's last rows read: far more than an alternation lasts before a trip
TAIL_ROWS = 2000


def explain_case(case: Path) -> dict[str, Any] | None:
    """``explain`` on a case folder's coupling log, with its case file's models and
    coupling interval; None without either (a liquid-only run has no coupling log)."""
    rows = read_coupling_log(case / COUPLING_LOG)
    if not rows or not (case / CASE_FILE).is_file():
        return None
    try:
        spec = load(case / CASE_FILE)
    except (SpecError, ValueError, OSError):
        return None
    mode = explain(rows[-TAIL_ROWS:], spec.models.model_dump(), spec.numerics.cfd_dt)
    if mode is not None:
        before = checkpoint_before(case, mode["start_time"])
        mode["checkpoint_before"] = before
        if before is not None:  # the solver's last fluid state is already inside the mode
            mode["advice"] += (f"; the last checkpoint before the mode began is t = "
                               f"{before:g} s")
    return mode


def checkpoint_before(case: Path, t: float) -> float | None:
    """The latest DEM checkpoint (a LIGGGHTS restart) strictly before ``t`` [s]."""
    return max((x for x in dem_restarts(case).values() if x < t - 1e-9), default=None)
