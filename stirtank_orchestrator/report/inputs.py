"""What a report reads: one run folder, a sweep folder, or verification records.

Folder layouts are those of docs/contracts.md. Loading never raises for missing pieces: each
piece is ``None`` plus a line in ``problems`` that says how to get it, so every report
section can say what is missing instead of crashing.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case_model import SpecError, load, read_raw
from stirtank_orchestrator.contracts import (
    CASE_FILE,
    MARKERS_DIR,
    MEMBERS_DIR,
    RESULTS_FILE,
    RUN_FILE,
    STATE_FILE,
    SWEEP_FILE,
)
from stirtank_orchestrator.exit_status import BadInput

SWEEP_STATE_DIR = MARKERS_DIR  # where sweep/state.py writes the members' markers


@dataclass
class RunData:
    """One case folder as the report sees it."""

    name: str
    path: Path
    case: dict[str, Any] | None = None  # the validated case (raw TOML only when refused)
    run: dict[str, Any] | None = None
    results: dict[str, Any] | None = None
    state: dict[str, Any] | None = None
    settings: dict[str, Any] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)

    @property
    def means(self) -> dict[str, float] | None:
        """Mean of the per-frame indexes over the steady window (thesis's Table 9 choice)."""
        if self.results is None:
            return None
        return dict(self.results["average"]["mean_of_indexes"])

    def value(self, dotted: str) -> Any:
        """A case-file value by dotted key (``impeller.rpm``); member settings win."""
        if dotted in self.settings:
            return self.settings[dotted]
        node: Any = self.case or {}
        for part in dotted.split("."):
            if not isinstance(node, dict) or part not in node:
                return None
            node = node[part]
        return node


@dataclass
class SweepData:
    """A sweep folder: manifest plus its members."""

    name: str
    path: Path
    manifest: dict[str, Any]
    members: list[RunData]
    problems: list[str] = field(default_factory=list)

    @property
    def reference(self) -> str | None:
        return self.manifest.get("reference")

    @property
    def experiment(self) -> bool:
        return bool(self.manifest.get("experiment"))

    def member(self, name: str | None) -> RunData | None:
        return next((m for m in self.members if m.name == name), None)


def _read_json(path: Path, problems: list[str]) -> dict[str, Any] | None:
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        problems.append(f"{path}: unreadable JSON ({exc})")
        return None
    if not isinstance(data, dict):
        problems.append(f"{path}: expected a JSON object, got {type(data).__name__}")
        return None
    return data


def _read_case(path: Path, problems: list[str]) -> dict[str, Any] | None:
    """The validated case as plain values (every key, in SI); a refused case file as it is
    written, with the refusal among the problems (None when it is not even TOML)."""
    try:
        return load(path).model_dump(mode="json", exclude_none=True)
    except SpecError as exc:
        why = "; ".join(str(i) for i in exc.issues)
        problems.append(f"{path}: refused ({why}); fix it with `stirtank check {path.parent}`")
    try:
        return read_raw(path)
    except SpecError:
        return None


def post_if_missing(path: Path) -> str | None:
    """Run `stirtank post --skip-empty` (serial, otherwise default options) on a run with
    dumps and no results: a run's first dumps come before the insertion and hold no
    particles. Returns why it could not, or None."""
    from stirtank_orchestrator.ert.post import (
        PostOptions,
        post_process,
        read_case,
        write_outputs,
    )

    if (path / RESULTS_FILE).is_file() or not any((path / "DEM" / "post").glob("dump*")):
        return None
    try:
        results = post_process(path, PostOptions(skip_empty=True), comm=None)
        if results is not None:
            write_outputs(path, results, read_case(path).text)
    except ValueError as exc:
        return f"`stirtank post {path}` refused: {exc}"
    return None


def load_run(path: Path, name: str | None = None, settings: dict[str, Any] | None = None,
             post: bool = False) -> RunData:
    """Read the case file, run.json, post/results.h5 and the sweep state marker if present;
    with ``post``, post-process first where dumps exist and results do not."""
    from stirtank_orchestrator.ert.store import read_results  # h5py: only when reporting

    run = RunData(name or path.resolve().name, path, settings=dict(settings or {}))
    if post and (why := post_if_missing(path)):
        run.problems.append(why)
    case_path = path / CASE_FILE
    if case_path.is_file():
        run.case = _read_case(case_path, run.problems)
    else:
        run.problems.append(f"no {CASE_FILE}: write one with `stirtank init {path}`")
    run.run = _read_json(path / RUN_FILE, run.problems)
    if run.run is None:
        run.problems.append(f"no {RUN_FILE}: the case has not been run (`stirtank run {path}`)")
    run.state = _read_json(path / STATE_FILE, run.problems)
    res = path / RESULTS_FILE
    if res.is_file():  # a damaged file stops the report (BadInput names it and the fix)
        run.results = read_results(res)
    else:
        run.problems.append(f"no {RESULTS_FILE}: run `stirtank post {path}` first")
    return run


def is_sweep(path: Path) -> bool:
    return (path / SWEEP_FILE).is_file()


def load_sweep(path: Path, post: bool = False) -> SweepData:
    """Read sweep.json and each member folder it lists."""
    problems: list[str] = []
    manifest = _read_json(path / SWEEP_FILE, problems)
    if manifest is None:
        raise BadInput(f"{path / SWEEP_FILE}: {problems[0] if problems else 'missing'}")
    members_raw = manifest.get("members")
    if not isinstance(members_raw, list):
        raise BadInput(f"{path / SWEEP_FILE}: 'members' must be a list (got "
                       f"{type(members_raw).__name__}); see docs/contracts.md")
    members = []
    for i, m in enumerate(members_raw):
        if not isinstance(m, dict) or "name" not in m:
            raise BadInput(f"{path / SWEEP_FILE}: members[{i}] needs a 'name'")
        rel = Path(str(m.get("dir", f"{MEMBERS_DIR}/{m['name']}")))
        if rel.is_absolute() or ".." in rel.parts:
            raise BadInput(f"{path / SWEEP_FILE}: members[{i}].dir = {str(rel)!r} must be a "
                           "relative path inside the sweep folder")
        folder = path / rel
        if folder.is_dir():
            run = load_run(folder, str(m["name"]), m.get("settings") or {}, post=post)
        else:
            run = RunData(str(m["name"]), folder, settings=dict(m.get("settings") or {}))
            run.problems.append(f"member folder {folder} missing: run `stirtank sweep "
                                f"{manifest.get('file', path)}`")
        if run.state is None:  # the sweep code keeps markers at <sweep>/state/<name>.json
            run.state = _read_json(path / SWEEP_STATE_DIR / f"{run.name}.json", problems)
        members.append(run)
    return SweepData(str(manifest.get("name", path.resolve().name)), path, manifest, members,
                     problems)


def load_verify(path: Path) -> dict[str, Any]:
    """A `stirtank verify SCENE --json FILE` record; refused with the missing key named."""
    problems: list[str] = []
    data = _read_json(path, problems)
    if data is None:
        raise BadInput(problems[0] if problems else f"{path}: no such file")
    for key in ("scene", "relative_error", "wall_time_s"):
        if key not in data:
            raise BadInput(f"{path}: verification record lacks {key!r}; write it with "
                           "`stirtank verify SCENE --json FILE`")
    return data
