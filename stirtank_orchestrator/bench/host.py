"""The machine a benchmark ran on: CPU, cores and load, recorded beside every figure.

Why its own module: the bench (``bench.suite``) and the lever table
(``bench.cost_accuracy``) both record it, and the bench's tables render the lever table;
here neither needs the other.
"""

from __future__ import annotations

import os
import platform
from pathlib import Path
from typing import Any

NOTE = "a shared 2-core machine: times are noisy, ratios less so"


def machine() -> dict[str, Any]:
    cpu = platform.processor()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu or platform.machine(), "cores": os.cpu_count(),
            "load_average": [round(x, 2) for x in os.getloadavg()], "note": NOTE}
