"""A batch of beads that LIGGGHTS inserts into still fluid must not shock it.

An inserted particle came from nowhere: it displaces no fluid, so continuity's d(eps)/dt
must not see its volume. The real coupled binary runs a closed box of water, at rest, into
which one batch appears after a few coupling steps. Checked from physics and definitions:
- in the two coupling steps after the batch the fluid is only dragged by beads that started
  from rest, so no fluid speed exceeds their buoyant free-fall speed g (1 - rho_f/rho_p)
  (t - t_insert), 6 mm/s (drag only slows them): measured 5 um/s; before the fix the
  batch's volume source drove 3.6 m/s (Courant 2.9 on cells of 3 d_p, NaN at 1.5 d_p);
- the solved fluxes carry the batch's volume nowhere: the fluid volume they move across
  cell faces in the insertion step is a tiny fraction of the batch's volume, and fluid plus
  solid volume fill the box (sum eps V + N V_p = V_box) at every written time.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from stirtank_orchestrator.ert.readers import read_foam_field
from stirtank_orchestrator.liggghts.scripts import packed_particles, write_box_script
from stirtank_orchestrator.openfoam.dictionaries import BOX_FACES, Patch, box_block_mesh
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    write_common_dicts,
    write_flow_fields,
)

pytestmark = [pytest.mark.slow, pytest.mark.solver]

P = SceneParameters(dp=0.002, dt_cfd=1e-3, dt_dem=2e-5, end_time=0.008, cell_size=0.01)
BOX = (0.04, 0.04, 0.08)  # m
CELLS = (4, 4, 8)  # 5 d_p cells
N_BEADS = 300
INSERT_STEP = 201  # DEM step: inside coupling step 5 (DEM steps 201-250, t = 0.005)


def _foam_list(path: Path) -> np.ndarray:
    """The label list of constant/polyMesh/owner or neighbour."""
    text = re.sub(r"/\*.*?\*/|//[^\n]*", " ", path.read_text(), flags=re.S)
    body = text[text.index("}") + 1:]
    m = re.search(r"(\d+)\s*\(", body)
    assert m is not None
    n = int(m.group(1))
    values = np.array(body[m.end():body.index(")", m.end())].split(), dtype=int)
    assert values.size == n
    return values


def _grid(case: Path) -> tuple[float, tuple[int, int, int]]:
    """(cell edge, cells per axis) of a scene."""
    cell = float((case / "cell_size").read_text())
    return cell, tuple(round(b / cell) for b in BOX)  # type: ignore[return-value]


def _build(tmp_path_factory, n_procs: int, cell: float = P.cell_size) -> Path:
    case = tmp_path_factory.mktemp(f"insertion-np{n_procs}") / "case"
    case.mkdir()
    (case / "cell_size").write_text(repr(cell))
    cells = _grid(case)[1]
    hi = BOX
    lo = (0.0, 0.0, 0.0)
    patches = [Patch("walls", "wall", "type noSlip;", "type zeroGradient;",
                     " ".join(BOX_FACES.values()))]
    box_block_mesh(case, lo, hi, cells, patches)
    # Courant limit off: this test measures the insertion's kick instead of stopping on it
    write_common_dicts(case, replace(P, n_procs=n_procs, cell_size=cell), write_every=1,
                       checks={"max_courant": 1e6})
    write_flow_fields(case, {"walls": "type noSlip;"}, {"walls": "type zeroGradient;"})
    beads = packed_particles((0.005, 0.005, 0.045), (hi[0] - 0.005, hi[1] - 0.005, 0.075),
                             P.dp, P.rho_p, N_BEADS)
    beads = beads.replace("insert_every once", f"insert_every 100000000 start {INSERT_STEP}")
    write_box_script(case / "in.liggghts", lo, hi, periodic="", dem_time_step=P.dt_dem,
                     particles=beads, contact=P.contact, gravity=(0, 0, -P.g),
                     dump_every=P.dem_steps)
    run_tool(case, ["blockMesh"])
    run_solver(case, n_procs)
    if n_procs > 1:
        run_tool(case, ["reconstructPar"])
    return case


@pytest.fixture(scope="module", params=[(1, 0.01), (2, 0.01), (1, 0.004)],
                ids=["np1", "np2", "np1-cells-2dp"])
def box(request, tmp_path_factory) -> Path:
    """The scene on one rank and on two (each rank sees every particle), and on cells of
    2 d_p (before the fix: a Courant jump of ~3 at 3 d_p, a NaN pressure at 1.5 d_p)."""
    return _build(tmp_path_factory, *request.param)


@pytest.fixture(scope="module")
def serial_box(tmp_path_factory) -> Path:
    return _build(tmp_path_factory, 1)


def _times(case: Path) -> list[tuple[float, Path]]:
    out = []
    for d in case.iterdir():
        try:
            out.append((float(d.name), d))
        except ValueError:
            continue
    return sorted(out)


def _coupling_rows(case: Path) -> np.ndarray:
    return np.loadtxt(case / "postProcessing" / "coupling.dat", ndmin=2)


def test_fluid_after_insertion_is_no_faster_than_the_beads_free_fall(box: Path) -> None:
    rows = _coupling_rows(box)
    counts = dict(zip(np.round(rows[:, 0], 6), rows[:, 1].astype(int), strict=True))
    t_insert = INSERT_STEP * P.dt_dem
    g_buoyant = P.g * (1 - P.rho_f / P.rho_p)
    n_cells = math.prod(_grid(box)[1])
    checked = 0
    for t, folder in _times(box):
        if t == 0:
            continue
        speed = float(np.max(np.linalg.norm(read_foam_field(folder / "U", n_cells), axis=1)))
        if counts[round(t, 6)] == 0:
            assert speed == 0.0  # nothing moves the fluid before the beads exist
            continue
        assert counts[round(t, 6)] == N_BEADS
        if checked == 2:
            # later a bead whose centre crosses a face moves its whole volume to the next
            # cell (centre model): a real displacement, jumpy on cells of 2 d_p
            break
        # beads started from rest at t_insert; drag only slows them, the fluid follows
        bound = g_buoyant * (t - t_insert)
        assert speed <= bound, (t, speed, bound)
        checked += 1
    assert checked == 2


def test_insertion_moves_no_fluid_and_volumes_fill_the_box(box: Path) -> None:
    cell, cells = _grid(box)
    n_cells = math.prod(cells)
    owner = _foam_list(box / "constant" / "polyMesh" / "owner")
    neighbour = _foam_list(box / "constant" / "polyMesh" / "neighbour")
    volume = cell**3
    v_box = n_cells * volume
    v_bead = math.pi * P.dp**3 / 6
    rows = _coupling_rows(box)
    counts = dict(zip(np.round(rows[:, 0], 6), rows[:, 1].astype(int), strict=True))
    first = min(t for t, n in counts.items() if n > 0)
    for t, folder in _times(box):
        if t == 0:
            continue
        eps = read_foam_field(folder / "voidfraction", n_cells)
        n = counts[round(t, 6)]
        # fluid volume + solid volume = the box (centre model, no cell below the bound)
        assert float(np.sum(eps) * volume + n * v_bead) == pytest.approx(v_box, rel=1e-12)
        if round(t, 6) == first:
            phi = read_foam_field(folder / "phi", len(neighbour))
            div = np.zeros(n_cells)
            np.add.at(div, owner[: len(neighbour)], phi)
            np.subtract.at(div, neighbour, phi)
            moved = 0.5 * float(np.sum(np.abs(div))) * P.dt_cfd
            # the beads moved < 1e-5 m in the step: their own displacement flow is tiny
            assert moved < 1e-3 * N_BEADS * v_bead, (moved, N_BEADS * v_bead)


@pytest.mark.parametrize(("predictor", "field"), [("no", "p"), ("yes", "U")])
def test_nan_fluid_stops_through_the_monitor(serial_box: Path, tmp_path: Path, predictor: str,
                                             field: str) -> None:
    """A fluid that overflows (U = 1e200 m/s: its convection flux is inf) makes the first
    solve NaN (the pressure without momentum predictor, else U); the run must stop right
    after that solve with divergence.json, status 3 and the last good state kept."""
    import shutil

    from stirtank_orchestrator.runner.local import DivergenceError

    case = tmp_path / "nan"
    case.mkdir()
    for name in ("constant", "system", "in.liggghts", "DEM"):
        src = serial_box / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, case / name)
    shutil.copytree(serial_box / "0", case / "0")
    u_file = case / "0" / "U"
    u_file.write_text(re.sub(r"internalField\s+[^;]+;", "internalField uniform (1e200 0 0);",
                             u_file.read_text()))
    solution = case / "system" / "fvSolution"
    solution.write_text(re.sub(r"momentumPredictor\s+\w+;", f"momentumPredictor {predictor};",
                               solution.read_text()))
    with pytest.raises(DivergenceError) as failure:
        run_solver(case)
    diagnosis = failure.value.diagnosis
    assert diagnosis["criterion"] == "fluidNotFinite"
    assert f"the {field} solve gave NaN" in diagnosis["advice"]  # caught right after it
    assert diagnosis["time"] == pytest.approx(P.dt_cfd)
    assert diagnosis["last_good_time"] == pytest.approx(0.0)
    rows = _coupling_rows(case)
    assert rows.shape[0] == 1  # stopped within the first coupling step
    assert not (case / "0.001").exists()  # nothing written past the last good time
    kept = read_foam_field(case / "0" / "U", math.prod(CELLS))
    assert np.all(np.isfinite(kept)) and float(kept[0, 0]) == pytest.approx(1e200)
