"""A solver (or OpenFOAM application) as a child process: live progress, stop signals
turned into its checkpoint, the diagnosis file read after it.

Why apart from the case: the liquid flow's spin-up and the coupled run both start the same
way, and the spin-up's module must not import the module that runs the whole case.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

from stirtank_orchestrator.contracts import DIVERGENCE_FILE
from stirtank_orchestrator.runner.checkpoint import latest_checkpoint
from stirtank_orchestrator.runner.disk import disk_full_error, is_full, is_no_space
from stirtank_orchestrator.runner.local import (
    ToolError,
    divergence_error,
    foam_command,
    foam_env,
    run_tool,
)
from stirtank_orchestrator.runner.lock import die_with_parent
from stirtank_orchestrator.runner.progress import Progress
from stirtank_orchestrator.runner.signals import CHECKPOINT_SIGNAL, Interrupted, forward_signals

PROGRESS_EVERY = 5.0  # s of wall time between progress lines
#: SIGUSR1 makes the solver write a checkpoint (its fields, and the DEM's when coupled) and
#: stop (Slurm sends it before the time limit); OpenFOAM's own switch, on the command line
STOP_SWITCH = ["-opt-switch", f"stopAtWriteNowSignal={int(CHECKPOINT_SIGNAL)}"]


def run_logged(case: Path, app: str, n_procs: int, end: float,
                echo: Callable[[str], None], log_name: str, start: float = 0.0,
                decompose: bool = True, progress: Progress | None = None,
                heartbeat: Callable[[Progress], None] | None = None,
                pass_fds: tuple[int, ...] = (), checkpoints: bool = True) -> Progress:
    """Run ``app`` (decomposed if n_procs > 1), printing progress every few seconds.

    SIGUSR1 and SIGTERM sent to this process are passed on to the solver (mpirun passes
    them to the ranks), so a batch system's warning reaches the process that checkpoints
    (``STOP_SWITCH`` tells it which signal that is). ``checkpoints=False``: a stage that
    starts again after a stop (the steady flow) gets no switch and is ended by SIGTERM.
    Why: OpenFOAM's own solvers stop on the checkpoint signal through ``Time::stopAt``,
    and a rank that gets it a step after the others runs on alone into a collective and
    hangs (``stirtankDemFoam`` has its own handler for that, ``monitor/stopSignal.H``;
    simpleFoam has not); with nothing to keep, ending the job is the safe stop.
    """
    if n_procs > 1 and decompose:
        run_tool(case, ["decomposePar", "-force"])
    args = foam_command(app, n_procs, *(STOP_SWITCH if checkpoints else []))
    log = case / f"log.{log_name}"
    (case / DIVERGENCE_FILE).unlink(missing_ok=True)
    # the caller may hold the progress: it then knows the time reached also on a failure
    progress = progress or Progress(start_time=start, end_time=end, sim_time=start)
    # the handlers switch before the child starts (raised in the middle of Popen, the
    # stop was swallowed by a fork hook); a stop while it starts ends it: it has nothing
    # to checkpoint yet, and its own handler may not be set
    stop = CHECKPOINT_SIGNAL if checkpoints else signal.SIGTERM
    with log.open("w") as out, forward_signals(child_signal=stop) as signals:
        proc = subprocess.Popen(args, cwd=case, env=foam_env(), stdout=out,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                start_new_session=True, pass_fds=pass_fds,
                                preexec_fn=die_with_parent(stop))
        if signals.attach(proc):  # stopped before the child could checkpoint
            proc.kill()
            proc.wait()
            raise Interrupted(f"interrupted by {signal.Signals(signals.received).name} as "
                              f"{Path(app).name} started")
        _watch(proc, case, log, progress, echo, heartbeat, n_procs)
    progress.update(log)
    line = progress.fresh_line()
    if line is not None:  # the last line once, not again when nothing moved since
        echo("  " + line)
    progress.signal = signals.received
    if signals.received_at is not None:
        progress.checkpoint_s = time.perf_counter() - signals.received_at
    _judge_exit(proc, case, app, log, stopped=signals.received is not None and not checkpoints)
    return progress


def _watch(proc: subprocess.Popen[bytes], case: Path, log: Path, progress: Progress,
           echo: Callable[[str], None], heartbeat: Callable[[Progress], None] | None,
           n_procs: int) -> None:
    """Follow the solver's log until it exits: a progress line every few seconds, and a
    stop without a checkpoint once the disk is full (each later one would be cut short)."""
    last = 0.0
    while proc.poll() is None:
        time.sleep(0.5)
        try:
            progress.update(log)
            full = is_full(case)
            if not full and time.perf_counter() - last >= PROGRESS_EVERY:
                line = progress.fresh_line()
                if line is not None:
                    echo("  " + line)
                last = time.perf_counter()
                if heartbeat is not None:
                    heartbeat(progress)
        except OSError as err:
            if not is_no_space(err):
                raise
            full = True
        if full:
            _stop_now(proc)
            raise disk_full_error(case, progress.sim_time, latest_checkpoint(case, n_procs))


def _judge_exit(proc: subprocess.Popen[bytes], case: Path, app: str, log: Path,
                stopped: bool) -> None:
    """Raise what the solver's end means: a divergence (its diagnosis file: under mpirun
    its exit status 3 can arrive as 0), or a failure with the log's tail; ``stopped``: a
    stage without checkpoints ended by our own signal, which is no failure."""
    diverged = divergence_error(case, Path(app).name, proc.returncode)
    if diverged is not None:
        raise diverged
    if proc.returncode != 0 and not stopped:
        tail = "".join(log.read_text(errors="replace").splitlines(keepends=True)[-25:])
        raise ToolError(f"{Path(app).name} failed with status {proc.returncode}; log {log}:"
                        f"\n{tail}")


def _stop_now(proc: subprocess.Popen[bytes]) -> None:
    """End the solver without a checkpoint (there is no room for one): mpirun passes
    SIGTERM to the ranks; whatever is left after 10 s is killed."""
    for sig, wait in ((signal.SIGTERM, 10.0), (signal.SIGKILL, 30.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        try:
            proc.wait(timeout=wait)
            break
        except subprocess.TimeoutExpired:
            continue
