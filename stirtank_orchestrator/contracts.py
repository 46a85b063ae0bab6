"""The names of the files a case folder and a sweep folder hold, and what each one means.

Why one module: the case writer, ``stirtank run``, ``stirtank post``, the sweeps, the report
and the benchmark exchange these files; each piece once spelled the names itself, so a
renamed file would have been found by some and missed by others. Every name lives here,
once; docs/contracts.md describes the contents. Paths are POSIX strings relative to the
folder they belong to (``case / RESULTS_FILE``). This is the lowest layer of the package:
it imports nothing from it.
"""

from __future__ import annotations

# A case folder (``stirtank init`` / ``check`` / ``mesh`` / ``run`` / ``post``) -------------

#: the user's case file (TOML), read through ``stirtank_orchestrator.case_model.load`` only
CASE_FILE = "case.toml"
#: what ``stirtank run`` did: status, times reached, wall time, cost (written at every stop)
RUN_FILE = "run.json"
#: the derived numbers the case was written with (``case_model.plan``) plus the mesh's cells
PLAN_FILE = "plan.json"
#: the solver's own diagnosis when its stability checks stopped it (exit status 3)
DIVERGENCE_FILE = "divergence.json"
#: the floor under the run's cost: LIGGGHTS alone and the fluid alone per coupling step
#: (``stirtank bench floor``)
FLOOR_FILE = "floor.json"
#: where that measurement runs LIGGGHTS alone (links to the case's meshes and checkpoint)
FLOOR_DIR = "floor"

#: where the liquid flow before the beads is developed (the spin-up, or the steady solve):
#: its own OpenFOAM case on the case's mesh, whose last fields become the case's 0/
INIT_DIR = "initial-flow"
#: ``initial_flow = "steady-transient"``: the steady solve that starts that spin-up
STEADY_INIT_DIR = "initial-flow-steady"

#: the case writer's own folder inside a case (nothing in it is the user's)
CASE_STATE_DIR = ".stirtank"
#: the mesher's record of the mesh (mesher, cells, checkMesh) the case was written with
MESH_FILE = f"{CASE_STATE_DIR}/mesh.json"
#: the writer's state: case and mesh keys, the files it wrote (removed when no longer made)
STATE_FILE = f"{CASE_STATE_DIR}/state.json"
#: the validated case the folder was written from, to name what changed since (``--resume``)
WRITTEN_SPEC_FILE = f"{CASE_STATE_DIR}/spec.json"
#: the run lock: one ``stirtank run`` per case at a time
LOCK_FILE = f"{CASE_STATE_DIR}/run.lock"

#: what ``stirtank post`` writes
POST_DIR = "post"
#: the post-processing results (HDF5): frames, indexes, steady window, averages, provenance
RESULTS_FILE = f"{POST_DIR}/results.h5"
#: the same results in a few lines of text
SUMMARY_FILE = f"{POST_DIR}/summary.txt"
#: where ``stirtank report`` writes report.html and its pictures unless told otherwise
REPORT_DIR = "report"

# A sweep folder (``stirtank sweep FILE``) ----------------------------------------------------

#: the sweep's manifest: name, base case, reference, members and their settings
SWEEP_FILE = "sweep.json"
#: the members' case folders: ``members/<name>/``, each a case folder as above
MEMBERS_DIR = "members"
#: the members' markers: ``state/<name>.json`` (pending, queued, running, complete, ...)
MARKERS_DIR = "state"
