"""What each priced option adds to a coupling step: every option forked alone from one
checkpoint of a real (small) coupled run, beside the base, on the real solver. The rates
are checked against the solver's own coupling logs, read here apart from the code that
made them, and each fork is checked to have turned its option on."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from stirred_cases import stirred_tiny

from stirtank_orchestrator.bench.option_costs import (
    PRICED_AGAINST,
    SKIP_STEPS,
    WINDOWS,
    check,
    combined,
    measure,
)

BEADS, STEPS, AT = 150, 8, "0.02"
PHASES = ("tForces", "tExchange")  # the phases an option works in


def _steps(case: Path, after: float) -> np.ndarray:
    """(time, beads, seconds in the options' phases) of every logged step after
    ``after``."""
    lines = (case / "postProcessing" / "coupling.dat").read_text().splitlines()
    names = lines[0].lstrip("#").split()
    data = np.array([[float(v) for v in line.split()] for line in lines[1:]])
    col = {n: i for i, n in enumerate(names)}
    data = data[data[:, col["time"]] > after + 1e-9]
    return np.column_stack([data[:, col["time"]], data[:, col["nParticles"]],
                            sum(data[:, col[p]] for p in PHASES)])


@pytest.mark.slow
@pytest.mark.solver
def test_each_option_is_forked_alone_and_priced_from_its_own_log(tmp_path):
    parent = tmp_path / "parent"
    stirred_tiny(parent, BEADS, {"initial_flow": "none", "insertion_duration": 0.004,
                                 "end_time": 0.02}, {"write_interval": 0.01, "dump_interval": 0.01})
    proc = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "run",
                           str(parent), "--np", "1"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    record = measure(parent, tmp_path / "work", AT, steps=STEPS, n_procs=1, rounds=1)
    json.dumps(record)  # the record is plain JSON
    step_s = {}
    for name in WINDOWS:
        rows = _steps(tmp_path / "work" / name, float(AT))
        assert len(rows) == STEPS  # the window ran its steps, each logged once
        assert (rows[:, 1] == BEADS).all()  # every bead of the parent, none inserted
        step_s[name] = rows[SKIP_STEPS:, 2].mean()
        assert record["windows"][name]["option_s"] == pytest.approx(step_s[name],
                                                                    rel=1e-12)
    for option, against in PRICED_AGAINST.items():
        expect = max(0.0, (step_s[option] - step_s[against]) / BEADS)
        assert record["option_core_s_per_bead_step"][option] == pytest.approx(expect,
                                                                              rel=1e-12)
    # each fork ran with its option on, the base with none of them
    props = {n: (tmp_path / "work" / n / "constant" / "couplingProperties").read_text()
             for n in WINDOWS}
    assert "Basset" in props["basset"] and "Basset" not in props["base"]
    assert "Pinelli" in props["turbulent_drag"] and "Pinelli" not in props["base"]
    spin = (tmp_path / "work" / "spin_coupling" / "in.liggghts.resume").read_text()
    assert "implicit" not in spin.split("couple/cfd/force")[1].splitlines()[0]
    run = json.loads((tmp_path / "work" / "basset" / "run.json").read_text())
    assert run["status"] == "complete" and run["forked_from"]["time"] == float(AT)


def test_rounds_combine_by_their_median_with_its_standard_error():
    rounds = [{"step_s": s, "step_s_se": 0.001, "option_s": s / 10, "option_s_se": 1e-4,
               "beads": 10.0} for s in (0.5, 0.9, 0.6)]
    out = combined(rounds)
    assert out["step_s"] == 0.6 and out["beads"] == 10.0
    sd = np.std([0.5, 0.9, 0.6], ddof=1)
    assert out["step_s_se"] == pytest.approx(1.2533 * sd / np.sqrt(3), rel=1e-12)
    assert out["option_s_se"] == pytest.approx(1.2533 * sd / 10 / np.sqrt(3), rel=1e-12)


def test_the_check_prices_each_option_against_its_own_base_window():
    """Priced: rate x beads / ranks; measured: the option's phases less its base's;
    tolerance: twice their combined standard error."""
    w = {name: {"option_s": 1.0, "option_s_se": 0.003, "beads": 1000.0} for name in WINDOWS}
    w["basset"]["option_s"] = 1.1
    rates = {k: 0.0 for k in PRICED_AGAINST} | {"basset": 2.0e-4}
    out = check(rates, w, n_procs=2)
    assert out["basset"]["priced_s"] == pytest.approx(0.1, rel=1e-12)
    assert out["basset"]["measured_s"] == pytest.approx(0.1, rel=1e-9)
    assert out["basset"]["tolerance_s"] == pytest.approx(2 * np.hypot(0.003, 0.003))
    assert out["basset"]["within"] and out["spin_coupling"]["within"]
    w["spin_coupling"]["option_s"] = 1.05  # 0.05 s measured, none priced
    assert not check(rates, w, n_procs=2)["spin_coupling"]["within"]
