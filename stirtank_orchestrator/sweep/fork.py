"""A member that starts from a parent run's suspended state instead of from rest.

Why: every member of a force or contact study repeats the spin-up, the insertion and the
rise to a suspended state, ~1 h of the thesis tank's ~1.2 h, before its own forces even
matter. A fork copies one checkpoint of the parent (the fluid time folder and the
LIGGGHTS restart of the same time), writes the member's dictionaries and LIGGGHTS script
over it, and records where it came from; ``stirtank run --resume`` then goes on from
there. It holds only where the restart can take the change: forces, contact properties,
the speed, the coupling interval, the DEM step (the resumed script sets the step count to
the checkpoint's time over the new step, so the dumps' clock holds). Anything the restart
fixes (the beads, the mesh, the liquid) is refused by name.
"""

from __future__ import annotations

import json
import re
import shutil
import time
from pathlib import Path

from stirtank_orchestrator.case.openfoam_files import write_constant, write_system
from stirtank_orchestrator.case.writer import flat_keys, record_written
from stirtank_orchestrator.case_model import CaseSpec, SpecError, dumps, plan
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.contracts import (
    CASE_FILE,
    CASE_STATE_DIR,
    LOCK_FILE,
    PLAN_FILE,
    RUN_FILE,
    WRITTEN_SPEC_FILE,
)
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.geometry.tank import TankGeometry
from stirtank_orchestrator.runner.checkpoint import (
    RESTART_DIR,
    RESTART_PREFIX,
    copy_logs_until,
    latest_checkpoint,
    processor_dirs,
    time_folders,
)

#: keys (prefixes) a fork may change: what the restarted LIGGGHTS script and the rewritten
#: dictionaries take. ``models.turbulence`` is the liquid's and needs its own fields.
FORKABLE = ("name", "models.", "particles.sliding_friction", "particles.rolling_friction",
            "particles.restitution", "particles.contact_model", "particles.youngs_modulus",
            "particles.poisson_ratio",
            "impeller.rpm", "numerics.cfd_dt", "numerics.dem_dt", "numerics.dump_",
            "numerics.write_interval",
            "schedule.end_time", "ert.")
NOT_FORKABLE = ("models.turbulence",)
#: the earliest parent time a member may fork from, in insertion durations after the
#: insertion starts: every bead in, and as long again to be lifted (the thesis schedule:
#: t >= 2 s)
MIN_FORK_INSERTIONS = 2.0


def earliest_fork(parent_spec: dict[str, object]) -> float:
    """The parent's first time with a suspension to fork from [s]."""
    schedule = parent_spec.get("schedule")
    if not isinstance(schedule, dict):
        return 0.0
    return float(schedule.get("insertion_start") or 0.0) + \
        MIN_FORK_INSERTIONS * float(schedule.get("insertion_duration") or 0.0)
#: parent files and folders a fork copies (besides the checkpoint's time folders and
#: restart): the mesh, the generated case and its records
COPIED = ("constant", "system", "0", "0.orig", "meshes", PLAN_FILE, CASE_STATE_DIR)


def fork_changes(parent_spec: dict[str, object], spec: CaseSpec) -> dict[str, list[object]]:
    """Key -> [parent's value, member's value] for every key that differs; BadInput naming
    the keys a restart cannot take. A key the parent's record lacks (written before the
    key existed) counts at its default, as the parent ran."""
    try:
        parent_spec = validate(parent_spec).model_dump(mode="json")
    except (SpecError, ValueError):
        pass  # a record the model no longer reads: compared as written
    a, b = flat_keys(parent_spec), flat_keys(spec.model_dump(mode="json"))
    changed = {k: [a.get(k), b.get(k)] for k in sorted(a.keys() | b.keys())
               if a.get(k) != b.get(k)}
    refused = [k for k in changed if k in NOT_FORKABLE or not k.startswith(FORKABLE)]
    if refused:
        raise BadInput(f"fork: {', '.join(refused)} differ from the parent's, and a restart "
                       "keeps them as the parent had them (the beads, the mesh or the liquid)"
                       f"; allowed to change: {', '.join(FORKABLE[1:])}; hint: "
                       "start this member from rest (start = \"rest\")")
    return changed


def check_fork_time(t_fork: float, spec: CaseSpec) -> None:
    """The member's clock counts its own DEM steps from zero: the fork must fall on one."""
    dt = plan(spec).dem_dt
    steps = t_fork / dt
    if abs(steps - round(steps)) > 1e-6:  # a step count off by round-off only
        raise BadInput(f"fork: t = {t_fork:.9g} s is not a whole number of the member's DEM "
                       f"steps ({dt:g} s); allowed: a checkpoint time on that step; hint: "
                       "fork at another checkpoint, or start this member from rest")


def parent_checkpoint(parent: Path, at: float | None, n_procs: int) -> str:
    """The parent's checkpoint (time folder name) to fork from: ``at``, else its latest."""
    if not (parent / CASE_FILE).is_file() or not (parent / WRITTEN_SPEC_FILE).is_file():
        raise BadInput(f"fork: parent {parent} is not a written case folder; hint: give the "
                       "folder of a run (it holds its case file and written-case record)")
    earliest = earliest_fork(json.loads((parent / WRITTEN_SPEC_FILE).read_text()))
    latest = latest_checkpoint(parent, n_procs)
    if latest is None:
        raise BadInput(f"fork: parent {parent} has no checkpoint on {n_procs} rank(s); hint: "
                       "run it past its first write time")
    folders = processor_dirs(parent) if n_procs > 1 else [parent]
    times = time_folders(folders[0])
    name = latest if at is None else next(
        (n for n, t in times.items() if abs(t - at) <= 1e-9 * max(1.0, at)), None)
    if name is None or float(name) > float(latest) or \
            not (parent / RESTART_DIR / (RESTART_PREFIX + name)).is_file():
        kept = sorted(t for n, t in times.items() if t >= earliest and
                      (parent / RESTART_DIR / (RESTART_PREFIX + n)).is_file())
        raise BadInput(f"fork: parent {parent} has no complete checkpoint at t = {at}; "
                       f"allowed: {kept}; hint: give one of them, or leave time out for "
                       "the latest")
    if float(name) < earliest - 1e-9:
        raise BadInput(f"fork: t = {name} s of parent {parent} is before its suspension "
                       f"(allowed: t >= {earliest:g} s, the insertion's start plus twice its "
                       "duration)")
    return name


def _copy_tree(src: Path, dst: Path) -> None:
    if src.is_dir():
        shutil.copytree(src, dst, symlinks=True)
    elif src.is_file():
        shutil.copy2(src, dst)


def _set_shaft_omega(folder: Path, omega: float) -> None:
    """The shaft's rotatingWallVelocity in a time folder's U takes the member's speed."""
    path = folder / "U"
    if not path.is_file():
        return
    text = path.read_text()
    new = re.sub(r"(type\s+rotatingWallVelocity;[^}]*?omega\s+)[^;]+;",
                 lambda m: f"{m.group(1)}{omega!r};", text, flags=re.S)
    if new != text:
        path.write_text(new)


def _copy_logs(parent: Path, member: Path, name: str) -> None:
    """The coupling log up to the fork: the member's run.json counts beads over its own
    history, and its heartbeat reads the log's last row."""
    copy_logs_until(parent, member, name)


def fork_case(parent: Path, member: Path, spec: CaseSpec, n_procs: int,
              at: float | None = None, keep: tuple[str, ...] = ()) -> dict[str, object]:
    """Make ``member`` (holding only its case file) a copy of ``parent``'s checkpoint at
    ``at`` (default: its latest) with ``spec``'s changes; returns the ``forked_from``
    record, also written into the member's run.json (status interrupted at the fork).
    ``keep``: other files the folder may already hold (the sweep member's own log)."""
    parent, member = parent.resolve(), member.resolve()
    member.mkdir(parents=True, exist_ok=True)
    if parent == member:
        raise BadInput(f"fork: {member} is its own parent")
    extra = sorted(p.name for p in member.iterdir() if p.name not in (CASE_FILE, *keep)) \
        if member.is_dir() else []
    if extra:
        raise BadInput(f"fork: {member} already holds {', '.join(extra[:6])}; a fork writes "
                       "into a folder with only its case file; hint: --resume goes on with "
                       "an earlier fork")
    name = parent_checkpoint(parent, at, n_procs)
    parent_spec = json.loads((parent / WRITTEN_SPEC_FILE).read_text())
    changes = fork_changes(parent_spec, spec)
    t_fork = float(name)
    check_fork_time(t_fork, spec)
    if spec.schedule.end_time <= t_fork:
        raise BadInput(f"fork: schedule.end_time = {spec.schedule.end_time:g} s is not after "
                       f"the fork at t = {name} s; allowed: > {name}")
    parent_run = json.loads((parent / RUN_FILE).read_text()) \
        if (parent / RUN_FILE).is_file() else {}
    staging = member.parent / f".{member.name}.fork-tmp"
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    try:
        for item in COPIED:
            _copy_tree(parent / item, staging / item)
        (staging / LOCK_FILE).unlink(missing_ok=True)
        for proc in processor_dirs(parent) if n_procs > 1 else []:
            _copy_tree(proc / "constant", staging / proc.name / "constant")
            _copy_tree(proc / name, staging / proc.name / name)
        if n_procs == 1:
            _copy_tree(parent / name, staging / name)
        (staging / RESTART_DIR).mkdir(parents=True)
        shutil.copy2(parent / RESTART_DIR / (RESTART_PREFIX + name),
                     staging / RESTART_DIR / (RESTART_PREFIX + name))
        (staging / "DEM" / "post").mkdir(parents=True)
        _copy_logs(parent, staging, name)
        (staging / CASE_FILE).write_text(dumps(spec))
        geo, pl = TankGeometry.from_spec(spec), plan(spec)
        write_system(staging, spec, n_procs)
        write_constant(staging, spec, geo, pl, coupled=pl.coupled)
        for folder in [staging, *processor_dirs(staging)]:
            _set_shaft_omega(folder / name, round(pl.omega, 6))
        record_written(staging, spec)
        old_plan = json.loads((staging / PLAN_FILE).read_text())
        (staging / PLAN_FILE).write_text(json.dumps({**old_plan, **pl.to_dict()}, indent=2))
        record = {"parent": str(parent), "parent_case": parent_spec.get("name"),
                  "time": t_fork, "changes": {k: v for k, v in changes.items()
                                              if k not in ("name", "schedule.end_time")},
                  "forked_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
        run = {"status": "interrupted", "n_procs": n_procs, "end_time": spec.schedule.end_time,
               "simulated_time": t_fork, "resumed_from": None, "forked_from": record,
               "error": f"forked at t = {name} s; continue with --resume",
               "initial_flow": parent_run.get("initial_flow", {"method": "forked"}),
               "particles_final": parent_run.get("particles_final"),
               "wall_time_s": 0.0, "core_seconds": 0.0, "steps": 0}
        (staging / RUN_FILE).write_text(json.dumps(run, indent=2))
        for item in staging.iterdir():  # the member's case file last: the fork is whole
            if item.name != CASE_FILE:
                item.replace(member / item.name)
        (staging / CASE_FILE).replace(member / CASE_FILE)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return record
