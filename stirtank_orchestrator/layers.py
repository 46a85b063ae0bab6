"""The package's layers: which subpackage (or top-level module) may import which.

A unit may import only units of a layer below its own: never one of its own layer, never
one above. So the case model cannot come to depend on the post-processing that reads it,
the meshers on the case writer that calls them, and no two units import each other.
Imports inside a unit are free, but no chain of modules may lead back to where it starts.
``tests/test_import_layers.py`` holds the package to this (top-level and function-level
imports alike). A new subpackage or module goes into the lowest layer that sits above
everything it imports; an import that needs a unit of its own layer or above means the
code imported belongs lower.
"""

from __future__ import annotations

#: lowest first; a unit is a subpackage (``case_model``) or a top-level module (``contracts``),
#: ``__init__`` being the package's own (the version)
LAYERS: tuple[tuple[str, ...], ...] = (
    # file names, exit statuses, template rendering, the version, this list: import nothing
    # of the package
    ("__init__", "contracts", "exit_status", "layers", "templates"),
    # the case model and plan, physical laws, mixing indexes: numbers, no files
    ("case_model", "physics", "indexes"),
    # what turns numbers into files and processes: tank geometry, OpenFOAM and LIGGGHTS
    # writers, process launching, the numerical limits, the toolchain doctor
    ("geometry", "openfoam", "liggghts", "runner", "numerical_limits", "toolchain"),
    # meshes; ERT post-processing (reads what a run wrote)
    ("mesh", "ert"),
    # one case written: its OpenFOAM and LIGGGHTS files, the mesh call, the pre-flight,
    # its run record, scratch runs from a checkpoint; the verification scenes
    ("case", "verify"),
    # the liquid flow before the beads (spin-up, steady start, reuse, impeller numbers,
    # time average); what a run costs (the estimate and the measured floor)
    ("flow", "cost"),
    # one case run from files to results (flow, coupled run, resume) and its commands
    ("launch",),
    # many cases and what is made of them: the stability matrix, sweeps, reports, export
    ("stability", "sweep", "report", "export"),
    # the benchmark (runs cases and scenes; reads sweeps the way the report does); the
    # thesis tank's numerical studies (built on the stability matrix's scenes)
    ("bench", "studies"),
    # the ``stirtank`` command
    ("cli",),
)


def layer_of(unit: str) -> int | None:
    """The index of ``unit``'s layer in :data:`LAYERS` (0 the lowest); None if unlisted."""
    return next((i for i, units in enumerate(LAYERS) if unit in units), None)
