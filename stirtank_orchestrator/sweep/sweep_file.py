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

Keys are the case file's dotted paths (``models.drag``, ``impeller.rpm``,
``particles.youngs_modulus``); ``drag`` and ``rpm`` are accepted as short forms. Every
member is validated through :class:`CaseSpec` before anything is written, and a refusal
names the member and the key path.
"""

from __future__ import annotations

import copy
import itertools
from dataclasses import dataclass, field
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
            "labels"}


class SweepError(BadInput):
    """The sweep file was refused; the message names the member and the key path."""


@dataclass(frozen=True)
class Member:
    """One run of the sweep: its name, the keys it sets, the validated case."""

    name: str
    sets: dict[str, Any]
    spec: CaseSpec
    settings: dict[str, Any] = field(default_factory=dict)  # what differs from the base


@dataclass(frozen=True)
class Sweep:
    name: str
    description: str
    source: str
    base: CaseSpec
    members: list[Member]
    reference: str | None
    experiment: bool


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


def load_sweep(file_or_name: str) -> Sweep:
    """Read, expand and validate a sweep file (or a shipped sweep by name)."""
    path = resolve(file_or_name)
    source = str(path)
    try:  # the one TOML reader of the package (case_model.io)
        raw = parse(path.read_text(), source)
    except SpecError as err:
        raise SweepError(f"{source}: {err.issues[0].problem}") from None
    unknown = sorted(set(raw) - TOP_KEYS)
    if unknown:
        raise SweepError(f"{source}: unknown key(s) {unknown}; allowed: {sorted(TOP_KEYS)}")
    name = check_name(raw.get("name", path.stem), "name")
    data = base_data(raw, source)
    data["name"] = name
    base = _validate(copy.deepcopy(data), f"sweep {name} base")
    if ("axes" in raw) == ("variants" in raw):
        raise SweepError(f"{source}: give either [axes] (a product) or [[variants]], "
                         "exactly one")
    labels = flatten(raw.get("labels", {}))
    raw_members = (_axis_members(raw["axes"], labels) if "axes" in raw
                   else _variant_members(raw["variants"]))
    members, seen = [], set()
    for member_name, sets in raw_members:
        check_name(member_name, f"member {member_name!r} name")
        if member_name in seen:
            raise SweepError(f"{source}: member {member_name!r} appears twice")
        seen.add(member_name)
        member_data = copy.deepcopy(data)
        member_data["name"] = member_name
        for key, value in sets.items():
            if key == "name":
                raise SweepError(f"member {member_name}: 'name' is the member's own")
            set_path(member_data, key, value)
        spec = _validate(member_data, f"sweep {name} member {member_name}")
        members.append(Member(member_name, sets, spec, _differences(base, spec)))
    reference = raw.get("reference")
    if reference is not None and reference not in seen:
        raise SweepError(f"{source}: reference = {reference!r} is not a member; allowed: "
                         f"{sorted(seen)}")
    return Sweep(name=name, description=str(raw.get("description", "")), source=source,
                 base=base, members=members, reference=reference,
                 experiment=bool(raw.get("experiment", False)))
