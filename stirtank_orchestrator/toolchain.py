"""``stirtank doctor``: what the coupled toolchain has, and the command that fixes what it lacks."""

from __future__ import annotations

import json
import shutil
import subprocess
from dataclasses import asdict, dataclass
from pathlib import Path

import click

from stirtank_orchestrator.templates import REPO_ROOT

BUILD = REPO_ROOT / "build"
HEADERS = BUILD / "openfoam-src" / ".prepared"
SOLVER = BUILD / "bin" / "stirtankDemFoam"


@dataclass(frozen=True)
class Check:
    name: str
    ok: bool
    found: str
    fix: str


def _version(cmd: list[str]) -> str:
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=20, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return ""
    return (out.stdout + out.stderr).strip().splitlines()[0] if (out.stdout + out.stderr) else ""


def _dpkg(pkg: str) -> str:
    return _version(["dpkg-query", "-W", "-f=${Version}", pkg])


def checks() -> list[Check]:
    foam = _dpkg("openfoam")
    lig = _dpkg("liggghts")
    mpi = shutil.which("mpirun")
    return [
        Check("OpenFOAM (Debian openfoam)", foam.startswith("1912"), foam or "missing",
              "make toolchain"),
        Check("OpenFOAM v1912 headers prepared", HEADERS.is_file(),
              str(HEADERS.parent) if HEADERS.is_file() else "missing", "make toolchain"),
        Check("LIGGGHTS library (libliggghts-dev)",
              Path("/usr/include/liggghts/library_cfd_coupling.h").is_file(), lig or "missing",
              "make toolchain"),
        Check("Open MPI", mpi is not None, _version(["mpirun", "--version"]) if mpi else "missing",
              "make toolchain"),
        Check("gmsh", shutil.which("gmsh") is not None, shutil.which("gmsh") or "missing",
              "make toolchain"),
        Check("coupled solver stirtankDemFoam", SOLVER.is_file(),
              str(SOLVER) if SOLVER.is_file() else "not built", "make solver"),
        Check("Slurm (sbatch)", shutil.which("sbatch") is not None,
              shutil.which("sbatch") or "missing (only for --backend slurm)",
              "apt-get install slurm-wlm munge"),
    ]


@click.command("doctor")
@click.option("--json", "as_json", is_flag=True, help="Print the checks as JSON.")
def doctor_command(as_json: bool) -> None:
    """Report the toolchain: OpenFOAM, headers, LIGGGHTS, MPI, the solver, Slurm.

    Exit status: 0 everything a coupled run needs is there (Slurm is optional), 1 a gap.

    Example: stirtank doctor
    """
    found = checks()
    if as_json:
        click.echo(json.dumps([asdict(c) for c in found], indent=2))
    else:
        for c in found:
            mark = "ok " if c.ok else "MISSING"
            line = f"[{mark}] {c.name}: {c.found}"
            click.echo(line if c.ok else f"{line}\n          fix: {c.fix}")
    needed = [c for c in found if not c.name.startswith("Slurm")]
    raise SystemExit(0 if all(c.ok for c in needed) else 1)
