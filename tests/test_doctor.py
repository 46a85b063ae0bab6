"""``stirtank doctor`` asks Slurm and VTK to do something, not only whether they exist."""

from __future__ import annotations

import json
import sys

from click.testing import CliRunner

from stirtank_orchestrator.toolchain.checks import offscreen_render, slurm_answers
from stirtank_orchestrator.toolchain.commands import doctor_command


def test_sinfo_without_a_controller_is_a_gap_with_the_fix(monkeypatch, tmp_path):
    monkeypatch.setenv("SLURM_CONF", str(tmp_path / "no-such-slurm.conf"))
    check = slurm_answers()
    assert not check.ok
    assert "sinfo" in check.found and "slurm_localhost.sh start" in check.fix


def test_offscreen_render_draws_a_picture():
    check = offscreen_render()
    assert check.ok, check.found
    assert "drew 64x64 off-screen" in check.found


def test_offscreen_render_without_pyvista_is_a_gap_with_the_fix():
    check = offscreen_render((sys.executable, "-S"))  # no site-packages: no pyvista
    assert not check.ok and "pyvista" in check.found
    assert "pip install" in check.fix and "libosmesa6" in check.fix


def test_optional_gaps_do_not_fail_the_doctor(monkeypatch, tmp_path):
    """A missing controller is reported with its fix, but a coupled run does not need it:
    the exit status follows the required checks alone."""
    monkeypatch.setenv("SLURM_CONF", str(tmp_path / "no-such-slurm.conf"))
    result = CliRunner().invoke(doctor_command, ["--json"])
    rows = {r["name"]: r for r in json.loads(result.output)}
    assert not rows["Slurm controller answers (sinfo)"]["ok"]
    required = [r for n, r in rows.items() if not n.startswith(("Slurm", "3-D"))]
    assert result.exit_code == (0 if all(r["ok"] for r in required) else 3)
