"""Point a written case at its start: the fresh LIGGGHTS script, or a checkpoint's.

Why a second script instead of editing the first: ``in.liggghts`` stays what the case
file says (a fresh run uses it again); ``in.liggghts.resume`` reads the restart file of
the checkpoint. ``constant/couplingProperties`` names the one the solver reads.
"""

from __future__ import annotations

import re
from pathlib import Path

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


def prepare_resume(case: Path, spec: CaseSpec, time_name: str) -> None:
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
                       restart_time=float(time_name))
    use_script(case, out.name)
