"""Eq. 66 between two meshes (``studies.mesh_independence``), from its definition: the
coarser mesh's cell centres take the finest mesh's value at the nearest centre, and the
NRMSD is the RMS difference over the range of the reference values compared."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from stirtank_orchestrator.studies.mesh_independence import LEVELS, compare_to, level_spec


def _grid(n: int) -> np.ndarray:
    g = (np.arange(n) + 0.5) / n
    return np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)


def _tank_grid_field(spec):
    """Points filling the tank's lower part (the line below the impeller included) and a
    velocity U_z = sin(x / R) on them: a reference that varies along the line."""
    r, z0 = spec.tank.radius, spec.impeller.clearance
    g = np.linspace(-r, r, 41)
    c = np.stack(np.meshgrid(g, g, np.linspace(0.0, 2 * z0, 21), indexing="ij"),
                 axis=-1).reshape(-1, 3)
    return c, np.column_stack([np.zeros(len(c)), np.zeros(len(c)), np.sin(c[:, 0] / r)])


def test_a_uniform_offset_gives_offset_over_range():
    ref_c = _grid(12)
    ref_u = np.column_stack([np.zeros(len(ref_c)), np.zeros(len(ref_c)), ref_c[:, 2]])
    # a coarser set of points, each within a fine cell of its own centre
    coarse = _grid(4) + 1e-3
    _, idx = cKDTree(ref_c).query(coarse)
    u = ref_u[idx] + np.array([0.0, 0.0, 0.01])
    out = compare_to(ref_c, ref_u, coarse, u)
    # the range is the compared reference's: the fine values at the coarse centres
    span = ref_u[idx, 2].max() - ref_u[idx, 2].min()
    assert out["nrmsd_Uz"] == pytest.approx(0.01 / span, rel=1e-12)
    # |U| = U_z here (U_z > 0): the same offset
    assert out["nrmsd_U"] == pytest.approx(0.01 / span, rel=1e-12)


def test_identical_fields_differ_by_nothing():
    c = _grid(6)
    u = np.column_stack([np.sin(c[:, 0]), np.cos(c[:, 1]), c[:, 2] ** 2])
    assert compare_to(c, u, c, u) == {"nrmsd_Uz": 0.0, "nrmsd_U": 0.0}


def test_each_level_is_the_thesis_preset_without_beads_solved_steady():
    for level in LEVELS:
        spec = level_spec(level, iterations=50)
        assert spec.numerics.mesh_level == level and spec.numerics.mesh_size is None
        assert spec.particles.count == 0 and spec.schedule.initial_flow == "steady"
        assert spec.impeller.rpm == 550.0


def test_a_finer_mesh_gets_the_step_that_keeps_the_coarse_courant_number():
    from stirtank_orchestrator.flow.time_average import BASE_DT, step_for

    assert step_for(2.4e-3, 2.4e-3) == BASE_DT
    assert step_for(5.0e-3, 2.4e-3) == BASE_DT  # never above the thesis's step
    # 1.5 / 2.4 = 0.625 -> 6.25e-4, rounded down to one digit
    assert step_for(1.5e-3, 2.4e-3) == pytest.approx(6.0e-4, rel=1e-12)
    assert step_for(0.9e-3, 2.4e-3) == pytest.approx(3.0e-4, rel=1e-12)


def test_the_smallest_cell_is_the_tetrahedron_of_the_smallest_volume():
    from stirtank_orchestrator.flow.time_average import min_cell_size

    a = 2.0e-3  # a regular tetrahedron's volume is a^3 / (6 sqrt 2)
    v = a**3 / (6 * np.sqrt(2))
    assert min_cell_size(np.array([8 * v, v, 27 * v])) == pytest.approx(a, rel=1e-12)


def test_the_mean_velocity_enters_the_functions_block_once():
    from stirtank_orchestrator.exit_status import RunFailed
    from stirtank_orchestrator.flow.time_average import with_average

    control = "application x;\nfunctions\n{\n    impellerTorque\n    {\n    }\n}\n"
    out = with_average(control, 0.1)
    assert out.count("type            fieldAverage;") == 1
    assert "timeStart       0.1;" in out and out.index("UAverage") < out.index("impellerTorque")
    with pytest.raises(RunFailed, match="functions block"):
        with_average("application x;\n", 0.1)


def test_the_thesis_line_lies_below_the_impeller_wall_to_wall():
    from stirtank_orchestrator.case_model.derived import blade_half_height
    from stirtank_orchestrator.flow.time_average import line_below_impeller

    spec = level_spec("coarse")
    line = line_below_impeller(spec)
    imp = spec.impeller
    assert np.allclose(line[:, 2], imp.clearance - blade_half_height(imp) - 0.025)
    assert np.all(line[:, 1] == 0) and np.all(np.abs(line[:, 0]) < spec.tank.radius)
    assert line[0, 0] < -0.95 * spec.tank.radius and line[-1, 0] > 0.95 * spec.tank.radius


def test_the_line_nrmsd_is_the_offset_over_the_reference_range_on_the_line():
    from stirtank_orchestrator.flow.time_average import line_below_impeller
    from stirtank_orchestrator.studies.mesh_independence import line_nrmsd

    spec = level_spec("coarse")
    c, ref = _tank_grid_field(spec)
    assert line_nrmsd(spec, c, ref, c, ref) == 0.0
    shifted = ref + np.array([0.0, 0.0, 0.002])
    _, on = cKDTree(c).query(line_below_impeller(spec))
    span = ref[on, 2].max() - ref[on, 2].min()
    assert line_nrmsd(spec, c, ref, c, shifted) == pytest.approx(0.002 / span, rel=1e-9)


@pytest.mark.slow
@pytest.mark.solver
def test_the_mean_velocity_is_the_mean_of_the_steps_after_the_settling_time(tmp_path):
    """fieldAverage as wired here (from ``settle`` to the end, each step weighted by its
    dt) equals the plain mean of U over the steps ``averaged`` names, of the same run
    written step by step (the same deterministic solve). Tolerance: a running mean's
    rounding over ~20 steps, far below 1e-9 of max |U|; one step more or less in the
    window moves the mean by ~1 % here."""
    import io
    import re
    import shutil
    from contextlib import redirect_stdout
    from pathlib import Path

    from stirtank_orchestrator.case.writer import write_case
    from stirtank_orchestrator.case_model.io import validate
    from stirtank_orchestrator.case_model.presets import preset_data
    from stirtank_orchestrator.ert.readers import foam_time_dirs, read_foam_field
    from stirtank_orchestrator.flow.time_average import (
        MEAN_FIELD,
        average_flow,
        averaged,
    )
    from stirtank_orchestrator.runner.local import run_solver

    data = preset_data("demo")
    data["particles"] = {"count": 0, "weight_fraction": None}
    data["schedule"].update(initial_flow="none")
    data["numerics"].update(mesh_size=0.03)
    spec = validate(data, source="test")
    case = tmp_path / "tank"
    with redirect_stdout(io.StringIO()):
        write_case(case, spec, 1)
    dt, settle, window = 2.0e-4, 0.002, 0.004
    record = average_flow(case, spec, case / "0", 1, dt, window, settle)
    mean = read_foam_field(Path(record["from"]) / MEAN_FIELD).reshape(-1, 3)

    steps = case / "steps"
    shutil.copytree(case / "average", steps, symlinks=True)
    for d in foam_time_dirs(steps, "U"):
        shutil.rmtree(d)
    control = steps / "system" / "controlDict"
    text = re.sub(r"^writeInterval\s+\d+;", "writeInterval 1;", control.read_text(), flags=re.M)
    control.write_text(re.sub(r"    UAverage\n    \{.*?\n    \}\n", "", text, flags=re.S))
    run_solver(steps, 1, log_name="steps")
    written = foam_time_dirs(steps, "U")
    times = np.array([float(d.name) for d in written])
    after = [d for d, inside in zip(written, averaged(times, settle, dt), strict=True)
             if inside]
    # from the step at settle itself to the step at settle + window
    assert len(after) == round(window / dt) + 1
    snapshots = np.mean([read_foam_field(d / "U").reshape(-1, 3) for d in after], axis=0)
    scale = float(np.abs(snapshots).max())
    assert scale > 0.01  # the impeller has set the liquid moving
    assert np.abs(mean - snapshots).max() <= 1e-9 * scale
    assert record["torque"] > 0 and np.isfinite(record["torque_spread"])


def test_the_study_compares_each_level_with_the_finest_from_their_records(tmp_path):
    """The levels' records and snapshots as a stopped study leaves them (no solve here):
    the study's table is theirs, and each coarser level's Eq. 66 numbers are the offset over
    the reference range, on the whole liquid and on the thesis's line, and its torque
    difference the ratio's."""
    import json

    from stirtank_orchestrator.case.openfoam_files import STEADY_DIV_U
    from stirtank_orchestrator.studies.mesh_independence import study

    spec = level_spec("coarse")
    c, ref = _tank_grid_field(spec)
    torques = {"coarse": 0.18, "fine": 0.2}
    for level, offset in (("coarse", 0.002), ("fine", 0.0)):
        np.save(tmp_path / f"{level}-C.npy", c)
        np.save(tmp_path / f"{level}-U.npy", ref + np.array([0.0, 0.0, offset]))
        impeller = {"power_number": 1.0, "pumping_number": 0.7, "torque": torques[level],
                    "torque_drift": 0.001, "published": {"power_number": 1.27}}
        (tmp_path / f"{level}.json").write_text(json.dumps({
            "level": level, "cells": len(c), "div_u": STEADY_DIV_U,
            "initial_flow": {"impeller": impeller, "check": {"residual_drop": {"U": 1e3}},
                             "converged": True, "seconds": 1.0}}))
    out = study(tmp_path, levels=("coarse", "fine"))
    assert set(out["levels"]) == {"coarse", "fine"}
    assert out["levels"]["fine"]["torque"] == 0.2
    against = out["against_fine"]["coarse"]
    span = ref[:, 2].max() - ref[:, 2].min()
    assert against["nrmsd_Uz"] == pytest.approx(0.002 / span, rel=1e-9)
    from stirtank_orchestrator.flow.time_average import line_below_impeller

    _, on = cKDTree(c).query(line_below_impeller(spec))
    assert against["line_Uz"] == pytest.approx(0.002 / (ref[on, 2].max() - ref[on, 2].min()),
                                               rel=1e-9)
    assert against["torque"] == pytest.approx(0.1, rel=1e-12)
    assert against["within"] is False  # 10 % in torque against the thesis's 1.5 %
