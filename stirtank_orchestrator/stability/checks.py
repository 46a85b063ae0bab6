"""Is a finished run stable? Seven checks, each measured from the run's own outputs.

Why these: they are the ways a CFD-DEM run turns into garbage without stopping
(non-finite values, particles leaving the mesh or the DEM, mass appearing or vanishing,
a fluid step too long for the flow, more solid in a cell than spheres can fill, particles
gaining speed or energy no driver can give). Sources: ``postProcessing/coupling.dat`` (the solver's
per-step record), the LIGGGHTS dumps under ``DEM/post`` and ``run.json``.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from stirtank_orchestrator.case_model import CaseSpec, plan
from stirtank_orchestrator.contracts import RUN_FILE
from stirtank_orchestrator.ert.readers import read_liggghts_dumps
from stirtank_orchestrator.runner.progress import read_coupling_log

#: the densest packing of equal spheres (Kepler): solids above 74 % of a cell is garbage
DENSEST_PACKING = math.pi / (3 * math.sqrt(2))
#: total particle mass: equal to the planned charge to the dump's printed precision
MASS_TOLERANCE = 1e-5
G = 9.81


@dataclass(frozen=True)
class Check:
    """One measured figure against its limit (``upper``: value must not exceed it)."""

    name: str
    value: float
    limit: float
    upper: bool = True

    @property
    def ok(self) -> bool:
        if not math.isfinite(self.value):
            return False
        return self.value <= self.limit if self.upper else self.value >= self.limit

    @property
    def use(self) -> float:
        """How much of the allowance is used (1 = at the limit); counts: 0 or inf."""
        if not self.ok:
            return math.inf
        if self.upper:
            return self.value / self.limit if self.limit > 0 else 0.0
        return self.limit / self.value if self.value > 0 else math.inf

    def to_dict(self) -> dict[str, object]:
        return {**asdict(self), "ok": self.ok}


def speed_bound(spec: CaseSpec) -> float:
    """The fastest a particle can move [m/s]: a blade tip hitting it rebounds it at most
    (1 + e) u_tip, and a fall through the whole liquid adds sqrt(2 g H)."""
    tip = plan(spec).tip_speed
    return (1 + spec.particles.restitution) * tip + math.sqrt(2 * G * spec.tank.liquid_height)


def measure(case: Path, spec: CaseSpec) -> list[Check]:
    """The seven checks of the run in ``case``."""
    rows = read_coupling_log(case / "postProcessing" / "coupling.dat")
    if not rows:
        raise ValueError(f"{case}: no postProcessing/coupling.dat rows to judge")
    run = json.loads((case / RUN_FILE).read_text())
    frames = read_liggghts_dumps(str(case / "DEM" / "post" / "dump*.liggghts"))
    if not frames:
        raise ValueError(f"{case}: no DEM dumps to judge")
    pl = plan(spec)
    last = frames[-1]
    s = spec.schedule
    # a run that ends inside its insertion window holds what was inserted so far
    inserted_all = s.all_in_at_start or (
        s.insertion_start + s.insertion_duration <= s.end_time + 0.5 * spec.numerics.cfd_dt)
    expected = pl.n_particles if inserted_all else last.n
    non_finite = max(r["nNonFinite"] for r in rows) + sum(
        int(np.count_nonzero(~np.isfinite(f.positions))) +
        int(np.count_nonzero(~np.isfinite(f.velocities))) for f in frames)
    lost = max(r["nLost"] for r in rows) + abs(expected - last.n) \
        + abs(expected - run["particles_final"])
    d = last.diameters if last.diameters is not None else np.zeros(last.n)
    mass = spec.particles.density * float(np.sum(math.pi * d**3 / 6))
    m_one = spec.particles.density * math.pi * spec.particles.diameter**3 / 6
    mass_error = abs(mass - expected * m_one) / (expected * m_one)
    moving = [f for f in frames if f.velocities is not None and f.n]
    speeds = [float(np.max(np.linalg.norm(f.velocities, axis=1))) for f in moving]
    energy = [0.5 * m_one * float(np.sum(f.velocities**2)) for f in moving]
    v_max = speed_bound(spec)
    return [
        Check("non_finite_values", float(non_finite), 0.0),
        Check("lost_particles", float(lost), 0.0),
        Check("mass_error", mass_error, MASS_TOLERANCE),
        Check("max_courant", max(r["courant"] for r in rows), spec.numerics.max_courant),
        Check("min_voidfraction_raw", min(r["minVoidfractionRaw"] for r in rows),
              1 - DENSEST_PACKING, upper=False),
        Check("max_particle_speed", max(speeds, default=math.nan), v_max),
        Check("max_kinetic_energy", max(energy, default=math.nan),
              0.5 * m_one * expected * v_max**2),
    ]
