"""Sweep members grouped the way the thesis plots them (Figs. 7/16, 18, 19-21).

Members are told apart by their ``settings`` (dotted key -> value, docs/contracts.md); the
base member is the one with no settings (or the one named ``1C``, the thesis's base).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from stirtank_orchestrator.ert.experiment import DEFAULT_RPM, experiment_reference
from stirtank_orchestrator.indexes import relative_error
from stirtank_orchestrator.report.inputs import RunData

FORCE_KEYS = {
    "models.pressure_gradient": "pressure gradient",
    "models.virtual_mass": "virtual mass",
    "models.saffman": "Saffman lift",
    "models.magnus": "Magnus lift",
    "models.basset": "Basset",
}
PROPERTY_KEYS = {
    "particles.sliding_friction": "static friction μ_s (Fig. 19a)",
    "particles.rolling_friction": "rolling friction μ_r (Fig. 19b)",
    "particles.youngs_modulus": "Young's modulus Y, Pa (Fig. 20)",
    "particles.restitution": "restitution e (Fig. 21)",
}
RPM_KEY = "impeller.rpm"
#: numerical forms a member may take away from the base's, because the base's form
#: diverges in its state (the explicit virtual mass in packed cells: 2A, 2D, 2E,
#: physics/alternation.py) or because its change needs them (Magnus reads the spin,
#: which LIGGGHTS hands over only with the explicit drag, and that needs a shorter
#: interval: 2D). Such a member is compared with the base run on the same forms, a member
#: of the sweep itself, so the difference is its change's alone.
FORM_KEYS = ("models.virtual_mass_form", "models.implicit_particle_drag",
             "models.spin_coupling", "numerics.cfd_dt")


@dataclass(frozen=True)
class Point:
    member: str
    x: float
    si: float
    di: float
    si_std: float
    di_std: float


def _point(run: RunData, x: float) -> Point | None:
    if run.results is None:
        return None
    avg = run.results["average"]
    m, s = avg["mean_of_indexes"], avg["std_of_indexes"]
    return Point(run.name, x, m["SI"], m["DI"], s["SI"], s["DI"])


def base_member(members: Sequence[RunData]) -> RunData | None:
    named = next((m for m in members if m.name == "1C"), None)
    return named or next((m for m in members if not m.settings), None)


def rpm_series(members: Sequence[RunData]) -> list[Point]:
    """SI/DI against impeller speed of the members that differ from the base in RPM only
    (plus the base), sorted by RPM: other changes would mix effects as Fig. 16 does not."""
    pts = []
    for m in members:
        rpm = m.value(RPM_KEY)
        if rpm is None or not set(m.settings) <= {RPM_KEY}:
            continue
        p = _point(m, float(rpm))
        if p is not None:
            pts.append(p)
    return sorted(pts, key=lambda p: p.x)


@dataclass(frozen=True)
class ForceEffect:
    force: str
    member: str
    d_si: float  # with the force minus without it
    d_di: float
    d_error: float  # Eq. 67 error change (percentage points); negative = the force helps


def _eq67(si: float, di: float) -> float:
    exp = experiment_reference(DEFAULT_RPM)
    return relative_error(si, di, exp["SI"], exp["DI"])


def split_forms(settings: Mapping[str, object]) -> tuple[dict[str, object], dict[str, object]]:
    """(the member's own changes, its numerical forms): see ``FORM_KEYS``."""
    return ({k: v for k, v in settings.items() if k not in FORM_KEYS},
            {k: v for k, v in settings.items() if k in FORM_KEYS})


def force_inclusion(members: Sequence[RunData]) -> list[ForceEffect]:
    """Fig. 18: each member that switches exactly one force against the base (on the
    member's numerical forms: the base, or the member with only those forms changed)."""
    base = base_member(members)
    out = []
    for m in members:
        own, forms = split_forms(m.settings)
        if m is base or m.means is None or len(own) != 1:
            continue
        ref = next((r for r in members if dict(r.settings) == forms), None) if forms else base
        if ref is None or ref.means is None:
            continue
        b = ref.means
        (key, value), = own.items()
        if key not in FORCE_KEYS:
            continue
        on, off = (m.means, b) if bool(value) else (b, m.means)
        out.append(ForceEffect(FORCE_KEYS[key], m.name, on["SI"] - off["SI"],
                               on["DI"] - off["DI"],
                               _eq67(on["SI"], on["DI"]) - _eq67(off["SI"], off["DI"])))
    return out


def _label(settings: Mapping[str, object]) -> str:
    return ", ".join(f"{k.split('.')[-1]} {v}" for k, v in sorted(settings.items())) or "base"


def property_trends(members: Sequence[RunData]) -> dict[str, list[tuple[str, list[Point]]]]:
    """Figs. 19-21: per particle property, series of members that change only that
    property from a common set of other settings, anchored by the member that has exactly
    those other settings (the base for Fig. 19a, 3B for Figs. 19b-21). Series of one point
    are dropped."""
    out: dict[str, list[tuple[str, list[Point]]]] = {}
    for key in PROPERTY_KEYS:
        groups: dict[str, tuple[dict[str, object], list[Point]]] = {}
        for m in members:
            if key not in m.settings or m.settings[key] is None:
                continue
            p = _point(m, float(m.settings[key]))
            if p is not None:
                rest = {k: v for k, v in m.settings.items() if k != key}
                tag = json.dumps(rest, sort_keys=True, default=str)  # values may be lists
                groups.setdefault(tag, (rest, []))[1].append(p)
        series = []
        for rest, pts in groups.values():
            anchor = next((m for m in members if m.settings == rest), None)
            if anchor is not None and anchor.value(key) is not None:
                p = _point(anchor, float(anchor.value(key)))
                if p is not None:
                    pts.append(p)
            if len(pts) >= 2:
                series.append((_label(rest), sorted(pts, key=lambda p: (p.x, p.member))))
        if series:
            out[key] = series
    return out


def finite(x: float) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x)
