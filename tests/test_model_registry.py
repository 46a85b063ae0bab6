"""One registry of the model families (data/models.toml) for both languages: its names are
the solver's run-time selection tables, docs/models.md has a section for each, and a
model of the user's own library can be named in the case file."""

import re
from pathlib import Path

import pytest
import tomli_w

from stirtank_orchestrator.case.openfoam_files import library_entry, model_coeffs
from stirtank_orchestrator.case_model import SpecError, loads, registry
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.physics.drag import DRAG_LAWS

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "openfoam_solver" / "stirtankDemModels"
#: registry family -> the C++ base class whose selection table holds its models
TABLES = {"drag": "dragModel", "void_fraction": "voidFractionModel",
          "turbulent_drag": "turbulentDragCorrection"}


def _selection_table(base: str) -> set[str]:
    pattern = re.compile(rf"addToRunTimeSelectionTable\(\s*{base}\s*,\s*(\w+)\s*,")
    return {m.group(1) for f in MODELS.rglob("*.C") for m in pattern.finditer(f.read_text())}


@pytest.mark.parametrize("family", sorted(TABLES))
def test_the_registry_holds_exactly_the_solvers_selection_table(family):
    shipped = set(registry.names(family)) - {"none"}  # "none": no correction is built
    assert shipped == _selection_table(TABLES[family])


def test_every_model_has_its_section_in_the_docs_and_the_drag_laws_a_python_copy():
    doc = (ROOT / "docs" / "models.md").read_text()
    for family in registry.FAMILIES:
        for name in registry.names(family):
            assert f"\n### {name}\n" in doc, f"docs/models.md lacks {family} {name}"
    assert set(DRAG_LAWS) <= set(registry.names("drag"))  # a law without one: a warning


def test_the_case_files_hint_and_default_come_from_the_registry():
    from stirtank_orchestrator.case_model.model import Models

    drag = Models.model_fields["drag"]
    assert drag.default == registry.default("drag") == "SyamlalOBrien"
    assert drag.json_schema_extra["hint"] == (
        "SyamlalOBrien (default) | DiFelice | Gidaspow | a model of models.libraries")
    void = Models.model_fields["void_fraction"]
    assert void.default == "divided" and void.json_schema_extra["hint"] == registry.hint(
        "void_fraction")


def _case(**models):
    data = preset_data("settling")
    data["models"].update(models)
    return loads(tomli_w.dumps(data), "test")


def test_a_model_of_a_user_library_is_named_in_the_case_file():
    spec = _case(libraries=["userModels/lib/libscaledStokes.so"], drag="scaledStokes",
                 coefficients={"scaledStokes": {"factor": 2.0}})
    assert spec.models.drag == "scaledStokes"
    assert "scaledStokesCoeffs\n{\n    factor 2.0;\n}\n" in model_coeffs(spec)
    assert 'libs ("$FOAM_CASE/userModels/lib/libscaledStokes.so");' in \
        library_entry(spec.models.libraries)
    from stirtank_orchestrator.case.preflight import preflight

    _, warnings = preflight(spec, need_solver=False)
    assert any("has no Python estimate" in w for w in warnings)


def test_an_unknown_drag_law_without_a_library_is_refused_naming_the_registry():
    with pytest.raises(SpecError, match=r"models.drag = 'scaledStokes': unknown name; allowed:"
                                        r" SyamlalOBrien, DiFelice, Gidaspow"):
        _case(drag="scaledStokes")
    with pytest.raises(SpecError, match="C\\+\\+ identifiers"):
        _case(libraries=["lib.so"], coefficients={"bad name": {"k": 1.0}})
