"""The Slurm backend: one ``sbatch --array`` job for the members that need a run.

Why a fixed batch script and a list file: nothing the user typed is pasted into a shell.
``sbatch`` gets an argv list; the script (``array.sbatch``) takes the sweep folder, the
list file, the rank count and the Python interpreter as arguments and reads its member
name from the list by array index. ``--requeue`` lets Slurm restart an element after a
node failure, and ``--signal=B:USR1@s`` warns the element before its time limit so the
solver writes a checkpoint (the next ``stirtank sweep`` resumes from it).
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

from stirtank_orchestrator.contracts import MEMBERS_DIR, RUN_FILE
from stirtank_orchestrator.exit_status import BadInput, RunFailed
from stirtank_orchestrator.sweep.safety import check_name
from stirtank_orchestrator.sweep.state import write_marker

BATCH_SCRIPT = Path(__file__).resolve().parent / "array.sbatch"
SLURM_DIR = "slurm"
TIME_LIMIT = re.compile(r"^(?:(\d+)-)?(\d{1,3}):([0-5]\d):([0-5]\d)$")
#: a checkpoint not measured yet: finishing the coupling step under way, then writing the
#: fields and the LIGGGHTS restart (the thesis tank at np 2: about 5 s; a wide margin)
DEFAULT_CHECKPOINT_S = 60.0
#: the lead is this many times the (largest) measured checkpoint time, plus a margin:
#: checkpoints slow down on a loaded node
CHECKPOINT_SAFETY = 2.0
LEAD_MARGIN_S = 10
#: ``sbatch --signal``: "the signal may be sent up to 60 seconds earlier than specified"
EARLY_DELIVERY_S = 60


class SlurmError(RunFailed):
    """sbatch is missing or refused the job."""


def time_limit_seconds(text: str) -> int:
    """Seconds of a ``[D-]HH:MM:SS`` limit, or ValueError naming the option."""
    m = TIME_LIMIT.match(text)
    if not m:
        raise ValueError(f"--time = {text!r}: not a time limit; allowed: HH:MM:SS or "
                         "D-HH:MM:SS; hint: --time 02:00:00")
    days, h, mi, s = (int(g or 0) for g in m.groups())
    total = ((days * 24 + h) * 60 + mi) * 60 + s
    if total <= 0:
        raise ValueError(f"--time = {text!r}: must be longer than 0 s")
    return total


def signal_lead(limit_s: int | None, checkpoint_s: float | None = None) -> int:
    """Seconds before the time limit Slurm is asked to send the checkpoint signal.

    Twice the checkpoint time (measured by an earlier segment, else
    :data:`DEFAULT_CHECKPOINT_S`) plus a margin, so the checkpoint is written before the
    limit. Slurm may deliver the signal up to a minute earlier than asked: that costs
    work, not the checkpoint, but a limit so short that the earliest delivery would leave
    less than half of it for work is refused (ValueError naming --time)."""
    need = math.ceil(CHECKPOINT_SAFETY * (checkpoint_s or DEFAULT_CHECKPOINT_S)) + LEAD_MARGIN_S
    if limit_s is not None and need + EARLY_DELIVERY_S > limit_s / 2:
        floor = 2 * (need + EARLY_DELIVERY_S)
        raise ValueError(
            f"--time = {limit_s} s: too short to stop with a checkpoint; the signal comes "
            f"{need} s ahead (twice the checkpoint time, {checkpoint_s or DEFAULT_CHECKPOINT_S:g}"
            f" s, plus {LEAD_MARGIN_S} s) and Slurm may send it up to {EARLY_DELIVERY_S} s "
            f"earlier; allowed: at least {floor} s; hint: --time {floor // 3600:02d}:"
            f"{floor % 3600 // 60:02d}:{floor % 60:02d} or longer")
    return need


def measured_checkpoint(sweep: Path) -> float | None:
    """The longest checkpoint any member of ``sweep`` took so far (run.json), if any."""
    times = []
    for run in sweep.glob(f"{MEMBERS_DIR}/*/{RUN_FILE}"):
        try:
            value = json.loads(run.read_text()).get("checkpoint_seconds")
        except (OSError, ValueError):
            continue
        if isinstance(value, (int, float)) and value > 0:
            times.append(float(value))
    return max(times) if times else None


def check_nodes(nodes: int, n_procs: int) -> int:
    """``nodes`` if each of them gets at least one of the ``n_procs`` ranks."""
    if not 1 <= nodes <= n_procs:
        raise BadInput(f"--nodes = {nodes}: each node needs at least one of the --np "
                       f"{n_procs} ranks; allowed: 1 to {n_procs}; hint: --np {nodes} or more, "
                       "or fewer nodes")
    return nodes


def sbatch_argv(sweep: Path, sweep_name: str, list_file: Path, count: int, n_procs: int,
                partition: str | None, time_limit: str | None, nodes: int = 1) -> list[str]:
    """The sbatch command as an argv list (nothing goes through a shell). Each array
    element is one MPI job of ``n_procs`` ranks over ``nodes`` nodes: the member's
    ``mpirun`` takes its hosts from the allocation (the case folder must be on a file
    system every node sees)."""
    limit = time_limit_seconds(time_limit) if time_limit else None
    argv = ["sbatch", "--parsable", f"--array=0-{count - 1}",
            f"--job-name=stirtank-{check_name(sweep_name, 'sweep name')}",
            f"--nodes={check_nodes(nodes, n_procs)}", f"--ntasks={n_procs}", "--requeue",
            f"--signal=B:USR1@{signal_lead(limit, measured_checkpoint(sweep))}",
            f"--output={sweep / SLURM_DIR / '%A_%a.out'}", f"--chdir={sweep}"]
    if partition:
        argv.append(f"--partition={check_name(partition, '--partition')}")
    if time_limit:
        argv.append(f"--time={time_limit}")
    return argv + [str(BATCH_SCRIPT), str(sweep), str(list_file), str(n_procs),
                   sys.executable]


def submit(sweep: Path, sweep_name: str, names: list[str], n_procs: int,
           partition: str | None = None, time_limit: str | None = None,
           nodes: int = 1) -> str:
    """Submit one array job for ``names``; mark them queued; return the array job id."""
    if shutil.which("sbatch") is None:
        raise SlurmError("sbatch not found: is this a Slurm login node? hint: "
                         "--backend local, or scripts/slurm_localhost.sh start")
    for n in names:
        check_name(n, "member name")
    folder = sweep / SLURM_DIR
    folder.mkdir(parents=True, exist_ok=True)
    list_file = folder / f"members-{time.strftime('%Y%m%d-%H%M%S')}-{time.time_ns() % 10**6}.txt"
    list_file.write_text("".join(f"{n}\n" for n in names))
    argv = sbatch_argv(sweep, sweep_name, list_file, len(names), n_procs, partition,
                       time_limit, nodes)
    proc = subprocess.run(argv, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise SlurmError(f"sbatch refused the job (status {proc.returncode}): "
                         f"{proc.stderr.strip() or proc.stdout.strip()}")
    job = proc.stdout.strip().split(";")[0]
    if not job.isdigit():
        raise SlurmError(f"sbatch answered {proc.stdout.strip()!r}, not a job id")
    for i, n in enumerate(names):
        write_marker(sweep, n, "queued", job_id=f"{job}_{i}", backend="slurm",
                     submitted=time.time())
    return job
