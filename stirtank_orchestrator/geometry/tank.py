"""The stirred tank as plain numbers: every solid that stands in the liquid, in metres.

Why a separate frozen record: the gmsh model, the snappyHexMesh surfaces, the LIGGGHTS
walls and the liquid-volume count must all describe the same tank; they all read it
from here, so none can drift from the others.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from stirtank_orchestrator.case_model.derived import blade_box, blade_half_height, blade_tip_radius
from stirtank_orchestrator.case_model.model import CaseSpec

#: patch names shared by the CFD mesh, the fields and the LIGGGHTS walls
TANK, BAFFLES, IMPELLER, SHAFT, TOP = "tank", "baffles", "impeller", "shaft", "top"
#: the bottom as its own patch: only with an inflow (tank.inflow > 0), else part of TANK
BOTTOM = "bottom"
ROTOR, STATOR = "rotor", "stator"


@dataclass(frozen=True)
class Blade:
    """One blade box before it is turned into place (root inside the hub)."""

    root: float  # radius where the box starts [m]
    tip: float  # radius of its flat outer end [m]
    width: float  # along its chord [m]
    thickness: float  # [m]
    tilt: float  # rotation about the radial axis from a vertical blade [rad]


@dataclass(frozen=True)
class TankGeometry:
    radius: float
    liquid_height: float
    n_baffles: int
    baffle_inner: float  # radius of the baffles' inner edges
    baffle_outer: float  # radius of their outer edges (wall - gap)
    baffle_thickness: float
    stirred: bool
    #: liquid enters through the bottom (patch BOTTOM) and leaves through the top
    inflow: bool = False
    clearance: float = 0.0
    n_blades: int = 0
    blade: Blade | None = None
    hub_radius: float = 0.0
    hub_height: float = 0.0
    shaft_radius: float = 0.0
    blade_half_height: float = 0.0
    tip_radius: float = 0.0
    mrf_radius: float = 0.0
    mrf_height: float = 0.0
    #: +1 clockwise seen from above (rotation about -z), -1 counter-clockwise
    sense: int = 1

    @classmethod
    def from_spec(cls, spec: CaseSpec) -> TankGeometry:
        t, b = spec.tank, spec.baffles
        common = dict(
            radius=t.radius, liquid_height=t.liquid_height, n_baffles=b.count,
            baffle_inner=t.radius - b.wall_gap - b.width, baffle_outer=t.radius - b.wall_gap,
            baffle_thickness=b.thickness, inflow=t.inflow > 0,
        )
        imp, mrf = spec.impeller, spec.mrf
        if imp is None or mrf is None:
            return cls(stirred=False, **common)
        length, width, thick = blade_box(imp)
        sense = 1 if imp.rotation == "clockwise" else -1
        # A vertical blade (chord along z) tilted about its radial axis by 90 deg - pitch;
        # the sign makes the blade's leading face push liquid down (down-pumping) for the
        # chosen sense of rotation.
        tilt = sense * math.radians(90.0 - imp.pitch_angle)
        root = 0.5 * imp.diameter - length
        return cls(
            stirred=True, clearance=imp.clearance, n_blades=imp.blades,
            blade=Blade(root, 0.5 * imp.diameter, width, thick, tilt),
            hub_radius=0.5 * imp.hub_diameter, hub_height=imp.hub_height,
            shaft_radius=0.5 * imp.shaft_diameter, blade_half_height=blade_half_height(imp),
            tip_radius=blade_tip_radius(imp), mrf_radius=mrf.radius, mrf_height=mrf.height,
            sense=sense, **common,
        )

    @property
    def axis(self) -> tuple[float, float, float]:
        """The rotation axis with the sense of rotation folded in (right-hand rule)."""
        return (0.0, 0.0, -1.0) if self.sense > 0 else (0.0, 0.0, 1.0)

    @property
    def mrf_z(self) -> tuple[float, float]:
        return (self.clearance - 0.5 * self.mrf_height, self.clearance + 0.5 * self.mrf_height)

    @property
    def hub_top(self) -> float:
        return self.clearance + 0.5 * self.hub_height


def patch_names(geo: TankGeometry) -> list[str]:
    """The boundary patches of the tank's mesh, whichever mesher made it."""
    return [TANK, TOP] + ([BOTTOM] if geo.inflow else []) + (
        [BAFFLES] if geo.n_baffles else []) + ([SHAFT, IMPELLER] if geo.stirred else [])
