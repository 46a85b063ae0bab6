"""Resume: SIGUSR1 makes the coupled solver checkpoint (fluid + LIGGGHTS) and stop; the run
then continues from exactly that state: same particles, same mass, insertion goes on to
the planned count without inserting anything twice, time continues from the checkpoint."""

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from live_log import solver_times
from resume_cases import (
    CFD_DT,
    CONTACT_FREE_FROM,
    DEM_DT,
    END,
    INSERT,
    N_PLANNED,
    NUDGE,
    RHO_P,
    SAME_END,
    STOP_AFTER,
    contacts,
    dump,
    dumps,
    mass,
    nudged_resume,
    same_run_case,
    tiny_case,
)
from solver_processes import solver_processes

from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.contracts import STATE_FILE
from stirtank_orchestrator.runner.checkpoint import CheckpointError, latest_checkpoint

WHOLE = "FoamFile {}\ninternalField uniform 0;\n\n// " + "*" * 73 + " //\n"


def _field(path: Path, text: str = WHOLE) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


def test_latest_checkpoint_needs_fluid_and_dem_at_the_same_time_on_every_rank(tmp_path):
    (tmp_path / "constant").mkdir()
    (tmp_path / "constant" / "couplingProperties").write_text("")
    restart = tmp_path / "DEM" / "restart"
    restart.mkdir(parents=True)
    for t in ("0", "0.05", "0.1"):
        _field(tmp_path / t / "U")
    (restart / "liggghts.restart.0.05").write_text("x")
    (restart / "liggghts.restart.0.15").write_text("x")  # fluid folder missing
    assert latest_checkpoint(tmp_path, 1) == "0.05"  # 0.1 has no DEM partner
    (restart / "liggghts.restart.0.1").write_text("x")
    assert latest_checkpoint(tmp_path, 1) == "0.1"
    for t in ("0", "0.05"):
        _field(tmp_path / t / "p")
    assert latest_checkpoint(tmp_path, 1) == "0.05"  # 0.1 lacks p: killed while writing
    _field(tmp_path / "0.05" / "p", "")  # ... and an empty file is no field either
    assert latest_checkpoint(tmp_path, 1) is None
    for t in ("0.05", "0.1"):
        _field(tmp_path / t / "p")
    assert latest_checkpoint(tmp_path, 1) == "0.1"
    # killed mid-write: a field cut short (one that 0/ does not hold, phi), or uniform/time
    for cut in (tmp_path / "0.1" / "phi", tmp_path / "0.1" / "uniform" / "time"):
        _field(cut, WHOLE[:len(WHOLE) // 2])
        assert latest_checkpoint(tmp_path, 1) == "0.05", cut
        _field(cut)
        assert latest_checkpoint(tmp_path, 1) == "0.1"
    # killed before the last file: 0.1 lacks what the whole 0.05 holds (the function
    # objects' state, written after the fields)
    _field(tmp_path / "0.05" / "uniform" / "functionObjects" / "functionObjectProperties")
    assert latest_checkpoint(tmp_path, 1) == "0.05"
    _field(tmp_path / "0.1" / "uniform" / "functionObjects" / "functionObjectProperties")
    assert latest_checkpoint(tmp_path, 1) == "0.1"
    (restart / "basset.0.05").write_text("x")  # Basset on: its histories are needed too
    assert latest_checkpoint(tmp_path, 1) == "0.05"
    for p in ("processor0", "processor1"):
        for t in ("0", "0.05", "0.15"):
            _field(tmp_path / p / t / "U")
    (tmp_path / "processor1" / "0.15" / "U").unlink()  # one rank did not finish writing
    assert latest_checkpoint(tmp_path, 2) == "0.05"
    with pytest.raises(CheckpointError, match="--np 2"):
        latest_checkpoint(tmp_path, 3)


def _start_and_signal(case: Path, n_procs: int, signum: int, after: float):
    """Start `stirtank run`, send ``signum`` once the solver passed t = ``after``."""
    cmd = [sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case), "--np",
           str(n_procs)]
    log = case / "log.stirtankDemFoam"
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 180
    while time.time() < deadline and proc.poll() is None:
        times = solver_times(log)
        if times and times[-1] >= after:
            os.kill(proc.pid, signum)
            break
        time.sleep(0.05)
    out, _ = proc.communicate(timeout=180)
    return proc.returncode, out


@pytest.mark.slow
@pytest.mark.solver
def test_sigusr1_checkpoint_then_resume_keeps_particles_mass_and_time(tmp_path):
    case = tmp_path / "tiny"
    tiny_case(case)
    cmd = [sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case), "--np", "1"]
    log = case / "log.stirtankDemFoam"
    code, out = _start_and_signal(case, 1, signal.SIGUSR1, STOP_AFTER)
    assert code == 4, out  # stopped on the signal, checkpoint written

    first = json.loads((case / "run.json").read_text())
    assert first["status"] == "interrupted"
    t_stop = first["simulated_time"]
    name = f"{t_stop:g}"
    assert STOP_AFTER <= t_stop < INSERT  # a checkpoint of its own, mid-insertion
    assert (case / "DEM" / "restart" / f"liggghts.restart.{name}").is_file()
    assert (case / name / "U").is_file()
    rows_before = np.loadtxt(case / "postProcessing" / "coupling.dat", ndmin=2)
    n_stop = int(rows_before[-1, 1])
    assert rows_before[-1, 0] == pytest.approx(t_stop) and 0 < n_stop < N_PLANNED
    step = round(t_stop / DEM_DT)
    dump_file = case / "DEM" / "post" / f"dump{step}.liggghts"
    before = dump(dump_file)
    saved = dump_file.read_text()
    dump_file.unlink()  # the resumed run writes the dump of its first step again

    done = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    report = json.loads((case / "run.json").read_text())
    assert report["status"] == "complete" and report["resumed_from"] == pytest.approx(t_stop)
    assert report["simulated_time"] == pytest.approx(END)
    assert report["core_seconds"] > first["core_seconds"]

    # the particles read back are the ones written: same ids, positions, sizes, mass
    after = dump(dump_file)
    assert after.shape == before.shape == (n_stop, before.shape[1])
    np.testing.assert_array_equal(after[:, 0], before[:, 0])
    np.testing.assert_allclose(after[:, 2:5], before[:, 2:5], rtol=0, atol=1e-12)
    assert mass(after) == pytest.approx(mass(before), rel=1e-12)
    assert re.search(rf"^\s*{n_stop} atoms", (case / "log.liggghts").read_text(), re.M)
    assert saved.count("\n") == dump_file.read_text().count("\n")

    # time continues from the checkpoint, one CFD step after it, without gaps or repeats
    assert re.findall(r"^Time = ([0-9.e-]+)$", log.read_text(), re.M)[0] == \
        f"{t_stop + CFD_DT:g}"
    rows = np.loadtxt(case / "postProcessing" / "coupling.dat", ndmin=2)
    np.testing.assert_allclose(np.diff(rows[:, 0]), CFD_DT, rtol=1e-6)
    assert rows[0, 0] == pytest.approx(CFD_DT) and rows[-1, 0] == pytest.approx(END)
    # steps and solver wall time count both segments, each segment's beside them
    assert report["steps"] == len(rows) == first["steps"] + report["segment_steps"]
    # (to 1 ms: the first segment's figure is the solver's elapsed time as the resume read
    # it, a few microseconds from the one its own report printed)
    assert report["solver_wall_time_s"] == pytest.approx(
        first["solver_wall_time_s"] + report["segment_solver_wall_time_s"], abs=1e-3)
    # insertion went on from where it stopped to the planned count, nothing twice
    assert rows[-1, 1] == N_PLANNED and report["particles_final"] == N_PLANNED
    final = dump(case / "DEM" / "post" / f"dump{round(END / DEM_DT)}.liggghts")
    assert sorted(final[:, 0]) == list(range(1, N_PLANNED + 1))
    assert mass(final) == pytest.approx(N_PLANNED * RHO_P * np.pi / 6 * 0.002**3, rel=1e-12)

    again = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, check=False)
    assert again.returncode == 0 and "nothing to resume" in again.stdout

    # neither script inserts: the solver defines each batch's fix when its step comes and
    # skips the batches at or before the checkpoint's step (its log says how many)
    script = (case / "in.liggghts.resume").read_text()
    assert f"read_restart    DEM/restart/liggghts.restart.{name}" in script
    assert "create_box" not in script and "insert/" not in script
    skipped = re.search(r"^Insertion: (\d+) batch\(es\) before step (\d+) already in",
                        log.read_text(), re.M)
    assert skipped and int(skipped.group(2)) == step
    coupling = (case / "constant" / "couplingProperties").read_text()
    steps = [int(s) for s in re.findall(r"^\s+step\s+(\d+);", coupling, re.M)]
    assert int(skipped.group(1)) == sum(s <= step for s in steps) > 0


def _run(case: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    cmd = [sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case), "--np", "1",
           *extra]
    return subprocess.run(cmd, capture_output=True, text=True, check=False)


@pytest.mark.slow
@pytest.mark.solver
def test_results_are_never_lost_and_a_finished_run_can_be_extended(tmp_path):
    """A rerun without --resume is refused (exit 2, naming what would be lost); a raised
    end_time continues the finished run with --resume; any other change is refused by
    name; --overwrite starts again from the written initial fields."""
    case = tmp_path / "tiny"
    tiny_case(case)
    text = (case / "case.toml").read_text()
    text = re.sub(r"^end_time = .*$", "end_time = 0.1", text, flags=re.M)
    text = re.sub(r"^insertion_duration = .*$", "insertion_duration = 0.05", text, flags=re.M)
    (case / "case.toml").write_text(text)
    first = _run(case)
    assert first.returncode == 0, first.stdout[-2000:] + first.stderr[-2000:]
    zero_u = (case / "0.orig" / "U").read_text()
    marker = case / "report" / "mine.txt"
    marker.parent.mkdir()
    marker.write_text("a user's file")

    again = _run(case)
    assert again.returncode == 2
    assert "0.1" in again.stderr and "run.json" in again.stderr and "--overwrite" in again.stderr
    assert (case / "0.1" / "U").is_file() and marker.is_file()

    (case / "case.toml").write_text(re.sub(r"^end_time = .*$", "end_time = 0.15",
                                           (case / "case.toml").read_text(), flags=re.M))
    longer = _run(case, "--resume")
    assert longer.returncode == 0, longer.stdout[-2000:] + longer.stderr[-2000:]
    report = json.loads((case / "run.json").read_text())
    assert report["status"] == "complete" and report["simulated_time"] == pytest.approx(0.15)
    assert report["resumed_from"] == pytest.approx(0.1)
    rows = np.loadtxt(case / "postProcessing" / "coupling.dat", ndmin=2)
    np.testing.assert_allclose(np.diff(rows[:, 0]), CFD_DT, rtol=1e-6)
    assert rows[-1, 0] == pytest.approx(0.15) and rows[-1, 1] == N_PLANNED

    (case / "case.toml").write_text(re.sub(r"^end_time = .*$", "end_time = 0.2\n"
                                           "insertion_depth = 0.02",
                                           re.sub(r"^insertion_depth = .*\n", "",
                                                  (case / "case.toml").read_text(),
                                                  flags=re.M), flags=re.M))
    refused = _run(case, "--resume")
    assert refused.returncode == 2
    assert "schedule.insertion_depth" in refused.stderr
    assert "schedule.end_time" in refused.stderr  # both named, only end_time may change

    fresh = _run(case, "--overwrite")
    assert fresh.returncode == 0, fresh.stdout[-2000:] + fresh.stderr[-2000:]
    assert not marker.exists()  # report/ went with the results it described
    rows = np.loadtxt(case / "postProcessing" / "coupling.dat", ndmin=2)
    assert rows[0, 0] == pytest.approx(CFD_DT) and rows[-1, 0] == pytest.approx(0.2)
    np.testing.assert_allclose(np.diff(rows[:, 0]), CFD_DT, rtol=1e-6)  # one history
    assert (case / "0.orig" / "U").read_text() == zero_u  # the initial fields as written
    assert json.loads((case / "run.json").read_text())["resumed_from"] is None


@pytest.mark.slow
@pytest.mark.solver
@pytest.mark.parametrize(("signum", "n_procs"), [(signal.SIGINT, 1), (signal.SIGTERM, 1),
                                                 (signal.SIGTERM, 2)])
def test_every_stop_signal_checkpoints_and_records_interrupted(tmp_path, signum, n_procs):
    """Ctrl-C, a scheduler's SIGTERM and SIGUSR1 end alike: checkpoint, `interrupted`
    with the time reached and the signal named, exit 4, and the run resumes."""
    case = tmp_path / "tiny"
    tiny_case(case)
    code, out = _start_and_signal(case, n_procs, signum, STOP_AFTER)
    assert code == 4, out[-3000:]
    report = json.loads((case / "run.json").read_text())
    assert report["status"] == "interrupted"
    assert signal.Signals(signum).name in report["error"]
    t_stop = report["simulated_time"]
    assert STOP_AFTER <= t_stop < END
    assert latest_checkpoint(case, n_procs) == f"{t_stop:g}"
    done = _run(case, "--resume") if n_procs == 1 else subprocess.run(
        [sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case), "--np", "2",
         "--resume"], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert json.loads((case / "run.json").read_text())["status"] == "complete"


def _rank_pids(case: Path) -> dict[int, int]:
    """rank -> pid of the coupled solver's ranks running in ``case``."""
    return {rank: pid for pid, rank in solver_processes("stirtankDemFoam", case).items()
            if rank is not None}


@pytest.mark.slow
@pytest.mark.solver
@pytest.mark.parametrize(("ranks", "lag"), [((1,), 0.0), ((0, 1), 0.002), ((0, 1), 0.007),
                                            ((0, 1), 0.012)])
def test_stop_signals_reaching_the_ranks_apart_stop_them_at_one_checkpoint(tmp_path, ranks,
                                                                          lag):
    """mpirun hands the checkpoint signal to each rank at its own moment (and a batch
    system may signal the ranks directly). The ranks agree on it at the end of each step,
    so one rank's signal alone stops both at the same step, with a checkpoint there, and a
    second rank's signal a step or two later (a step here is ~6 ms) is ignored: the run is
    interrupted, neither hung nor failed. With OpenFOAM's own handler, 6 of 10 runs
    signalled 0-15 ms apart hung and 3 failed in MPI's finalise."""
    case = tmp_path / "tiny"
    tiny_case(case)
    cmd = [sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case), "--np", "2"]
    log = case / "log.stirtankDemFoam"
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 180
    sent = False
    while time.time() < deadline and proc.poll() is None and not sent:
        times = solver_times(log)
        pids = _rank_pids(case) if times and times[-1] >= STOP_AFTER else {}
        if len(pids) == 2:
            for i, rank in enumerate(ranks):
                time.sleep(lag if i else 0.0)
                os.kill(pids[rank], signal.SIGUSR1)
            sent = True
        time.sleep(0.05)
    out, _ = proc.communicate(timeout=120)
    assert sent, out[-3000:]
    stops = re.findall(r"^Signal \d+: checkpoint written at t = (\S+), stopping$",
                       log.read_text(), re.M)
    assert len(stops) == 1, out[-3000:]  # rank 0 speaks for both; it stopped once
    assert STOP_AFTER <= float(stops[0]) < END
    assert latest_checkpoint(case, 2) == stops[0]
    report = json.loads((case / "run.json").read_text())
    assert report["status"] == "interrupted" and proc.returncode == 4
    assert f"{report['simulated_time']:g}" == stops[0]


LONG_END = 3.0  # s: long enough that a solver running on alone would reach the end


@pytest.mark.slow
@pytest.mark.solver
def test_a_killed_run_leaves_a_heartbeat_and_resume_counts_its_wall_time(tmp_path):
    case = tmp_path / "tiny"
    tiny_case(case)
    # long enough for a few heartbeats (one per progress line, every 5 s of wall time)
    (case / "case.toml").write_text(re.sub(r"^end_time = .*$", f"end_time = {LONG_END}",
                                           (case / "case.toml").read_text(), flags=re.M))
    cmd = [sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case), "--np", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.time() + 180
    beat: dict = {}
    while time.time() < deadline:  # the first heartbeat that has seen the solver move
        try:
            beat = json.loads((case / "run.json").read_text())
        except (OSError, ValueError):
            beat = {}
        if beat.get("status") == "running" and beat.get("simulated_time", 0) > STOP_AFTER:
            break
        time.sleep(0.2)
    os.kill(proc.pid, signal.SIGKILL)  # the orchestrator dies with no word
    proc.wait(timeout=30)
    killed = json.loads((case / "run.json").read_text())
    # its solver got the checkpoint signal as its parent died; the case stays locked
    # until that solver has exited, so a second run cannot write beside it
    busy = _run(case, "--resume")
    waited = time.time() + 60
    while busy.returncode == 2 and "in use" in busy.stderr and time.time() < waited:
        time.sleep(0.5)
        busy = _run(case, "--resume")
    done = busy
    assert killed["status"] == "running" and killed["simulated_time"] > STOP_AFTER
    assert killed["wall_time_s"] > 0 and "heartbeat_utc" in killed
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    report = json.loads((case / "run.json").read_text())
    assert report["status"] == "complete"
    # it continued from the checkpoint the orphaned solver wrote when told to stop:
    # after the last heartbeat, well before the end (the solver did not run on alone)
    # (the first heartbeat comes 5 s of wall time in: ~1.4 s simulated on a fast machine)
    assert killed["simulated_time"] <= report["resumed_from"] < LONG_END - 0.5
    # the lost segment's wall time up to its last heartbeat is in the total
    assert report["wall_time_s"] >= killed["wall_time_s"] + report["segment_wall_time_s"] - 1e-6


def _written_record(case: Path, spec_json: dict) -> None:
    from stirtank_orchestrator.contracts import STATE_FILE, WRITTEN_SPEC_FILE

    (case / WRITTEN_SPEC_FILE).parent.mkdir(parents=True)
    (case / WRITTEN_SPEC_FILE).write_text(json.dumps(spec_json))
    (case / STATE_FILE).write_text(json.dumps({"case_key": "from-an-older-formula"}))


def test_a_field_the_schema_gained_at_its_default_is_no_change_on_resume(tmp_path):
    """A case written before the schema grew a key records no value for it; holding the
    key's default, the spec is the one the case was written from (resume continues), and
    a real change, or the new key away from its default, is named."""
    from stirtank_orchestrator.case.writer import changed_keys
    from stirtank_orchestrator.case_model import CaseSpec

    spec = CaseSpec.model_validate(preset_data("demo"))
    older = spec.model_dump(mode="json")
    del older["schedule"]["initial_suspension"]  # a key added after the case was written
    _written_record(tmp_path, older)
    assert changed_keys(tmp_path, spec) == []
    moved = spec.model_copy(update={"schedule": spec.schedule.model_copy(
        update={"end_time": spec.schedule.end_time + 1.0})})
    assert changed_keys(tmp_path, moved) == ["schedule.end_time"]
    charged = spec.model_copy(update={"schedule": spec.schedule.model_copy(
        update={"initial_suspension": True, "initial_bed_fraction": 0.0})})
    assert changed_keys(tmp_path, charged) == ["schedule.initial_suspension"]


# a resumed run is the same run ------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.solver
@pytest.mark.parametrize("n_procs", [1, 2])
def test_a_resumed_run_is_the_uninterrupted_run(tmp_path, n_procs):
    """Uninterrupted (A), stopped by SIGUSR1 mid-insertion and resumed (B), and B's
    checkpoint resumed with one bead nudged by ~1e-17 m, a few ulp (C). Every batch after
    the checkpoint enters where it enters in A, bit for bit (its fix is made fresh with its
    own seed; the dump at its step holds it after one step of free fall). The beads go on
    as in A to within what that one round-off becomes over the same 0.18 s: the largest
    A-B distance at the end is no larger than the largest B-C one (the issue's measure).
    Measured: A-B 0 at np 1 and 2 (the resume is exact), B-C ~1.1e-17 m. Before the fixes,
    A-B was 4.7 mm (10-digit fields), then 1.7-4.7 um: the set-up after a restart summed
    the forces with the new fluid force where the running DEM had the old one, and d(eps)/dt
    was reset on the first resumed step.

    Exact only with no contact in progress at the checkpoint: LIGGGHTS sets up again after
    reading the restart and recomputes each contact's damping from the step's end velocity,
    where the running DEM kept the force of its half-step velocity (velocity Verlet). A
    contact across a stop-signal checkpoint then moves the beads by ~1e-7 m (measured at
    np 1, stopped at 0.07 s: a collision is under way at DEM step 3500). Write-time
    checkpoints set up in both runs (test_fault_kill). So the stop lands in a stretch with
    no contact, and the test says so from A's dump of that step."""
    a, b = tmp_path / "a", tmp_path / "b"
    same_run_case(a)
    same_run_case(b)
    whole = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(a),
                            "--np", str(n_procs)], capture_output=True, text=True, check=False)
    assert whole.returncode == 0, whole.stdout[-2000:] + whole.stderr[-2000:]
    code, out = _start_and_signal(b, n_procs, signal.SIGUSR1, CONTACT_FREE_FROM)
    assert code == 4, out[-3000:]
    name = f"{json.loads((b / 'run.json').read_text())['simulated_time']:g}"
    at_stop = dumps(a)[round(float(name) / DEM_DT)]
    assert contacts(at_stop) == 0, f"a contact is under way at the checkpoint {name} s"
    c = tmp_path / "c"
    shutil.copytree(b, c, symlinks=True)
    resumed = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(b),
                              "--np", str(n_procs), "--resume"], capture_output=True,
                             text=True, check=False)
    assert resumed.returncode == 0, resumed.stdout[-2000:] + resumed.stderr[-2000:]
    nudged_resume(c, n_procs, name)

    da, db, dc = dumps(a), dumps(b), dumps(c)
    step_stop, step_end = round(float(name) / DEM_DT), round(SAME_END / DEM_DT)
    coupling = (a / "constant" / "couplingProperties").read_text()
    batch_steps = [int(s) for s in re.findall(r"^\s+step\s+(\d+);", coupling, re.M)]
    after = [s for s in batch_steps if s > step_stop]
    assert len(after) >= 3 and all(s % round(CFD_DT / DEM_DT) == 0 for s in after)
    n_before = {s: len(da[s - 50]) for s in after}  # beads in before each batch
    for s in after:
        new_a, new_b = da[s][n_before[s]:], db[s][n_before[s]:]
        assert len(new_a) == len(new_b) > 0
        np.testing.assert_array_equal(new_b[:, :5], new_a[:, :5])  # id, type, x, y, z
    ends = [d[step_end] for d in (da, db, dc)]
    for e in ends:
        assert sorted(e[:, 0]) == list(range(1, N_PLANNED + 1))
    d_ab = float(np.max(np.linalg.norm(ends[0][:, 2:5] - ends[1][:, 2:5], axis=1)))
    d_bc = float(np.max(np.linalg.norm(ends[1][:, 2:5] - ends[2][:, 2:5], axis=1)))
    print(f"np {n_procs}: checkpoint at {name} s; at {SAME_END} s max |A-B| {d_ab:.3g} m, "
          f"max |B-C| {d_bc:.3g} m (one {NUDGE:g} m nudge)")
    assert d_bc > 0  # the nudge reached the end
    assert d_ab <= d_bc


def _stirred_tiny(case: Path) -> None:
    """The demo tank on a coarse mesh with 40 beads: a mesh, a steady initial flow."""
    data = preset_data("demo")
    data["particles"] = {"count": N_PLANNED}
    data["schedule"].update(end_time=0.01, insertion_duration=0.005, steady_iterations=400)
    data["numerics"].update(mesh_size=0.03, write_interval=0.01, dump_interval=0.01)
    case.mkdir()
    (case / "case.toml").write_text(tomli_w.dumps(data))


def _signal_when(case: Path, ready, signum: int, *extra: str) -> tuple[int, str]:
    proc = subprocess.Popen([sys.executable, "-m", "stirtank_orchestrator.cli", "run",
                             str(case), "--np", "1", *extra], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 240
    while time.time() < deadline and proc.poll() is None and not ready():
        time.sleep(0.02)
    assert proc.poll() is None, proc.communicate()[0][-3000:]
    os.kill(proc.pid, signum)
    out, _ = proc.communicate(timeout=240)
    return proc.returncode, out


@pytest.mark.slow
@pytest.mark.solver
def test_a_stop_while_meshing_or_in_the_initial_flow_is_recorded_and_resumable(tmp_path):
    """SIGTERM while the case is meshed and written, SIGINT while simpleFoam develops the
    flow: both exit 4 with run.json `interrupted` naming the stage, leave no half-written
    case or half-developed 0/, and the next `--resume` runs the case to its end."""
    case = tmp_path / "stirred"
    _stirred_tiny(case)
    staging = lambda: any(tmp_path.glob(".stirred.tmp-*"))  # noqa: E731
    code, out = _signal_when(case, staging, signal.SIGTERM)
    assert code == 4, out[-3000:]
    run = json.loads((case / "run.json").read_text())
    assert run["status"] == "interrupted" and "SIGTERM" in run["error"]
    assert not any(tmp_path.glob(".stirred.tmp-*"))  # the staging folder went
    if (case / "constant").exists():  # the stop came as the built case was moved in
        files = json.loads((case / STATE_FILE).read_text())["files"]
        assert all((case / f).exists() or (case / f).is_symlink() for f in files)
        # held to the end of the move, it acts in meshing or in the moment after it
        assert "meshing" in run["error"] or "setting up the run" in run["error"]
    else:  # nothing of the case was written: never half of it
        assert "meshing" in run["error"]

    flow_log = case / "initial-flow" / "log.simpleFoam"
    solving = lambda: flow_log.is_file() and "Time = 20\n" in flow_log.read_text()  # noqa: E731
    # the stopped run says "continue with --resume": with no checkpoint yet it starts over
    code, out = _signal_when(case, solving, signal.SIGINT, "--resume")
    assert code == 4, out[-3000:]
    run = json.loads((case / "run.json").read_text())
    assert run["status"] == "interrupted" and "SIGINT" in run["error"]
    assert "initial flow" in run["error"]
    # 0/ still holds the written fields: nothing half-developed was copied in
    assert (case / "0" / "U").read_text() == (case / "0.orig" / "U").read_text()

    done = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case),
                           "--np", "1", "--resume"], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    final = json.loads((case / "run.json").read_text())
    assert final["status"] == "complete" and final["particles_final"] == N_PLANNED
    assert final["initial_flow"]["method"] == "steady"
