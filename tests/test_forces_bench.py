"""bench.forces: one row per force from the coupling log's timing columns."""

import pytest

from stirtank_orchestrator.bench.forces import FORCE_RUNS, force_cost_rows
from stirtank_orchestrator.verify.common import SceneParameters

pytestmark = [pytest.mark.solver]


def test_rows_per_force_with_share_of_the_step(tmp_path):
    params = SceneParameters(cell_size=0.01, particles=10, end_time=0.01)
    rows = force_cost_rows(tmp_path, params=params)
    assert [r["force"] for r in rows] == list(FORCE_RUNS)
    for r in rows:
        assert set(r) == {"force", "coupling_step_s", "forces_phase_s", "share_of_step"}
        assert 0 < r["forces_phase_s"] < r["coupling_step_s"]
        assert r["share_of_step"] == pytest.approx(r["forces_phase_s"] / r["coupling_step_s"])
    # what is off costs nothing to keep: history only with Basset, spin only when asked
    for name in FORCE_RUNS:
        case = tmp_path / f"forces-{name}"
        assert bool(list((case / "DEM" / "restart").glob("basset.*"))) == (name == "Basset")
        script = (case / "in.liggghts").read_text()
        assert ("transfer_torque yes" in script) == (name in ("Magnus", "spinCoupling"))
    # run again into the same folder: fresh cases, not resumed at their end
    assert len(force_cost_rows(tmp_path, params=params)) == len(FORCE_RUNS)
