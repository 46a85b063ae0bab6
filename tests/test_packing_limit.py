"""Cells smaller than a bead: the packing limit keeps every cell's solid fraction at or
below 1 - voidfractionMin and passes the excess on, so no solid volume is lost.

The scene is the real solver on a packed bed (722 beads of 2 mm, solids ~0.26 overall)
in a periodic box of 1 mm cells: a bead is four cells' volume, so the divided model
alone puts more solid in some cells than they can hold. Why it matters: the thesis
tank's 2 mm blades, baffles and shaft are meshed with sub-bead cells, and the run
stopped there with a raw void fraction of -0.215 before this limit.
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFieldFile

from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify import hindered_settling

pytestmark = [pytest.mark.slow, pytest.mark.solver]

CELL = 1e-3  # m, after refinement: half a bead diameter
EPS_MIN = 0.3  # the scene's voidfractionMin (verify/common.py)


def _bed_in_small_cells(tmp_path: Path, n_procs: int, packing_limit: float | None) -> Path:
    case = tmp_path / "bed"
    params = hindered_settling.DEFAULTS.with_overrides(
        {"void_fraction_model": "divided", "voidfraction": "0.6", "cell_size": "0.004",
         "end_time": "0.003", "n_procs": str(n_procs)})
    hindered_settling.run(params, keep=case)  # writes the bed and runs three steps
    block = case / "system" / "blockMeshDict"
    block.write_text(block.read_text().replace("(3 3 20)", "(12 12 80)"))
    coupling = case / "constant" / "couplingProperties"
    text = coupling.read_text()
    # a raw bound the limit must beat by itself (the scene's own is 0.05)
    text = re.sub(r"(minVoidfraction\s+)[^;]+;", r"\g<1>1e-6;", text)
    if packing_limit is not None:
        text = text.replace("voidfractionMin", f"packingLimit {packing_limit};\nvoidfractionMin",
                            1)
    coupling.write_text(text)
    for d in case.iterdir():
        if d.name.startswith(("0.", "processor")) or d.name == "postProcessing":
            shutil.rmtree(d)
    run_tool(case, ["blockMesh"])
    run_solver(case, n_procs)
    return case


def _coupling_rows(case: Path) -> np.ndarray:
    lines = (case / "postProcessing" / "coupling.dat").read_text().splitlines()
    return np.array([[float(v) for v in ln.split()] for ln in lines if not ln.startswith("#")])


def _voidfraction(case: Path, time: str) -> np.ndarray:
    parts = sorted(case.glob("processor*"))
    if not parts:
        return np.asarray(FoamFieldFile(case / time / "voidfraction").internal_field)
    return np.concatenate([np.asarray(FoamFieldFile(p / time / "voidfraction").internal_field)
                           for p in parts])


@pytest.mark.parametrize("n_procs", [1, 2])
def test_small_cells_hold_at_most_their_share_and_no_volume_is_lost(tmp_path, n_procs):
    case = _bed_in_small_cells(tmp_path, n_procs, packing_limit=None)
    rows = _coupling_rows(case)
    n_beads = rows[:, 1]
    raw_min = rows[:, 4]
    assert (n_beads == n_beads[0]).all() and n_beads[0] > 500
    # the raw figure never falls below the cap 1 - packingLimit = voidfractionMin
    # (the limit treats 1e-12 relative above the cap as round-off)
    assert raw_min.min() >= EPS_MIN * (1 - 1e-9)
    eps = _voidfraction(case, "0.003")
    assert eps.size == 12 * 12 * 80
    # every cell is CELL^3; the solid the fluid sees is the beads' volume. The field is
    # written with 12 significant digits (|error| <= 5e-13 per cell), so the sum of
    # (1 - eps) over 11,520 cells, ~3,000, is off by at most 5.8e-9: 2e-12 relative
    solid = float(np.sum(1 - eps)) * CELL**3
    beads = n_beads[-1] * math.pi * 0.002**3 / 6
    assert solid == pytest.approx(beads, rel=1e-9)


def test_without_the_limit_the_scene_overfills_cells(tmp_path):
    """The scene really stresses the limit: capped only at 0.999, cells go below 0.3."""
    case = _bed_in_small_cells(tmp_path, 1, packing_limit=0.999)
    raw_min = _coupling_rows(case)[:, 4]
    assert raw_min.min() < EPS_MIN / 10
