"""schedule.initial_flow = "steady": the MRF simpleFoam solve on the demo's tet mesh
converges (residuals down by set factors), stays below 1.5 x the tip speed pi N D, turns
with the impeller and pumps down with the flow number of a 45-degree PBT."""

import math

import numpy as np
import pytest

from stirtank_orchestrator.case_model import from_preset, plan
from stirtank_orchestrator.flow.spinup import CONVERGED_RESIDUAL_DROP
from stirtank_orchestrator.flow.steady_start import (
    MAX_TIP_SPEED_MULTIPLE,
    MIN_RESIDUAL_DROP,
    judge,
    residual_history,
)

#: flow number Q / (N D^3) of a 4-blade 45-degree PBT is ~0.7-0.8 in the literature; a
#: coarse MRF tet mesh under-resolves the discharge, so the band is wide but excludes a
#: non-pumping (or up-pumping) impeller
FLOW_NUMBER_RANGE = (0.4, 1.0)

LOG = """Time = 1
smoothSolver:  Solving for Ux, Initial residual = 1, Final residual = 0.05, No Iterations 3
smoothSolver:  Solving for Uy, Initial residual = 0.9, Final residual = 0.05, No Iterations 3
GAMG:  Solving for p, Initial residual = 1, Final residual = 0.03, No Iterations 5
GAMG:  Solving for p, Initial residual = 0.5, Final residual = 0.006, No Iterations 2

Time = 2
smoothSolver:  Solving for Ux, Initial residual = 0.002, Final residual = 1e-4, No Iterations 3
smoothSolver:  Solving for Uy, Initial residual = 0.004, Final residual = 1e-4, No Iterations 3
GAMG:  Solving for p, Initial residual = 0.05, Final residual = 0.003, No Iterations 5
"""


def _u_file(path, speeds):
    body = "\n".join(f"({s} 0 0)" for s in speeds)
    path.write_text("FoamFile { version 2.0; format ascii; class volVectorField; object U; }\n"
                    f"dimensions [0 1 -1 0 0 0 0];\ninternalField nonuniform List<vector> "
                    f"{len(speeds)}\n(\n{body}\n);\nboundaryField {{}}\n")
    return path


def test_residual_history_takes_each_fields_first_solve(tmp_path):
    log = tmp_path / "log.simpleFoam"
    log.write_text(LOG)
    hist = residual_history(log)
    assert hist == {"U": [1.0, 0.004], "p": [1.0, 0.05]}
    verdict = judge(log, _u_file(tmp_path / "U", [1.0, -2.0]), tip_speed=2.0)
    # U fell 250x (>= 100), p 20x (>= 10); max |U| = 2 <= 1.5 x 2
    assert verdict.ok and verdict.residual_drop == {"U": 250.0, "p": 20.0}
    assert verdict.max_speed == 2.0


def test_a_flow_faster_than_the_tips_or_unconverged_is_refused(tmp_path):
    log = tmp_path / "log.simpleFoam"
    log.write_text(LOG.replace("Initial residual = 0.05,", "Initial residual = 0.2,"))
    verdict = judge(log, _u_file(tmp_path / "U", [1445.0]), tip_speed=2.97)
    assert not verdict.ok
    assert "p residual fell only 5x" in verdict.problem
    assert "max |U| = 1445 m/s" in verdict.problem


@pytest.fixture(scope="module")
def steady_flow(tmp_path_factory):
    from stirtank_orchestrator.case.writer import write_case
    from stirtank_orchestrator.flow.spinup import INIT_DIR, develop_flow
    from stirtank_orchestrator.runner.local import run_tool

    spec = from_preset("demo")
    assert spec.schedule.initial_flow == "steady"  # the demo's default
    case = tmp_path_factory.mktemp("steady") / "d"
    write_case(case, spec)
    record = develop_flow(case, spec, 1, echo=lambda _line: None)
    init = case / INIT_DIR
    last = record["final_time"]
    run_tool(init, ["postProcess", "-funcs", "(writeCellCentres writeCellVolumes)", "-time",
                    f"{last:g}"])
    return case, spec, record, init / f"{last:g}"


@pytest.mark.slow
def test_steady_mrf_flow_converges_and_stays_below_the_tip_speed(steady_flow):
    case, spec, record, _ = steady_flow
    check = record["check"]
    tip = math.pi * spec.impeller.rpm / 60 * spec.impeller.diameter
    assert check["tip_speed"] == pytest.approx(tip, rel=1e-12)
    assert check["ok"], check["problem"]
    assert check["residual_drop"]["U"] >= MIN_RESIDUAL_DROP["U"]
    assert check["residual_drop"]["p"] >= MIN_RESIDUAL_DROP["p"]
    assert 0.5 * tip < check["max_speed"] <= MAX_TIP_SPEED_MULTIPLE * tip
    assert record["method"] == "steady" and record["final_time"] == 400
    # converged, not only usable: every residual 3 orders down and
    # the torque within 1 % over the last 20 % of the iterations
    assert min(check["residual_drop"].values()) >= CONVERGED_RESIDUAL_DROP, check
    assert record["impeller"]["torque_drift"] <= 0.01, record["impeller"]
    assert record["converged"], record["why"]
    # the developed fields are the case's initial fields now
    assert (case / "0" / "U").read_text() == (case / "initial-flow" / "400" / "U").read_text()


@pytest.mark.slow
def test_steady_flow_turns_with_the_impeller_and_pumps_down(steady_flow):
    from foamlib import FoamFieldFile

    _, spec, _, last = steady_flow
    c = np.asarray(FoamFieldFile(last / "C").internal_field)
    v = np.asarray(FoamFieldFile(last / "V").internal_field)
    u = np.asarray(FoamFieldFile(last / "U").internal_field)
    imp, mrf = spec.impeller, spec.mrf
    r = np.hypot(c[:, 0], c[:, 1])
    z = c[:, 2]
    omega_z = (c[:, 0] * u[:, 1] - c[:, 1] * u[:, 0]) / np.maximum(r, 1e-9) ** 2
    zone = (r < mrf.radius) & (np.abs(z - imp.clearance) < 0.5 * mrf.height)
    mean_omega = float((v[zone] * omega_z[zone]).sum() / v[zone].sum())
    # clockwise seen from above: the liquid turns about -z, slower than the blades
    assert -plan(spec).omega < mean_omega < 0
    # discharge through a 1 cm slab right under the blades, radius D/2
    half = 0.5 * imp.blade_width * math.sin(math.radians(imp.pitch_angle))
    slab = (r < 0.5 * imp.diameter) & (z < imp.clearance - half) & (
        z > imp.clearance - half - 0.01)
    q = float((v[slab] * np.maximum(-u[slab, 2], 0.0)).sum() / 0.01)
    flow_number = q / (imp.rpm / 60 * imp.diameter**3)
    assert FLOW_NUMBER_RANGE[0] < flow_number < FLOW_NUMBER_RANGE[1], flow_number
