"""The benchmark scenes: ``demo`` and the thesis-size tank, timed over a short window.

Why a variant: the presets insert particles over 0.3-1 s and spin the liquid up first;
for timing, the whole charge enters within 20 coupling steps from rest and the next
``WINDOW`` steps are timed, so the count is the full one for every timed step.
"""

from __future__ import annotations

from typing import Any

from stirtank_orchestrator.spec import CaseSpec
from stirtank_orchestrator.spec.io import validate
from stirtank_orchestrator.spec.presets import preset_data

CFD_DT = 2.0e-4  # the demo's step (1e-3 s diverges at the blade edges of the tet mesh)
INSERT_STEPS = 20
WINDOW = 30  # coupling steps timed after insertion
QUICK_WINDOW = 15


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out.get(k, {}), v) if isinstance(v, dict) else v
    return out


def bench_spec(scene: str, window: int = WINDOW) -> CaseSpec:
    """``demo`` or ``thesis`` (thesis-550rpm: 62,904 beads, ~45k cells)."""
    end = (INSERT_STEPS + window) * CFD_DT
    timing = {
        "schedule": {"initial_flow": "none", "insertion_start": 0.0,
                     "insertion_duration": INSERT_STEPS * CFD_DT, "end_time": end},
        "numerics": {"cfd_dt": CFD_DT, "write_interval": end, "dump_interval": end,
                     "max_courant": 5.0},
    }
    if scene == "demo":
        data = _merge(preset_data("demo"), timing)
    elif scene == "thesis":
        data = _merge(preset_data("thesis-550rpm"), timing)
        # the two force models the solver lacks are off; a deep band holds the charge
        data = _merge(data, {"name": "thesis-bench",
                             "models": {"virtual_mass": False, "saffman": False},
                             "schedule": {"insertion_depth": 0.15}})
    else:
        raise ValueError(f"bench scene {scene!r}: valid are 'demo', 'thesis'")
    return validate(data, source=f"bench scene {scene}")
