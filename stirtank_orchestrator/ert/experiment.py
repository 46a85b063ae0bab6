"""Experimental ERT data: the thesis's packaged values and users' own tomograms (CSV).

CSV format (see docs/ert.md): one row per pixel, header required, columns
``frame,plane,row,col,x`` and optionally ``time``. ``plane`` is numbered from the top (1 =
highest), ``row``/``col`` are 0-based on the 20 × 20 grid (row 0 at the top), ``x`` is the
solid volume fraction (not percent; slightly negative values from back-projection are
kept). Every pixel whose centre lies inside the circle (316 for
20 × 20) must be present for every frame and plane; pixels outside may be omitted or blank.
"""

from __future__ import annotations

import csv
import json
import math
import os
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any

import numpy as np

from stirtank_orchestrator.ert.layout import ErtLayout
from stirtank_orchestrator.ert.tomogram import (
    N_PIXELS,
    PixelGrid,
    pixel_grid,
    zone_concentrations,
    zone_of_pixels,
)
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.indexes import element_indexes, time_averaged_indexes

CSV_COLUMNS = ("frame", "plane", "row", "col", "x")
#: the impeller speed of the thesis's experiment and base case 1C (RPM): the speed compared
#: with when a run does not give its own
DEFAULT_RPM = 550


@lru_cache(maxsize=1)
def thesis_data() -> dict[str, Any]:
    """The thesis's ERT experiment values and Table 9 simulation results (packaged JSON)."""
    text = resources.files("stirtank_orchestrator").joinpath("data", "thesis_ert.json").read_text()
    return json.loads(text)


def experiment_reference(rpm: int = DEFAULT_RPM) -> dict[str, float]:
    """{SI, DI, SI_rsd, DI_rsd, ...} measured by ERT at ``rpm`` (only 550 is tabulated)."""
    exp = thesis_data()["experiment"]
    if str(rpm) not in exp:
        raise ValueError(f"no experimental ERT values at {rpm} RPM; available: {sorted(exp)}")
    return dict(exp[str(rpm)])


@dataclass(frozen=True)
class Tomograms:
    frames: np.ndarray  # (F,) frame labels from the file, sorted
    times: np.ndarray | None  # (F,) or None
    pixels: np.ndarray  # (F, P, K) solid fractions, Plane 1 first
    grid: PixelGrid


class CsvError(BadInput):
    """A tomogram CSV that cannot be read: names the file, the line and the column."""


def _header(path: str | os.PathLike[str], reader: csv.DictReader) -> list[str]:
    cols = [c.strip() for c in (reader.fieldnames or [])]
    if not cols:
        raise CsvError(f"{path}: empty file; need a header line {','.join(CSV_COLUMNS)}")
    if len(cols) == 1 and ";" in cols[0]:
        raise CsvError(f"{path}:1: the header is separated by ';'; allowed: ',' (comma-"
                       f"separated values); hint: {','.join(CSV_COLUMNS)}")
    missing = [c for c in CSV_COLUMNS if c not in cols]
    if missing:
        raise CsvError(f"{path}:1: CSV lacks column(s) {missing}; need {list(CSV_COLUMNS)} "
                       f"(got {cols})")
    return cols


def _integer(path: object, lineno: int, row: dict[str, str], col: str) -> int:
    raw = (row.get(col) or "").strip()
    try:
        return int(raw)
    except ValueError:
        raise CsvError(f"{path}:{lineno}: column {col} = {raw!r}; allowed: a whole "
                       "number") from None


def _fraction(path: object, lineno: int, raw: str) -> float:
    try:
        x = float(raw) if raw else math.nan
    except ValueError:
        x = math.nan
    if not (math.isfinite(x) and -1.0 <= x <= 1.0):
        raise CsvError(f"{path}:{lineno}: column x = {raw!r}; allowed: a volume fraction in "
                       "[-1, 1] (back-projected tomograms may dip below 0)")
    return x


def _pixel(path: object, lineno: int, row: dict[str, str], lut: np.ndarray, n_planes: int
           ) -> tuple[int, int, int, str]:
    """(frame, plane, pixel index or -1 outside the circle, raw x) of one row."""
    f, p = _integer(path, lineno, row, "frame"), _integer(path, lineno, row, "plane")
    r, c = _integer(path, lineno, row, "row"), _integer(path, lineno, row, "col")
    n = lut.shape[0]
    if not 1 <= p <= n_planes:
        raise CsvError(f"{path}:{lineno}: column plane = {p}; allowed: 1 to {n_planes}")
    if not (0 <= r < n and 0 <= c < n):
        raise CsvError(f"{path}:{lineno}: columns row, col = ({r}, {c}); allowed: 0 to "
                       f"{n - 1}")
    raw = (row.get("x") or "").strip()
    k = int(lut[r, c])
    if k < 0 and raw and raw.lower() != "nan":
        raise CsvError(f"{path}:{lineno}: pixel ({r}, {c}) lies outside the circle; leave "
                       "it out")
    return f, p, k, raw


def load_tomogram_csv(
    path: str | os.PathLike[str], n_planes: int = 4, n_pixels: int = N_PIXELS
) -> Tomograms:
    """Read a user tomogram CSV (format in the module docstring) into (F, P, K) pixels."""
    grid = pixel_grid(1.0, n_pixels)
    lut = np.full((n_pixels, n_pixels), -1, dtype=np.int64)
    lut[grid.rows, grid.cols] = np.arange(grid.n_inside)
    data: dict[int, np.ndarray] = {}
    times: dict[int, float] = {}
    seen: dict[tuple[int, int, int], int] = {}
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        reader.fieldnames = cols = _header(path, reader)
        for lineno, row in enumerate(reader, start=2):
            f, p, k, raw = _pixel(path, lineno, row, lut, n_planes)
            if k < 0:
                continue
            if (f, p, k) in seen:
                raise CsvError(f"{path}:{lineno}: pixel ({row['row'].strip()}, "
                               f"{row['col'].strip()}) of frame {f} plane {p} again (first "
                               f"on line {seen[f, p, k]}); give each pixel once")
            seen[f, p, k] = lineno
            arr = data.setdefault(f, np.full((n_planes, grid.n_inside), np.nan))
            arr[p - 1, k] = _fraction(path, lineno, raw)
            if "time" in cols and (row.get("time") or "").strip():
                times[f] = _time_of(path, lineno, row["time"])
    return _tomograms(path, data, times, grid)


def _time_of(path: object, lineno: int, raw: str) -> float:
    try:
        return float(raw)
    except ValueError:
        raise CsvError(f"{path}:{lineno}: column time = {raw.strip()!r}; allowed: seconds, "
                       "a number") from None


def _tomograms(path: object, data: dict[int, np.ndarray], times: dict[int, float],
               grid: PixelGrid) -> Tomograms:
    if not data:
        raise CsvError(f"{path}: no tomogram rows after the header")
    frames = np.array(sorted(data))
    pix = np.stack([data[f] for f in frames])
    holes = np.isnan(pix)
    if holes.any():
        f, p, _ = np.argwhere(holes)[0]
        raise CsvError(f"{path}: frame {frames[f]} plane {p + 1} misses "
                       f"{int(holes[f, p].sum())} of {grid.n_inside} inside pixels; give "
                       "every pixel inside the circle")
    t = None
    if times:
        if set(times) != set(data):
            raise CsvError(f"{path}: column time is given for some frames only")
        t = np.array([times[f] for f in frames])
    return Tomograms(frames, t, pix, grid)


def write_tomogram_csv(
    path: str | os.PathLike[str], pixels: np.ndarray, times: np.ndarray | None = None,
    n_pixels: int = N_PIXELS,
) -> None:
    """Write (F, P, K) tomograms in the documented CSV format (used by the virtual ERT)."""
    grid = pixel_grid(1.0, n_pixels)
    px = np.asarray(pixels, dtype=float)
    if px.ndim != 3 or px.shape[2] != grid.n_inside:
        raise ValueError(f"pixels must have shape (F, P, {grid.n_inside}) (got {px.shape})")
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([*CSV_COLUMNS, "time"] if times is not None else list(CSV_COLUMNS))
        for f in range(px.shape[0]):
            for p in range(px.shape[1]):
                for k in range(grid.n_inside):
                    row = [f, p + 1, int(grid.rows[k]), int(grid.cols[k]), repr(float(px[f, p, k]))]
                    if times is not None:
                        row.append(repr(float(times[f])))
                    w.writerow(row)


def tomogram_indexes(
    pixels: np.ndarray,
    X_t: float,
    layout: ErtLayout | None = None,
    times: np.ndarray | None = None,
    n_pixels: int = N_PIXELS,
) -> dict[str, Any]:
    """Ring indexes via the Fig. 6 zones and element indexes (Williams, Carletti) of
    tomogram frames (F, P, K), with both time-averaging orders."""
    layout = layout or ErtLayout.default()
    px = np.asarray(pixels, dtype=float)
    if px.ndim != 3:
        raise ValueError(f"pixels must have shape (F, P, K) (got {px.shape})")
    if px.shape[1] != layout.n_planes:
        raise ValueError(
            f"tomograms have {px.shape[1]} planes, the layout has {layout.n_planes}"
        )
    grid = pixel_grid(layout.tank_radius, n_pixels)
    if grid.n_inside != px.shape[2]:
        raise ValueError(
            f"{px.shape[2]} pixels per plane; a {n_pixels} × {n_pixels} grid has "
            f"{grid.n_inside} inside the circle"
        )
    zones = zone_of_pixels(grid, layout)
    X = zone_concentrations(px, zones, layout.n_rings)  # (F, P, R)
    rings = time_averaged_indexes(X, X_t, times=times, allow_negative=True)
    elem = [element_indexes(x, X_t) for x in px]
    keys = list(elem[0])
    arr = {k: np.array([e[k] for e in elem]) for k in keys}
    f = px.shape[0]
    return {
        "X_zones": X,
        "rings": rings,
        "elements": {
            "index_of_mean": element_indexes(px.mean(axis=0), X_t),
            "mean_of_indexes": {k: float(v.mean()) for k, v in arr.items()},
            "std_of_indexes": {k: float(v.std(ddof=1)) if f > 1 else 0.0 for k, v in arr.items()},
            "per_frame": arr,
        },
    }
