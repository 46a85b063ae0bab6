"""The local backend: members run side by side, as many as the cores allow.

Why threads around subprocesses: each member is its own ``sweep.member`` process (and
MPI job); the pool only decides how many run at once (cores // ranks per member).
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path


def pool_size(n_procs: int, cores: int | None = None) -> int:
    """Members at once: the machine's cores divided by the ranks of one member, >= 1."""
    cores = cores if cores is not None else (len(os.sched_getaffinity(0))
                                             if hasattr(os, "sched_getaffinity")
                                             else os.cpu_count() or 1)
    return max(1, cores // max(1, n_procs))


def _run_one(sweep: Path, name: str, n_procs: int) -> int:
    argv = [sys.executable, "-m", "stirtank_orchestrator.sweep.member", str(sweep), name,
            "--np", str(n_procs)]
    return subprocess.run(argv, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                          stderr=subprocess.STDOUT, check=False).returncode


def run_local(sweep: Path, names: list[str], n_procs: int,
              echo: Callable[[str], None] = print, workers: int | None = None
              ) -> dict[str, int]:
    """Run ``names`` to the end; returns each member's exit status."""
    workers = workers or pool_size(n_procs)
    echo(f"local: {len(names)} member(s), {workers} at a time, {n_procs} rank(s) each")
    results: dict[str, int] = {}
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(_run_one, sweep, n, n_procs): n for n in names}
        for i, future in enumerate(as_completed(futures), 1):
            name = futures[future]
            results[name] = future.result()
            echo(f"  [{i}/{len(names)}] {name}: "
                 f"{'done' if results[name] == 0 else f'exit {results[name]}'}")
    return results
