"""The shipped `cost-accuracy` sweep: one speed lever at a time on the 0.4-scale tank, each
member accepted by the pre-flight; the lever table computes Eq. 67 and speed-up as defined."""

import json
import math

import pytest

from stirtank_orchestrator.bench.cost_accuracy import lever, markdown, rows
from stirtank_orchestrator.bench.tables import markdown as bench_markdown
from stirtank_orchestrator.bench.tables import write
from stirtank_orchestrator.case.preflight import preflight
from stirtank_orchestrator.case_model import plan
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.stability.scene import SCALE, _scaled_geometry
from stirtank_orchestrator.sweep.sweep_file import load_sweep, shipped_names

# member -> the one key it moves from the reference (and its value)
LEVERS = {
    "reference": {},
    "mesh-16mm": {"numerics.mesh_size": 0.016},
    "mesh-20mm": {"numerics.mesh_size": 0.02},
    "dtf-0.25": {"numerics.dem_dt_rayleigh_fraction": 0.25},
    "dtf-0.35": {"numerics.dem_dt_rayleigh_fraction": 0.35},
    "Y-10MPa": {"particles.youngs_modulus": 1.0e7},
    "Y-1MPa": {"particles.youngs_modulus": 1.0e6},
    "transient-start": {"schedule.initial_flow": "transient"},
}


@pytest.fixture(scope="module")
def sweep():
    return load_sweep("cost-accuracy")


def test_both_cost_accuracy_sweeps_are_shipped():
    assert {"cost-accuracy", "cost-accuracy-thesis"} <= set(shipped_names())
    assert len(load_sweep("cost-accuracy-thesis").members) == 27


def test_each_member_moves_one_lever_from_the_reference(sweep):
    assert [m.name for m in sweep.members] == list(LEVERS)
    assert sweep.reference == "reference" and sweep.experiment is False
    for m in sweep.members:
        assert m.settings == LEVERS[m.name], m.name
    ref = sweep.members[0].spec
    # the reference is the finest mesh, the smallest DEM step, the stiffest beads, steady
    specs = [m.spec for m in sweep.members]
    assert ref.numerics.mesh_size == min(s.numerics.mesh_size for s in specs) == 0.012
    assert ref.numerics.dem_dt_rayleigh_fraction == 0.15
    assert plan(ref).dem_dt == min(plan(s).dem_dt for s in specs)
    assert ref.particles.youngs_modulus == 1.0e8
    assert ref.schedule.initial_flow == "steady"
    assert sorted({s.particles.youngs_modulus for s in specs}) == [1e6, 1e7, 1e8]
    assert {s.schedule.initial_flow for s in specs} == {"steady", "transient"}


def test_softer_beads_step_at_the_same_fraction_of_their_own_longer_rayleigh_step(sweep):
    """Rayleigh step ~ Y^-1/2: 10 and 100 x softer -> sqrt(10) and 10 x longer DEM steps
    (each the largest whole fraction of cfd_dt within 0.15 of its Rayleigh step)."""
    by = {m.name: plan(m.spec) for m in sweep.members}
    t_r = by["reference"].rayleigh_dt
    assert by["Y-10MPa"].rayleigh_dt == pytest.approx(t_r * math.sqrt(10.0), rel=1e-12)
    assert by["Y-1MPa"].rayleigh_dt == pytest.approx(t_r * 10.0, rel=1e-12)
    for name in ("reference", "Y-10MPa", "Y-1MPa"):
        p = by[name]
        n = p.cfd_dt / p.dem_dt
        assert n == pytest.approx(round(n), abs=1e-9)  # whole DEM steps per CFD step
        assert p.rayleigh_fraction <= 0.15 < p.cfd_dt / (round(n) - 1) / p.rayleigh_dt
    assert by["Y-1MPa"].dem_dt / by["reference"].dem_dt == pytest.approx(2e-5 / (5e-4 / 247))


def test_every_member_passes_the_pre_flight_without_warnings(sweep):
    for m in sweep.members:
        refusals, warnings = preflight(m.spec, need_solver=False)
        assert (refusals, warnings) == ([], []), m.name


def test_the_scene_is_the_stability_tank_scaled_by_0_4(sweep):
    """Every length of the stability scene except the shaft (gmsh cannot mesh a 4 mm shaft
    at 14 mm and coarser: overlapping facets; 7 mm meshes at 12-20 mm)."""
    b = sweep.base
    for section, values in _scaled_geometry().items():
        for key, value in values.items():
            if (section, key) != ("impeller", "shaft_diameter"):
                assert getattr(getattr(b, section), key) == pytest.approx(value, rel=1e-9), key
    assert SCALE == 0.4 and b.impeller.shaft_diameter == 0.007 < b.impeller.hub_diameter
    assert (b.impeller.rpm, b.particles.count, b.particles.diameter) == (550.0, 800, 0.001)
    # post's window (the last 30 dumps when it finds no steady one) starts after the
    # insertion, and the run ends before the falling cloud reaches the impeller (0.34 s:
    # the coarse meshes lost a bead there)
    s, n = b.schedule, b.numerics
    assert s.end_time - 30 * n.dump_interval > s.insertion_start + s.insertion_duration + 0.1
    assert s.end_time < 0.34


def _data():
    """Hand-made figures: the reference SI 0.5, DI 0.8; core-seconds 100, CPU seconds 80."""
    return {"reference": "ref", "members": [
        {"name": "ref", "lever": "reference", "value": "-", "SI": 0.5, "DI": 0.8,
         "SI_sem": 0.01, "DI_sem": 0.008, "core_seconds": 100.0, "cpu_seconds": 80.0},
        {"name": "coarse", "lever": "mesh", "value": "20 mm cells", "SI": 0.55, "DI": 0.76,
         "SI_sem": 0.02, "DI_sem": 0.016, "core_seconds": 40.0, "cpu_seconds": 20.0,
         "cells": 3500, "dem_dt": 2e-6},
        {"name": "broken", "lever": "DEM step", "value": "0.35 x Rayleigh",
         "status": "diverged", "core_seconds": 30.0},
    ]}


def test_lever_rows_compute_eq67_error_and_speed_up_by_hand():
    r = {row["name"]: row for row in rows(_data())}
    # Eq. 67: 50 ((0.5 - 0.55) / 0.5 + (0.8 - 0.76) / 0.8) = 50 (-0.1 + 0.05) = -2.5 %
    assert r["coarse"]["error_percent"] == pytest.approx(-2.5)
    assert r["coarse"]["dSI_percent"] == pytest.approx(10.0)
    assert r["coarse"]["dDI_percent"] == pytest.approx(-5.0)
    assert r["coarse"]["scatter_percent"] == pytest.approx(50 * (0.02 / 0.5 + 0.016 / 0.8))
    assert r["coarse"]["speed_up"] == pytest.approx(2.5)
    assert r["coarse"]["speed_up_cpu"] == pytest.approx(4.0)
    assert r["ref"]["error_percent"] == 0.0 and r["ref"]["speed_up"] == 1.0
    assert math.isnan(r["broken"]["error_percent"])
    text = markdown(_data())
    assert ("| `coarse` | mesh | 20 mm cells | 3500 | 2e-06 | -2.50 | +10.00 | -5.00 | 3.0 | 40 | "
            "2.50 | 20 | 4.00 |") in text
    assert "| `broken` | DEM step | 0.35 x Rayleigh | -2.50" not in text
    assert ("| `broken` | DEM step | 0.35 x Rayleigh (diverged) | - | - | - | - | - | - | 30 | "
            "3.33 | - | - |") in text


def test_lever_names_from_member_settings():
    assert lever({}) == ("reference", "-")
    assert lever({"particles.youngs_modulus": 1e6}) == ("stiffness", "Y = 1 MPa")
    assert lever({"numerics.mesh_size": 0.016}) == ("mesh", "16 mm cells")
    assert lever({"schedule.initial_flow": "transient"}) == ("initial flow", "transient")


def test_benchmark_table_ends_with_the_lever_table_when_the_sweep_was_run(tmp_path):
    results = {"machine": {"cpu": "x", "cores": 2, "load_average": [1.0, 1.0, 1.0],
                           "note": "idle"}, "repeats": 3, "figures": []}
    folder = tmp_path / "bench"
    folder.mkdir()
    _, md = write(results, folder)
    text = md.read_text()
    assert "`stirtank sweep cost-accuracy`" in text and "| `coarse`" not in text
    (folder / "cost_accuracy.json").write_text(json.dumps(_data()))
    _, md = write(results, folder)
    text = md.read_text()
    assert text.rstrip().endswith(
        "| `broken` | DEM step | 0.35 x Rayleigh (diverged) | - | - | - | - | - | - | 30 | 3.33 "
        "| - | - |")
    assert "| `coarse` | mesh | 20 mm cells | 3500 | 2e-06 | -2.50 |" in text
    assert bench_markdown(results) != text  # without the lever figures: the sentence only


def test_cpu_seconds_add_the_last_execution_time_of_the_initial_flow_and_the_solver(tmp_path):
    from stirtank_orchestrator.bench.cost_accuracy import cpu_seconds

    (tmp_path / "initial-flow").mkdir()
    (tmp_path / "initial-flow" / "log.simpleFoam").write_text(
        "Time = 1\nExecutionTime = 0.5 s  ClockTime = 1 s\nTime = 2\n"
        "ExecutionTime = 12.25 s  ClockTime = 20 s\nEnd\n")
    assert math.isnan(cpu_seconds(tmp_path / "none"))
    (tmp_path / "log.stirtankDemFoam").write_text("ExecutionTime = 40 s  ClockTime = 41 s\n")
    assert cpu_seconds(tmp_path) == pytest.approx(52.25)


def test_repeats_keep_the_least_cost_and_refuse_different_indexes():
    from stirtank_orchestrator.bench.cost_accuracy import merge_repeats

    again = _data()
    again["members"][0].update(core_seconds=90.0, cpu_seconds=70.0)  # ref faster here
    again["members"][1].update(core_seconds=50.0)
    merged = merge_repeats(_data(), [again])
    r = {row["name"]: row for row in merged["rows"]}
    assert merged["repeats"] == 2
    assert r["ref"]["core_seconds_repeats"] == [100.0, 90.0]
    assert r["coarse"]["speed_up"] == pytest.approx(90.0 / 40.0)
    assert r["coarse"]["speed_up_cpu"] == pytest.approx(70.0 / 20.0)
    again["members"][1]["SI"] = 0.56
    with pytest.raises(ValueError, match="member coarse: SI"):
        merge_repeats(_data(), [again])


def test_scatter_is_positive_when_the_reference_di_is_negative():
    """A cloud that is not yet mixed has DI < 0 (DI = 1 - MI, MI > 1): the standard
    errors count against |SI_ref| and |DI_ref|."""
    data = _data()
    data["members"][0]["DI"] = -0.6
    r = {row["name"]: row for row in rows(data)}
    assert r["coarse"]["scatter_percent"] == pytest.approx(50 * (0.02 / 0.5 + 0.016 / 0.6))
    # Eq. 67 as defined, signs and all: 50 ((0.5 - 0.55)/0.5 + (-0.6 - 0.76)/(-0.6))
    assert r["coarse"]["error_percent"] == pytest.approx(50 * (-0.1 + 1.36 / 0.6))


def test_a_dem_step_given_as_a_rayleigh_fraction_is_refused_in_those_terms(sweep):
    """0.45 of the Rayleigh step leaves < 10 DEM steps per Hertz contact: the refusal names
    the fraction key with the fraction the plan takes (not the step in seconds) and its
    limit as a fraction."""
    ref = next(m for m in sweep.members if m.name == "reference").spec
    data = ref.model_dump(mode="json")
    data["numerics"]["dem_dt_rayleigh_fraction"] = 0.45
    spec = validate(data, source="test")
    issues, _ = preflight(spec, need_solver=False)
    dt = [i for i in issues if i.path == "numerics.dem_dt_rayleigh_fraction"]
    assert dt, [str(i) for i in issues]
    pl = plan(spec)
    assert dt[0].value == pytest.approx(pl.dem_dt / pl.rayleigh_dt)
    assert 0.3 < dt[0].value <= 0.45
    assert "(of the Rayleigh step" in dt[0].hint
