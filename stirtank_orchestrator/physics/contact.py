"""A linear spring-dashpot contact that gives a chosen restitution, for LIGGGHTS'
``hooke/stiffness`` model with ``limitForce on``.

Why: LIGGGHTS 3.8 derives the Hertz-Mindlin damping from the restitution e and stops on
e <= 0.05, so the thesis's nearly plastic case (Table 8, 3H: e = 0.01) cannot run as
Hertz. A linear contact takes its stiffness and damping directly. Its normal force is
k_n delta + m* gamma_n d(delta)/dt (LIGGGHTS multiplies gamma_n by the pair's effective
mass m*): a damped oscillator of natural frequency w0 = sqrt(k_n / m*) and damping ratio
zeta = gamma_n / (2 w0).

Never attractive. Left alone, the dashpot pulls as a contact parts (d(delta)/dt < 0):
at the damping e = 0.01 needs, about 0.6 N on a bead leaving a blade at 3 m/s, 6,000
times its weight. In the tank that lost beads. So the scripts set ``limitForce on``, which
clips the normal force at zero. The clipped contact ends once the dashpot outweighs the
spring, with the speed it has then, so it rebounds more than the free oscillator
(exp(-pi zeta / sqrt(1 - zeta^2))) and still rebounds when overdamped: e = 0.01 needs
zeta = 4.8 in exact motion (:func:`clipped_restitution`), not 0.83.

The damping is set on the scheme LIGGGHTS runs: velocity Verlet (``nve/sphere``, the force
taken at the half-step velocity) with the clipped force (:func:`verlet_rebound`, LIGGGHTS'
one-bounce speeds to 4 digits), solved for the zeta that rebounds at e at the case's DEM
step, averaged over where in a step the contact begins. The scheme is linear in the
approach speed, so the result holds at every impact speed.

The stiffness: the Hertz contact's duration at the case's collision speed
(``physics.stability.hertz_contact_time``), so the DEM step keeps as many steps a contact.
A heavy dashpot is explicit in that scheme, though: each step takes g = gamma_n dt of the
relative speed, a bead's contacts add up (DASHPOT_STEP_MAX), and past the edge a packed
bed shakes itself apart. In the tank, g = 0.5 with gamma_t = gamma_n lost 8 of 62,904
beads in 6 coupling steps. Where e's damping would need g > DASHPOT_STEP_MAX, the spring
is softened until it does not. For e = 0.01 at the thesis's step that is ~90 times softer
than Hertz's, but the dashpot, not the spring, then stops an impact: the deepest wall
overlap at the blade tip's 3 m/s is ~10 % of the diameter, and a bead under the buoyant
weight of five others sinks 1.5 %.

Walls in the tank's scripts share the beads' atom type, and a wall contact's m* is the
bead's mass, twice a bead pair's: w0 / sqrt(2), the ratio sqrt(2) zeta, the same g.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

from stirtank_orchestrator.physics.stability import hertz_contact_time

#: tangential stiffness over normal: a solid sphere's tangential and normal oscillations
#: of a linear contact then take equal times (the usual choice for linear DEM contacts)
KT_OVER_KN = 2.0 / 7.0
#: tangential damping over normal: the tangential oscillator's mass is 2/7 of the normal
#: one's (the spheres' rolling), so this gives it the same damping ratio. gamma_t =
#: gamma_n would take 7/2 times more of the tangential speed a step, and a packed crystal
#: of beads then shakes itself up at a dashpot step g of 0.25 already
#: (tests/test_linear_contact_crystal)
GAMMAT_OVER_GAMMAN = 2.0 / 7.0
#: the most of the relative speed the normal dashpot may take in one DEM step
#: (g = gamma_n dt). One contact alone is stable to g ~ 1, but a bead touches up to 12
#: others, whose dashpots act together: a face-centred crystal's random shaking decays at
#: g = 0.5 and grows at 1.0 (tests/test_linear_contact_crystal). Half the first.
DASHPOT_STEP_MAX = 0.25
#: steps per natural period beyond which a rebound is taken as never
_MAX_PERIODS = 50
#: contact start phases within a step that the calibration averages over
PHASES = 16


def verlet_bounce(omega0_dt: float, zeta: float, phase: float = 0.0) -> tuple[float, float]:
    """(rebound over approach speed, deepest overlap over approach speed x dt) of one
    linear contact integrated as LIGGGHTS does (velocity Verlet, the force at the
    half-step velocity, clipped at zero), in units of the step: ``omega0_dt`` = w0 dt;
    ``phase`` in [0, 1): where in a step the overlap begins. Rebound 0 for a contact that
    does not end within 50 natural periods."""
    w2, g = omega0_dt**2, 2 * zeta * omega0_dt
    d, u, a = -(1.0 - phase), 1.0, 0.0  # overlap and its rate, in (approach speed x dt)
    deepest = 0.0
    for _ in range(int(_MAX_PERIODS * 2 * math.pi / omega0_dt) + 2):
        half = u + 0.5 * a
        d += half
        a = min(0.0, -w2 * d - g * half) if d > 0 else 0.0
        u = half + 0.5 * a
        deepest = max(deepest, d)
        if deepest > 0 and d <= 0:
            return max(0.0, -u), deepest
    return 0.0, deepest


def verlet_rebound(omega0_dt: float, zeta: float, phase: float = 0.0) -> float:
    """The rebound of :func:`verlet_bounce`."""
    return verlet_bounce(omega0_dt, zeta, phase)[0]


def mean_rebound(omega0_dt: float, zeta: float) -> float:
    """:func:`verlet_rebound` averaged over the contact's start phase."""
    return sum(verlet_rebound(omega0_dt, zeta, (k + 0.5) / PHASES)
               for k in range(PHASES)) / PHASES


def _bisect(below: Callable[[float], bool], lo: float, hi: float,
            steps: int) -> tuple[float, float]:
    """The bracket [lo, hi] halved ``steps`` times toward where ``below`` turns false."""
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if below(mid) else (lo, mid)
    return lo, hi


@lru_cache(maxsize=64)
def calibrated_ratio(restitution: float, omega0_dt: float) -> float:
    """The damping ratio whose clipped Verlet rebound at ``omega0_dt`` is ``restitution``,
    searched up to the dashpot step DASHPOT_STEP_MAX (bisection: the rebound falls as the
    damping grows there); the cap's ratio where even that rebounds more."""
    if not 0 < restitution <= 1:
        raise ValueError(f"restitution {restitution}: allowed (0, 1]")
    lo, hi = 0.0, DASHPOT_STEP_MAX / (2 * omega0_dt)
    if mean_rebound(omega0_dt, lo) <= restitution:
        return lo
    if mean_rebound(omega0_dt, hi) > restitution:
        return hi
    lo, hi = _bisect(lambda z: mean_rebound(omega0_dt, z) > restitution, lo, hi, 50)
    return 0.5 * (lo + hi)


def clipped_restitution(zeta: float) -> float:
    """Rebound of the clipped linear contact in exact motion. The force
    w0^2 delta + 2 zeta w0 delta' vanishes at the phase theta of the damped oscillation
    where tan theta = 2 zeta q / (2 zeta^2 - 1) (q = sqrt(1 - zeta^2); tanh and
    p = sqrt(zeta^2 - 1) when overdamped), and the bead leaves then at exactly
    exp(-zeta theta / q) of its approach speed (Schwager and Poeschel, Granular Matter 9,
    2007, derive the same)."""
    if zeta <= 0:
        return 1.0
    if zeta < 1:
        q = math.sqrt(1 - zeta**2)
        theta = math.atan2(2 * zeta * q, 2 * zeta**2 - 1)  # (0, pi): below pi/2 past 1/sqrt2
        return math.exp(-zeta * theta / q)
    if zeta == 1:
        return math.exp(-2.0)  # the limit of both branches
    p = math.sqrt(zeta**2 - 1)
    return math.exp(-zeta * math.atanh(2 * zeta * p / (2 * zeta**2 - 1)) / p)


def exact_ratio(restitution: float) -> float:
    """zeta of the clipped contact that rebounds at ``restitution`` in exact motion
    (bisection on :func:`clipped_restitution`, which falls monotonically): the reference
    the DEM step's value departs from."""
    if not 0 < restitution <= 1:
        raise ValueError(f"restitution {restitution}: allowed (0, 1]")
    lo, hi = 0.0, 1.0
    while clipped_restitution(hi) > restitution:
        lo, hi = hi, 2 * hi
    lo, hi = _bisect(lambda z: clipped_restitution(z) > restitution, lo, hi, 80)
    return 0.5 * (lo + hi)


def _dashpot_step(restitution: float, omega0_dt: float) -> float:
    return 2 * calibrated_ratio(restitution, omega0_dt) * omega0_dt


def resolved_omega0_dt(restitution: float, omega0_dt: float) -> float:
    """``omega0_dt``, or the largest smaller one at which e's damping stays within
    DASHPOT_STEP_MAX (bisection: the dashpot step grows with the spring's)."""
    if _dashpot_step(restitution, omega0_dt) < DASHPOT_STEP_MAX * (1 - 1e-9):
        return omega0_dt
    lo, _ = _bisect(lambda x: _dashpot_step(restitution, x) < DASHPOT_STEP_MAX * (1 - 1e-9),
                    0.0, omega0_dt, 30)
    return lo


@dataclass(frozen=True)
class LinearContact:
    """The ``hooke/stiffness`` properties of one bead type (SI)."""

    kn: float  # N/m
    kt: float  # N/m
    gamman: float  # 1/s, multiplied by m* in LIGGGHTS
    gammat: float  # 1/s
    zeta_pair: float  # as set for the DEM step
    restitution_pair: float  # of the DEM's integration at its step
    restitution_wall: float  # the same at a wall (twice the effective mass)
    softened: float  # the Hertz-duration stiffness over kn (1: not softened)
    contact_time: float  # of a bead pair, undamped [s]: the time scale the test runs use
    wall_overlap_per_speed: float  # deepest overlap at a wall per m/s of approach [s]


def linear_contact(dp: float, rho_p: float, youngs_modulus: float, poisson_ratio: float,
                   restitution: float, collision_speed: float,
                   dem_dt: float) -> LinearContact:
    """The linear contact of equal beads with the Hertz contact's duration at
    ``collision_speed`` (softened where the dashpot would not be resolved) and LIGGGHTS'
    rebound at ``dem_dt`` equal to ``restitution`` between beads."""
    m_pair = rho_p * math.pi * dp**3 / 12  # m* of two equal beads: m / 2
    w_hertz = math.pi / hertz_contact_time(dp, rho_p, youngs_modulus, poisson_ratio,
                                           collision_speed)
    x = resolved_omega0_dt(restitution, w_hertz * dem_dt)
    w0 = x / dem_dt
    zeta = calibrated_ratio(restitution, x)
    kn = m_pair * w0**2
    gamman = 2 * zeta * w0
    return LinearContact(
        kn=kn, kt=KT_OVER_KN * kn, gamman=gamman, gammat=GAMMAT_OVER_GAMMAN * gamman,
        zeta_pair=zeta,
        restitution_pair=mean_rebound(x, zeta),
        # a wall: w0 / sqrt(2), the same gamma_n, so the ratio sqrt(2) zeta
        restitution_wall=mean_rebound(x / math.sqrt(2), zeta * math.sqrt(2)),
        softened=(w_hertz / w0) ** 2, contact_time=math.pi / w0,
        # the deepest of a wall contact's start phases: the overlap is linear in the speed
        wall_overlap_per_speed=dem_dt * max(
            verlet_bounce(x / math.sqrt(2), zeta * math.sqrt(2), (k + 0.5) / PHASES)[1]
            for k in range(PHASES)))
