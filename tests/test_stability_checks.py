"""Stability checks and the matrix's table: limits from physics and definitions."""

import math
from pathlib import Path

import pytest

from stirtank_orchestrator.stability.checks import DENSEST_PACKING, Check, speed_bound
from stirtank_orchestrator.stability.matrix import CASES, by_name
from stirtank_orchestrator.stability.matrix_run import VERDICTS
from stirtank_orchestrator.stability.scene import SCALE, scene_spec
from stirtank_orchestrator.stability.table import BEGIN, END, PAGE, markdown, replace_in_page


def test_speed_bound_is_a_blade_rebound_plus_a_fall_through_the_liquid():
    spec = scene_spec("t", {})
    tip = 2 * math.pi * 550 / 60 * 0.5 * SCALE * 0.103
    expected = (1 + 0.9) * tip + math.sqrt(2 * 9.81 * SCALE * 0.251)
    assert speed_bound(spec) == pytest.approx(expected, rel=1e-12)


def test_densest_packing_is_keplers():
    assert 1 - DENSEST_PACKING == pytest.approx(0.2595, abs=1e-4)


def test_check_limits_and_use():
    assert Check("c", 2.0, 4.0).use == pytest.approx(0.5)
    assert not Check("c", 5.0, 4.0).ok and Check("c", 5.0, 4.0).use == math.inf
    assert Check("v", 0.5, 0.25, upper=False).use == pytest.approx(0.5)
    assert not Check("n", math.nan, 1.0).ok  # NaN never passes
    assert Check("lost", 0.0, 0.0).ok and not Check("lost", 1.0, 0.0).ok


def test_every_case_builds_and_unknown_names_are_refused_with_the_valid_ones():
    names = [c.name for c in CASES]
    assert len(names) == len(set(names))
    with pytest.raises(ValueError, match="unknown case; valid:.*'base'"):
        by_name(["bsae"])
    assert [c.name for c in by_name(["base"])] == ["base"]


def test_table_has_one_row_per_case_and_replaces_only_between_markers(tmp_path):
    records = [
        {"name": "a", "verdict": "stable", "criterion": "max_courant", "wall_time_s": 3.0,
         "checks": [{"name": "max_courant", "value": 2.5, "limit": 5.0, "upper": True}],
         "figures": {"dem_dt": 2e-5, "rayleigh_fraction": 0.2336, "contact_steps": 11.9,
                     "cell_to_particle": 6.0, "response_to_coupling": 248.0}},
        {"name": "b", "verdict": "refused", "criterion": "numerics.dem_dt",
         "reason": "too stiff", "fix": "lower it", "wall_time_s": 0.1, "figures": {}},
    ]
    table = markdown(records)
    assert "| `a` | stable | `max_courant` | max_courant 2.5 ≤ 5 |" in table
    assert "23% Rayleigh" in table and "too stiff; fix: lower it" in table
    page = tmp_path / "stability.md"
    page.write_text(f"head\n{BEGIN}\nold\n{END}\ntail\n")
    assert replace_in_page(page, table)
    text = page.read_text()
    assert text.startswith("head\n") and text.endswith("tail\n") and "old" not in text
    assert VERDICTS == ("stable", "refused")


def test_the_project_page_holds_the_stability_table_markers():
    """``stirtank stability --page docs/stability.md`` refreshes the table there."""
    text = (Path(__file__).resolve().parents[1] / PAGE).read_text(encoding="utf-8")
    assert text.count(BEGIN) == 1 and text.count(END) == 1
    assert text.index(BEGIN) < text.index(END)
