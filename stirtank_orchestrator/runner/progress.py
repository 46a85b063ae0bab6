"""Live progress of a running solver from its log (and postProcessing/coupling.dat).

Why from the log: the solver already prints ``Time = t``, ``Courant Number max: c`` and
``Coupling: n particles`` every step; reading the growing file costs nothing and needs
no change to the solver. The ETA is the wall time per simulated second so far.
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

_TIME = re.compile(r"^Time = ([-+\d.eE]+)\s*$", re.M)
_COURANT = re.compile(r"^Courant Number max: ([-+\d.eEnaif]+)", re.M)
_PARTICLES = re.compile(r"^Coupling: (\d+) particles", re.M)


@dataclass
class Progress:
    """What the log said so far."""

    start_time: float
    end_time: float
    sim_time: float = 0.0
    courant: float = 0.0
    max_courant: float = 0.0
    particles: int = 0
    steps: int = 0
    wall_start: float = field(default_factory=time.perf_counter)
    signal: int | None = None  # the stop signal that ended the run, if one did
    _offset: int = 0
    _tail: str = ""

    def update(self, log: Path) -> None:
        """Read what the log gained since the last call."""
        if not log.is_file():
            return
        with log.open("r", errors="replace") as fh:
            fh.seek(self._offset)
            chunk = fh.read()
            self._offset = fh.tell()
        self.feed(chunk)

    def feed(self, chunk: str) -> None:
        text = self._tail + chunk
        cut = text.rfind("\n") + 1
        text, self._tail = text[:cut], text[cut:]
        times = _TIME.findall(text)
        if times:
            self.sim_time = float(times[-1])
            self.steps += len(times)
        for c in _COURANT.findall(text):
            value = float(c)
            self.courant = value
            if math.isfinite(value):
                self.max_courant = max(self.max_courant, value)
        parts = _PARTICLES.findall(text)
        if parts:
            self.particles = int(parts[-1])

    @property
    def fraction(self) -> float:
        span = self.end_time - self.start_time
        return min(1.0, max(0.0, (self.sim_time - self.start_time) / span)) if span > 0 else 1.0

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.wall_start

    @property
    def eta(self) -> float:
        f = self.fraction
        return self.elapsed * (1 - f) / f if f > 0 else math.inf

    def line(self) -> str:
        eta = "?" if not math.isfinite(self.eta) else _clock(self.eta)
        return (f"t = {self.sim_time:.4g} / {self.end_time:.4g} s ({100 * self.fraction:4.1f} %)"
                f" | wall {_clock(self.elapsed)} | ETA {eta} | particles {self.particles}"
                f" | Co {self.courant:.3g} (max {self.max_courant:.3g})")


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600:d}:{s % 3600 // 60:02d}:{s % 60:02d}"


def read_coupling_log(path: Path) -> list[dict[str, float]]:
    """Rows of ``postProcessing/coupling.dat`` (the solver's per-step coupling record)."""
    if not path.is_file():
        return []
    lines = path.read_text().splitlines()
    if not lines:
        return []
    names = lines[0].lstrip("#").split()
    rows = []
    for line in lines[1:]:
        parts = line.split()
        if len(parts) == len(names):
            rows.append({n: float(v) for n, v in zip(names, parts, strict=True)})
    return rows
