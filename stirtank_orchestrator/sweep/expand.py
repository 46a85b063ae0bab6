"""Lay a sweep out on disk: ``sweep.json``, ``members/<name>/`` case files, markers.

Why refuse a changed member instead of overwriting it: a member folder may hold hours of
results; a sweep file edited afterwards must not silently turn them into results of a
different case. A member whose case file is unchanged is kept as it is (finished ones are
never touched); new members are added.
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case_model import CaseSpec, dumps, loads
from stirtank_orchestrator.contracts import CASE_FILE, MEMBERS_DIR, SWEEP_FILE
from stirtank_orchestrator.sweep.safety import check_name, check_path
from stirtank_orchestrator.sweep.state import member_dir, read_marker, write_marker
from stirtank_orchestrator.sweep.sweep_file import Sweep, SweepError


def manifest(sweep: Sweep) -> dict[str, Any]:
    """The ``sweep.json`` of docs/contracts.md."""
    return {
        "name": sweep.name,
        "description": sweep.description,
        "file": sweep.source,
        "base": sweep.base.model_dump(mode="json"),
        "reference": sweep.reference,
        "experiment": sweep.experiment,
        "fork": asdict(sweep.fork) if sweep.fork else None,
        "flow_from": sweep.flow_from,
        "members": [{"name": m.name, "settings": m.settings, "start": m.start,
                     "dir": f"{MEMBERS_DIR}/{m.name}"} for m in sweep.members],
    }


def _same_case(on_disk: CaseSpec, spec: CaseSpec, forked: bool) -> bool:
    """A forked member's end_time is its own (the fork and the stop rule move it)."""
    if on_disk == spec or not forked:
        return on_disk == spec
    moved = on_disk.schedule.model_copy(update={"end_time": spec.schedule.end_time})
    return on_disk.model_copy(update={"schedule": moved}) == spec


def _check_existing(out: Path, sweep: Sweep) -> None:
    """Refuse before writing anything when a member on disk is another case now."""
    for m in sweep.members:
        existing = member_dir(out, m.name) / CASE_FILE
        if existing.is_file() and not _same_case(loads(existing.read_text(), str(existing)),
                                                  m.spec, m.start == "fork"):
            raise SweepError(
                f"member {m.name}: {existing} holds a different case than the sweep file "
                "now gives; hint: write the changed sweep to a new --out folder")
    old = out / SWEEP_FILE
    if old.is_file():
        name = json.loads(old.read_text()).get("name")
        if name != sweep.name:
            raise SweepError(f"{out} holds sweep {name!r}, not {sweep.name!r}; hint: "
                             "choose another --out folder")


def write_sweep(sweep: Sweep, out: Path) -> Path:
    """Create or extend the sweep folder ``out``; returns its absolute path."""
    out = check_path(out, "--out")
    for m in sweep.members:
        check_name(m.name, "member name")
    _check_existing(out, sweep)
    out.mkdir(parents=True, exist_ok=True)
    for m in sweep.members:
        case = member_dir(out, m.name)
        if not (case / CASE_FILE).is_file():
            case.mkdir(parents=True, exist_ok=True)
            tmp = case / (CASE_FILE + ".tmp")
            tmp.write_text(dumps(m.spec))
            tmp.replace(case / CASE_FILE)
        if not read_marker(out, m.name):
            write_marker(out, m.name, "pending")
    data = manifest(sweep)
    old = out / SWEEP_FILE
    if old.is_file():  # members written by an earlier launch (e.g. another --only) stay
        names = {m["name"] for m in data["members"]}
        data["members"] += [m for m in json.loads(old.read_text()).get("members", [])
                            if m.get("name") not in names]
    tmp = out / (SWEEP_FILE + ".tmp")
    tmp.write_text(json.dumps(data, indent=2))
    tmp.replace(out / SWEEP_FILE)
    return out
