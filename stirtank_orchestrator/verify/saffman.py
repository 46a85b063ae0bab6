"""Scene ``saffman``: frozen particles in a prescribed linear shear u = (G z, 0, 0).

The shear box is Couette flow between a resting bottom and a moving top wall, periodic
in x and y, so the initial field is the exact steady solution; the particles have no
integrator (position, velocity and spin stay as set). After one coupling step the solver's
own per-particle force log (forceLog) is compared with Eq. 23 at the particle's cell
centre, where the cell value of u and curl u = (0, G, 0) are exact.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from stirtank_orchestrator.liggghts.scripts import write_box_script
from stirtank_orchestrator.openfoam.dictionaries import box_block_mesh
from stirtank_orchestrator.physics import forces as phys
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    SceneResult,
    periodic_column_patches,
    rel_err,
    scratch_case,
    write_common_dicts,
    write_patch_fields,
)

DEFAULTS = SceneParameters(cell_size=0.004, g=0.0)
TARGET = 1e-6  # same formula, exact inputs: round-off only
SHEAR_RATE = 20.0  # G [1/s]
CELLS = 5


@dataclass(frozen=True)
class Frozen:
    """A particle held at a cell centre (i, j, k) with a set velocity, or spinning in place
    (``fix move rotate`` about its centre: then ``v`` must be zero)."""

    cell: tuple[int, int, int]
    v: tuple[float, float, float]
    omega: tuple[float, float, float] = (0.0, 0.0, 0.0)


def cell_centre(p: SceneParameters, cell: Sequence[int]) -> np.ndarray:
    return (np.asarray(cell, float) + 0.5) * p.cell_size


def shear_u(z: float) -> np.ndarray:
    return np.array([SHEAR_RATE * z, 0.0, 0.0])


def read_force_log(case: Path) -> tuple[list[str], np.ndarray]:
    """(column names, rows) of the solver's postProcessing/particleForces.dat."""
    lines = (case / "postProcessing" / "particleForces.dat").read_text().splitlines()
    names = lines[0].lstrip("#").split()
    return names, np.loadtxt(lines[1:], ndmin=2)


def column(names: list[str], rows: np.ndarray, atom: int, name: str) -> np.ndarray:
    """The last logged (x, y, z) of ``name`` for atom id ``atom``."""
    row = rows[rows[:, names.index("id")] == atom][-1]
    i = names.index(name + "x")
    return row[i : i + 3]


def run_frozen_in_shear(case: Path, p: SceneParameters, particles: Sequence[Frozen],
                        force_models: str, coeffs: str = "", spin: bool = False,
                        steps: int = 1, free: bool = False) -> tuple[list[str], np.ndarray]:
    """Write and run the shear box for ``steps`` coupling steps (particles frozen unless
    ``free``); return the force log."""
    h = p.cell_size
    top = CELLS * h
    lo, hi = (0.0, 0.0, 0.0), (top, top, top)
    patches = periodic_column_patches(
        ("type fixedValue; value uniform (0 0 0);", "type zeroGradient;"),
        (f"type fixedValue; value uniform ({SHEAR_RATE * top!r} 0 0);", "type zeroGradient;"),
    )
    box_block_mesh(case, lo, hi, (CELLS, CELLS, CELLS), patches)
    write_common_dicts(
        case, replace(p, end_time=steps * p.dt_cfd), write_every=10**9,
        force_models=force_models,
        extra_coupling=f"forceLog {len(particles)};\nspinCoupling {str(spin).lower()};\n"
        + coeffs,
    )
    write_patch_fields(case, patches)
    _write_shear_field(case, h)
    lines = []
    for fz in particles:
        x, y, z = (float(c) for c in cell_centre(p, fz.cell))
        lines.append(f"create_atoms 1 single {x!r} {y!r} {z!r} units box")
    lines.append(f"set group all diameter {p.dp!r} density {p.rho_p!r}")
    for n, fz in enumerate(particles, start=1):
        lines.append(f"group p{n} id {n}")
        lines.append(f"velocity p{n} set {fz.v[0]!r} {fz.v[1]!r} {fz.v[2]!r} units box")
        rate = float(np.linalg.norm(fz.omega))
        if rate > 0:
            # fix move rotate about the particle's own centre: it spins in place (v = 0)
            x, y, z = (float(c) for c in cell_centre(p, fz.cell))
            axis = " ".join(repr(float(c) / rate) for c in fz.omega)
            lines.append(f"fix spin{n} p{n} move rotate {x!r} {y!r} {z!r} {axis} "
                         f"{2 * math.pi / rate!r} units box")
    write_box_script(
        case / "in.liggghts", lo, hi, periodic="xy", dem_time_step=p.dt_dem,
        particles="\n".join(lines), contact=p.contact, gravity=(0, 0, -p.g),
        dump_every=p.dem_steps, spin_coupling=spin, integrate=free,
        implicit_drag=p.implicit_particle_drag,
    )
    run_tool(case, ["blockMesh"])
    run_solver(case, p.n_procs)
    return read_force_log(case)


def _write_shear_field(case: Path, h: float) -> None:
    """0/U internal field = G z at the cell centres (blockMesh order: x fastest, z slowest)."""
    values = []
    for k in range(CELLS):
        ux = SHEAR_RATE * (k + 0.5) * h
        values.extend([f"({ux!r} 0 0)"] * (CELLS * CELLS))
    path = case / "0" / "U"
    text = path.read_text().replace(
        "internalField   uniform (0 0 0);",
        f"internalField   nonuniform List<vector> {len(values)}\n(\n" + "\n".join(values)
        + "\n);",
    )
    path.write_text(text)


def run(params: SceneParameters, keep: Path | None = None) -> SceneResult:
    p = params.validated()
    particle = Frozen(cell=(2, 2, 2), v=(0.0, 0.0, -0.05))
    t0 = time.perf_counter()
    with scratch_case(keep) as case:
        names, rows = run_frozen_in_shear(case, p, [particle], "Saffman")
    x = cell_centre(p, particle.cell)
    u = shear_u(x[2])
    curl = np.array([0.0, SHEAR_RATE, 0.0])
    ref = phys.saffman(p.dp, p.rho_f, p.mu, u, np.array(particle.v), curl)
    got = column(names, rows, 1, "Saffman")
    seen_curl = column(names, rows, 1, "curlU")
    measured = {"saffman_x": float(got[0]), "saffman_z": float(got[2]),
                "curl_u_y": float(seen_curl[1])}
    reference = {"saffman_x": float(ref[0]), "saffman_z": float(ref[2]),
                 "curl_u_y": SHEAR_RATE}
    errors = {k: rel_err(measured[k], reference[k]) for k in reference}
    return SceneResult(
        scene="saffman",
        parameters={**asdict(p), "shear_rate": SHEAR_RATE, "particle_velocity": particle.v},
        measured=measured, reference=reference, relative_error=errors,
        target={k: TARGET for k in reference},
        wall_time_s=time.perf_counter() - t0,
        notes=[f"u = ({SHEAR_RATE} z, 0, 0) Couette field, particle frozen at the centre "
               f"of cell {particle.cell}, |u - v| = "
               f"{math.dist(u, particle.v):.4f} m/s; Eq. 23 at the cell centre"],
    )
