"""Pre-flight checks of a case before any process starts (``stirtank check``).

Why separate from validation: the case file may be valid TOML and physically sane, yet
ask for a model the solver does not have yet, or need a tool that is not installed.
Those are refused here, with the same key-path format, before minutes of meshing.
"""

from __future__ import annotations

import shutil

from stirtank_orchestrator.runner.local import ToolError, solver_path
from stirtank_orchestrator.spec import CaseSpec, Issue, plan

#: spec key -> solver model that does not exist yet (a later issue adds them)
NOT_IMPLEMENTED = {
    "models.virtual_mass": "virtualMass",
    "models.saffman": "Saffman",
    "models.magnus": "Magnus",
    "models.basset": "Basset",
}
#: thesis Eq. 25: fluid cells should be larger than this many particle diameters
MESH_RULE = 5.0


def preflight(spec: CaseSpec, need_solver: bool = True) -> tuple[list[Issue], list[str]]:
    """(refusals, warnings) for ``spec``."""
    issues: list[Issue] = []
    warnings: list[str] = []
    for key, model in NOT_IMPLEMENTED.items():
        section, name = key.split(".")
        if getattr(getattr(spec, section), name):
            issues.append(Issue(key, True, f"force model {model} is not implemented yet",
                                "false", "switch it off; a later issue adds it"))
    if spec.numerics.mesher == "snappy":
        issues.append(Issue("numerics.mesher", "snappy", "the snappyHexMesh path is not "
                            "implemented yet", "'gmsh'", "use mesher = 'gmsh'"))
    tools = ["gmshToFoam", "checkMesh", "decomposePar", "mpirun"]
    if spec.schedule.initial_flow == "steady":
        tools.append("simpleFoam")
    for tool in tools:
        if shutil.which(tool) is None:
            issues.append(Issue("<toolchain>", tool, "not found on PATH", "",
                                "run `make toolchain`"))
    if need_solver:
        try:
            solver_path()
        except ToolError as err:
            issues.append(Issue("<toolchain>", "stirtankDemFoam", str(err), "", "make solver"))
    pl = plan(spec)
    if pl.coupled:
        from stirtank_orchestrator.mesh.gmsh_tet import bulk_size

        ratio = bulk_size(spec) / spec.particles.diameter
        if ratio < MESH_RULE:
            warnings.append(f"bulk cell size / d_p = {ratio:.2g} < {MESH_RULE} (thesis Eq. 25):"
                            " void fractions may fall below the bound; coarsen or smooth")
    return issues, warnings
