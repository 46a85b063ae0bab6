"""The linear contact's dashpots acting together: a packed crystal of beads, each touching
12 others (the most equal spheres can), shaken at 1 mm/s in LIGGGHTS, must come to rest.

Why: one contact's explicit dashpot is stable to g = gamma_n dt ~ 1, but a bead's
contacts add up. The first linear contact for Table 8's 3H (g = 0.5, gamma_t = gamma_n)
lost beads in the tank; this is the check that fails on it and holds on the contact the
case writes now. The crystal is periodic, so its centre of mass drifts at its initial
momentum for ever: the internal motion is the kinetic energy less the drift's.
"""

from __future__ import annotations

import math
import random
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from stirtank_orchestrator.case.liggghts_script import contact_commands
from stirtank_orchestrator.case_model import plan
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.physics.contact import DASHPOT_STEP_MAX

DP, RHO = 0.002, 2500.0
CELLS = 4  # 4^3 face-centred cells: 256 beads
STEPS = 3000
SHAKE = 1.0e-3  # m/s, each velocity component


def _spec_3h():
    data = preset_data("thesis-550rpm")
    data["particles"].update(restitution=0.01, sliding_friction=0.9,
                             contact_model="hooke/stiffness")
    return validate(data)


def _with(contact: str, gamman: float | None = None, gammat: float | None = None) -> str:
    """The case's contact lines with the dashpots replaced (1/s)."""
    for key, value in (("gamman", gamman), ("gammat", gammat)):
        if value is not None:
            contact = re.sub(rf"{key} peratomtypepair 1 \S+", f"{key} peratomtypepair 1 "
                             f"{value!r}", contact)
    return contact


def _internal_energy(dump: str) -> float:
    """Kinetic energy of the beads' motion about their centre of mass [J]."""
    lines = dump.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    vel = [tuple(map(float, r.split()[1:4])) for r in lines[start:] if r.strip()]
    mean = [sum(v[k] for v in vel) / len(vel) for k in range(3)]
    mass = RHO * math.pi * DP**3 / 6
    return 0.5 * mass * sum((v[k] - mean[k]) ** 2 for v in vel for k in range(3))


def _shake(tmp_path: Path, contact: str, dt: float) -> tuple[float, float]:
    """(internal kinetic energy at the start, after STEPS steps) of the shaken crystal."""
    a = math.sqrt(2) * DP * 0.999  # nearest neighbours 0.1 % overlapped: all 12 touch
    basis = ((0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5))
    side = CELLS * a
    lines = ["atom_style granular", "atom_modify map array sort 0 0", "boundary p p p",
             "newton off", "communicate single vel yes", "units si",
             f"region domain block 0.0 {side!r} 0.0 {side!r} 0.0 {side!r} units box",
             "create_box 1 domain", f"neighbor {DP / 2!r} bin", "neigh_modify delay 0",
             contact, "pair_coeff * *", f"timestep {dt!r}", "fix integr all nve/sphere"]
    rng = random.Random(1)
    n = 0
    for i in range(CELLS):
        for j in range(CELLS):
            for k in range(CELLS):
                for bx, by, bz in basis:
                    n += 1
                    lines += [f"create_atoms 1 single {(i + bx) * a!r} {(j + by) * a!r} "
                              f"{(k + bz) * a!r} units box"]
    lines.append(f"set group all diameter {DP!r} density {RHO!r}")
    for atom in range(1, n + 1):
        vx, vy, vz = (rng.gauss(0.0, SHAKE) for _ in range(3))
        lines.append(f"set atom {atom} vx {vx!r} vy {vy!r} vz {vz!r}")
    lines += ["dump first all custom 1 first.dump id vx vy vz", "run 0", "undump first",
              f"run {STEPS}", "dump last all custom 1 last.dump id vx vy vz", "run 0"]
    (tmp_path / "in.crystal").write_text("\n".join(lines) + "\n")
    proc = subprocess.run([shutil.which("liggghts") or "liggghts", "-in", "in.crystal",
                           "-log", "log.crystal", "-echo", "none"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return (_internal_energy((tmp_path / "first.dump").read_text()),
            _internal_energy((tmp_path / "last.dump").read_text()))


@pytest.mark.solver
def test_the_cases_3h_contact_brings_a_shaken_crystal_to_rest(tmp_path):
    """The contact the 3H case writes: after 3000 steps (60 ms, ~25 of its undamped
    contact times) the shaking is gone to 1e-6 of its energy (at e = 0.01 a contact
    keeps 1e-4 of the energy; a stable crystal loses orders more in 25 contacts)."""
    spec = _spec_3h()
    contact, _ = contact_commands(spec)
    start, end = _shake(tmp_path, contact, plan(spec).dem_dt)
    assert end < 1e-6 * start


@pytest.mark.solver
@pytest.mark.parametrize(("g", "tangential_over_normal", "grows"),
                         [(0.5, 2 / 7, False), (1.0, 2 / 7, True), (0.25, 1.0, True)])
def test_the_dashpot_step_edge_in_a_crystal(tmp_path, g, tangential_over_normal, grows):
    """The edge DASHPOT_STEP_MAX keeps half of, at the case's spring: with
    gamma_t = 2/7 gamma_n the crystal still comes to rest at g = 0.5 and shakes itself up
    at 1.0; with gamma_t = gamma_n (the first 3H contact) it does so at 0.25 already.
    Grown: more energy at the end than at the start (damped by any margin, it ends below
    1e-3 of the start)."""
    assert DASHPOT_STEP_MAX == pytest.approx(0.5 * 0.5)
    spec = _spec_3h()
    dt = plan(spec).dem_dt
    contact, _ = contact_commands(spec)
    contact = _with(contact, gamman=g / dt, gammat=tangential_over_normal * g / dt)
    start, end = _shake(tmp_path, contact, dt)
    assert (end > start) if grows else (end < 1e-3 * start)
