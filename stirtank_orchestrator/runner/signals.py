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
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from stirtank_orchestrator.exit_status import StoppedAtCheckpoint

#: what a running solver is sent to write a checkpoint and stop
CHECKPOINT_SIGNAL = signal.SIGUSR1
#: what ends a run with a checkpoint: Ctrl-C, a scheduler's stop, Slurm's early warning
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGUSR1)


class forward_signals:  # noqa: N801 - a context manager that reads like a function
    """While a child runs, SIGINT, SIGTERM and SIGUSR1 to this process all become the
    child's checkpoint signal (SIGUSR1: write now and stop), so Ctrl-C, a scheduler's
    SIGTERM and Slurm's early warning end alike: checkpoint, then ``interrupted``. The
    child runs in its own session, so a terminal's Ctrl-C reaches only this process."""

    SIGNALS = STOP_SIGNALS

    def __init__(self, proc: subprocess.Popen[bytes] | None = None,
                 child_signal: int = CHECKPOINT_SIGNAL):
        self.proc = proc
        #: what the child is sent: the checkpoint signal, or SIGTERM for a child with
        #: nothing to keep (``run_logged``'s ``checkpoints=False``)
        self.child_signal = child_signal
        self.saved: dict[int, object] = {}
        self.received: int | None = None
        self.received_at: float | None = None  # perf_counter of the first signal

    def _pass_on(self, signum: int, _frame: object) -> None:
        self.received = signum
        if self.received_at is None:
            self.received_at = time.perf_counter()
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(self.child_signal)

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


#: the stops received in each open ``stop_signals_interrupt`` scope, innermost last
_received: list[list[str]] = []


@contextmanager
def stop_signals_interrupt(stage: list[str]) -> Iterator[None]:
    """Outside a child (meshing, copying), SIGTERM and SIGUSR1 interrupt like Ctrl-C."""
    received: list[str] = []

    def _raise(signum: int, _frame: object) -> None:
        received.append(f"interrupted by {signal.Signals(signum).name} during {stage[0]}")
        raise Interrupted(received[-1])

    _received.append(received)
    try:
        with _handlers(_raise):
            yield
    finally:
        _received.remove(received)


def raise_if_stopped() -> None:
    """Raise the stop a handler raised where Python drops exceptions.

    Why: a handler runs at the next bytecode, which may be in an ``os.fork`` callback
    (logging's lock release) or a ``__del__``; Python prints "Exception ignored" and goes
    on, so a SIGTERM at that moment was lost (CI: the case meshed, the run went to its
    end). Called just after such a place, it raises what was dropped."""
    for received in _received:
        if received:
            raise Interrupted(received[0])


@contextmanager
def stop_signals_held() -> Iterator[None]:
    """A stop signal during the block takes effect just after it, as it would have before.

    Why: moving a newly written case onto its folder is many renames; a stop between two of
    them would leave the case half old, half new. Held, the move completes and then the
    signal is raised again, so whoever handles it (an :class:`Interrupted`, Ctrl-C, the
    default death) acts on a whole case."""
    pending: list[int] = []
    with _handlers(lambda signum, _frame: pending.append(signum)):
        yield
    if pending:
        signal.raise_signal(pending[0])


@contextmanager
def _handlers(handler: Callable[[int, object], None]) -> Iterator[None]:
    """``handler`` for every stop signal during the block, the earlier ones after it."""
    saved = {}
    try:
        for s in STOP_SIGNALS:
            saved[s] = signal.signal(s, handler)
    except ValueError:  # not the main thread: leave the handlers alone
        pass
    try:
        yield
    finally:
        for s, earlier in saved.items():
            signal.signal(s, earlier)  # type: ignore[arg-type]
