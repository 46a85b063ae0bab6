"""The generated case holds only what its models use, OpenFOAM itself reads every
dictionary, MRF and LIGGGHTS agree on the rotation, and a failure writes nothing."""

import math
import re
import subprocess

import numpy as np
import pytest

from stirtank_orchestrator.case.writer import write_case
from stirtank_orchestrator.case_model import SpecError, from_preset, loads, plan
from stirtank_orchestrator.case_model.io import dumps
from stirtank_orchestrator.runner.local import foam_env


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    case = tmp_path_factory.mktemp("demo") / "d"
    spec = from_preset("demo")
    write_case(case, spec, n_procs=2)
    return case, spec


@pytest.fixture(scope="module")
def settling(tmp_path_factory):
    case = tmp_path_factory.mktemp("settling") / "s"
    spec = from_preset("settling")
    write_case(case, spec)
    return case, spec


@pytest.fixture(scope="module")
def single_phase(tmp_path_factory):
    case = tmp_path_factory.mktemp("sp") / "s"
    spec = from_preset("single-phase-mrf")
    write_case(case, spec)
    return case, spec


@pytest.fixture(scope="module")
def fluidized(tmp_path_factory):
    case = tmp_path_factory.mktemp("fb") / "f"
    spec = from_preset("fluidized-bed")
    write_case(case, spec)
    return case, spec


def _foam_get(case, rel, entry):
    out = subprocess.run(["foamDictionary", "-case", str(case), str(case / rel), "-entry", entry,
                          "-value"], capture_output=True, text=True, env=foam_env(), check=True)
    return out.stdout.strip()


def _dictionaries(case):
    """Every OpenFOAM file the writer made: system/, constant/ (not the mesh), 0/."""
    files = [p for d in ("system", "constant", "0") for p in sorted((case / d).glob("*"))
             if p.is_file()]
    return [p.relative_to(case).as_posix() for p in files]


def _foam_reads(case, rels):
    for rel in rels:
        out = subprocess.run(["foamDictionary", "-case", str(case), str(case / rel)],
                             capture_output=True, text=True, env=foam_env())
        assert out.returncode == 0, f"{rel}: {out.stderr[-500:]}"


def test_openfoam_reads_every_dictionary(demo, settling, single_phase, fluidized):
    cases = (("demo", demo), ("settling", settling), ("single-phase", single_phase),
             ("fluidized-bed", fluidized))
    written = {name: _dictionaries(fixture[0]) for name, fixture in cases}
    assert {"system/controlDict", "system/fvSchemes", "system/fvSolution",
            "system/decomposeParDict", "constant/MRFProperties", "constant/couplingProperties",
            "constant/turbulenceProperties", "constant/transportProperties", "constant/g",
            "0/U", "0/p", "0/k", "0/epsilon", "0/nut"} <= set(written["demo"])
    for name, fixture in cases:
        _foam_reads(fixture[0], written[name])
    _foam_reads(demo[0], ["constant/polyMesh/boundary"])


def test_openfoam_reads_the_steady_initial_flow_dictionaries(demo, tmp_path):
    from foamlib import FoamFile

    from stirtank_orchestrator.case.openfoam_files import write_system

    case, spec = demo
    write_system(tmp_path, spec, n_procs=1, steady=True)
    _foam_reads(tmp_path, _dictionaries(tmp_path))
    schemes, solution = FoamFile(tmp_path / "system/fvSchemes"), FoamFile(
        tmp_path / "system/fvSolution")
    assert schemes["ddtSchemes"]["default"] == "steadyState"
    assert "bounded" in str(schemes["divSchemes"]["div(phi,U)"])
    assert solution["relaxationFactors"]["fields"]["p"] == pytest.approx(0.3)
    assert solution["SIMPLE"]["nNonOrthogonalCorrectors"] == 1
    control = FoamFile(tmp_path / "system/controlDict")
    assert control["endTime"] == spec.schedule.steady_iterations and control["deltaT"] == 1


@pytest.mark.parametrize(("preset", "correctors", "non_orthogonal"),
                         [("thesis-550rpm", 1, 0), ("demo", 2, 1)])
def test_pimple_solves_the_pressure_as_the_spec_says(tmp_path, preset, correctors,
                                                     non_orthogonal):
    """The thesis preset's outer correctors solve the pressure once each; a PISO-like
    case (one outer corrector) keeps two correctors with a non-orthogonal solve each."""
    from foamlib import FoamFile

    from stirtank_orchestrator.case.openfoam_files import write_system
    from stirtank_orchestrator.case_model import from_preset

    spec = from_preset(preset)
    write_system(tmp_path, spec, n_procs=2)
    _foam_reads(tmp_path, ["system/fvSolution"])
    pimple = FoamFile(tmp_path / "system/fvSolution")["PIMPLE"]
    assert pimple["nCorrectors"] == spec.numerics.n_correctors == correctors
    assert pimple["nNonOrthogonalCorrectors"] == non_orthogonal


def test_the_final_solves_relative_tolerances_reach_fvsolution(tmp_path):
    """pFinal and the transported fields' Final solves take the spec's relative
    tolerances (0 by default: to the absolute one); the steady solve has no final one."""
    from foamlib import FoamFile

    from stirtank_orchestrator.case.openfoam_files import write_system

    spec = from_preset("demo")
    num = spec.numerics.model_copy(update={"final_p_rel_tol": 1e-3, "final_u_rel_tol": 0.02})
    for folder, numerics, p_final, u_final in (("default", spec.numerics, 0, 0),
                                               ("set", num, 1e-3, 0.02)):
        write_system(tmp_path / folder, spec.model_copy(update={"numerics": numerics}), 1)
        _foam_reads(tmp_path / folder, ["system/fvSolution"])
        solvers = FoamFile(tmp_path / folder / "system/fvSolution")["solvers"]
        assert solvers["pFinal"]["relTol"] == p_final
        assert solvers["p"]["relTol"] == 0.01  # the outer correctors' own, unchanged
        final = next(v for k, v in solvers.items() if str(k).endswith('Final"'))
        assert final["relTol"] == u_final
    write_system(tmp_path / "steady", spec.model_copy(update={"numerics": num}), 1, steady=True)
    assert FoamFile(tmp_path / "steady" / "system/fvSolution")["solvers"]["pFinal"]["relTol"] == 0


def test_mrf_omega_from_rpm_and_time_steps(demo):
    case, spec = demo
    # foamDictionary prints 6 digits; the file holds 57.595865
    assert float(_foam_get(case, "constant/MRFProperties", "MRF1/omega")) == pytest.approx(
        2 * math.pi * 550 / 60, abs=1e-4)
    written = re.search(r"omega\s+(\S+);", (case / "constant/MRFProperties").read_text())
    assert float(written.group(1)) == pytest.approx(57.595865, abs=1e-6)
    axis = _foam_get(case, "constant/MRFProperties", "MRF1/axis")
    assert axis.split() == ["(", "0", "0", "-1", ")"]
    assert float(_foam_get(case, "constant/couplingProperties", "demTimeStep")) == 2e-5
    # the demo's coarse tet mesh needs 2e-4 s at the blade edges (the thesis case: 1e-3 s)
    assert float(_foam_get(case, "system/controlDict", "deltaT")) == 2e-4
    # fields written with 17 significant digits: a double read back is the same double,
    # so a restart continues from the state the solver had, not a rounded one
    assert int(_foam_get(case, "system/controlDict", "writePrecision")) == 17
    assert all(float(f"{x:.17g}") == x for x in (1 / 3, math.pi * 1e-7, 2.0 / 7e5))


def test_impeller_mesh_turns_with_the_mrf_zone(demo):
    case, spec = demo
    script = (case / "in.liggghts").read_text()
    move = re.search(r"move/mesh mesh impeller rotate origin 0.0 0.0 0.0 axis (\S+) (\S+) (\S+) "
                     r"period (\S+)", script)
    assert move, script
    assert tuple(float(v) for v in move.groups()[:3]) == (0.0, 0.0, -1.0)
    assert float(move.group(4)) == pytest.approx(2 * math.pi / plan(spec).omega)


def test_liggghts_script_is_ready_for_the_solver(demo):
    script = (demo[0] / "in.liggghts").read_text()
    assert re.search(r"^run\b", script, re.M) is None
    assert "atom_modify     map array" in script
    assert "fix cfd all couple/cfd couple_every 1 mpi" in script
    assert "fix cfd2 all couple/cfd/force\n" in script
    # tank tube and bottom are LIGGGHTS primitives, baffles and impeller coarse meshes
    assert "mesh n_meshes 2 meshes baffles impeller\n" in script
    tube = float(re.search(r"primitive type 1 zcylinder (\S+) 0.0 0.0\n", script).group(1))
    assert 0.0 < 0.1255 - tube < 0.5 * demo[1].particles.diameter  # the mesh's chords
    assert "primitive type 1 zplane 0.0\n" in script
    n = plan(demo[1]).n_particles
    coupling = (demo[0] / "constant" / "couplingProperties").read_text()
    # every bead in the solver's insertion batches, none in the script
    assert sum(int(c) for c in re.findall(r"^\s+count\s+(\d+);", coupling, re.M)) == n
    assert "insert/" not in script
    assert sorted(p.name for p in (demo[0] / "meshes").glob("*.stl")) == ["baffles.stl",
                                                                         "impeller.stl"]


def test_neighbour_bins_are_as_wide_as_the_neighbour_cutoff(demo):
    # the cutoff of a monodisperse charge is the contact distance d_p plus the skin: bins
    # of that width make the stencil 3 x 3 x 3 (LIGGGHTS' default, half, makes it 5 wide)
    script = (demo[0] / "in.liggghts").read_text()
    skin = float(re.search(r"^neighbor\s+(\S+) bin$", script, re.M).group(1))
    size = float(re.search(r"^neigh_modify\s+delay 0 binsize (\S+)$", script, re.M).group(1))
    d = demo[1].particles.diameter
    assert skin == pytest.approx(0.5 * d, rel=1e-12)
    assert size == pytest.approx(d + skin, rel=1e-12)


def test_no_mrf_and_no_turbulence_in_an_unstirred_laminar_scene(settling):
    case, _ = settling
    assert not (case / "constant" / "MRFProperties").exists()
    for name in ("k", "epsilon", "nut"):
        assert not (case / "0" / name).exists()
    assert "simulationType  laminar;" in (case / "constant/turbulenceProperties").read_text()
    assert "impeller" not in (case / "constant/polyMesh/boundary").read_text()
    assert "move/mesh" not in (case / "in.liggghts").read_text()


def test_no_coupling_without_particles(single_phase):
    case, _ = single_phase
    assert not (case / "constant" / "couplingProperties").exists()
    assert not (case / "constant" / "g").exists()
    assert not (case / "in.liggghts").exists()
    assert (case / "constant" / "MRFProperties").exists()


def test_only_the_named_forces_and_no_spin_exchange(demo):
    text = (demo[0] / "constant" / "couplingProperties").read_text()
    assert "forceModels         (pressureGradient);" in text
    for absent in ("Basset", "Magnus", "virtualMass", "Saffman"):
        assert absent not in text


def test_a_refused_case_file_writes_nothing(tmp_path):
    case = tmp_path / "c"
    with pytest.raises(SpecError):
        loads("[impeller]\ndiameter = 0.3\n")
    assert not case.exists()


def test_a_failing_step_leaves_the_old_case_untouched(tmp_path, monkeypatch, settling):
    import stirtank_orchestrator.case.writer as writer

    case = tmp_path / "c"
    case.mkdir()
    (case / "case.toml").write_text(dumps(settling[1]))
    before = sorted(p.name for p in case.iterdir())

    def boom(*_args, **_kw):
        raise RuntimeError("mesher failed")

    monkeypatch.setattr(writer, "write_fields", boom)
    with pytest.raises(RuntimeError, match="mesher failed"):
        write_case(case, settling[1])
    assert sorted(p.name for p in case.iterdir()) == before
    assert [p.name for p in tmp_path.iterdir()] == ["c"]  # no temporary folder left


def test_an_inflow_makes_the_bottom_an_inlet_and_the_surface_an_outlet(fluidized, demo):
    from foamlib import FoamFile


    case, spec = fluidized
    types = {n: d["type"] for n, d in FoamFile(case / "constant/polyMesh/boundary")[None]}
    assert types == {"tank": "wall", "bottom": "patch", "top": "patch"}
    u = FoamFile(case / "0/U")["boundaryField"]
    assert u["bottom"]["type"] == "fixedValue"
    assert list(u["bottom"]["value"]) == [0.0, 0.0, spec.tank.inflow] == [0.0, 0.0, 0.05]
    assert u["top"]["type"] == "inletOutlet"
    p = FoamFile(case / "0/p")["boundaryField"]
    assert p["top"]["type"] == "fixedValue" and p["top"]["value"] == 0
    assert p["bottom"]["type"] == "zeroGradient"
    # cell-centred drag velocity (the default): the flux variant diverges on tetrahedra
    assert "dragVelocity" not in FoamFile(case / "constant/couplingProperties")
    # the distributor holds the particles: the LIGGGHTS bottom is the plane z = 0 (whole
    # bottom, no holes), the tube the cylinder inscribed in the mesh's faceted 18 mm wall;
    # nothing else stands in this tank
    script = (case / "in.liggghts").read_text()
    walls = [ln.split(" primitive type 1 ")[1] for ln in script.splitlines()
             if "wall/gran" in ln]
    tube = float(walls[0].split()[1])
    assert walls == [f"zcylinder {tube!r} 0.0 0.0", "zplane 0.0",
                     f"zplane {spec.tank.liquid_height!r}"]
    assert "mesh/surface" not in script and not list((case / "meshes").glob("*.stl"))
    # the inscribed radius, brute force: 201 points along every edge of the tube's faces
    mesh = case / "constant/polyMesh"
    tank = dict(FoamFile(mesh / "boundary")[None])["tank"]
    pts = np.asarray(FoamFile(mesh / "points")[None], dtype=float)
    faces = np.array(FoamFile(mesh / "faces")[None][tank["startFace"]:][:tank["nFaces"]])
    tri = pts[faces]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    tube_faces = tri[np.abs(normal[:, 2]) < 0.5 * np.linalg.norm(normal, axis=1)]
    assert np.allclose(np.hypot(tube_faces[..., 0], tube_faces[..., 1]), 0.018, rtol=1e-6)
    s = np.linspace(0.0, 1.0, 201)[:, None, None]
    least = min(np.hypot(*((1 - s) * tube_faces[:, a, :2] + s * tube_faces[:, b, :2]
                           ).transpose(2, 0, 1)).min() for a, b in ((0, 1), (1, 2), (2, 0)))
    assert tube == pytest.approx(least, abs=1e-7)
    # 12 mm cells on an 18 mm circle: the chords come in more than a bead's radius, so a
    # bead on the exact circle could have its centre in no cell
    assert 0.5 * spec.particles.diameter < 0.018 - tube < 0.018 * (1 - math.cos(math.pi / 6))
    # a closed tank has neither
    assert "bottom" not in (demo[0] / "constant/polyMesh/boundary").read_text()
    assert "dragVelocity" not in (demo[0] / "constant/couplingProperties").read_text()
