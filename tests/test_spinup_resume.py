"""A stopped transient spin-up goes on from its checkpoint with ``--resume``, and the flow
it reaches is the one an unstopped spin-up reaches.

Why it matters: on a fine mesh the thesis's 5 s spin-up is hours, longer than a Slurm
time limit; a spin-up that started again after every stop would never end.
"""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from live_log import last_solver_time
from solver_processes import solver_processes
from stirred_cases import stirred_tiny

from stirtank_orchestrator.ert.readers import read_foam_field
from stirtank_orchestrator.flow.spinup import INIT_DIR

SPINUP, CFD_DT = 0.04, 2.0e-4  # 200 fluid steps before the beads
STOP_AT = 0.015  # s: the stop comes once the spin-up has passed this
#: RMS |U_stopped - U_whole| / RMS |U_whole| at the end of the spin-up. An OpenFOAM restart
#: is not bit-exact (the fields are read back exactly, 17 digits, but the first step after
#: it already starts from other initial residuals: state rebuilt on reading, such as old
#: time levels and wall-function values); measured here 2.9e-4. A step lost or done twice
#: would move U by about 1/125 of the 47 % it changes between the stop and the end (~4e-3),
#: and a spin-up started again from rest ends ~50 % away: the bound lies between.
U_TOLERANCE = 1.0e-3


def _case(path: Path) -> None:
    """The demo tank on a coarse mesh, spun up for SPINUP s, then 20 coupled steps."""
    stirred_tiny(path, 20, {"initial_flow": "transient", "spinup_time": SPINUP,
                            "insertion_duration": 0.002, "end_time": 0.004},
                 {"cfd_dt": CFD_DT, "write_interval": 0.004, "dump_interval": 0.004})


def _run(case: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case),
                           "--np", "1", *extra], capture_output=True, text=True, check=False)


def _spinup_time(log: Path) -> float:
    return last_solver_time(log)


def _stop_when(case: Path, log: Path, reached: float, n_procs: int = 1,
               timeout: float = 300) -> tuple[int, str]:
    """Start `stirtank run`, send it SIGUSR1 once ``log``'s solver passed ``reached``; the
    run must end within ``timeout`` s of the signal."""
    proc = subprocess.Popen([sys.executable, "-m", "stirtank_orchestrator.cli", "run",
                             str(case), "--np", str(n_procs)], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None and _spinup_time(log) < reached:
        time.sleep(0.02)
    assert proc.poll() is None, proc.communicate()[0][-3000:]
    os.kill(proc.pid, signal.SIGUSR1)
    out, _ = proc.communicate(timeout=timeout)
    return proc.returncode, out


@pytest.mark.slow
@pytest.mark.solver
def test_a_stopped_spinup_goes_on_from_its_checkpoint_to_the_unstopped_flow(tmp_path):
    stopped, whole = tmp_path / "stopped", tmp_path / "whole"
    _case(stopped)
    _case(whole)

    code, out = _stop_when(stopped, stopped / INIT_DIR / "log.stirtankDemFoam", STOP_AT)
    assert code == 4, out[-3000:]
    first = json.loads((stopped / "run.json").read_text())
    assert first["status"] == "interrupted" and "--resume goes on" in first["error"]
    reached = first["initial_flow"]["interrupted_at"]
    assert first["initial_flow"]["method"] == "transient"
    assert STOP_AT <= reached < SPINUP
    assert (stopped / "0" / "U").read_text() == (stopped / "0.orig" / "U").read_text()

    done = _run(stopped, "--resume")
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    final = json.loads((stopped / "run.json").read_text())
    flow = final["initial_flow"]
    assert final["status"] == "complete"
    assert final["initial_flow_resumed_from"] == pytest.approx(reached, rel=1e-9)
    assert flow["continued_from"] == pytest.approx(reached, rel=1e-9)
    assert flow["final_time"] == pytest.approx(SPINUP)
    assert flow["seconds"] > first["initial_flow"]["seconds"]
    # the run's cost is both segments'
    assert final["wall_time_s"] == pytest.approx(first["wall_time_s"]
                                                 + final["segment_wall_time_s"], rel=1e-9)
    # the second segment's log starts one step after the checkpoint, not at the start
    log = (stopped / INIT_DIR / "log.stirtankDemFoam").read_text()
    first_step = float(re.search(r"(?m)^Time = ([\d.eE+-]+)$", log).group(1))
    assert first_step == pytest.approx(reached + CFD_DT, rel=1e-9)
    assert (stopped / INIT_DIR / f"log.stirtankDemFoam.{reached:g}").is_file()

    ref = _run(whole)
    assert ref.returncode == 0, ref.stdout[-3000:] + ref.stderr[-3000:]
    u_stopped = read_foam_field(Path(flow["from"]) / "U").reshape(-1, 3)
    u_whole = read_foam_field(whole / INIT_DIR / Path(flow["from"]).name / "U").reshape(-1, 3)
    rms = lambda u: float(np.sqrt(np.mean(np.sum(u**2, axis=1))))  # noqa: E731
    scale, diff = rms(u_whole), rms(u_stopped - u_whole)
    print(f"stopped at {reached:g} s of {SPINUP:g}; RMS |dU| {diff:.3g} of RMS |U| {scale:.3g}")
    assert scale > 0.1  # the impeller has set the liquid moving
    assert diff <= U_TOLERANCE * scale


@pytest.mark.slow
@pytest.mark.solver
def test_a_stopped_parallel_steady_flow_ends_at_once_and_starts_again(tmp_path):
    """A steady flow starts again after a stop, so it has nothing to checkpoint: at np 2 a
    stop ends simpleFoam by SIGTERM (OpenFOAM's own stop handler can hang a rank that gets
    the signal a step late), the run is ``interrupted`` naming the initial flow, no rank is
    left running, and the next run solves the steady flow again from its first iteration."""
    case = tmp_path / "steady"
    stirred_tiny(case, 20, {"initial_flow": "steady", "steady_iterations": 100000,
                            "insertion_duration": 0.002, "end_time": 0.004},
                 {"write_interval": 0.004, "dump_interval": 0.004})
    log = case / INIT_DIR / "log.simpleFoam"
    code, out = _stop_when(case, log, 20, n_procs=2, timeout=60)
    assert code == 4, out[-3000:]
    report = json.loads((case / "run.json").read_text())
    assert report["status"] == "interrupted"
    assert "during the initial flow" in report["error"] and "SIGUSR1" in report["error"]
    assert not solver_processes("simpleFoam", case)
    # the next run starts the steady solve again, from iteration 1
    _stop_when(case, log, 2, n_procs=2, timeout=60)
    first = re.findall(r"(?m)^Time = ([\d.eE+-]+)$", log.read_text())
    assert first and first[0] == "1"
