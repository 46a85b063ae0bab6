"""One run per case at a time, and no solver outliving the run that started it.

Why: a solver started in its own session (so that a terminal's Ctrl-C reaches only the
orchestrator, which turns it into a checkpoint) would go on alone if the orchestrator were
killed, and a second ``stirtank run`` would then write the same files beside it (the
coupling log got NUL-filled holes that way). So the solver gets the checkpoint signal
when its parent dies (Linux's parent-death signal), and it inherits the case's lock, so
the case stays locked until the last process of the run has exited.
"""

from __future__ import annotations

import ctypes
import fcntl
import os
import signal
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from stirtank_orchestrator import contracts
from stirtank_orchestrator.exit_status import BadInput

LOCK_FILE = Path(contracts.LOCK_FILE)
_PR_SET_PDEATHSIG = 1


class CaseLocked(BadInput):
    """Another run (or a solver left from one) still works in this case."""


@contextmanager
def case_lock(case: Path) -> Iterator[int]:
    """Hold the case's run lock; yields the lock's file descriptor (pass it to children)."""
    path = case / LOCK_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = path.read_text().strip() or "?"
            raise CaseLocked(f"{case} is in use by another run (pid {holder}, or a solver it "
                             "started that is still finishing): wait for it, or stop it with "
                             "SIGUSR1 (it checkpoints), then run again") from None
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode())
        yield fd
    finally:
        os.close(fd)


def die_with_parent(signum: int = signal.SIGUSR1) -> Callable[[], None]:
    """A ``preexec_fn``: the child gets ``signum`` when the orchestrator dies (Linux)."""
    def _set() -> None:
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signum), 0, 0, 0)
        except (OSError, AttributeError):  # not Linux: the lock still guards the case
            pass
    return _set
