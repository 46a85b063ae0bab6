"""A node that dies: the orchestrator, mpirun and both solver ranks SIGKILLed together, with
no chance to checkpoint, at 20 moments of a small np-2 run; half of them the moment the
solver starts writing a checkpoint. Each time ``--resume`` goes on from the last checkpoint
written whole, and the end is the uninterrupted run's to within the resume tests'
round-off yardstick. The coupling log keeps one history through all of it."""

from __future__ import annotations

import json
import os
import random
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

KILLS = 20
RANKS = 2
APP = "stirtankDemFoam"


def _times_on_disk(case: Path) -> set[str]:
    return {n for p in case.glob("processor*") for n, t in time_folders(p).items() if t > 0}


def _kill_everything(proc: subprocess.Popen[str], case: Path) -> None:
    """What a dead node does to the job: every process gone at once, nothing flushed."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    deadline = time.time() + 30
    while (left := solver_processes(APP, case)) and time.time() < deadline:
        for pid in left:  # a rank outside the process group (mpirun's own children)
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(0.05)
    assert not solver_processes(APP, case)


def _run_and_kill(case: Path, moment: float, at_write: bool, resume: bool) -> str:
    """Start ``stirtank run`` and kill everything once the solver is past ``moment``
    (``at_write``: as soon as a new checkpoint folder appears after it); its output."""
    proc = subprocess.Popen(run_cmd(case, RANKS, *(["--resume"] if resume else [])),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    log = case / f"log.{APP}"
    started, seen = time.time(), None
    while proc.poll() is None and time.time() < started + 180:
        times = solver_times(log, newer_than=started)  # not the last segment's
        if times and times[-1] >= moment:
            if not at_write:
                break
            seen = _times_on_disk(case) if seen is None else seen
            if _times_on_disk(case) - seen:  # the solver has begun writing a checkpoint
                break
        time.sleep(0.0005 if at_write else 0.005)
    _kill_everything(proc, case)
    return proc.communicate(timeout=60)[0]




@pytest.mark.slow
@pytest.mark.solver
def test_a_job_killed_at_twenty_moments_resumes_to_the_uninterrupted_end(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    checkpointed_case(a)
    checkpointed_case(b)
    whole = subprocess.run(run_cmd(a, RANKS), capture_output=True, text=True, check=False)
    assert whole.returncode == 0, whole.stdout[-2000:] + whole.stderr[-2000:]

    rng = random.Random(KILLS)
    moments = sorted(rng.uniform(0.005, SAME_END - 0.01) for _ in range(KILLS))
    taken: list[str] = []  # the checkpoint each kill left to resume from
    half_written = 0
    for k, moment in enumerate(moments):
        out = _run_and_kill(b, moment, at_write=k % 2 == 1, resume=k > 0)
        if k and taken[-1] is not None:  # it went on from the checkpoint the kill left
            assert f"resuming from the checkpoint at t = {taken[-1]} s" in out, out[-2000:]
        name = latest_checkpoint(b, RANKS)
        taken.append(name)
        if name is None:
            continue
        later = {n for n in _times_on_disk(b) if float(n) > float(name)}
        half_written += bool(later)  # a folder the kill cut short, passed over
        for p in ("processor0", "processor1"):  # the one taken was written whole
            assert same_lines(b / p / name, a / p / name), (k, name)
        restart = RESTART_DIR / (RESTART_PREFIX + name)
        assert (b / restart).stat().st_size == (a / restart).stat().st_size, (k, name)
    final = subprocess.run(run_cmd(b, RANKS, "--resume"), capture_output=True, text=True,
                           check=False)
    assert final.returncode == 0, final.stdout[-2000:] + final.stderr[-2000:]
    print(f"{KILLS} kills; checkpoints resumed from {taken}; {half_written} kill(s) left a "
          "checkpoint folder half-written, each passed over")
    # some kills landed mid-write (about 6 of the 10 aimed at a write, measured): a cut
    # folder was on disk and the resume took the one before it
    assert half_written >= 1
    assert len(set(taken) - {None}) >= 10  # the run moved on between kills

    # one history: every coupling step once, in order, as the uninterrupted run's
    rows_a = read_coupling_log(a / "postProcessing" / "coupling.dat")
    rows_b = read_coupling_log(b / "postProcessing" / "coupling.dat")
    t_b = np.array([r["time"] for r in rows_b])
    assert len(rows_b) == len(rows_a) == round(SAME_END / CFD_DT)
    np.testing.assert_allclose(np.diff(t_b), CFD_DT, rtol=1e-6)
    assert t_b[0] == pytest.approx(CFD_DT)
    assert [r["nParticles"] for r in rows_b] == [r["nParticles"] for r in rows_a]
    report = json.loads((b / "run.json").read_text())
    assert report["status"] == "complete" and report["steps"] == len(rows_b)
    assert report["particles_final"] == N_PLANNED
    assert report["wall_time_s"] > report["segment_wall_time_s"]  # the lost segments count

    # the end: every bead where the uninterrupted run has it, to within what one round-off
    # nudged in at the earliest checkpoint resumed from grows into by the end
    first = min((n for n in taken if n is not None), key=float)
    c = tmp_path / "c"
    shutil.copytree(b, c, symlinks=True)
    nudged_resume(c, RANKS, first)
    step_end = round(SAME_END / DEM_DT)
    ends = [dumps(x)[step_end] for x in (a, b, c)]
    for e in ends:
        assert sorted(e[:, 0]) == list(range(1, N_PLANNED + 1))
    d_ab = float(np.max(np.linalg.norm(ends[0][:, 2:5] - ends[1][:, 2:5], axis=1)))
    d_bc = float(np.max(np.linalg.norm(ends[1][:, 2:5] - ends[2][:, 2:5], axis=1)))
    print(f"at {SAME_END} s: max |A-B| {d_ab:.3g} m, max |B-C| {d_bc:.3g} m")
    assert d_bc > 0
    assert d_ab <= d_bc
