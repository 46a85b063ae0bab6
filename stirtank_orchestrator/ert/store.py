"""Compact HDF5 store of post-processing results, written atomically with provenance.

A nested mapping becomes groups; arrays and numbers become datasets; strings become
variable-length string datasets. The file appears only when complete (temp file + rename in
the same folder), so a failed run never leaves a partial ``results.h5``.
"""

from __future__ import annotations

import errno
import os
import platform
import sys
import tempfile
from collections.abc import Mapping
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import h5py
import numpy as np

FORMAT_VERSION = "1"


def versions() -> dict[str, str]:
    """Versions of everything that shaped the numbers."""
    import scipy

    from stirtank_orchestrator import __version__

    return {
        "stirtank_orchestrator": __version__,
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "h5py": h5py.__version__,
        "platform": platform.platform(),
        "results_format": FORMAT_VERSION,
    }


@contextmanager
def atomic_path(path: str | os.PathLike[str]):
    """Yield a temp path beside ``path``; rename onto it only if the block succeeds."""
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{final.name}.", suffix=".tmp", dir=final.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the usual mode
        os.replace(tmp, final)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _write(group: h5py.Group, tree: Mapping[str, Any]) -> None:
    for key, val in tree.items():
        name = str(key)
        if val is None:
            continue
        if isinstance(val, Mapping):
            _write(group.create_group(name), val)
        elif isinstance(val, str):
            group.create_dataset(name, data=val, dtype=h5py.string_dtype())
        elif isinstance(val, (bool, np.bool_)):
            group.create_dataset(name, data=np.bool_(val))
        else:
            arr = np.asarray(val)
            if arr.dtype.kind in "US":
                group.create_dataset(
                    name, data=arr.astype(object), dtype=h5py.string_dtype()
                )
            elif arr.ndim >= 1 and arr.size > 64:
                group.create_dataset(name, data=arr, compression="gzip", shuffle=True)
            else:
                group.create_dataset(name, data=arr)


def write_results(
    path: str | os.PathLike[str],
    results: Mapping[str, Any],
    *,
    case_spec: str = "",
    extra_provenance: Mapping[str, Any] | None = None,
) -> Path:
    """Write ``results`` under the root of ``path`` plus a ``provenance`` group."""
    prov: dict[str, Any] = {
        "versions": versions(),
        "created_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "case_spec": case_spec,
    }
    if extra_provenance:
        prov.update(extra_provenance)
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as fh:
            _write(fh, results)
            _write(fh.create_group("provenance"), prov)
    return Path(path)


def _read(group: h5py.Group) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, item in group.items():
        if isinstance(item, h5py.Group):
            out[key] = _read(item)
        else:
            val = item[()]
            if isinstance(val, bytes):
                val = val.decode()
            elif isinstance(val, np.ndarray) and val.dtype == object:
                val = np.array([v.decode() if isinstance(v, bytes) else v for v in val.ravel()])
            elif isinstance(val, np.generic):
                val = val.item()
            out[key] = val
    return out


def read_results(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The whole file as nested dicts of numpy arrays / Python scalars / strings; a file
    that is there but cannot be read (truncated, not HDF5) is named, never taken as
    absent."""
    from stirtank_orchestrator.exit_status import BadInput

    if not Path(path).is_file():
        raise FileNotFoundError(errno.ENOENT, "no post-processing results", str(path))
    try:
        with h5py.File(path, "r") as fh:
            return _read(fh)
    except OSError as exc:
        run = Path(path).parent.parent
        raise BadInput(f"{path}: damaged, not a readable HDF5 file ({exc}); hint: stirtank "
                       f"post {run} writes it again") from None
