"""A third mesher is one module: ``mesher = "polymesh"`` takes the user's own OpenFOAM mesh.

The mesh of a gmsh case is given to a second case by path: the second case meshes to the
same cells (checkMesh's count), and a mesh without the tank's patches is refused by name,
with nothing written."""

import json
import subprocess
import sys

import tomli_w

from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.mesh.meshers import MESHERS


def _case(folder, **numerics):
    data = preset_data("settling")
    data["numerics"].update(numerics)
    folder.mkdir()
    (folder / "case.toml").write_text(tomli_w.dumps(data))
    return folder


def _mesh(case):
    return subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "mesh",
                           str(case)], capture_output=True, text=True, check=False)


def _cells(case):
    return json.loads((case / ".stirtank" / "mesh.json").read_text())["check"]["cells"]


def test_a_users_polymesh_is_taken_as_it_is_and_a_wrong_one_refused_by_name(tmp_path):
    first = _case(tmp_path / "first")
    assert _mesh(first).returncode == 0
    second = _case(tmp_path / "second", mesher="polymesh",
                   polymesh="../first/constant/polyMesh")
    done = _mesh(second)
    assert done.returncode == 0, done.stdout + done.stderr
    assert _cells(second) == _cells(first)
    record = json.loads((second / ".stirtank" / "mesh.json").read_text())
    assert record["mesher"] == "polymesh"
    # a mesh whose tank wall is called otherwise: refused, naming the patch it lacks
    broken = tmp_path / "broken"
    subprocess.run(["cp", "-r", str(first / "constant" / "polyMesh"), str(broken)],
                   check=True)
    text = (broken / "boundary").read_text()
    assert "tank {" in text
    (broken / "boundary").write_text(text.replace("tank {", "wall {"))
    third = _case(tmp_path / "third", mesher="polymesh", polymesh="../broken")
    before = sorted(p.name for p in third.iterdir())
    refused = _mesh(third)
    assert refused.returncode == 2
    assert "numerics.polymesh = '../broken': the mesh lacks tank" in refused.stderr
    # nothing written but the lock that `mesh` takes (its own file, the lock working)
    after = sorted(p.relative_to(third).as_posix() for p in third.rglob("*") if p.is_file())
    assert before == ["case.toml"] and after == [".stirtank/run.lock", "case.toml"]


def test_each_mesher_names_the_tools_the_pre_flight_looks_for():
    assert MESHERS["gmsh"].tools == ("gmshToFoam",)
    assert "snappyHexMesh" in MESHERS["snappy"].tools
    assert MESHERS["polymesh"].tools == ()
