"""The rule an ERT layout (planes, slabs, rings in a tank) must satisfy.

Why here and not in ``ert/``: the case file's checks (``case_model.checks``) refuse a layout that
``stirtank post`` would refuse, with the same words, before anything runs; ``spec`` sits
below ``ert`` (``stirtank_orchestrator.layers``), so the rule lives in ``spec`` and
:class:`stirtank_orchestrator.ert.layout.ErtLayout` applies it when it is built.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

RING_SPACINGS = ("equal-width", "equal-area")


def check_ert_layout(tank_radius: float, liquid_height: float, plane_heights: Iterable[float],
                     slab_thickness: float, n_rings: int, ring_spacing: str
                     ) -> tuple[float, ...]:
    """The plane heights as floats; ValueError naming the first rule the layout breaks.

    Planes are given bottom-up; they must be at least 2, strictly increasing, each slab
    inside the liquid and no two slabs overlapping; at least 2 rings.
    """
    heights = tuple(float(h) for h in plane_heights)
    _positive("tank_radius", tank_radius)
    _positive("liquid_height", liquid_height)
    _positive("slab_thickness", slab_thickness)
    if not isinstance(n_rings, (int, np.integer)) or n_rings < 2:
        raise ValueError(f"n_rings must be an integer >= 2 (got {n_rings!r})")
    if ring_spacing not in RING_SPACINGS:
        raise ValueError(
            f"ring_spacing must be 'equal-width' or 'equal-area' (got {ring_spacing!r})"
        )
    if len(heights) < 2:
        raise ValueError(f"plane_heights needs at least 2 planes (got {len(heights)})")
    if any(b <= a for a, b in zip(heights, heights[1:], strict=False)):
        raise ValueError(f"plane_heights must be strictly increasing (got {heights})")
    half = 0.5 * slab_thickness
    for h in heights:
        if h - half < 0.0 or h + half > liquid_height:
            raise ValueError(
                f"plane at z = {h} m with slab_thickness {slab_thickness} m leaves the "
                f"liquid; allowed centre range [{half}, {liquid_height - half}] m"
            )
    for a, b in zip(heights, heights[1:], strict=False):
        if b - a < slab_thickness:
            raise ValueError(
                f"slabs at z = {a} and {b} m overlap (slab_thickness {slab_thickness} m)"
            )
    return heights


def _positive(name: str, value: float) -> None:
    if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0 (got {value!r})")
