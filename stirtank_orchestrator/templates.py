"""Render the project's case and script templates (``case_templates/``, ``liggghts_inputs/``).

Templates use ``${name}`` placeholders (``string.Template``); a missing value is an error,
so a generated file can never hold an unfilled slot.
"""

from __future__ import annotations

from pathlib import Path
from string import Template

REPO_ROOT = Path(__file__).resolve().parents[1]
CASE_TEMPLATES = REPO_ROOT / "case_templates"
LIGGGHTS_TEMPLATES = REPO_ROOT / "liggghts_inputs"


def render(template: Path, **values: object) -> str:
    """Fill every placeholder of ``template``; raise KeyError naming any that is missing."""
    text = template.read_text()
    try:
        return Template(text).substitute({k: _fmt(v) for k, v in values.items()})
    except KeyError as missing:
        raise KeyError(f"template {template.name} needs a value for {missing}") from None


def _fmt(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)
