"""The small settling case the resume and fault tests share: 40 beads inserted over 0.2 s,
its dumps read back by column name, and the round-off yardstick (one bead nudged by a few
ulp, run on from a checkpoint) that "the same run" is judged against."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import tomli_w

from stirtank_orchestrator.case_model.presets import preset_data

N_PLANNED = 40
END, INSERT, CFD_DT, DEM_DT = 0.4, 0.2, 1.0e-3, 2.0e-5
RHO_P = 2500.0
STOP_AFTER = 0.07  # s: mid-insertion (particles enter until 0.2 s), after a write time


def tiny_case(case: Path) -> None:
    data = preset_data("settling")
    data["particles"] = {"count": N_PLANNED, "density": RHO_P}
    data["schedule"].update(end_time=END, insertion_duration=INSERT, insertion_depth=0.03)
    # 6.25 particle diameters per cell: the pre-flight's Eq. 25 limit is 6
    data["numerics"].update(write_interval=0.05, dump_interval=CFD_DT, cfd_dt=CFD_DT,
                            mesh_size=0.0125, dem_dt=DEM_DT)
    case.mkdir()
    (case / "case.toml").write_text(tomli_w.dumps(data))


RADIUS = 11  # the radius column: the liquid's force on the bead follows it


def dump(path: Path) -> np.ndarray:
    """Rows of one LIGGGHTS dump, sorted by id: id type x y z ... radius fx fy fz."""
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    names = lines[start - 1].split()[2:]  # "ITEM: ATOMS id type x ..."
    assert names[:5] == ["id", "type", "x", "y", "z"] and names[RADIUS] == "radius", names
    rows = np.array([[float(v) for v in line.split()] for line in lines[start:]]).reshape(
        -1, len(names))
    return rows[np.argsort(rows[:, 0])]


def contacts(rows: np.ndarray) -> int:
    """Bead pairs overlapping (centres closer than the radii's sum) and beads on the floor
    in one dump: contacts under way at that step."""
    x, r = rows[:, 2:5], rows[:, RADIUS]
    gap = np.linalg.norm(x[:, None] - x[None], axis=2) - (r[:, None] + r[None])
    pairs = int(np.sum(np.triu(gap < 0, k=1)))
    return pairs + int(np.sum(x[:, 2] < r))


def mass(rows: np.ndarray) -> float:
    return float(np.sum(RHO_P * 4.0 / 3.0 * np.pi * rows[:, RADIUS] ** 3))


SAME_END = 0.25  # s: the last batch enters at 0.181 s, every bead moves on for 0.07 s more
#: a stop after this lands in a stretch of the same-run case with no contact under way
#: (collisions at DEM steps 3500 and 8200, 0.07 and 0.164 s; the signal lands within
#: a few steps)
CONTACT_FREE_FROM = 0.085
NUDGE = 1e-17  # m: a few ulp of a bead's x (~2 cm), the round-off one bead may carry


def same_run_case(case: Path) -> None:
    tiny_case(case)
    text = (case / "case.toml").read_text()
    text = re.sub(r"^end_time = .*$", f"end_time = {SAME_END}", text, flags=re.M)
    # batches at DEM steps 50 + 1000 k, each a dump step (dumps every 50 steps)
    text = re.sub(r"^(insertion_duration = .*)$", r"\1\ninsertion_start = 0.001", text,
                  flags=re.M)
    # dumps that hold a double exactly: beads compared bit for bit
    text = re.sub(r"^(dump_interval = .*)$", r"\1\ndump_digits = 17", text, flags=re.M)
    (case / "case.toml").write_text(text)


def dumps(case: Path) -> dict[int, np.ndarray]:
    out = {}
    for f in (case / "DEM" / "post").glob("dump*.liggghts"):
        out[int(f.name[4:-9])] = dump(f)
    return out


def nudged_resume(case: Path, n_procs: int, name: str) -> None:
    """Continue ``case`` from checkpoint ``name`` as ``stirtank run --resume`` does, with
    bead 1 moved by NUDGE in x as it is read back: the spread one round-off grows into."""
    from stirtank_orchestrator.case.resume import prepare_resume
    from stirtank_orchestrator.case_model import load
    from stirtank_orchestrator.runner.checkpoint import cut_logs_after, prune_after
    from stirtank_orchestrator.runner.local import MPI_ROOT_FLAGS, run_tool, solver_path

    prune_after(case, name)
    cut_logs_after(case, name)
    prepare_resume(case, load(case), name)
    script = case / "in.liggghts.resume"
    # (displace_atoms refuses a restart's per-atom state; LIGGGHTS prints the sum with 15
    # digits, which rounds it by up to ~1e-17 m more: the same order)
    script.write_text(script.read_text() + f"variable nudged equal x[1]+{NUDGE!r}\n"
                      "set atom 1 x ${nudged}\n")
    solver = str(solver_path())
    args = ([solver] if n_procs == 1 else
            ["mpirun", *MPI_ROOT_FLAGS, "-np", str(n_procs), solver, "-parallel"])
    run_tool(case, args, log_name="stirtankDemFoam.nudged")


#: the fault tests' checkpoint interval: one every 10 coupling steps, 25 in the run
WRITE = 0.01


def checkpointed_case(case: Path) -> None:
    """The same-run case with a checkpoint every ``WRITE``: many moments to fail at."""
    same_run_case(case)
    text = (case / "case.toml").read_text()
    (case / "case.toml").write_text(
        re.sub(r"^write_interval = .*$", f"write_interval = {WRITE}", text, flags=re.M))


def run_cmd(case: Path, n_procs: int, *extra: str) -> list[str]:
    """``stirtank run CASE --np N ...`` as a child process runs it."""
    return [sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case), "--np",
            str(n_procs), *extra]


def same_lines(b: Path, a: Path) -> bool:
    """Every file of time folder ``b`` has as many lines as the uninterrupted run's ``a``
    (a judge apart from the checkpoint code's own: what the whole run wrote)."""
    files = [f for f in a.rglob("*") if f.is_file()]
    return bool(files) and all(
        (b / f.relative_to(a)).is_file() and
        (b / f.relative_to(a)).read_bytes().count(b"\n") == f.read_bytes().count(b"\n")
        for f in files)
