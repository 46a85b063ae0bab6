"""A linear spring-dashpot contact that gives a chosen restitution, for LIGGGHTS'
``hooke/stiffness`` model.

Why: LIGGGHTS 3.8 derives the Hertz-Mindlin damping from the restitution e and stops on
e <= 0.05, so the thesis's nearly plastic case (Table 8, 3H: e = 0.01) cannot run as
Hertz. A linear contact takes its stiffness and damping directly. With the normal force
k_n delta - m* gamma_n d(delta)/dt (LIGGGHTS multiplies gamma_n by the pair's effective
mass m*), the overlap obeys a damped oscillator of natural frequency w0 = sqrt(k_n / m*)
and damping ratio zeta = gamma_n / (2 w0); the contact ends when the overlap returns to
zero, with the rebound speed e = exp(-pi zeta / sqrt(1 - zeta^2)) times the approach
speed, at every impact speed. So zeta = -ln e / sqrt(pi^2 + ln^2 e).

That holds for the exact motion. LIGGGHTS integrates it with velocity Verlet
(``nve/sphere``: the force, damping included, is taken at the half-step velocity), which
at a coarse step damps more: at the thesis's 2e-5 s (a contact of ~20 steps) the exact
zeta for e = 0.01 rebounds at 1.4e-4, and for e = 0.5 at 0.478. So the damping is set by
the same scheme run here (:func:`verlet_rebound`, which gives LIGGGHTS' one-bounce speeds
to 4 digits), solved for the zeta that rebounds at e at the case's DEM step, averaged over
where in a step the contact begins. The scheme is linear, so the result holds at every
impact speed.

The stiffness is the one whose undamped contact lasts as long as the Hertz contact of the
same beads at the case's collision speed (``physics.stability.hertz_contact_time``): the
DEM step keeps the same number of steps per contact, and the deepest overlap (v / w0)
is that of Hertz within 3 % (Hertz: t_c = 3.21 delta_max / v; linear: pi delta_max / v).

Walls in the tank's scripts share the beads' atom type, and a wall contact's m* is the
bead's mass, twice a bead pair's: its damping ratio is sqrt(2) zeta, and its restitution
follows from that (no rebound once the ratio reaches 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from stirtank_orchestrator.physics.stability import hertz_contact_time

#: tangential stiffness over normal: a solid sphere's tangential and normal oscillations
#: of a linear contact then take equal times (the usual choice for linear DEM contacts)
KT_OVER_KN = 2.0 / 7.0


def damping_ratio(restitution: float) -> float:
    """zeta of a linear spring-dashpot whose rebound is ``restitution`` of the approach."""
    if not 0 < restitution <= 1:
        raise ValueError(f"restitution {restitution}: allowed (0, 1]")
    log_e = math.log(restitution)
    return -log_e / math.sqrt(math.pi**2 + log_e**2)


def restitution_of(zeta: float) -> float:
    """The rebound of a damped linear contact of ratio ``zeta`` (0 once overdamped)."""
    if zeta >= 1:
        return 0.0
    return math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))


#: steps per natural period beyond which a rebound is taken as never (overdamped)
_MAX_PERIODS = 50
#: contact start phases within a step that the calibration averages over
PHASES = 16


def verlet_rebound(omega0_dt: float, zeta: float, phase: float = 0.0) -> float:
    """Rebound over approach speed of one linear contact integrated as LIGGGHTS does
    (velocity Verlet, the damping on the half-step velocity), in units of the step:
    ``omega0_dt`` = w0 dt; ``phase`` in [0, 1): where in a step the overlap begins. 0 for
    a contact that does not end within 50 natural periods."""
    w2, g = omega0_dt**2, 2 * zeta * omega0_dt
    d, u, a = -(1.0 - phase), 1.0, 0.0  # overlap and its rate, in (approach speed x dt)
    inside = False
    for _ in range(int(_MAX_PERIODS * 2 * math.pi / omega0_dt) + 2):
        half = u + 0.5 * a
        d += half
        a = -w2 * d - g * half if d > 0 else 0.0
        u = half + 0.5 * a
        inside = inside or d > 0
        if inside and d <= 0:
            return max(0.0, -u)
    return 0.0


def mean_rebound(omega0_dt: float, zeta: float) -> float:
    """:func:`verlet_rebound` averaged over the contact's start phase."""
    return sum(verlet_rebound(omega0_dt, zeta, (k + 0.5) / PHASES)
               for k in range(PHASES)) / PHASES


def calibrated_ratio(restitution: float, omega0_dt: float) -> float:
    """The damping ratio whose Verlet-integrated rebound at ``omega0_dt`` is
    ``restitution`` (bisection: the rebound falls as the damping grows)."""
    lo, hi = 0.0, 1.0
    if mean_rebound(omega0_dt, lo) <= restitution:
        return lo
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if mean_rebound(omega0_dt, mid) > restitution else (lo, mid)
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class LinearContact:
    """The ``hooke/stiffness`` properties of one bead type (SI)."""

    kn: float  # N/m
    kt: float  # N/m
    gamman: float  # 1/s, multiplied by m* in LIGGGHTS
    gammat: float  # 1/s
    zeta_pair: float  # the exact motion's, as set for the DEM step
    restitution_pair: float  # of the DEM's integration at its step
    restitution_wall: float  # the same at a wall (twice the effective mass)
    contact_time: float  # of a bead pair, damped, exact motion [s]


def linear_contact(dp: float, rho_p: float, youngs_modulus: float, poisson_ratio: float,
                   restitution: float, collision_speed: float,
                   dem_dt: float | None = None) -> LinearContact:
    """The linear contact of equal beads with the Hertz contact's duration at
    ``collision_speed`` and restitution ``restitution`` between beads: of the exact
    motion, or with ``dem_dt`` of LIGGGHTS' integration at that step."""
    m_pair = rho_p * math.pi * dp**3 / 12  # m* of two equal beads: m / 2
    t_hertz = hertz_contact_time(dp, rho_p, youngs_modulus, poisson_ratio, collision_speed)
    w0 = math.pi / t_hertz
    kn = m_pair * w0**2
    if dem_dt is None:
        zeta = damping_ratio(restitution)
        e_pair, e_wall = restitution_of(zeta), restitution_of(zeta * math.sqrt(2))
    else:
        zeta = calibrated_ratio(restitution, w0 * dem_dt)
        # a wall: w0 / sqrt(2), the same gamma_n, so the ratio sqrt(2) zeta
        e_pair = mean_rebound(w0 * dem_dt, zeta)
        e_wall = mean_rebound(w0 * dem_dt / math.sqrt(2), zeta * math.sqrt(2))
    gamman = 2 * zeta * w0
    return LinearContact(
        kn=kn, kt=KT_OVER_KN * kn, gamman=gamman, gammat=gamman, zeta_pair=zeta,
        restitution_pair=e_pair, restitution_wall=e_wall,
        contact_time=math.pi / (w0 * math.sqrt(1 - zeta**2)) if zeta < 1 else math.inf)
