"""Sweep files: a base case plus axes (a product) or named variants, checked up front.

A sweep file (TOML)::

    name = "thesis-rpm"
    experiment = true                  # Eq. 67 against the thesis experiment applies
    reference = "rpm-800"              # optional: the member others are compared with
    [base]
    preset = "thesis-550rpm"           # optional; then overrides in the case-file layout:
    [base.case.schedule]
    end_time = 10.0
    [axes]                             # product of axes ...
    "impeller.rpm" = [450, 500, 550]
    [labels]                           # optional: short labels for member names
    "impeller.rpm" = "rpm"             # -> rpm-450, rpm-500, ...
    # ... or named variants (not both):
    # [[variants]]
    # name = "1A"
    # models.drag = "DiFelice"
    # start = "rest"                   # this one from rest although [fork] is given
    [fork]                             # optional: members start from a run's checkpoint
    parent = "runs/1c"                 # that run's folder (relative to the sweep file)
    time = 7.1                         # its checkpoint; default its latest
    [stop]                             # forked members: run until averaged enough
    min_time = 1.5                     # simulated s after the fork before judging
    max_time = 3.0                     # the cap, simulated s after the fork
    step = 0.5                         # simulated s added while a half-width is wide
    SI = 0.03                          # 95 % half-width targets of the means
    DI = 0.05
    min_n_eff = 5                      # and each mean over at least this many
                                       # correlation times (a shorter series' tau is
                                       # too uncertain for its half-width to count)
    flow_from = "runs/spinup"          # optional: the liquid flow of members from rest

Keys are the case file's dotted paths (``models.drag``, ``impeller.rpm``,
``particles.youngs_modulus``); ``drag`` and ``rpm`` are accepted as short forms. Every
member is validated through :class:`CaseSpec` before anything is written, and a refusal
names the member and the key path.
"""

from __future__ import annotations

import copy
import itertools
import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case_model import CaseSpec, SpecError
from stirtank_orchestrator.case_model.io import parse, validate
from stirtank_orchestrator.case_model.presets import preset_data, preset_names
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.sweep.safety import check_name

SHIPPED = Path(__file__).resolve().parent / "shipped"
ALIASES = {"rpm": "impeller.rpm", "drag": "models.drag"}
#: setting one of these clears the others: the case file takes exactly one of each group
EXCLUSIVE = (
    ("numerics.mesh_level", "numerics.mesh_size"),
    ("numerics.dem_dt", "numerics.dem_dt_rayleigh_fraction"),
    ("particles.weight_fraction", "particles.volume_fraction", "particles.count"),
)
TOP_KEYS = {"name", "description", "experiment", "reference", "base", "axes", "variants",
            "labels", "fork", "stop", "flow_from"}
STARTS = ("rest", "fork")


class SweepError(BadInput):
    """The sweep file was refused; the message names the member and the key path."""


@dataclass(frozen=True)
class Member:
    """One run of the sweep: its name, the keys it sets, the validated case."""

    name: str
    sets: dict[str, Any]
    spec: CaseSpec
    settings: dict[str, Any] = field(default_factory=dict)  # what differs from the base
    start: str = "rest"  # "fork": from the sweep's [fork] parent's checkpoint
    start_note: str = ""  # why a member of a forked sweep starts from rest


@dataclass(frozen=True)
class Sweep:
    name: str
    description: str
    source: str
    base: CaseSpec
    members: list[Member]
    reference: str | None
    experiment: bool
    fork: ForkPlan | None = None
    flow_from: str | None = None  # a donor of the liquid flow for members from rest


@dataclass(frozen=True)
class StopRule:
    """When a forked member has averaged enough: both half-widths at most their targets,
    each over at least ``min_n_eff`` correlation times, after ``min_time``; or
    ``max_time`` of simulated time after the fork."""

    min_time: float = 1.5
    max_time: float = 3.0
    step: float = 0.5
    targets: dict[str, float] = field(default_factory=lambda: {"SI": 0.03, "DI": 0.05})
    min_n_eff: float = 5.0


@dataclass(frozen=True)
class ForkPlan:
    parent: str  # absolute path of the parent run
    time: float | None  # its checkpoint; None: its latest
    stop: StopRule


def shipped_names() -> list[str]:
    return sorted(p.stem for p in SHIPPED.glob("*.toml"))


def resolve(file_or_name: str) -> Path:
    """A sweep file path, or the shipped sweep of that name."""
    path = Path(file_or_name)
    if path.is_file():
        return path
    shipped = SHIPPED / f"{file_or_name}.toml"
    if shipped.is_file():
        return shipped
    raise SweepError(f"sweep {file_or_name!r}: no such file and no shipped sweep of that "
                     f"name; shipped: {shipped_names()}")


def flatten(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested tables -> dotted keys (``{"models": {"drag": x}}`` -> ``{"models.drag": x}``)."""
    out: dict[str, Any] = {}
    for key, value in data.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, path + "."))
        else:
            out[ALIASES.get(path, path)] = value
    return out


def set_path(data: dict[str, Any], path: str, value: Any) -> None:
    """Set dotted ``path`` in nested ``data``, clearing keys exclusive with it."""
    for group in EXCLUSIVE:
        if path in group:
            for other in group:
                if other != path:
                    section, key = other.split(".")
                    if isinstance(data.get(section), dict):
                        data[section].pop(key, None)
    parts = path.split(".")
    node = data
    for part in parts[:-1]:
        child = node.get(part)
        if not isinstance(child, dict):
            child = {}
            node[part] = child
        node = child
    node[parts[-1]] = value


def _value_label(value: Any) -> str:
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, float):
        return f"{value:g}".replace("e+", "e")
    return str(value)


def _axis_members(axes: dict[str, Any], labels: dict[str, Any]
                  ) -> list[tuple[str, dict[str, Any]]]:
    flat = flatten(axes)
    for key, values in flat.items():
        if not isinstance(values, list) or not values:
            raise SweepError(f"axes.{key} = {values!r}: an axis is a non-empty list of "
                             f"values; hint: {key} = [value1, value2]")
    keys = list(flat)
    out = []
    for combo in itertools.product(*(flat[k] for k in keys)):
        name = "_".join(f"{labels.get(k, k.rsplit('.', 1)[-1])}-{_value_label(v)}"
                        for k, v in zip(keys, combo, strict=True))
        out.append((name, dict(zip(keys, combo, strict=True))))
    return out


def _variant_members(variants: Any) -> list[tuple[str, dict[str, Any]]]:
    if not isinstance(variants, list) or not all(isinstance(v, dict) for v in variants):
        raise SweepError("variants: give a list of tables ([[variants]] with name = ...)")
    out = []
    for i, variant in enumerate(variants):
        if "name" not in variant:
            raise SweepError(f"variants[{i}]: no name; hint: name = \"1A\"")
        sets = flatten({k: v for k, v in variant.items() if k != "name"})
        out.append((variant["name"], sets))
    return out


def _number(table: dict[str, Any], key: str, where: str, default: float | None,
            low: float, high: float) -> float | None:
    value = table.get(key, default)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not low < float(value) <= high:
        raise SweepError(f"{where}.{key} = {value!r}: allowed a number in ({low:g}, {high:g}]")
    return float(value)


def _fork_plan(raw: dict[str, Any], source: Path) -> ForkPlan | None:
    """The [fork] and [stop] tables, checked; paths relative to the sweep file."""
    fork, stop = raw.get("fork"), raw.get("stop", {})
    if fork is None:
        if "stop" in raw:
            raise SweepError(f"{source}: [stop] judges forked members; give [fork] too")
        return None
    if not isinstance(fork, dict) or set(fork) - {"parent", "time"} or "parent" not in fork:
        raise SweepError(f"{source}: [fork] takes parent = \"run folder\" and optionally "
                         "time = <checkpoint s>")
    keys = {"min_time", "max_time", "step", "SI", "DI", "min_n_eff"}
    if not isinstance(stop, dict) or set(stop) - keys:
        raise SweepError(f"{source}: [stop] takes min_time, max_time, step, SI, DI, "
                         "min_n_eff")
    parent = (source.parent / str(fork["parent"])).resolve()
    default = StopRule()
    rule = StopRule(
        min_time=_number(stop, "min_time", "stop", default.min_time, 0, 100.0) or 0.0,
        max_time=_number(stop, "max_time", "stop", default.max_time, 0, 100.0) or 0.0,
        step=_number(stop, "step", "stop", default.step, 0, 100.0) or 0.0,
        targets={k: _number(stop, k, "stop", default.targets[k], 0, 1.0) or 0.0
                 for k in ("SI", "DI")},
        min_n_eff=_number(stop, "min_n_eff", "stop", default.min_n_eff, 2.0, 1e4) or 2.0)
    if rule.min_time > rule.max_time:
        raise SweepError(f"stop.min_time = {rule.min_time:g} is after stop.max_time = "
                         f"{rule.max_time:g}; allowed: min_time <= max_time")
    return ForkPlan(str(parent), _number(fork, "time", "fork", None, 0, 1e4), rule)


def _start(sets: dict[str, Any], name: str, fork: ForkPlan | None) -> str:
    start = sets.pop("start", "fork" if fork else "rest")
    if start not in STARTS:
        raise SweepError(f"member {name}: start = {start!r}; allowed: {list(STARTS)}")
    if start == "fork" and fork is None:
        raise SweepError(f"member {name}: start = \"fork\" needs a [fork] table naming "
                         "the parent run")
    return str(start)


def _validate(data: dict[str, Any], source: str) -> CaseSpec:
    try:
        return validate(data, source)
    except SpecError as err:
        raise SweepError(str(err)) from None


def _differences(base: CaseSpec, spec: CaseSpec) -> dict[str, Any]:
    a = flatten(base.model_dump(mode="json"))
    b = flatten(spec.model_dump(mode="json"))
    return {k: b.get(k) for k in sorted(set(a) | set(b))
            if k != "name" and a.get(k) != b.get(k)}


def base_data(raw: dict[str, Any], source: str) -> dict[str, Any]:
    base = raw.get("base", {})
    if not isinstance(base, dict) or set(base) - {"preset", "case"}:
        raise SweepError(f"{source}: [base] takes 'preset' and/or a [base.case] table")
    data: dict[str, Any] = {}
    if "preset" in base:
        if base["preset"] not in preset_names():
            raise SweepError(f"{source}: base.preset = {base['preset']!r}: unknown preset; "
                             f"allowed: {preset_names()}")
        data = preset_data(base["preset"])
    for path, value in flatten(base.get("case", {})).items():
        set_path(data, path, value)
    return data


@dataclass(frozen=True)
class Overrides:
    """What the command line sets over the sweep file."""

    fork_from: str | None = None  # the parent run (makes members forks)
    fork_time: float | None = None
    flow_from: str | None = None
    only: tuple[str, ...] = ()
    max_members: int = 1000


def member_count(raw: dict[str, Any]) -> int:
    """How many members the file makes, counted before any is expanded (a product of
    long axes is refused before it fills the memory)."""
    if "variants" in raw:
        return len(raw["variants"]) if isinstance(raw["variants"], list) else 0
    count = 1
    for values in flatten(raw.get("axes", {})).values():
        count *= len(values) if isinstance(values, list) else 1
    return count


def _with_fork(raw: dict[str, Any], over: Overrides) -> dict[str, Any]:
    if over.fork_from is None and over.fork_time is None:
        return raw
    fork = dict(raw.get("fork") or {})
    if over.fork_from is not None:
        fork["parent"] = str(Path(over.fork_from).resolve())
    if over.fork_time is not None:
        fork["time"] = over.fork_time
    if "parent" not in fork:
        raise SweepError("--fork-time: give --fork-from RUN too (the sweep file names no "
                         "parent)")
    return {**raw, "fork": fork}


def _resolve_starts(members: list[Member], fork: ForkPlan | None) -> list[Member]:
    """A member the parent's restart cannot take starts from rest, and says why; one
    that asked for ``start = "fork"`` in so many words is refused instead."""
    if fork is None:
        return members
    from stirtank_orchestrator.contracts import WRITTEN_SPEC_FILE
    from stirtank_orchestrator.sweep.fork import check_fork_time, fork_changes

    parent = Path(fork.parent)
    try:
        parent_spec = json.loads((parent / WRITTEN_SPEC_FILE).read_text())
    except (OSError, ValueError):
        raise SweepError(f"fork parent {parent}: no written case record "
                         f"({WRITTEN_SPEC_FILE}); hint: --fork-from a run's folder") from None
    out = []
    for m in members:
        if m.start != "fork":
            out.append(m)
            continue
        try:
            fork_changes(parent_spec, m.spec)
            if fork.time is not None:
                check_fork_time(fork.time, m.spec)
        except BadInput as err:
            if "start" in m.sets:
                raise SweepError(f"member {m.name}: {err}") from None
            m = replace(m, start="rest", start_note=str(err).split(";")[0])
        out.append(m)
    return out


def _read(path: Path) -> dict[str, Any]:
    """The sweep file's tables, its top-level keys checked."""
    source = str(path)
    try:  # the one TOML reader of the package (case_model.io)
        raw = parse(path.read_text(), source)
    except SpecError as err:
        raise SweepError(f"{source}: {err.issues[0].problem}") from None
    unknown = sorted(set(raw) - TOP_KEYS)
    if unknown:
        raise SweepError(f"{source}: unknown key(s) {unknown}; allowed: {sorted(TOP_KEYS)}")
    if ("axes" in raw) == ("variants" in raw):
        raise SweepError(f"{source}: give either [axes] (a product) or [[variants]], "
                         "exactly one")
    return raw


def _member(member_name: str, sets: dict[str, Any], data: dict[str, Any], sweep_name: str,
            base: CaseSpec, fork: ForkPlan | None) -> Member:
    explicit = "start" in sets
    start = _start(sets, member_name, fork)
    check_name(member_name, f"member {member_name!r} name")
    member_data = copy.deepcopy(data)
    member_data["name"] = member_name
    for key, value in sets.items():
        if key == "name":
            raise SweepError(f"member {member_name}: 'name' is the member's own")
        set_path(member_data, key, value)
    spec = _validate(member_data, f"sweep {sweep_name} member {member_name}")
    return Member(member_name, {**sets, **({"start": start} if explicit else {})}, spec,
                  _differences(base, spec), start)


def load_sweep(file_or_name: str, over: Overrides | None = None) -> Sweep:
    """Read, expand and validate a sweep file (or a shipped sweep by name)."""
    over = over or Overrides()
    path = resolve(file_or_name)
    source = str(path)
    raw = _read(path)
    name = check_name(raw.get("name", path.stem), "name")
    data = base_data(raw, source)
    data["name"] = name
    base = _validate(copy.deepcopy(data), f"sweep {name} base")
    count = member_count(raw)
    if count > over.max_members:
        raise SweepError(f"{source}: {count:,} members (the product of the axes' lengths); "
                         f"allowed: at most --max-members = {over.max_members:,}; hint: fewer "
                         "values per axis, or raise --max-members")
    raw_members = (_axis_members(raw["axes"], flatten(raw.get("labels", {}))) if "axes" in raw
                   else _variant_members(raw["variants"]))
    names = [n for n, _ in raw_members]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise SweepError(f"{source}: member {twice[0]!r} appears twice")
    unknown_only = sorted(set(over.only) - set(names))
    if unknown_only:
        raise SweepError(f"--only {','.join(unknown_only)}: no such member; allowed: "
                         f"{sorted(names)}")
    fork = _fork_plan(_with_fork(raw, over), path)
    members = [_member(n, sets, data, name, base, fork) for n, sets in raw_members]
    if over.only:
        members = [m for m in members if m.name in over.only]
    members = _resolve_starts(members, fork)
    reference = raw.get("reference")
    if reference is not None and reference not in names:
        raise SweepError(f"{source}: reference = {reference!r} is not a member; allowed: "
                         f"{sorted(names)}")
    flow_from = str(Path(over.flow_from).resolve()) if over.flow_from else raw.get("flow_from")
    if flow_from is not None and not isinstance(flow_from, str):
        raise SweepError(f"{source}: flow_from = {flow_from!r}: give a run folder's path")
    return Sweep(name=name, description=str(raw.get("description", "")), source=source,
                 base=base, members=members, reference=reference,
                 experiment=bool(raw.get("experiment", False)), fork=fork,
                 flow_from=str((path.parent / flow_from).resolve()) if flow_from else None)
