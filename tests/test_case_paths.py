"""Case folders whose path OpenFOAM cannot open unchanged are refused before anything is
written; other non-ASCII paths run through mesh and run. One ``--np`` default for all."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from stirtank_orchestrator.launch.commands import mesh_command, run_command
from stirtank_orchestrator.runner.local import DEFAULT_NP
from stirtank_orchestrator.sweep.commands import sweep_command


def _stirtank(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", *args],
                          capture_output=True, text=True, check=False, cwd=cwd)


def _settling_case(folder: Path) -> Path:
    """The settling scene cut to 0.01 s on a coarse mesh (a few seconds of solver)."""
    out = _stirtank("init", "--preset", "settling", str(folder))
    assert out.returncode == 0, out.stderr
    case = folder / "case.toml"
    text = case.read_text().replace("end_time = 0.3", "end_time = 0.01")
    case.write_text(text.replace("mesh_size = 0.01", "mesh_size = 0.0125"))
    return folder


@pytest.mark.parametrize("name", ["my case", "tab\there", "q'uote", 'd"q', "cost$5", "no#1",
                                  "run[1]", "a*b"])
@pytest.mark.parametrize("command", ["check", "mesh", "run"])
def test_path_openfoam_would_alter_is_refused_naming_it(tmp_path, name, command):
    out = _stirtank("init", "--preset", "settling", str(tmp_path / name))
    assert out.returncode == 0 and "warning: <case folder>" in out.stderr, out.stderr
    before = sorted(p.name for p in (tmp_path / name).iterdir())
    out = _stirtank(command, str(tmp_path / name))
    assert out.returncode == 2, out.stdout + out.stderr
    assert "Traceback" not in out.stderr
    assert "<case folder>" in out.stderr and name in out.stderr and "allowed:" in out.stderr
    assert sorted(p.name for p in (tmp_path / name).iterdir()) == before == ["case.toml"]


@pytest.mark.solver
def test_non_ascii_path_meshes_and_runs(tmp_path):
    """'ü' and 'é' are bytes OpenFOAM's fileName keeps: the run reaches its end time with
    every planned bead."""
    case = _settling_case(tmp_path / "Rührkessel-é")
    out = _stirtank("run", str(case), "--np", "1")
    assert out.returncode == 0, out.stdout + out.stderr
    run = json.loads((case / "run.json").read_text())
    planned = json.loads((case / "plan.json").read_text())["n_particles"]
    assert run["status"] == "complete"
    assert run["simulated_time"] == pytest.approx(0.01, abs=1e-12)
    assert run["particles_final"] == planned
    # the price quoted before it started stands beside what it cost (no liquid spin-up)
    assert run["estimate"]["initial_flow_s"] == 0 and run["estimate"]["n_procs"] == 1


def test_one_np_default_for_mesh_run_and_sweep():
    """A case meshed without --np must not be re-decomposed by a run without --np, and a
    sweep member without --np runs as a single run would."""
    defaults = {cmd.name: next(p.default for p in cmd.params if p.name == "n_procs")
                for cmd in (mesh_command, run_command, sweep_command)}
    assert defaults == {"mesh": DEFAULT_NP, "run": DEFAULT_NP, "sweep": DEFAULT_NP}
