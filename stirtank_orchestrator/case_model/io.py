"""Read a case file (tomllib) and write one with a comment on every key.

Why comments: the file is the user's interface; each key says what it is, its unit and
what the thesis used, so editing it needs no other document. Values are written in SI
(the unit a bare number is read in), so a file written and read back is the same case.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

try:  # Python >= 3.11
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

import tomli_w
from pydantic import BaseModel, ValidationError

from stirtank_orchestrator.case_model.checks import cross_issues
from stirtank_orchestrator.case_model.errors import Issue, SpecError, issues_from_validation
from stirtank_orchestrator.case_model.model import SECTIONS, CaseSpec
from stirtank_orchestrator.case_model.presets import PRESETS, preset_data
from stirtank_orchestrator.case_model.units import BASE_UNIT
from stirtank_orchestrator.contracts import CASE_FILE


def validate(data: dict[str, Any], source: str = "case file") -> CaseSpec:
    """A :class:`CaseSpec` from parsed TOML, or :class:`SpecError` listing every problem."""
    try:
        spec = CaseSpec.model_validate(data)
    except ValidationError as err:
        raise SpecError(issues_from_validation(err, CaseSpec), source) from None
    issues = cross_issues(spec)
    if issues:
        raise SpecError(issues, source)
    return spec


def parse(text: str, source: str = "case file") -> dict[str, Any]:
    """The TOML of a case file as read, not validated; :class:`SpecError` if it is not TOML."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise SpecError([Issue("<file>", source, f"not valid TOML ({err})", "",
                               "see https://toml.io")], source) from None


def loads(text: str, source: str = "case file") -> CaseSpec:
    data = parse(text, source)
    if not data:  # an empty file (or comments only) would silently be the thesis defaults
        raise SpecError([Issue("<file>", source, "the case file is empty", "",
                               "write one with `stirtank init --preset demo DIR`, or give "
                               "at least name = \"...\"")], source)
    return validate(data, source)


def _read(path: Path) -> tuple[Path, str]:
    path = Path(path)
    if path.is_dir():
        path = path / CASE_FILE
    if not path.is_file():
        raise SpecError([Issue("<file>", str(path), "no case file here", "",
                               "create one with `stirtank init --preset demo DIR`")], str(path))
    try:
        return path, path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise SpecError([Issue("<file>", str(path), f"not UTF-8 text (byte {err.start}: "
                               f"{err.reason})", "", "save the file as UTF-8")],
                        str(path)) from None


def load(path: Path) -> CaseSpec:
    """The case in ``path`` (a case file, or a case folder holding ``case.toml``)."""
    path, text = _read(path)
    return loads(text, str(path))


def read_raw(path: Path) -> dict[str, Any]:
    """The case file in ``path`` (file or case folder) as TOML, not validated: only to show
    what a refused case file says; everything else reads :func:`load`'s validated case."""
    path, text = _read(path)
    return parse(text, str(path))


def from_preset(name: str) -> CaseSpec:
    return validate(preset_data(name), f"preset {name}")


def _toml_value(value: Any) -> str:
    if isinstance(value, dict):  # an inline table (tomli_w would open a [table])
        return "{ " + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + " }" \
            if value else "{}"
    return tomli_w.dumps({"v": value}).split("=", 1)[1].strip()


def _unit_note(unit: str) -> str:
    return f" [{unit}]" if unit else ""


def _section_lines(section: BaseModel) -> list[str]:
    lines = []
    doc = (type(section).__doc__ or "").strip().splitlines()
    lines += [f"# {line.strip()}" for line in doc if line.strip()]
    for key, info in type(section).model_fields.items():
        extra = info.json_schema_extra if isinstance(info.json_schema_extra, dict) else {}
        unit, hint = str(extra.get("unit", "")), str(extra.get("hint", ""))
        note = f"# {info.description}{_unit_note(unit)}" + (f"; {hint}" if hint else "")
        lines.append(note)
        value = getattr(section, key)
        if value is None:
            lines.append(f"# {key} = (not set)")
        else:
            lines.append(f"{key} = {_toml_value(value)}")
    return lines


def dumps(spec: CaseSpec, preset: str | None = None) -> str:
    """The case file text of ``spec``, every key commented."""
    head = [
        "# stirtank-orchestrator case file (TOML).",
        "# Edit, then: stirtank check DIR; stirtank mesh DIR; stirtank run DIR",
        "# A bare number is in SI (angles in deg, speeds in rpm); a string may carry a unit,",
        "# e.g. diameter = \"251 mm\". Units: " + ", ".join(
            f"{d} {u}" for d, u in BASE_UNIT.items()),
    ]
    if preset:
        head.append(f"# preset {preset}: {PRESETS[preset][0]}")
    head += ["", f"name = {_toml_value(spec.name)}"]
    body: list[str] = []
    for name in SECTIONS:
        section = getattr(spec, name)
        body += ["", f"[{name}]"]
        if section is None:
            body += ["# unstirred tank: no impeller, no MRF zone", 'type = "none"']
            continue
        body += _section_lines(section)
    text = "\n".join(head + body) + "\n"
    # a file written must read back as the same case
    if spec.impeller is None:
        text = text.replace("\n[mrf]\n# unstirred tank: no impeller, no MRF zone\n"
                            'type = "none"\n', "\n")
    return text


def write_preset(name: str, target: Path) -> Path:
    """``stirtank init``: the preset's commented case file at ``target/case.toml``."""
    spec = from_preset(name)
    target.mkdir(parents=True, exist_ok=True)
    out = target / CASE_FILE
    tmp = out.with_suffix(".toml.tmp")
    tmp.write_text(dumps(spec, name))
    if loads(tmp.read_text(), str(tmp)) != spec:
        tmp.unlink()
        raise RuntimeError(f"preset {name}: the written file does not read back the same")
    tmp.replace(out)
    return out
