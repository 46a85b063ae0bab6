"""Solid volume fraction per ring × slab, X[P, R], from particles or a void-fraction field.

Slab cut: exact (spherical caps). Radial split, two choices:

* ``radial="centre"`` (default, fastest): the slab part of a particle goes to the ring that
  holds its centre. Exact whenever a particle does not straddle a ring edge; with 2 mm beads
  and 21 mm rings the bias is tiny and averages out.
* ``radial="exact"``: the slab part of each straddling particle is split between rings by the
  area of its horizontal slices inside each ring (closed-form lens areas, Gauss-Legendre in z).
  The per-slice ring areas sum to the slice area exactly, and the weights are renormalised to
  the exact cap volume, so the per-slab total is exact to round-off either way.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from stirtank_orchestrator.ert.layout import ErtLayout

RadialMethod = Literal["centre", "exact"]

#: Default tolerance (m) for particle centres just outside the wall / bottom / surface.
OUTSIDE_TOLERANCE = 1e-4


def validate_particles(
    positions: np.ndarray,
    diameters: np.ndarray | float,
    layout: ErtLayout,
    tolerance: float = OUTSIDE_TOLERANCE,
) -> tuple[np.ndarray, np.ndarray]:
    """Return (positions (N, 3), diameters (N,)) as float arrays, or raise a clear ValueError."""
    pos = np.asarray(positions, dtype=float)
    if pos.ndim != 2 or pos.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3) (got {pos.shape})")
    n = pos.shape[0]
    if n == 0:
        raise ValueError("empty frame: positions has 0 particles; need at least 1")
    d = np.asarray(diameters, dtype=float)
    if d.ndim == 0:
        d = np.full(n, float(d))
    if d.shape != (n,):
        raise ValueError(f"diameters must be a scalar or shape ({n},) (got {d.shape})")
    if not np.isfinite(pos.sum()):  # one reduction on the fast path; details on failure
        bad = ~np.isfinite(pos).all(axis=1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(
                f"positions: {int(bad.sum())} particle(s) with NaN/inf coordinates "
                f"(first: index {i}, {pos[i].tolist()})"
            )
    if not (np.isfinite(d.sum()) and d.min() > 0):
        badd = ~(np.isfinite(d) & (d > 0))
        i = int(np.flatnonzero(badd)[0])
        raise ValueError(
            f"diameters: {int(badd.sum())} value(s) not finite and > 0 (first: index {i}, {d[i]})"
        )
    x, y, z = pos[:, 0], pos[:, 1], pos[:, 2]
    rlim = layout.tank_radius + tolerance
    if (
        (x * x + y * y).max() > rlim * rlim
        or z.min() < -tolerance
        or z.max() > layout.liquid_height + tolerance
    ):
        r = np.hypot(x, y)
        excess = np.maximum.reduce([r - layout.tank_radius, -z, z - layout.liquid_height])
        out = excess > tolerance
        i = int(np.argmax(excess))
        raise ValueError(
            f"positions: {int(out.sum())} particle(s) outside the tank (allowed r <= "
            f"{layout.tank_radius} m, 0 <= z <= {layout.liquid_height} m, tolerance "
            f"{tolerance} m); worst: index {i} at {pos[i].tolist()}, {excess[i]:.3g} m outside"
        )
    return pos, d


def _cap_below(t: np.ndarray, a: np.ndarray | float) -> np.ndarray:
    """Volume of a sphere of radius a below a plane at height t above its centre."""
    h = np.clip(t + a, 0.0, 2.0 * a)
    return (math.pi / 3.0) * h * h * (3.0 * a - h)


def _disc_in_circle(s: np.ndarray, d: np.ndarray, rho: np.ndarray | float) -> np.ndarray:
    """Area of a disc (radius s, centre at distance d from the axis) inside radius rho."""
    s, d, rho = np.broadcast_arrays(np.maximum(s, 0.0), d, rho)
    full = np.pi * s * s
    inside = d + s <= rho
    outside = d - s >= rho
    covers = rho + d <= s
    lens = ~(inside | outside | covers)
    out = np.where(inside, full, 0.0)
    out = np.where(covers, np.pi * rho * rho, out)
    if lens.any():
        sl, dl, rl = s[lens], d[lens], rho[lens]
        c1 = np.clip((dl * dl + sl * sl - rl * rl) / (2.0 * dl * sl), -1.0, 1.0)
        c2 = np.clip((dl * dl + rl * rl - sl * sl) / (2.0 * dl * rl), -1.0, 1.0)
        k = (-dl + sl + rl) * (dl + sl - rl) * (dl - sl + rl) * (dl + sl + rl)
        out[lens] = (
            sl * sl * np.arccos(c1) + rl * rl * np.arccos(c2) - 0.5 * np.sqrt(np.maximum(k, 0))
        )
    return out


def _exact_split(
    zc: np.ndarray, r: np.ndarray, a: np.ndarray, z0: np.ndarray, z1: np.ndarray,
    vol: np.ndarray, ring: np.ndarray, edges: np.ndarray, n_quad: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Ring shares of the slab volumes ``vol`` of straddling beads.

    Returns (ring index (M, 3), volume (M, 3)) for the rings ring-1, ring, ring+1: a bead
    smaller than the narrowest ring (checked by the caller) can only reach those.
    """
    lo = np.maximum(z0, zc - a)
    hi = np.minimum(z1, zc + a)
    xg, wg = np.polynomial.legendre.leggauss(n_quad)
    z = 0.5 * (hi + lo)[:, None] + 0.5 * (hi - lo)[:, None] * xg[None, :]
    w = 0.5 * (hi - lo)[:, None] * wg[None, :]
    s = np.sqrt(np.maximum(a[:, None] ** 2 - (z - zc[:, None]) ** 2, 0.0))
    dd = np.broadcast_to(r[:, None], s.shape)
    n_r = len(edges) - 1
    disc = (np.pi * s * s * w).sum(axis=1)
    inner_edge = edges[ring][:, None]
    outer_edge = edges[ring + 1][:, None]
    below = np.where(ring > 0, (_disc_in_circle(s, dd, inner_edge) * w).sum(axis=1), 0.0)
    within_outer = np.where(
        ring < n_r - 1, (_disc_in_circle(s, dd, outer_edge) * w).sum(axis=1), disc
    )
    share = np.stack([below, within_outer - below, disc - within_outer], axis=1)
    share = np.maximum(share, 0.0)
    tot = share.sum(axis=1)
    tot = np.where(tot > 0, tot, 1.0)
    idx = np.stack([ring - 1, ring, ring + 1], axis=1).clip(0, n_r - 1)
    return idx, share * (vol / tot)[:, None]


def ring_particle_volumes(
    positions: np.ndarray,
    diameters: np.ndarray | float,
    layout: ErtLayout,
    *,
    radial: RadialMethod = "centre",
    n_quad: int = 8,
    tolerance: float = OUTSIDE_TOLERANCE,
    validate: bool = True,
) -> np.ndarray:
    """(P, R) particle volume (m³) inside each ring × slab; row 0 = Plane 1 (top)."""
    if radial not in ("centre", "exact"):
        raise ValueError(f"radial must be 'centre' or 'exact' (got {radial!r})")
    if radial == "exact" and np.max(diameters) >= np.diff(layout.ring_edges).min():
        raise ValueError(
            f"radial='exact' needs particle diameters below the narrowest ring width "
            f"{np.diff(layout.ring_edges).min():.4g} m (got {np.max(diameters):.4g} m)"
        )
    if validate:
        pos, d = validate_particles(positions, diameters, layout, tolerance)
    else:
        pos, d = positions, np.broadcast_to(np.asarray(diameters, float), positions.shape[:1])
    zc = np.ascontiguousarray(pos[:, 2])
    a_all = 0.5 * d
    a_max = float(a_all.max())
    edges = layout.ring_edges
    n_r, n_p = layout.n_rings, layout.n_planes
    bounds = layout.slab_bounds  # (P, 2), Plane 1 (top) first
    # one searchsorted over the ascending, radius-widened slab bounds picks the candidates;
    # widened slabs may touch when the gap between slabs is below one diameter: then fall back
    wide = np.stack([bounds[::-1, 0] - a_max, bounds[::-1, 1] + a_max], axis=1).ravel()
    if np.all(np.diff(wide) > 0):
        k = np.searchsorted(wide, zc, side="right")
        sel = np.flatnonzero(k & 1)
        plane = (n_p - 1) - (k[sel] >> 1)
        groups = [(sel, plane)]
    else:
        groups = []
        for p, (z0, z1) in enumerate(bounds):
            sp_ = np.flatnonzero((zc > z0 - a_max) & (zc < z1 + a_max))
            groups.append((sp_, np.full(sp_.size, p)))
    out = np.zeros(n_p * n_r)
    for sel, plane in groups:
        if sel.size == 0:
            continue
        z, a = zc[sel], a_all[sel]
        z0, z1 = bounds[plane, 0], bounds[plane, 1]
        vol = _cap_below(z1 - z, a) - _cap_below(z0 - z, a)
        xs, ys = pos[sel, 0], pos[sel, 1]
        r = np.sqrt(xs * xs + ys * ys)
        ring = np.searchsorted(edges[1:-1], r, side="right")
        if radial == "centre":
            out += np.bincount(plane * n_r + ring, weights=vol, minlength=n_p * n_r)
            continue
        cuts_inner = ((r - a) < edges[ring]) & (ring > 0)
        cuts_outer = ((r + a) > edges[ring + 1]) & (ring < n_r - 1)
        straddle = (cuts_inner | cuts_outer) & (vol > 0)
        whole = ~straddle
        out += np.bincount(
            plane[whole] * n_r + ring[whole], weights=vol[whole], minlength=n_p * n_r
        )
        if straddle.any():
            m = straddle
            idx, share = _exact_split(
                z[m], r[m], a[m], z0[m], z1[m], vol[m], ring[m], edges, n_quad
            )
            out += np.bincount(
                (plane[m][:, None] * n_r + idx).ravel(), weights=share.ravel(),
                minlength=n_p * n_r,
            )
    return out.reshape(n_p, n_r)


def ring_concentrations(
    positions: np.ndarray,
    diameters: np.ndarray | float,
    layout: ErtLayout | None = None,
    *,
    radial: RadialMethod = "centre",
    n_quad: int = 8,
    tolerance: float = OUTSIDE_TOLERANCE,
) -> np.ndarray:
    """X[P, R]: solid volume fraction of each ring × slab (row 0 = Plane 1, the top plane)."""
    layout = layout or ErtLayout.default()
    vol = ring_particle_volumes(
        positions, diameters, layout, radial=radial, n_quad=n_quad, tolerance=tolerance
    )
    return vol / layout.cell_volumes


def slab_particle_volumes(
    positions: np.ndarray, diameters: np.ndarray | float, layout: ErtLayout
) -> np.ndarray:
    """(P,) exact particle volume inside each slab, ignoring rings (mass-balance reference)."""
    pos, d = validate_particles(positions, diameters, layout)
    a = 0.5 * d
    zc = pos[:, 2]
    return np.array(
        [(_cap_below(z1 - zc, a) - _cap_below(z0 - zc, a)).sum() for z0, z1 in layout.slab_bounds]
    )


def ring_concentrations_from_field(
    cell_centres: np.ndarray,
    cell_volumes: np.ndarray,
    voidfraction: np.ndarray,
    layout: ErtLayout | None = None,
) -> np.ndarray:
    """X[P, R] from a CFD void-fraction field: volume-weighted (1 - ε) of cells whose centre
    lies in the ring × slab. Cells are not cut; the mesh must resolve the slab (a few cells
    across it) for this to be meaningful."""
    layout = layout or ErtLayout.default()
    c = np.asarray(cell_centres, dtype=float)
    v = np.asarray(cell_volumes, dtype=float)
    eps = np.asarray(voidfraction, dtype=float)
    n = c.shape[0] if c.ndim == 2 else -1
    if c.ndim != 2 or c.shape[1] != 3:
        raise ValueError(f"cell_centres must have shape (N, 3) (got {c.shape})")
    if v.shape != (n,) or eps.shape != (n,):
        raise ValueError(
            f"cell_volumes {v.shape} and voidfraction {eps.shape} must both have shape ({n},)"
        )
    if not (np.isfinite(eps).all() and (eps >= 0).all() and (eps <= 1).all()):
        raise ValueError("voidfraction must be finite and in [0, 1]")
    r = np.hypot(c[:, 0], c[:, 1])
    ring = np.searchsorted(layout.ring_edges[1:-1], r, side="right")
    out = np.full((layout.n_planes, layout.n_rings), np.nan)
    for p, (z0, z1) in enumerate(layout.slab_bounds):
        m = (c[:, 2] >= z0) & (c[:, 2] < z1) & (r <= layout.tank_radius)
        vol = np.bincount(ring[m], weights=v[m], minlength=layout.n_rings)
        sol = np.bincount(ring[m], weights=(1.0 - eps[m]) * v[m], minlength=layout.n_rings)
        if (vol <= 0).any():
            empty = np.flatnonzero(vol <= 0).tolist()
            raise ValueError(
                f"plane {p + 1}: no cell centres in ring(s) {[e + 1 for e in empty]}; "
                "the CFD mesh is too coarse for this ERT layout"
            )
        out[p] = sol / vol
    return out


def particle_volume(diameters: np.ndarray | float, n: int | None = None) -> float:
    """Total volume of spheres; a scalar diameter needs the particle count ``n``."""
    d = np.asarray(diameters, dtype=float)
    if d.ndim == 0:
        if n is None:
            raise ValueError("a scalar diameter needs the particle count n")
        return float(n * math.pi * float(d) ** 3 / 6.0)
    return float(math.pi / 6.0 * np.sum(d**3))


def true_solid_fraction(
    diameters: np.ndarray | float,
    layout: ErtLayout | None = None,
    *,
    n: int | None = None,
    solid_internals_volume: float = 0.0,
) -> float:
    """X_t = total particle volume / liquid volume (π R² H minus baffles/impeller if given)."""
    layout = layout or ErtLayout.default()
    if not (math.isfinite(solid_internals_volume) and solid_internals_volume >= 0):
        raise ValueError(
            f"solid_internals_volume must be finite and >= 0 (got {solid_internals_volume})"
        )
    liquid = layout.liquid_volume - solid_internals_volume
    if liquid <= 0:
        raise ValueError(
            f"solid_internals_volume {solid_internals_volume} m³ >= tank volume "
            f"{layout.liquid_volume} m³"
        )
    return particle_volume(diameters, n) / liquid
