"""A stopped time average (``flow.time_average``) goes on from its checkpoint, with
OpenFOAM's running mean carried over, to the mean an unstopped average reaches.

Why it matters: the fine mesh's average for the mesh study is over an hour here; one that
started again after every stop would not fit a working session or a Slurm time limit.
"""

from __future__ import annotations

import io
import json
import os
import re
import signal
import subprocess
import sys
import time
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
import pytest
from live_log import last_solver_time

from stirtank_orchestrator.case.writer import write_case
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.ert.readers import read_foam_field
from stirtank_orchestrator.flow.time_average import (
    AVERAGE_DIR,
    AVERAGE_STATE,
    MEAN_FIELD,
    average_flow,
)

DT, SETTLE, WINDOW = 2.0e-4, 0.002, 0.02  # 110 steps, the mean over the last 100
STOP_AT = 0.008  # s: the stop comes once the average has run this far (past SETTLE)
#: RMS |mean_stopped - mean_whole| / RMS |mean_whole|. An OpenFOAM restart of a turbulent
#: flow is not bit-exact (tests/test_spinup_resume.py measured 2.9e-4 on U itself). An
#: average that lost its sums at the stop would be the mean of [stop, end] instead of
#: [SETTLE, end]; from rest the flow changes by tens of % in that time: far above the bound.
MEAN_TOLERANCE = 1.0e-3

_SCRIPT = """
import sys
from pathlib import Path
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.flow.time_average import average_flow
import json
spec = validate(json.loads(Path(sys.argv[2]).read_text()), source="test")
try:
    average_flow(Path(sys.argv[1]), spec, Path(sys.argv[1]) / "0", 1, {dt}, {window}, {settle})
except Exception as err:
    print("stopped:", err)
    sys.exit(4)
"""


def _tank(path: Path) -> object:
    data = preset_data("demo")
    data["particles"] = {"count": 0, "weight_fraction": None}
    data["schedule"].update(initial_flow="none")
    data["numerics"].update(mesh_size=0.03)
    spec = validate(data, source="test")
    with redirect_stdout(io.StringIO()):
        write_case(path, spec, 1)
    (path / "spec.json").write_text(json.dumps(spec.model_dump(mode="json")))
    return spec


def _reached(log: Path) -> float:
    return last_solver_time(log)


@pytest.mark.slow
@pytest.mark.solver
def test_a_stopped_average_goes_on_to_the_unstopped_mean(tmp_path):
    stopped, whole = tmp_path / "stopped", tmp_path / "whole"
    spec = _tank(stopped)
    _tank(whole)
    script = _SCRIPT.format(dt=DT, window=WINDOW, settle=SETTLE)
    proc = subprocess.Popen([sys.executable, "-c", script, str(stopped),
                             str(stopped / "spec.json")], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    log = stopped / AVERAGE_DIR / "log.average"
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None and _reached(log) < STOP_AT:
        time.sleep(0.02)
    assert proc.poll() is None, proc.communicate()[0][-3000:]
    os.kill(proc.pid, signal.SIGUSR1)
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 4 and "the same call goes on from there" in out, out[-3000:]
    state = json.loads((stopped / AVERAGE_DIR / AVERAGE_STATE).read_text())
    reached = state["interrupted_at"]
    assert STOP_AT <= reached < SETTLE + WINDOW and state["seconds"] > 0

    with redirect_stdout(io.StringIO()) as said:
        record = average_flow(stopped, spec, stopped / "0", 1, DT, WINDOW, SETTLE)
    assert f"goes on from its checkpoint at t = {reached:g} s" in said.getvalue()
    assert record["continued_from"] == pytest.approx(reached, rel=1e-9)
    assert record["seconds"] > state["seconds"]
    resumed_log = (stopped / AVERAGE_DIR / "log.average").read_text()
    first_step = float(re.search(r"(?m)^Time = ([\d.eE+-]+)$", resumed_log).group(1))
    assert first_step == pytest.approx(reached + DT, rel=1e-9)  # not from the start
    assert (stopped / AVERAGE_DIR / f"log.average.{reached:g}").is_file()
    # fieldAverage read back its sums: the steps from SETTLE to the stop, both ends in
    kept = re.search(r"Restarting averaging for fields:\s+U: iters = (\d+)", resumed_log)
    assert kept and int(kept.group(1)) == round((reached - SETTLE) / DT) + 1

    with redirect_stdout(io.StringIO()):
        ref = average_flow(whole, spec, whole / "0", 1, DT, WINDOW, SETTLE)
    assert "continued_from" not in ref
    assert record["steps"] == ref["steps"] == round(WINDOW / DT) + 1
    mean = read_foam_field(Path(record["from"]) / MEAN_FIELD).reshape(-1, 3)
    mean_ref = read_foam_field(Path(ref["from"]) / MEAN_FIELD).reshape(-1, 3)
    rms = lambda u: float(np.sqrt(np.mean(np.sum(u**2, axis=1))))  # noqa: E731
    scale, diff = rms(mean_ref), rms(mean - mean_ref)
    print(f"stopped at {reached:g} s; RMS |d mean| {diff:.3g} of RMS |mean| {scale:.3g}")
    assert scale > 0.01
    assert diff <= MEAN_TOLERANCE * scale
