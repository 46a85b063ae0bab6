"""Packaged thesis ERT values and user tomogram CSV files."""

from __future__ import annotations

import numpy as np
import pytest

from stirtank_orchestrator.ert import ErtLayout
from stirtank_orchestrator.ert.experiment import (
    experiment_reference,
    load_tomogram_csv,
    thesis_data,
    tomogram_indexes,
    write_tomogram_csv,
)
from stirtank_orchestrator.ert.tomogram import pixel_grid, zone_of_pixels


def test_packaged_experiment_at_550_rpm():
    ref = experiment_reference(550)
    assert (ref["SI"], ref["DI"], ref["SI_rsd"], ref["DI_rsd"]) == (0.947, 0.693, 0.10, 0.06)
    assert len(thesis_data()["table9"]) == 17
    with pytest.raises(ValueError, match="550"):
        experiment_reference(300)


def test_csv_round_trip_and_zone_indexes(tmp_path):
    grid = pixel_grid(0.1255)
    zones = zone_of_pixels(grid, ErtLayout.default())
    # frame 0: every pixel of zone z holds 0.01·(z+1); frame 1: uniform 0.02
    f0 = np.tile(0.01 * (zones + 1), (4, 1))
    f1 = np.full((4, 316), 0.02)
    path = tmp_path / "tomo.csv"
    write_tomogram_csv(path, np.stack([f0, f1]), times=np.array([1.0, 1.5]))
    tomo = load_tomogram_csv(path)
    np.testing.assert_allclose(tomo.pixels[0], f0)
    np.testing.assert_allclose(tomo.times, [1.0, 1.5])
    out = tomogram_indexes(tomo.pixels, 0.02, times=tomo.times)
    np.testing.assert_allclose(out["X_zones"][0], np.tile(0.01 * np.arange(1, 7), (4, 1)))
    # frame 0 zones: 0.01..0.06 repeated on 4 planes, mean 0.035 -> SI 1.75;
    # deviations² per plane 17.5e-4, total 70e-4 over 23 -> DI = 1 - sqrt(70e-4/23)/0.035
    per = out["rings"]["per_frame"]
    assert per["SI"][0] == pytest.approx(1.75)
    assert per["DI"][0] == pytest.approx(1 - np.sqrt(70e-4 / 23) / 0.035)
    assert per["DI"][1] == pytest.approx(1.0)
    assert out["elements"]["per_frame"]["carletti"][1] == pytest.approx(0.0, abs=1e-12)


def test_csv_missing_pixels_are_reported(tmp_path):
    path = tmp_path / "tomo.csv"
    path.write_text("frame,plane,row,col,x\n0,1,0,9,0.02\n")
    with pytest.raises(ValueError, match="plane 1 misses 315 of 316"):
        load_tomogram_csv(path, n_planes=1)


@pytest.mark.parametrize(
    "row, msg",
    [
        ("0,5,0,9,0.02", r"tomo.csv:2: column plane = 5; allowed: 1 to 4"),
        ("0,1,0,0,0.02", "tomo.csv:2: pixel \\(0, 0\\) lies outside the circle"),
        ("0,1,0,9,2.5", r"tomo.csv:2: column x = '2.5'; allowed: a volume fraction in \[-1, 1\]"),
        ("0,1,0,25,0.1", r"tomo.csv:2: columns row, col = \(0, 25\); allowed: 0 to 19"),
        ("0,1,zero,9,0.1", r"tomo.csv:2: column row = 'zero'; allowed: a whole number"),
        ("0,1,0,9,0.02\n0,1,0,9,0.03", r"tomo.csv:3: pixel \(0, 9\) of frame 0 plane 1 "
                                      r"again \(first on line 2\)"),
    ],
)
def test_csv_bad_rows_name_line_and_value(tmp_path, row, msg):
    from stirtank_orchestrator.exit_status import BadInput

    path = tmp_path / "tomo.csv"
    path.write_text("frame,plane,row,col,x\n" + row + "\n")
    with pytest.raises(BadInput, match=msg):
        load_tomogram_csv(path)


@pytest.mark.parametrize("text, msg", [
    ("", "empty file"),
    ("frame;plane;row;col;x\n0;1;0;9;0.1\n", "tomo.csv:1: the header is separated by ';'"),
    ("frame,plane,row,column,x\n", r"tomo.csv:1: CSV lacks column\(s\) \['col'\]"),
    ("frame,plane,row,col,x\n", "no tomogram rows after the header"),
])
def test_a_csv_that_is_not_the_format_is_named_with_what_is_wrong(tmp_path, text, msg):
    from stirtank_orchestrator.exit_status import BadInput

    path = tmp_path / "tomo.csv"
    path.write_text(text)
    with pytest.raises(BadInput, match=msg):
        load_tomogram_csv(path)


def test_csv_without_required_columns(tmp_path):
    path = tmp_path / "tomo.csv"
    path.write_text("frame,plane,x\n")
    with pytest.raises(ValueError, match="lacks column"):
        load_tomogram_csv(path)


def test_tomograms_with_wrong_plane_count_are_mismatched():
    with pytest.raises(ValueError, match="3 planes, the layout has 4"):
        tomogram_indexes(np.full((1, 3, 316), 0.02), 0.02)
