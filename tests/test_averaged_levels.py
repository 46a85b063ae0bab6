"""The meshes' time-averaged flows compared from their small records
(``studies.averaged_levels``), from Eq. 66's definition: a uniform offset of U_z is the
offset over the reference's range, on the line and on the lattice; a kept record stands
for its level (nothing solved) and one with other settings is refused, not overwritten."""

from __future__ import annotations

import json

import numpy as np
import pytest

from stirtank_orchestrator.exit_status import BadInput, ExitStatus
from stirtank_orchestrator.flow.time_average import AVERAGE_TIME, line_below_impeller
from stirtank_orchestrator.studies.averaged_levels import (
    DIGITS,
    LATTICE_SPACING,
    RECORD,
    START_ITERATIONS,
    _kept,
    averaged_study,
    compare_records,
    kept_record,
    levels_of,
    liquid_lattice,
    settings_for,
)
from stirtank_orchestrator.studies.mesh_independence import level_spec


def _field(points: np.ndarray, r: float, offset: float) -> np.ndarray:
    """U = (0, 0, 1 + sin(x/R)/2 + offset): U_z > 0, so |U| = U_z and an offset of U_z
    is the same offset of |U|."""
    uz = 1.0 + 0.5 * np.sin(points[:, 0] / r) + offset
    return np.column_stack([np.zeros(len(points)), np.zeros(len(points)), uz])


def _record(level: str, offset: float, torque: float) -> dict:
    spec = level_spec(level)
    r = spec.tank.radius
    return {"level": level, "cells": 1000, "h_min": 2e-3, "n_procs": 2,
            "settings": settings_for(level, AVERAGE_TIME, START_ITERATIONS),
            "average": {"dt": 1e-3, "torque": torque, "torque_spread": 0.02,
                        "power_number": 1.1, "steps": 500, "seconds": 1.0},
            "line_Uz": _kept(_field(line_below_impeller(spec), r, offset)[:, 2]),
            "lattice_U": _kept(_field(liquid_lattice(spec), r, offset))}


def test_the_lattice_fills_the_liquid_symmetrically_at_its_spacing():
    spec = level_spec("coarse")
    p = liquid_lattice(spec)
    s, r, h = LATTICE_SPACING, spec.tank.radius, spec.tank.liquid_height
    assert np.all(np.hypot(p[:, 0], p[:, 1]) <= r - 0.5 * s + 1e-12)
    assert p[:, 2].min() == pytest.approx(0.5 * s) and p[:, 2].max() < h - 0.5 * s + 1e-12
    # symmetric about the axis: every point's mirror is a point too
    assert np.abs(np.sort(p[:, 0]) - np.sort(-p[:, 0])).max() < 1e-12
    # neighbours one spacing apart; the liquid's volume over the cell's, within the
    # half-cell left clear of the wall and the surface
    d = np.diff(np.unique(np.round(p[:, 0], 9)))
    assert np.allclose(d, s)
    inner = np.pi * (r - 0.5 * s) ** 2 * (h - s) / s**3
    assert 0.9 * inner < len(p) < 1.1 * inner


def test_a_uniform_offset_is_the_offset_over_the_reference_range():
    spec = level_spec("coarse")
    ref, rec = _record("fine", 0.0, 0.2), _record("coarse", 0.002, 0.18)
    out = compare_records(rec, ref)
    line = np.asarray(ref["line_Uz"])
    lat = np.reshape(ref["lattice_U"], (-1, 3))[:, 2]
    # kept to DIGITS significant digits: the offset is exact to ~1e-5 of U ~ 1
    tol = 2 * 10.0 ** (1 - DIGITS) / 0.002
    assert out["line_Uz"] == pytest.approx(0.002 / np.ptp(line), rel=tol)
    assert out["lattice_Uz"] == pytest.approx(0.002 / np.ptp(lat), rel=tol)
    assert out["lattice_U"] == pytest.approx(out["lattice_Uz"], rel=tol)
    assert out["torque"] == pytest.approx(0.1, rel=1e-12)
    assert out["within"] is False  # 10 % in torque against the thesis's 1.5 %
    close = compare_records(_record("coarse", 1e-4, 0.202), ref)
    assert close["torque"] == pytest.approx(0.01, rel=1e-9) and close["within"] is True
    assert spec.tank.radius > 0


def test_a_record_keeps_each_value_to_its_significant_digits():
    values = np.array([1.234567891, -0.000123456789, 3.0])
    kept = np.asarray(_kept(values))
    assert np.all(np.abs(kept - values) <= 0.5 * 10.0 ** (1 - DIGITS) * np.abs(values))


def test_kept_records_stand_for_their_levels(tmp_path):
    keep, work = tmp_path / "keep", tmp_path / "work"
    keep.mkdir()
    for level, offset, torque in (("coarse", 0.002, 0.18), ("fine", 0.0, 0.2)):
        (keep / RECORD.format(level=level)).write_text(
            json.dumps(_record(level, offset, torque)))
    out = averaged_study(work, keep, levels=("coarse", "fine"))
    assert not work.exists()  # nothing solved
    assert out["levels"]["fine"]["torque"] == 0.2
    assert out["against_fine"]["coarse"] == compare_records(
        _record("coarse", 0.002, 0.18), _record("fine", 0.0, 0.2))
    assert out["lattice_points"] == len(liquid_lattice(level_spec("fine")))


def _study(*args: object) -> int:
    """``stirtank study average ...``'s exit status."""
    from click.testing import CliRunner

    from stirtank_orchestrator.cli import main

    return CliRunner().invoke(main, ["study", "average", *map(str, args)]).exit_code


def test_a_record_with_other_settings_is_refused_and_kept(tmp_path):
    keep, work, out = tmp_path / "keep", tmp_path / "work", tmp_path / "out.json"
    keep.mkdir()
    other = _record("coarse", 0.0, 0.18)
    other["settings"]["average_s"] = 0.25
    path = keep / RECORD.format(level="coarse")
    path.write_text(json.dumps(other))
    before = path.read_text()
    with pytest.raises(BadInput, match="other settings"):
        kept_record(keep, "coarse", settings_for("coarse", AVERAGE_TIME, START_ITERATIONS))
    assert _study(work, keep, "--out", out) == ExitStatus.BAD_INPUT
    assert path.read_text() == before and not work.exists() and not out.exists()


def test_the_command_line_names_levels_coarse_to_fine(tmp_path):
    assert levels_of(None) == ("coarse", "medium", "fine")
    assert levels_of("fine,coarse") == ("coarse", "fine")
    for bad in ("huge", "coarse,coarse", ""):
        with pytest.raises(BadInput, match="LEVELS"):
            levels_of(bad)
    work = tmp_path / "work"
    assert _study(work, tmp_path / "keep", "--out", tmp_path / "o.json",
                  "--levels", "medium,huge") == ExitStatus.BAD_INPUT
    assert not work.exists() and not (tmp_path / "o.json").exists()


def test_a_record_is_written_whole_and_reads_back_the_same(tmp_path):
    from stirtank_orchestrator.studies.averaged_levels import write_whole

    record = _record("coarse", 0.0, 0.18)
    path = tmp_path / "keep" / RECORD.format(level="coarse")
    write_whole(path, record)
    assert json.loads(path.read_text()) == record
    text = path.read_text()
    # one line per key, each list of numbers on its own line: a diff names what changed
    assert text.count("\n") < 40 and "\"lattice_U\": [" in text
    assert [p.name for p in path.parent.iterdir()] == [path.name]  # no temporary left
