"""The case file: typed models (``model``), derived numbers (``derived``), cross-section
checks (``checks``), presets and TOML reading/writing (``io``)."""

from stirtank_orchestrator.case_model.derived import Plan, plan
from stirtank_orchestrator.case_model.errors import Issue, SpecError
from stirtank_orchestrator.case_model.io import dumps, from_preset, load, loads, read_raw
from stirtank_orchestrator.case_model.model import CaseSpec
from stirtank_orchestrator.contracts import CASE_FILE

__all__ = ["CASE_FILE", "CaseSpec", "Issue", "Plan", "SpecError", "dumps", "from_preset",
           "load", "loads", "plan", "read_raw"]
