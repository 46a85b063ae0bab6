"""Where, when and how many beads enter a stirred-tank case: the insertion batches.

Why the solver defines each batch's LIGGGHTS fix (not the script): LIGGGHTS 3.8 keeps one
random stream per rank in an insertion fix, and its restart stores rank 0's alone
(``FixInsert::write_restart``) and gives rank r that state + r (``FixInsert::restart``).
One fix over the whole window therefore draws other positions after a resume on more
than one rank. A fix created fresh for its batch, with the batch's own seed, just before
the DEM run that reaches the batch's step, and dropped after it, draws the same numbers
in the uninterrupted run and in any resumed one: a resume changes nothing it depends on.
Dropping it also spares LIGGGHTS the finished fix's cost on every later ``run``.

The band's batches follow the thesis's schedule (a rate over ``insertion_duration``); a
charge placed at t = 0 (``initial_suspension``, or a bed without a settling fall) is one
batch at the solver's set-up step. A bed that settles is packed and settled in the script.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from stirtank_orchestrator.case_model.derived import Plan
from stirtank_orchestrator.case_model.model import CaseSpec
from stirtank_orchestrator.geometry.tank import TankGeometry
from stirtank_orchestrator.liggghts.scripts import SEEDS

#: the LIGGGHTS fix ID of the script's one-off insertion (a bed packed and settled there)
INSERTION_FIX = "ins"
#: each insertion batch may fill at most this fraction of the insertion band
BATCH_FILL = 0.05
#: the number of insertion batches over the window (at least)
MIN_BATCHES = 10
#: seeds of successive batches lie at least this far apart: more than any rank count adds
#: to one (a fix on rank r draws from seed + r)
SEED_STRIDE = 7919
#: the solver's set-up step (its one-step run before the first coupling step)
SETUP_STEP = 1
OVERLAP = "overlapcheck yes all_in yes vel constant 0.0 0.0 0.0"


@dataclass(frozen=True)
class Batch:
    """One insertion: its LIGGGHTS fix ID, the DEM step it enters at, how many beads."""

    fix: str
    step: int
    count: int
    command: str


def insertion_band(spec: CaseSpec, geo: TankGeometry) -> tuple[float, float, float, float]:
    """(r_in, r_out, z0, z1) of the annular band particles are inserted in."""
    d = spec.particles.diameter
    r_out = (geo.baffle_inner if geo.n_baffles else geo.radius) - 1.5 * d
    r_in = geo.shaft_radius + 1.5 * d if geo.stirred else 0.0
    z1 = geo.liquid_height - 1.5 * d
    return r_in, r_out, geo.liquid_height - spec.schedule.insertion_depth, z1


def packed_in_script(spec: CaseSpec) -> bool:
    """A bed packed and settled by the script itself (before the coupling's fixes)."""
    s = spec.schedule
    return s.initial_bed_fraction > 0 and s.initial_bed_settle > 0


def _is_prime(n: int) -> bool:
    return n > 1 and all(n % f for f in range(2, math.isqrt(n) + 1))


def batch_seed(k: int) -> int:
    """Batch ``k``'s seed: the first prime from ``SEEDS[2] + k SEED_STRIDE`` on (LIGGGHTS
    refuses a seed that is not prime, and aborts without a message)."""
    n = SEEDS[2] + SEED_STRIDE * k
    while not _is_prime(n):
        n += 1
    return n


def pack_command(fix: str, seed: int, count: int, step: int) -> str:
    """One ``insert/pack`` of ``count`` beads into region ``ins`` at DEM step ``step``."""
    return (f"fix {fix} all insert/pack seed {seed} distributiontemplate pdd maxattempt 1000 "
            f"insert_every once start {step} {OVERLAP} particles_in_region {count} "
            "region ins")


def batches(spec: CaseSpec, geo: TankGeometry, plan: Plan) -> list[Batch]:
    """Every batch the solver inserts, in step order (none for a bed the script packs).

    Band: ``n`` batches, the first at ``insertion_start``, one every ``insertion_duration
    / n``; the counts add up to the plan's exactly. Each fix offers twice its count every
    step from its step on (``insert_every 1``): all in at once unless the band is crowded,
    then the rest over the following steps of the same DEM run.
    """
    s, n_beads = spec.schedule, plan.n_particles
    if packed_in_script(spec) or n_beads == 0:
        return []
    if s.all_in_at_start:
        pack = pack_command("ins0", SEEDS[2], n_beads, SETUP_STEP)
        return [Batch("ins0", SETUP_STEP, n_beads, pack)]
    r_in, r_out, z0, z1 = insertion_band(spec, geo)
    band = math.pi * (r_out**2 - r_in**2) * (z1 - z0)
    v_one = math.pi * spec.particles.diameter**3 / 6.0
    steps = max(1, round(s.insertion_duration / plan.dem_dt))
    n = min(n_beads, max(MIN_BATCHES, math.ceil(n_beads * v_one / (BATCH_FILL * band))))
    every = max(1, steps // n)
    first = max(SETUP_STEP, round(s.insertion_start / plan.dem_dt))
    out = []
    for k in range(n):
        count = (k + 1) * n_beads // n - k * n_beads // n
        step, fix, seed = first + k * every, f"ins{k}", batch_seed(k)
        rate = 2.0 * count / plan.dem_dt
        out.append(Batch(fix, step, count, (
            f"fix {fix} all insert/rate/region seed {seed} distributiontemplate pdd "
            f"nparticles {count} particlerate {rate!r} insert_every 1 start {step} "
            f"{OVERLAP} region ins")))
    return out


def last_batch_time(spec: CaseSpec, geo: TankGeometry, plan: Plan) -> float:
    """Time [s] of the last batch's step (0 when the script places the whole charge)."""
    steps = [b.step for b in batches(spec, geo, plan)]
    return max(steps, default=0) * plan.dem_dt
