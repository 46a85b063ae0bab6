"""The case file: thesis numbers derived from the geometry, and every refusal named."""

import math

import pytest

from stirtank_orchestrator.case_model import SpecError, dumps, from_preset, loads, plan
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.case_model.presets import preset_data, preset_names

THESIS_PARTICLES = 62_904
PARTICLE_TOLERANCE = 0.02  # the issue's +-2 %: the thesis's own volume is not stated


def test_thesis_omega_is_2pi_550_over_60():
    p = plan(from_preset("thesis-550rpm"))
    assert p.omega == pytest.approx(2 * math.pi * 550 / 60, rel=1e-12)
    assert round(p.omega, 2) == 57.60


def test_thesis_particle_count_from_5wt_and_liquid_volume_within_2pct():
    data = preset_data("thesis-550rpm")
    data["particles"] = {"weight_fraction": 0.05}
    p = plan(validate(data))
    v_one = math.pi * 0.002**3 / 6
    expected = 0.05 * 998.2 * p.liquid_volume / (2500 * 0.95) / v_one
    assert p.n_particles == round(expected)
    assert abs(p.n_particles / THESIS_PARTICLES - 1) < PARTICLE_TOLERANCE
    assert p.weight_fraction == pytest.approx(0.05, rel=1e-4)
    assert p.x_t == pytest.approx(p.n_particles * v_one / p.liquid_volume)


def test_thesis_preset_carries_the_thesis_charge():
    """The preset is the thesis's 62,904 beads; in this geometry's liquid that is within
    2 % of 5 wt%, and X_t is computed from the beads actually there."""
    p = plan(from_preset("thesis-550rpm"))
    v_one = math.pi * 0.002**3 / 6
    assert p.n_particles == THESIS_PARTICLES
    assert abs(p.weight_fraction / 0.05 - 1) < PARTICLE_TOLERANCE
    assert p.x_t == pytest.approx(THESIS_PARTICLES * v_one / p.liquid_volume)


def test_thesis_time_steps_and_ratio():
    p = plan(from_preset("thesis-550rpm"))
    assert p.dem_dt == 2e-5 and p.cfd_dt == 1e-3 and p.dem_steps_per_cfd == pytest.approx(50)




@pytest.mark.parametrize("name", preset_names())
def test_every_preset_writes_a_commented_file_that_reads_back_the_same(name):
    spec = from_preset(name)
    text = dumps(spec, name)
    assert loads(text) == spec
    assert "# tank diameter T [m]" in text


def test_units_in_strings_are_converted():
    spec = loads('[tank]\ndiameter = "251 mm"\n[impeller]\nrpm = "550 rpm"\n')
    assert spec.tank.diameter == pytest.approx(0.251)
    assert plan(spec).omega == pytest.approx(57.5958653, rel=1e-8)


REFUSALS = [
    ("[tank]\ndiameter = -0.2\n", "tank.diameter", "(0, 20] m"),
    ("[tank]\ndiameter = 0\n", "tank.diameter", "(0, 20] m"),
    ("[tank]\ndiamter = 0.25\n", "tank.diamter", "unknown key"),
    ("[tankk]\ndiameter = 0.25\n", "tankk", "unknown key"),
    ('[tank]\ndiameter = "25 s"\n', "tank.diameter", "wrong unit"),
    ('[tank]\ndiameter = "25 furlong"\n', "tank.diameter", "unknown unit"),
    ("[impeller]\ndiameter = 0.3\n", "impeller.diameter", "wider than the tank"),
    ("[impeller]\ndiameter = 0.2\n", "impeller.diameter", "overlap the baffles"),
    ("[impeller]\nclearance = 0.3\n", "impeller.clearance", "outside the liquid"),
    ("[mrf]\nradius = 0.11\n", "mrf.radius", "clear of the baffles"),
    ("[particles]\nweight_fraction = 1.2\n", "particles.weight_fraction", "(0, 1)"),
    ("[particles]\nvolume_fraction = 0\n", "particles.volume_fraction", "(0, 1)"),
    ("[particles]\nweight_fraction = 0.05\ncount = 10\n", "particles", "exactly one"),
    ("[models]\nvoidfraction_min = 1.0\n", "models.voidfraction_min", "(0, 1)"),
    ("[models]\ndrag = \"Stokes\"\n", "models.drag", "unknown name"),
    ("[models]\nturbulence = \"kOmega\"\n", "models.turbulence", "unknown name"),
    ("[models]\nbuoyancy = true\n", "models.buoyancy", "exclude"),
    ("[numerics]\ncfd_dt = 1e-4\n", "numerics.cfd_dt", "[10, 1000]"),
    ("[numerics]\ncfd_dt = 0.5\n", "numerics.cfd_dt", "[10, 1000]"),
    ("[numerics]\ndem_dt = 1e-4\ncfd_dt = 1e-2\n", "numerics.dem_dt", "Rayleigh"),
    ("[schedule]\nend_time = 0.5\n", "schedule.insertion_duration", "ends after the run"),
    ("[ert]\nplanes = [0.045, 0.3]\n", "ert.planes", "leaves the liquid"),
    ("[baffles]\nwidth = 0.2\n", "baffles.width", "reach the tank axis"),
    ("[particles]\ndiameter = -0.002\n", "particles.diameter", "(0, 0.1] m"),
    ("[impeller]\nrpm = 0\n", "impeller.rpm", "(0, 20000] rpm"),
    ("[baffles]\ncount = -1\n", "baffles.count", "[0, 16]"),
    ("[numerics]\nmesh_size = 0\n", "numerics.mesh_size", "(0, inf) m"),
    ("[mrf]\nheight = -0.01\n", "mrf.height", "(0, inf) m"),
    ('[models]\nvoid_fraction = "gauss"\n', "models.void_fraction", "unknown name"),
    ('[numerics]\nmesher = "cfmesh"\n', "numerics.mesher", "unknown name"),
    ("[schedule]\ninitial_bed_fraction = 0.5\n", "schedule.initial_bed_fraction", "[0, 0.3]"),
    ("[impeller]\nblade_width = 0.2\n", "impeller.blade_width", "<= D/2"),
    ("[impeller]\nblade_thickness = 0.03\n", "impeller.blade_thickness", "< blade_width"),
    ("[numerics]\ncfd_dt = 0.1\ndem_dt = 1e-5\n", "numerics.cfd_dt", "outside the range"),
    ("[schedule]\ninsertion_start = 20.0\n", "schedule.insertion_start", "< end_time"),
    ("[impeller]\nrpm = nan\n", "impeller.rpm", "finite number"),
    ("[impeller]\nrpm = inf\n", "impeller.rpm", "finite number"),
    ("[tank]\ndiameter = -inf\n", "tank.diameter", "finite number"),
    ("[particles]\nweight_fraction = 0.6\n", "particles.weight_fraction", "X_t < 0.55"),
    ("[particles]\ncount = 40000000\n", "particles.count", "X_t < 0.55"),
    ("[particles]\nvolume_fraction = 0.7\n", "particles.volume_fraction", "< 0.55"),
    ("[numerics]\nfinal_p_rel_tol = 0.5\n", "numerics.final_p_rel_tol", "[0, 0.1]"),
    ("[numerics]\nfinal_u_rel_tol = -1e-3\n", "numerics.final_u_rel_tol", "[0, 0.1]"),
]

#: a value that breaks a rule other keys are measured by: only the key set is blamed
CASCADES = [
    ("[impeller]\nblade_width = 0.2\n", "impeller.blade_width"),
    ("[impeller]\nblade_thickness = 0.03\n", "impeller.blade_thickness"),
    ("[baffles]\nwidth = 0.2\n", "baffles.width"),
    ("[schedule]\ninsertion_start = 20.0\n", "schedule.insertion_start"),
    ("[particles]\nweight_fraction = 0.6\n", "particles.weight_fraction"),
]


@pytest.mark.parametrize(("text", "path", "words"), REFUSALS)
def test_bad_input_is_refused_with_key_path_value_range_and_hint(text, path, words):
    with pytest.raises(SpecError) as err:
        loads(text)
    issues = [i for i in err.value.issues if i.path == path]
    assert issues, f"no issue at {path}: {err.value}"
    message = str(err.value)
    assert f"{path} = " in message and words in message
    assert all(i.allowed or "hint" in i.problem for i in issues)


@pytest.mark.parametrize(("text", "path"), CASCADES)
def test_a_bad_value_is_blamed_on_its_own_key_only(text, path):
    with pytest.raises(SpecError) as err:
        loads(text)
    assert [i.path for i in err.value.issues] == [path], str(err.value)


def test_whole_but_too_large_ratio_is_not_called_fractional():
    """10000 DEM steps per CFD step is whole: the refusal is the range, with cfd_dt's
    own limits at this dem_dt (10 and 1000 steps of 1e-5 s)."""
    with pytest.raises(SpecError) as err:
        loads("[numerics]\ncfd_dt = 0.1\ndem_dt = 1e-5\n")
    (issue,) = [i for i in err.value.issues if i.path == "numerics.cfd_dt"]
    assert "whole number of DEM steps" not in issue.problem
    assert "[0.0001, 0.01] s" in issue.allowed


def test_weight_fraction_limit_is_x_t_limit_in_mass_terms():
    """X_t = (w/rho_p) / ((1-w)/rho_f) < 0.55 gives w < 0.55 rho_p / (rho_f + 0.55 rho_p):
    0.5794 for glass in water."""
    with pytest.raises(SpecError) as err:
        loads("[particles]\nweight_fraction = 0.6\n")
    w_max = 0.55 * 2500 / (998.2 + 0.55 * 2500)
    assert f"< {w_max:.3g}" in err.value.issues[0].allowed


def test_rayleigh_fraction_sets_the_dem_step():
    spec = loads("[numerics]\ndem_dt_rayleigh_fraction = 0.2\ncfd_dt = 1e-3\n")
    p = plan(spec)
    assert p.rayleigh_dt == pytest.approx(8.5614e-5, rel=1e-4)
    assert p.dem_dt <= 0.2 * p.rayleigh_dt < p.dem_dt * (1 + 1 / p.dem_steps_per_cfd) * 1.01
    assert p.dem_steps_per_cfd == pytest.approx(round(p.dem_steps_per_cfd))


def test_hindered_settling_preset_is_a_suspension_at_eps_0_9():
    spec = from_preset("hindered-settling")
    p = plan(spec)
    column = math.pi * 0.018**2 * 0.24  # unbaffled, unstirred: the whole cylinder is liquid
    assert p.liquid_volume == pytest.approx(column, rel=1e-12)
    assert p.n_particles == round(0.1 * column / (math.pi * 0.002**3 / 6)) == 5832
    assert 1 - p.x_t == pytest.approx(0.9, abs=1e-4)
    assert spec.impeller is None and spec.baffles.count == 0
    # the insertion band spans the column: a uniform suspension, as in the verify scene
    assert spec.schedule.insertion_depth >= 0.9 * spec.tank.liquid_height
    assert spec.numerics.mesh_size >= 6 * spec.particles.diameter  # thesis Eq. 25 on tets


def test_the_pinelli_variants_differ_from_the_thesis_preset_only_in_their_forces():
    """A variant restates only what differs: the whole case but the models section is the
    thesis preset's, and the one with virtual mass takes the implicit form the pre-flight
    asks for beside a turbulent drag."""
    base = from_preset("thesis-550rpm").model_dump()
    assert base["models"]["virtual_mass"] and base["models"]["turbulent_drag"] == "none"
    assert base["models"]["virtual_mass_form"] == "explicit"
    for name, models in {
        "thesis-550rpm-pinelli": {"turbulent_drag": "Pinelli", "virtual_mass": False},
        "thesis-550rpm-pinelli-vm": {"turbulent_drag": "Pinelli",
                                     "virtual_mass_form": "implicit"},
    }.items():
        variant = from_preset(name).model_dump()
        assert variant["name"] == name
        changed = {k: v for k, v in variant["models"].items() if base["models"][k] != v}
        assert changed == models
        for section in base:
            if section not in ("name", "models"):
                assert variant[section] == base[section], section
