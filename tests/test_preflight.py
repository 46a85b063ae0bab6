"""Pre-flight: set-ups that cannot hold are refused with field, value, limit and fix."""

import math

import pytest

from stirtank_orchestrator.physics.stability import (
    hertz_contact_time,
    particle_response_time,
    rayleigh_time_step,
)
from stirtank_orchestrator.preflight import PreflightError, check
from stirtank_orchestrator.verify.common import SceneParameters

BASE = SceneParameters(cell_size=0.01)


def test_rayleigh_step_by_hand_for_thesis_glass():
    # G = Y / (2 (1 + nu)) = 4 MPa; pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
    expected = math.pi * 0.001 * math.sqrt(2500 / 4e6) / (0.1631 * 0.25 + 0.8766)
    assert rayleigh_time_step(0.002, 2500, 1e7, 0.25) == pytest.approx(expected, rel=1e-12)
    # the thesis step 2e-5 s is about a quarter of it, well inside the 50 % limit
    assert 0.2 < 2e-5 / expected < 0.3


def test_hertz_contact_time_scales_as_speed_to_minus_one_fifth():
    t1 = hertz_contact_time(0.002, 2500, 1e7, 0.25, 0.1)
    t2 = hertz_contact_time(0.002, 2500, 1e7, 0.25, 3.2)
    assert t1 / t2 == pytest.approx(32 ** 0.2, rel=1e-12)


def test_thesis_numerics_pass_without_remedy():
    report = check(BASE, impact_speed=0.23, slip_speed=0.23)
    assert report.changes == [] and report.warnings == []
    assert report.parameters == BASE


def test_stiff_glass_is_refused_with_the_step_it_needs():
    stiff = BASE.with_overrides({"youngs_modulus": "6e10"})
    with pytest.raises(PreflightError, match=r"dt_dem = 2e-05 s is \d+% of the Rayleigh step"):
        check(stiff, impact_speed=0.23, slip_speed=0.23)


def test_cells_too_small_for_centre_void_fraction_are_refused_unless_smoothed():
    fine = BASE.with_overrides({"cell_size": "0.004"})
    with pytest.raises(PreflightError, match="cell_size/dp = 2.00 below 3.0"):
        check(fine, impact_speed=0.23, slip_speed=0.23)
    smoothed = fine.with_overrides({"smoothing_length": "2"})
    report = check(smoothed, impact_speed=0.23, slip_speed=0.23)
    assert any("below 5.0" in w for w in report.warnings)


def test_fast_particles_switch_to_implicit_drag_and_say_so():
    tiny = BASE.with_overrides({"dp": "2e-5", "cell_size": "0.001", "dt_dem": "4e-7",
                                "dt_cfd": "1e-4"})
    tau = particle_response_time(2e-5, 2500, 998.2, 0.001003, 0.003)
    assert tau < tiny.dt_cfd
    report = check(tiny, impact_speed=0.003, slip_speed=0.003)
    assert report.parameters.implicit_particle_drag is True
    assert "implicit_particle_drag is switched on" in report.changes[0]
