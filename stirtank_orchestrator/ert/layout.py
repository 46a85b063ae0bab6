"""Where the ERT sensing planes, slabs and rings sit in the tank.

One frozen object so that simulation post-processing, the virtual instrument and user
tomograms all agree on the same planes and rings; mismatches are errors, not silent
re-binning.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from stirtank_orchestrator.case_model.ert_rules import check_ert_layout

RingSpacing = Literal["equal-width", "equal-area"]

#: Thesis §3.1/§3.2 defaults: T = 0.251 m, H = T, electrodes 1 inch high.
DEFAULT_TANK_RADIUS = 0.1255
DEFAULT_LIQUID_HEIGHT = 0.251
DEFAULT_PLANE_HEIGHTS = (0.045, 0.090, 0.135, 0.180)
DEFAULT_SLAB_THICKNESS = 0.0254
DEFAULT_N_RINGS = 6


@dataclass(frozen=True)
class ErtLayout:
    """ERT planes and rings.

    ``plane_heights`` is stored bottom-up, but planes are *numbered from the top* as in the
    thesis (Plane 1 = highest). Every (P, R) array in this package has row 0 = Plane 1.
    """

    tank_radius: float = DEFAULT_TANK_RADIUS
    liquid_height: float = DEFAULT_LIQUID_HEIGHT
    plane_heights: tuple[float, ...] = DEFAULT_PLANE_HEIGHTS
    slab_thickness: float = DEFAULT_SLAB_THICKNESS
    n_rings: int = DEFAULT_N_RINGS
    ring_spacing: RingSpacing = "equal-width"

    def __post_init__(self) -> None:
        # the rule lives with the case file's checks, which refuse the same layouts
        heights = check_ert_layout(self.tank_radius, self.liquid_height, self.plane_heights,
                                   self.slab_thickness, self.n_rings, self.ring_spacing)
        object.__setattr__(self, "plane_heights", heights)

    # construction -----------------------------------------------------------------------
    @classmethod
    def default(cls) -> ErtLayout:
        """The thesis's layout: 4 planes, 1-inch slabs, 6 equal-width rings."""
        return cls()

    @classmethod
    def from_mapping(cls, table: Mapping[str, Any]) -> ErtLayout:
        """Build from a case-file-like mapping.

        Keys (all optional): ``planes`` (heights, m), ``slab_thickness``, ``rings``,
        ``ring_spacing``, ``tank_radius`` or ``tank_diameter``, ``liquid_height``.
        """
        known = {
            "planes", "plane_heights", "slab_thickness", "rings", "n_rings", "ring_spacing",
            "tank_radius", "tank_diameter", "liquid_height",
        }
        unknown = sorted(set(table) - known)
        if unknown:
            raise ValueError(f"unknown ERT layout keys {unknown}; allowed: {sorted(known)}")
        kw: dict[str, Any] = {}
        planes = table.get("planes", table.get("plane_heights"))
        if planes is not None:
            kw["plane_heights"] = tuple(sorted(float(p) for p in planes))
        if "slab_thickness" in table:
            kw["slab_thickness"] = float(table["slab_thickness"])
        rings = table.get("rings", table.get("n_rings"))
        if rings is not None:
            if int(rings) != rings:
                raise ValueError(f"rings must be an integer (got {rings!r})")
            kw["n_rings"] = int(rings)
        if "ring_spacing" in table:
            kw["ring_spacing"] = str(table["ring_spacing"])
        if "tank_radius" in table:
            kw["tank_radius"] = float(table["tank_radius"])
        elif "tank_diameter" in table:
            kw["tank_radius"] = 0.5 * float(table["tank_diameter"])
        if "liquid_height" in table:
            kw["liquid_height"] = float(table["liquid_height"])
        return cls(**kw)

    def to_mapping(self) -> dict[str, Any]:
        """Plain values, for HDF5 attributes and summaries."""
        return {
            "tank_radius": self.tank_radius,
            "liquid_height": self.liquid_height,
            "planes": list(self.plane_heights),
            "slab_thickness": self.slab_thickness,
            "rings": int(self.n_rings),
            "ring_spacing": self.ring_spacing,
        }

    # derived geometry -------------------------------------------------------------------
    @property
    def n_planes(self) -> int:
        return len(self.plane_heights)

    @property
    def planes_top_down(self) -> np.ndarray:
        """Plane centre heights in row order of every (P, R) array (Plane 1 first)."""
        return np.asarray(self.plane_heights[::-1], dtype=float)

    @property
    def slab_bounds(self) -> np.ndarray:
        """(P, 2) array of [z_low, z_high] per plane, Plane 1 first."""
        z = self.planes_top_down
        half = 0.5 * self.slab_thickness
        return np.stack([z - half, z + half], axis=1)

    @property
    def ring_edges(self) -> np.ndarray:
        """Ring radii 0 = r_0 < r_1 < ... < r_R = tank radius."""
        k = np.arange(self.n_rings + 1, dtype=float) / self.n_rings
        if self.ring_spacing == "equal-area":
            k = np.sqrt(k)
        edges = k * self.tank_radius
        edges[-1] = self.tank_radius
        return edges

    @property
    def ring_areas(self) -> np.ndarray:
        e = self.ring_edges
        return math.pi * (e[1:] ** 2 - e[:-1] ** 2)

    @property
    def cell_volumes(self) -> np.ndarray:
        """(P, R) ring × slab volumes (the denominators of X)."""
        return np.broadcast_to(self.ring_areas * self.slab_thickness, (self.n_planes, self.n_rings))

    @property
    def liquid_volume(self) -> float:
        """Liquid volume of the empty cylinder, π R² H."""
        return math.pi * self.tank_radius**2 * self.liquid_height

    def check_same(self, other: ErtLayout, what: str = "layout") -> None:
        """Raise if two layouts differ (e.g. averaging frames from different set-ups)."""
        if self != other:
            diffs = [
                f"{k}: {a!r} != {b!r}"
                for k, a, b in (
                    (k, getattr(self, k), getattr(other, k)) for k in self.to_mapping_keys()
                )
                if a != b
            ]
            raise ValueError(f"mismatched {what}: " + "; ".join(diffs))

    @staticmethod
    def to_mapping_keys() -> tuple[str, ...]:
        return (
            "tank_radius", "liquid_height", "plane_heights", "slab_thickness", "n_rings",
            "ring_spacing",
        )
