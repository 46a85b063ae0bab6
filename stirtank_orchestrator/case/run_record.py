"""A case's run record (run.json): read it, refusing a damaged one by name, and tell
whether the run it records is complete."""

from __future__ import annotations

import json
from pathlib import Path

from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.contracts import RUN_FILE
from stirtank_orchestrator.exit_status import BadInput


def read_run(case: Path) -> dict[str, object]:
    """The case's run.json, or {} when it has none; a damaged one is refused by name
    (BadInput, exit 2), never taken as absent: it would make a finished run look new."""
    path = case / RUN_FILE
    if not path.is_file():
        return {}
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as err:
        raise BadInput(f"{path}: damaged, not a JSON run record ({err}); hint: restore it "
                       f"from a copy, or stirtank run {case} --overwrite starts again") from None
    if not isinstance(data, dict):
        raise BadInput(f"{path}: damaged, a JSON {type(data).__name__} where a run record "
                       f"(object) belongs; hint: restore it, or stirtank run {case} --overwrite")
    return data


def run_complete(previous: dict[str, object], spec: CaseSpec) -> bool:
    """Whether a run record ``previous`` reached this case's end time: a resume of it has
    nothing to do (and so writes nothing)."""
    return previous.get("status") == "complete" and \
        number(previous, "simulated_time") >= spec.schedule.end_time - 0.5 * spec.numerics.cfd_dt


def number(data: dict[str, object], key: str) -> float:
    """A record's number under ``key``; 0 when absent or not a number (a record of an
    earlier version, or of a run that stopped before it was known)."""
    value = data.get(key, 0.0)
    return float(value) if isinstance(value, (int, float)) else 0.0
