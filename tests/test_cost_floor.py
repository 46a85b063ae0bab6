"""The floor under a run's cost (cost/floor.py): what is timed, and from which steps.

The figures are timings and cannot be asserted; what can is that the floor times the right
things: the settling drag that stands in for the fluid gives a bead its terminal velocity,
the LIGGGHTS-alone script is the case's own without the coupling, the coupled steps are
those after the chosen checkpoint (a step a resumed segment wrote again counted once), and
the fluid alone is the spin-up's last 0.5 s.
"""

from __future__ import annotations

import math

import pytest

from stirtank_orchestrator.case.scratch_runs import restart_control
from stirtank_orchestrator.case_model import from_preset
from stirtank_orchestrator.cost.floor import (
    cfd_spinup,
    coupled_rows,
    dem_alone_script,
    pick_checkpoint,
    settling_drag,
    steps_logged,
)
from stirtank_orchestrator.exit_status import BadInput, RunFailed
from stirtank_orchestrator.physics.references import G, terminal_velocity

COLUMNS = "time nParticles tDEM tLocate tVoidfraction tForces tExchange tFluid"


def test_the_settling_drag_gives_a_bead_its_terminal_velocity():
    """m g = gamma v_t under LIGGGHTS' full gravity, v_t the drag law's own at eps = 1."""
    spec = from_preset("thesis-550rpm")
    gamma, v_t = settling_drag(spec)
    p, f = spec.particles, spec.fluid
    assert v_t == terminal_velocity(spec.models.drag, 1.0, p.diameter, p.density, f.density,
                                    f.viscosity)
    mass = p.density * math.pi * p.diameter**3 / 6
    assert gamma * v_t == pytest.approx(mass * G, rel=1e-12)
    assert 0.1 < v_t < 0.4  # 2 mm glass in water settles at a few dm/s


def test_liggghts_alone_is_the_case_script_without_the_coupling():
    script = "\n".join([
        "read_restart    DEM/restart/liggghts.restart.5",
        "fix gravi all gravity 9.81 vector 0 0 -1",
        "fix cfd all couple/cfd couple_every 1 mpi", "fix cfd2 all couple/cfd/force/implicit",
        "fix integr all nve/sphere", "dump dmp all custom 2500 DEM/post/dump*.liggghts id x",
        'dump_modify dmp format "%d"'])
    out = dem_alone_script(script, 4.4e-4, 10_000).splitlines()
    assert "couple/cfd" not in "\n".join(out) and not any(ln.startswith("dump") for ln in out)
    assert out[:3] == ["read_restart    DEM/restart/liggghts.restart.5",
                       "fix gravi all gravity 9.81 vector 0 0 -1", "fix integr all nve/sphere"]
    assert "fix settle all viscous 0.00044" in out and out[-1] == "run 10000"


def _coupling_log(case, rows):
    folder = case / "postProcessing"
    folder.mkdir(parents=True, exist_ok=True)
    lines = ["# " + COLUMNS] + [" ".join(str(v) for v in r) for r in rows]
    (folder / "coupling.dat").write_text("\n".join(lines) + "\n")


def _restarts(case, *names):
    folder = case / "DEM" / "restart"
    folder.mkdir(parents=True)
    for n in names:
        (folder / f"liggghts.restart.{n}").write_text("")


def test_coupled_steps_are_those_after_the_checkpoint_each_once(tmp_path):
    """Steps 0.001-0.006; a resumed segment wrote 0.004-0.005 again (its numbers count).
    The 3 steps after 0.003 are 0.004, 0.005, 0.006 (phase sums 2, 3, 1)."""
    dt = 1e-3
    first = [(i * dt, 10, 0.5, 0, 0, 0, 0, 0.5) for i in range(1, 6)]
    again = [(0.004, 10, 1.0, 0, 0, 0, 0, 1.0), (0.005, 10, 1.5, 0, 0, 0, 0, 1.5),
             (0.006, 10, 0.5, 0, 0, 0, 0, 0.5)]
    _coupling_log(tmp_path, first + again)
    by_step = steps_logged(tmp_path, dt)
    rows = coupled_rows(by_step, 0.003, 3, dt)
    assert [r["time"] for r in rows] == [0.004, 0.005, 0.006]
    assert [r["tDEM"] + r["tFluid"] for r in rows] == [2.0, 3.0, 1.0]
    _restarts(tmp_path, "0.002", "0.003", "0.005")
    # 0.005 has only one logged step after it: the latest covered checkpoint is 0.003
    assert pick_checkpoint(tmp_path, by_step, 3, dt, None) == "0.003"
    with pytest.raises(BadInput, match="allowed: 0.002, 0.003, 0.005"):
        pick_checkpoint(tmp_path, by_step, 3, dt, "0.004")
    with pytest.raises(BadInput, match="no DEM checkpoint with 9 logged"):
        pick_checkpoint(tmp_path, by_step, 9, dt, None)


def test_the_fluid_alone_is_the_spin_ups_last_half_second(tmp_path):
    """0.7 s a step until t = 4.5 s, 0.5 s after: the median of the last 0.5 s is 0.5."""
    folder = tmp_path / "initial-flow"
    folder.mkdir()
    lines, cpu = [], 0.0
    for i in range(1, 5001):
        t = i * 1e-3
        cpu += 0.7 if t <= 4.5 + 1e-9 else 0.5
        lines += [f"Time = {t:.6g}", "", f"ExecutionTime = {cpu:.6f} s  ClockTime = 1 s", ""]
    (folder / "log.stirtankDemFoam").write_text("\n".join(lines))
    assert cfd_spinup(tmp_path) == pytest.approx(0.5, abs=1e-6)


def test_the_fluid_alone_runs_on_from_the_spin_ups_latest_time_writing_nothing():
    control = ("application stirtankDemFoam;\nstartFrom       startTime;\nstartTime 0;\n"
               "endTime         5.0;\nwriteControl    adjustableRunTime;\n"
               "writeInterval   5000;\nfunctions\n{\n    f { writeControl timeStep; "
               "writeInterval 10; }\n}\n")
    out = restart_control(control, 5.2)
    assert "startFrom latestTime;" in out and "endTime 5.2;" in out
    assert "writeControl timeStep;" in out and "writeInterval 1000000000;" in out
    assert "f { writeControl timeStep; writeInterval 10; }" in out  # functions untouched
    with pytest.raises(RunFailed, match="no endTime"):
        restart_control("startFrom latestTime;\n", 1.0)


def test_an_earlier_floor_is_kept_unless_overwrite_is_given(tmp_path):
    from click.testing import CliRunner

    from stirtank_orchestrator.cli import main
    from stirtank_orchestrator.contracts import FLOOR_FILE

    (tmp_path / FLOOR_FILE).write_text('{"coupled_over_floor": 1.1}')
    out = CliRunner().invoke(main, ["bench", "floor", str(tmp_path)])
    assert out.exit_code == 2
    assert "earlier floor measurement; hint: --overwrite" in out.output
    assert (tmp_path / FLOOR_FILE).read_text() == '{"coupled_over_floor": 1.1}'


@pytest.mark.slow
@pytest.mark.solver
def test_the_coupled_stretch_is_timed_again_on_a_scratch_resume_that_is_the_run(tmp_path):
    """The coupled figure comes from the run's solver resumed in floor/coupled/ minutes
    before the two alone; that resume is the run's own resume (every bead where the run's
    second segment had it, bit for bit: both restart from the same files, while a restart
    of a turbulent flow is not bit-exact against an unstopped run), and the case's own
    files are not touched."""
    import json
    import subprocess
    import sys

    import numpy as np
    from stirred_cases import stirred_tiny

    from stirtank_orchestrator.cost.floor import floor

    case = tmp_path / "stirred"
    # 0.01 s of spin-up, 20 beads in over 0.002 s, 20 coupling steps (extended below)
    stirred_tiny(case, 20, {"initial_flow": "transient", "spinup_time": 0.01,
                            "insertion_duration": 0.002, "end_time": 0.004},
                 {"write_interval": 0.004, "dump_interval": 0.002})
    def run(*extra):
        done = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "run",
                               str(case), "--np", "1", *extra], capture_output=True,
                              text=True, check=False)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]

    run()
    toml = case / "case.toml"
    toml.write_text(toml.read_text().replace("end_time = 0.004", "end_time = 0.008"))
    run("--resume")  # the second segment goes on from the checkpoint at 0.004 s
    before = {p: p.stat().st_mtime_ns for p in case.rglob("*") if p.is_file()}
    steps = 10
    record = floor(case, steps=steps, n_procs=1)
    assert record["checkpoint"] == pytest.approx(0.004)
    assert record["coupling_steps"] == steps
    for key in ("coupled_s_per_step", "coupled_in_run_s_per_step", "cfd_alone_s_per_step"):
        assert record[key] > 0
    assert record["coupled_over_floor"] == pytest.approx(
        record["coupled_s_per_step"] / (record["dem_alone"]["s_per_coupling_step"]
                                        + record["cfd_alone_s_per_step"]))
    # the case itself is as the run left it (the floor writes under floor/ only)
    after = {p: p.stat().st_mtime_ns for p in case.rglob("*")
             if p.is_file() and "floor" not in p.relative_to(case).parts}
    assert after == before

    def dump(path):
        lines = path.read_text().splitlines()
        start = next(i for i, ln in enumerate(lines) if ln.startswith("ITEM: ATOMS")) + 1
        rows = np.array([[float(v) for v in ln.split()] for ln in lines[start:]])
        return rows[np.argsort(rows[:, 0])]

    step = round((0.004 + steps * 2.0e-4) / 2.0e-5)  # the dump 10 coupling steps on
    name = f"DEM/post/dump{step}.liggghts"
    ours, runs = dump(case / "floor" / "coupled" / name), dump(case / name)
    assert len(ours) == 20
    assert np.array_equal(ours, runs)
    print(json.dumps({k: record[k] for k in ("coupled_s_per_step",
                                              "coupled_in_run_s_per_step")}))
