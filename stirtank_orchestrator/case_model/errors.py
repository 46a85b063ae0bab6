"""Refusals that name the TOML key path, the value, the allowed range and a hint.

Why one format: a user fixing a case file needs to find the line (key path), see what was
read (value, in SI after unit conversion), know what would be accepted and how to get
there. Pydantic's own messages give the first two; the field metadata gives the rest.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel, ValidationError

from stirtank_orchestrator.exit_status import BadInput


@dataclass(frozen=True)
class Issue:
    """One refused value."""

    path: str
    value: Any
    problem: str
    allowed: str = ""
    hint: str = ""

    def __str__(self) -> str:
        text = f"{self.path} = {self.value!r}: {self.problem}"
        if self.allowed:
            text += f"; allowed: {self.allowed}"
        if self.hint:
            text += f"; hint: {self.hint}"
        return text


class SpecError(BadInput):
    """The case file was refused; ``issues`` holds every problem found."""

    def __init__(self, issues: Sequence[Issue], source: str = "case file"):
        self.issues = list(issues)
        lines = "\n".join(f"  - {issue}" for issue in self.issues)
        super().__init__(f"{source}: {len(self.issues)} problem(s)\n{lines}")


_NOT_GIVEN = "<not given>"


def _field_info(model: type[BaseModel], loc: Sequence[str | int]) -> tuple[Any, str, str]:
    """(FieldInfo or None, unit, hint) of the field at ``loc`` below ``model``."""
    current: Any = model
    info = None
    for part in loc:
        if not (isinstance(current, type) and issubclass(current, BaseModel)):
            break
        if not isinstance(part, str) or part not in current.model_fields:
            return None, "", ""
        info = current.model_fields[part]
        current = _model_of(info.annotation)
    if info is None:
        return None, "", ""
    extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
    return info, str(extra.get("unit", "")), str(extra.get("hint", ""))


def _model_of(annotation: Any) -> Any:
    """The BaseModel inside ``X | None`` (or the annotation itself)."""
    for arg in getattr(annotation, "__args__", ()) or (annotation,):
        if isinstance(arg, type) and issubclass(arg, BaseModel):
            return arg
    return annotation


def allowed_range(info: Any, unit: str) -> str:
    """'(0, 20] m' style range from a field's numeric constraints."""
    lo = hi = None
    lo_open = hi_open = True
    for meta in getattr(info, "metadata", []):
        for name in ("gt", "ge", "lt", "le"):
            value = getattr(meta, name, None)
            if value is None:
                continue
            if name in ("gt", "ge"):
                lo, lo_open = value, name == "gt"
            else:
                hi, hi_open = value, name == "lt"
    if lo is None and hi is None:
        return ""
    left = ("(" if lo_open else "[") + ("-inf" if lo is None else f"{lo:g}")
    right = ("inf" if hi is None else f"{hi:g}") + (")" if hi_open else "]")
    return f"{left}, {right}" + (f" {unit}" if unit else "")


def issues_from_validation(err: ValidationError, root: type[BaseModel]) -> list[Issue]:
    """Pydantic's errors as :class:`Issue` s, with range and hint from field metadata."""
    out = []
    for e in err.errors(include_url=False):
        loc = [p for p in e["loc"] if not (isinstance(p, str) and p.startswith("function-"))]
        path = ".".join(str(p) for p in loc) or "<top level>"
        value = e.get("input", _NOT_GIVEN)
        kind = e["type"]
        info, unit, hint = _field_info(root, loc)
        if kind == "extra_forbidden":
            parent, _, _ = _field_info(root, loc[:-1])
            parent_model = _model_of(parent.annotation) if parent is not None else root
            known = sorted(getattr(parent_model, "model_fields", {}))
            out.append(Issue(path, value, "unknown key", f"one of {known}",
                             "check the spelling; `stirtank init` writes every key"))
            continue
        problem = e["msg"].removeprefix("Value error, ")
        if kind == "literal_error":
            allowed = str(e.get("ctx", {}).get("expected", ""))
            out.append(Issue(path, value, "unknown name", allowed, hint))
            continue
        if kind.startswith("bool"):
            out.append(Issue(path, value, problem, "true or false, unquoted (TOML booleans)",
                             hint))
            continue
        if kind == "missing":
            value = _NOT_GIVEN
        if isinstance(value, dict) and kind == "value_error":
            value = {k: v for k, v in value.items()}
        allowed = allowed_range(info, unit) if info else ""
        if kind == "value_error" and "; allowed: " in problem:  # a validator names its range
            problem, allowed = problem.split("; allowed: ", 1)
        out.append(Issue(path, value, problem, allowed, hint))
    return out
