"""Checks that span sections: does the impeller fit, is the clearance in the liquid, does
the time-step ratio suit the solver. Each failure is an :class:`Issue` naming the key.

Why separate from the models: these rules read several sections at once, and collecting
all of them (rather than stopping at the first) lets a user fix a file in one pass.
"""

from __future__ import annotations

import math

from stirtank_orchestrator.case_model.derived import (
    Plan,
    blade_half_height,
    blade_tip_radius,
    plan,
)
from stirtank_orchestrator.case_model.errors import Issue
from stirtank_orchestrator.case_model.ert_rules import check_ert_layout
from stirtank_orchestrator.case_model.model import CaseSpec

#: the solver requires cfd_dt/dem_dt to be a whole number; the thesis keeps it in this range
DT_RATIO_RANGE = (10, 1000)
#: the largest solids volume fraction a stirred suspension can hold (loose random packing)
MAX_X_T = 0.55


def _whole_multiple(value: float, step: float) -> bool:
    n = round(value / step)
    return n >= 1 and abs(value - n * step) <= 1e-9 * max(value, step)


def geometry_issues(spec: CaseSpec) -> list[Issue]:
    t, b, imp, mrf = spec.tank, spec.baffles, spec.impeller, spec.mrf
    out: list[Issue] = []
    r = t.radius
    baffle_inner = r - b.wall_gap - b.width if b.count else r
    if b.count:
        if b.wall_gap + b.width >= r:
            # everything below is measured from the baffles' inner edge: judge it once
            # the baffles fit, or it only repeats this refusal in other keys' names
            return [Issue("baffles.width", b.width, "baffles reach the tank axis",
                          f"< T/2 - wall_gap = {r - b.wall_gap:.4g} m",
                          "thesis: W = T/12")]
        pitch = 2 * math.pi * max(baffle_inner, 1e-12) / b.count
        if b.thickness >= pitch:
            out.append(Issue("baffles.thickness", b.thickness, "baffles overlap each other",
                             f"< {pitch:.4g} m for {b.count} baffles", "thesis: T/84"))
    if imp is None or mrf is None:
        return out
    # the tip radius and the blades' height follow from the blade's width and thickness:
    # a wrong one would otherwise be reported as a wrong diameter or clearance
    if imp.blade_width > 0.5 * imp.diameter:
        return out + [Issue("impeller.blade_width", imp.blade_width,
                            "blade width (chord) out of proportion to the impeller",
                            f"<= D/2 = {0.5 * imp.diameter:.4g} m", "usual: D/5")]
    if imp.blade_thickness >= imp.blade_width:
        return out + [Issue("impeller.blade_thickness", imp.blade_thickness,
                            "blade thicker than it is wide",
                            f"< blade_width = {imp.blade_width:g} m", "a few mm")]
    tip = blade_tip_radius(imp)
    if imp.diameter >= t.diameter:
        out.append(Issue("impeller.diameter", imp.diameter, "impeller wider than the tank",
                         f"< T = {t.diameter:g} m", "thesis: D = T/2.4"))
    elif tip >= baffle_inner:
        out.append(Issue("impeller.diameter", imp.diameter,
                         "blades overlap the baffles (or touch the wall)",
                         f"blade tip radius {tip:.4g} m < {baffle_inner:.4g} m",
                         "reduce D or the baffle width"))
    if not imp.shaft_diameter < imp.hub_diameter < imp.diameter:
        out.append(Issue("impeller.hub_diameter", imp.hub_diameter,
                         "hub must be wider than the shaft and narrower than the impeller",
                         f"({imp.shaft_diameter:g}, {imp.diameter:g}) m", "about D/5"))
    half = max(blade_half_height(imp), 0.5 * imp.hub_height)
    if not half < imp.clearance < t.liquid_height - half:
        out.append(Issue("impeller.clearance", imp.clearance,
                         "impeller outside the liquid (or touching the bottom)",
                         f"({half:.4g}, {t.liquid_height - half:.4g}) m", "thesis: C = T/4"))
    if out:
        return out  # the MRF zone is judged against a sane impeller only
    if not tip < mrf.radius < baffle_inner:
        out.append(Issue("mrf.radius", mrf.radius,
                         "MRF zone must enclose the blades and stay clear of the baffles",
                         f"({tip:.4g}, {baffle_inner:.4g}) m",
                         "midway between the blade tips and the baffles"))
    lo, hi = imp.clearance - 0.5 * mrf.height, imp.clearance + 0.5 * mrf.height
    if not half < 0.5 * mrf.height:
        out.append(Issue("mrf.height", mrf.height, "MRF zone lower than the impeller",
                         f"> {2 * half:.4g} m", "cover the blades with a margin"))
    elif lo <= 0 or hi >= t.liquid_height:
        out.append(Issue("mrf.height", mrf.height, "MRF zone leaves the liquid",
                         f"< {2 * min(imp.clearance, t.liquid_height - imp.clearance):.4g} m",
                         "reduce mrf.height"))
    return out


def _step_issues(spec: CaseSpec, pl: Plan) -> list[Issue]:
    """The DEM step against the CFD step and the Rayleigh step."""
    n = spec.numerics
    out: list[Issue] = []
    lo, hi = DT_RATIO_RANGE
    ratio = pl.dem_steps_per_cfd
    key = "numerics.dem_dt" if n.dem_dt else "numerics.dem_dt_rayleigh_fraction"
    whole = abs(ratio - round(ratio)) <= 1e-6 * ratio
    if not whole or not lo <= round(ratio) <= hi:
        what = ("is not a whole number of DEM steps" if not whole
                else "DEM steps per CFD step, outside the range the coupling is made for")
        out.append(Issue("numerics.cfd_dt", n.cfd_dt,
                         f"cfd_dt / dem_dt = {ratio:.6g} {what}",
                         f"cfd_dt / dem_dt a whole number in [{lo}, {hi}], i.e. cfd_dt in "
                         f"[{lo * pl.dem_dt:.3g}, {hi * pl.dem_dt:.3g}] s at dem_dt = "
                         f"{pl.dem_dt:.3g} s",
                         f"thesis: 1e-3 / 2e-5 = 50; change {key} or cfd_dt"))
    if pl.rayleigh_fraction > 1.0:
        out.append(Issue(key, n.dem_dt or n.dem_dt_rayleigh_fraction,
                         f"DEM step is {pl.rayleigh_fraction:.2f} x the Rayleigh step "
                         f"{pl.rayleigh_dt:.3g} s: contacts will blow up",
                         "<= 1 Rayleigh step", "0.1-0.4 of the Rayleigh step"))
    return out


def _interval_issues(spec: CaseSpec, pl: Plan) -> list[Issue]:
    """Write, end and dump times on whole CFD steps; one of buoyancy and pressure gradient."""
    n, s = spec.numerics, spec.schedule
    out: list[Issue] = []
    for name, value in (("numerics.write_interval", n.write_interval),
                        ("schedule.end_time", s.end_time)):
        if not _whole_multiple(value, n.cfd_dt):
            out.append(Issue(name, value, "not a whole number of CFD steps",
                             f"a multiple of cfd_dt = {n.cfd_dt:g} s", ""))
    if pl.dem_dt > 0 and not _whole_multiple(n.dump_interval, n.cfd_dt):
        out.append(Issue("numerics.dump_interval", n.dump_interval,
                         "not a whole number of CFD steps",
                         f"a multiple of cfd_dt = {n.cfd_dt:g} s", ""))
    if spec.models.buoyancy and spec.models.pressure_gradient:
        out.append(Issue("models.buoyancy", True, "buoyancy and pressure_gradient exclude "
                         "each other (the pressure gradient holds the buoyancy)",
                         "one of them", "keep pressure_gradient"))
    return out


def _insertion_issues(spec: CaseSpec) -> list[Issue]:
    """The insertion band's window and depth (when the beads enter through it)."""
    s, p = spec.schedule, spec.particles
    out: list[Issue] = []
    if s.all_in_at_start:
        return out
    if s.insertion_start >= s.end_time:
        out.append(Issue("schedule.insertion_start", s.insertion_start,
                         "particles would start entering after the run ends",
                         f"< end_time = {s.end_time:g} s",
                         "lower insertion_start or raise end_time"))
    elif s.insertion_start + s.insertion_duration > s.end_time:
        out.append(Issue("schedule.insertion_duration", s.insertion_duration,
                         "insertion window ends after the run",
                         f"<= end_time - insertion_start = "
                         f"{s.end_time - s.insertion_start:g} s", "lengthen end_time"))
    top = spec.tank.liquid_height
    floor = (spec.impeller.clearance + 0.5 * spec.mrf.height) if spec.mrf and spec.impeller \
        else 0.0
    if not 2 * p.diameter < s.insertion_depth < top - floor:
        out.append(Issue("schedule.insertion_depth", s.insertion_depth,
                         "insertion band must hold a particle and stay above the impeller",
                         f"({2 * p.diameter:g}, {top - floor:.4g}) m", "a few cm"))
    return out


def numerics_issues(spec: CaseSpec) -> list[Issue]:
    pl = plan(spec)
    out = _step_issues(spec, pl) + _interval_issues(spec, pl)
    if not pl.coupled:
        return out
    out += _insertion_issues(spec)
    if pl.x_t >= MAX_X_T:
        out.append(_charge_issue(spec, pl.x_t, pl.liquid_volume))
    return out


def _charge_issue(spec: CaseSpec, x_t: float, v_liq: float) -> Issue:
    """The X_t limit in the terms of the key the user set (weight, volume or count)."""
    p, rho_f = spec.particles, spec.fluid.density
    what = f"solids volume / liquid volume X_t = {x_t:.3g}, too much to suspend"
    if p.count is not None:
        most = int(MAX_X_T * v_liq / (math.pi * p.diameter**3 / 6.0))
        return Issue("particles.count", p.count, what, f"< {most} (X_t < {MAX_X_T})",
                     "thesis: 62,904 beads")
    if p.volume_fraction is not None:
        return Issue("particles.volume_fraction", p.volume_fraction, what,
                     f"< {MAX_X_T}", "thesis: 0.0216")
    most_w = MAX_X_T * p.density / (rho_f + MAX_X_T * p.density)
    return Issue("particles.weight_fraction", p.weight_fraction, what,
                 f"< {most_w:.3g} (X_t < {MAX_X_T} at these densities)",
                 "thesis: 0.05 (5 wt%)")


def ert_issues(spec: CaseSpec) -> list[Issue]:
    """The ERT layout must be one ``stirtank post`` accepts (the rule ``ErtLayout`` applies)."""
    e = spec.ert
    try:
        check_ert_layout(tank_radius=spec.tank.radius, liquid_height=spec.tank.liquid_height,
                         plane_heights=tuple(sorted(e.planes)), slab_thickness=e.slab_thickness,
                         n_rings=e.rings, ring_spacing=e.ring_spacing)
    except ValueError as err:
        return [Issue("ert.planes", list(e.planes), str(err), "inside the liquid, "
                      "strictly increasing, slabs not overlapping", "thesis: 0.045 m apart")]
    return []


def cross_issues(spec: CaseSpec) -> list[Issue]:
    """Every cross-section problem; geometry first (numerics assume a sane geometry)."""
    geo = geometry_issues(spec)
    return geo + ert_issues(spec) + ([] if geo else numerics_issues(spec))
