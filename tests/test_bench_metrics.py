"""Benchmark figures: the formulas by definition, and the JSON/markdown writer."""

import json
from pathlib import Path

import pytest

from stirtank_orchestrator.bench import metrics
from stirtank_orchestrator.bench.tables import BEGIN, END, PAGE, fill_page, markdown, met, write
from stirtank_orchestrator.bench.timing import window_seconds


def test_coupling_overhead_is_coupled_over_the_sum_minus_one():
    assert metrics.coupling_overhead(11.5, 4.0, 6.0) == pytest.approx(0.15)
    assert metrics.coupling_overhead(10.0, 4.0, 6.0) == pytest.approx(0.0)
    with pytest.raises(ValueError, match="must be > 0"):
        metrics.coupling_overhead(1.0, 0.0, 1.0)


def test_parallel_efficiency_and_throughput_by_definition():
    assert metrics.parallel_efficiency(10.0, 6.25, 2) == pytest.approx(0.8)
    # 62,904 beads x 1,500 DEM steps in 47.18 s on one core
    assert metrics.particle_steps_per_second_per_core(62904, 1500, 47.178, 1) == \
        pytest.approx(2.0e6, rel=1e-4)
    assert metrics.median([3.0, 1.0, 2.0]) == 2.0


def test_paired_efficiency_is_the_median_of_each_repeats_own_ratio():
    # repeat 2 ran on a slow minute at np 1: per repeat 0.9, 1.0, 0.9, median 0.9; the
    # ratio of the medians, 16 / (2 x 8) = 1.0, pairs it with a quick np 2 run
    np1, np2 = [14.4, 16.0, 18.0], [8.0, 8.0, 10.0]
    assert metrics.paired_parallel_efficiency(np1, np2, 2) == pytest.approx(0.9)
    assert metrics.parallel_efficiency(metrics.median(np1), metrics.median(np2), 2) == \
        pytest.approx(1.0)
    with pytest.raises(ValueError, match="one of each per repeat"):
        metrics.paired_parallel_efficiency([1.0, 2.0], [1.0], 2)


def test_scene_figures_take_np2_efficiency_repeat_by_repeat():
    split = metrics.phase_split([{"tDEM": 1.0, "tLocate": 0.1, "tVoidfraction": 0.1,
                                  "tForces": 0.1, "tExchange": 0.0, "tFluid": 1.0}])
    runs = {"coupled_np1": [14.4, 16.0, 18.0], "coupled_np2": [8.0, 8.0, 10.0],
            "dem": [6.0, 6.0, 6.0], "cfd": [4.0, 4.0, 4.0],
            "dem_np2": [3.5, 3.5, 3.5], "cfd_np2": [2.5, 2.5, 2.5]}
    med = {k: metrics.median(v) for k, v in runs.items()}
    out = metrics.scene_figures(med, 100.0, 10, split, split, runs)
    assert out["parallel_efficiency_np2"] == pytest.approx(0.9)
    assert out["parallel_efficiency_np2_of_medians"] == pytest.approx(1.0)
    assert out["floor_parallel_efficiency_np2"] == pytest.approx(10.0 / 12.0)
    # without the repeats' times: the ratio of medians, as before
    assert metrics.scene_figures(med, 100.0, 10, split, split)["parallel_efficiency_np2"] \
        == pytest.approx(1.0)


def test_phase_split_means_and_shares():
    rows = [{"tDEM": 1.0, "tLocate": 0.5, "tVoidfraction": 0.25, "tForces": 0.25,
             "tExchange": 0.0, "tFluid": 2.0}] * 2
    split = metrics.phase_split(rows)
    assert split["dem"] == {"seconds_per_step": 1.0, "share": 0.25}
    assert split["fluid"]["share"] == pytest.approx(0.5)
    assert sum(v["share"] for v in split.values()) == pytest.approx(1.0)


def test_window_seconds_from_execution_time(tmp_path):
    log = tmp_path / "log"
    log.write_text("".join(f"Time = {t}\n\nExecutionTime = {e} s  ClockTime = 1 s\n"
                           for t, e in [(0.1, 1.0), (0.2, 1.5), (0.3, 2.5), (0.4, 4.0)]))
    assert window_seconds(log, 0.2) == pytest.approx(2.5)
    with pytest.raises(ValueError, match="no steps after"):
        window_seconds(log, 0.4)


def test_results_written_as_json_and_a_markdown_table(tmp_path):
    results = {
        "machine": {"cpu": "x", "cores": 2, "load_average": [3.0, 2.0, 1.0], "note": "busy"},
        "repeats": 3,
        "figures": [{"name": "coupling_overhead", "scene": "demo", "value": 0.4},
                    {"name": "parallel_efficiency_np2", "scene": "demo", "value": 0.9}],
        "phase_split": {"demo": {"dem": {"seconds_per_step": 0.01, "share": 0.5}}},
        "force_costs": None, "force_costs_missing": "module absent",
        "hot_spots": ["demo: locate"],
    }
    js, md = write(results, tmp_path / "bench")
    assert json.loads(js.read_text())["figures"][0]["value"] == 0.4
    text = md.read_text()
    assert "| `coupling_overhead` | demo | 0.4 | ≤ 0.15 | no |" in text
    assert "| `parallel_efficiency_np2` | demo | 0.9 | ≥ 0.85 | yes |" in text
    assert "missing: module absent" in text and "cost-accuracy" in text
    assert markdown(results) == text


def test_make_bench_fills_the_benchmark_page_between_its_markers(tmp_path):
    results = {
        "machine": {"cpu": "x", "cores": 2, "load_average": [1.0, 1.0, 1.0], "note": "idle"},
        "repeats": 3,
        "figures": [{"name": "coupling_overhead", "scene": "demo", "value": 0.4}],
    }
    page = tmp_path / "benchmark.md"
    page.write_text(f"head\n{BEGIN}\nold\n{END}\ntail\n", encoding="utf-8")
    assert fill_page(page, results)
    text = page.read_text(encoding="utf-8")
    assert text.startswith(f"head\n{BEGIN}\n") and text.endswith(f"{END}\ntail\n")
    assert "old" not in text and "| `coupling_overhead` | demo | 0.4 | ≤ 0.15 | no |" in text
    assert "Full results: `bench/results.md`." in text
    (tmp_path / "bare.md").write_text("no markers\n")
    assert not fill_page(tmp_path / "bare.md", results)


def test_the_benchmark_page_holds_the_bench_table_markers():
    """make bench writes its table into docs/benchmark.md, nowhere else."""
    text = (Path(__file__).resolve().parents[1] / PAGE).read_text(encoding="utf-8")
    assert text.count(BEGIN) == 1 and text.count(END) == 1
    assert text.index(BEGIN) < text.index(END)
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    assert BEGIN not in readme
    assert met("coupling_overhead", 0.15) is True and met("other", 1.0) is None


def test_mean_iterations_per_field_from_a_log(tmp_path):
    from stirtank_orchestrator.bench.profile import iteration_note, mean_iterations

    line = ("smoothSolver:  Solving for {f}, Initial residual = 0.01, Final residual = "
            "1e-09, No Iterations {n}\n")
    coupled, alone = tmp_path / "c", tmp_path / "a"
    coupled.write_text(line.format(f="Ux", n=3) + line.format(f="Ux", n=457)
                       + line.format(f="p", n=8))
    alone.write_text(line.format(f="Ux", n=2) + line.format(f="Ux", n=3)
                     + line.format(f="p", n=4))
    assert mean_iterations(coupled) == {"Ux": 230.0, "p": 8.0}
    data, note = iteration_note("demo", coupled, alone)
    assert data["cfd_alone"]["Ux"] == 2.5
    assert note.endswith("Ux 230.0 vs 2.5, p 8.0 vs 4.0")


def test_thesis_bench_scene_holds_the_whole_charge_in_a_bed_below_the_blades():
    """The thesis scene times all 62,904 beads (REFERENCE.md's charge) from the first step:
    packed at t = 0, at the stated solids fraction, in a bed that stays clear of the blades."""
    import math

    from stirtank_orchestrator.bench.scenes import THESIS_BED_FRACTION, bench_spec
    from stirtank_orchestrator.case.liggghts_script import bed_height, insertion_band
    from stirtank_orchestrator.case_model import plan
    from stirtank_orchestrator.geometry.tank import TankGeometry

    spec = bench_spec("thesis", 20)
    pl = plan(spec)
    geo = TankGeometry.from_spec(spec)
    assert pl.n_particles == 62904
    assert spec.schedule.initial_bed_fraction == THESIS_BED_FRACTION == 0.28
    h = bed_height(spec, geo, pl)
    _, r_out, _, _ = insertion_band(spec, geo)
    solids = 62904 * math.pi * spec.particles.diameter**3 / 6
    assert math.isclose(h * math.pi * r_out**2 * 0.28, solids, rel_tol=1e-12)
    assert h < geo.clearance - geo.blade_half_height


def test_np2_hot_spot_names_the_phase_furthest_from_halving_first():
    """dem 0.10 -> 0.09 s loses 0.04 s against 0.05; fluid 0.10 -> 0.05 loses nothing."""
    from stirtank_orchestrator.bench.suite import hot_spots

    def split(dem: float, fluid: float) -> dict:
        return {"dem": {"seconds_per_step": dem, "share": 0.5},
                "fluid": {"seconds_per_step": fluid, "share": 0.5}}

    scene = {"scene": "x", "phase_split": split(0.1, 0.1), "phase_split_np2": split(0.09, 0.05),
             "coupling_overhead": 0.1, "particle_steps_per_second_per_core": 2e6,
             "parallel_efficiency_np2": 0.6}
    (line,) = hot_spots(scene)
    assert line.startswith("x: parallel efficiency 60% < 85%")
    assert line.index("dem 0.1 -> 0.09") < line.index("fluid 0.1 -> 0.05")


def test_coupling_share_is_the_coupling_phases_over_the_dem():
    """locate + void fraction + forces + exchange = 0.01 + 0.03 + 0.005 + 0.005 = 0.05 s
    over a DEM phase of 0.5 s: 10 %; the target is 15 % at 50 DEM steps, 50 % at 10."""
    from stirtank_orchestrator.bench.metrics import coupling_share_of_dem

    split = {k: {"seconds_per_step": v} for k, v in (
        ("dem", 0.5), ("locate", 0.01), ("void_fraction", 0.03), ("forces", 0.005),
        ("exchange", 0.005), ("fluid", 0.4))}
    assert coupling_share_of_dem(split) == pytest.approx(0.1, rel=1e-12)
    assert met("coupling_share_of_dem", 0.3, dem_steps=50) is False
    assert met("coupling_share_of_dem", 0.3, dem_steps=10) is True


def test_moving_scenes_are_the_preset_suspended_at_both_intervals():
    from stirtank_orchestrator.bench.scenes import bench_spec
    from stirtank_orchestrator.case_model import from_preset, plan

    preset = from_preset("thesis-550rpm")
    for scene, steps in (("thesis-moving", 50), ("thesis-moving-10", 10)):
        spec = bench_spec(scene, 20)
        assert spec.schedule.initial_suspension and plan(spec).n_particles == 62904
        assert plan(spec).dem_steps_per_cfd == steps
        assert spec.models == preset.models and spec.numerics.mesh_level == "coarse"
        assert spec.numerics.n_outer_correctors == preset.numerics.n_outer_correctors


def test_rates_from_the_moving_scene_price_a_run():
    """45,697 cells x 4 outer correctors in 0.5 s per step on 2 ranks: 182,788
    cell-iterations per core and second; 62,904 beads x 50 steps in 0.5 s: 3.1e6."""
    from stirtank_orchestrator.bench.suite import machine_rates

    split = {k: {"seconds_per_step": v} for k, v in (
        ("dem", 0.5), ("locate", 0.02), ("void_fraction", 0.1), ("forces", 0.02),
        ("exchange", 0.01), ("fluid", 0.5))}
    scene = {"scene": "thesis-moving", "phase_split": split, "phase_split_np2": split,
             "n_particles_in_window": 62904, "cells": 45697, "n_outer_correctors": 4,
             "dem_steps_per_coupling_step": 50}
    rates = machine_rates(scene)
    assert rates["cfd_cell_iterations_per_core_s"] == pytest.approx(45697 * 4 / 1.0)
    # one pressure solve per outer corrector: 5/8 of an iteration of the rates' four
    light = machine_rates(scene | {"fluid_iteration_weight": 0.625})
    assert light["cfd_cell_iterations_per_core_s"] == pytest.approx(45697 * 4 * 0.625)
    assert rates["dem_particle_steps_per_core_s"] == pytest.approx(62904 * 50 / 1.0)
    assert rates["coupling_particles_per_core_s"] == pytest.approx(62904 / 0.3)
