"""A full disk during a run: noticed, the solver stopped, the run's record still written.

Why the solver is stopped instead of left to run on: its writes on a full disk fail
without a word (OpenFOAM's streams, LIGGGHTS' dumps and restarts), so every later
checkpoint would be cut short; the last one written whole is what ``--resume`` goes on
from once there is room. Why a reserve: run.json must say what happened, and a full disk
has no room for it; a small file kept from the run's start gives that room back.
"""

from __future__ import annotations

import errno
import os
from pathlib import Path

from stirtank_orchestrator.exit_status import RunFailed

#: below this many free bytes the disk counts as full: no checkpoint of the smallest case
#: fits (a tiny case's is ~0.3 MB), and the solver's writes are failing already
FULL_BELOW = 1 << 20
#: the room kept for run.json (a record is a few kB)
RESERVE_BYTES = 64 << 10
RESERVE_FILE = ".run-reserve"


class DiskFull(RunFailed):
    """The disk holding the case filled during the run (exit 3)."""


def free_bytes(folder: Path) -> int:
    st = os.statvfs(folder)
    return st.f_bavail * st.f_frsize


def is_full(folder: Path) -> bool:
    return free_bytes(folder) < FULL_BELOW


def is_no_space(err: BaseException) -> bool:
    return isinstance(err, OSError) and err.errno in (errno.ENOSPC, errno.EDQUOT)


def keep_reserve(case: Path) -> None:
    """Set aside room for the run's record; a disk already too full to hold it is not an
    error here (the run's own checks say so)."""
    try:
        (case / RESERVE_FILE).write_bytes(b"\0" * RESERVE_BYTES)
    except OSError as err:
        if not is_no_space(err):
            raise
        (case / RESERVE_FILE).unlink(missing_ok=True)


def release_reserve(case: Path) -> None:
    (case / RESERVE_FILE).unlink(missing_ok=True)


def disk_full_error(case: Path, t: float, checkpoint: str | None) -> DiskFull:
    where = f"the last whole checkpoint is t = {checkpoint} s" if checkpoint else \
        "no checkpoint was written whole yet"
    return DiskFull(f"the disk holding {case} is full ({free_bytes(case)} bytes free) at "
                    f"t = {t:g} s: the solver was stopped, as its writes were failing; "
                    f"{where}; hint: free space, then stirtank run {case} --resume")
