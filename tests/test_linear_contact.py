"""The linear contact (``particles.contact_model = "hooke/stiffness"``) that gives Table 8's
e = 0.01, which LIGGGHTS 3.8's Hertz refuses: its damping ratio from e, its stiffness from
the Hertz contact's duration, and one bounce in LIGGGHTS itself, bead on bead and bead on
wall, with the contact lines the case's script holds."""

from __future__ import annotations

import math
import shutil
import subprocess
from dataclasses import replace

import pytest

from stirtank_orchestrator.case.contact import case_collision_speed, case_linear_contact
from stirtank_orchestrator.case.liggghts_script import contact_commands
from stirtank_orchestrator.case.preflight import case_setup
from stirtank_orchestrator.case_model import plan
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.numerical_limits import judge
from stirtank_orchestrator.physics.contact import (
    DASHPOT_STEP_MAX,
    clipped_restitution,
    exact_ratio,
    linear_contact,
    mean_rebound,
    verlet_rebound,
)
from stirtank_orchestrator.physics.stability import hertz_contact_time

DP, RHO, Y, NU = 0.002, 2500.0, 1.0e7, 0.25


def _spec(e: float, model: str = "hooke/stiffness"):
    data = preset_data("thesis-550rpm")
    data["particles"].update(restitution=e, sliding_friction=0.9, contact_model=model)
    return validate(data)


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.7, 0.75, 1.0, 1.5, 4.8])
def test_a_fine_step_gives_the_clipped_contacts_exact_rebound(zeta):
    """The scheme at w0 dt = 1e-3 against the closed form of the clipped exact motion,
    either side of zeta = 1/sqrt(2) (where the release phase passes pi/2) and of 1: to
    1 % (the step's own damping is ~w0 dt zeta of e, the release's step ~w0 dt)."""
    assert verlet_rebound(1e-3, zeta, 0.5) == pytest.approx(clipped_restitution(zeta),
                                                            rel=0.01)


def test_the_clipped_contact_needs_more_damping_than_the_free_one():
    """The free oscillator, exp(-pi zeta / sqrt(1 - zeta^2)), gives e = 0.01 at
    zeta = 0.826; clipped, the contact leaves once the dashpot outweighs the spring, and
    e = 0.01 needs zeta = 4.8; for large zeta the rebound tends to 1 / (4 zeta^2) (to
    0.9 % at zeta = 20: the next term is a factor (4 zeta^2)^(-1 / (2 zeta^2)))."""
    free = math.log(0.01) / math.sqrt(math.pi**2 + math.log(0.01) ** 2)
    assert math.exp(math.pi * free / math.sqrt(1 - free**2)) == pytest.approx(0.01)
    assert -free == pytest.approx(0.826, abs=1e-3)
    zeta = exact_ratio(0.01)
    assert clipped_restitution(zeta) == pytest.approx(0.01, rel=1e-9)
    assert zeta == pytest.approx(4.8, abs=0.1)
    assert clipped_restitution(20.0) == pytest.approx(1 / (4 * 20.0**2), rel=0.01)


def test_the_stiffness_lasts_as_long_as_the_hertz_contact():
    """Where e's dashpot is resolved at the step, a pair of beads stays in contact
    pi / w0 = pi sqrt(m*/k_n) undamped: the Hertz contact's duration at the collision
    speed, so the DEM step sees as many steps."""
    v = 0.5
    c = linear_contact(DP, RHO, Y, NU, 0.5, v, dem_dt=2.0e-5)
    m_pair = RHO * math.pi * DP**3 / 12
    assert c.softened == 1.0
    assert math.pi * math.sqrt(m_pair / c.kn) == pytest.approx(
        hertz_contact_time(DP, RHO, Y, NU, v), rel=1e-12)
    assert c.kt == pytest.approx(2 / 7 * c.kn, rel=1e-12)


def test_e_001_softens_the_spring_until_the_dashpot_is_resolved():
    """At the thesis's step the Hertz-duration spring would need a dashpot that takes more
    than half the relative speed in a step; the spring is softened until it takes
    DASHPOT_STEP_MAX. The dashpot then stops an impact: the deepest wall overlap at the
    blade tip's 2.97 m/s is within 1.3 times the Hertz contact's there (its closed form,
    (15 m v^2 / (16 E* sqrt(R)))^(2/5), E* = Y / (2 (1 - nu^2)) for a wall of the beads'
    type)."""
    dt = 2.0e-5
    c = linear_contact(DP, RHO, Y, NU, 0.01, 0.5, dem_dt=dt)
    assert c.softened > 1
    assert c.gamman * dt == pytest.approx(DASHPOT_STEP_MAX, rel=1e-6)
    m = RHO * math.pi * DP**3 / 6
    w_wall = math.sqrt(c.kn / m)
    zeta_wall = c.gamman / (2 * w_wall)
    # the wall contact integrated in metres: approach 2.97 m/s, track the deepest overlap
    d, u, a, deepest = 0.0, 2.97, 0.0, 0.0
    for _ in range(10_000):
        half = u + 0.5 * a * dt
        d += half * dt
        a = min(0.0, -w_wall**2 * d - 2 * zeta_wall * w_wall * half) if d > 0 else 0.0
        u = half + 0.5 * a * dt
        deepest = max(deepest, d)
        if d <= 0 < deepest:
            break
    e_star = Y / (2 * (1 - NU**2))
    hertz = (15 * m * 2.97**2 / (16 * e_star * math.sqrt(DP / 2))) ** 0.4
    assert hertz < deepest < 1.3 * hertz
    # the record's per-speed overlap (the deepest start phase, in steps) says the same
    assert c.wall_overlap_per_speed * 2.97 == pytest.approx(deepest, rel=0.02)


def test_the_pre_flight_takes_e_001_only_with_the_linear_contact():
    hertz = judge(case_setup(_spec(0.01, "hertz"))).refusals()
    assert any(i.path == "particles.restitution" and "hooke/stiffness" in i.hint
               for i in hertz)
    assert not [i for i in judge(case_setup(_spec(0.01))).refusals()
                if i.path == "particles.restitution"]


def test_the_pre_flight_judges_the_softened_springs_overlap():
    """The softened spring's deepest wall overlap is that of its own scheme, linear in the
    speed: 3H's at the collision speed is ~2 % of d_p and passes; at 20 times that speed
    it would pass 10 % and is refused, naming the restitution and the DEM step."""
    setup = case_setup(_spec(0.01))
    j = judge(setup)
    c = case_linear_contact(_spec(0.01))
    assert j.figures["linear_overlap_fraction"] == pytest.approx(
        c.wall_overlap_per_speed * setup.collision_speed / DP, rel=1e-12)
    assert 0.01 < j.figures["linear_overlap_fraction"] < 0.03
    fast = judge(replace(setup, collision_speed=20 * setup.collision_speed)).refusals()
    hit = [i for i in fast if i.path == "particles.restitution"]
    assert hit and "numerics.dem_dt" in hit[0].hint and "overlaps a wall" in hit[0].problem


def test_a_hertz_case_writes_the_hertz_contact():
    text, wall = contact_commands(_spec(0.9, "hertz"))
    assert "coefficientRestitution peratomtypepair 1 0.9" in text and "hertz" in wall.models
    assert "limitForce" not in text
    assert "kn" not in text


def _bounce(tmp_path, spec, dt: float, wall: bool) -> tuple[float, float]:
    """(approach, rebound) normal speed of one head-on bounce in LIGGGHTS alone, no
    gravity: two beads each moving at half the collision speed, or one bead at the
    collision speed into a plane wall."""
    v = case_collision_speed(spec)
    contact, wall_model = contact_commands(spec)
    gap = 0.5 * DP  # free flight before the contact
    if wall:
        atoms = [(0.0, 0.0, DP / 2 + gap, -v)]
        walls = wall_model.wall("floor", "primitive type 1 zplane 0.0")
    else:
        atoms = [(0.0, 0.0, -(DP + gap) / 2, v / 2), (0.0, 0.0, (DP + gap) / 2, -v / 2)]
        walls = ""
    steps = int(math.ceil((gap / v + 4 * case_linear_contact(spec).contact_time) / dt))
    lines = ["atom_style granular", "atom_modify map array", "boundary f f f",
             "newton off", "communicate single vel yes", "units si",
             "region domain block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box",
             "create_box 1 domain", f"neighbor {DP / 2!r} bin", "neigh_modify delay 0",
             contact, "pair_coeff * *", f"timestep {dt!r}", walls,
             "fix integr all nve/sphere"]
    for i, (x, y, z, vz) in enumerate(atoms, start=1):
        lines += [f"create_atoms 1 single {x!r} {y!r} {z!r} units box",
                  f"set atom {i} diameter {DP!r} density {RHO!r}",
                  f"set atom {i} vx 0.0 vy 0.0 vz {vz!r}"]
    lines += [f"run {steps}", "dump out all custom 1 out.dump id vz", "run 0"]
    (tmp_path / "in.bounce").write_text("\n".join(lines) + "\n")
    proc = subprocess.run([shutil.which("liggghts") or "liggghts", "-in", "in.bounce",
                           "-log", "log.bounce", "-echo", "none"], cwd=tmp_path,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    lines = (tmp_path / "out.dump").read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    vz = {int(r.split()[0]): float(r.split()[1]) for r in lines[start:] if r.strip()}
    rebound = vz[1] if wall else vz[1] - vz[2]
    return v, -rebound if not wall else rebound


@pytest.mark.solver
@pytest.mark.parametrize(("e", "wall"), [(0.01, False), (0.5, False), (0.5, True),
                                         (0.01, True), (0.9, False)])
def test_one_bounce_in_liggghts_gives_e_at_the_cases_step(tmp_path, e, wall):
    """At the case's DEM step LIGGGHTS' rebound is the one ``verlet_rebound`` integrates
    for where in a step this contact begins (to 2e-4: the dump's 6 digits, and the last
    step's sign test), and the calibrated e within the spread over start phases."""
    spec = _spec(e)
    dt = plan(spec).dem_dt
    c = case_linear_contact(spec)
    m_pair = RHO * math.pi * DP**3 / 12
    w0_dt = math.sqrt(c.kn / (2 * m_pair if wall else m_pair)) * dt
    zeta = c.gamman * dt / (2 * w0_dt)
    v, rebound = _bounce(tmp_path, spec, dt, wall)
    flight = 0.5 * DP / (v * dt)  # the free flight before the contact, in steps
    phase = 1.0 - (flight - math.floor(flight))
    assert rebound / v == pytest.approx(verlet_rebound(w0_dt, zeta, phase), abs=2e-4)
    target = c.restitution_wall if wall else e
    spread = max(abs(verlet_rebound(w0_dt, zeta, (k + 0.5) / 16) - target) for k in range(16))
    assert rebound / v == pytest.approx(target, abs=spread + 2e-4)


def test_the_calibration_undoes_the_integrators_extra_damping():
    """Near-exact motion's zeta for e = 0.01, integrated at the case's (softened) step,
    rebounds at less than 0.01 by the step's own damping; the calibrated zeta at 0.01
    (the clipped rebound has no jumps between phases, so to 1e-6)."""
    tuned = linear_contact(DP, RHO, Y, NU, 0.01, 0.5, dem_dt=2.0e-5)
    w0_dt = math.sqrt(tuned.kn / (RHO * math.pi * DP**3 / 12)) * 2.0e-5
    assert mean_rebound(w0_dt, exact_ratio(0.01)) < 0.009
    assert tuned.restitution_pair == pytest.approx(0.01, rel=1e-6)
    assert mean_rebound(w0_dt, tuned.zeta_pair) == pytest.approx(0.01, rel=1e-6)
