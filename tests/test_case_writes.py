"""No command changes what a run made unless asked: a refusal (exit 2) leaves every file of
the case as it was, and a resume of a complete run writes nothing.

Each case is a real run of a small scene (the settling column with 40 beads), then the
command that used to change or lose its files; the judge is a checksum of every file in
the case folder (its path and bytes) before and after. The run lock's own file is left out:
taking the lock writes the taker's pid into it, which is the lock working.
"""

from __future__ import annotations

import hashlib
import re
import subprocess
import sys
from pathlib import Path

import pytest
import tomli_w

from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.contracts import LOCK_FILE
from stirtank_orchestrator.runner.lock import case_lock

END = 0.05  # s: 50 coupling steps


def _case(case: Path) -> None:
    data = preset_data("settling")
    data["particles"] = {"count": 40, "density": 2500.0}
    data["schedule"].update(end_time=END, insertion_duration=0.02, insertion_depth=0.03)
    data["numerics"].update(write_interval=0.025, dump_interval=0.005, cfd_dt=1e-3,
                            mesh_size=0.0125, dem_dt=2e-5)
    case.mkdir()
    (case / "case.toml").write_text(tomli_w.dumps(data))


def _stirtank(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", *map(str, args)],
                          capture_output=True, text=True, check=False)


def checksum(case: Path) -> dict[str, str]:
    """Every file's bytes, by path (the lock file aside)."""
    return {p.relative_to(case).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(case.rglob("*")) if p.is_file() and p != case / LOCK_FILE}


@pytest.fixture(scope="module")
def complete_run(tmp_path_factory) -> Path:
    case = tmp_path_factory.mktemp("writes") / "done"
    _case(case)
    done = _stirtank("run", case, "--np", "1")
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return case


@pytest.mark.slow
@pytest.mark.solver
def test_resuming_a_complete_run_on_another_rank_count_writes_nothing(complete_run):
    before = checksum(complete_run)
    again = _stirtank("run", complete_run, "--np", "2", "--resume")
    assert again.returncode == 0, again.stderr
    assert "already complete" in again.stdout and "case written" not in again.stdout
    assert checksum(complete_run) == before


@pytest.mark.slow
@pytest.mark.solver
def test_a_checkpoint_of_one_rank_is_not_resumed_on_two_nor_started_over(complete_run):
    # a raised end time is what a resume may continue, on the checkpoint's own rank count
    toml = complete_run / "case.toml"
    original = toml.read_text()
    toml.write_text(re.sub(r"^end_time = .*$", f"end_time = {2 * END}", original, flags=re.M))
    try:
        before = checksum(complete_run)
        refused = _stirtank("run", complete_run, "--np", "2", "--resume")
        assert refused.returncode == 2
        assert "1 rank" in refused.stderr and "--np 1" in refused.stderr
        assert checksum(complete_run) == before
    finally:
        toml.write_text(original)


@pytest.mark.slow
@pytest.mark.solver
def test_a_case_given_itself_as_flow_donor_is_refused_before_overwrite_deletes(complete_run):
    before = checksum(complete_run)
    refused = _stirtank("run", complete_run, "--np", "1", "--overwrite",
                        "--flow-from", complete_run)
    assert refused.returncode == 2
    assert "--flow-from" in refused.stderr and "this case itself" in refused.stderr
    assert checksum(complete_run) == before


@pytest.mark.slow
@pytest.mark.solver
def test_mesh_over_a_run_or_under_a_running_one_is_refused(complete_run, tmp_path):
    before = checksum(complete_run)
    refused = _stirtank("mesh", complete_run, "--np", "1")
    assert refused.returncode == 2
    assert "run.json" in refused.stderr and "--overwrite" in refused.stderr
    assert checksum(complete_run) == before

    # a case that only has its case file, while a run holds its lock
    fresh = tmp_path / "fresh"
    _case(fresh)
    before = checksum(fresh)
    with case_lock(fresh):
        busy = _stirtank("mesh", fresh, "--np", "1")
    assert busy.returncode == 2 and "in use by another run" in busy.stderr
    assert checksum(fresh) == before


@pytest.mark.slow
@pytest.mark.solver
def test_a_damaged_run_record_is_named_never_taken_as_absent(complete_run, tmp_path):
    import shutil

    case = tmp_path / "damaged"
    shutil.copytree(complete_run, case)
    record = case / "run.json"
    record.write_text(record.read_text()[:40])  # cut short, as by a full disk
    before = checksum(case)
    for argv in (["run", case, "--np", "1", "--resume"],
                 ["validate", case, "--out", tmp_path / "summary"]):
        refused = _stirtank(*argv)
        assert refused.returncode == 2, (argv, refused.stderr)
        assert f"{record}: damaged" in refused.stderr and "hint:" in refused.stderr
        assert checksum(case) == before
    assert not (tmp_path / "summary").exists()


@pytest.mark.slow
@pytest.mark.solver
def test_validate_draws_the_figures_of_a_run_never_reported(complete_run, tmp_path):
    """A sweep member is posted by its stop rule but never reported: its record must
    still carry the index-against-time and ring figures, drawn from its own results."""
    import shutil

    case = tmp_path / "posted"
    shutil.copytree(complete_run, case)
    shutil.rmtree(case / "report", ignore_errors=True)
    posted = _stirtank("post", case)
    assert posted.returncode == 0, posted.stderr[-2000:]
    out = tmp_path / "record"
    done = _stirtank("validate", case, "--out", out)
    assert done.returncode == 0, done.stderr[-2000:]
    pngs = {p.name for p in out.glob("*.png")}
    assert {"indexes.png", "timeseries.png", "rings.png"} <= pngs, pngs
    assert all((out / n).stat().st_size > 1000 for n in pngs)


def test_validate_refuses_a_case_that_never_ran_and_an_existing_summary(tmp_path):
    case = tmp_path / "new"
    _case(case)
    out = tmp_path / "summary"
    never = _stirtank("validate", case, "--out", out)
    assert never.returncode == 2 and "has not run" in never.stderr
    assert not out.exists()
    out.mkdir()
    (out / "summary.json").write_text("{}")
    (case / "run.json").write_text('{"status": "complete"}')
    kept = _stirtank("validate", case, "--out", out)
    assert kept.returncode == 2 and "--overwrite" in kept.stderr
    assert (out / "summary.json").read_text() == "{}"


def test_a_sweep_member_with_a_damaged_run_record_is_failed_with_the_reason(tmp_path):
    from stirtank_orchestrator.sweep.state import member_dir, member_status

    sweep = tmp_path / "sweep"
    case = member_dir(sweep, "m1")
    case.mkdir(parents=True)
    (case / "run.json").write_text("\x00\x00 not json")
    row = member_status(sweep, "m1", queue=None)
    assert row.state == "failed" and f"{case / 'run.json'}: damaged" in row.error


def test_a_mesh_gmsh_cannot_make_is_refused_naming_the_key_with_nothing_written(tmp_path):
    # the demo tank at 35 mm cells: gmsh stops on "overlapping facets" (at 30 mm it meshes)
    case = tmp_path / "coarse"
    data = preset_data("demo")
    data["numerics"]["mesh_size"] = 0.035
    case.mkdir()
    (case / "case.toml").write_text(tomli_w.dumps(data))
    before = checksum(case)
    proc = _stirtank("mesh", case)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "numerics.mesh_size: gmsh cannot mesh this tank with 0.035 m cells" in proc.stderr
    assert "hint: mesh_size = 0.028" in proc.stderr
    assert checksum(case) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["coarse"]  # no staging left
