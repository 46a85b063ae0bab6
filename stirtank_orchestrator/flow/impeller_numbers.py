"""Power and pumping numbers of the developed liquid flow, and whether it has stopped drifting.

Why: before any bead goes in, a mixing engineer checks the impeller against the
literature. The power number Np = 2 pi N M / (rho N^3 D^5) comes from the torque M on the
rotating walls (OpenFOAM's ``forces`` function, case.openfoam_files.impeller_torque); the pumping
number Nq = Q / (N D^3) from the downward flow Q through the impeller's swept disc just
below the blades. A torque that still drifts says the flow is not developed yet.
"""

from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from stirtank_orchestrator.case.openfoam_files import TORQUE_FUNCTION
from stirtank_orchestrator.case_model.derived import blade_half_height
from stirtank_orchestrator.case_model.model import CaseSpec
from stirtank_orchestrator.runner.local import run_tool

#: 4-blade 45 deg pitched-blade turbine, W/D = 0.2, turbulent: Hemrajani & Tatterson,
#: "Mechanically stirred vessels", Handbook of Industrial Mixing (Wiley, 2004), Table 6-2
PUBLISHED = {"power_number": 1.27, "pumping_number": 0.79,
             "source": "Hemrajani & Tatterson (2004), Handbook of Industrial Mixing, "
                       "Table 6-2: 4-blade 45 deg PBT, W/D 0.2, turbulent"}
#: the torque counts as steady when it moves less than this over the judging window
STEADY_TORQUE = 0.01
#: judging window: the last 20 % of steady iterations, or the last 0.5 s of a spin-up
STEADY_FRACTION = 0.2
TRANSIENT_WINDOW = 0.5  # s
#: the disc Q is taken on: a slab this thick (fraction of D) just below the blades
SLAB = 0.1

_ROW = re.compile(r"^\s*([-\d.eE+]+)\s+\(([^)]*)\)")


def _folder_time(name: str) -> float:
    try:
        return float(name)
    except ValueError:
        return float("inf")


def torque_history(case: Path) -> tuple[np.ndarray, np.ndarray]:
    """Times (s or iterations) and the axial torque M_z [N m] from moment.dat."""
    rows: dict[float, float] = {}
    # a resumed run starts a folder at its start time: later folders' rows replace the
    # rows a stopped or killed segment wrote past its checkpoint (folders in time order)
    files = (case / "postProcessing" / TORQUE_FUNCTION).glob("*/moment*.dat")
    for f in sorted(files, key=lambda f: _folder_time(f.parent.name)):
        for line in f.read_text().splitlines():
            m = _ROW.match(line)
            if m:
                rows[float(m.group(1))] = float(m.group(2).split()[2])
    t = np.array(sorted(rows))
    return t, np.array([rows[k] for k in t])


@dataclass(frozen=True)
class ImpellerNumbers:
    torque: float  # N m, mean over the judging window (about the tank axis)
    torque_drift: float  # (max - min) / |mean| over the window
    steady: bool
    power_number: float
    pumping_number: float
    pumping_flow: float  # m^3/s, downward through the swept disc
    window: str
    published: dict[str, object]

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def _window(t: np.ndarray, steady: bool) -> np.ndarray:
    if steady:
        return t >= t[-1] - STEADY_FRACTION * (t[-1] - t[0])
    return t >= t[-1] - TRANSIENT_WINDOW


def _cell_data(case: Path, time_name: str) -> tuple[np.ndarray, np.ndarray]:
    from foamlib import FoamFieldFile

    run_tool(case, ["postProcess", "-funcs", "(writeCellCentres writeCellVolumes)", "-time",
                    time_name], log_name="postProcess.cells")
    c = np.asarray(FoamFieldFile(case / time_name / "C").internal_field, dtype=float)
    v = np.asarray(FoamFieldFile(case / time_name / "V").internal_field, dtype=float)
    return c.reshape(-1, 3), np.broadcast_to(v, (len(c),))


def pumping_flow(case: Path, time_name: str, spec: CaseSpec) -> float:
    """Q [m^3/s]: mean -u_z over a slab of 0.1 D just below the blades, r < D/2, times pi R^2."""
    from foamlib import FoamFieldFile

    assert spec.impeller is not None
    centres, volumes = _cell_data(case, time_name)
    u = np.asarray(FoamFieldFile(case / time_name / "U").internal_field, dtype=float)
    u = u.reshape(-1, 3)
    radius = 0.5 * spec.impeller.diameter
    bottom = spec.impeller.clearance - blade_half_height(spec.impeller)
    slab = SLAB * spec.impeller.diameter
    r = np.hypot(centres[:, 0], centres[:, 1])
    inside = (r < radius) & (centres[:, 2] < bottom) & (centres[:, 2] > bottom - slab)
    if not inside.any():
        return math.nan
    mean_down = -float(np.sum(u[inside, 2] * volumes[inside]) / np.sum(volumes[inside]))
    return mean_down * math.pi * radius**2


def impeller_numbers(case: Path, time_name: str, spec: CaseSpec,
                     steady: bool) -> ImpellerNumbers | None:
    """The developed flow's Np, Nq and torque steadiness; None without an impeller."""
    if spec.impeller is None:
        return None
    t, torque = torque_history(case)
    n = spec.impeller.rpm / 60.0
    d = spec.impeller.diameter
    rho = spec.fluid.density
    if len(t) == 0:
        mean, drift, window = math.nan, math.nan, "no torque logged"
    else:
        w = _window(t, steady)
        mean = float(np.mean(np.abs(torque[w])))
        drift = float(np.ptp(torque[w]) / mean) if mean > 0 else math.inf
        unit = "iterations" if steady else "s"
        window = f"{t[w][0]:g}-{t[w][-1]:g} {unit}"
    q = pumping_flow(case, time_name, spec)
    return ImpellerNumbers(
        torque=mean, torque_drift=drift, steady=bool(drift <= STEADY_TORQUE),
        power_number=2 * math.pi * n * mean / (rho * n**3 * d**5),
        pumping_number=q / (n * d**3), pumping_flow=q, window=window, published=PUBLISHED)
