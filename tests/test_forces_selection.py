"""Force selection: only the chosen models reach the solver; refusals name the reason."""

import pytest

from stirtank_orchestrator.case.openfoam_files import force_models, model_coeffs
from stirtank_orchestrator.case.preflight import preflight
from stirtank_orchestrator.case_model import from_preset
from stirtank_orchestrator.liggghts.scripts import force_fix_options
from stirtank_orchestrator.runner.local import ToolError
from stirtank_orchestrator.verify import saffman


def _with_models(**models):
    s = from_preset("thesis-550rpm")
    return s.model_copy(update={"models": s.models.model_copy(update=models)})


def test_thesis_preset_forces_are_written_and_no_spin_exchange():
    s = from_preset("thesis-550rpm")
    assert force_models(s) == ["pressureGradient", "virtualMass", "Saffman"]
    assert model_coeffs(s) == "spinCoupling        false;\n"
    assert force_fix_options(False, False) == ""
    issues, _ = preflight(s, need_solver=False)
    assert not [i for i in issues if i.path.startswith("models.")]


def test_magnus_form_and_spin_switch_reach_the_solver_and_liggghts():
    s = _with_models(magnus=True, spin_coupling=True, magnus_form="thesis")
    assert force_models(s)[-1] == "Magnus"
    text = model_coeffs(s)
    assert "spinCoupling        true;" in text and "form            thesis;" in text
    assert "ownSpin" in model_coeffs(_with_models(magnus=True, spin_coupling=True))
    assert force_fix_options(True, True) == "/implicit transfer_torque yes"


def test_magnus_without_spin_coupling_is_refused_with_the_reason():
    issues, _ = preflight(_with_models(magnus=True, spin_coupling=False), need_solver=False)
    (issue,) = [i for i in issues if i.path == "models.magnus"]
    assert "spin" in issue.problem and "models.spin_coupling" in issue.allowed


@pytest.mark.solver
def test_solver_lists_the_valid_force_models_for_an_unknown_name(tmp_path):
    with pytest.raises(ToolError) as err:
        saffman.run_frozen_in_shear(tmp_path, saffman.DEFAULTS,
                                    [saffman.Frozen((2, 2, 2), (0.0, 0.0, 0.0))], "Lift")
    text = str(err.value) + (tmp_path / "log.stirtankDemFoam").read_text()
    assert "Unknown force model Lift" in text
    for name in ("Basset", "Magnus", "Saffman", "virtualMass", "pressureGradient"):
        assert name in text


@pytest.mark.solver
def test_solver_refuses_magnus_without_spin_coupling(tmp_path):
    with pytest.raises(ToolError):
        saffman.run_frozen_in_shear(tmp_path, saffman.DEFAULTS,
                                    [saffman.Frozen((2, 2, 2), (0.0, 0.0, 0.0))], "Magnus")
    assert "spinCoupling is off" in (tmp_path / "log.stirtankDemFoam").read_text()


def test_unknown_force_key_and_form_list_the_valid_ones():
    from stirtank_orchestrator.case_model import SpecError, loads

    with pytest.raises(SpecError) as err:
        loads("[models]\nlift = true\n")
    for key in ("basset", "magnus", "magnus_form", "saffman", "spin_coupling",
                "virtual_mass"):
        assert f"'{key}'" in str(err.value)
    with pytest.raises(SpecError) as err:
        loads('[models]\nmagnus_form = "spin"\n')
    assert "'thesis' or 'own_spin'" in str(err.value)


def test_spin_coupling_with_implicit_particle_drag_is_refused():
    spec = _with_models(spin_coupling=True, implicit_particle_drag=True)
    issues, _ = preflight(spec, need_solver=False)
    (issue,) = [i for i in issues if i.path == "models.spin_coupling"]
    assert "torque" in issue.problem and "implicit_particle_drag = false" in issue.hint


@pytest.mark.solver
def test_solver_refuses_spin_coupling_with_implicit_particle_drag(tmp_path):
    p = saffman.DEFAULTS.with_overrides({"implicit_particle_drag": "true"})
    with pytest.raises(ToolError):
        saffman.run_frozen_in_shear(tmp_path, p, [saffman.Frozen((2, 2, 2), (0.0, 0.0, 0.0))],
                                    "", spin=True)
    assert "does not apply the pushed torque" in (tmp_path / "log.stirtankDemFoam").read_text()
