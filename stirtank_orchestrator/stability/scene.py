"""The stability scene: the thesis stirred tank scaled down, from the case generator.

Why scaled, not a box: the instabilities the thesis met (fine mesh, stiff contacts, low
friction) live in the tank with its rotating impeller, baffles and MRF zone; shrinking every
length by one factor keeps that geometry, and a few hundred cells and particles run in
seconds on two cores.
"""

from __future__ import annotations

from typing import Any

from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.case_model.io import validate

#: every length of the thesis tank is multiplied by this
SCALE = 0.4
#: the lengths the scale applies to, by section
_LENGTHS = {
    "tank": ("diameter", "liquid_height"),
    "baffles": ("width", "thickness", "wall_gap"),
    "impeller": ("diameter", "clearance", "blade_width", "blade_thickness", "hub_diameter",
                 "hub_height", "shaft_diameter"),
    "mrf": ("radius", "height"),
}
#: bulk cell size of the base scene [m]; with 2 mm beads: cell / d_p = 6
BASE_CELL = 0.012
BASE = {
    "name": "stability",
    "particles": {"count": 60, "diameter": 0.002},
    "models": {"drag": "SyamlalOBrien", "turbulence": "laminar", "void_fraction": "divided"},
    "schedule": {"initial_flow": "none", "insertion_start": 0.0, "insertion_duration": 0.004,
                 "insertion_depth": 0.02, "end_time": 0.02},
    "numerics": {"dem_dt": 2.0e-5, "cfd_dt": 2.0e-4, "mesh_size": BASE_CELL,
                 "write_interval": 0.02, "dump_interval": 0.004, "max_courant": 5.0},
    "ert": {"planes": [0.02, 0.04, 0.06, 0.08], "slab_thickness": 0.01},
}


def _scaled_geometry() -> dict[str, dict[str, float]]:
    default = CaseSpec()
    out: dict[str, dict[str, float]] = {}
    for section, names in _LENGTHS.items():
        model = getattr(default, section)
        out[section] = {n: SCALE * getattr(model, n) for n in names}
    return out


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def scene_data(overrides: dict[str, Any]) -> dict[str, Any]:
    """Case data of the scaled tank with ``overrides`` (by section) on top."""
    return _merge(_merge(_scaled_geometry(), BASE), overrides)


def scene_spec(name: str, overrides: dict[str, Any], base: str | None = None) -> CaseSpec:
    """The validated case of one matrix entry (a refused value raises SpecError);
    ``base``: a preset the overrides go on instead of the scaled tank."""
    if base is not None:
        from stirtank_orchestrator.case_model.presets import preset_data

        data = _merge(preset_data(base), {"name": name, **overrides})
    else:
        data = scene_data({"name": name, **overrides})
    return validate(data, source=f"stability case {name}")
