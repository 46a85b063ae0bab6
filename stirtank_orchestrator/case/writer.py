"""Write a whole case (mesh, dictionaries, fields, LIGGGHTS script), file by file in place.

Why this way: a failed mesh or a refused value must not leave a case that looks runnable,
and a rewrite must never take a run's results with it. Everything is built in a hidden
sibling folder; only when every step has passed is each generated file moved onto its
place in the case (one atomic rename per file). Files the writer made last time and does
not make now are removed (``.stirtank/state.json`` lists them); nothing else in the folder
is touched (time folders, logs, dumps, post/, report/, the user's own files), and the
folder itself stays the same directory, so a shell or an open log in it keeps working.
A mesh whose inputs did not change is carried over instead of rebuilt. ``0.orig/`` keeps
the initial fields as written: a fresh run starts from it (``restore_initial_fields``).
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

from stirtank_orchestrator.case.liggghts_script import MESH_DIR, write_script, write_walls
from stirtank_orchestrator.case.openfoam_files import write_constant, write_fields, write_system
from stirtank_orchestrator.case_model import CaseSpec, plan
from stirtank_orchestrator.case_model.io import dumps
from stirtank_orchestrator.contracts import (
    CASE_FILE,
    CASE_STATE_DIR,
    MESH_FILE,
    PLAN_FILE,
    STATE_FILE,
    WRITTEN_SPEC_FILE,
)
from stirtank_orchestrator.exit_status import RunFailed
from stirtank_orchestrator.geometry.tank import TankGeometry
from stirtank_orchestrator.mesh.polymesh import MeshCheck, check_mesh
from stirtank_orchestrator.runner.signals import stop_signals_held

STATE_DIR = CASE_STATE_DIR  # the writer's own folder in a case (contracts.py)
#: the keys whose change forces a new mesh
MESH_SECTIONS = ("tank", "baffles", "impeller", "mrf")
MESH_NUMERICS = ("mesher", "mesh_level", "mesh_size", "polymesh")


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
    # polymesh only when given: meshes (and flow donors) made before the key existed keep
    # their key
    data["numerics"] = {k: getattr(spec.numerics, k) for k in MESH_NUMERICS
                        if k != "polymesh" or spec.numerics.polymesh is not None}
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


def case_key(spec: CaseSpec) -> str:
    return hashlib.sha256(dumps(spec).encode()).hexdigest()[:16]


#: keys a resume may change: it only moves the end of the run
RESUMABLE_CHANGES = ("schedule.end_time",)


def flat_keys(data: object, prefix: str = "") -> dict[str, object]:
    """A nested case (JSON) as its dotted keys and values."""
    if not isinstance(data, dict):
        return {prefix: data}
    out: dict[str, object] = {}
    for k, v in data.items():
        out.update(flat_keys(v, f"{prefix}.{k}" if prefix else str(k)))
    return out


_NO_DEFAULT = object()


def _field_default(spec: CaseSpec, dotted: str) -> object:
    """The schema's default (as JSON) of the key ``dotted``; a sentinel when it has none."""
    *path, name = dotted.split(".")
    parent: object = spec
    for part in path:
        parent = getattr(parent, part, None)
    fields = getattr(type(parent), "model_fields", {})
    if name not in fields or fields[name].is_required():
        return _NO_DEFAULT
    value = fields[name].get_default(call_default_factory=True)
    return value.model_dump(mode="json") if hasattr(value, "model_dump") else value


def changed_keys(case: Path, spec: CaseSpec) -> list[str] | None:
    """Keys whose value differs from the spec the case was written from; None when the
    case does not say what it was written from (written by an older version).

    A key the record lacks that ``spec`` holds at its schema default is no change: the
    schema grew a field since the case was written, and the run is the one it was."""
    try:
        old = json.loads((case / WRITTEN_SPEC_FILE).read_text())
    except (OSError, ValueError):
        return None
    a, b = flat_keys(old), flat_keys(spec.model_dump(mode="json"))
    grown = {k for k in b.keys() - a.keys() if _field_default(spec, k) == b[k]}
    return sorted(k for k in (a.keys() | b.keys()) - grown if a.get(k) != b.get(k))


def record_written(case: Path, spec: CaseSpec) -> None:
    """The case's record says it was written from ``spec`` (its key and its values)."""
    data = json.loads((case / STATE_FILE).read_text())
    data["case_key"] = case_key(spec)
    (case / STATE_FILE).write_text(json.dumps(data, indent=2))
    (case / WRITTEN_SPEC_FILE).write_text(json.dumps(spec.model_dump(mode="json"), indent=2))


def extend_end_time(case: Path, spec: CaseSpec) -> None:
    """Move the end of a written case to ``spec``'s end_time (controlDict, state, spec)."""
    import re

    control = case / "system" / "controlDict"
    text = control.read_text()
    new, n = re.subn(r"^(endTime\s+)[^;]+;", rf"\g<1>{spec.schedule.end_time!r};", text,
                     flags=re.M)
    if n != 1:
        raise RunFailed(f"{control}: no endTime entry to move")
    control.write_text(new)
    record_written(case, spec)


def is_current(case: Path, spec: CaseSpec) -> bool:
    """True when ``case`` was written from exactly this spec."""
    state = case / STATE_FILE
    if not state.is_file():
        return False
    return json.loads(state.read_text()).get("case_key") == case_key(spec)


def _reusable_mesh(case: Path, spec: CaseSpec) -> bool:
    state = case / STATE_FILE
    return (state.is_file() and json.loads(state.read_text()).get("mesh_key") == mesh_key(spec)
            and (case / "constant" / "polyMesh" / "faces").is_file())


def write_case(case: Path, spec: CaseSpec, n_procs: int = 1) -> WrittenCase:
    """Build the case for ``spec`` in a temporary folder, then move it onto ``case``."""
    case = Path(case).resolve()
    case.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{case.name}.tmp-", dir=_staging_parent(case)))
    tmp.chmod(0o755)
    try:
        written = _build(tmp, case, spec, n_procs)
        with stop_signals_held():  # the old case or the new one, never half of each
            _swap(tmp, case)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return WrittenCase(case, written[0], written[1], written[2])


def check_writable(case: Path) -> None:
    """Refuse (OSError naming the folder and the cause) a case folder that cannot be
    written: before its lock is taken or minutes of meshing are spent."""
    if os.statvfs(case).f_flag & os.ST_RDONLY:
        raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(case))
    if not os.access(case, os.W_OK):
        raise OSError(errno.EACCES, os.strerror(errno.EACCES), str(case))


def _staging_parent(case: Path) -> Path:
    """Where the new case is built: beside ``case`` so that the moves onto it are
    renames; inside it when it is a mount of its own (a rename across file systems
    fails). A case that cannot be written is refused before minutes of meshing."""
    if not case.is_dir():
        return case.parent
    check_writable(case)
    if case.stat().st_dev != case.parent.stat().st_dev:
        inside = case / STATE_DIR
        inside.mkdir(exist_ok=True)
        return inside
    return case.parent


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
        mesh_info = json.loads((case / MESH_FILE).read_text())
    else:
        mesh_info = _mesh(tmp, spec, case)
    check = check_mesh(tmp)
    if not check.ok:
        raise RunFailed(f"checkMesh failed {check.failed_checks} check(s) on the new mesh; "
                        f"see {case / 'log.checkMesh'} after a fix, or coarsen the mesh")
    mesh_info["check"] = check.to_dict()
    write_constant(tmp, spec, geo, pl, coupled=pl.coupled)
    write_fields(tmp, spec, geo, pl)
    shutil.copytree(tmp / "0", tmp / INITIAL_FIELDS)
    if pl.coupled:
        write_script(tmp, spec, geo, pl, write_walls(tmp, spec, geo))
    (tmp / STATE_DIR).mkdir(exist_ok=True)
    (tmp / MESH_FILE).write_text(json.dumps(mesh_info, indent=2))
    (tmp / STATE_FILE).write_text(json.dumps(
        {"case_key": case_key(spec), "mesh_key": mesh_key(spec)}, indent=2))
    (tmp / WRITTEN_SPEC_FILE).write_text(json.dumps(spec.model_dump(mode="json"), indent=2))
    report = {**pl.to_dict(), "cells": check.cells,
              "liquid_volume_mesh": mesh_info.get("liquid_volume_occ")}
    (tmp / PLAN_FILE).write_text(json.dumps(report, indent=2))
    return check, not reuse, report


def _mesh(tmp: Path, spec: CaseSpec, case: Path) -> dict[str, object]:
    """The case's mesher (``mesh.meshers``) builds tmp/constant/polyMesh."""
    from stirtank_orchestrator.mesh.meshers import mesher

    return mesher(spec).build(tmp, spec, case)


def _generated(root: Path) -> list[str]:
    """Every file below ``root``, as POSIX paths relative to it (symlinks as files)."""
    return sorted(p.relative_to(root).as_posix() for p in root.rglob("*")
                  if p.is_file() or p.is_symlink())


def _manifest(case: Path) -> list[str]:
    state = case / STATE_FILE
    try:
        return list(json.loads(state.read_text()).get("files", []))
    except (OSError, ValueError):
        return []


#: folders only the writer puts anything in (never a run's results): replaced whole
OWNED_DIRS = ("system", "constant", MESH_DIR, "0.orig")


def _swap(tmp: Path, case: Path) -> None:
    """Move each file of ``tmp`` onto its place in ``case`` (atomic per file); drop the files
    the last writing made that this one does not; leave everything else alone."""
    files = _generated(tmp)
    old = set(_manifest(case))
    state = tmp / STATE_FILE
    data = json.loads(state.read_text())
    data["files"] = files
    state.write_text(json.dumps(data, indent=2))
    case.mkdir(parents=True, exist_ok=True)
    for name in OWNED_DIRS:  # wholly the writer's: no leftover of an older writer stays
        if (tmp / name).is_dir():
            if (case / name).is_dir():
                shutil.rmtree(case / name)
            (tmp / name).rename(case / name)
    for rel in files:
        src, dest = tmp / rel, case / rel
        if not (src.exists() or src.is_symlink()):  # moved with its owned folder
            continue
        dest.parent.mkdir(parents=True, exist_ok=True)
        if dest.is_dir() and not dest.is_symlink():
            shutil.rmtree(dest)
        src.replace(dest)
    for rel in sorted(old - set(files)):
        (case / rel).unlink(missing_ok=True)
    shutil.rmtree(tmp, ignore_errors=True)


INITIAL_FIELDS = "0.orig"


def restore_initial_fields(case: Path) -> None:
    """``0/`` as the writer made it: a fresh run (or a retry) never starts from a state an
    earlier attempt left there (the developed flow is copied into ``0/``)."""
    orig = case / INITIAL_FIELDS
    if not orig.is_dir():
        return
    zero = case / "0"
    for f in orig.iterdir():
        shutil.copy2(f, zero / f.name)
