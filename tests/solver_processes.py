"""The solver processes a test's case runs, read from /proc (Linux): which are still alive
after a stop, and which pid is which MPI rank (tests/ is on the path)."""

from __future__ import annotations

from pathlib import Path


def solver_processes(app: str, under: Path) -> dict[int, int | None]:
    """pid -> Open MPI rank (None outside mpirun) of each running ``app`` whose working
    folder is ``under`` or inside it."""
    found: dict[int, int | None] = {}
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            if app.encode() not in (proc / "cmdline").read_bytes() or \
                    not (proc / "cwd").resolve().is_relative_to(under.resolve()):
                continue
            env = (proc / "environ").read_bytes().split(b"\0")
        except OSError:
            continue
        found[int(proc.name)] = next(
            (int(e.split(b"=")[1]) for e in env if e.startswith(b"OMPI_COMM_WORLD_RANK=")),
            None)
    return found
