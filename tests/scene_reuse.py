"""Reusing a verification scene's kept case for a variant run (another model, form or
switch): the scene lays the case out, the variant drops its results and runs again."""

from __future__ import annotations

import re
import shutil
from pathlib import Path


def clear_results(case: Path) -> None:
    """Drop the time folders after 0, postProcessing and the DEM dumps of a run in ``case``,
    so the next run starts from the same state and its logs hold only its own steps."""
    for d in case.iterdir():
        if re.fullmatch(r"[0-9.e-]+", d.name) and d.name != "0" or d.name == "postProcessing":
            shutil.rmtree(d)
    for dump in (case / "DEM" / "post").glob("dump*"):
        dump.unlink()
