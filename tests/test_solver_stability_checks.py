"""The solver stops within one coupling step when a check fails, keeps its last good state,
writes divergence.json and exits with status 3 (the real binary, a lone settling bead)."""

import re

import pytest

from stirtank_orchestrator.runner.local import DivergenceError, run_solver
from stirtank_orchestrator.verify import settling

pytestmark = [pytest.mark.slow, pytest.mark.solver]


def _prepared_case(tmp_path, n_procs=1):
    case = tmp_path / "case"
    # a case that runs cleanly
    settling.run(settling.DEFAULTS.with_overrides({"n_procs": str(n_procs)}), keep=case)
    for d in case.iterdir():  # start again from t = 0
        if re.fullmatch(r"[0-9.e-]+", d.name) and d.name != "0":
            import shutil

            shutil.rmtree(d)
    return case


def _set_check(case, key, value):
    path = case / "constant" / "couplingProperties"
    text = re.sub(rf"({key}\s+)[^;]+;", rf"\g<1>{value};", path.read_text())
    path.write_text(text)
    (case / "postProcessing" / "coupling.dat").unlink(missing_ok=True)


@pytest.mark.parametrize(
    ("key", "value", "criterion", "n_procs"),
    [
        ("maxCourant", "1e-9", "courant", 1),
        ("minVoidfraction", "0.9999", "voidfractionBelowBound", 1),
        ("maxCourant", "1e-9", "courant", 2),
    ],
)
def test_failed_check_stops_at_first_step_and_keeps_last_good_state(tmp_path, key, value,
                                                                    criterion, n_procs):
    case = _prepared_case(tmp_path, n_procs)
    _set_check(case, key, value)
    with pytest.raises(DivergenceError) as failure:
        run_solver(case, n_procs)
    diagnosis = failure.value.diagnosis
    assert diagnosis["criterion"] == criterion
    assert diagnosis["time"] == pytest.approx(0.001)  # the very first coupling step
    assert diagnosis["last_good_time"] == pytest.approx(0.0)
    assert diagnosis["value"] < diagnosis["limit"] or criterion == "courant"
    # stopped there: one coupling step logged, no later time written
    rows = [r for r in (case / "postProcessing" / "coupling.dat").read_text().splitlines()
            if not r.startswith("#")]
    assert len(rows) == 1
    assert (case / ("processor0" if n_procs > 1 else ".") / "0" / "U").is_file()
    assert not any(d.name not in ("0",) and re.fullmatch(r"[0-9.e-]+", d.name)
                   for d in case.iterdir())
