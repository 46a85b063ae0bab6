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
_RESIDUAL = re.compile(r"Solving for (\w+), Initial residual = ([-+\d.eE]+)")
_EXECUTION = re.compile(r"^Time = ([-+\d.eE]+)\s*$.*?^ExecutionTime = ([\d.eE+-]+) s",
                        re.M | re.S)
#: LIGGGHTS' summary of a run command: loop seconds, ranks, steps
LIGGGHTS_LOOP = re.compile(r"^Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps", re.M)
#: the coupling log's per-step phase columns -> their names; their sum is a coupled step
COUPLING_PHASES = {"tDEM": "dem", "tLocate": "locate", "tVoidfraction": "void_fraction",
                   "tForces": "forces", "tExchange": "exchange", "tFluid": "fluid"}
#: the residuals a steady line shows (the others only lengthen it)
SHOWN_RESIDUALS = ("Ux", "Uy", "Uz", "p", "k", "epsilon")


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
    #: seconds from that signal to the solver's exit: what a checkpoint costs
    checkpoint_s: float | None = None
    #: "time": a transient run in seconds; "iterations": a steady solve (SIMPLE)
    unit: str = "time"
    #: beads are part of this run (the liquid spin-up has none: no particle count shown)
    with_particles: bool = True
    #: the impeller's moment.dat (forces function object), shown as the torque
    torque_file: Path | None = None
    residuals: dict[str, float] = field(default_factory=dict)
    torque: float | None = None
    _offset: int = 0
    _tail: str = ""
    _printed: str = ""

    def update(self, log: Path) -> None:
        """Read what the log gained since the last call."""
        if not log.is_file():
            return
        with log.open("r", errors="replace") as fh:
            fh.seek(self._offset)
            chunk = fh.read()
            self._offset = fh.tell()
        self.feed(chunk)
        if self.torque_file is not None:
            self.torque = last_torque(self.torque_file)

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
        for name, value in _RESIDUAL.findall(text):
            if name in SHOWN_RESIDUALS:
                self.residuals[name] = float(value)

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
        """One line for people: where the run is, how long it has taken and will take,
        and what says whether it is healthy (Courant, beads; residuals and torque)."""
        eta = "?" if not math.isfinite(self.eta) else _clock(self.eta)
        share = f"({100 * self.fraction:.1f} %)"
        clock = f"wall {_clock(self.elapsed)} | ETA {eta}"
        torque = f" | torque {self.torque:.3g} N m" if self.torque is not None else ""
        if self.unit == "iterations":
            res = ", ".join(f"{k} {v:.1e}" for k, v in self.residuals.items())
            return (f"iteration {self.sim_time:.0f} / {self.end_time:.0f} {share} | {clock}"
                    + (f" | residuals {res}" if res else "") + torque)
        beads = f" | particles {self.particles:,}" if self.with_particles else ""
        return (f"t = {self.sim_time:.4g} / {self.end_time:.4g} s {share} | {clock}{beads}"
                f" | Co {self.courant:.3g} (max {self.max_courant:.3g}){torque}")

    def fresh_line(self) -> str | None:
        """:meth:`line`, or None when it would repeat the line printed last."""
        text = self.line()
        progress_part = text.split(" | wall")[0]
        if progress_part == self._printed:
            return None
        self._printed = progress_part
        return text


def last_torque(moment_file: Path) -> float | None:
    """The axial torque M_z [N m] on the last complete row of a forces moment.dat."""
    try:
        with moment_file.open("rb") as fh:
            fh.seek(0, 2)
            fh.seek(max(0, fh.tell() - 4096))
            lines = fh.read().decode(errors="replace").splitlines()
    except OSError:
        return None
    for line in reversed(lines):  # a row still being written lacks its closing bracket
        if not (line[:1].isdigit() and line.rstrip().endswith(")")):
            continue
        try:
            return float(line.split("(")[1].split(")")[0].split()[2])
        except (IndexError, ValueError):
            continue
    return None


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


def execution_times(log: Path) -> list[tuple[float, float]]:
    """(simulated time, ExecutionTime) of every step in an OpenFOAM log: the CPU seconds of
    rank 0 (a waiting MPI rank busy-polls, so at np 2 close to its wall time)."""
    return [(float(t), float(e))
            for t, e in _EXECUTION.findall(log.read_text(errors="replace"))]
