"""Scene ``virtual-mass``: a bead released in a uniformly accelerating fluid.

The basset scene's duct, its inlet ramping u = a t, so the whole fluid accelerates at a
and its pressure gradient is -rho a. A free bead (no gravity) released at rest is pushed
by drag, the pressure gradient and the virtual mass of Eq. 21. Judged: its velocity at
the end against the ODE of physics.forces.accelerating_fluid_response (same drag law, the
void fraction of its cell, the one-step lag of the sampled fluid), 2 %. The same ODE
without virtual mass is reported too: the solver must sit far closer to the first.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

from stirtank_orchestrator.physics import forces as phys
from stirtank_orchestrator.verify.basset import RAMP, run_duct
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    SceneResult,
    rel_err,
    scratch_case,
)
from stirtank_orchestrator.verify.saffman import column

DEFAULTS = SceneParameters(cell_size=0.012, g=0.0, end_time=0.15)
TARGET = 0.02
CELLS = (10, 3, 3)


def run(params: SceneParameters, keep: Path | None = None) -> SceneResult:
    p = params.validated()
    t0 = time.perf_counter()
    eps = 1 - math.pi * p.dp**3 / 6 / p.cell_size**3
    with scratch_case(keep) as case:
        names, rows = run_duct(case, p, "ramp", "pressureGradient virtualMass",
                               frozen=False, write_every=10**9, cells=CELLS,
                               start_x=3.5 * p.cell_size)
    atom_rows = rows[rows[:, names.index("id")] == 1]
    t = atom_rows[:, names.index("time")]
    v_solver = float(column(names, rows, 1, "v")[0])
    grid = np.concatenate([[0.0], t])
    ode = phys.accelerating_fluid_response(p.drag, eps, p.dp, p.rho_p, p.rho_f, p.mu, RAMP,
                                           grid, lag=p.dt_cfd)
    no_vm = phys.accelerating_fluid_response(p.drag, eps, p.dp, p.rho_p, p.rho_f, p.mu,
                                             RAMP, grid, lag=p.dt_cfd, virtual_mass=False)
    # the velocity logged at t_n is the DEM's at t_n
    measured = {"final_velocity": v_solver}
    reference = {"final_velocity": float(ode[-1]), "final_velocity_without_vm":
                 float(no_vm[-1])}
    errors = {"final_velocity": rel_err(v_solver, float(ode[-1]))}
    measured["error_vs_no_vm_ode"] = rel_err(v_solver, float(no_vm[-1]))
    return SceneResult(
        scene="virtual-mass",
        parameters={**asdict(p), "fluid_acceleration": RAMP, "cells": CELLS},
        measured=measured, reference=reference, relative_error=errors,
        target={"final_velocity": TARGET},
        wall_time_s=time.perf_counter() - t0,
        voidfraction={"seen_by_particle": eps},
        notes=[f"u = {RAMP} t everywhere (inlet ramp, open outlet, periodic sides), g = 0",
               "reference ODE: m dv/dt = K (u - v) + rho V a + Cvm(Ac) rho V (a - dv/dt)"],
    )
