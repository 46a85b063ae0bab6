"""LIGGGHTS dump and OpenFOAM field readers on small hand-written files."""

from __future__ import annotations

import numpy as np
import pytest

from stirtank_orchestrator.ert.readers import (
    find_dumps,
    read_foam_field,
    read_liggghts_dump,
    read_liggghts_dumps,
    read_void_fraction_series,
)


def dump_text(step: int, rows: list[list[float]], cols: str) -> str:
    body = "\n".join(" ".join(str(v) for v in r) for r in rows)
    return (
        f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(rows)}\n"
        "ITEM: BOX BOUNDS ff ff ff\n-0.13 0.13\n-0.13 0.13\n0 0.26\n"
        f"ITEM: ATOMS {cols}\n{body}\n"
    )


def test_dump_columns_follow_the_header(tmp_path):
    f = tmp_path / "dump100.liggghts"
    f.write_text(dump_text(100, [[0.001, 7, 2, 0.01, 0.02, 0.03], [0.001, 8, 1, 0, 0, 0.1]],
                           "radius id type z y x"))
    (fr,) = read_liggghts_dump(f)
    assert fr.timestep == 100 and fr.n == 2
    np.testing.assert_array_equal(fr.ids, [7, 8])
    np.testing.assert_allclose(fr.positions[0], [0.03, 0.02, 0.01])
    np.testing.assert_allclose(fr.diameters, [0.002, 0.002])
    assert fr.velocities is None and fr.omega is None


def test_dumps_are_sorted_by_timestep_not_name(tmp_path):
    cols = "id x y z vx vy vz omegax omegay omegaz radius"
    for step in (2000, 100, 30000):
        (tmp_path / f"dump{step}.liggghts").write_text(
            dump_text(step, [[1, 0, 0, 0.1, 1, 2, 3, 4, 5, 6, 0.001]], cols)
        )
    frames = read_liggghts_dumps(str(tmp_path / "dump*.liggghts"))
    assert [f.timestep for f in frames] == [100, 2000, 30000]
    np.testing.assert_allclose(frames[0].velocities, [[1, 2, 3]])
    np.testing.assert_allclose(frames[0].omega, [[4, 5, 6]])
    assert [p.rsplit("dump", 1)[1] for p in find_dumps(str(tmp_path / "dump*"))] == [
        "100.liggghts", "2000.liggghts", "30000.liggghts"
    ]


def test_truncated_dump_is_an_error(tmp_path):
    f = tmp_path / "dump1.liggghts"
    f.write_text(dump_text(1, [[1, 0, 0, 0.1]], "id x y z").replace("1\nITEM: BOX", "3\nITEM: BOX"))
    with pytest.raises(ValueError, match="header says 3 atoms"):
        read_liggghts_dump(f)


FOAM_HEADER = """FoamFile
{
    version     2.0;
    format      ascii;
    class       %s;
    object      %s;
}
// * * * //
dimensions      [0 0 0 0 0 0 0];
"""


def test_foam_nonuniform_scalar_and_vector_lists(tmp_path):
    s = tmp_path / "voidfraction"
    s.write_text(FOAM_HEADER % ("volScalarField", "voidfraction")
                 + "internalField   nonuniform List<scalar>\n3\n(\n0.9\n1\n0.95\n)\n;\n"
                 + "boundaryField { wall { type zeroGradient; } }\n")
    np.testing.assert_allclose(read_foam_field(s), [0.9, 1.0, 0.95])
    c = tmp_path / "C"
    c.write_text(FOAM_HEADER % ("volVectorField", "C")
                 + "internalField nonuniform List<vector> 2((0 0 0.1) (1e-2 -2 3));\n")
    np.testing.assert_allclose(read_foam_field(c), [[0, 0, 0.1], [0.01, -2, 3]])


def test_foam_uniform_field_needs_cell_count(tmp_path):
    s = tmp_path / "voidfraction"
    s.write_text(FOAM_HEADER % ("volScalarField", "voidfraction") + "internalField uniform 1;\n")
    np.testing.assert_allclose(read_foam_field(s, n_cells=4), np.ones(4))
    with pytest.raises(ValueError, match="n_cells"):
        read_foam_field(s)


def test_void_fraction_series_in_time_order(tmp_path):
    for t, v in (("0.5", "0.8"), ("0.25", "0.9")):
        d = tmp_path / t
        d.mkdir()
        (d / "voidfraction").write_text(
            FOAM_HEADER % ("volScalarField", "voidfraction")
            + f"internalField nonuniform List<scalar> 2({v} 1);\n"
        )
    z = tmp_path / "0"
    z.mkdir()
    (z / "C").write_text(FOAM_HEADER % ("volVectorField", "C")
                         + "internalField nonuniform List<vector> 2((0 0 0) (0 0 1));\n")
    (z / "V").write_text(FOAM_HEADER % ("volScalarField", "V") + "internalField uniform 0.5;\n")
    times, c, v, fields = read_void_fraction_series(tmp_path)
    np.testing.assert_allclose(times, [0.25, 0.5])
    np.testing.assert_allclose(v, [0.5, 0.5])
    np.testing.assert_allclose(fields[1], [0.8, 1.0])
    assert c.shape == (2, 3)


def test_foam_list_size_mismatch_is_an_error(tmp_path):
    s = tmp_path / "voidfraction"
    s.write_text(FOAM_HEADER % ("volScalarField", "voidfraction")
                 + "internalField nonuniform List<scalar> 3(1 1);\n")
    with pytest.raises(ValueError, match="says 3 entries"):
        read_foam_field(s)
