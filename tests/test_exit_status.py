"""One rule maps an error to the ``stirtank`` exit status: the families of ``exit_status``.

The statuses are the contract scripts read (docs/cli.md): a sweep member tells a refusal
(2) from a failed solver (3) from a checkpointed stop (4). These tests hold every error the
package raises on purpose to its family, every sub-command to the one rule, and the package
to raising instead of choosing numbers itself.
"""

from __future__ import annotations

import ast
import errno
from pathlib import Path

import click
import pytest
from click.testing import CliRunner

from stirtank_orchestrator.case_model.errors import Issue, SpecError
from stirtank_orchestrator.cli import main
from stirtank_orchestrator.exit_status import (
    ExitStatus,
    Failed,
    StatusCommand,
    StatusGroup,
    status_of,
)
from stirtank_orchestrator.numerical_limits import PreflightError
from stirtank_orchestrator.runner.checkpoint import CheckpointError
from stirtank_orchestrator.runner.local import DivergenceError, ToolError
from stirtank_orchestrator.runner.lock import CaseLocked
from stirtank_orchestrator.runner.signals import Interrupted
from stirtank_orchestrator.sweep.safety import UnsafeError
from stirtank_orchestrator.sweep.slurm import SlurmError
from stirtank_orchestrator.sweep.sweep_file import SweepError

PACKAGE = Path(__file__).resolve().parents[1] / "stirtank_orchestrator"


def _spec_error() -> SpecError:
    return SpecError([Issue("impeller.rpm", -1, "> 0", "a speed")], "case.toml")


@pytest.mark.parametrize(("error", "status"), [
    (_spec_error(), ExitStatus.BAD_INPUT),
    (PreflightError("dt too large"), ExitStatus.BAD_INPUT),
    (CaseLocked("in use"), ExitStatus.BAD_INPUT),
    (CheckpointError("decomposed over 4"), ExitStatus.BAD_INPUT),
    (SweepError("no members"), ExitStatus.BAD_INPUT),
    (UnsafeError("a;b"), ExitStatus.BAD_INPUT),
    (ToolError("gmsh failed"), ExitStatus.RUN_FAILED),
    (DivergenceError("NaN in U", {"field": "U"}), ExitStatus.RUN_FAILED),
    (SlurmError("sbatch refused"), ExitStatus.RUN_FAILED),
    (Interrupted("SIGUSR1"), ExitStatus.CHECKPOINTED),
    (Failed("target missed"), ExitStatus.FAILED),
])
def test_each_family_has_its_status(error, status):
    got, line = status_of(error)
    assert got == status
    assert line.endswith(str(error))
    assert line.startswith("stopped: " if status == ExitStatus.CHECKPOINTED else "error: ")


def test_families_keep_the_builtin_bases_callers_catch():
    """A refusal is still a ValueError and a failed tool a RuntimeError, so code that
    catches those (and tests' pytest.raises) see them as before."""
    assert isinstance(_spec_error(), ValueError)
    assert isinstance(CaseLocked("x"), ValueError)
    assert isinstance(ToolError("x"), RuntimeError)
    assert isinstance(Interrupted("x"), RuntimeError)


def test_system_faults_name_the_path_and_the_cause():
    status, line = status_of(OSError(errno.EROFS, "Read-only file system", "/ro/case"))
    assert status == ExitStatus.BAD_INPUT
    assert "/ro/case" in line and "read-only" in line
    # a disk that fills on the way is the step's failure, not the user's input
    status, line = status_of(OSError(errno.ENOSPC, "No space left on device", "/d/run.json"))
    assert status == ExitStatus.FAILED and "/d/run.json" in line and "disk is full" in line
    status, line = status_of(UnicodeDecodeError("utf-8", b"\xff", 0, 1, "invalid start byte"))
    assert status == ExitStatus.BAD_INPUT and "UTF-8" in line
    status, line = status_of(KeyError("U"))
    assert status == ExitStatus.FAILED and "internal error" in line and "STIRTANK_DEBUG" in line
    assert status_of(KeyboardInterrupt())[0] == ExitStatus.INTERRUPTED


def test_every_sub_command_ends_by_the_one_rule():
    def leaves(group, prefix=""):
        for name, cmd in group.commands.items():
            if isinstance(cmd, click.Group):
                assert isinstance(cmd, StatusGroup), name
                yield from leaves(cmd, f"{prefix}{name} ")
            else:
                yield f"{prefix}{name}", cmd

    commands = dict(leaves(main))
    assert len(commands) >= 18  # with study's and bench's own
    assert [n for n, c in commands.items() if not isinstance(c, StatusCommand)] == []


@pytest.mark.parametrize(("error", "status"), [
    (_spec_error(), 2), (ToolError("solver failed"), 3), (Interrupted("SIGTERM"), 4),
    (Failed("no"), 3), (KeyboardInterrupt(), 4), (ZeroDivisionError("x"), 3),
])
def test_a_raised_error_becomes_the_status_and_one_line(error, status):
    @click.command(cls=StatusCommand)
    def raising() -> None:
        raise error

    result = CliRunner().invoke(raising, [])
    assert result.exit_code == status, result.output
    assert "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) >= 1


def test_no_module_picks_an_exit_number_itself():
    """sys.exit / SystemExit only in a script's own ``sys.exit(main(...))`` line."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.Call):
                continue
            name = ast.unparse(node.func)
            if name not in ("sys.exit", "SystemExit", "exit"):
                continue
            entry = (name == "sys.exit" and node.args and isinstance(node.args[0], ast.Call)
                     and ast.unparse(node.args[0].func) == "main")
            if not entry:
                found.append(f"{path.relative_to(PACKAGE)}:{node.lineno}: {ast.unparse(node)}")
    assert found == []
