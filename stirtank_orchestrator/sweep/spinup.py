"""Members from rest that share one liquid spin-up.

Why: the spin-up depends on the tank, the impeller and its speed, the liquid, the mesh
and the numerics, not on the beads (``flow.reuse``); a force or contact study at one
speed needs it once. The members of one group (same liquid keys and mesh key) take a
lock file in the sweep folder: the first develops the flow while holding it and lets go
once its run.json records the developed flow; the others, waiting on the lock, then find
it and start from it with ``--flow-from``. The lock is ``flock``'s: it is released by the
kernel when its holder dies, so a killed member never blocks the group.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case.writer import flat_keys, mesh_key
from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.flow.reuse import donor_flow, liquid_keys
from stirtank_orchestrator.sweep.state import member_dir

SPINUP_DIR = "spinups"


def shares_flow(spec: CaseSpec) -> bool:
    """Whether the case develops a liquid flow before its beads (one a group can share)."""
    return spec.schedule.initial_flow != "none" and spec.impeller is not None


def liquid_key(spec: CaseSpec) -> str:
    """What the liquid flow before the beads depends on, as a short hash."""
    data = {"liquid": liquid_keys(flat_keys(spec.model_dump(mode="json"))),
            "mesh": mesh_key(spec)}
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:16]


class SpinupGroup:
    """The lock and the donors of one liquid flow in a sweep."""

    def __init__(self, sweep: Path, manifest: dict[str, Any], spec: CaseSpec) -> None:
        self.spec = spec
        self.path = sweep / SPINUP_DIR / f"{liquid_key(spec)}.lock"
        given = [Path(manifest["flow_from"])] if manifest.get("flow_from") else []
        self.candidates = given + [member_dir(sweep, m["name"]) for m in manifest["members"]
                                   if m.get("start", "rest") == "rest"]
        self._fd: int | None = None

    @property
    def held(self) -> bool:
        return self._fd is not None

    def __enter__(self) -> SpinupGroup:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT)
        fcntl.flock(fd, fcntl.LOCK_EX)  # waits while another member develops the flow
        self._fd = fd
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()

    def release(self) -> None:
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None

    def developed(self, case: Path) -> bool:
        """``case`` holds a developed flow this group can start from."""
        try:
            donor_flow(case, self.spec)
        except BadInput:
            return False
        return True

    def donor(self, case: Path) -> Path | None:
        """The first candidate (the sweep's flow_from, then the members) other than
        ``case`` whose developed flow fits; None: ``case`` develops its own."""
        for c in self.candidates:
            if c.resolve() != case.resolve() and self.developed(c):
                return c
        return None
