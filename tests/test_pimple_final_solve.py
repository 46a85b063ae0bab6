"""With several PIMPLE outer correctors the pressure is solved to its final tolerance
(``pFinal``) once per time step, on the last outer corrector's last corrector, and with
the ordinary ``p`` settings on every other one. The earlier correctors' pressure is
overwritten by the next one, so converging it fully only costs time: on the thesis run it
was 4 tight GAMG solves (16-20 sweeps each) per step instead of 1.

Made visible by construction: ``p`` is capped at one PCG iteration, ``pFinal`` converges to
1e-8 (many iterations), so the iteration counts in the log say which dictionary each solve
used. The scene is the single-phase MRF paddle (void fraction 1, MRF on), 5 steps."""

from __future__ import annotations

import re
from dataclasses import replace

import pytest

from stirtank_orchestrator.openfoam.dictionaries import write_dict
from stirtank_orchestrator.runner.local import run_solver
from stirtank_orchestrator.verify import single_phase_mrf as scene

pytestmark = [pytest.mark.slow, pytest.mark.solver]

N_STEPS = 5
N_OUTER, N_CORRECTORS = 3, 2


def test_p_is_solved_to_its_final_tolerance_once_per_step(tmp_path):
    p = replace(scene.DEFAULTS, end_time=N_STEPS * scene.DEFAULTS.dt_cfd)
    geo = scene.geometry(p)
    case = tmp_path / "paddle"
    case.mkdir()
    scene.write_case(case, p, geo, N_STEPS)
    scene.build_mesh(case, geo)
    scene.write_fields(case)
    write_dict(case, "system/fvSolution", p_tolerance=1e-8, u_tolerance=1e-8,
               n_outer=N_OUTER, n_correctors=N_CORRECTORS, pimple_extra="")
    fv = case / "system" / "fvSolution"
    text, n = re.subn(r"(pFinal\s*\{\s*\$p;\s*relTol\s+0;)", r"\1\n        maxIter 1000;",
                      fv.read_text())
    assert n == 1
    text, n = re.subn(r"(    p\n    \{[^}]*relTol\s+0\.01;)", r"\1\n        maxIter 1;", text)
    assert n == 1
    fv.write_text(text)

    run_solver(case, 1)

    log = (case / "log.stirtankDemFoam").read_text()
    steps = re.split(r"^Time = ", log, flags=re.M)[1:]
    assert len(steps) == N_STEPS
    for step in steps:
        iters = [int(m) for m in re.findall(r"Solving for p,.*No Iterations (\d+)", step)]
        assert len(iters) == N_OUTER * N_CORRECTORS  # no non-orthogonal correctors here
        assert all(i <= 1 for i in iters[:-1]), iters  # p: capped, never pFinal
        assert iters[-1] > 1, iters  # pFinal: converged on the last one only
