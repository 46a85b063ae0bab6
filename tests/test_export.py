"""stirtank export: the series read back with meshio and pyvista hold what the run wrote.

A real np-2 run of one settling bead: the particle series against the dumps, the fluid
series against OpenFOAM's own reader of the decomposed case (matched cell by cell by
position), and the exported fluid force against Newton's second law for the bead (no
contact: F = m (dv/dt + g), dv/dt from two dumps)."""

import math
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import tomli_w

from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.ert.readers import find_dumps, read_liggghts_dump

pytestmark = [pytest.mark.slow, pytest.mark.solver]

DP, RHO_P, DEM_DT, DUMP = 0.002, 2500.0, 2e-5, 1e-3


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    case = tmp_path_factory.mktemp("export") / "bead"
    data = preset_data("settling")
    data["models"]["drag"] = "Gidaspow"
    data["schedule"]["end_time"] = 0.3
    data["numerics"].update(write_interval=0.15, dump_interval=DUMP)
    case.mkdir()
    (case / "case.toml").write_text(tomli_w.dumps(data))
    cli = [sys.executable, "-m", "stirtank_orchestrator.cli"]
    run = subprocess.run([*cli, "run", str(case), "--np", "2"], capture_output=True,
                         text=True, check=False)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    out = subprocess.run([*cli, "export", str(case)], capture_output=True, text=True,
                         check=False)
    assert out.returncode == 0, out.stderr
    again = subprocess.run([*cli, "export", str(case)], capture_output=True, text=True,
                           check=False)
    assert again.returncode == 2 and "--overwrite" in again.stderr  # nothing overwritten
    return case


def _series(pvd):
    root = ET.parse(pvd).getroot()
    return [(float(d.get("timestep")), pvd.parent / d.get("file")) for d in root.iter("DataSet")]


def test_the_particle_series_holds_every_dump_as_written(exported):
    import meshio

    dumps = [d for d in find_dumps(str(exported / "DEM" / "post" / "dump*.liggghts"))
             if read_liggghts_dump(d)[0].n > 0]  # dumps before the first bead are left out
    series = _series(exported / "export" / "particles.pvd")
    assert len(series) == len(dumps)
    for (t, vtu), dump in zip(series, dumps, strict=True):
        (frame,) = read_liggghts_dump(dump)
        mesh = meshio.read(vtu)
        assert t == pytest.approx(frame.timestep * DEM_DT, rel=1e-12)
        assert np.array_equal(mesh.points, frame.positions)  # the dump's numbers, as read
        assert np.array_equal(mesh.point_data["id"], frame.ids)
        assert np.array_equal(mesh.point_data["velocity"], frame.velocities)
        assert np.array_equal(mesh.point_data["fluid_force"], frame.forces)


def test_the_fluid_force_balances_the_beads_acceleration(exported):
    import meshio

    series = [(t, meshio.read(v)) for t, v in _series(exported / "export" / "particles.pvd")
              if t >= 0.1 - 1e-9]  # past the start's acceleration (~0.05 s)
    mass = RHO_P * math.pi * DP**3 / 6
    t = np.array([s[0] for s in series])
    vz = np.array([m.point_data["velocity"][0, 2] for _, m in series])
    fz = np.array([m.point_data["fluid_force"][0, 2] for _, m in series])
    # a dump every coupling step, and the explicit fluid force is constant over a step:
    # m (v_end - v_start) = sum (F_k - m g) dt exactly, up to which end of its step a
    # dump's force belongs to: |F_first - F_last| dt, stated as the tolerance
    dt = np.diff(t)
    impulse = float(np.sum(fz[:-1] * dt))
    expected = mass * (vz[-1] - vz[0]) + mass * 9.81 * (t[-1] - t[0])
    tol = abs(fz[0] - fz[-1]) * dt.max() + 1e-6 * mass * 9.81 * (t[-1] - t[0])
    assert abs(impulse - expected) <= tol, (impulse, expected, tol)


def test_the_fluid_series_matches_openfoams_reader_cell_by_cell(exported):
    import pyvista as pv
    from scipy.spatial import cKDTree

    series = _series(exported / "export" / "fluid.pvd")
    assert [t for t, _ in series] == [0.15, 0.3]
    ours = pv.read(series[-1][1])
    reader = pv.POpenFOAMReader(str(exported / f"{exported.name}.foam"))
    reader.case_type = "decomposed"
    reader.set_active_time_value(0.3)
    theirs = reader.read()["internalMesh"]
    assert theirs.n_cells == ours.n_cells
    a, b = ours.cell_centers().points, theirs.cell_centers().points
    dist, index = cKDTree(b).query(a)
    # VTK's OpenFOAM reader keeps points and fields in single precision: coordinates up
    # to 0.15 m round by 0.15 x 2^-24 = 9e-9 m, values by 6e-8 of themselves
    assert dist.max() < 2e-8 and len(set(index)) == len(index)  # one to one
    for name in ("voidfraction", "p", "U"):
        mine, other = ours.cell_data[name], theirs.cell_data[name][index]
        scale = np.abs(mine).max()
        assert np.allclose(mine, other, rtol=1.2e-7, atol=1.2e-7 * scale), name
    assert set(np.unique(ours.cell_data["ring"])) <= set(range(1, 7))
