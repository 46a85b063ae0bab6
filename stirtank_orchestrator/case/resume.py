"""Point a written case at its start: the fresh LIGGGHTS script, or a checkpoint's.

Why a second script instead of editing the first: ``in.liggghts`` stays what the case
file says (a fresh run uses it again); ``in.liggghts.resume`` reads the restart file of
the checkpoint. ``constant/couplingProperties`` names the one the solver reads.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case.liggghts_script import MESH_DIR, write_script
from stirtank_orchestrator.case.openfoam_files import write_coupling
from stirtank_orchestrator.case_model import CaseSpec, plan
from stirtank_orchestrator.exit_status import RunFailed
from stirtank_orchestrator.geometry.tank import TankGeometry
from stirtank_orchestrator.runner.checkpoint import RESTART_DIR, RESTART_PREFIX, is_coupled

FRESH_SCRIPT = "in.liggghts"
_SCRIPT_ENTRY = re.compile(r'^(liggghtsScript\s+)"[^"]*";', re.M)


def use_script(case: Path, script: str) -> None:
    """Make the solver read ``script`` (relative to the case)."""
    path = case / "constant" / "couplingProperties"
    text = path.read_text()
    new, n = _SCRIPT_ENTRY.subn(lambda m: f'{m.group(1)}"{script}";', text)
    if n != 1:
        raise RunFailed(f"{path}: no liggghtsScript entry to point at {script}")
    if new != text:
        path.write_text(new)


def prepare_fresh(case: Path) -> None:
    if is_coupled(case):
        use_script(case, FRESH_SCRIPT)


def new_dem_step_at(forked_from: dict[str, Any] | None, time_name: str) -> bool:
    """Whether ``time_name`` is the checkpoint a fork onto another DEM step starts from
    (run.json's ``forked_from``): only there does the restart's step count need resetting.
    Elsewhere the script stays as it was: LIGGGHTS takes a restart's reset only as the
    last command before a run, and a resume inside the insertion defines a batch's fix
    before its first run."""
    fork = forked_from or {}
    changed = any(k.startswith("numerics.dem_dt") for k in fork.get("changes") or {})
    return changed and abs(float(fork.get("time", -1.0)) - float(time_name)) <= 1e-9


def prepare_resume(case: Path, spec: CaseSpec, time_name: str,
                   forked_from: dict[str, Any] | None = None) -> None:
    """Write ``in.liggghts.resume`` reading the DEM checkpoint of ``time_name``, and the
    couplingProperties of this version (its insertion batches: the solver skips those the
    checkpoint's step has passed)."""
    if not is_coupled(case):
        return
    restart = (RESTART_DIR / (RESTART_PREFIX + time_name)).as_posix()
    stl = sorted(p.stem for p in (case / MESH_DIR).glob("*.stl"))
    pl, geo = plan(spec), TankGeometry.from_spec(spec)
    write_coupling(case, spec, geo, pl)
    out = write_script(case, spec, geo, pl, stl, restart=restart,
                       restart_time=float(time_name) if new_dem_step_at(forked_from, time_name)
                       else None)
    use_script(case, out.name)
