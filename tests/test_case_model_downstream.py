"""Post, the report and the benchmark read the case as the validated model (``spec.load``,
``spec.plan``), and every file name comes from ``contracts.py``.

The bug this guards: a case that gives its DEM step as ``numerics.dem_dt_rayleigh_fraction``
(no ``numerics.dem_dt``) had its dump times computed with 2e-5 s, because post read the
TOML raw and guessed keys. The expected times below come from the definition of the plan's
step: cfd_dt / ceil(cfd_dt / (fraction × Rayleigh step)).
"""

from __future__ import annotations

import ast
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from dump_files import H, R, write_dump

import stirtank_orchestrator
from stirtank_orchestrator import contracts
from stirtank_orchestrator.case_model import load, plan
from stirtank_orchestrator.ert.post import (
    DEFAULT_DEM_DT,
    PostOptions,
    post_process,
    summary_text,
    write_outputs,
)

STEPS = (1000, 2000, 3000, 4000)
FRACTION = 0.3
RAYLEIGH_CASE = f'name = "rf"\n[numerics]\ndem_dt_rayleigh_fraction = {FRACTION}\n'
OPTS = PostOptions(virtual_ert=False, n_window=2)
PACKAGE = Path(stirtank_orchestrator.__file__).resolve().parent


def make_case(folder: Path, case: str | None, n: int = 300) -> Path:
    """A case folder with ``case`` as its case file and four dumps of suspended beads."""
    dem = folder / "DEM" / "post"
    dem.mkdir(parents=True)
    rng = np.random.default_rng(7)
    for step in STEPS:
        r = (R - 0.001) * np.sqrt(rng.random(n))
        th = 2 * np.pi * rng.random(n)
        z = 0.001 + (H - 0.002) * rng.random(n)
        write_dump(dem / f"dump{step}.liggghts", step,
              np.column_stack([r * np.cos(th), r * np.sin(th), z]))
    if case is not None:
        (folder / contracts.CASE_FILE).write_text(case)
    return folder


def test_rayleigh_fraction_case_times_are_timestep_times_the_plans_step(tmp_path):
    run = make_case(tmp_path, RAYLEIGH_CASE)
    spec = load(run)
    assert spec.numerics.dem_dt is None and spec.numerics.dem_dt_rayleigh_fraction == FRACTION
    pl = plan(spec)
    cfd = spec.numerics.cfd_dt
    by_definition = cfd / math.ceil(cfd / (FRACTION * pl.rayleigh_dt))
    assert pl.dem_dt == pytest.approx(by_definition, rel=1e-15)
    assert not math.isclose(pl.dem_dt, DEFAULT_DEM_DT, rel_tol=1e-3)  # the test bites

    res = post_process(run, OPTS, comm=None)
    np.testing.assert_array_equal(res["frames"]["timestep"], STEPS)
    np.testing.assert_array_equal(res["frames"]["time"], np.array(STEPS) * pl.dem_dt)
    assert not np.allclose(res["frames"]["time"], np.array(STEPS) * DEFAULT_DEM_DT)
    assert res["dem_dt"]["value"] == pl.dem_dt and "plan" in res["dem_dt"]["source"]
    assert res["steady_state"]["t_end"] == pytest.approx(STEPS[-1] * pl.dem_dt, rel=1e-15)
    assert res["case"]["validated"] and "note" not in res["case"]
    assert res["case"]["rpm"] == 550 and res["experiment"]["rpm"] == 550


def test_options_the_case_contradicts_are_refused_and_win_where_it_says_nothing(tmp_path):
    from stirtank_orchestrator.exit_status import BadInput

    run = make_case(tmp_path / "a", RAYLEIGH_CASE + "[impeller]\nrpm = 450\n")
    res = post_process(run, OPTS, comm=None)
    assert res["case"]["rpm"] == 450 and "experiment" not in res  # no ERT data at 450 RPM
    with pytest.raises(BadInput, match="--rpm = 550: the run turned at 450 RPM"):
        post_process(run, PostOptions(virtual_ert=False, n_window=2, rpm=550), comm=None)
    with pytest.raises(BadInput, match="--dt = 1e-05: the run's DEM step is"):
        post_process(run, PostOptions(virtual_ert=False, n_window=2, dem_dt=1e-5), comm=None)
    bare = make_case(tmp_path / "b", None)  # no case file: the options are all there is
    res = post_process(bare, PostOptions(virtual_ert=False, n_window=2, dem_dt=1e-5,
                                         rpm=550), comm=None)
    np.testing.assert_array_equal(res["frames"]["time"], np.array(STEPS) * 1e-5)
    assert res["dem_dt"]["source"] == "given (--dt)"
    assert res["experiment"]["rpm"] == 550 and res["case"]["rpm_source"] == "given (--rpm)"


def test_case_file_layout_is_the_validated_one_units_and_all(tmp_path):
    run = make_case(tmp_path, 'name = "mm"\n[tank]\ndiameter = "251 mm"\n'
                              "[ert]\nrings = 4\nplanes = [0.18, 0.06]\n")
    res = post_process(run, OPTS, comm=None)
    assert res["layout"]["tank_radius"] == pytest.approx(0.1255, rel=1e-15)
    assert res["layout"]["planes"] == [0.06, 0.18] and res["layout"]["rings"] == 4
    assert res["frames"]["X"].shape == (len(STEPS), 2, 4)


def test_without_a_case_file_post_falls_back_and_says_why(tmp_path):
    run = make_case(tmp_path, None)
    res = post_process(run, OPTS, comm=None)
    np.testing.assert_array_equal(res["frames"]["time"], np.array(STEPS) * DEFAULT_DEM_DT)
    assert not res["case"]["validated"]
    assert res["case"]["note"].startswith(f"no {contracts.CASE_FILE}")
    assert "2e-05 s" in res["case"]["note"]
    assert res["case"]["note"] in summary_text(res)


def test_a_refused_case_file_falls_back_with_its_refusal_named(tmp_path):
    """The guessed keys of old (``[dem] dt``) are not read: the case is refused, times use
    the default (or plan.json's step when the case was written) and the note says so."""
    run = make_case(tmp_path, 'name = "old"\n[dem]\ndt = 1e-5\n')
    res = post_process(run, OPTS, comm=None)
    np.testing.assert_array_equal(res["frames"]["time"], np.array(STEPS) * DEFAULT_DEM_DT)
    note = res["case"]["note"]
    assert note.startswith(f"{contracts.CASE_FILE} refused: ") and "dem" in note
    assert "times use default" in note
    (run / contracts.PLAN_FILE).write_text(json.dumps({"dem_dt": 3e-5, "cells": 10}))
    res = post_process(run, OPTS, comm=None)
    np.testing.assert_array_equal(res["frames"]["time"], np.array(STEPS) * 3e-5)
    assert contracts.PLAN_FILE in res["dem_dt"]["source"]
    write_outputs(run, res)
    assert note.split(";")[0] in (run / contracts.SUMMARY_FILE).read_text()


def test_a_refused_case_whose_ert_layout_cannot_be_read_is_refused(tmp_path):
    run = make_case(tmp_path, 'name = "x"\n[ert]\nrings = 1\n')
    with pytest.raises(ValueError, match=r"ert\.rings.*\n.*places the ERT planes"):
        post_process(run, OPTS, comm=None)


def test_report_case_is_the_validated_model_and_raw_only_when_refused(tmp_path):
    from stirtank_orchestrator.report.inputs import load_run
    from stirtank_orchestrator.report.render3d import _tank

    run = make_case(tmp_path / "good", RAYLEIGH_CASE + '[tank]\nliquid_height = "250 mm"\n')
    data = load_run(run, post=True)
    assert data.case["numerics"]["dem_dt_rayleigh_fraction"] == FRACTION
    assert "dem_dt" not in data.case["numerics"]  # not set: not shown as a value
    assert data.value("impeller.rpm") == 550.0  # the model's default, filled in
    assert data.case["tank"]["liquid_height"] == pytest.approx(0.25, rel=1e-15)
    assert not any("refused" in p for p in data.problems)
    steps = data.results["frames"]["timestep"]
    np.testing.assert_array_equal(data.results["frames"]["time"],
                                  steps * plan(load(run)).dem_dt)
    assert _tank(run) == [pytest.approx(0.1255), pytest.approx(0.25)]

    bad = make_case(tmp_path / "bad", 'name = "old"\n[dem]\ndt = 1e-5\n')
    data = load_run(bad)
    assert data.case == {"name": "old", "dem": {"dt": 1e-5}}
    assert any(p.startswith(f"{bad / contracts.CASE_FILE}: refused (") for p in data.problems)
    assert _tank(bad) is None


def test_cost_accuracy_window_is_in_the_members_own_time(tmp_path):
    from stirtank_orchestrator.bench.cost_accuracy import _member
    from stirtank_orchestrator.report.inputs import load_run

    run = make_case(tmp_path, RAYLEIGH_CASE)
    write_outputs(run, post_process(run, OPTS, comm=None))
    row = _member(load_run(run))
    dt = plan(load(run)).dem_dt
    assert row["dem_dt"] == dt
    ss = load_run(run).results["steady_state"]
    assert row["window_s"] == [STEPS[int(ss["start"])] * dt, STEPS[int(ss["stop"]) - 1] * dt]


# the contracts ---------------------------------------------------------------------------------
def _sources() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def test_no_raw_toml_read_and_no_case_file_literal_outside_contracts_and_case_model_io():
    # the model registry reads the package's own data/models.toml, never a case file
    allowed = {PACKAGE / "contracts.py", PACKAGE / "case_model" / "io.py",
               PACKAGE / "case_model" / "registry.py"}
    literal = re.compile(r"""["']case\.toml["']""")
    found = []
    for path in _sources():
        if path in allowed:
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            if "tomllib.loads(" in line or literal.search(line):
                found.append(f"{path.relative_to(PACKAGE)}:{n}: {line.strip()}")
    assert not found, "\n".join(found)


def test_the_case_file_name_appears_only_in_the_contracts_and_the_case_reader():
    """Not even in prose or help text: the rest say "the case file" or use CASE_FILE."""
    allowed = {PACKAGE / "contracts.py", PACKAGE / "case_model" / "io.py"}
    found = [f"{path.relative_to(PACKAGE)}:{n}"
             for path in _sources() if path not in allowed
             for n, line in enumerate(path.read_text().splitlines(), 1) if "case.toml" in line]
    assert not found, found


def test_no_module_spells_a_contract_file_name_as_a_string():
    """Code paths name the files through contracts.py (prose may say them in longer text)."""
    names = {v for k, v in vars(contracts).items() if k.isupper() and "." in v}
    names |= {Path(v).name for v in names} | {contracts.CASE_STATE_DIR}
    found = []
    for path in _sources():
        if path.name == "contracts.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Constant) and node.value in names:
                found.append(f"{path.relative_to(PACKAGE)}:{node.lineno}: {node.value!r}")
    assert not found, "\n".join(found)


def test_contracts_is_the_lowest_layer_and_old_names_still_import():
    tree = ast.parse((PACKAGE / "contracts.py").read_text())
    imports = [n for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))]
    assert all(isinstance(n, ast.ImportFrom) and n.module == "__future__" for n in imports)

    from stirtank_orchestrator.case.writer import STATE_DIR
    from stirtank_orchestrator.case_model import CASE_FILE
    from stirtank_orchestrator.launch.run_case import RUN_FILE
    from stirtank_orchestrator.report.inputs import RESULTS_FILE, STATE_FILE, SWEEP_FILE
    from stirtank_orchestrator.sweep.state import MANIFEST, MEMBERS_DIR

    assert (CASE_FILE, RUN_FILE, RESULTS_FILE, STATE_FILE) == (
        "case.toml", "run.json", "post/results.h5", ".stirtank/state.json")
    assert (SWEEP_FILE, MANIFEST, MEMBERS_DIR, STATE_DIR) == (
        "sweep.json", "sweep.json", "members", ".stirtank")
