"""The tank's solids as closed, outward-facing triangle shells, straight from the numbers.

Why analytic shells as well as the OCC model: snappyHexMesh needs one surface per patch
(and a closed MRF cylinder for its cell zone) that may run past the liquid (the tank tube
and the baffles poke through the bottom and the free surface, so the background mesh's
flat faces make the bottom and the surface exactly). Boxes and cylinders are placed with
the same transforms as ``geometry.occ``, so both meshers see one tank.

The LIGGGHTS walls (``liggghts_walls``) are coarser shells of the same solids: LIGGGHTS'
mesh fixes cost time per triangle every step and every ``run``, so the DEM gets a few
hundred triangles (tank wall and bottom are analytic primitives in the script, not here)
instead of the CFD boundary's thousands.
"""

from __future__ import annotations

import math

import numpy as np

from stirtank_orchestrator.geometry.tank import BAFFLES, IMPELLER, SHAFT, TANK, TankGeometry

#: segments around a cylinder (the tank wall: chord sag R (1 - cos(pi/n)) = 0.03 % of R)
SEGMENTS = 96
#: solids that end at the bottom or the surface are drawn this fraction of H beyond it
OVERHANG = 0.05
#: fewest segments around the DEM's hub and shaft
DEM_SEGMENTS = 24
#: most chord sag of a DEM cylinder, in particle diameters: a bead then stands at most
#: this much closer to the true (CFD) surface than a round wall would allow, far less
#: than its radius, so its centre stays in the liquid (thesis hub, r = 11 mm, 24
#: segments: 0.094 mm = 0.047 d_p for 2 mm beads; shaft, r = 5 mm: 0.021 d_p)
DEM_SAG = 0.05
#: smallest angle [deg] of a turning DEM wall triangle: twice the 0.5 deg below which
#: LIGGGHTS 3.8 warns that a moving mesh "will not parallelize well"
DEM_MIN_ANGLE = 1.0


def _rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def box(lo: tuple[float, float, float], size: tuple[float, float, float]) -> np.ndarray:
    """(12, 3, 3) triangles of an axis-aligned box, normals outward."""
    x0, y0, z0 = lo
    dx, dy, dz = size
    p = np.array([[x0 + dx * i, y0 + dy * j, z0 + dz * k]
                  for k in (0, 1) for j in (0, 1) for i in (0, 1)], dtype=float)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2),
             (1, 3, 7, 5)]
    tris = [p[list(t)] for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return np.array(tris)


def cylinder(radius: float, z0: float, z1: float, caps: tuple[bool, bool] = (True, True),
             n: int = SEGMENTS, rings: int = 1) -> np.ndarray:
    """Triangles of a cylinder about z, normals outward; ``caps`` (bottom, top); the side
    in ``rings`` bands along z."""
    t = 2 * math.pi * np.arange(n + 1) / n
    ring = np.stack([radius * np.cos(t), radius * np.sin(t)], axis=1)
    z = np.linspace(z0, z1, rings + 1)
    tris = []
    for i in range(n):
        for lo, hi in zip(z[:-1], z[1:], strict=True):
            a0, a1 = (*ring[i], lo), (*ring[i + 1], lo)
            b0, b1 = (*ring[i], hi), (*ring[i + 1], hi)
            tris += [(a0, a1, b1), (a0, b1, b0)]
        a0, a1 = (*ring[i], z0), (*ring[i + 1], z0)
        b0, b1 = (*ring[i], z1), (*ring[i + 1], z1)
        if caps[0]:
            tris.append(((0.0, 0.0, z0), a1, a0))
        if caps[1]:
            tris.append(((0.0, 0.0, z1), b0, b1))
    return np.array(tris, dtype=float)


def blades(g: TankGeometry) -> np.ndarray:
    """The pitched blade boxes, turned into place as in ``geometry.occ``."""
    assert g.blade is not None
    b = g.blade
    one = box((b.root, -0.5 * b.thickness, -0.5 * b.width),
              (b.tip - b.root, b.thickness, b.width))
    one = one @ _rot_x(b.tilt).T + np.array([0.0, 0.0, g.clearance])
    return np.concatenate([one @ _rot_z(2 * math.pi * k / g.n_blades).T
                           for k in range(g.n_blades)])


def baffles(g: TankGeometry, overhang: float = OVERHANG) -> np.ndarray:
    """Baffle boxes over the full liquid height plus ``overhang`` x H at both ends."""
    dz = overhang * g.liquid_height
    one = box((g.baffle_inner, -0.5 * g.baffle_thickness, -dz),
              (g.baffle_outer - g.baffle_inner, g.baffle_thickness, g.liquid_height + 2 * dz))
    return np.concatenate([one @ _rot_z(2 * math.pi * (k + 0.5) / g.n_baffles).T
                           for k in range(g.n_baffles)])


def snappy_surfaces(g: TankGeometry) -> dict[str, np.ndarray]:
    """patch name -> triangles: the open tank tube, baffles, impeller (hub + blades), shaft."""
    dz = OVERHANG * g.liquid_height
    out = {TANK: cylinder(g.radius, -dz, g.liquid_height + dz, caps=(False, False))}
    if g.n_baffles:
        out[BAFFLES] = baffles(g)
    if g.stirred:
        hub = cylinder(g.hub_radius, g.clearance - 0.5 * g.hub_height, g.hub_top)
        out[IMPELLER] = np.concatenate([hub, blades(g)])
        out[SHAFT] = cylinder(g.shaft_radius, g.clearance, g.liquid_height + dz)
    return out


def mrf_cylinder(g: TankGeometry) -> np.ndarray:
    """The closed MRF zone cylinder (its inside becomes the rotor cell zone)."""
    z0, z1 = g.mrf_z
    return cylinder(g.mrf_radius, z0, z1)


def chord_sag(radius: float, n: int) -> float:
    """Largest gap [m] between a circle and its inscribed regular n-gon."""
    return radius * (1.0 - math.cos(math.pi / n))


def dem_segments(radius: float, d_p: float) -> int:
    """Segments for a DEM cylinder: at least ``DEM_SEGMENTS``, sag <= ``DEM_SAG`` d_p."""
    n = DEM_SEGMENTS
    while chord_sag(radius, n) > DEM_SAG * d_p:
        n += 1
    return n


def liggghts_walls(g: TankGeometry, d_p: float) -> dict[str, np.ndarray]:
    """LIGGGHTS mesh wall file -> triangles: baffles, impeller (hub, blades and shaft).

    The tank wall and bottom are LIGGGHTS primitives (exact and cheap), the free surface
    too; so the meshes stop at z = 0 and z = H. The shaft is an open tube from the hub's
    top to the surface (its ends are inside the hub and on the surface wall).
    """
    out = {}
    if g.n_baffles:
        out["baffles"] = baffles(g, overhang=0.0)
    if g.stirred:
        hub = cylinder(g.hub_radius, g.clearance - 0.5 * g.hub_height, g.hub_top,
                       n=dem_segments(g.hub_radius, d_p))
        n = dem_segments(g.shaft_radius, d_p)
        chord = 2 * g.shaft_radius * math.sin(math.pi / n)
        length = g.liquid_height - g.hub_top
        rings = math.ceil(length * math.tan(math.radians(DEM_MIN_ANGLE)) / chord)
        shaft = cylinder(g.shaft_radius, g.hub_top, g.liquid_height, caps=(False, False),
                         n=n, rings=rings)
        out["impeller"] = np.concatenate([hub, blades(g), shaft])
    return out


def _loop(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = len(points)
    return points, np.stack([np.arange(n), (np.arange(n) + 1) % n], axis=1)


def rim_edges(g: TankGeometry) -> tuple[np.ndarray, np.ndarray]:
    """(points, edges) where the solids meet the bottom and the free surface.

    These edges lie in no single surface (the bottom and the surface are the background
    mesh's faces), so snappyHexMesh would round them off without being told.
    """
    loops = []
    t = 2 * math.pi * np.arange(SEGMENTS) / SEGMENTS
    circle = np.stack([np.cos(t), np.sin(t), np.zeros_like(t)], axis=1)
    for z in (0.0, g.liquid_height):
        loops.append(circle * [g.radius, g.radius, 0] + [0, 0, z])
        for k in range(g.n_baffles):
            corners = np.array([[g.baffle_inner, -0.5 * g.baffle_thickness, z],
                                [g.baffle_outer, -0.5 * g.baffle_thickness, z],
                                [g.baffle_outer, 0.5 * g.baffle_thickness, z],
                                [g.baffle_inner, 0.5 * g.baffle_thickness, z]])
            loops.append(corners @ _rot_z(2 * math.pi * (k + 0.5) / g.n_baffles).T)
    if g.stirred:
        loops.append(circle * [g.shaft_radius, g.shaft_radius, 0] + [0, 0, g.liquid_height])
    points, edges, offset = [], [], 0
    for loop in loops:
        p, e = _loop(loop)
        points.append(p)
        edges.append(e + offset)
        offset += len(p)
    return np.concatenate(points), np.concatenate(edges)
