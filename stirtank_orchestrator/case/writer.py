"""Write a whole case (mesh, dictionaries, fields, LIGGGHTS script) atomically.

Why atomically: a failed mesh or a refused value must not leave a case that looks
runnable. Everything is built in a hidden sibling folder; only when every step has passed
does it replace the case folder (the old one is moved aside first, then removed). A mesh
whose inputs did not change is carried over instead of rebuilt.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

from stirtank_orchestrator.case.dem import MESH_DIR, write_script, write_walls
from stirtank_orchestrator.case.foam import write_constant, write_fields, write_system
from stirtank_orchestrator.geometry.tank import TankGeometry
from stirtank_orchestrator.mesh.foam_mesh import MeshCheck, check_mesh, gmsh_to_foam
from stirtank_orchestrator.spec import CASE_FILE, CaseSpec, plan
from stirtank_orchestrator.spec.io import dumps

STATE_DIR = ".stirtank"
#: the keys whose change forces a new mesh
MESH_SECTIONS = ("tank", "baffles", "impeller", "mrf")
MESH_NUMERICS = ("mesher", "mesh_level", "mesh_size")


@dataclass(frozen=True)
class WrittenCase:
    path: Path
    mesh: MeshCheck
    remeshed: bool
    plan: dict[str, object]


def mesh_key(spec: CaseSpec) -> str:
    """Hash of everything the mesh depends on."""
    data = {k: (getattr(spec, k).model_dump() if getattr(spec, k) else None)
            for k in MESH_SECTIONS}
    data["numerics"] = {k: getattr(spec.numerics, k) for k in MESH_NUMERICS}
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


def case_key(spec: CaseSpec) -> str:
    return hashlib.sha256(dumps(spec).encode()).hexdigest()[:16]


def is_current(case: Path, spec: CaseSpec) -> bool:
    """True when ``case`` was written from exactly this spec."""
    state = case / STATE_DIR / "state.json"
    if not state.is_file():
        return False
    return json.loads(state.read_text()).get("case_key") == case_key(spec)


def _reusable_mesh(case: Path, spec: CaseSpec) -> bool:
    state = case / STATE_DIR / "state.json"
    return (state.is_file() and json.loads(state.read_text()).get("mesh_key") == mesh_key(spec)
            and (case / "constant" / "polyMesh" / "faces").is_file())


def write_case(case: Path, spec: CaseSpec, n_procs: int = 1) -> WrittenCase:
    """Build the case for ``spec`` in a temporary folder, then move it onto ``case``."""
    case = Path(case).resolve()
    case.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{case.name}.tmp-", dir=case.parent))
    tmp.chmod(0o755)
    try:
        written = _build(tmp, case, spec, n_procs)
        _swap(tmp, case)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return WrittenCase(case, written[0], written[1], written[2])


def _build(tmp: Path, case: Path, spec: CaseSpec, n_procs: int
           ) -> tuple[MeshCheck, bool, dict[str, object]]:
    geo = TankGeometry.from_spec(spec)
    pl = plan(spec)
    source = case / CASE_FILE
    if source.is_file():
        shutil.copy2(source, tmp / CASE_FILE)
    else:
        (tmp / CASE_FILE).write_text(dumps(spec))
    write_system(tmp, spec, n_procs)
    reuse = _reusable_mesh(case, spec)
    if reuse:
        shutil.copytree(case / "constant" / "polyMesh", tmp / "constant" / "polyMesh")
        mesh_info = json.loads((case / STATE_DIR / "mesh.json").read_text())
    else:
        mesh_info = _mesh(tmp, spec)
    check = check_mesh(tmp)
    if not check.ok:
        raise RuntimeError(f"checkMesh failed {check.failed_checks} check(s) on the new mesh; "
                           f"see {case / 'log.checkMesh'} after a fix, or coarsen the mesh")
    mesh_info["check"] = check.to_dict()
    write_constant(tmp, spec, geo, pl, coupled=pl.coupled)
    write_fields(tmp, spec, geo, pl)
    if pl.coupled:
        write_script(tmp, spec, geo, pl, write_walls(tmp, spec, geo))
    state = tmp / STATE_DIR
    state.mkdir(exist_ok=True)
    (state / "mesh.json").write_text(json.dumps(mesh_info, indent=2))
    (state / "state.json").write_text(json.dumps(
        {"case_key": case_key(spec), "mesh_key": mesh_key(spec)}, indent=2))
    report = {**pl.to_dict(), "cells": check.cells,
              "liquid_volume_mesh": mesh_info.get("liquid_volume_occ")}
    (tmp / "plan.json").write_text(json.dumps(report, indent=2))
    return check, not reuse, report


def _mesh(tmp: Path, spec: CaseSpec) -> dict[str, object]:
    if spec.numerics.mesher == "snappy":
        from stirtank_orchestrator.mesh.snappy import snappy_mesh

        return snappy_mesh(tmp, spec)
    from stirtank_orchestrator.mesh.gmsh_tet import generate

    result = generate(spec, tmp / MESH_DIR)
    gmsh_to_foam(tmp, result.msh, inflow=spec.tank.inflow > 0)
    result.msh.unlink()  # the polyMesh holds it now
    return {"mesher": "gmsh", "tets": result.n_tets, "bulk_size": result.bulk_size,
            "liquid_volume_occ": result.liquid_volume, "seconds": result.seconds}


def _swap(tmp: Path, case: Path) -> None:
    """Replace ``case`` by ``tmp``: two renames, the old folder removed last."""
    if case.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{case.name}.old-", dir=case.parent))
        old.rmdir()
        case.rename(old)
        tmp.rename(case)
        shutil.rmtree(old, ignore_errors=True)
    else:
        tmp.rename(case)
