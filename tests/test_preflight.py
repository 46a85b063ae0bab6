"""Pre-flight: set-ups that cannot hold are refused with field, value, limit and fix."""

import math
import re

import pytest

from stirtank_orchestrator.case.preflight import case_setup, preflight
from stirtank_orchestrator.case_model import from_preset, plan
from stirtank_orchestrator.liggghts.scripts import contact_range_command
from stirtank_orchestrator.numerical_limits import PreflightError, check, judge
from stirtank_orchestrator.physics.references import terminal_velocity
from stirtank_orchestrator.physics.stability import (
    hertz_contact_time,
    impeller_dissipation,
    particle_response_time,
    rayleigh_time_step,
)
from stirtank_orchestrator.verify.common import SceneParameters

BASE = SceneParameters(cell_size=0.01)


def _thesis_physics():
    """The thesis case without the two force models that are refused for other reasons."""
    s = from_preset("thesis-550rpm")
    return s.model_copy(update={"models": s.models.model_copy(
        update={"virtual_mass": False, "saffman": False})})


def test_rayleigh_step_by_hand_for_thesis_glass():
    # G = Y / (2 (1 + nu)) = 4 MPa; pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
    expected = math.pi * 0.001 * math.sqrt(2500 / 4e6) / (0.1631 * 0.25 + 0.8766)
    assert rayleigh_time_step(0.002, 2500, 1e7, 0.25) == pytest.approx(expected, rel=1e-12)
    # the thesis step 2e-5 s is about a quarter of it, well inside the 50 % limit; its
    # "37 %" is the same formula fed G = 10 MPa (EDEM's shear-modulus input)
    assert 0.2 < 2e-5 / expected < 0.3
    g_as_y = math.pi * 0.001 * math.sqrt(2500 / 1e7) / (0.1631 * 0.25 + 0.8766)
    assert 2e-5 / g_as_y == pytest.approx(0.37, abs=0.005)


def test_hertz_contact_time_scales_as_speed_to_minus_one_fifth():
    t1 = hertz_contact_time(0.002, 2500, 1e7, 0.25, 0.1)
    t2 = hertz_contact_time(0.002, 2500, 1e7, 0.25, 3.2)
    assert t1 / t2 == pytest.approx(32 ** 0.2, rel=1e-12)


def test_thesis_collision_speed_by_hand_and_its_contact_spans_ten_steps():
    spec = _thesis_physics()
    pl = plan(spec)
    # eps = 10 Po N^3 D^5 / V with Po = 1.27, N = 550/60 1/s, D = 0.103 m
    eps = 10 * 1.27 * (550 / 60) ** 3 * 0.103**5 / pl.liquid_volume
    assert impeller_dissipation(550, 0.103, pl.liquid_volume) == pytest.approx(eps, rel=1e-12)
    u_t = terminal_velocity("SyamlalOBrien", 1.0, 0.002, 2500, 998.2, 0.001003)
    v = u_t + (eps * 0.002) ** (1 / 3)
    assert case_setup(spec).collision_speed == pytest.approx(v, rel=1e-12)
    assert 0.4 < v < 0.6  # 0.23 m/s settling + 0.26 m/s turbulence across one bead
    steps = hertz_contact_time(0.002, 2500, 1e7, 0.25, v) / 2e-5
    assert steps >= 10
    # at the tip speed (2.97 m/s) the contact would span only ~8 steps: the reason the
    # tip speed is not the collision speed of the check
    tip = hertz_contact_time(0.002, 2500, 1e7, 0.25, pl.tip_speed) / 2e-5
    assert 5 < tip < 10
    assert judge(case_setup(spec)).figures["blade_contact_steps"] == pytest.approx(tip)


def test_thesis_case_and_demo_pass_the_numerical_checks():
    for spec in (_thesis_physics(), from_preset("demo")):
        issues, warnings = preflight(spec, need_solver=False)
        assert [i for i in issues if i.path != "<toolchain>"] == []
        assert warnings == []


def test_explicit_virtual_mass_without_buoyancy_is_warned_with_its_growth():
    from stirtank_orchestrator.physics.alternation import DRAG_TIMES
    from stirtank_orchestrator.physics.coupling_modes import spectral_radius

    spec = from_preset("thesis-550rpm")
    models = spec.models.model_copy(update={"pressure_gradient": False})
    no_buoyancy = spec.model_copy(update={"models": models})
    warnings = preflight(no_buoyancy, need_solver=False)[1]
    (vm,) = [w for w in warnings if "virtual_mass_form" in w]
    # at the void-fraction bound 0.3 (solids 0.7) the explicit form grows at every drag
    # time quoted, by the one-cell model's figures to their 3 digits
    lo, hi = map(float, re.search(r"grows x ([\d.]+) to ([\d.]+)", vm).groups())
    radii = [spectral_radius(t, 0.7, 0.5, "explicit", 1e-3) for t in DRAG_TIMES]
    assert 1.0 < lo <= hi
    assert (lo, hi) == (pytest.approx(min(radii), rel=5e-3), pytest.approx(max(radii),
                                                                          rel=5e-3))
    implicit = no_buoyancy.model_copy(update={"models": models.model_copy(
        update={"virtual_mass_form": "implicit"})})
    assert not [w for w in preflight(implicit, need_solver=False)[1]
                if "virtual_mass_form" in w]
    buoyant = no_buoyancy.model_copy(update={"models": models.model_copy(
        update={"buoyancy": True})})
    assert not [w for w in preflight(buoyant, need_solver=False)[1]
                if "virtual_mass_form" in w]


def test_glass_stiffness_refused_by_toml_key_with_the_step_it_needs():
    spec = _thesis_physics()
    glass = spec.model_copy(update={"particles": spec.particles.model_copy(
        update={"youngs_modulus": 6e10})})
    issues, _ = preflight(glass, need_solver=False)
    dem = [i for i in issues if i.path == "numerics.dem_dt"]
    t_r = rayleigh_time_step(0.002, 2500, 6e10, 0.25)
    assert t_r == pytest.approx(1.105e-6, rel=2e-3)
    assert dem and "Rayleigh step" in dem[0].problem and dem[0].value == 2e-5
    assert f"{0.5 * t_r:.3g}" in dem[0].allowed and "youngs_modulus" in dem[0].hint


def test_fine_mesh_refused_for_centre_void_fraction_unless_smoothed():
    fine = BASE.with_overrides({"cell_size": "0.004"})
    with pytest.raises(PreflightError, match=r"cell_size = 0.004: cell size / d_p = 2.00") as e:
        check(fine, impact_speed=0.23, slip_speed=0.23)
    assert "smoothing_length >= 1" in str(e.value) and "cell size >= 3.0 d_p" in str(e.value)
    smoothed = fine.with_overrides({"smoothing_length": "2"})
    report = check(smoothed, impact_speed=0.23, slip_speed=0.23)
    assert any("below 5.0" in w for w in report.warnings)


def test_fast_particles_switch_to_implicit_drag_in_scenes_and_are_refused_in_case_files():
    tiny = BASE.with_overrides({"dp": "2e-5", "cell_size": "0.001", "dt_dem": "4e-7",
                                "dt_cfd": "1e-4"})
    tau = particle_response_time(2e-5, 2500, 998.2, 0.001003, 0.003)
    re = 998.2 * 2e-5 * 0.003 / 0.001003  # 0.06: Stokes with Schiller-Naumann's 2 %
    stokes = 2500 * 4e-10 / (18 * 0.001003)
    assert tau == pytest.approx(stokes / (1 + 0.15 * re**0.687), rel=1e-12)
    assert tau < tiny.dt_cfd
    report = check(tiny, impact_speed=0.003, slip_speed=0.003)
    assert report.parameters.implicit_particle_drag is True
    assert "implicit_particle_drag is switched to True" in report.changes[0]
    demo = from_preset("demo")
    small = demo.model_copy(update={"particles": demo.particles.model_copy(
        update={"diameter": 3e-5}), "numerics": demo.numerics.model_copy(
        update={"dem_dt": 4e-7, "mesh_size": 0.02})})
    issues, _ = preflight(small, need_solver=False)
    drag = [i for i in issues if i.path == "models.implicit_particle_drag"]
    assert drag and drag[0].hint == "set models.implicit_particle_drag = true"


def test_soft_and_hard_moduli_get_liggghts_override_and_overlap_decides():
    """1 MPa (thesis 3F) runs with soft_particles; only an overlap > 10 % of d_p refuses."""
    soft = check(BASE.with_overrides({"youngs_modulus": "1e6"}), 0.23, 0.23)
    m_eff = 2500 * math.pi * 0.002**3 / 12  # BASE: 2 mm, 2500 kg/m3, nu 0.25
    delta = (15 * m_eff * 0.23**2 / (16 * (1e6 / 1.875) * math.sqrt(0.0005))) ** 0.4
    assert soft.figures["hertz_overlap_fraction"] == pytest.approx(delta / 0.002, rel=1e-12)
    assert 0.02 < delta / 0.002 < 0.04
    assert contact_range_command(1e6).startswith("soft_particles  yes")
    assert contact_range_command(6e10).startswith("hard_particles  yes")
    assert contact_range_command(1e7).startswith("#")
    # overlap ~ Y^(-2/5): 10 % is crossed near 1e6 * (0.1 / 0.03)^(-2.5) ~ 5e4 Pa
    with pytest.raises(PreflightError, match=r"youngs_modulus = 1000.0: contacts this soft "
                       r"overlap by .* allowed: >= .* Pa \(overlap <= 10% of d_p\)"):
        check(BASE.with_overrides({"youngs_modulus": "1e3"}), 0.23, 0.23)
    with pytest.raises(PreflightError, match=r"restitution = 0.01: .* allowed: \(0.05, 1\]"):
        check(BASE.with_overrides({"restitution": "0.01"}), 0.23, 0.23)


def test_snappy_cases_pass_with_the_snappy_tools_named_instead_of_gmsh_s(monkeypatch):
    import shutil

    spec = from_preset("thesis-550rpm")
    snappy = spec.model_copy(update={"numerics": spec.numerics.model_copy(
        update={"mesher": "snappy"})})
    issues, _ = preflight(snappy, need_solver=False)
    assert not [i for i in issues if i.path == "numerics.mesher"]
    real = shutil.which
    monkeypatch.setattr(shutil, "which", lambda t: None if t == "snappyHexMesh" else real(t))
    missing = [i.value for i in preflight(snappy, need_solver=False)[0]
               if i.path == "<toolchain>"]
    assert missing == ["snappyHexMesh"]
    assert not [i for i in preflight(spec, need_solver=False)[0] if i.path == "<toolchain>"]


def test_the_neighbour_bins_judged_are_the_ones_the_tank_script_writes():
    from stirtank_orchestrator.case.liggghts_script import neighbour_bin
    from stirtank_orchestrator.case.preflight import dem_box_volume

    spec = from_preset("thesis-550rpm")
    setup = case_setup(spec)
    d = spec.particles.diameter
    assert setup.dem_bin == neighbour_bin(d) == pytest.approx(1.5 * d)
    bins = judge(setup).figures["dem_neighbour_bins"]
    # bins of d_p + skin, not LIGGGHTS' default half of it (8 times as many)
    assert bins == pytest.approx(dem_box_volume(spec) / (1.5 * d) ** 3, rel=1e-12)


def _with(spec, section, **values):
    return spec.model_copy(update={section: getattr(spec, section).model_copy(update=values)})


def test_a_cell_wider_than_the_tanks_narrowest_span_is_refused_naming_the_span():
    demo = from_preset("demo")
    # demo: MRF radius 0.07 m, baffles' inner edges at 0.0985 m: a 28.5 mm span
    issues, _ = preflight(_with(demo, "numerics", mesh_size=0.06), need_solver=False)
    (issue,) = [i for i in issues if i.path == "numerics.mesh_size"]
    assert "MRF zone to the baffles' inner edges (0.0285 m)" in str(issue)
    assert "<= 0.057 m" in str(issue)
    issues, _ = preflight(_with(demo, "numerics", mesh_size=0.5), need_solver=False)
    assert [i.path for i in issues if i.path.startswith("numerics.mesh")] == [
        "numerics.mesh_size"]
    # 35 mm cells are left to gmsh (it stops on them: test_case_writes.py)
    issues, _ = preflight(_with(demo, "numerics", mesh_size=0.035), need_solver=False)
    assert not [i for i in issues if i.path == "numerics.mesh_size"]


def test_beads_asked_for_but_none_planned_is_refused_with_the_arithmetic():
    demo = from_preset("demo")
    spec = _with(demo, "particles", weight_fraction=1e-9, count=None, volume_fraction=None)
    issues, _ = preflight(spec, need_solver=False)
    (issue,) = [i for i in issues if i.path == "particles.weight_fraction"]
    v_one = math.pi * spec.particles.diameter ** 3 / 6
    assert plan(spec).n_particles == 0
    assert "0 beads planned" in str(issue) and f"({v_one:.3g} m3)" in str(issue)


def test_a_dump_interval_longer_than_the_time_with_beads_is_refused():
    demo = from_preset("demo")
    with_beads = demo.schedule.end_time - demo.schedule.insertion_start
    issues, _ = preflight(_with(demo, "numerics", dump_interval=with_beads * 1.5),
                          need_solver=False)
    (issue,) = [i for i in issues if i.path == "numerics.dump_interval"]
    assert f"<= {with_beads:g} s" in str(issue)
