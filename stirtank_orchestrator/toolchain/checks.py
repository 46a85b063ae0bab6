"""What the coupled toolchain has, each check with the command that fixes what it lacks."""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

from stirtank_orchestrator.templates import REPO_ROOT

BUILD = REPO_ROOT / "build"
HEADERS = BUILD / "openfoam-src" / ".prepared"
SOLVER = BUILD / "bin" / "stirtankDemFoam"
#: the model library the solver links (found through its run path, ``bin/../lib``)
MODELS = BUILD / "lib" / "libstirtankDemModels.so"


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
        Check("model library libstirtankDemModels", MODELS.is_file(),
              str(MODELS) if MODELS.is_file() else "not built", "make solver"),
        Check("Slurm (sbatch)", shutil.which("sbatch") is not None,
              shutil.which("sbatch") or "missing (only for --backend slurm)",
              "apt-get install slurm-wlm munge"),
        slurm_answers(),
        offscreen_render(),
    ]


#: checks whose failure only costs an optional feature (exit status stays 0)
OPTIONAL = ("Slurm", "3-D renders")

#: seconds a probe may take before it counts as failed
PROBE_TIMEOUT_S = 60


def _probe(cmd: list[str], env: dict[str, str] | None = None) -> tuple[bool, str]:
    """(exit status 0, last line of its output) of a short command."""
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=PROBE_TIMEOUT_S,
                             check=False, env=env)
    except OSError as err:
        return False, str(err)
    except subprocess.TimeoutExpired:
        return False, f"no answer in {PROBE_TIMEOUT_S} s"
    ok = out.returncode == 0
    # a success speaks on stdout (VTK adds warnings on stderr); a failure on stderr
    lines = (out.stdout if ok else out.stderr + out.stdout).strip().splitlines()
    return ok, lines[-1] if lines else f"exit status {out.returncode}"


def slurm_answers() -> Check:
    """A controller that answers, not just an installed client: ``sbatch`` exists on many
    machines whose ``sinfo`` cannot reach any slurmctld."""
    name = "Slurm controller answers (sinfo)"
    if shutil.which("sinfo") is None:
        return Check(name, False, "sinfo missing (only for --backend slurm)",
                     "apt-get install slurm-wlm munge")
    ok, said = _probe(["sinfo", "-h", "-o", "%P %a %D"])
    return Check(name, ok, f"partitions: {said}" if ok else f"sinfo failed: {said}",
                 "start a one-node cluster: scripts/slurm_localhost.sh start && "
                 "eval \"$(scripts/slurm_localhost.sh env)\" (or ask the cluster's admin "
                 "for SLURM_CONF)")


_RENDER_PROBE = """
import sys, tempfile, pyvista as pv
with tempfile.TemporaryDirectory() as d:
    p = pv.Plotter(off_screen=True, window_size=(64, 64))
    p.add_mesh(pv.Sphere())
    img = p.screenshot(d + "/probe.png", return_img=True)
    p.close()
print(f"pyvista {pv.__version__}: drew {img.shape[1]}x{img.shape[0]} off-screen")
"""


def offscreen_render(python: tuple[str, ...] = ()) -> Check:
    """The report's 3-D views need VTK to draw without a display; try one tiny picture in
    a child process (a broken OpenGL can crash the interpreter). ``python``: the
    interpreter and its flags (default: this one)."""
    import os
    import sys

    python = python or (sys.executable,)
    name = "3-D renders off-screen (pyvista)"
    fix = ("pip install 'stirtank-orchestrator[viz]'; on a machine without a display VTK "
           "needs an off-screen OpenGL: apt-get install libosmesa6 libgl1 (or run under "
           "xvfb-run); the report then says why the 3-D views are missing")
    env = {"PYVISTA_OFF_SCREEN": "true", **os.environ}  # as the report's render child
    ok, said = _probe([*python, "-c", _RENDER_PROBE], env=env)
    return Check(name, ok, said if ok else f"cannot draw: {said}", fix)
