"""ERT-style post-processing: planes, rings, readers, virtual ERT instrument, experiments.

Start at :func:`ring_concentrations` (X[P, R] of one particle frame) and
:func:`stirtank_orchestrator.indexes.mixing_indexes`; ``stirtank post DIR`` does it all.
"""

from stirtank_orchestrator.ert.layout import ErtLayout
from stirtank_orchestrator.ert.maxwell import conductivity_from_fraction, fraction_from_conductivity
from stirtank_orchestrator.ert.rings import (
    ring_concentrations,
    ring_concentrations_from_field,
    ring_particle_volumes,
    true_solid_fraction,
)

__all__ = [
    "ErtLayout",
    "conductivity_from_fraction",
    "fraction_from_conductivity",
    "ring_concentrations",
    "ring_concentrations_from_field",
    "ring_particle_volumes",
    "true_solid_fraction",
]
