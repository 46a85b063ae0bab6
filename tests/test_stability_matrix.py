"""The CI subset of the stability matrix: real coupled runs of the scaled tank, each
stable within limits computed from physics, or refused with the limit that binds."""

import math

import pytest

from stirtank_orchestrator.physics.references import terminal_velocity
from stirtank_orchestrator.physics.stability import (
    collision_speed,
    hertz_contact_time,
    hertz_max_overlap,
    impeller_dissipation,
    particle_response_time,
    rayleigh_time_step,
)
from stirtank_orchestrator.stability.matrix import CASES
from stirtank_orchestrator.stability.matrix_run import run_matrix
from stirtank_orchestrator.stability.scene import BASE_CELL, SCALE

pytestmark = [pytest.mark.slow, pytest.mark.solver]

CI = [c for c in CASES if c.ci]
CFD_DT = 2e-4
TIP = 2 * math.pi * 550 / 60 * 0.5 * SCALE * 0.103
H = SCALE * 0.251


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    work = tmp_path_factory.mktemp("stability")
    return {r["name"]: r for r in run_matrix(CI, work, n_procs=2, echo=lambda s: None)}


def _checks(rec):
    return {c["name"]: c for c in rec["checks"]}


def _assert_stable(rec, e=0.9, tip=TIP, h=H):
    assert rec["verdict"] == "stable", rec.get("reason")
    checks = _checks(rec)
    assert all(c["ok"] for c in checks.values())
    assert checks["non_finite_values"]["value"] == 0 and checks["lost_particles"]["value"] == 0
    assert checks["mass_error"]["value"] < 1e-5
    # no particle outruns a blade rebound plus a fall through the liquid
    bound = (1 + e) * tip + math.sqrt(2 * 9.81 * h)
    assert checks["max_particle_speed"]["limit"] == pytest.approx(bound, rel=1e-9)
    assert checks["max_particle_speed"]["value"] < bound
    assert checks["min_voidfraction_raw"]["value"] >= 1 - math.pi / (3 * math.sqrt(2))


def test_every_ci_case_is_stable_or_refused(records):
    assert {r["verdict"] for r in records.values()} <= {"stable", "refused"}
    assert set(records) == {c.name for c in CI}


def test_base_case_is_stable_at_the_thesis_step(records):
    rec = records["base"]
    _assert_stable(rec)
    f = rec["figures"]
    t_r = math.pi * 0.001 * math.sqrt(2500 / (1e7 / 2.5)) / (0.1631 * 0.25 + 0.8766)
    assert f["rayleigh_fraction"] == pytest.approx(2e-5 / t_r, rel=1e-9)
    assert f["tip_speed"] == pytest.approx(TIP, rel=1e-9)


def test_stiff_contacts_refused_then_stable_on_the_rayleigh_step(records):
    raw = records["youngs-1GPa-raw"]
    assert raw["verdict"] == "refused" and raw["criterion"] == "numerics.dem_dt"
    t_r = rayleigh_time_step(0.002, 2500, 1e9, 0.25)
    assert "Rayleigh" in raw["reason"] and f"{t_r:.3g}" in raw["reason"]
    fixed = records["youngs-1GPa-rayleigh"]
    _assert_stable(fixed)
    # dt_DEM: the largest step <= 0.3 t_R that divides the coupling interval
    dt = CFD_DT / math.ceil(CFD_DT / (0.3 * t_r))
    assert fixed["figures"]["dem_dt"] == pytest.approx(dt, rel=1e-12)
    u_t = terminal_velocity("SyamlalOBrien", 1.0, 0.002, 2500, 998.2, 0.001003)
    eps = impeller_dissipation(550, SCALE * 0.103, fixed["figures"]["liquid_volume"])
    t_c = hertz_contact_time(0.002, 2500, 1e9, 0.25, collision_speed(u_t, 0.002, eps))
    assert fixed["figures"]["contact_steps"] == pytest.approx(t_c / dt, rel=1e-9)
    assert t_c / dt >= 10


def test_thesis_soft_contacts_run_with_liggghts_soft_particles(records):
    """3F's Y = 1 MPa: the script overrides LIGGGHTS' 5 MPa guard; the overlap at the
    collision speed stays far below the 10 % of d_p the pre-flight allows."""
    rec = records["youngs-1MPa"]
    _assert_stable(rec)
    u_t = terminal_velocity("SyamlalOBrien", 1.0, 0.002, 2500, 998.2, 0.001003)
    eps = impeller_dissipation(550, SCALE * 0.103, rec["figures"]["liquid_volume"])
    delta = hertz_max_overlap(0.002, 2500, 1e6, 0.25, collision_speed(u_t, 0.002, eps))
    assert rec["figures"]["hertz_overlap_fraction"] == pytest.approx(delta / 0.002, rel=1e-9)
    assert delta / 0.002 < 0.1


def test_real_glass_refused_with_the_step_it_needs(records):
    rec = records["glass-60GPa-raw"]
    assert rec["verdict"] == "refused" and rec["criterion"] == "numerics.dem_dt"
    t_r = rayleigh_time_step(0.002, 2500, 6e10, 0.25)
    # Rayleigh binds (the contact at the collision speed allows a longer step)
    assert rec["figures"]["dt_dem_limit"] == pytest.approx(0.5 * t_r, rel=1e-9)
    assert 5e-7 < 0.5 * t_r < 6e-7


@pytest.mark.parametrize("name,e", [("restitution-0.99", 0.99), ("sliding-0.01", 0.9)])
def test_elastic_and_slippery_contacts_stay_bounded(records, name, e):
    _assert_stable(records[name], e=e)


def test_fine_meshes_stable_with_smoothing_refused_without(records):
    """Eq. 25 with inserted beads: since insertions leave d(eps)/dt, 5 d_p cells and the
    thesis's unstable 1.5 d_p (smoothed over 2 d_p) run; 1.5 d_p with the centre model is
    refused by its floor of 3 d_p."""
    raw = records["cells-1.5-centre-raw"]
    assert raw["verdict"] == "refused" and raw["criterion"] == "numerics.mesh_size"
    assert raw["figures"]["cell_to_particle"] == pytest.approx(BASE_CELL / 0.008, rel=1e-9)
    for name, dp in (("cells-8", 0.0015), ("cells-5", 0.0024), ("cells-1.5-smoothed", 0.008)):
        rec = records[name]
        _assert_stable(rec)
        assert rec["figures"]["cell_to_particle"] == pytest.approx(BASE_CELL / dp, rel=1e-9)


def test_1000_rpm_stays_within_the_courant_limit(records):
    rec = records["rpm-1000"]
    tip = 2 * math.pi * 1000 / 60 * 0.5 * SCALE * 0.103
    _assert_stable(rec, tip=tip)
    assert _checks(rec)["max_courant"]["value"] <= 5.0


def test_small_particles_need_implicit_drag_and_bins_that_fit(records):
    tiny = records["small-particles-30um-raw"]
    assert tiny["verdict"] == "refused" and tiny["criterion"] == "particles.diameter"
    side, height = SCALE * 0.251 + 4 * 3e-5, SCALE * 0.251 + 4 * 3e-5
    bins = side * side * height / (1.5 * 3e-5) ** 3  # the script's bins: d_p + skin wide
    assert tiny["figures"]["dem_neighbour_bins"] == pytest.approx(bins, rel=1e-9)
    raw = records["small-particles-explicit"]
    assert raw["verdict"] == "refused"
    assert raw["criterion"] == "models.implicit_particle_drag"
    assert raw["fix"] == "set models.implicit_particle_drag = true"
    u_t = terminal_velocity("SyamlalOBrien", 1.0, 6e-4, 2500, 1260, 2.0)
    tau = particle_response_time(6e-4, 2500, 1260, 2.0, u_t)
    assert raw["figures"]["particle_response_time"] == pytest.approx(tau, rel=1e-9)
    assert tau < CFD_DT  # Stokes: 2500 (6e-4)^2 / (18 x 2) = 2.5e-5 s
    _assert_stable(records["small-particles-implicit"])


def test_dense_bed_packed_at_start_is_stable(records):
    """4,000 beads packed at a solids fraction of 0.28 and settled dry before t = 0:
    every bead is in at the first step, the bed's cells hold at least the solids of a
    random loose packing (0.55, Onoda & Liniger), far above the asked 0.28, and the run
    stays within every limit."""
    rec = records["dense-bed"]
    _assert_stable(rec)
    assert rec["figures"]["n_particles"] == 4000
    checks = _checks(rec)
    assert checks["min_voidfraction_raw"]["value"] < 1 - 0.55 < 1 - 0.28
    # far from the well-mixed charge: 4000 beads in the liquid would leave eps ~ 0.98
    well_mixed = 1 - 4000 * math.pi * 0.002**3 / 6 / rec["figures"]["liquid_volume"]
    assert well_mixed > 0.97
    assert checks["max_courant"]["value"] <= 5.0


def test_the_thesis_tank_itself_is_stable_at_its_interval(records):
    """Not a scaled scene: the shipped thesis-550rpm numerics (45.7k cells, 1e-3 s = 50
    DEM steps, Courant limit 10) with its first insertion batch after the liquid start."""
    rec = records["thesis-tank"]
    _assert_stable(rec, tip=2 * math.pi * 550 / 60 * 0.5 * 0.103, h=0.251)
    f, checks = rec["figures"], _checks(rec)
    assert (f["cfd_dt"], f["dem_dt"], f["n_particles"]) == (1e-3, 2e-5, 6290)
    assert checks["max_courant"]["limit"] == 10.0
    assert 1.0 < checks["max_courant"]["value"] < 10.0  # the blade tips, from rest
