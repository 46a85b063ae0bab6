"""The shipped ``thesis-550rpm`` preset's own numerics hold on the thesis tank: its coarse
mesh (45.7k cells), its interval (dt_CFD = 1e-3 s = 50 DEM steps), its first insertion
batch, after a short liquid start, on 2 ranks. Only the spin-up is shortened (0.05 s
instead of 5 s: the first steps of a spin-up are its stiffest, Courant ~6.7 at the blade
tips from rest). The run is stopped with SIGUSR1 after a few coupled steps, which must
end as ``interrupted`` with a checkpoint.

An earlier version of this preset stopped at t = 0.001 s of the spin-up (Courant 6.9 > 2).
"""

import json
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from foamlib import FoamFieldFile
from live_log import live_text

from stirtank_orchestrator.case_model.io import load

pytestmark = [pytest.mark.slow, pytest.mark.solver]

COUPLED_STEPS = 5


def _stirtank(*args):
    return [sys.executable, "-m", "stirtank_orchestrator.cli", *args]


def test_thesis_preset_runs_its_interval_within_the_guards(tmp_path):
    case = tmp_path / "thesis"
    subprocess.run(_stirtank("init", "--preset", "thesis-550rpm", str(case)), check=True,
                   capture_output=True)
    toml = (case / "case.toml").read_text()
    toml, n = re.subn(r"^spinup_time = .*$", "spinup_time = 0.05", toml, flags=re.M)
    assert n == 1
    (case / "case.toml").write_text(toml)
    spec = load(case / "case.toml")
    assert spec.numerics.cfd_dt == 1e-3 and spec.numerics.dem_dt == 2e-5
    assert spec.numerics.mesh_level == "coarse" and spec.particles.count == 62904

    proc = subprocess.Popen(_stirtank("run", str(case), "--np", "2"), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    log = case / "postProcessing" / "coupling.dat"
    deadline = time.monotonic() + 900
    while time.monotonic() < deadline and proc.poll() is None:
        rows = [r for r in live_text(log).splitlines() if not r.startswith("#")]
        if len(rows) >= COUPLED_STEPS:
            proc.send_signal(signal.SIGUSR1)
            break
        time.sleep(0.5)
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 4, out[-3000:]  # stopped after a checkpoint

    rows = np.loadtxt(log, ndmin=2)
    assert len(rows) >= COUPLED_STEPS
    coupling = (case / "constant" / "couplingProperties").read_text()
    max_co = float(re.search(r"maxCourant\s+([0-9.eE+-]+);", coupling).group(1))
    raw_bound = float(re.search(r"minVoidfraction\s+([0-9.eE+-]+);", coupling).group(1))
    assert max_co == spec.numerics.max_courant
    # the guards: Courant below the preset's limit, raw void fraction above its bound,
    # no bead lost, nothing non-finite, beads in from the first batch on
    assert np.all(rows[:, 9] < max_co) and np.all(rows[:, 9] > 1), rows[:, 9]
    assert np.all(rows[:, 4] >= raw_bound)
    assert np.all(rows[:, 2] == 0) and np.all(rows[:, 3] == 0)
    assert rows[0, 1] > 1000  # the first batch of a 62,904-bead charge over 1 s
    assert np.all(np.isfinite(rows))
    # each bead's volume is counted once, on whichever ranks it lies: eps = 1 - solid/V
    # can pass 1 only where a bead near the ranks' boundary was given out twice and the
    # excess taken back from its centre cell (the field is written with 12 digits)
    for part in sorted(case.glob("processor*")):
        latest = max((d for d in part.iterdir() if re.fullmatch(r"[0-9.]+", d.name)),
                     key=lambda d: float(d.name))
        eps = np.asarray(FoamFieldFile(latest / "voidfraction").internal_field, float)
        assert eps.max() <= 1 + 1e-11, (part.name, latest.name, eps.max())
    report = json.loads((case / "run.json").read_text())
    assert report["status"] == "interrupted"
    flow = report["initial_flow"]
    assert flow["method"] == "transient" and flow["impeller"]["torque"] > 0
