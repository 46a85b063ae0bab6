"""The benchmark scenes: ``demo`` and the thesis-size tank, timed over a short window.

Why a variant: the presets insert particles over 0.3-1 s and spin the liquid up first;
for timing, the liquid spins up for ``SPINUP`` (not timed), the whole charge enters within
100 coupling steps and the next ``WINDOW`` steps are timed, so the count is the full one
for every timed step.
"""

from __future__ import annotations

from typing import Any

from stirtank_orchestrator.spec import CaseSpec
from stirtank_orchestrator.spec.io import validate
from stirtank_orchestrator.spec.presets import preset_data

CFD_DT = 2.0e-4  # the demo's step (1e-3 s diverges at the blade edges of the tet mesh)
#: insertion over 100 coupling steps: one batch every 10 (a batch every 2 diverged)
INSERT_STEPS = 100
WINDOW = 20  # coupling steps timed after insertion
QUICK_WINDOW = 10
#: liquid spin-up before the particles (not timed): from rest the MRF start diverged at
#: the 16th coupling step of the demo variant while the beads were entering
SPINUP = 0.02


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out.get(k, {}), v) if isinstance(v, dict) else v
    return out


def bench_spec(scene: str, window: int = WINDOW) -> CaseSpec:
    """``demo`` or ``thesis`` (thesis-550rpm: 62,904 beads, ~45k cells)."""
    end = (INSERT_STEPS + window) * CFD_DT
    timing = {
        "schedule": {"initial_flow": "transient", "spinup_time": SPINUP,
                     "insertion_start": 0.0,
                     "insertion_duration": INSERT_STEPS * CFD_DT, "end_time": end},
        "numerics": {"cfd_dt": CFD_DT, "write_interval": end, "dump_interval": end,
                     "max_courant": 5.0},
    }
    if scene == "demo":
        data = _merge(preset_data("demo"), timing)
    elif scene == "thesis":
        data = _merge(preset_data("thesis-550rpm"), timing)
        # the two force models the solver lacks are off; a deep band holds the charge
        # each of the 10 insertion batches drops ~6,200 beads at once: the Courant number
        # jumps for one step as their volume appears (see README, stability)
        data = _merge(data, {"name": "thesis-bench",
                             "models": {"virtual_mass": False, "saffman": False},
                             "schedule": {"insertion_depth": 0.15},
                             "numerics": {"max_courant": 50.0}})
    else:
        raise ValueError(f"bench scene {scene!r}: valid are 'demo', 'thesis'")
    return validate(data, source=f"bench scene {scene}")
