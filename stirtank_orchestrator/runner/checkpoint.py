"""Checkpoints of a case: the fluid time folder plus the LIGGGHTS restart of the same time.

Why both: the solver writes the fluid fields and ``DEM/restart/liggghts.restart.<time>`` at
each write time, at the end, and at the end of the step in which ``stopAtWriteNowSignal``
reached any rank (the ranks agree on it, ``monitor/stopSignal.H``). A job killed in
between leaves a fluid folder without its DEM partner (or the reverse); only a time that
has both (on every processor of a decomposed run) can be continued without losing or
duplicating particles.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from stirtank_orchestrator.contracts import (
    DIVERGENCE_FILE,
    FLOOR_DIR,
    FLOOR_FILE,
    INIT_DIR,
    POST_DIR,
    REPORT_DIR,
    RUN_FILE,
    STEADY_INIT_DIR,
)
from stirtank_orchestrator.exit_status import BadInput

RESTART_DIR = Path("DEM") / "restart"
RESTART_PREFIX = "liggghts.restart."
#: the Basset force's particle histories, written beside the LIGGGHTS restart
BASSET_PREFIX = "basset."
COUPLING_LOG = Path("postProcessing") / "coupling.dat"


class CheckpointError(BadInput):
    """The case's checkpoints cannot be continued as asked."""


def _as_time(name: str) -> float | None:
    try:
        return float(name)
    except ValueError:
        return None


def time_folders(folder: Path) -> dict[str, float]:
    """Time folder name -> time, for the numeric sub-folders of ``folder``."""
    if not folder.is_dir():
        return {}
    out = {}
    for d in folder.iterdir():
        t = _as_time(d.name)
        if t is not None and d.is_dir():
            out[d.name] = t
    return out


def processor_dirs(case: Path) -> list[Path]:
    return sorted(p for p in case.glob("processor*") if p.is_dir())


def dem_restarts(case: Path, prefix: str = RESTART_PREFIX) -> dict[str, float]:
    """Time name -> time of every LIGGGHTS restart file (or Basset history file)."""
    out = {}
    for f in (case / RESTART_DIR).glob(prefix + "*"):
        name = f.name[len(prefix):]
        t = _as_time(name)
        if t is not None and f.stat().st_size > 0:
            out[name] = t
    return out


def is_coupled(case: Path) -> bool:
    return (case / "constant" / "couplingProperties").is_file()


#: the divider OpenFOAM writes last in every field and dictionary file (ASCII and binary)
_END_DIVIDER = b"// " + b"*" * 73 + b" //"


def written_whole(path: Path) -> bool:
    """OpenFOAM finished writing ``path``: it ends with the closing divider (a job killed
    mid-write leaves a file cut anywhere, often far past its header). The case writes
    uncompressed; a compressed file (a user's controlDict) counts when it is not empty."""
    try:
        size = path.stat().st_size
        with path.open("rb") as f:
            f.seek(max(0, size - 200))
            tail = f.read()
    except OSError:
        return False
    if path.suffix == ".gz":
        return size > 0
    return tail.rstrip().endswith(_END_DIVIDER)


def _files(folder: Path) -> set[Path]:
    return {f.relative_to(folder) for f in folder.rglob("*") if f.is_file()}


def _complete(folder: Path, name: str) -> bool:
    """The time folder ``name`` holds every field of the initial one and every file of the
    time written before it (``uniform/`` too: the function objects' state comes last), and
    each was written to its end: a job killed while the solver wrote it leaves files out,
    empty, or cut short."""
    times = sorted(time_folders(folder).items(), key=lambda kv: kv[1])
    if not times:
        return False
    t = dict(times)[name]
    required = {f for f in _files(folder / times[0][0]) if len(f.parts) == 1}
    before = [n for n, tn in times if 0 < tn < t]
    if before:  # an earlier checkpoint is whole: the solver went on past it
        required |= _files(folder / before[-1])
    here = folder / name
    present = _files(here)
    return required <= present and all(written_whole(here / f) for f in present)


def _fluid_times(case: Path, n_procs: int) -> tuple[dict[str, float], list[Path]]:
    """(fluid time folders every rank holds, the folders they are in); CheckpointError
    when the checkpoint was written on another rank count."""
    procs = processor_dirs(case)
    if n_procs == 1:
        times = time_folders(case)
        if len(procs) > 1 and not any(t > 0 for t in times.values()):
            raise CheckpointError(f"{case}: the checkpoint is decomposed over {len(procs)} "
                                  f"ranks; hint: resume with --np {len(procs)}")
        return times, [case]
    if procs and len(procs) != n_procs:
        raise CheckpointError(f"{case}: the checkpoint is decomposed over {len(procs)} "
                              f"ranks, not {n_procs}; hint: resume with --np {len(procs)}")
    if not procs and latest_checkpoint(case, 1) is not None:
        raise CheckpointError(f"{case}: the checkpoint was written on 1 rank, not "
                              f"{n_procs}; hint: resume with --np 1")
    fluid = [time_folders(p) for p in procs]
    common = set(fluid[0]).intersection(*fluid[1:]) if fluid else set()
    return {n: fluid[0][n] for n in common}, procs


def _with_dem_partner(case: Path, times: dict[str, float]) -> dict[str, float]:
    """The times that have their LIGGGHTS restart (and Basset histories, when on)."""
    if not is_coupled(case):
        return times
    dem = dem_restarts(case)
    times = {n: t for n, t in times.items() if n in dem}
    basset = dem_restarts(case, BASSET_PREFIX)
    if basset:  # the Basset force is on: its histories belong to the checkpoint
        times = {n: t for n, t in times.items() if n in basset}
    return times


def latest_checkpoint(case: Path, n_procs: int) -> str | None:
    """The latest time (folder name) that can be continued on ``n_procs`` ranks, or None."""
    times, folders = _fluid_times(case, n_procs)
    times = {n: t for n, t in times.items()
             if t > 0 and all(_complete(f, n) for f in folders)}
    times = _with_dem_partner(case, times)
    return max(times, key=times.__getitem__) if times else None


def prune_after(case: Path, name: str) -> list[Path]:
    """Remove fluid folders and DEM restarts later than checkpoint ``name``: half-written."""
    t0 = float(name)
    removed = []
    for folder in [case, *processor_dirs(case)]:
        for n, t in time_folders(folder).items():
            if t > t0:
                shutil.rmtree(folder / n)
                removed.append(folder / n)
    for prefix in (RESTART_PREFIX, BASSET_PREFIX):
        for n, t in dem_restarts(case, prefix).items():
            if t > t0:
                (case / RESTART_DIR / (prefix + n)).unlink()
                removed.append(case / RESTART_DIR / (prefix + n))
    return removed


#: what a run writes beside the generated case (besides time folders and processor*/)
RUN_OUTPUTS = (RUN_FILE, DIVERGENCE_FILE, "postProcessing", POST_DIR, REPORT_DIR,
               INIT_DIR, STEADY_INIT_DIR, "DEM/post", "DEM/restart", FLOOR_FILE, FLOOR_DIR)


def results_present(case: Path) -> list[str]:
    """What an earlier run left in ``case`` (names for a message; empty: nothing)."""
    found = [n for n, t in sorted(time_folders(case).items(), key=lambda kv: kv[1]) if t > 0]
    found += [p.name for p in processor_dirs(case)]
    for name in RUN_OUTPUTS:
        p = case / name
        if p.is_file() or (p.is_dir() and any(p.iterdir())):
            found.append(name + ("/" if p.is_dir() else ""))
    return found


def delete_results(case: Path) -> None:
    """Everything :func:`results_present` names (``--overwrite``)."""
    clear_results(case)
    for name in RUN_OUTPUTS:
        p = case / name
        if p.is_dir():
            shutil.rmtree(p)
        else:
            p.unlink(missing_ok=True)


def clear_results(case: Path) -> None:
    """Before a fresh run: no earlier results may be mistaken for this run's."""
    for n, t in time_folders(case).items():
        if t > 0:
            shutil.rmtree(case / n)
    for p in processor_dirs(case):
        shutil.rmtree(p)
    for prefix in (RESTART_PREFIX, BASSET_PREFIX):
        for f in (case / RESTART_DIR).glob(prefix + "*"):
            f.unlink()
    (case / COUPLING_LOG).unlink(missing_ok=True)


#: the solver's logs of one row per step (time first): a resumed or forked run appends
LOGS = (COUPLING_LOG, Path("postProcessing") / "particleForces.dat")


def _rows_until(lines: list[str], t0: float) -> list[str]:
    """The header lines (``#``) and the rows of a log up to and including time ``t0``."""
    kept = []
    for line in lines:
        parts = line.split()
        if line.startswith("#"):
            kept.append(line)
        elif parts and _as_time(parts[0]) is not None and \
                float(parts[0]) <= t0 * (1 + 1e-12):
            kept.append(line)
    return kept


def _cut(path: Path, t0: float, to: Path | None = None) -> None:
    """``path``'s rows up to ``t0`` into ``to`` (default: ``path`` itself, rewritten only
    when something is cut)."""
    lines = path.read_text().splitlines()
    kept = _rows_until(lines, t0)
    if to is not None or len(kept) < len(lines):
        _write_lines(to or path, kept)


def _write_lines(path: Path, lines: list[str]) -> None:
    """Whole or not at all: a kill mid-write must not cut the history short."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("".join(line + "\n" for line in lines))
    tmp.replace(path)


def cut_logs_after(case: Path, name: str) -> None:
    """Before a resume from checkpoint ``name``: the logs keep their rows up to it (the
    solver appends from there), dropping what a stopped or killed segment wrote later.
    The function objects' files (``postProcessing/<function>/<start time>/*.dat``, the
    impeller torque) are cut the same way; the resumed run starts a folder of its own."""
    t0 = float(name)
    for log in LOGS:
        if (case / log).is_file():
            _cut(case / log, t0)
    for function in (case / "postProcessing").glob("*"):
        for start, t in time_folders(function).items():
            if t > t0 * (1 + 1e-12):
                shutil.rmtree(function / start)
                continue
            for f in (function / start).glob("*.dat"):
                _cut(f, t0)


def copy_logs_until(parent: Path, member: Path, name: str) -> None:
    """A fork's logs start as the parent's up to the fork time ``name``."""
    for log in LOGS:
        if (parent / log).is_file():
            _cut(parent / log, float(name), to=member / log)
