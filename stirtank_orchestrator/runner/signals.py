"""Stop signals, turned into checkpoints: while a solver runs, and between its stages.

Why one place: Ctrl-C, a scheduler's SIGTERM and Slurm's early warning (SIGUSR1) must all
end a run the same way, with a checkpoint and ``interrupted`` (exit status 4), whether they
arrive while the solver runs (it is told to write now and stop) or while Python meshes or
copies (the stage is abandoned and :class:`Interrupted` raised).
"""

from __future__ import annotations

import signal
import subprocess
import time
from collections.abc import Iterator
from contextlib import contextmanager

from stirtank_orchestrator.exit_status import StoppedAtCheckpoint

#: what a running solver is sent to write a checkpoint and stop
CHECKPOINT_SIGNAL = signal.SIGUSR1


class forward_signals:  # noqa: N801 - a context manager that reads like a function
    """While a child runs, SIGINT, SIGTERM and SIGUSR1 to this process all become the
    child's checkpoint signal (SIGUSR1: write now and stop), so Ctrl-C, a scheduler's
    SIGTERM and Slurm's early warning end alike: checkpoint, then ``interrupted``. The
    child runs in its own session, so a terminal's Ctrl-C reaches only this process."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGUSR1)

    def __init__(self, proc: subprocess.Popen[bytes] | None = None):
        self.proc = proc
        self.saved: dict[int, object] = {}
        self.received: int | None = None
        self.received_at: float | None = None  # perf_counter of the first signal

    def _pass_on(self, signum: int, _frame: object) -> None:
        self.received = signum
        if self.received_at is None:
            self.received_at = time.perf_counter()
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(CHECKPOINT_SIGNAL)

    def attach(self, proc: subprocess.Popen[bytes]) -> bool:
        """The child has started: from now on a stop signal becomes its checkpoint. True
        when a stop came before (the caller ends the child: it has nothing to save)."""
        self.proc = proc
        return self.received is not None

    def __enter__(self) -> forward_signals:
        try:
            for s in self.SIGNALS:
                self.saved[s] = signal.signal(s, self._pass_on)
        except ValueError:  # not the main thread: leave the handlers alone
            pass
        return self

    def __exit__(self, *exc: object) -> None:
        for s, handler in self.saved.items():
            signal.signal(s, handler)  # type: ignore[arg-type]


class Interrupted(StoppedAtCheckpoint):
    """A stop signal ended a stage; the message says which signal and where."""


@contextmanager
def stop_signals_interrupt(stage: list[str]) -> Iterator[None]:
    """Outside a child (meshing, copying), SIGTERM and SIGUSR1 interrupt like Ctrl-C."""
    def _raise(signum: int, _frame: object) -> None:
        raise Interrupted(f"interrupted by {signal.Signals(signum).name} during {stage[0]}")

    saved = {}
    try:
        for s in (signal.SIGINT, signal.SIGTERM, signal.SIGUSR1):
            saved[s] = signal.signal(s, _raise)
    except ValueError:  # not the main thread
        pass
    try:
        yield
    finally:
        for s, handler in saved.items():
            signal.signal(s, handler)  # type: ignore[arg-type]
