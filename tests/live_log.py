"""Reading a log that a running job writes, moves aside or has not made yet.

Why: a resume or a spin-up's next stage moves the last segment's log aside while the
test polls it, so a file seen by ``is_file()`` can be gone by the ``read_text()`` after
it (CI hit that window). One look, in one try, answers "nothing yet" instead."""

from __future__ import annotations

import re
from pathlib import Path

_SOLVER_TIME = re.compile(r"(?m)^Time = ([\d.eE+-]+)$")


def live_text(log: Path, newer_than: float | None = None) -> str:
    """``log``'s text, or "" while it is missing (or, with ``newer_than``, last written
    before that moment: an earlier segment's)."""
    try:
        if newer_than is not None and log.stat().st_mtime <= newer_than:
            return ""
        return log.read_text()
    except FileNotFoundError:
        return ""


def solver_times(log: Path, newer_than: float | None = None) -> list[float]:
    """The ``Time = t`` lines of an OpenFOAM solver log, in order; [] while there is none."""
    return [float(t) for t in _SOLVER_TIME.findall(live_text(log, newer_than))]


def last_solver_time(log: Path) -> float:
    """The latest solver time in ``log`` [s]; 0 while there is none."""
    times = solver_times(log)
    return times[-1] if times else 0.0
