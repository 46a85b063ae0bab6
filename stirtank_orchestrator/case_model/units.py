"""Quantities in the case file: a bare number is SI; a string may carry a unit ("251 mm").

Why: people copy sizes from drawings in millimetres and speeds in RPM. Accepting the unit
explicitly, and refusing one of the wrong kind ("5 kg" for a diameter), is safer than
guessing from the magnitude.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Annotated

from pydantic import BeforeValidator

#: unit name -> (dimension, factor to SI)
UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0),
    "cm": ("length", 1e-2),
    "mm": ("length", 1e-3),
    "um": ("length", 1e-6),
    "in": ("length", 0.0254),
    "s": ("time", 1.0),
    "ms": ("time", 1e-3),
    "us": ("time", 1e-6),
    "kg/m3": ("density", 1.0),
    "g/cm3": ("density", 1e3),
    "Pa s": ("viscosity", 1.0),
    "Pa.s": ("viscosity", 1.0),
    "mPa s": ("viscosity", 1e-3),
    "mPa.s": ("viscosity", 1e-3),
    "cP": ("viscosity", 1e-3),
    "Pa": ("pressure", 1.0),
    "kPa": ("pressure", 1e3),
    "MPa": ("pressure", 1e6),
    "GPa": ("pressure", 1e9),
    "kg": ("mass", 1.0),
    "g": ("mass", 1e-3),
    "deg": ("angle", 1.0),
    "rpm": ("speed", 1.0),
    "1/min": ("speed", 1.0),
    "rad/s": ("speed", 60.0 / (2.0 * math.pi)),
    "1/s": ("speed", 60.0),
    "m/s": ("velocity", 1.0),
    "cm/s": ("velocity", 1e-2),
    "mm/s": ("velocity", 1e-3),
}

#: the unit a bare number is read in, per dimension (SI, except angles and speeds)
BASE_UNIT = {
    "length": "m", "time": "s", "density": "kg/m3", "viscosity": "Pa s",
    "pressure": "Pa", "angle": "deg", "speed": "rpm",
    "velocity": "m/s",
}

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def parse_quantity(value: object, dimension: str) -> float:
    """A number in the base unit of ``dimension``; strings may name a unit of that kind."""
    if isinstance(value, bool):
        raise ValueError(f"expected a number in {BASE_UNIT[dimension]}, got a boolean")
    if isinstance(value, (int, float)):
        return float(value)
    if not isinstance(value, str):
        raise ValueError(f"expected a number in {BASE_UNIT[dimension]} or a string like "
                         f"'1.5 {BASE_UNIT[dimension]}'")
    match = _QUANTITY.match(value)
    if not match:
        raise ValueError(f"{value!r} is not a number with a unit (e.g. '1.5 "
                         f"{BASE_UNIT[dimension]}')")
    number, unit = float(match.group(1)), match.group(2) or BASE_UNIT[dimension]
    if unit not in UNITS:
        known = sorted(u for u, (d, _) in UNITS.items() if d == dimension)
        raise ValueError(f"unknown unit {unit!r} for a {dimension}; use one of {known}")
    dim, factor = UNITS[unit]
    if dim != dimension:
        known = sorted(u for u, (d, _) in UNITS.items() if d == dimension)
        raise ValueError(f"wrong unit: {unit!r} is a {dim}, this key is a {dimension} "
                         f"(use one of {known})")
    return number * factor


def _quantity(dimension: str) -> Callable[[object], float]:
    def convert(value: object) -> float:
        return parse_quantity(value, dimension)

    return convert


Length = Annotated[float, BeforeValidator(_quantity("length"))]
Time = Annotated[float, BeforeValidator(_quantity("time"))]
Density = Annotated[float, BeforeValidator(_quantity("density"))]
Viscosity = Annotated[float, BeforeValidator(_quantity("viscosity"))]
Pressure = Annotated[float, BeforeValidator(_quantity("pressure"))]
Angle = Annotated[float, BeforeValidator(_quantity("angle"))]
Speed = Annotated[float, BeforeValidator(_quantity("speed"))]
Velocity = Annotated[float, BeforeValidator(_quantity("velocity"))]
