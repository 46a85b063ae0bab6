"""A short coupled run of the generated stirred tank (the thesis geometry, the real solver,
a few hundred beads on 2 ranks): the whole chain from case file to LIGGGHTS and back."""

import math
import re
import subprocess
import sys

import numpy as np
import pytest

from stirtank_orchestrator.case.insertion import batches, last_batch_time
from stirtank_orchestrator.case_model import plan
from stirtank_orchestrator.case_model.io import load
from stirtank_orchestrator.ert.readers import read_liggghts_dumps
from stirtank_orchestrator.geometry.tank import TankGeometry

pytestmark = [pytest.mark.slow, pytest.mark.solver]

N_BEADS = 150
DP, RHO_P, RHO_F, G = 0.002, 2500.0, 998.2, 9.81


def _stirtank(*args):
    proc = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", *args],
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return proc.stdout


def _set(text, key, value):
    new, n = re.subn(rf"^{key} = .*$", f"{key} = {value}", text, flags=re.M)
    assert n == 1, key
    return new


def test_short_coupled_stirred_tank_run_keeps_every_bead_and_feels_the_fluid(tmp_path):
    case = tmp_path / "tank"
    _stirtank("init", "--preset", "demo", str(case))
    toml = (case / "case.toml").read_text()
    toml = toml.replace("weight_fraction = 0.0025", f"count = {N_BEADS}")
    for key, value in [("initial_flow", '"none"'), ("end_time", "0.03"),
                       ("insertion_duration", "0.01"), ("write_interval", "0.03"),
                       ("dump_interval", "0.01")]:
        toml = _set(toml, key, value)
    (case / "case.toml").write_text(toml)

    _stirtank("run", str(case), "--np", "2")

    omega = float(re.search(r"omega\s+([0-9.eE+-]+);",
                            (case / "constant" / "MRFProperties").read_text()).group(1))
    assert omega == pytest.approx(2 * math.pi * 550 / 60, rel=1e-6)

    rows = np.loadtxt(case / "postProcessing" / "coupling.dat", ndmin=2)
    assert rows[-1, 0] == pytest.approx(0.03)
    n_particles, n_lost = rows[-1, 1], rows[:, 2]
    assert n_particles == N_BEADS  # all inserted, none deleted
    # each batch's fix lives for the one DEM run that reaches its step: the log names
    # every batch once, each wholly in, and the counts reach the charge by the window's end
    spec = load(case / "case.toml")
    planned = batches(spec, TankGeometry.from_spec(spec), plan(spec))
    log = (case / "log.stirtankDemFoam").read_text()
    done = re.findall(r"^Insertion:((?: ins\d+ \(step \d+, \d+\))+): (\d+) of (\d+) beads in",
                      log, re.M)
    logged = [m for d in done for m in re.findall(r"(ins\d+) \(step (\d+), (\d+)\)", d[0])]
    assert logged == [(b.fix, str(b.step), str(b.count)) for b in planned]
    assert all(int(a) == int(b) for _, a, b in done)
    end = last_batch_time(spec, TankGeometry.from_spec(spec), plan(spec))
    assert end < 0.01
    assert rows[rows[:, 0] <= end + 1e-3 + 1e-12, 1].max() == N_BEADS
    # and the beads keep falling after it (an unfix between 'run ... pre no' commands left
    # LIGGGHTS' fix lists stale and froze them: the solver sets LIGGGHTS up again)
    frames = read_liggghts_dumps(str(case / "DEM" / "post" / "dump*.liggghts"))
    t = [f.timestep * 2e-5 for f in frames]
    assert t[-2:] == [pytest.approx(0.02), pytest.approx(0.03)]
    a, b = frames[-2:]
    za, zb = (dict(zip(f.ids, f.positions[:, 2], strict=True)) for f in (a, b))
    drop = np.array([za[i] - zb[i] for i in za])
    # at least 0.01 s of Stokes-limited fall at the last dump's speeds, for most beads
    vz = dict(zip(b.ids, b.velocities[:, 2], strict=True))
    assert np.median(drop) > 0.5 * 0.01 * np.median([-vz[i] for i in za])
    assert np.median(drop) > 1e-4
    assert n_lost.max() == 0
    assert rows[:, 9].max() < 3.0  # Courant within the case's limit
    # Beads falling from rest: the fluid pushes up by at least the buoyancy and, since
    # none has reached its terminal speed, by less than the weight
    vp = math.pi * DP**3 / 6
    fz = rows[-1, 8]
    assert N_BEADS * vp * RHO_F * G * 0.98 < fz < N_BEADS * vp * RHO_P * G
    # and the DEM state was checkpointed at the end
    assert list((case / "DEM" / "restart").glob("liggghts.restart.0.03"))
