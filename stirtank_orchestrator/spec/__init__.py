"""The case file: typed models (``model``), derived numbers (``derived``), cross-section
checks (``checks``), presets and TOML reading/writing (``io``)."""

from stirtank_orchestrator.contracts import CASE_FILE
from stirtank_orchestrator.spec.derived import Plan, plan
from stirtank_orchestrator.spec.errors import Issue, SpecError
from stirtank_orchestrator.spec.io import dumps, from_preset, load, loads, read_raw
from stirtank_orchestrator.spec.model import CaseSpec

__all__ = ["CASE_FILE", "CaseSpec", "Issue", "Plan", "SpecError", "dumps", "from_preset",
           "load", "loads", "plan", "read_raw"]
