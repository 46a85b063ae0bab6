"""Error measures of the error-against-run-time table, hand-computed (Eq. 67 etc.)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from stirtank_orchestrator.report.accuracy import (
    CostRow,
    experiment_error,
    mark_pareto,
    reference_error,
    run_cost,
    verify_row,
)
from stirtank_orchestrator.report.inputs import RunData
from stirtank_orchestrator.report.table9 import fmt, table9_rows
from stirtank_orchestrator.report.trends import force_inclusion, property_trends, rpm_series


def run(name: str, si: float, di: float, rpm: float = 550, settings=None, std=0.0) -> RunData:
    res = {"average": {"mean_of_indexes": {"SI": si, "DI": di},
                       "std_of_indexes": {"SI": std, "DI": std}}}
    return RunData(name, Path(name), case={"impeller": {"rpm": rpm},
                                           "particles": {"sliding_friction": 0.3,
                                                         "rolling_friction": 0.1}},
                   results=res, settings=settings or {})


def test_eq67_against_experiment_by_hand():
    # (0.947 - 0.8)/0.947 = 0.155227; (0.693 - 0.5)/0.693 = 0.278499; × 50 = 21.6863 %
    err, measure = experiment_error(run("a", 0.8, 0.5))
    assert err == pytest.approx(21.6863, abs=1e-4)
    assert measure == "Eq. 67 vs experiment 550 RPM"


def test_eq67_reproduces_the_thesis_base_case():
    # Table 9, 1C: SI 0.571, DI 0.024 -> 68.1 % (thesis, rounded)
    err, _ = experiment_error(run("1C", 0.571, 0.024))
    assert round(err, 1) == 68.1


def test_no_experiment_at_other_speeds():
    err, measure = experiment_error(run("b", 0.8, 0.5, rpm=450))
    assert math.isnan(err) and "450 RPM" in measure


def test_eq67_against_a_reference_member_by_hand():
    # 50 × ((1.0 - 0.8)/1.0 + (0.6 - 0.5)/0.6) = 50 × (0.2 + 0.1666667) = 18.3333 %
    err, measure = reference_error(run("coarse", 0.8, 0.5), run("fine", 1.0, 0.6))
    assert err == pytest.approx(18.33333, abs=1e-5)
    assert "fine" in measure
    err0, why = reference_error(run("x", 0.8, 0.5), run("fine", 1.0, 0.0))
    assert math.isnan(err0) and "undefined" in why


def test_verification_error_is_the_largest_relative_error_in_percent():
    row = verify_row({"scene": "settling", "relative_error": {"v_terminal": -0.012,
                                                               "drag": 0.004},
                      "wall_time_s": 30.0, "parameters": {"n_procs": 2}})
    assert row.error == pytest.approx(1.2)
    assert (row.wall_time_s, row.core_seconds, row.group) == (30.0, 60.0, "verify settling")


def test_core_seconds_from_run_json_or_wall_times_ranks():
    assert run_cost({"wall_time_s": 10.0, "core_seconds": 35.0, "n_procs": 4})[1] == 35.0
    wall, core, _, note = run_cost({"wall_time_s": 10.0, "n_procs": 4, "end_time": 0.6})
    assert (wall, core) == (10.0, 40.0) and "n_procs" in note


def test_pareto_is_taken_within_each_error_measure():
    rows = [CostRow("r1", 10.0, "", 1, 1.0, 1), CostRow("r2", 5.0, "", 1, 2.0, 1),
            CostRow("r3", 20.0, "", 1, 3.0, 1),
            CostRow("v1", 1.0, "", 1, 50.0, 1, group="verify settling")]
    mark_pareto(rows)
    # r3 is beaten by r1 (cheaper and better); v1 is alone in its group despite its cost
    assert [r.pareto for r in rows] == [True, True, False, True]


def test_table9_rows_keep_thesis_values_and_compute_differences():
    rows = {r.case: r for r in table9_rows({"3C": run("3C", 0.700, 0.100)})}
    assert len(rows) == 17
    r = rows["3C"]
    assert (r.thesis_si, r.thesis_di, r.thesis_error) == (0.688, 0.084, 57.6)
    assert r.cells()[5:9] == ["0.700", "0.100", fmt(r.error, 1, "%"), "0.012"]
    # Eq. 67 by hand: 50 × ((0.947-0.7)/0.947 + (0.693-0.1)/0.693) = 50 × (0.260824 +
    # 0.855700) = 55.826 %
    assert r.error == pytest.approx(55.826, abs=1e-3)
    assert rows["1A"].cells()[3] == "\u22120.111" and rows["1A"].si is None


def test_force_inclusion_sign_follows_with_minus_without():
    base = run("1C", 0.571, 0.024)
    no_pg = run("2A", 0.517, -0.207, settings={"models.pressure_gradient": False})
    magnus = run("2D", 0.546, -0.043, settings={"models.magnus": True})
    eff = {e.member: e for e in force_inclusion([base, no_pg, magnus])}
    # thesis numbers: including the pressure gradient raises SI by 0.571 - 0.517 = 0.054
    assert eff["2A"].d_si == pytest.approx(0.054) and eff["2A"].d_di == pytest.approx(0.231)
    # and lowers the Eq. 67 error from 87.6 % to 68.1 % (rounded thesis values)
    assert eff["2A"].d_error == pytest.approx(68.1 - 87.6, abs=0.1)
    assert eff["2D"].d_si == pytest.approx(0.546 - 0.571)


def test_a_force_switched_on_another_form_is_measured_against_the_base_on_it():
    vmi = {"models.virtual_mass_form": "implicit"}
    base, base_vmi = run("1C", 0.571, 0.024), run("1C-implicit", 0.600, 0.050, settings=vmi)
    no_pg = run("2A", 0.517, -0.207, settings={"models.pressure_gradient": False, **vmi})
    eff = {e.member: e for e in force_inclusion([base, base_vmi, no_pg])}
    # with minus without, both on the implicit form: 0.600 - 0.517, 0.050 + 0.207
    assert eff["2A"].d_si == pytest.approx(0.083) and eff["2A"].d_di == pytest.approx(0.257)
    assert "1C-implicit" not in eff  # a form alone switches no force
    assert force_inclusion([base, no_pg]) == []  # its base on that form not run: no effect


def test_trends_group_by_the_other_settings():
    mu = "particles.sliding_friction"
    mr = "particles.rolling_friction"
    members = [run("1C", 0.571, 0.024), run("3A", 0.632, 0.055, settings={mu: 0.15}),
               run("3B", 0.551, 0.026, settings={mu: 0.9}),
               run("3C", 0.688, 0.084, settings={mu: 0.9, mr: 0.01}),
               run("3D", 0.292, -0.321, settings={mu: 0.9, mr: 0.5}),
               run("450", 0.5, 0.0, rpm=450, settings={"impeller.rpm": 450})]
    tr = property_trends(members)
    ((label_a, pts_a),) = tr[mu]  # Fig. 19a: 3A, base, 3B
    assert label_a == "base" and [p.member for p in pts_a] == ["3A", "1C", "3B"]
    ((label_b, pts_b),) = tr[mr]  # Fig. 19b: 3C, 3B (anchor at its μ_r 0.1), 3D
    assert "0.9" in label_b and [(p.member, p.x) for p in pts_b] == [
        ("3C", 0.01), ("3B", 0.1), ("3D", 0.5)]
    assert [(p.member, p.x) for p in rpm_series(members)] == [("450", 450.0), ("1C", 550.0)]
