"""The preset's coupling interval earns its Courant limit: the thesis tank's first batch
at dt_CFD = 1e-3 s (Courant ~6) gives the liquid and the beads of a 5x smaller step
(Courant ~1.2) within the thesis's own acceptance for mesh independence (§4.3.2, Eq. 66:
velocity NRMSD <= 2.5 %, torque within 1.5 %), the beads' mean velocity within 2.5 %.
The preset solves the pressure once per outer corrector, and the step's last solves only
3 (p) and 2 (U, k, epsilon) orders down; the reference four times (two correctors, each
with a non-orthogonal solve), its last solves to the absolute tolerance, so the test
judges these savings at once. Measured here: NRMSD of U_z 0.66 %, spin-up torque 0.16 %,
bead velocity 0.97 %."""

import pytest
from foamlib import FoamFile

from stirtank_orchestrator.case_model import from_preset
from stirtank_orchestrator.studies.interval import PRESET_DT, compare

pytestmark = [pytest.mark.slow, pytest.mark.solver]


def test_thesis_interval_matches_a_five_times_smaller_step(tmp_path):
    assert from_preset("thesis-550rpm").numerics.cfd_dt == PRESET_DT
    result = compare(tmp_path)
    diff, limits = result["difference"], result["limits"]
    for key, limit in limits.items():
        assert diff[key] <= limit, (key, diff[key], limit, result)
    big, small = result["preset"], result["small_step"]
    assert big["beads"] == small["beads"] == 6290
    assert 2 < big["max_courant"] < 10 and small["max_courant"] < 2
    # each run solved the pressure as the docstring says
    pimple = {name: FoamFile(tmp_path / name / "system" / "fvSolution")["PIMPLE"]
              for name in ("interval-0.001", "interval-0.0002")}
    assert (pimple["interval-0.001"]["nCorrectors"],
            pimple["interval-0.001"]["nNonOrthogonalCorrectors"]) == (1, 0)
    assert (pimple["interval-0.0002"]["nCorrectors"],
            pimple["interval-0.0002"]["nNonOrthogonalCorrectors"]) == (2, 1)
    # the preset's last solves to a relative tolerance, the reference's to the absolute one
    p_final = {name: FoamFile(tmp_path / name / "system" / "fvSolution")["solvers"]["pFinal"]
               for name in ("interval-0.001", "interval-0.0002")}
    assert p_final["interval-0.001"]["relTol"] == 1e-3
    assert p_final["interval-0.0002"]["relTol"] == 0
