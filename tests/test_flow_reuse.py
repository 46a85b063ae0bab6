"""``stirtank run --flow-from DONOR``: a fresh run takes another case's developed liquid flow.

What must hold, by construction: only a donor written like this case in every key the
liquid reads may give its flow (the beads' keys may differ, nothing else); the case's 0/
fields are the donor's last initial-flow fields byte for byte; run.json's initial flow is
the donor's record (Np, Nq, convergence) with no seconds spent here; the donor is only read;
a refusal comes before anything is written."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import tomli_w
import tomllib
from stirred_cases import stirred_tiny

from stirtank_orchestrator.case_model import from_preset
from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.contracts import INIT_DIR
from stirtank_orchestrator.ert.readers import latest_foam_time
from stirtank_orchestrator.exit_status import ExitStatus
from stirtank_orchestrator.flow.reuse import BEAD_ONLY, liquid_differences


def _changed(name: str, **sections: dict[str, object]) -> dict[str, object]:
    data = from_preset(name).model_dump(mode="json")
    for section, keys in sections.items():
        data[section].update(keys)
    return validate(data).model_dump(mode="json")


def test_the_thesis_force_variants_share_one_liquid_flow():
    vm = from_preset("thesis-550rpm-pinelli-vm")
    for donor in ("thesis-550rpm", "thesis-550rpm-pinelli"):
        assert liquid_differences(vm, from_preset(donor).model_dump(mode="json")) == []


@pytest.mark.parametrize("section, keys", [
    ("particles", {"diameter": 0.0025}), ("models", {"drag": "DiFelice"}),
    ("numerics", {"dem_dt": 1e-5}), ("schedule", {"end_time": 9.0}),
    ("schedule", {"insertion_duration": 0.5}), ("numerics", {"dump_interval": 0.1}),
])
def test_what_only_the_beads_read_may_differ(section, keys):
    spec = from_preset("thesis-550rpm")
    assert liquid_differences(spec, _changed("thesis-550rpm", **{section: keys})) == []


@pytest.mark.parametrize("section, keys, key", [
    ("impeller", {"rpm": 625.0}, "impeller.rpm"),
    ("numerics", {"cfd_dt": 5e-4}, "numerics.cfd_dt"),
    ("models", {"turbulence": "kEpsilon"}, "models.turbulence"),
    ("fluid", {"viscosity": 2e-3}, "fluid.viscosity"),
    ("schedule", {"spinup_time": 3.0}, "schedule.spinup_time"),
    ("numerics", {"mesh_level": "medium"}, "numerics.mesh_level"),
])
def test_whatever_the_liquid_reads_must_match(section, keys, key):
    spec = from_preset("thesis-550rpm")
    assert key in liquid_differences(spec, _changed("thesis-550rpm", **{section: keys}))
    assert not key.startswith(BEAD_ONLY) or key == "models.turbulence"


def _run(case: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "run", str(case),
                           "--np", "1", *extra], capture_output=True, text=True, check=False)


def _tiny(case: Path, **models: object) -> None:
    stirred_tiny(case, 20, {"initial_flow": "steady", "steady_iterations": 60,
                            "insertion_duration": 0.002, "end_time": 0.004},
                 {"write_interval": 0.004, "dump_interval": 0.004})
    if models:
        text = (case / "case.toml").read_text()
        data = tomllib.loads(text)
        data.setdefault("models", {}).update(models)
        (case / "case.toml").write_text(tomli_w.dumps(data))


@pytest.mark.slow
@pytest.mark.solver
def test_a_run_takes_the_donors_flow_and_leaves_the_donor_alone(tmp_path):
    donor = tmp_path / "donor"
    _tiny(donor)
    done = _run(donor)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    donor_flow = json.loads((donor / "run.json").read_text())["initial_flow"]
    last = latest_foam_time(donor / INIT_DIR, "U")
    assert last is not None and last.name == "60"
    before = {p: p.read_bytes() for p in last.iterdir() if p.is_file()}

    other = tmp_path / "other-forces"
    _tiny(other, drag="DiFelice", saffman=False)
    done = _run(other, "--flow-from", str(donor))
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert "initial flow: the developed flow of" in done.stdout, done.stdout[-3000:]
    assert not (other / INIT_DIR).exists()  # nothing developed here
    for name in ("U", "p", "k", "epsilon", "nut"):
        assert (other / "0" / name).read_bytes() == (last / name).read_bytes()
    record = json.loads((other / "run.json").read_text())
    flow = record["initial_flow"]
    assert record["estimate"]["initial_flow_s"] == 0.0  # nothing to develop here
    assert record["estimate"]["wall_s"] == record["estimate"]["coupled_s"]
    assert flow["reused_from"] == str(donor.resolve()) and flow["seconds"] == 0.0
    assert flow["donor_seconds"] == donor_flow["seconds"]
    for key in ("method", "final_time", "impeller", "converged", "check"):
        assert flow[key] == donor_flow[key]
    assert {p: p.read_bytes() for p in last.iterdir() if p.is_file()} == before


@pytest.mark.slow
@pytest.mark.solver
def test_a_donor_with_another_liquid_is_refused_before_anything_is_written(tmp_path):
    donor = tmp_path / "donor"
    _tiny(donor)
    assert _run(donor).returncode == 0
    faster = tmp_path / "faster"
    _tiny(faster)
    data = tomllib.loads((faster / "case.toml").read_text())
    data.setdefault("impeller", {})["rpm"] = 600.0
    (faster / "case.toml").write_text(tomli_w.dumps(data))
    done = _run(faster, "--flow-from", str(donor))
    assert done.returncode == ExitStatus.BAD_INPUT
    assert "--flow-from" in done.stderr + done.stdout and "impeller.rpm" in done.stderr
    assert sorted(p.name for p in faster.iterdir()) == ["case.toml"]


def test_flow_from_is_refused_with_resume_and_without_a_donors_run(tmp_path):
    case = tmp_path / "tank"
    _tiny(case)
    done = _run(case, "--resume", "--flow-from", str(tmp_path / "none"))
    assert done.returncode == ExitStatus.BAD_INPUT and "--resume" in done.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    done = _run(case, "--flow-from", str(empty))
    assert done.returncode == ExitStatus.BAD_INPUT
    assert "--flow-from" in done.stderr and "run.json" in done.stderr
    assert sorted(p.name for p in case.iterdir()) == ["case.toml"]
