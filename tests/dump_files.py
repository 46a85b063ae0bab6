"""LIGGGHTS dump files for the post-processing and report tests: one writer, so every
synthetic run has the columns and box of the solver's own dumps (tests/ is on the path)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

#: the thesis tank's radius and liquid height [m]: the box of the synthetic dumps
R, H = 0.1255, 0.251


def write_dump(path: Path, step: int, pos: np.ndarray) -> None:
    """One frame of beads at ``pos`` (N x 3), at rest, 2 mm across."""
    rows = "\n".join(f"{i + 1} 1 {float(x)!r} {float(y)!r} {float(z)!r} 0 0 0 0 0 0 0.001"
                     for i, (x, y, z) in enumerate(np.asarray(pos, dtype=float)))
    path.write_text(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(pos)}\n"
                    f"ITEM: BOX BOUNDS ff ff ff\n{-R} {R}\n{-R} {R}\n0 {H}\n"
                    "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius\n"
                    + rows + "\n")
