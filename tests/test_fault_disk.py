"""A disk that fills while the solver writes a checkpoint (the case on a small tmpfs of its
own): the run fails by name (exit 3), its record says so, the checkpoint before is intact,
and once there is room again ``--resume`` completes the uninterrupted run's end."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from live_log import solver_times
from resume_cases import (
    CFD_DT,
    DEM_DT,
    N_PLANNED,
    SAME_END,
    WRITE,
    checkpointed_case,
    dumps,
    nudged_resume,
    run_cmd,
    same_lines,
)
from solver_processes import solver_processes

from stirtank_orchestrator.runner.checkpoint import (
    RESTART_DIR,
    RESTART_PREFIX,
    latest_checkpoint,
    time_folders,
)
from stirtank_orchestrator.runner.progress import read_coupling_log

FILL_AFTER = 0.1  # s: the disk fills as the first checkpoint after this is being written
APP = "stirtankDemFoam"






@pytest.fixture
def small_disk(tmp_path):
    """A 32 MiB tmpfs (the case needs ~9 MiB), unmounted after the test."""
    disk = tmp_path / "disk"
    disk.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=32m", "tmpfs", str(disk)],
                             capture_output=True, text=True, check=False)
    assert mounted.returncode == 0, "the test needs root's mount: " + mounted.stderr
    yield disk
    subprocess.run(["umount", "-l", str(disk)], check=False)


def _fill(path: Path) -> None:
    with path.open("wb") as f:
        try:
            while True:
                f.write(b"\0" * (1 << 16))
                f.flush()
        except OSError:
            pass




@pytest.mark.slow
@pytest.mark.solver
def test_a_disk_that_fills_mid_checkpoint_fails_by_name_and_resumes(tmp_path, small_disk):
    a, b = tmp_path / "a", small_disk / "b"
    checkpointed_case(a)
    checkpointed_case(b)
    whole = subprocess.run(run_cmd(a, 1), capture_output=True, text=True, check=False)
    assert whole.returncode == 0, whole.stdout[-2000:] + whole.stderr[-2000:]

    proc = subprocess.Popen(run_cmd(b, 1), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    log, writing = b / f"log.{APP}", None
    deadline = time.time() + 180
    while proc.poll() is None and time.time() < deadline:  # past the fill time
        times = solver_times(log)
        if times and times[-1] >= FILL_AFTER:
            break
        time.sleep(0.002)
    # a checkpoint begins with the LIGGGHTS restart, the fluid's folder follows: hold the
    # solver the moment the restart appears; if its folder got written whole before the
    # hold (a busy machine), let it go on to the next checkpoint
    restarts = b / RESTART_DIR
    seen = set(os.listdir(restarts))
    held = list(solver_processes(APP, b))  # found before: /proc is slow to walk
    while proc.poll() is None and time.time() < deadline:
        new = [n for n in os.listdir(restarts) if n not in seen and
               n.startswith(RESTART_PREFIX)]
        if not new:
            continue
        for pid in held:
            os.kill(pid, signal.SIGSTOP)
        name = new[0][len(RESTART_PREFIX):]
        seen.add(new[0])
        if (b / name).is_dir() and same_lines(b / name, a / name):
            for pid in held:
                os.kill(pid, signal.SIGCONT)
            continue
        writing = name
        break
    assert writing is not None, "no checkpoint was caught being written"
    _fill(small_disk / "ballast")
    for pid in held:
        os.kill(pid, signal.SIGCONT)
    out, err = proc.communicate(timeout=180)

    assert proc.returncode == 3, out[-2000:] + err[-2000:]
    assert f"the disk holding {b} is full" in err and "--resume" in err, err[-2000:]
    assert not solver_processes(APP, b)  # stopped, not left writing cut checkpoints
    record = json.loads((b / "run.json").read_text())
    assert record["status"] == "failed" and "is full" in record["error"]
    named = re.search(r"the last whole checkpoint is t = ([0-9.e-]+) s", err)
    assert named, err[-2000:]
    name = named.group(1)
    assert latest_checkpoint(b, 1) == name
    # the one taken is whole by the uninterrupted run's measure, and no later one is
    assert same_lines(b / name, a / name)
    restart = RESTART_DIR / (RESTART_PREFIX + name)
    assert (b / restart).stat().st_size == (a / restart).stat().st_size
    later = sorted((n for n in time_folders(b) if float(n) > float(name)), key=float)
    cut = [n for n in later if not same_lines(b / n, a / n)]
    print(f"disk filled while writing t = {writing}; resumes from {name}; later folders "
          f"{later}, cut short: {cut}")
    # the checkpoint being written when the disk filled is not the one taken: the one
    # before it, which the fill did not touch, is
    assert float(name) < float(writing) and float(name) >= float(writing) - WRITE - 1e-9

    (small_disk / "ballast").unlink()
    done = subprocess.run(run_cmd(b, 1, "--resume"), capture_output=True, text=True,
                          check=False)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert f"resuming from the checkpoint at t = {name} s" in done.stdout
    report = json.loads((b / "run.json").read_text())
    assert report["status"] == "complete" and report["particles_final"] == N_PLANNED
    rows = read_coupling_log(b / "postProcessing" / "coupling.dat")
    assert len(rows) == round(SAME_END / CFD_DT) == report["steps"]
    np.testing.assert_allclose(np.diff([r["time"] for r in rows]), CFD_DT, rtol=1e-6)

    # the end: where the uninterrupted run has it, to within one nudged round-off's growth
    c = tmp_path / "c"
    shutil.copytree(b, c, symlinks=True)
    nudged_resume(c, 1, name)
    step_end = round(SAME_END / DEM_DT)
    ends = [dumps(x)[step_end] for x in (a, b, c)]
    d_ab = float(np.max(np.linalg.norm(ends[0][:, 2:5] - ends[1][:, 2:5], axis=1)))
    d_bc = float(np.max(np.linalg.norm(ends[1][:, 2:5] - ends[2][:, 2:5], axis=1)))
    print(f"at {SAME_END} s: max |A-B| {d_ab:.3g} m, max |B-C| {d_bc:.3g} m")
    assert 0 < d_bc and d_ab <= d_bc
