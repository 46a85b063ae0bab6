"""``BENCH_SCENES``: a subset of the benchmark's scenes is measured anew and merged into the
existing results, so one scene can be re-measured after a change without the hour the
whole bench takes; the other scenes keep their figures and the date they were measured."""

from __future__ import annotations

import pytest

from stirtank_orchestrator.bench.suite import merged, selected_scenes
from stirtank_orchestrator.exit_status import BadInput


def test_scenes_are_named_from_the_known_ones():
    assert selected_scenes("") is None
    assert selected_scenes(" thesis-run , demo,") == {"thesis-run", "demo"}
    with pytest.raises(BadInput,
                       match=r"unknown scene\(s\) thesis-run-5; allowed: .*thesis-run-10"):
        selected_scenes("thesis-run,thesis-run-5")


def _scene(name: str, share: float) -> dict[str, object]:
    return {"scene": name, "dem_steps_per_coupling_step": 50, "coupling_share_of_dem": share,
            "phase_split": {"dem": {"seconds_per_step": 1.0, "share": 0.5}},
            "measured": "2026-12-01"}


def test_a_subset_replaces_its_scenes_and_keeps_the_others():
    previous = {"machine": {"cpu": "old"}, "repeats": 3,
                "scenes": {"demo": _scene("demo", 0.08), "thesis-run": _scene("thesis-run", 0.3)},
                "postprocess_particle_frames_per_second": {"scene": "thesis", "value": 1e7},
                "force_costs": [{"force": "none"}], "failed": {"thesis-run-10": "boom"}}
    new = {"machine": {"cpu": "new"}, "repeats": 3,
           "scenes": {"thesis-run": {**_scene("thesis-run", 0.1), "measured": "2026-12-18"}},
           "figures": [], "phase_split": {}}
    out = merged(previous, new)
    assert set(out["scenes"]) == {"demo", "thesis-run"}
    assert out["scenes"]["thesis-run"]["coupling_share_of_dem"] == 0.1
    assert out["scenes"]["demo"]["measured"] == "2026-12-01"
    shares = {f["scene"]: f["value"] for f in out["figures"]
              if f["name"] == "coupling_share_of_dem"}
    assert shares == {"demo": 0.08, "thesis-run": 0.1}
    assert out["force_costs"] == [{"force": "none"}]  # only a whole bench measures these
    assert out["failed"] == {"thesis-run-10": "boom"}  # not re-measured: still failed
    assert out["machine"]["cpu"] == "new"
