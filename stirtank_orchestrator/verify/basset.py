"""Scene ``basset``: the solver's window + tail Basset force against the full history integral.

A frozen particle sits in a duct whose fluid velocity is set uniformly by the inlet,
u(t) = a t (a start from rest) and u(t) = A sin(2 pi t / T); the solver logs, every
coupling step, the particle's sampled u - v + d^2/24 lap(u) and its Basset force. The
reference is a direct quadrature of the whole history integral of that logged sample
(physics.forces.basset_direct), plus the exact 2 c_B a sqrt(t) for the ramp. The history
written at two checkpoints must hold the same number of values per particle.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from stirtank_orchestrator.liggghts.scripts import write_box_script
from stirtank_orchestrator.openfoam.dictionaries import BOX_FACES, Patch, box_block_mesh
from stirtank_orchestrator.physics import forces as phys
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    SceneResult,
    rel_err,
    scratch_case,
    write_common_dicts,
    write_patch_fields,
)
from stirtank_orchestrator.verify.saffman import read_force_log

DEFAULTS = SceneParameters(cell_size=0.004, g=0.0, dp=0.001, end_time=0.3)
TARGET = 0.01
RESTART_TARGET = 1e-6  # fluid fields are written with 10 digits
RAMP = 0.5  # a [m/s2]
SINE = (0.05, 0.1)  # A [m/s], T [s]
CELLS = (5, 3, 3)


def inlet_table(kind: str, end: float, dt: float) -> str:
    """uniformFixedValue table of the inlet velocity, one point per coupling step."""
    t = np.arange(0.0, end + 2 * dt, dt)
    u = RAMP * t if kind == "ramp" else SINE[0] * np.sin(2 * math.pi * t / SINE[1])
    rows = " ".join(f"({ti!r} ({ui!r} 0 0))" for ti, ui in zip(t.tolist(), u.tolist(),
                                                            strict=True))
    return f"type uniformFixedValue; uniformValue table ({rows});"


def duct_patches(inlet_u: str) -> list[Patch]:
    """Inlet at x min, open outlet at x max, periodic sides: u is uniform, set by the inlet."""
    def cyc(a: str, b: str) -> Patch:
        return Patch(a, "cyclic", "type cyclic;", "type cyclic;", BOX_FACES[a],
                     f"        neighbourPatch {b};\n")
    return [
        Patch("inlet", "patch", inlet_u, "type zeroGradient;", BOX_FACES["xmin"]),
        Patch("outlet", "patch", "type zeroGradient;",
              "type fixedValue; value uniform 0;", BOX_FACES["xmax"]),
        cyc("ymin", "ymax"), cyc("ymax", "ymin"), cyc("zmin", "zmax"), cyc("zmax", "zmin"),
    ]


def run_duct(case: Path, p: SceneParameters, kind: str, force_models: str,
             frozen: bool, write_every: int, cells: tuple[int, int, int] = CELLS,
             start_x: float | None = None,
             stop_at: float | None = None) -> tuple[list[str], np.ndarray]:
    """One particle at the duct's centre (or at ``start_x`` on its axis) in the
    inlet-driven flow, run to ``end_time`` (or stopped at ``stop_at``, then continued
    to ``end_time`` from that checkpoint); the force log of the last run back."""
    h = p.cell_size
    hi = tuple(n * h for n in cells)
    patches = duct_patches(inlet_table(kind, p.end_time, p.dt_cfd))
    box_block_mesh(case, (0.0, 0.0, 0.0), hi, cells, patches)
    write_common_dicts(case, p, write_every=write_every, force_models=force_models,
                       extra_coupling="forceLog 1;\n")
    write_patch_fields(case, patches)
    x, y, z = (c / 2 for c in hi)
    x = x if start_x is None else start_x
    particles = (f"create_atoms 1 single {x!r} {y!r} {z!r} units box\n"
                 f"set group all diameter {p.dp!r} density {p.rho_p!r}\n"
                 "velocity all set 0 0 0 units box")
    write_box_script(case / "in.liggghts", (0.0, 0.0, 0.0), hi, periodic="yz",
                     dem_time_step=p.dt_dem, particles=particles, contact=p.contact,
                     gravity=(0, 0, -p.g), dump_every=p.dem_steps * 10,
                     integrate=not frozen, implicit_drag=p.implicit_particle_drag)
    run_tool(case, ["blockMesh"])
    if stop_at is not None:
        control = case / "system" / "controlDict"
        full = control.read_text()
        control.write_text(full.replace(f"endTime         {p.end_time!r};",
                                        f"endTime         {stop_at!r};"))
        run_solver(case, p.n_procs)
        control.write_text(full)
    run_solver(case, p.n_procs)
    return read_force_log(case)


def _series(names: list[str], rows: np.ndarray, name: str) -> np.ndarray:
    i = names.index(name + "x")
    return rows[:, i : i + 3]


def state_values_per_particle(case: Path) -> dict[str, int]:
    """Numbers stored per particle in each DEM/restart/basset.<time> file."""
    out = {}
    for path in sorted((case / "DEM" / "restart").glob("basset.*")):
        lines = path.read_text().splitlines()
        out[path.name] = len(lines[2].split()) - 1
    return out


def run(params: SceneParameters, keep: Path | None = None) -> SceneResult:
    p = params.validated()
    c_b = phys.basset_constant(p.dp, p.rho_f, p.mu)
    steps = round(p.end_time / p.dt_cfd)
    t0 = time.perf_counter()
    measured: dict[str, float] = {}
    reference: dict[str, float] = {}
    errors: dict[str, float] = {}
    memory: dict[str, int] = {}
    for kind in ("ramp", "sine"):
        with scratch_case(None if keep is None else keep / kind) as case:
            names, rows = run_duct(case, p, kind, "Basset", frozen=True,
                                   write_every=steps // 2)
            memory = state_values_per_particle(case) if kind == "ramp" else memory
        f = (_series(names, rows, "Uf") - _series(names, rows, "v")
             + p.dp**2 / 24 * _series(names, rows, "laplacianU"))
        solver = _series(names, rows, "Basset")
        direct = phys.basset_direct(f, p.dt_cfd, c_b)
        scale = float(np.abs(direct[:, 0]).max())
        measured[f"{kind}_max_abs_diff"] = float(np.abs(solver - direct).max())
        reference[f"{kind}_max_abs"] = scale
        errors[f"{kind}_window_tail_vs_direct"] = measured[f"{kind}_max_abs_diff"] / scale
        measured[f"{kind}_final_basset_x"] = float(solver[-1, 0])
        reference[f"{kind}_final_basset_x"] = float(direct[-1, 0])
        if kind == "ramp":
            t_end = float(rows[-1, names.index("time")])
            # the fluid the particle sees lags one step: f = a (t - dt)
            exact = phys.basset_ramp(RAMP, t_end - p.dt_cfd, c_b)
            reference["ramp_exact_final"] = exact
            errors["ramp_vs_exact"] = (solver[-1, 0] - exact) / exact
    # stop half-way and continue from the checkpoint: the history must come back
    with scratch_case(None if keep is None else keep / "restart") as case:
        names_r, rows_r = run_duct(case, p, "ramp", "Basset", frozen=True,
                                   write_every=10**9, stop_at=round(p.end_time / 2, 9))
    restarted = float(_series(names_r, rows_r, "Basset")[-1, 0])
    measured["restart_final_basset_x"] = restarted
    errors["restart_vs_continuous"] = rel_err(restarted, measured["ramp_final_basset_x"])
    sizes = sorted(set(memory.values()))
    measured["state_values_per_particle"] = float(sizes[0]) if sizes else 0.0
    errors["state_size_growth"] = float(len(sizes) - 1) if len(memory) >= 2 else 1.0
    return SceneResult(
        scene="basset",
        parameters={**asdict(replace(p)), "ramp": RAMP, "sine": SINE, "steps": steps},
        measured=measured, reference=reference, relative_error=errors,
        target={"ramp_window_tail_vs_direct": TARGET, "sine_window_tail_vs_direct": TARGET,
                "state_size_growth": 0.0, "restart_vs_continuous": RESTART_TARGET},
        wall_time_s=time.perf_counter() - t0,
        notes=[f"c_B = {c_b:.6g}; errors are max |solver - direct| over the history, "
               "over max |direct|",
               "ramp_vs_exact (not judged): against 2 c_B a sqrt(t - dt) with the inlet's "
               "a; the particle's own drag reaction slows its cell's fluid by ~1.5 %, so "
               "the direct quadrature of the sampled history is the judged reference",
               f"history files {memory}: values per particle at each checkpoint "
               "(state_size_growth 0: the same at every one)"],
    )
