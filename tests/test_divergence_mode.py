"""The cause of a divergence, read from the coupling log (``physics.alternation``).

Checks from the definitions: a total force that flips sign every step and grows as
g^n is found from its first flipping step with g itself; a healthy log (the beads'
weight carried by the liquid, with noise) and a decaying alternation are not; a diverged
run's diagnosis names the explicit virtual mass and its cure, not the Courant check's
"reduce deltaT", and is written back into divergence.json once.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from stirtank_orchestrator.case_model import dumps, from_preset
from stirtank_orchestrator.physics.alternation import (
    MIN_FLIPS,
    alternating_growth,
    explain,
    model_growth,
)
from stirtank_orchestrator.runner.local import DivergenceError, divergence_error

DT = 1e-3
WEIGHT = 6.46  # N: 62,904 glass beads of 2 mm in water, less their buoyancy


def _rows(forces: np.ndarray, eps: float = 0.3) -> list[dict[str, float]]:
    return [{"time": (i + 1) * DT, "sumFx": f[0], "sumFy": f[1], "sumFz": f[2],
             "minVoidfractionRaw": eps} for i, f in enumerate(forces)]


def _healthy(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.array([0.0, 0.0, WEIGHT]) + rng.normal(0.0, 1.0, (n, 3))


def _alternating(n: int, g: float, a0: float = 2.0) -> np.ndarray:
    return np.array([[0.3, 1.0, -0.2]]) * (a0 * (-g) ** np.arange(n))[:, None]


@pytest.mark.parametrize("g", [1.05, 1.18, 2.0])
def test_a_growing_alternation_is_found_from_its_first_step_with_its_factor(g):
    n = 30
    rows = _rows(np.vstack([_healthy(200), _alternating(n, g, a0=40.0)]))
    mode = alternating_growth(rows)
    assert mode is not None
    # the first alternating row flips against the last healthy one (its force is
    # 40 N against ~6.5 N): the mode starts at that healthy row
    assert mode["start_time"] == pytest.approx(200 * DT)
    assert mode["steps"] == n
    # the median step ratio: n - 1 of the n ratios are g to round-off, the first one is
    # 40 |e| / |F_200| (the healthy start), so the median is g
    assert mode["growth_per_step"] == pytest.approx(g, rel=1e-12)

def test_a_pure_alternation_gives_its_factor_to_round_off():
    rows = _rows(_alternating(25, 1.17))
    mode = alternating_growth(rows)
    assert mode is not None and mode["start_time"] == pytest.approx(DT)
    # every ratio is (a0 g^(k+1)) / (a0 g^k): g to a few ulps
    assert mode["growth_per_step"] == pytest.approx(1.17, rel=1e-12)


def test_a_healthy_log_a_decaying_or_a_short_alternation_is_no_mode():
    assert alternating_growth(_rows(_healthy(500))) is None
    assert alternating_growth(_rows(np.vstack([_healthy(50), _alternating(40, 0.8)]))) is None
    short = np.vstack([_healthy(50), _alternating(MIN_FLIPS - 1, 1.5, a0=40.0)])
    assert alternating_growth(_rows(short)) is None


def test_a_settled_beds_flipping_but_bounded_force_is_no_mode():
    # a bed at rest on the bottom: the liquid carries none of its weight, the total is
    # noise around zero and flips on most steps; it does not rise tenfold
    rng = np.random.default_rng(3)
    bounded = _alternating(60, 1.0, a0=0.3) * rng.uniform(0.5, 2.0, (60, 1))
    assert alternating_growth(_rows(bounded)) is None


def test_the_recorded_2a_divergence_is_the_explicit_virtual_mass_lag():
    """The thesis tank's own case: the coupling log's tail of Table 8's 2A on the explicit
    form (validation/thesis-table8/diverged/2A-explicit.json)."""
    record = Path(__file__).parents[1] / "validation" / "thesis-table8" / "diverged" / \
        "2A-explicit.json"
    rows = json.loads(record.read_text())["coupling_log_tail"]
    mode = explain(rows, {"virtual_mass": True, "virtual_mass_form": "explicit"}, 1e-3)
    assert mode is not None and mode["mechanism"] == "explicit virtual mass"
    assert mode["start_time"] == pytest.approx(7.322)
    # inside the one-cell model's range at its packing, and near the lag alone:
    # Cvm alpha / eps = 0.5 x 0.7 / 0.3 = 1.167 (the drag and the beads' own lag move it)
    lo, hi = mode["model_growth_per_step"]
    assert lo < mode["growth_per_step"] < hi
    assert mode["growth_per_step"] == pytest.approx(0.5 * 0.7 / 0.3, rel=0.05)


DIVERGED = Path(__file__).parents[1] / "validation" / "thesis-table8" / "diverged"
BASE_MODELS = {"virtual_mass": True, "virtual_mass_form": "explicit",
               "implicit_particle_drag": True, "basset": False}


def test_the_recorded_2d_divergence_is_the_virtual_mass_and_the_explicit_drag():
    """2D (explicit particle drag, 5e-4 s coupling) on the explicit virtual mass grew
    x 2.13 a step: beyond the one-cell range of the virtual mass alone (its drag held
    implicit), inside the range with the drag held over the step, as 2D ran."""
    rows = json.loads((DIVERGED / "2D-explicit.json").read_text())["coupling_log_tail"]
    models = {**BASE_MODELS, "implicit_particle_drag": False}
    mode = explain(rows, models, 5e-4)
    assert mode is not None
    assert mode["mechanism"] == "explicit virtual mass and explicit particle drag"
    lo, hi = mode["model_growth_per_step"]
    assert lo < mode["growth_per_step"] < hi
    assert "Table 8's 2D" in mode["advice"] and "virtual_mass_form = 'implicit'" in \
        mode["advice"]
    # read as if the drag were implicit: the virtual mass alone, whose range it exceeds
    alone = explain(rows, BASE_MODELS, 5e-4)
    assert alone["mechanism"] == "explicit virtual mass"
    assert alone["growth_per_step"] > alone["model_growth_per_step"][1]


def test_the_recorded_2e_divergence_names_the_basset_force_beside_the_virtual_mass():
    rows = json.loads((DIVERGED / "2E-explicit.json").read_text())["coupling_log_tail"]
    mode = explain(rows, {**BASE_MODELS, "basset": True}, DT)
    assert mode is not None
    assert mode["mechanism"] == "explicit virtual mass and Basset history force"
    lo, hi = mode["model_growth_per_step"]
    assert lo <= mode["growth_per_step"] * (1 + 1e-3) and mode["growth_per_step"] < hi
    # the advice's "a third": over one step the history integral of a jump in slip dw is
    # about 2 dw / sqrt(dt), so F = cB 2 dw / sqrt(dt) with cB = 3/2 d^2 sqrt(pi rho mu),
    # an added mass 3 d^2 sqrt(pi rho mu dt) against the virtual mass's 0.5 rho pi d^3 / 6
    d, rho, mu = 2e-3, 1000.0, 1e-3
    ratio = 3 * d**2 * np.sqrt(np.pi * rho * mu * DT) / (0.5 * rho * np.pi * d**3 / 6)
    assert ratio == pytest.approx(1 / 3, abs=0.03)


@pytest.mark.parametrize(("change", "case"), [
    ({}, None), ({"pressure_gradient": False}, "2A"), ({"basset": True}, "2E"),
    ({"implicit_particle_drag": False}, "2D"),
    ({"basset": True, "virtual_mass_form": "implicit"}, None)])
def test_preflight_warns_of_each_set_up_whose_explicit_virtual_mass_diverged(change, case):
    from stirtank_orchestrator.case.preflight import virtual_mass_warnings

    spec = from_preset("thesis-550rpm")
    spec = spec.model_copy(update={"models": spec.models.model_copy(update=change)})
    warned = virtual_mass_warnings(spec)
    if case is None:
        assert warned == []
    else:
        assert len(warned) == 1 and f"Table 8's {case} diverged" in warned[0]
        assert "'implicit' is the same force" in warned[0]


def test_the_one_cell_model_grows_at_every_drag_time_in_a_packed_cell():
    lo, hi = model_growth(0.3, DT)
    assert 1.0 < lo <= hi
    # with no drag the explicit root is Cvm (alpha / eps + rho_f / rho_p) by hand
    # (tests/test_coupling_modes.py); the drag times quoted only damp it
    assert hi <= 0.5 * (0.7 / 0.3 + 1000.0 / 2500.0) + 1e-9


def test_the_explanation_follows_the_case_models():
    rows = _rows(np.vstack([_healthy(100), _alternating(30, 1.18, a0=40.0)]))
    vm = explain(rows, {"virtual_mass": True, "virtual_mass_form": "explicit",
                        "implicit_particle_drag": True}, DT)
    assert vm is not None and vm["mechanism"] == "explicit virtual mass"
    assert "virtual_mass_form = 'implicit'" in vm["advice"]
    assert "does not cure it" in vm["advice"] and vm["min_void_fraction_raw"] == 0.3
    drag = explain(rows, {"virtual_mass": True, "virtual_mass_form": "implicit",
                          "implicit_particle_drag": False}, DT)
    assert drag is not None and drag["mechanism"] == "explicit particle drag"
    assert explain(_rows(_healthy(300)), {"virtual_mass": True}, DT) is None


def test_a_diverged_runs_error_names_the_mode_and_divergence_json_keeps_it(tmp_path):
    case = tmp_path / "case"
    (case / "postProcessing").mkdir(parents=True)
    spec = from_preset("thesis-550rpm")  # explicit virtual mass, implicit drag
    assert spec.models.virtual_mass and spec.models.virtual_mass_form == "explicit"
    (case / "case.toml").write_text(dumps(spec))
    rows = _rows(np.vstack([_healthy(100), _alternating(30, 1.18, a0=40.0)]))
    names = ["time", "sumFx", "sumFy", "sumFz", "minVoidfractionRaw"]
    (case / "postProcessing" / "coupling.dat").write_text(
        "# " + " ".join(names) + "\n" +
        "".join(" ".join(repr(float(r[k])) for k in names) + "\n" for r in rows))
    trip = {"criterion": "courant", "value": 13.9, "limit": 10, "time": 0.13,
            "last_good_time": 0.129, "advice": "reduce deltaT"}
    (case / "divergence.json").write_text(json.dumps(trip))
    # checkpoints before and after the mode's start (t = 0.1 s, the last healthy row)
    (case / "DEM" / "restart").mkdir(parents=True)
    for name in ("0.05", "0.08", "0.12"):
        (case / "DEM" / "restart" / f"liggghts.restart.{name}").write_bytes(b"restart")
    err = divergence_error(case, "stirtankDemFoam")
    assert isinstance(err, DivergenceError)
    text = str(err)
    assert text.index("explicit virtual mass") < text.index("reduce deltaT")
    saved = json.loads((case / "divergence.json").read_text())
    assert saved["mode"]["mechanism"] == "explicit virtual mass"
    assert saved["mode"]["checkpoint_before"] == 0.08
    assert "the last checkpoint before the mode began is t = 0.08 s" in text
    assert {k: saved[k] for k in trip} == trip  # the solver's own figures kept
    again = str(divergence_error(case, "stirtankDemFoam"))
    assert again == text and again.count("explicit virtual mass") == 1


def test_without_a_coupling_log_the_checks_advice_stands(tmp_path):
    trip = {"criterion": "courant", "value": 13.9, "limit": 10, "time": 0.13,
            "last_good_time": 0.129, "advice": "reduce deltaT"}
    (tmp_path / "divergence.json").write_text(json.dumps(trip))
    err = divergence_error(tmp_path, "simpleFoam")
    assert err is not None and str(err).endswith("reduce deltaT")
    assert "mode" not in json.loads((tmp_path / "divergence.json").read_text())


def test_a_lost_diagnosis_is_read_from_the_coupling_log(tmp_path):
    """3D's solver stopped with status 3 and no divergence.json (a rank's abort beat the
    master's write): the error still names the mode, and divergence.json is written."""
    case = tmp_path / "case"
    (case / "postProcessing").mkdir(parents=True)
    (case / "case.toml").write_text(dumps(from_preset("thesis-550rpm")))
    rows = _rows(np.vstack([_healthy(100), _alternating(30, 1.18, a0=40.0)]))
    names = ["time", "sumFx", "sumFy", "sumFz", "minVoidfractionRaw"]
    (case / "postProcessing" / "coupling.dat").write_text(
        "# " + " ".join(names) + "\n" +
        "".join(" ".join(repr(float(r[k])) for k in names) + "\n" for r in rows))
    # without the diverged status (a run that ended well) the log is not read
    assert divergence_error(case, "stirtankDemFoam", 0) is None
    assert not (case / "divergence.json").exists()
    err = divergence_error(case, "stirtankDemFoam", 3)
    assert isinstance(err, DivergenceError)
    assert "left no diagnosis" in str(err) and "explicit virtual mass" in str(err)
    saved = json.loads((case / "divergence.json").read_text())
    assert saved["criterion"] == "unknown" and saved["mode"]["steps"] == 30
    # a healthy log with no diagnosis is no divergence: the caller's own error stands
    (case / "divergence.json").unlink()
    (case / "postProcessing" / "coupling.dat").write_text(
        "# " + " ".join(names) + "\n" + "".join(
            " ".join(repr(float(r[k])) for k in names) + "\n" for r in _rows(_healthy(50))))
    assert divergence_error(case, "stirtankDemFoam", 3) is None
    assert not (case / "divergence.json").exists()


def test_the_recorded_3d_divergence_is_the_explicit_virtual_mass_late_in_the_run():
    """3D (rolling friction 0.5) held 2.7 s on the explicit form, then packed a cell to
    the bound and went the way 2A did, slower: inside the model's range there."""
    rows = json.loads((DIVERGED / "3D-explicit.json").read_text())["coupling_log_tail"]
    mode = explain(rows, BASE_MODELS, DT)
    assert mode is not None and mode["mechanism"] == "explicit virtual mass"
    assert mode["start_time"] == pytest.approx(9.823) and mode["min_void_fraction_raw"] == 0.3
    lo, hi = mode["model_growth_per_step"]
    assert lo < mode["growth_per_step"] < hi
