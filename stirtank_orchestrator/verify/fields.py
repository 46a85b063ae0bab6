"""Read ASCII OpenFOAM internal fields (the few the verification scenes need)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

_NONUNIFORM = re.compile(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(", re.S)
_UNIFORM = re.compile(r"internalField\s+uniform\s+([^;]+);")


def read_internal_scalar(path: Path) -> np.ndarray:
    return _read(path, "scalar")


def read_internal_vector(path: Path) -> np.ndarray:
    return _read(path, "vector").reshape(-1, 3)


def _read(path: Path, kind: str) -> np.ndarray:
    text = path.read_text()
    m = _NONUNIFORM.search(text)
    if m:
        if m.group(1) != kind:
            raise ValueError(f"{path}: holds List<{m.group(1)}>, expected {kind}")
        n = int(m.group(2))
        body = text[m.end():]
        width = 1 if kind == "scalar" else 3
        values = np.array(body.replace("(", " ").replace(")", " ").split()[: n * width], float)
        return values
    u = _UNIFORM.search(text)
    if u:
        raise ValueError(f"{path}: uniform internalField {u.group(1)}; cell count unknown")
    raise ValueError(f"{path}: no internalField found")
