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


def load_tomogram_csv(
    path: str | os.PathLike[str], n_planes: int = 4, n_pixels: int = N_PIXELS
) -> Tomograms:
    """Read a user tomogram CSV (format in the module docstring) into (F, P, K) pixels."""
    grid = pixel_grid(1.0, n_pixels)
    lut = np.full((n_pixels, n_pixels), -1, dtype=np.int64)
    lut[grid.rows, grid.cols] = np.arange(grid.n_inside)
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        cols = [c.strip() for c in (reader.fieldnames or [])]
        missing = [c for c in CSV_COLUMNS if c not in cols]
        if missing:
            raise ValueError(f"{path}: CSV lacks column(s) {missing}; need {list(CSV_COLUMNS)}")
        reader.fieldnames = cols
        has_time = "time" in cols
        data: dict[int, np.ndarray] = {}
        times: dict[int, float] = {}
        for lineno, row in enumerate(reader, start=2):
            try:
                f, p = int(row["frame"]), int(row["plane"])
                r, c = int(row["row"]), int(row["col"])
                raw = (row["x"] or "").strip()
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{path}:{lineno}: bad frame/plane/row/col ({exc})") from exc
            if not 1 <= p <= n_planes:
                raise ValueError(f"{path}:{lineno}: plane {p} outside 1..{n_planes}")
            if not (0 <= r < n_pixels and 0 <= c < n_pixels):
                raise ValueError(f"{path}:{lineno}: row/col ({r}, {c}) outside 0..{n_pixels - 1}")
            k = lut[r, c]
            if k < 0:
                if raw and raw.lower() != "nan":
                    raise ValueError(
                        f"{path}:{lineno}: pixel ({r}, {c}) lies outside the circle; leave it out"
                    )
                continue
            try:
                x = float(raw) if raw else math.nan
            except ValueError:
                x = math.nan
            if not (math.isfinite(x) and -1.0 <= x <= 1.0):
                raise ValueError(
                    f"{path}:{lineno}: x = {raw!r}; need a volume fraction in [-1, 1] "
                    "(back-projected tomograms may dip below 0)"
                )
            arr = data.setdefault(f, np.full((n_planes, grid.n_inside), np.nan))
            arr[p - 1, k] = x
            if has_time and row.get("time"):
                times[f] = float(row["time"])
    if not data:
        raise ValueError(f"{path}: no tomogram rows")
    frames = np.array(sorted(data))
    pix = np.stack([data[f] for f in frames])
    holes = np.isnan(pix)
    if holes.any():
        f, p, _ = np.argwhere(holes)[0]
        raise ValueError(
            f"{path}: frame {frames[f]} plane {p + 1} misses {int(holes[f, p].sum())} of "
            f"{grid.n_inside} inside pixels"
        )
    t = None
    if has_time and times:
        if set(times) != set(data):
            raise ValueError(f"{path}: 'time' is given for some frames only")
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
