"""Scene settling: the real coupled binary, one particle, each drag law, target 1 %."""

import json
import subprocess
import sys

import pytest

from stirtank_orchestrator.verify import settling

pytestmark = [pytest.mark.slow, pytest.mark.solver]


@pytest.mark.parametrize("drag", ["DiFelice", "Gidaspow", "SyamlalOBrien"])
def test_terminal_velocity_matches_drag_law_ode_within_1pct(drag):
    result = settling.run(settling.DEFAULTS.with_overrides({"drag": drag}))
    assert abs(result.relative_error["terminal_velocity"]) <= settling.TARGET
    # the particle really fell at its terminal speed, it did not sit on the floor
    assert result.measured["final_height"] > 0.01
    assert result.voidfraction["seen_by_particle"] < 1.0


def test_implicit_particle_drag_gives_the_same_terminal_velocity():
    result = settling.run(settling.DEFAULTS.with_overrides({"implicit_particle_drag": "true"}))
    assert abs(result.relative_error["terminal_velocity"]) <= settling.TARGET


def test_two_ranks_fluid_and_dem_decomposed():
    result = settling.run(settling.DEFAULTS.with_overrides({"n_procs": "2"}))
    assert abs(result.relative_error["terminal_velocity"]) <= settling.TARGET


def test_cli_json_for_a_3mm_particle(tmp_path):
    out = tmp_path / "out.json"
    proc = subprocess.run(
        [sys.executable, "-m", "stirtank_orchestrator.cli", "verify", "settling",
         "--set", "dp=0.003", "--json", str(out)],
        capture_output=True, text=True, check=False,
    )
    assert proc.returncode == 0, proc.stderr
    record = json.loads(out.read_text())
    for key in ("dp", "rho_p", "rho_f", "mu", "drag"):
        assert key in record["parameters"]
    assert record["parameters"]["dp"] == 0.003
    assert record["scene"] == "settling" and record["passed"] is True
    assert record["wall_time_s"] > 0
    assert abs(record["relative_error"]["terminal_velocity"]) <= 0.01
    # a 3 mm bead settles faster than a 2 mm one (about 0.31 vs 0.23 m/s)
    assert 0.28 < record["reference"]["terminal_velocity"] < 0.34
