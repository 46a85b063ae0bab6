"""The 20 × 20 square-pixel tomogram grid and the Fig. 6 zone scheme.

Pixel (row, col) has centre x = -R + (col + ½)h, y = R - (row + ½)h, h = 2R/n (row 0 at the
top, as an image). Only pixels whose centre lies inside the circle carry a value: 316 of the
400 for n = 20. They are always listed in row-major order.

Zones (Fig. 6): the thesis's figure is not reproduced in its text, so zones are built by the
rule the figure illustrates: a pixel belongs to the ring that holds its centre. Zones do not
have equal areas; the zone value is the plain pixel mean, as in the thesis (§3.3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stirtank_orchestrator.ert.layout import ErtLayout

N_PIXELS = 20


@dataclass(frozen=True, eq=False)
class PixelGrid:
    radius: float
    n: int
    centres: np.ndarray  # (K, 2) centres of the pixels inside the circle
    rows: np.ndarray  # (K,)
    cols: np.ndarray  # (K,)

    @property
    def size(self) -> float:
        return 2.0 * self.radius / self.n

    @property
    def n_inside(self) -> int:
        return int(self.centres.shape[0])

    def index_of(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Inside-pixel index (0..K-1) of points, -1 where the pixel is not inside."""
        h = self.size
        col = np.floor((np.asarray(x) + self.radius) / h).astype(np.int64)
        row = np.floor((self.radius - np.asarray(y)) / h).astype(np.int64)
        ok = (col >= 0) & (col < self.n) & (row >= 0) & (row < self.n)
        lut = np.full(self.n * self.n, -1, dtype=np.int64)
        lut[self.rows * self.n + self.cols] = np.arange(self.n_inside)
        out = np.full(np.shape(col), -1, dtype=np.int64)
        out[ok] = lut[row[ok] * self.n + col[ok]]
        return out

    def to_image(self, values: np.ndarray) -> np.ndarray:
        """(..., K) pixel values -> (..., n, n) image with NaN outside the circle."""
        v = np.asarray(values, dtype=float)
        img = np.full(v.shape[:-1] + (self.n, self.n), np.nan)
        img[..., self.rows, self.cols] = v
        return img

    def from_image(self, image: np.ndarray) -> np.ndarray:
        """(..., n, n) image -> (..., K) inside-pixel values."""
        im = np.asarray(image, dtype=float)
        if im.shape[-2:] != (self.n, self.n):
            raise ValueError(f"tomogram image must be {self.n} × {self.n} (got {im.shape[-2:]})")
        return im[..., self.rows, self.cols]


def pixel_grid(radius: float, n: int = N_PIXELS) -> PixelGrid:
    h = 2.0 * radius / n
    c = -radius + (np.arange(n) + 0.5) * h
    xx, yy = np.meshgrid(c, c[::-1])  # row 0 = top (largest y)
    rows, cols = np.nonzero(xx**2 + yy**2 <= radius**2)
    return PixelGrid(radius, n, np.stack([xx[rows, cols], yy[rows, cols]], axis=1), rows, cols)


def zone_of_pixels(grid: PixelGrid, layout: ErtLayout) -> np.ndarray:
    """(K,) zone (ring) index 0..R-1 of each inside pixel, rings scaled to the grid radius."""
    edges = layout.ring_edges * (grid.radius / layout.tank_radius)
    r = np.hypot(grid.centres[:, 0], grid.centres[:, 1])
    zone = np.searchsorted(edges[1:-1], r, side="right")
    empty = sorted(set(range(layout.n_rings)) - set(zone.tolist()))
    if empty:
        raise ValueError(
            f"rings {[e + 1 for e in empty]} hold no pixel centre of the {grid.n} × {grid.n} grid;"
            " use fewer rings or more pixels"
        )
    return zone


def zone_concentrations(XK: np.ndarray, zones: np.ndarray, n_rings: int) -> np.ndarray:
    """(..., K) pixel fractions -> (..., R) zone means (plain pixel means, thesis §3.3)."""
    x = np.asarray(XK, dtype=float)
    if x.shape[-1] != zones.shape[0]:
        raise ValueError(f"got {x.shape[-1]} pixels per plane, the zone scheme has {len(zones)}")
    counts = np.bincount(zones, minlength=n_rings).astype(float)
    onehot = np.zeros((zones.shape[0], n_rings))
    onehot[np.arange(zones.shape[0]), zones] = 1.0
    return (x @ onehot) / counts
