"""Is the thesis preset's coupling interval small enough? The same window at 5x smaller.

Why: the preset runs at the thesis's dt_CFD = 1e-3 s (50 DEM steps), where the Courant
number reaches ~6 at the blade tips, so its ``max_courant`` of 10 must be earned by a
measurement: the thesis-tank case of the stability matrix (0.05 s liquid start from
rest, the first 6,290-bead insertion batch, 0.02 s coupled) is run at 1e-3 s and at
2e-4 s (Courant ~1.2) and compared with the thesis's own acceptance for mesh
independence (§4.3.2, Eq. 66): velocity NRMSD <= 2.5 % and torque within 1.5 %, applied
here to the time step. The beads' mean velocity is held to the same 2.5 %. The small step
is the reference, so it keeps every pressure solve the preset may leave out and solves
each step's last ones to the absolute tolerance (``REFERENCE_SOLVES``): the comparison
judges the preset's interval and its PIMPLE settings together.
"""

from __future__ import annotations

import io
import time
from contextlib import redirect_stdout
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from stirtank_orchestrator.case.writer import write_case
from stirtank_orchestrator.contracts import INIT_DIR
from stirtank_orchestrator.ert.readers import read_foam_field, read_liggghts_dumps
from stirtank_orchestrator.flow.impeller_numbers import torque_history
from stirtank_orchestrator.launch.run_case import run_case
from stirtank_orchestrator.runner.progress import read_coupling_log
from stirtank_orchestrator.stability.matrix import THESIS_TANK
from stirtank_orchestrator.stability.scene import _merge, scene_spec

PRESET_DT, SMALL_DT = 1e-3, 2e-4
END = 0.02  # s coupled
#: the thesis's acceptance (§4.3.2): NRMSD of the velocity 2.5 %, torque 1.5 %
NRMSD_LIMIT, TORQUE_LIMIT, BEAD_LIMIT = 0.025, 0.015, 0.025
#: the liquid start's torque is averaged over its last this many seconds
TORQUE_WINDOW = 0.01
#: the reference's pressure solves: two correctors, each with a non-orthogonal one, and
#: the last of each step solved (p, U, k, epsilon) to the absolute tolerance
REFERENCE_SOLVES = {"n_correctors": 2, "n_non_orthogonal_correctors": 1,
                    "final_p_rel_tol": 0.0, "final_u_rel_tol": 0.0}


@dataclass(frozen=True)
class Window:
    """What one interval gives on the window."""

    cfd_dt: float
    wall_s: float
    max_courant: float
    spinup_torque: float  # N m, mean over the liquid start's last TORQUE_WINDOW
    coupled_torque: float  # N m, mean over the coupled window
    bead_mean_vz: float  # m/s at the end
    beads: int


def nrmsd(u: np.ndarray, ref: np.ndarray) -> float:
    """Eq. 66: RMS difference over the reference's range."""
    return float(np.sqrt(np.mean((u - ref) ** 2)) / (ref.max() - ref.min()))


def _run(work: Path, cfd_dt: float, n_procs: int,
         numerics: dict[str, object] | None = None) -> tuple[Window, np.ndarray]:
    over = _merge(THESIS_TANK, {"schedule": {"end_time": END},
                                "numerics": {"cfd_dt": cfd_dt, "write_interval": END / 2,
                                             "dump_interval": END / 4, **(numerics or {})}})
    spec = scene_spec(f"interval-{cfd_dt:g}", over, "thesis-550rpm")
    case = work / spec.name
    t0 = time.perf_counter()
    with redirect_stdout(io.StringIO()):
        write_case(case, spec, n_procs=n_procs)
        run_case(case, spec, n_procs, echo=lambda s: None)
    wall = time.perf_counter() - t0
    t_flow, m_flow = torque_history(case / INIT_DIR)
    _, m_coupled = torque_history(case)
    last = read_liggghts_dumps(str(case / "DEM" / "post" / "dump*.liggghts"))[-1]
    ranks = sorted(case.glob("processor*")) or [case]
    u = np.vstack([read_foam_field(r / f"{END:g}" / "U") for r in ranks])
    rows = read_coupling_log(case / "postProcessing" / "coupling.dat")
    return Window(cfd_dt=cfd_dt, wall_s=wall, max_courant=max(r["courant"] for r in rows),
                  spinup_torque=float(m_flow[t_flow > t_flow[-1] - TORQUE_WINDOW].mean()),
                  coupled_torque=float(m_coupled.mean()),
                  bead_mean_vz=float(last.velocities[:, 2].mean()), beads=int(last.n)), u


def compare(work: Path, n_procs: int = 2,
            candidate: dict[str, object] | None = None) -> dict[str, object]:
    """Both intervals on the same window, and the differences the limits judge;
    ``candidate``: numerics tried on the preset's interval instead of its own."""
    work.mkdir(parents=True, exist_ok=True)
    big, u_big = _run(work, PRESET_DT, n_procs, candidate)
    small, u_small = _run(work, SMALL_DT, n_procs, REFERENCE_SOLVES)
    rel = {"spinup_torque": abs(big.spinup_torque / small.spinup_torque - 1),
           "coupled_torque": abs(big.coupled_torque / small.coupled_torque - 1),
           "bead_mean_vz": abs(big.bead_mean_vz / small.bead_mean_vz - 1),
           "nrmsd_Uz": nrmsd(u_big[:, 2], u_small[:, 2]),
           "nrmsd_U": nrmsd(np.linalg.norm(u_big, axis=1), np.linalg.norm(u_small, axis=1))}
    limits = {"spinup_torque": TORQUE_LIMIT, "bead_mean_vz": BEAD_LIMIT,
              "nrmsd_Uz": NRMSD_LIMIT, "nrmsd_U": NRMSD_LIMIT}
    return {"preset": asdict(big), "small_step": asdict(small),
            "small_step_solves": REFERENCE_SOLVES, "candidate": candidate or {},
            "difference": rel,
            "limits": limits, "within": all(rel[k] <= v for k, v in limits.items()),
            "note": "coupled_torque is reported, not judged: the impeller torque right after "
                    "6,290 beads enter fluctuates step to step"}
