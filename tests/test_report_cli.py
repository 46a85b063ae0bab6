"""CLI polish: every command says what it does with an example; exit statuses documented."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from stirtank_orchestrator.cli import main

DOCS = Path(__file__).resolve().parents[1] / "docs" / "cli.md"
COMMANDS = sorted(main.commands)


def _help(*args: str) -> str:
    out = CliRunner().invoke(main, [*args, "--help"], prog_name="stirtank")
    assert out.exit_code == 0, out.output
    return out.output


def test_main_help_lists_exit_statuses_and_an_example():
    text = _help()
    assert "Example: stirtank" in text
    for code in "0234":  # the one rule: done, bad input, failed, interrupted
        assert re.search(rf"^\s+{code}\s+\S", text, re.M), f"exit status {code} not listed"
    assert not re.search(r"^\s+(1|130)\s+\S", text, re.M)
    for name in COMMANDS:
        assert re.search(rf"^\s+{name}\s", text, re.M)


@pytest.mark.parametrize("name", COMMANDS)
def test_every_subcommand_help_has_an_example_of_itself(name):
    text = _help(name)
    assert re.search(rf"Example: stirtank {re.escape(name)}\b", text), text
    assert re.search(r"Exit status: 0 \w", text), f"{name} --help lacks its exit statuses"


def test_docs_cli_covers_every_command_and_status():
    doc = DOCS.read_text(encoding="utf-8")
    for name in COMMANDS:
        assert f"| `{name}" in doc, f"docs/cli.md lacks a row for {name}"
    for code in "0234":
        assert f"\n| {code} |" in doc


def test_bad_input_is_status_2_and_missing_target_is_named(tmp_path):
    out = CliRunner().invoke(main, ["report", str(tmp_path / "none"), "--no-render"])
    assert out.exit_code == 2 and "RUN_OR_SWEEP" in out.output
    assert CliRunner().invoke(main, ["report", "--bogus"]).exit_code == 2  # click usage


def test_a_bad_experiment_csv_is_bad_input_naming_the_file_and_line(tmp_path):
    import subprocess
    import sys

    (tmp_path / "run").mkdir()
    bad = tmp_path / "tomo.csv"
    bad.write_text("frame,plane,row,col,x\n0,9,0,9,0.1\n")
    proc = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "report",
                           str(tmp_path / "run"), "--experiment", str(bad), "--no-render",
                           "--out", str(tmp_path / "rep")], capture_output=True, text=True,
                          check=False)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "tomo.csv:2: column plane = 9; allowed: 1 to 4" in proc.stderr
    assert "internal error" not in proc.stderr
