"""The tank's liquid as an OpenCASCADE solid in gmsh: tank minus baffles minus impeller,
split conformally into a rotor (the MRF zone) and a stator, boundary surfaces named.

Why OCC booleans: one model gives both the volume mesh and the wall surfaces, so the
LIGGGHTS walls are the CFD mesh's own boundary triangles and particles can never stand
outside the fluid mesh while inside the walls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from stirtank_orchestrator.geometry.tank import (
    BAFFLES,
    BOTTOM,
    IMPELLER,
    ROTOR,
    SHAFT,
    STATOR,
    TANK,
    TOP,
    TankGeometry,
)


@dataclass
class LiquidModel:
    """gmsh entity tags of the built model."""

    volumes: dict[str, list[int]] = field(default_factory=dict)  # rotor / stator
    surfaces: dict[str, list[int]] = field(default_factory=dict)  # patch -> surface tags
    liquid_volume: float = 0.0  # m3, from OCC


def _impeller(occ, g: TankGeometry) -> list[tuple[int, int]]:
    """Hub, shaft and blades, fused into one solid."""
    assert g.blade is not None
    b = g.blade
    hub = occ.addCylinder(0, 0, g.clearance - 0.5 * g.hub_height, 0, 0, g.hub_height,
                          g.hub_radius)
    top = 1.1 * g.liquid_height  # the shaft pierces the free surface
    shaft = occ.addCylinder(0, 0, g.clearance, 0, 0, top - g.clearance, g.shaft_radius)
    blades = []
    for k in range(g.n_blades):
        box = occ.addBox(b.root, -0.5 * b.thickness, -0.5 * b.width, b.tip - b.root,
                         b.thickness, b.width)
        occ.rotate([(3, box)], 0, 0, 0, 1, 0, 0, b.tilt)
        occ.translate([(3, box)], 0, 0, g.clearance)
        occ.rotate([(3, box)], 0, 0, 0, 0, 0, 1, 2 * math.pi * k / g.n_blades)
        blades.append((3, box))
    fused, _ = occ.fuse([(3, hub)], [(3, shaft), *blades])
    return fused


def _baffles(occ, g: TankGeometry) -> list[tuple[int, int]]:
    out = []
    for k in range(g.n_baffles):
        box = occ.addBox(g.baffle_inner, -0.5 * g.baffle_thickness, 0,
                         g.baffle_outer - g.baffle_inner, g.baffle_thickness, g.liquid_height)
        # baffles sit between the blades' rest positions (45 deg for 4 and 4)
        occ.rotate([(3, box)], 0, 0, 0, 0, 0, 1, 2 * math.pi * (k + 0.5) / g.n_baffles)
        out.append((3, box))
    return out


def build(gmsh, g: TankGeometry) -> LiquidModel:
    """Build the liquid in the current gmsh model; name volumes and boundary surfaces."""
    occ = gmsh.model.occ
    tank = occ.addCylinder(0, 0, 0, 0, 0, g.liquid_height, g.radius)
    tools = _baffles(occ, g) + (_impeller(occ, g) if g.stirred else [])
    liquid = occ.cut([(3, tank)], tools)[0] if tools else [(3, tank)]
    if g.stirred:
        z0, z1 = g.mrf_z
        zone = occ.addCylinder(0, 0, z0, 0, 0, z1 - z0, g.mrf_radius)
        pieces, _ = occ.fragment(liquid, [(3, zone)])
        occ.synchronize()
        # the zone's piece inside the impeller is not liquid: drop it
        keep, drop = [], []
        for dim, tag in pieces:
            com = occ.getCenterOfMass(dim, tag)
            inside_impeller = _in_impeller(g, com) and occ.getMass(dim, tag) < 0.5 * (
                math.pi * g.mrf_radius**2 * g.mrf_height)
            (drop if inside_impeller else keep).append((dim, tag))
        if drop:
            occ.remove(drop, recursive=True)
        liquid = keep
    occ.synchronize()
    model = LiquidModel()
    for dim, tag in liquid:
        x0, y0, z0, x1, y1, z1 = gmsh.model.getBoundingBox(dim, tag)
        tol = 1e-3 * g.radius  # OCC bounding boxes are padded by the modelling tolerance
        in_zone = g.stirred and max(abs(x0), abs(x1), abs(y0), abs(y1)) <= g.mrf_radius + tol \
            and z0 >= g.mrf_z[0] - tol and z1 <= g.mrf_z[1] + tol
        model.volumes.setdefault(ROTOR if in_zone else STATOR, []).append(tag)
        model.liquid_volume += occ.getMass(dim, tag)
    model.surfaces = _classify_surfaces(gmsh, g, liquid)
    return model


def _in_impeller(g: TankGeometry, point: tuple[float, float, float]) -> bool:
    x, y, z = point
    return math.hypot(x, y) < g.tip_radius and abs(z - g.clearance) < 0.5 * g.mrf_height


def _classify_surfaces(gmsh, g: TankGeometry, volumes: list[tuple[int, int]]
                       ) -> dict[str, list[int]]:
    """Name each outer surface of the liquid by where it lies; shared ones are internal."""
    count: dict[int, int] = {}
    for dim, tag in volumes:
        for _, s in gmsh.model.getBoundary([(dim, tag)], oriented=False, combined=False):
            count[abs(s)] = count.get(abs(s), 0) + 1
    eps = 1e-3 * g.radius  # OCC bounding boxes are padded by the modelling tolerance
    names: dict[str, list[int]] = {}
    for s, n in sorted(count.items()):
        if n > 1:
            continue  # rotor/stator interface: internal faces
        x0, y0, z0, x1, y1, z1 = gmsh.model.getBoundingBox(2, s)
        r_max = max(math.hypot(x, y) for x in (x0, x1) for y in (y0, y1))
        r_in = max(abs(x0), abs(x1), abs(y0), abs(y1))
        if z0 > g.liquid_height - eps:
            name = TOP
        elif g.inflow and z1 < eps:
            name = BOTTOM  # the distributor: one patch under the whole liquid
        elif r_in > g.radius - eps or (z1 < eps and r_max > g.baffle_outer):
            name = TANK
        elif g.stirred and r_in <= g.shaft_radius + eps and z0 >= g.hub_top - eps:
            name = SHAFT
        elif g.stirred and r_max <= g.tip_radius * 1.5 and z1 <= g.mrf_z[1] + eps:
            name = IMPELLER
        elif z1 < eps:
            name = TANK  # bottom pieces between the baffles
        else:
            name = BAFFLES
        names.setdefault(name, []).append(s)
    return names
