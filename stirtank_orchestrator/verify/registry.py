"""The verification scenes by name, as ``stirtank verify <scene>`` knows them."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.verify import (
    basset,
    fluidized_bed,
    hindered_settling,
    magnus,
    momentum_balance,
    saffman,
    settling,
    single_phase_mrf,
    virtual_mass,
)
from stirtank_orchestrator.verify.common import SceneParameters, SceneResult

Scene = Callable[[SceneParameters, Path | None], SceneResult]

SCENES: dict[str, tuple[Scene, SceneParameters, str]] = {
    "settling": (settling.run, settling.DEFAULTS,
                 "one particle settling in a closed column vs the drag law's ODE (1 %)"),
    "fluidized-bed": (fluidized_bed.run, fluidized_bed.DEFAULTS,
                      "bed pressure drop vs buoyant weight, Ergun below U_mf (2 %)"),
    "hindered-settling": (hindered_settling.run, hindered_settling.DEFAULTS,
                          "uniform suspension at eps 0.9 / 0.8 vs Richardson-Zaki (5 %)"),
    "single-phase-mrf": (single_phase_mrf.run, single_phase_mrf.DEFAULTS,
                         "no particles: the solver vs Debian's pimpleFoam with MRF (1e-4)"),
    "basset": (basset.run, basset.DEFAULTS,
               "window + tail Basset force vs the full history integral, ramp and sine (1 %)"),
    "saffman": (saffman.run, saffman.DEFAULTS,
                "Saffman lift on a frozen particle in linear shear vs Eq. 23 (1e-6)"),
    "magnus": (magnus.run, magnus.DEFAULTS,
               "Magnus thesis form vs own-spin form, spin torque, in shear (1e-6)"),
    "virtual-mass": (virtual_mass.run, virtual_mass.DEFAULTS,
                     "bead released in a uniformly accelerating fluid vs the ODE (2 %)"),
    "momentum-balance": (momentum_balance.run, momentum_balance.DEFAULTS,
                         "every force on: particle sum = - fluid source, model A and B "
                         "(1e-9)"),
}


def run_scene(name: str, overrides: dict[str, str], keep: Path | None = None) -> SceneResult:
    try:
        scene, defaults, _ = SCENES[name]
    except KeyError:
        raise BadInput(f"unknown scene {name!r}; valid: {sorted(SCENES)}") from None
    return scene(defaults.with_overrides(overrides), keep)
