"""The benchmark scenes: ``demo`` and the thesis-size tank, timed over a short window.

Bead counts: before the solver left inserted particles out of d(eps)/dt, each batch's
volume made the Courant number jump and the demo's 2,945 beads (294 per batch) diverged, so
the charges were cut to 600 and 300. Since the fix the demo's full charge runs (quick window,
294 per batch: Courant 1.18-1.19 throughout, 3 Ux iterations per solve), and so do 3,000
on the thesis-size mesh (300 per batch, 40 steps: Courant 1.12-1.15, 3 Ux iterations; before:
NaN at step 13). The liquid spins up for ``SPINUP`` (not timed); the demo's beads enter
over the window, as in the demo itself; the thesis scene's whole charge lies packed on the
bottom from t = 0 (with insertion over the window only ~half of it was in, on average, and
the fluid's fixed cost was spread over half the beads). The window is every coupling step
after the first. Throughput uses the particle count the coupling log records for each step.
"""

from __future__ import annotations

from typing import Any

from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.case_model.presets import preset_data

CFD_DT = 2.0e-4  # the demo's step (1e-3 s diverges at the blade edges of the tet mesh)
#: the window starts after this many coupling steps (the first one holds the set-up)
INSERT_STEPS = 1
WINDOW = 40  # coupling steps timed
QUICK_WINDOW = 15
DEMO_COUNT = 2945  # the demo preset's own charge
THESIS_COUNT = 62904  # the thesis's charge (5 wt%), REFERENCE.md
THESIS_WINDOW = 20  # shorter: 62,904 beads make each coupling step take seconds
#: solids fraction of the thesis scene's bed packed at t = 0 (LIGGGHTS packs <= ~0.32)
THESIS_BED_FRACTION = 0.28
#: liquid spin-up before the particles (not timed)
SPINUP = 0.02
#: the moving scenes: the whole charge spread through the stirred liquid at t = 0
#: (``schedule.initial_suspension``) after this spin-up, so every timed step moves all
#: 62,904 beads in the impeller's flow, as the suspended phase of a thesis run does
MOVING_SPINUP = 0.1
#: the moving scenes' coupling intervals: the thesis's (50 DEM steps) and 10 DEM steps
MOVING_CFD_DT = {"thesis-moving": 1.0e-3, "thesis-moving-10": 2.0e-4}
SCENES = ("demo", "thesis", *MOVING_CFD_DT)


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out.get(k, {}), v) if isinstance(v, dict) else v
    return out


def _moving(scene: str, window: int) -> dict[str, Any]:
    """thesis-550rpm as shipped (its mesh, models, PIMPLE and Courant limit) at the
    scene's interval, the whole charge suspended at t = 0 after a short spin-up."""
    dt = MOVING_CFD_DT[scene]
    end = (INSERT_STEPS + window) * dt
    return _merge(preset_data("thesis-550rpm"), {
        "name": scene,
        "particles": {"weight_fraction": None, "count": THESIS_COUNT},
        "schedule": {"initial_flow": "transient", "spinup_time": MOVING_SPINUP,
                     "initial_suspension": True, "end_time": end},
        "numerics": {"cfd_dt": dt, "write_interval": end, "dump_interval": end}})


def bench_spec(scene: str, window: int = WINDOW) -> CaseSpec:
    """``demo``, ``thesis`` (thesis-550rpm: 62,904 beads packed on the bottom, ~45k
    cells, 10 DEM steps per coupling step), or the moving thesis scenes."""
    if scene in MOVING_CFD_DT:
        return validate(_moving(scene, window), source=f"bench scene {scene}")
    end = (INSERT_STEPS + window) * CFD_DT
    timing = {
        "schedule": {"initial_flow": "transient", "spinup_time": SPINUP,
                     "insertion_start": 0.0, "insertion_duration": end, "end_time": end},
        "numerics": {"cfd_dt": CFD_DT, "write_interval": end, "dump_interval": end,
                     "max_courant": 5.0},
    }
    if scene == "demo":
        data = _merge(preset_data("demo"), timing)
        data = _merge(data, {"particles": {"weight_fraction": None, "count": DEMO_COUNT}})
    elif scene == "thesis":
        data = _merge(preset_data("thesis-550rpm"), timing)
        # the thesis's models (virtual mass and Saffman on) and its whole charge, there for
        # every timed step: packed on the bottom at t = 0 (the state a suspension run
        # starts from), so throughput counts all 62,904 beads and not an insertion ramp
        data = _merge(data, {"name": "thesis-bench",
                             "particles": {"weight_fraction": None, "count": THESIS_COUNT},
                             "schedule": {"initial_bed_fraction": THESIS_BED_FRACTION}})
    else:
        raise ValueError(f"bench scene {scene!r}: valid are {', '.join(SCENES)}")
    return validate(data, source=f"bench scene {scene}")
