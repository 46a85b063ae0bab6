"""The benchmark scenes taken from a real run (``bench.from_run``): they resume the run's
suspended checkpoint in scratch copies at np 1 (the decomposed checkpoint put together)
and np 2, leave the run as it was, and their figures follow from their definitions."""

from __future__ import annotations

import subprocess
import sys

import pytest
from stirred_cases import stirred_tiny

from stirtank_orchestrator.bench import metrics
from stirtank_orchestrator.case_model import from_preset
from stirtank_orchestrator.exit_status import BadInput


def test_only_a_checkpoint_past_the_insertion_counts_as_suspended(tmp_path):
    from stirtank_orchestrator.bench.from_run import suspended_checkpoint
    from stirtank_orchestrator.runner.checkpoint import RESTART_DIR, RESTART_PREFIX

    spec = from_preset("thesis-550rpm")  # insertion 0-1 s: suspended from 2 s
    (tmp_path / RESTART_DIR).mkdir(parents=True)
    for name in ("0.5", "1.5", "2", "3.5"):
        (tmp_path / RESTART_DIR / (RESTART_PREFIX + name)).write_text("")
    assert suspended_checkpoint(tmp_path, spec) == "3.5"
    assert suspended_checkpoint(tmp_path, spec, after=0.5) == "3.5"
    for name in ("2", "3.5"):
        (tmp_path / RESTART_DIR / (RESTART_PREFIX + name)).unlink()
    with pytest.raises(BadInput, match="no checkpoint at t >= 2 s"):
        suspended_checkpoint(tmp_path, spec)


def test_a_run_made_before_its_preset_changed_is_named_as_such():
    """The committed thesis runs solved the pressure 4 times per outer corrector;
    the preset now solves it once: the bench says so instead of timing it silently."""
    from stirtank_orchestrator.bench.from_run import preset_differences

    spec = from_preset("thesis-550rpm-pinelli")
    assert preset_differences(spec) == {}
    old = spec.model_copy(update={"numerics": spec.numerics.model_copy(
        update={"n_correctors": 2, "n_non_orthogonal_correctors": 1})})
    assert preset_differences(old) == {"n_correctors": (2, 1),
                                       "n_non_orthogonal_correctors": (1, 0)}
    custom = old.model_copy(update={"name": "my-tank"})
    assert preset_differences(custom) == {}


@pytest.mark.slow
@pytest.mark.solver
def test_a_real_runs_state_is_timed_at_np1_and_np2_without_touching_the_run(tmp_path):
    from stirtank_orchestrator.bench.from_run import bench_run_scene

    run = tmp_path / "run"
    stirred_tiny(run, 20, {"initial_flow": "transient", "spinup_time": 0.01,
                           "insertion_duration": 0.002, "end_time": 0.006},
                 {"write_interval": 0.004, "dump_interval": 0.002})
    done = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(run),
                           "--np", "2"], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    before = {p: p.stat().st_mtime_ns for p in run.rglob("*") if p.is_file()}

    window = 4
    r = bench_run_scene("thesis-run", run, tmp_path / "bench", 1, window,
                        echo=lambda line: None, after=0.001)
    assert r["checkpoint"] == pytest.approx(0.006)  # the latest one past the insertion
    assert r["n_particles_in_window"] == 20
    assert r["dem_steps_per_coupling_step"] == 10
    med = r["median_s"]
    assert r["parallel_efficiency_np2"] == pytest.approx(
        med["coupled_np1"] / (2 * med["coupled_np2"]), rel=1e-12)
    assert r["coupling_share_of_dem"] == pytest.approx(
        metrics.coupling_share_of_dem(r["phase_split"]), rel=1e-12)
    # the floor's own scaling, from its parts timed at both rank counts
    assert r["dem_alone_parallel_efficiency_np2"] == pytest.approx(
        med["dem"] / (2 * med["dem_np2"]), rel=1e-12)
    assert r["cfd_alone_parallel_efficiency_np2"] == pytest.approx(
        med["cfd"] / (2 * med["cfd_np2"]), rel=1e-12)
    assert r["floor_parallel_efficiency_np2"] == pytest.approx(
        (med["dem"] + med["cfd"]) / (2 * (med["dem_np2"] + med["cfd_np2"])), rel=1e-12)
    for split in (r["phase_split"], r["phase_split_np2"]):
        assert set(split) == set(metrics.PHASES.values())
        assert split["dem"]["seconds_per_step"] > 0 and split["fluid"]["seconds_per_step"] > 0
    # each window is the steps after the first one past the checkpoint
    from stirtank_orchestrator.runner.progress import read_coupling_log

    for procs in (1, 2):
        rows = read_coupling_log(tmp_path / "bench" / "thesis-run" / f"np{procs}-0"
                                 / "postProcessing" / "coupling.dat")
        assert len(rows) == window + 1
        assert all(row["nParticles"] == 20 for row in rows)
    after = {p: p.stat().st_mtime_ns for p in run.rglob("*") if p.is_file()}
    assert after == before
