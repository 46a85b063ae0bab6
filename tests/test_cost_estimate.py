"""The price of a run before it starts: work from the plan times the machine's rates."""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

from stirtank_orchestrator.case_model import from_preset, plan
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.cost.estimate import (
    DEFAULT_OPTION_RATES,
    DEFAULT_RATES,
    OPTION_NAMES,
    STARTUP_S,
    estimate,
    estimated_cells,
    fluid_iteration_weight,
    machine_rates,
    mean_beads,
    option_rates,
)
from stirtank_orchestrator.launch.commands import check_command
from stirtank_orchestrator.templates import REPO_ROOT

RATES = {"cfd_cell_iterations_per_core_s": 1e5, "dem_particle_steps_per_core_s": 1e6,
         "coupling_particles_per_core_s": 1e5, "source": "test"}


def _thesis(**schedule):
    data = preset_data("thesis-550rpm")
    data["schedule"] = {**data["schedule"], **schedule}
    return validate(data)


@pytest.mark.parametrize(("level", "cells"), [("coarse", 45_697), ("medium", 262_510),
                                              ("fine", 470_488)])
def test_cell_rule_matches_the_thesis_meshes_within_10_percent(level, cells):
    data = preset_data("thesis-550rpm")
    data["numerics"] = {**data["numerics"], "mesh_level": level}
    assert estimated_cells(validate(data)) == pytest.approx(cells, rel=0.10)


def test_beads_enter_at_a_steady_rate_then_stay():
    """Insertion over 0-1 s of a 7.1 s run: on average N/2 over the first second, N over
    the other 6.1 s, so (0.5 + 6.1) / 7.1 N."""
    spec = from_preset("thesis-550rpm")
    assert spec.schedule.end_time == 7.1
    assert mean_beads(spec) == pytest.approx(6.6 / 7.1 * plan(spec).n_particles, rel=1e-12)


def test_suspension_cost_grows_with_the_simulated_time():
    """Past the insertion every second costs the same: 10 more seconds cost exactly the
    per-second price of the full charge, 1000 steps of fluid, DEM and coupling."""
    short, long = (estimate(_thesis(end_time=t), 2, cells=45_697, rates=RATES)
                   for t in (10.0, 20.0))
    n, p = plan(short_spec := _thesis(end_time=10.0)).n_particles, plan(_thesis())
    outer = short_spec.numerics.n_outer_correctors * fluid_iteration_weight(
        short_spec.numerics)
    per_step = (outer * 45_697 / 1e5
                + n * p.dem_steps_per_cfd / 1e6 + n / 1e5)
    assert long.coupled_s - short.coupled_s == pytest.approx(10_000 * per_step / 2, rel=1e-9)
    assert long.initial_flow_s == short.initial_flow_s


def test_a_steady_start_then_spin_up_costs_both():
    """steady-transient: the SIMPLE iterations (one matrix set each) plus the spin-up's
    steps of n_outer_correctors each, over the same cells."""
    kw = {"steady_iterations": 2000, "spinup_time": 1.0}
    both, steady, spin = (estimate(_thesis(initial_flow=m, **kw), 2, cells=45_697, rates=RATES)
                          for m in ("steady-transient", "steady", "transient"))
    num = from_preset("thesis-550rpm").numerics
    outer = num.n_outer_correctors * fluid_iteration_weight(num)
    work = (2000 + 1000 * outer) * 45_697 / 1e5 / 2
    assert both.initial_flow_s - STARTUP_S == pytest.approx(work, rel=1e-9)
    assert both.initial_flow_s == pytest.approx(steady.initial_flow_s + spin.initial_flow_s
                                                - STARTUP_S, rel=1e-9)


def test_core_hours_are_wall_times_ranks_and_startup_is_counted():
    spec = from_preset("thesis-550rpm")
    one, four = (estimate(spec, n, cells=45_697, rates=RATES) for n in (1, 4))
    assert four.core_hours == pytest.approx(four.wall_s * 4 / 3600, rel=1e-12)
    # ideal scaling of the work; the start-up of each launch does not shrink
    assert (one.coupled_s - STARTUP_S) == pytest.approx(4 * (four.coupled_s - STARTUP_S))


def test_the_spin_up_estimate_matches_the_thesis_run():
    """The default rates give the thesis run's measured 5 s spin-up (3,089 s at np 2),
    which solved the pressure four times per outer corrector."""
    spec = _with_solves(from_preset("thesis-550rpm"), correctors=2, non_orthogonal=1)
    cost = estimate(spec, 2, cells=45_697,
                    rates=machine_rates() | {"cfd_cell_iterations_per_core_s": 1.48e5})
    assert cost.initial_flow_s == pytest.approx(3089, rel=0.05)


def test_the_default_rates_price_the_run_they_came_from():
    """DEFAULT_RATES come from the rerun of the whole thesis schedule with the preset as it
    is (its committed summary): they must give that run's wall time, 4,318 s at np 2, and
    split it as the run did (spin-up 825 s)."""
    summary = json.loads((REPO_ROOT / "validation" / "thesis-550rpm"
                          / "rerun-loose-final-solves" / "summary.json").read_text())
    cost = estimate(from_preset("thesis-550rpm"), 2, cells=45_697, rates=DEFAULT_RATES)
    assert cost.wall_s == pytest.approx(summary["wall_time_s"]["total"], rel=0.05)
    assert cost.initial_flow_s == pytest.approx(summary["wall_time_s"]["initial_flow"],
                                                rel=0.10)


def _with_solves(spec, correctors, non_orthogonal, final_p=0.0, final_u=0.0):
    return spec.model_copy(update={"numerics": spec.numerics.model_copy(update={
        "n_correctors": correctors, "n_non_orthogonal_correctors": non_orthogonal,
        "final_p_rel_tol": final_p, "final_u_rel_tol": final_u})})


@pytest.mark.parametrize(("correctors", "non_orthogonal", "weight"),
                         [(2, 1, 1.0), (2, 0, 0.75), (1, 0, 0.625), (3, 1, 1.25)])
def test_a_fluid_iteration_is_priced_by_its_pressure_solves(correctors, non_orthogonal,
                                                            weight):
    """The rates' iteration has 4 solves and other work worth 4: k solves cost (4 + k) / 8
    of it (measured 0.837 / 0.642 / 0.509 s per step at k = 4 / 2 / 1: 0.77 and 0.61)."""
    spec = _with_solves(from_preset("thesis-550rpm"), correctors, non_orthogonal)
    assert fluid_iteration_weight(spec.numerics) == pytest.approx(weight, rel=1e-12)
    no_beads = spec.model_copy(update={"schedule": spec.schedule.model_copy(
        update={"initial_flow": "transient"})})
    base = _with_solves(no_beads, 2, 1)
    flow, flow_base = (estimate(s, 2, cells=45_697, rates=RATES).initial_flow_s - STARTUP_S
                       for s in (no_beads, base))
    assert flow == pytest.approx(weight * flow_base, rel=1e-12)


def test_rates_file_overrides_the_defaults(tmp_path, monkeypatch):
    path = tmp_path / "rates.json"
    path.write_text(json.dumps({"dem_particle_steps_per_core_s": 5e6, "source": "bench"}))
    monkeypatch.setenv("STIRTANK_RATES", str(path))
    rates = machine_rates()
    assert rates["dem_particle_steps_per_core_s"] == 5e6 and rates["source"] == "bench"
    assert rates["cfd_cell_iterations_per_core_s"] > 0  # the others keep their defaults


def test_check_prints_the_cost_and_warns_above_the_threshold(tmp_path):
    (tmp_path / "case.toml").write_text('name = "long"\n[schedule]\nend_time = 1e5\n')
    result = CliRunner().invoke(check_command, ["--np", "8", str(tmp_path)])
    assert "estimated cost at --np 8" in result.output and "core-hours" in result.output
    assert "warning: this run is estimated at" in result.output and "days" in result.output


@pytest.mark.parametrize(("final_p", "final_u", "factor"),
                         [(1e-3, 1e-2, 0.78), (1e-2, 0.1, 0.78), (1e-4, 1e-2, 1.0),
                          (1e-3, 0.0, 1.0), (0.0, 0.0, 1.0)])
def test_loose_last_solves_are_priced_as_measured(final_p, final_u, factor):
    """The preset's last solves (p 1e-3, U k epsilon 1e-2) cost 0.156 / 0.200 of the full
    step (interleaved A/B, docs/scaling.md); anything tighter is priced as the full solve."""
    spec = _with_solves(from_preset("thesis-550rpm"), 1, 0, final_p, final_u)
    assert fluid_iteration_weight(spec.numerics) == pytest.approx(0.625 * factor,
                                                                  rel=1e-12)


def test_the_thesis_preset_is_priced_with_its_loose_last_solves():
    num = from_preset("thesis-550rpm").numerics
    assert fluid_iteration_weight(num) == pytest.approx(0.625 * 0.78, rel=1e-12)


def _models(spec, **models):
    return spec.model_copy(update={"models": spec.models.model_copy(update=models)})


@pytest.mark.parametrize(("models", "priced"), [
    ({}, []),
    ({"virtual_mass_form": "implicit"}, ["implicit_virtual_mass"]),
    ({"virtual_mass_form": "implicit", "turbulent_drag": "Pinelli"},
     ["turbulent_drag", "implicit_virtual_mass"]),
    ({"virtual_mass": False, "virtual_mass_form": "implicit"}, []),  # no virtual mass at all
    ({"basset": True}, ["basset"]),
    ({"spin_coupling": True, "magnus": True}, ["spin_coupling"]),
])
def test_each_option_adds_its_rate_per_bead_and_step(models, priced):
    """An option adds steps x mean beads x its core-seconds per bead-step / ranks to the
    coupled wall time, named in the estimate; the rest of the price is the base's."""
    rate = {"turbulent_drag": 1e-6, "implicit_virtual_mass": 2e-6, "basset": 4e-6,
            "spin_coupling": 8e-6}
    rates = RATES | {"option_core_s_per_bead_step": rate}
    base_spec = from_preset("thesis-550rpm")
    spec = _models(base_spec, **models)
    base, cost = (estimate(s, 2, cells=45_697, rates=rates) for s in (base_spec, spec))
    steps = round(spec.schedule.end_time / spec.numerics.cfd_dt)
    beads = mean_beads(spec)
    assert sorted(cost.options_s) == sorted(priced)
    for option in priced:
        assert cost.options_s[option] == pytest.approx(steps * beads * rate[option] / 2,
                                                       rel=1e-12)
    assert cost.coupled_s - base.coupled_s == pytest.approx(sum(cost.options_s.values()),
                                                            rel=1e-12, abs=1e-9)
    for option in priced:
        assert f"{OPTION_NAMES[option]} +" in cost.line()


def test_a_rates_file_may_carry_the_option_rates(tmp_path, monkeypatch):
    path = tmp_path / "rates.json"
    path.write_text(json.dumps({"option_core_s_per_bead_step": {"basset": 3e-6,
                                                                "unknown": 1.0}}))
    monkeypatch.setenv("STIRTANK_RATES", str(path))
    rates = option_rates(machine_rates())
    assert rates["basset"] == 3e-6 and "unknown" not in rates
    assert rates["spin_coupling"] == DEFAULT_OPTION_RATES["spin_coupling"]


OPTION_COSTS = REPO_ROOT / "validation" / "option-costs"


def test_the_default_option_rates_are_the_committed_measurement():
    """DEFAULT_OPTION_RATES are the thesis run's measured rates (3 significant digits)."""
    record = json.loads((OPTION_COSTS / "option_costs.json").read_text())
    measured = record["option_core_s_per_bead_step"]
    assert set(measured) == set(DEFAULT_OPTION_RATES)
    for option, rate in measured.items():
        assert DEFAULT_OPTION_RATES[option] == pytest.approx(float(f"{rate:.3g}"),
                                                             rel=1e-12, abs=1e-15), option


def test_the_option_rates_price_a_second_measured_run_of_each_option():
    """Each option's window from another checkpoint of the thesis run (6.5 s, measured
    apart) spends what the default rates price, within twice the windows' combined
    standard error: recomputed here from that record's windows."""
    record = json.loads((OPTION_COSTS / "check.json").read_text())
    windows, n_procs = record["windows"], record["n_procs"]
    for option, against in record["priced_against"].items():
        w, base = windows[option], windows[against]
        priced = DEFAULT_OPTION_RATES[option] * w["beads"] / n_procs
        measured = w["option_s"] - base["option_s"]
        tol = 2 * (w["option_s_se"] ** 2 + base["option_s_se"] ** 2) ** 0.5
        # the rates carry 3 digits: their rounding is below 1e-3 of the price
        assert abs(priced - measured) <= tol + 1e-3 * priced, (option, priced, measured, tol)
