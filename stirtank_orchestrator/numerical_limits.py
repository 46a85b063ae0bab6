"""The one pre-flight: refuse a set-up that cannot hold before anything is written or run.

Used by ``stirtank check``/``run`` (through ``case.preflight``, keys are TOML key paths)
and by the verification scenes (``check``, keys are their ``--set`` names). Both describe
their set-up as a :class:`Setup`; :func:`judge` applies the same limits to either.

Limits (thesis §4.2, Eq. 7, Eq. 25):
- dt_dem <= 0.5 of the Rayleigh step (the thesis ran 2e-5 s, 23 % of it for 2 mm glass at
  10 MPa; the 37 % the thesis quotes uses a different Rayleigh formula);
- a particle-particle Hertz contact at the collision speed spans >= 10 DEM steps. The
  collision speed is the relative speed of neighbouring particles: their settling slip
  u_t plus the turbulent velocity difference across one diameter, (eps d_p)^(1/3), with
  eps the impeller-region dissipation (see ``physics.stability.collision_speed``). It is
  not the impeller tip speed: particles ride with the liquid, and only the few that meet
  a blade edge see the tip speed; those contacts are reported (``blade_contact_steps``)
  and warned about below 5 steps, not refused;
- cell size / d_p: warn below 5 (Eq. 25); refuse below 3 with the centre void fraction and
  below 1.5 with the divided one, unless smoothing over >= 1 diameter is on. (Inserted
  particles used to need >= 6: their volume entered continuity's d(eps)/dt in one step;
  the solver now leaves insertions out of d(eps)/dt, tests/test_insertion_batch.py);
- Young's modulus: LIGGGHTS 3.8 guards 5 MPa - 1 GPa against unit mistakes; the scripts
  write its ``soft_particles``/``hard_particles`` override outside that range, and the
  pre-flight judges what softness really costs: the Hertz overlap at the collision speed
  must stay <= 10 % of d_p (so the void fraction and the contact law keep their meaning);
- restitution > 0.05 with the Hertz contact: LIGGGHTS 3.8 stops at or below it, with no
  override; the linear ``hooke/stiffness`` contact takes any e (``physics.contact``);
- LIGGGHTS' neighbour bins (the script's bin, else its default: half of d_p + skin) over
  the DEM box: more than 5e7 bins do not fit in memory (30 um beads in a 0.1 m tank: 1e11
  bins at the default, the run aborts);
- particle response time below the coupling interval needs implicit particle drag: a
  verification scene gets it switched on (said in its notes); a case file is refused with
  the fix, so the file stays the record of what ran.

Other pre-flight rules (force models, toolchain) add :class:`Issue` s in ``case.preflight``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from stirtank_orchestrator.case_model.errors import Issue
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.physics.contact import linear_contact
from stirtank_orchestrator.physics.drag import drag_coefficient
from stirtank_orchestrator.physics.stability import (
    hertz_contact_time,
    hertz_max_overlap,
    particle_response_time,
    rayleigh_time_step,
)

RAYLEIGH_FRACTION_MAX = 0.5
STEPS_PER_CONTACT_MIN = 10
BLADE_STEPS_WARN = 5
CELL_RATIO_WARN = 5.0
CELL_RATIO_MIN = {"centre": 3.0, "divided": 1.5}
BINS_MAX = 5e7
OVERLAP_MAX = 0.10  # of d_p, at the collision speed
LIGGGHTS_RESTITUTION_MIN = 0.05
SMOOTHING_MIN = 1.0
POISSON = 0.25
#: a remedy's Setup field -> the value that cures it
IMPLICIT_DRAG = "implicit_particle_drag"


@dataclass(frozen=True)
class Setup:
    """The numbers pre-flight judges, SI units, and the key each came from (for messages)."""

    dp: float
    rho_p: float
    rho_f: float
    mu: float
    youngs_modulus: float
    poisson_ratio: float
    dt_dem: float
    dt_cfd: float
    cell_size: float
    void_fraction_model: str
    smoothing_length: float  # particle diameters
    implicit_particle_drag: bool
    collision_speed: float  # m/s, particle-particle
    slip_speed: float  # m/s, for the response time
    blade_speed: float = 0.0  # m/s, impeller tip; 0 = no impeller
    dem_box_volume: float = 0.0  # m3, the DEM domain; 0 = not checked
    dem_skin: float = 0.0  # m, the neighbour skin
    dem_bin: float = 0.0  # m, the neighbour bin the script sets; 0 = LIGGGHTS' default
    restitution: float | None = None  # None = not checked
    contact_model: str = "hertz"  # LIGGGHTS' floor on e holds for Hertz only
    drag: str = ""  # the drag law; "" = judge the lone-particle response only
    voidfraction_min: float = 1.0  # the densest void fraction the drag can see
    keys: Mapping[str, str] = field(default_factory=dict)

    def key(self, name: str) -> str:
        return self.keys.get(name, name)


@dataclass
class Judgement:
    """Refusals, warnings, remedies (field -> value that cures it, with the reason) and
    the figures behind them."""

    issues: list[Issue] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    remedies: dict[str, tuple[Any, Issue]] = field(default_factory=dict)
    figures: dict[str, float] = field(default_factory=dict)

    def refusals(self) -> list[Issue]:
        """Issues plus remedies as refusals (for a case file, which is not changed)."""
        return self.issues + [issue for _, issue in self.remedies.values()]


def judge(s: Setup) -> Judgement:
    """Apply every limit to ``s``."""
    out = Judgement()
    _contacts(s, out)
    _cells(s, out)
    _bins(s, out)
    _response(s, out)
    return out


def _bins(s: Setup, out: Judgement) -> None:
    if s.dem_box_volume <= 0:
        return
    # the bin over the cutoff d_p + skin: the script's own, or LIGGGHTS' default half
    share = s.dem_bin / (s.dp + s.dem_skin) if s.dem_bin > 0 else 0.5
    bins = s.dem_box_volume / (share * (s.dp + s.dem_skin)) ** 3
    out.figures["dem_neighbour_bins"] = bins
    if bins > BINS_MAX:
        out.issues.append(Issue(
            s.key("dp"), s.dp,
            f"LIGGGHTS would need {bins:.2g} neighbour bins (bin = {share:.3g} (d_p + skin)) "
            "for the DEM box: more than memory holds, the DEM aborts",
            f"<= {BINS_MAX:.0e} bins, d_p >= "
            f"{(s.dem_box_volume / BINS_MAX) ** (1 / 3) / share / (1 + s.dem_skin / s.dp):.3g}"
            " m", "use larger particles or a smaller tank"))


def _linear_overlap(s: Setup, out: Judgement) -> None:
    """The linear contact's deepest wall overlap at the collision speed: its spring is
    softened to resolve a heavy dashpot, so it may sink deeper than Hertz would."""
    c = linear_contact(s.dp, s.rho_p, s.youngs_modulus, s.poisson_ratio,
                       s.restitution if s.restitution is not None else 0.9,
                       s.collision_speed, s.dt_dem)
    overlap = c.wall_overlap_per_speed * s.collision_speed / s.dp
    out.figures.update(linear_overlap_fraction=overlap, linear_softened=c.softened)
    if overlap > OVERLAP_MAX:
        out.issues.append(Issue(
            s.key("restitution"), s.restitution,
            f"the linear contact, its spring {c.softened:.3g} times softer than Hertz's to "
            f"resolve this e's dashpot at the DEM step, overlaps a wall by {overlap:.0%} of "
            f"d_p at the collision speed {s.collision_speed:.3g} m/s",
            f"overlap <= {OVERLAP_MAX:.0%} of d_p",
            "use a shorter numerics.dem_dt (the spring then needs less softening) or a "
            "larger e"))


def _contacts(s: Setup, out: Judgement) -> None:
    if s.contact_model == "hooke/stiffness":
        _linear_overlap(s, out)
    overlap = hertz_max_overlap(s.dp, s.rho_p, s.youngs_modulus, s.poisson_ratio,
                                s.collision_speed) / s.dp
    out.figures["hertz_overlap_fraction"] = overlap
    if overlap > OVERLAP_MAX:
        y_min = s.youngs_modulus * (overlap / OVERLAP_MAX) ** 2.5
        out.issues.append(Issue(
            s.key("youngs_modulus"), s.youngs_modulus,
            f"contacts this soft overlap by {overlap:.0%} of d_p at the collision speed "
            f"{s.collision_speed:.3g} m/s (Hertz): the contact law and the void fraction "
            "lose their meaning",
            f">= {y_min:.3g} Pa (overlap <= {OVERLAP_MAX:.0%} of d_p)",
            "use 1-10 MPa (thesis: 10 MPa; it found Y changes the mixing indexes little)"))
    if s.restitution is not None and s.restitution <= LIGGGHTS_RESTITUTION_MIN and \
            s.contact_model == "hertz":
        out.issues.append(Issue(
            s.key("restitution"), s.restitution,
            "LIGGGHTS 3.8 stops on Hertz restitution coefficients of 0.05 or less",
            f"({LIGGGHTS_RESTITUTION_MIN}, 1] with the Hertz contact",
            'use particles.contact_model = "hooke/stiffness", which takes any e '
            "(docs/cases.md, Contacts)"))
    t_r = rayleigh_time_step(s.dp, s.rho_p, s.youngs_modulus, s.poisson_ratio)
    t_c = hertz_contact_time(s.dp, s.rho_p, s.youngs_modulus, s.poisson_ratio,
                             s.collision_speed)
    need = min(RAYLEIGH_FRACTION_MAX * t_r, t_c / STEPS_PER_CONTACT_MIN)
    out.figures.update(rayleigh_time_step=t_r, rayleigh_fraction=s.dt_dem / t_r,
                       collision_speed=s.collision_speed, hertz_contact_time=t_c,
                       contact_steps=t_c / s.dt_dem, dt_dem_limit=need)
    # the step may be given as a fraction of the Rayleigh step: name it in those terms
    as_fraction = s.key("dt_dem").endswith("rayleigh_fraction")
    shown = s.dt_dem / t_r if as_fraction else s.dt_dem
    fix = (f"set {s.key('dt_dem')} <= {need / t_r:.3g} (of the Rayleigh step {t_r:.3g} s)"
           if as_fraction else f"set {s.key('dt_dem')} <= {need:.3g} s (a whole fraction of "
           f"{s.key('dt_cfd')})") + f" or lower {s.key('youngs_modulus')}"
    if s.dt_dem > RAYLEIGH_FRACTION_MAX * t_r:
        out.issues.append(Issue(
            s.key("dt_dem"), shown,
            f"DEM step is {s.dt_dem / t_r:.0%} of the Rayleigh step {t_r:.3g} s "
            f"(Y = {s.youngs_modulus:.3g} Pa, d_p = {s.dp:.3g} m; thesis Eq. 7)",
            f"<= {RAYLEIGH_FRACTION_MAX:.0%} of it = {RAYLEIGH_FRACTION_MAX * t_r:.3g} s", fix))
    if t_c / s.dt_dem < STEPS_PER_CONTACT_MIN:
        out.issues.append(Issue(
            s.key("dt_dem"), shown,
            f"a Hertz contact at the collision speed {s.collision_speed:.3g} m/s lasts "
            f"{t_c:.3g} s = {t_c / s.dt_dem:.1f} DEM steps",
            f">= {STEPS_PER_CONTACT_MIN} steps, dt_dem <= {t_c / STEPS_PER_CONTACT_MIN:.3g} s",
            fix))
    if s.blade_speed > 0:
        t_b = hertz_contact_time(s.dp, s.rho_p, s.youngs_modulus, s.poisson_ratio,
                                 s.blade_speed)
        out.figures.update(blade_contact_steps=t_b / s.dt_dem)
        if t_b / s.dt_dem < BLADE_STEPS_WARN:
            out.warnings.append(
                f"{s.key('dt_dem')} = {s.dt_dem:.3g} s: a blade-edge impact at the tip speed "
                f"{s.blade_speed:.3g} m/s lasts only {t_b / s.dt_dem:.1f} DEM steps "
                f"(< {BLADE_STEPS_WARN}): those rebounds lose accuracy")


def _cells(s: Setup, out: Judgement) -> None:
    ratio = s.cell_size / s.dp
    out.figures["cell_to_particle"] = ratio
    smoothed = s.smoothing_length >= SMOOTHING_MIN
    floor = CELL_RATIO_MIN[s.void_fraction_model]
    if ratio < floor and not smoothed:
        out.issues.append(Issue(
            s.key("cell_size"), s.cell_size,
            f"cell size / d_p = {ratio:.2f} with the {s.void_fraction_model} void fraction "
            "(thesis Eq. 25): void fractions leave their bounds, the coupling diverges",
            f"cell size >= {floor} d_p = {floor * s.dp:.3g} m",
            f"coarsen the mesh, use {s.key('void_fraction_model')} = 'divided', or set "
            f"{s.key('smoothing_length')} >= {SMOOTHING_MIN:g} (diameters)"))
    elif ratio < CELL_RATIO_WARN:
        out.warnings.append(
            f"{s.key('cell_size')}: cell size / d_p = {ratio:.2f} below {CELL_RATIO_WARN} "
            "(Eq. 25): void fraction and drag are under-resolved per cell"
            + ("; smoothing is on" if smoothed else ""))


def dense_response_time(s: Setup) -> float:
    """Response time of a bead in the densest cell its drag law can see (eps = the
    fluid's lower bound), slipping at the blade tip speed: a bead struck by a blade in a
    packed cell at the blade. Why: the thesis tank at 550 RPM and dt_CFD = 1e-3 s gets
    tau = 0.5 ms there (Syamlal-O'Brien, eps 0.3, 3 m/s); explicit drag held for the
    whole interval then multiplies the slip by 1 - dt/tau = -1 per step and the bead
    was thrown out at 63 m/s before this limit. inf when the case gives no drag law."""
    if not s.drag:
        return math.inf
    slip = max(s.slip_speed, s.blade_speed)
    k = drag_coefficient(s.drag, s.voidfraction_min, slip, s.dp, s.rho_f, s.mu)
    return s.rho_p * math.pi * s.dp**3 / 6 / k


def _response(s: Setup, out: Judgement) -> None:
    lone = particle_response_time(s.dp, s.rho_p, s.rho_f, s.mu, s.slip_speed)
    dense = dense_response_time(s)
    tau = min(lone, dense)
    out.figures.update(particle_response_time=lone, dense_response_time=dense,
                       response_to_coupling=tau / s.dt_cfd)
    where = ("" if dense >= lone else
             f" (a bead slipping at {max(s.slip_speed, s.blade_speed):.3g} m/s in a cell at "
             f"the void fraction bound {s.voidfraction_min:g}, {s.drag} drag)")
    if tau < s.dt_cfd and not s.implicit_particle_drag:
        out.remedies[IMPLICIT_DRAG] = (True, Issue(
            s.key(IMPLICIT_DRAG), False,
            f"particle response time {tau:.3g} s{where} is shorter than the coupling "
            f"interval {s.key('dt_cfd')} = {s.dt_cfd:.3g} s: explicit particle drag "
            "overshoots",
            f"response time >= {s.dt_cfd:.3g} s, or implicit particle drag",
            f"set {s.key(IMPLICIT_DRAG)} = true"))


# ---- verification scenes (``--set`` names) ---------------------------------------------


class PreflightError(BadInput):
    """One or more refusals; the message lists each with its fix."""

    def __init__(self, issues: list[Issue]):
        self.issues = issues
        super().__init__("pre-flight refused the set-up:\n  - "
                         + "\n  - ".join(str(i) for i in issues))


@dataclass
class PreflightReport:
    """Scene parameters, possibly remedied, with what was said about them."""

    parameters: Any
    warnings: list[str] = field(default_factory=list)
    changes: list[str] = field(default_factory=list)
    figures: dict[str, float] = field(default_factory=dict)


def check(p: Any, impact_speed: float, slip_speed: float) -> PreflightReport:
    """Judge a verification scene (``SceneParameters``); remedy what has a remedy, raise
    PreflightError for the rest."""
    j = judge(Setup(
        dp=p.dp, rho_p=p.rho_p, rho_f=p.rho_f, mu=p.mu, youngs_modulus=p.youngs_modulus,
        poisson_ratio=POISSON, dt_dem=p.dt_dem, dt_cfd=p.dt_cfd, cell_size=p.cell_size,
        void_fraction_model=p.void_fraction_model, smoothing_length=p.smoothing_length,
        implicit_particle_drag=p.implicit_particle_drag, collision_speed=impact_speed,
        slip_speed=slip_speed, restitution=p.restitution))
    if j.issues:
        raise PreflightError(j.issues)
    report = PreflightReport(parameters=p, warnings=j.warnings, figures=j.figures)
    for name, (value, issue) in j.remedies.items():
        report.parameters = replace(report.parameters, **{name: value})
        report.changes.append(f"{issue.problem}: {name} is switched to {value}")
    return report
