"""The DEM's walls: tank tube and bottom as LIGGGHTS primitives, baffles and impeller as
coarse analytic meshes. Beads thrown at them in LIGGGHTS alone (the case's own script, no
fluid) stay in the liquid, and press into a wall no deeper than a Hertz impact can."""

import math
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from stirtank_orchestrator.case.insertion import batches
from stirtank_orchestrator.case.liggghts_script import write_script, write_walls
from stirtank_orchestrator.case_model import plan
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.geometry.surfaces import chord_sag, dem_segments
from stirtank_orchestrator.geometry.tank import TankGeometry

G = 9.81
V0 = 2.0  # m/s outward and 2 m/s up (y > 0) or down (y < 0): every wall gets hit
STEPS = 6000  # 0.12 s at 2e-5 s: several crossings of the settling tank, and in the
# demo tank a bead thrown down from the band reaches the bottom without help (0.31 m)
DUMP = 4  # steps between frames: a wall contact lasts ~10 steps


def test_dem_cylinders_sag_at_most_a_twentieth_of_a_bead():
    # thesis hub, r = 11 mm, 2 mm beads: 24 segments sag 11 (1 - cos 7.5 deg) = 0.094 mm
    assert dem_segments(0.011, 0.002) == 24
    assert chord_sag(0.011, 24) == pytest.approx(9.4106e-5, rel=1e-4)
    # 0.2 mm beads: sag <= 10 um needs cos(pi/n) >= 1 - 1e-5/0.011, n >= 73.7
    assert dem_segments(0.011, 0.0002) == 74
    assert chord_sag(0.011, 74) <= 1e-5 < chord_sag(0.011, 73)


def _spec(preset: str, count: int):
    data = preset_data(preset)
    data["particles"] = {**data.get("particles", {}), "weight_fraction": None, "count": count}
    data["schedule"] = {**data.get("schedule", {}), "insertion_start": 0.0,
                        "insertion_duration": 0.002, "initial_flow": "none"}
    return validate(data, source=f"{preset} thrown at the walls")


def _throw(case: Path, spec) -> np.ndarray:
    """Frames (n_frames, n, 4: id x y z) of beads thrown at the walls after insertion."""
    if shutil.which("liggghts") is None:
        pytest.fail("liggghts is missing: run `make toolchain`")
    geo, pl = TankGeometry.from_spec(spec), plan(spec)
    case.mkdir()
    script = write_script(case, spec, geo, pl, write_walls(case, spec, geo)).read_text()
    lines = [ln for ln in script.splitlines() if not ln.startswith(("fix cfd", "dump"))]
    # the insertion batches the coupled solver would define (LIGGGHTS alone here)
    lines += [b.command for b in batches(spec, geo, pl)]
    lines += [
        f"run {DUMP * math.ceil(0.003 / pl.dem_dt / DUMP)}",  # every bead in, at rest
        "variable r atom sqrt(x*x+y*y)",
        f"variable vx atom {V0}*x/v_r",
        f"variable vy atom {V0}*y/v_r",
        f"variable vz atom {V0}*(2*(y>0)-1)",
        "velocity all set v_vx v_vy v_vz",
        f"dump out all custom {DUMP} out.dump id x y z",
        f"run {STEPS}",
    ]
    (case / "in.throw").write_text("\n".join(lines) + "\n")
    proc = subprocess.run(["liggghts", "-in", "in.throw", "-log", "log.throw", "-screen",
                           "screen.throw", "-echo", "none"], cwd=case, capture_output=True,
                          text=True, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, (case / "screen.throw").read_text()[-2000:]
    frames = (case / "out.dump").read_text().split("ITEM: TIMESTEP\n")[1:]
    out = [np.array(f.split("\n", 8)[8].split(), float).reshape(-1, 4) for f in frames]
    assert len(out) == STEPS // DUMP + 1
    assert {len(f) for f in out} == {spec.particles.count}  # none lost, none added
    return np.array([f[np.argsort(f[:, 0])] for f in out])


def _hertz_wall_overlap(spec, speed: float) -> float:
    """Deepest overlap of a sphere hitting a flat wall of its own material (Johnson 1985):
    (15 m v^2 / (16 E* sqrt(r)))^(2/5), E* = Y / (2 (1 - nu^2))."""
    p = spec.particles
    m = p.density * math.pi * p.diameter**3 / 6
    e_star = p.youngs_modulus / (2 * (1 - p.poisson_ratio**2))
    return (15 * m * speed**2 / (16 * e_star * math.sqrt(0.5 * p.diameter))) ** 0.4


def test_thrown_beads_stay_inside_the_primitive_tube_bottom_and_surface(tmp_path):
    """Settling tank (r = 25 mm, H = 0.15 m, only primitives): no energy source, so a bead
    is no faster than sqrt(2 V0^2 + 2 g H) = 3.31 m/s, or sqrt(2) times that after a
    bead-bead collision handed it both beads' energy (4.68 m/s); each wall is hit and
    none is pressed deeper than a Hertz impact at that speed (0.138 d_p)."""
    spec = _spec("settling", 100)
    frames = _throw(tmp_path / "c", spec)
    rp, big_r, h = 0.5 * spec.particles.diameter, spec.tank.radius, spec.tank.liquid_height
    assert (big_r, h) == (0.025, 0.15)
    x, y, z = frames[..., 1], frames[..., 2], frames[..., 3]
    speed = math.sqrt(2) * math.sqrt(2 * V0**2 + 2 * G * h)
    bound = _hertz_wall_overlap(spec, speed)
    assert speed == pytest.approx(4.68, abs=0.01)
    assert bound / spec.particles.diameter == pytest.approx(0.138, abs=0.001)
    overlaps = {"tube": np.hypot(x, y).max() + rp - big_r, "bottom": rp - z.min(),
                "surface": z.max() + rp - h}
    for wall, depth in overlaps.items():
        assert 0.0 < depth <= bound, (wall, depth, bound)  # touched, not passed


def _baffle_gap(spec, geo, x, y) -> np.ndarray:
    """Distance [m] of points from the nearest baffle box (z inside the liquid)."""
    gaps = []
    for k in range(geo.n_baffles):
        a = 2 * math.pi * (k + 0.5) / geo.n_baffles
        u, w = math.cos(a) * x + math.sin(a) * y, -math.sin(a) * x + math.cos(a) * y
        du = np.maximum(np.maximum(geo.baffle_inner - u, u - geo.baffle_outer), 0.0)
        dw = np.maximum(np.abs(w) - 0.5 * geo.baffle_thickness, 0.0)
        gaps.append(np.hypot(du, dw))
    return np.min(gaps, axis=0)


def test_thrown_beads_stay_out_of_the_baffles_and_the_turning_impeller(tmp_path):
    """Demo tank: beads thrown from the band below the surface at the baffle meshes, the
    tank tube, the bottom (through the turning impeller) and the surface. None leaves or
    enters a solid. The blades can speed a bead up to (1 + e) u_tip on top of its own
    speed: no wall is pressed deeper than a Hertz impact at sqrt(2) (V0 sqrt(2) +
    sqrt(2 g H)) + (1 + e) u_tip (sqrt(2): one bead-bead collision)."""
    spec = _spec("demo", 200)
    geo, pl = TankGeometry.from_spec(spec), plan(spec)
    frames = _throw(tmp_path / "c", spec)
    script = (tmp_path / "c" / "in.throw").read_text()
    assert re.search(r"^fix spin all move/mesh mesh impeller rotate", script, re.M)
    rp, big_r, h = 0.5 * spec.particles.diameter, spec.tank.radius, spec.tank.liquid_height
    x, y, z = frames[..., 1], frames[..., 2], frames[..., 3]
    u_tip = pl.omega * geo.tip_radius
    speed = (math.sqrt(2) * (V0 * math.sqrt(2) + math.sqrt(2 * G * h))
             + (1 + spec.particles.restitution) * u_tip)
    bound = _hertz_wall_overlap(spec, speed)
    assert bound < rp  # every centre stays in the liquid
    r = np.hypot(x, y)
    gap = _baffle_gap(spec, geo, x, y)
    assert 0.0 < rp - gap.min() <= bound  # baffle meshes hit, not passed
    assert 0.0 < r.max() + rp - big_r <= bound
    assert 0.0 < rp - z.min() <= bound
    assert z.max() + rp - h <= bound
    # the hub and the shaft (polygons inscribed in their circles: the sag only adds room)
    # (off the end edges by a radius: there a bead may lean on the rim)
    hub = (z > geo.clearance - 0.5 * geo.hub_height + rp) & (z < geo.hub_top - rp)
    shaft = z >= geo.hub_top + rp
    assert r[hub].min(initial=1.0) >= geo.hub_radius + rp - bound - chord_sag(
        geo.hub_radius, dem_segments(geo.hub_radius, spec.particles.diameter))
    assert r[shaft].min() >= geo.shaft_radius + rp - bound - chord_sag(
        geo.shaft_radius, dem_segments(geo.shaft_radius, spec.particles.diameter))


def test_a_reused_mesh_gets_fresh_walls_not_an_older_case_s(tmp_path):
    """Walls follow the geometry and d_p, not the mesh folder: rewriting a case whose mesh
    is reused drops wall files an older writer left (the CFD boundary's tank.stl)."""
    from stirtank_orchestrator.case.writer import write_case

    case = tmp_path / "c"
    spec = _spec("demo", 50)
    write_case(case, spec)
    (case / "meshes" / "tank.stl").write_text("solid tank\nendsolid tank\n")
    data = spec.model_dump()
    data["particles"]["count"] = 60  # the same mesh key
    again = write_case(case, validate(data, source="recount"))
    assert not again.remeshed
    assert sorted(p.name for p in (case / "meshes").glob("*.stl")) == ["baffles.stl",
                                                                      "impeller.stl"]
    script = (case / "in.liggghts").read_text()
    assert "tank.stl" not in script
    coupling = (case / "constant" / "couplingProperties").read_text()
    assert sum(int(n) for n in re.findall(r"^\s+count\s+(\d+);", coupling, re.M)) == 60
