"""A member whose ranks span two Slurm nodes (scripts/slurm_twonodes.sh: two slurmd, each
in a network namespace with its own hostname, Open MPI over TCP between them): it gives the
one-node result bit for bit, and a node that dies mid-member (every process in its
namespace killed) ends the member failed, interrupted or requeued; once the node is back,
``stirtank sweep`` again completes it from its last checkpoint, to the same end."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytestmark = [pytest.mark.slow, pytest.mark.solver]

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "slurm_twonodes.sh"
END, WRITE = 0.1, 0.02
KILL_AFTER = 0.045  # s simulated: past the checkpoint at 0.04
MEMBER = "drag-DiFelice"
PHYSICS_COLUMNS = slice(0, 10)  # coupling.dat's physics; the rest are timings
SWEEP = f"""name = "tiny2"
[base]
preset = "settling"
[base.case.particles]
count = 40
[base.case.schedule]
end_time = {END}
insertion_duration = 0.05
insertion_depth = 0.03
[base.case.numerics]
mesh_size = 0.0125
write_interval = {WRITE}
dump_interval = {WRITE}
[axes]
drag = ["DiFelice"]
"""


@pytest.fixture(scope="module")
def two_nodes(tmp_path_factory):
    """The cluster, and the environment its clients (and mpirun) need."""
    folder = tmp_path_factory.mktemp("slurm2")
    env = {**os.environ, "STIRTANK_SLURM2_DIR": str(folder)}
    up = subprocess.run(["bash", str(SCRIPT), "start"], capture_output=True, text=True,
                        env=env, check=False)
    assert up.returncode == 0, up.stderr  # root, iproute2, slurm-wlm, munge
    for line in up.stdout.splitlines():  # export A=1 B=2 ...
        for pair in line.removeprefix("export ").split():
            key, _, value = pair.partition("=")
            env[key] = value
    yield env
    subprocess.run(["bash", str(SCRIPT), "stop"], capture_output=True, env=env, check=False)


def _cli(env: dict[str, str], *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", *args],
                          capture_output=True, text=True, env=env, check=False)


def _state(env: dict[str, str], out: Path) -> dict:
    proc = _cli(env, "status", str(out), "--json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)[0]


def _wait(env: dict[str, str], out: Path, done, timeout: float = 900) -> dict:
    deadline = time.time() + timeout
    while time.time() < deadline:
        row = _state(env, out)
        if done(row):
            return row
        time.sleep(2)
    raise AssertionError(f"member still {row}")


def _local_run(tmp_path: Path, sweep_file: Path) -> Path:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SLURM", "OMPI_MCA"))}
    local = tmp_path / "local"
    proc = _cli(env, "sweep", str(sweep_file), "--backend", "local", "--np", "2", "--out",
                str(local))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return local / "members" / MEMBER


def _coupling(case: Path) -> np.ndarray:
    return np.loadtxt(case / "postProcessing" / "coupling.dat", ndmin=2)[:, PHYSICS_COLUMNS]


def _end_dump(case: Path) -> str:
    dumps = sorted((case / "DEM" / "post").glob("dump*.liggghts"),
                   key=lambda p: int(p.name[4:-9]))
    return dumps[-1].read_text()


def _hosts(case: Path) -> set[str]:
    """The hosts the solver's ranks ran on, from OpenFOAM's own header in its log."""
    text = (case / "log.stirtankDemFoam").read_text()
    block = text[text.index("Hosts  :"):].split("\n)\n")[0]  # (stn1 1) per line
    return set(re.findall(r"^\s*\((\S+) \d+\)$", block, re.M))


def _kill_node(name: str) -> int:
    """A node dies: every process in its network namespace (slurmd, slurmstepd, Open MPI's
    daemon, the solver's rank) is killed at once."""
    ns = os.stat(f"/run/netns/{name}").st_ino
    killed = 0
    for proc in Path("/proc").iterdir():
        try:
            if proc.name.isdigit() and os.stat(proc / "ns" / "net").st_ino == ns:
                os.kill(int(proc.name), signal.SIGKILL)
                killed += 1
        except OSError:
            continue
    return killed


def test_a_member_on_two_nodes_is_the_one_node_member_bit_for_bit(two_nodes, tmp_path):
    sweep_file = tmp_path / "tiny2.toml"
    sweep_file.write_text(SWEEP)
    out = tmp_path / "two"
    launched = _cli(two_nodes, "sweep", str(sweep_file), "--backend", "slurm", "--np", "2",
                    "--nodes", "2", "--out", str(out), "--time", "00:30:00")
    assert launched.returncode == 0, launched.stderr
    row = _wait(two_nodes, out, lambda r: r["state"] in ("complete", "failed"))
    assert row["state"] == "complete", row
    member = out / "members" / MEMBER
    assert _hosts(member) == {"stn1", "stn2"}  # one rank on each node
    local = _local_run(tmp_path, sweep_file)
    # the same decomposition, the same reductions in the same order: only the transport
    # between the ranks differs (TCP across the nodes, shared memory on one)
    np.testing.assert_array_equal(_coupling(member), _coupling(local))
    assert _end_dump(member) == _end_dump(local)


def test_a_node_that_dies_mid_member_is_survived(two_nodes, tmp_path):
    sweep_file = tmp_path / "tiny2.toml"
    sweep_file.write_text(SWEEP)
    out = tmp_path / "two"
    args = ("sweep", str(sweep_file), "--backend", "slurm", "--np", "2", "--nodes", "2",
            "--out", str(out), "--time", "00:30:00")
    assert _cli(two_nodes, *args).returncode == 0
    member = out / "members" / MEMBER
    log = member / "postProcessing" / "coupling.dat"
    deadline = time.time() + 600
    while not (log.is_file() and len(log.read_text().splitlines()) > KILL_AFTER / 1e-3):
        assert time.time() < deadline, _state(two_nodes, out)
        time.sleep(0.5)
    assert _kill_node("stn2") >= 3
    row = _wait(two_nodes, out, lambda r: r["state"] in ("failed", "interrupted", "pending",
                                                         "complete"), timeout=300)
    assert row["state"] != "complete", row  # it lost a rank: it cannot have finished
    up = subprocess.run(["bash", str(SCRIPT), "start"], capture_output=True, text=True,
                        env=two_nodes, check=False)  # the node comes back
    assert up.returncode == 0, up.stderr
    again = _cli(two_nodes, *args)  # relaunches it unless Slurm requeued it
    assert again.returncode == 0, again.stderr
    row = _wait(two_nodes, out, lambda r: r["state"] in ("complete",), timeout=900)
    report = json.loads((member / "run.json").read_text())
    assert report["status"] == "complete" and report["resumed_from"] >= 0.04 - 1e-9
    local = _local_run(tmp_path, sweep_file)
    # resumed at a write-time checkpoint, where the uninterrupted run sets LIGGGHTS up too
    np.testing.assert_array_equal(_coupling(member), _coupling(local))
    assert _end_dump(member) == _end_dump(local)
