"""Optional MPI: share frames among ranks only when actually launched under ``mpirun``.

mpi4py is imported lazily and only if the environment says we run under MPI with more than
one rank; otherwise (or if mpi4py is missing) everything is serial.
"""

from __future__ import annotations

import os
import warnings
from typing import Any

_SIZE_VARS = (
    "OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS", "MV2_COMM_WORLD_SIZE",
)


def mpi_world_size_from_env() -> int:
    for var in _SIZE_VARS:
        val = os.environ.get(var)
        if val and val.isdigit():
            return int(val)
    return 1


def world_comm() -> Any | None:
    """COMM_WORLD when running under MPI with > 1 rank and mpi4py is present, else None."""
    if mpi_world_size_from_env() <= 1:
        return None
    try:
        from mpi4py import MPI  # noqa: PLC0415  (lazy on purpose)
    except ImportError:
        warnings.warn("running under MPI but mpi4py is missing: every rank runs serially",
                      stacklevel=2)
        return None
    return MPI.COMM_WORLD if MPI.COMM_WORLD.Get_size() > 1 else None


def my_share(n_items: int, rank: int, size: int) -> range:
    """Round-robin share of item indices for ``rank`` of ``size`` (frames are similar cost)."""
    if not (0 <= rank < size):
        raise ValueError(f"rank {rank} outside 0..{size - 1}")
    return range(rank, n_items, size)
