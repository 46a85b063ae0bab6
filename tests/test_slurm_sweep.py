"""A real one-node Slurm (scripts/slurm_localhost.sh): a sweep of 3 tiny coupled members runs
as one sbatch array; one member is cancelled mid-run and the re-run sweep resumes only it,
from its checkpoint, without touching the two finished ones; the local backend gives the
same results."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytestmark = [pytest.mark.slow, pytest.mark.solver]

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "slurm_localhost.sh"
SLURM_DIR = ROOT / "build" / "slurm"
END, WRITE, CFD_DT, DP = 0.5, 0.05, 1.0e-3, 0.002
CANCEL_AFTER = 0.12  # s simulated: past the checkpoints at 0.05 and 0.1
MEMBERS = ["drag-DiFelice", "drag-Gidaspow", "drag-SyamlalOBrien"]
CANCELLED = MEMBERS[1]
#: the columns of coupling.dat that are physics (the rest are timings)
PHYSICS_COLUMNS = slice(0, 10)
SWEEP = f"""name = "tiny"
[base]
preset = "settling"
[base.case.particles]
count = 40
[base.case.schedule]
end_time = {END}
insertion_duration = 0.1
insertion_depth = 0.03
[base.case.numerics]
mesh_size = 0.0125
write_interval = {WRITE}
dump_interval = {WRITE}
[axes]
drag = ["DiFelice", "Gidaspow", "SyamlalOBrien"]
"""


def _alive(pid_file: Path) -> bool:
    try:
        os.kill(int(pid_file.read_text()), 0)
    except (OSError, ValueError):
        return False
    return True


@pytest.fixture(scope="module")
def slurm():
    was_up = _alive(SLURM_DIR / "slurmctld.pid")
    proc = subprocess.run(["bash", str(SCRIPT), "start"], capture_output=True, text=True,
                          check=False)
    assert proc.returncode == 0, proc.stderr  # slurm-wlm + munge: scripts/toolchain.sh
    old = os.environ.get("SLURM_CONF")
    os.environ["SLURM_CONF"] = str(SLURM_DIR / "slurm.conf")
    yield
    if old is None:
        os.environ.pop("SLURM_CONF")
    else:
        os.environ["SLURM_CONF"] = old
    if not was_up:
        subprocess.run(["bash", str(SCRIPT), "stop"], capture_output=True, check=False)


def _cli(*args):
    proc = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", *args],
                          capture_output=True, text=True, check=False)
    return proc


def _status(out: Path) -> dict[str, dict]:
    proc = _cli("status", str(out), "--json")
    assert proc.returncode == 0, proc.stderr
    return {row["name"]: row for row in json.loads(proc.stdout)}


def _wait(out: Path, done, timeout: float = 240.0) -> dict[str, dict]:
    deadline = time.time() + timeout
    while time.time() < deadline:
        rows = _status(out)
        if done(rows):
            return rows
        time.sleep(0.5)
    raise AssertionError(f"timed out; status: {json.dumps(rows, indent=1)}")


def _settled(rows: dict[str, dict]) -> bool:
    return all(r["state"] not in ("queued", "running", "pending") for r in rows.values())


def _drain(job: str, timeout: float = 300.0) -> None:
    """Wait until no element of array ``job`` is left in the queue (markers final)."""
    deadline = time.time() + timeout
    while subprocess.run(["squeue", "-h", "-j", job], capture_output=True, text=True,
                         check=False).stdout.strip():
        assert time.time() < deadline, f"job {job} still queued"
        time.sleep(0.3)


def _last_time(case: Path) -> float:
    log = case / "postProcessing" / "coupling.dat"
    if not log.is_file():
        return 0.0
    lines = log.read_text().splitlines()
    return float(lines[-1].split()[0]) if len(lines) > 1 else 0.0


def _mtimes(folder: Path) -> dict[str, int]:
    return {str(p.relative_to(folder)): p.stat().st_mtime_ns for p in folder.rglob("*")
            if p.is_file()}


def _dump_heights(path: Path) -> np.ndarray:
    """z of every bead in one LIGGGHTS dump (columns: id type x y z ...)."""
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    return np.array([float(line.split()[4]) for line in lines[start:]])


def _coupling(case: Path) -> np.ndarray:
    return np.loadtxt(case / "postProcessing" / "coupling.dat", ndmin=2)[:, PHYSICS_COLUMNS]


def test_slurm_sweep_survives_scancel_and_matches_the_local_backend(slurm, tmp_path):
    sweep_file = tmp_path / "tiny.toml"
    sweep_file.write_text(SWEEP)
    out = tmp_path / "sl"
    first = _cli("sweep", str(sweep_file), "--backend", "slurm", "--np", "1", "--out",
                 str(out), "--time", "00:10:00", "--json")
    assert first.returncode == 0, first.stderr
    summary = json.loads(first.stdout)
    assert summary["launched"] == MEMBERS and summary["job_id"].isdigit()
    job = summary["job_id"]

    # cancel one member mid-run, once it has written a checkpoint
    victim = out / "members" / CANCELLED
    deadline = time.time() + 180
    while _last_time(victim) < CANCEL_AFTER:
        assert time.time() < deadline, _status(out)
        assert _last_time(victim) < END, "finished before it could be cancelled"
        time.sleep(0.05)
    subprocess.run(["scancel", f"{job}_1"], check=True)
    rows = _wait(out, _settled)
    assert [rows[m]["state"] for m in MEMBERS] == ["complete", "failed", "complete"]
    assert rows[CANCELLED]["job_id"] == f"{job}_1"
    _drain(job)
    stopped_at = json.loads((victim / "run.json").read_text())["simulated_time"]
    assert CANCEL_AFTER <= stopped_at < END and rows[CANCELLED]["error"]

    finished = {m: _mtimes(out / "members" / m) for m in (MEMBERS[0], MEMBERS[2])}
    markers = {m: (out / "state" / f"{m}.json").read_text() for m in finished}
    again = _cli("sweep", str(sweep_file), "--backend", "slurm", "--np", "1", "--out",
                 str(out), "--json")
    assert again.returncode == 0, again.stderr
    resumed = json.loads(again.stdout)
    assert resumed["launched"] == [CANCELLED]
    assert sorted(resumed["kept"]) == sorted(finished)
    rows = _wait(out, lambda r: _settled(r) and r[CANCELLED]["state"] != "failed")
    assert all(rows[m]["state"] == "complete" for m in MEMBERS)

    # the cancelled member continued from its last checkpoint before the cancel
    run = json.loads((victim / "run.json").read_text())
    assert run["status"] == "complete" and run["simulated_time"] == pytest.approx(END)
    checkpoints = [k * WRITE for k in range(1, round(END / WRITE))]
    assert any(run["resumed_from"] == pytest.approx(t) for t in checkpoints)
    assert CANCEL_AFTER - WRITE - 1e-9 <= run["resumed_from"] <= stopped_at
    t = _coupling(victim)[:, 0]
    np.testing.assert_allclose(np.diff(t), CFD_DT, rtol=1e-6)  # one history, no repeats
    # ... and the two finished members were not rerun: every file as it was
    for m, before in finished.items():
        assert _mtimes(out / "members" / m) == before, m
        assert (out / "state" / f"{m}.json").read_text() == markers[m]

    # the local backend: the same three members, the same results
    local = tmp_path / "lo"
    proc = _cli("sweep", str(sweep_file), "--backend", "local", "--np", "1", "--out",
                str(local), "--json")
    assert proc.returncode == 0, proc.stderr
    assert [r["state"] for r in json.loads(proc.stdout)["members"]] == ["complete"] * 3
    for m in MEMBERS:
        a, b = _coupling(out / "members" / m), _coupling(local / "members" / m)
        assert a.shape == b.shape and a.shape[0] == round(END / CFD_DT)
        np.testing.assert_array_equal(a[:, :4], b[:, :4])  # time, particles, lost, non-finite
        if m != CANCELLED:  # same binary, same input, serial: the same numbers
            np.testing.assert_array_equal(a, b)
    # the resumed member restarted from fluid fields written with 10 digits and without the
    # void fraction's old time (dε/dt = 0 in its first step): individual collisions differ
    # a little, the physics does not. Mean fluid force on the particles after the restart
    # within 0.1 % (measured: 1e-4), mean bead height at the end within 5 % of a diameter
    # (measured: 0.2 %); the verification scenes accept 1-2 %.
    a, b = _coupling(victim), _coupling(local / "members" / CANCELLED)
    after = a[:, 0] > run["resumed_from"] + 0.5 * CFD_DT
    assert np.mean(a[after, 8]) == pytest.approx(np.mean(b[after, 8]), rel=1e-3)
    last = f"dump{round(END / 2.0e-5)}.liggghts"
    z_s = _dump_heights(victim / "DEM" / "post" / last)
    z_l = _dump_heights(local / "members" / CANCELLED / "DEM" / "post" / last)
    assert len(z_s) == len(z_l) == 40
    assert abs(np.mean(z_s) - np.mean(z_l)) < 0.05 * DP


def test_slurm_warning_signal_checkpoints_the_member_and_the_sweep_resumes_it(slurm,
                                                                              tmp_path):
    """Slurm's pre-time-limit signal (--signal=B:USR1@s, here sent at once with
    ``scancel --signal=USR1 --batch``) reaches the solver through the batch script and
    mpirun (2 ranks in the allocation): it writes a checkpoint at the time it got it, not
    at a write time, and stops; the re-run resumes the decomposed case."""
    sweep_file = tmp_path / "one.toml"
    sweep_file.write_text(SWEEP.replace('["DiFelice", "Gidaspow", "SyamlalOBrien"]',
                                        '["DiFelice"]'))
    out = tmp_path / "one"
    proc = _cli("sweep", str(sweep_file), "--backend", "slurm", "--np", "2", "--out", str(out),
                "--json")
    assert proc.returncode == 0, proc.stderr
    job = json.loads(proc.stdout)["job_id"]
    case = out / "members" / MEMBERS[0]
    deadline = time.time() + 180
    while _last_time(case) < CANCEL_AFTER:
        assert time.time() < deadline and _last_time(case) < END, _status(out)
        time.sleep(0.05)
    subprocess.run(["scancel", "--signal=USR1", "--batch", f"{job}_0"], check=True)
    _drain(job)
    row = _status(out)[MEMBERS[0]]
    run = json.loads((case / "run.json").read_text())
    assert row["state"] == "interrupted" and run["status"] == "interrupted"
    stop = run["simulated_time"]
    assert CANCEL_AFTER <= stop < END
    assert (case / "DEM" / "restart" / f"liggghts.restart.{stop:g}").is_file()
    assert all((case / f"processor{r}" / f"{stop:g}" / "U").is_file() for r in (0, 1))

    proc = _cli("sweep", str(sweep_file), "--backend", "slurm", "--np", "2", "--out", str(out),
                "--json")
    assert json.loads(proc.stdout)["launched"] == [MEMBERS[0]]
    _drain(json.loads(proc.stdout)["job_id"])
    run = json.loads((case / "run.json").read_text())
    assert run["status"] == "complete" and run["resumed_from"] == pytest.approx(stop)
    assert run["n_procs"] == 2 and run["particles_final"] == 40
    assert _status(out)[MEMBERS[0]]["state"] == "complete"


LIMITED_END = 80.0  # s simulated: ~4.5 min of work on one rank (3.4 s/s measured), past 3 min
LIMIT = "00:03:00"


def test_a_member_stopped_by_its_time_limit_checkpoints_and_the_sweep_completes_it(slurm,
                                                                                  tmp_path):
    """The real time limit. A first short segment (stopped by the warning signal at once)
    measures the member's checkpoint time; with it the lead (2 x checkpoint + 10 s) lets
    --time 00:03:00 pass the pre-flight's floor (2 x (lead + 60 s)). Slurm then sends USR1
    ahead of the limit by itself: the member checkpoints before it is killed (`interrupted`,
    a checkpoint at the time reached, the elapsed time under the limit), and the re-run
    sweep resumes it to the end, with every bead."""
    sweep_file = tmp_path / "long.toml"
    sweep_file.write_text(SWEEP.replace('["DiFelice", "Gidaspow", "SyamlalOBrien"]',
                                        '["DiFelice"]').replace(f"end_time = {END}",
                                                                f"end_time = {LIMITED_END}"))
    out = tmp_path / "long"
    case = out / "members" / MEMBERS[0]
    proc = _cli("sweep", str(sweep_file), "--backend", "slurm", "--np", "1", "--out", str(out),
                "--json")
    assert proc.returncode == 0, proc.stderr
    job = json.loads(proc.stdout)["job_id"]
    deadline = time.time() + 180
    while _last_time(case) < CANCEL_AFTER:
        assert time.time() < deadline, _status(out)
        time.sleep(0.05)
    subprocess.run(["scancel", "--signal=USR1", "--batch", f"{job}_0"], check=True)
    _drain(job)
    first = json.loads((case / "run.json").read_text())
    assert first["status"] == "interrupted" and 0 < first["checkpoint_seconds"] < 30

    t0 = time.time()
    proc = _cli("sweep", str(sweep_file), "--backend", "slurm", "--np", "1", "--out", str(out),
                "--time", LIMIT, "--json")
    assert proc.returncode == 0, proc.stderr
    job = json.loads(proc.stdout)["job_id"]
    _drain(job, timeout=300)
    elapsed = time.time() - t0
    run = json.loads((case / "run.json").read_text())
    assert run["status"] == "interrupted", run
    assert "SIGUSR1" in run["error"]  # Slurm's warning, not the kill at the limit
    stop = run["simulated_time"]
    assert first["simulated_time"] < stop < LIMITED_END
    assert (case / "DEM" / "restart" / f"liggghts.restart.{stop:g}").is_file()
    assert (case / f"{stop:g}" / "U").is_file()
    assert elapsed < 180 + 30  # ended by the signal before the limit (+ queue slack)

    proc = _cli("sweep", str(sweep_file), "--backend", "slurm", "--np", "1", "--out", str(out),
                "--json")
    assert json.loads(proc.stdout)["launched"] == [MEMBERS[0]]
    _drain(json.loads(proc.stdout)["job_id"], timeout=600)
    run = json.loads((case / "run.json").read_text())
    assert run["status"] == "complete" and run["resumed_from"] == pytest.approx(stop)
    assert run["particles_final"] == 40 and run["simulated_time"] == pytest.approx(LIMITED_END)
