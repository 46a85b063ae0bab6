"""No traceback reaches a user: file-system and decoding faults give one line naming the
path and the cause, with exit 2 (input). Each case runs the real `stirtank` command."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest


def _stirtank(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", *args],
                          capture_output=True, text=True, check=False, cwd=cwd)


def _case(tmp_path: Path, text: bytes) -> Path:
    d = tmp_path / "c"
    d.mkdir()
    (d / "case.toml").write_bytes(text)
    return d


FAULTS = [
    ("non-UTF-8 case file", lambda t: ["check", str(_case(t, b'name = "x\xff"\n'))],
     ["case.toml", "UTF-8"]),
    ("empty case file", lambda t: ["check", str(_case(t, b""))], ["case.toml", "empty"]),
    ("comments-only case file", lambda t: ["run", str(_case(t, b"# nothing\n"))],
     ["empty"]),
    ("init under a file", lambda t: (t / "f").write_text("x") and ["init", str(t / "f" / "d")],
     ["Not a directory", str(Path("f") / "d")]),
    ("boolean as a string", lambda t: ["check", str(_case(
        t, b'name = "x"\n[models]\npressure_gradient = "yes"\nimplicit_particle_drag = true\n'))],
     ["models.pressure_gradient"]),
]


@pytest.mark.parametrize(("what", "argv", "needles"), FAULTS, ids=[f[0] for f in FAULTS])
def test_fault_gives_one_line_exit_2_and_no_traceback(tmp_path, what, argv, needles):
    out = _stirtank(*argv(tmp_path))
    assert out.returncode == 2, (what, out.stdout, out.stderr)
    assert "Traceback" not in out.stderr + out.stdout
    for needle in needles:
        assert needle in out.stderr + out.stdout, (what, out.stderr)


def test_read_only_file_system_is_named(tmp_path):
    """/proc is read-only to everyone, root included: init there names the path and why."""
    out = _stirtank("init", "--preset", "demo", "/proc/stirtank-case")
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr and "/proc/stirtank-case" in out.stderr


def test_read_only_case_folder_is_refused_before_meshing(tmp_path, monkeypatch):
    """A case on a read-only mount: `mesh` names the folder and the cause (EROFS) at once,
    not after minutes of gmsh with a temporary folder left beside it."""
    import os

    from click.testing import CliRunner

    from stirtank_orchestrator.cli import main

    case = tmp_path / "c"
    assert _stirtank("init", "--preset", "settling", str(case)).returncode == 0
    real = os.statvfs

    class ReadOnly:
        def __init__(self, st):
            self._st = st

        def __getattr__(self, name):
            return getattr(self._st, name)

        f_flag = os.ST_RDONLY

    monkeypatch.setattr(os, "statvfs", lambda p: ReadOnly(real(p)) if str(p) == str(case)
                        else real(p))
    result = CliRunner().invoke(main, ["mesh", str(case)])
    assert result.exit_code == 2, result.output
    assert f"{case}: Read-only file system" in result.output and "hint:" in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c"]  # no staging folder left
    assert sorted(p.name for p in case.iterdir()) == ["case.toml"]


#: every command that reads a folder or file given by the user, with the argv that points
#: it at ``{bad}`` (a path that fails as the fault asks)
COMMAND_ARGV = {
    "check": ["check", "{bad}"], "mesh": ["mesh", "{bad}"], "run": ["run", "{bad}"],
    "post": ["post", "{bad}"], "report": ["report", "{bad}", "--no-render"],
    "validate": ["validate", "{bad}", "--out", "{out}"], "status": ["status", "{bad}"],
    "sweep": ["sweep", "{bad}/sweep.toml", "--dry-run"],
    "stability": ["stability", "--only", "base", "--json", "{bad}/x/s.json"],
    "verify": ["verify", "settling", "--set", "dp"],
    "init": ["init", "{bad}/f/d"],
}


def _fault(tmp_path: Path, kind: str) -> Path:
    """A folder whose case file is not UTF-8, is missing, or a path through a file."""
    if kind == "missing":
        return tmp_path / "nowhere"
    d = tmp_path / "bad"
    d.mkdir()
    if kind == "not-utf8":
        (d / "case.toml").write_bytes(b'name = "x\xff"\n')
        (d / "sweep.toml").write_bytes(b'name = "x\xff"\n')
        (d / "sweep.json").write_bytes(b'{"name": "\xff"}')
    else:  # "file": a file where a folder is expected
        d.rmdir()
        d.write_text("not a folder")
    return d


#: init writes a new case: a missing folder is made, not a fault; a file in the way is
FAULTS_PER_COMMAND = [(c, k) for c in sorted(COMMAND_ARGV)
                      for k in ("missing", "not-utf8", "file")
                      if c != "init" or k == "file"]


@pytest.mark.parametrize(("command", "kind"), FAULTS_PER_COMMAND)
def test_every_command_refuses_a_bad_path_in_one_line(tmp_path, command, kind):
    """Each command, pointed at a missing path, a non-UTF-8 file or a file where a folder
    belongs, ends with a non-zero exit and a message, never a traceback."""
    from click.testing import CliRunner

    from stirtank_orchestrator.cli import main

    bad = _fault(tmp_path, kind)
    argv = [a.format(bad=bad, out=tmp_path / "out") for a in COMMAND_ARGV[command]]
    result = CliRunner().invoke(main, argv)
    assert result.exit_code in (1, 2, 3), (command, kind, result.output)
    assert isinstance(result.exception, SystemExit), (command, kind, result.exception)
    assert "Traceback" not in result.output and result.output.strip(), result.output
