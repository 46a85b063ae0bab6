"""When a forked member has averaged enough.

Why a rule instead of a fixed end time: a member's transient after its change and its
indexes' correlation are its own, and the study needs each mean to a stated precision
(to tell the sign of a change from the base) at the least cost. After each stretch the
member is post-processed with the MSER window (``ert.steady.mser_steady_state``): it
stops when the window is steady, ``min_time`` has passed since the fork and both 95 %
half-widths are at most their targets, each over at least ``min_n_eff`` correlation times
(with fewer, the correlation time itself is too uncertain: Table 8's forked 2B gave
DI +- 0.263, 0.008 and 0.054 at three judgements 0.5 s apart, the last at n_eff 2.8),
or when ``max_time`` has passed (the cap). Every
judgement is appended to the member's ``stop.json``: the report splits its cost from it.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case.run_record import read_run
from stirtank_orchestrator.contracts import RESULTS_FILE
from stirtank_orchestrator.exit_status import RunFailed
from stirtank_orchestrator.sweep.state import STOP_FILE

#: simulated times within this of a limit count as reaching it (the last step's round-off)
TIME_EPS = 1e-6


def _post(case: Path, log: Any) -> dict[str, Any]:
    from stirtank_orchestrator.ert.store import read_results

    argv = [sys.executable, "-m", "stirtank_orchestrator.cli", "post", str(case),
            "--steady", "mser"]
    rc = subprocess.run(argv, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                        check=False).returncode
    if rc != 0:
        raise RunFailed(f"{case}: stirtank post --steady mser exited {rc} while judging the "
                        f"stop rule; see {case / 'log.stirtank-run'}")
    return read_results(case / RESULTS_FILE)


def verdict(results: dict[str, Any], stop: dict[str, Any], t_fork: float,
            end_time: float) -> dict[str, Any]:
    """The stop rule on one post-processing result (see the module's docstring)."""
    ss, u = results["steady_state"], results["uncertainty"]
    hw = {k: float(u[k]["half_width"]) for k in ("SI", "DI")}
    n_eff = {k: float(u[k].get("n_eff", float("inf"))) for k in hw}
    elapsed = end_time - t_fork
    few = [k for k in hw if n_eff[k] < float(stop.get("min_n_eff", 0.0))]
    met = bool(ss["steady"]) and not few and all(hw[k] <= float(stop["targets"][k])
                                                 for k in hw)
    if met and elapsed >= float(stop["min_time"]) - TIME_EPS:
        reason = "half-widths met the targets"
    elif elapsed >= float(stop["max_time"]) - TIME_EPS:
        reason = "cap reached"
    else:
        reason = ""
    return {"end_time": end_time, "since_fork": elapsed, "steady": bool(ss["steady"]),
            "window_start": float(ss["t_start"]), "half_widths": hw, "n_eff": n_eff,
            "means": {k: float(u[k]["mean"]) for k in hw}, "done": bool(reason),
            "reason": reason or _waiting(bool(ss["steady"]), few, hw, stop)}


def _waiting(steady: bool, few: list[str], hw: dict[str, float],
             stop: dict[str, Any]) -> str:
    """Every condition the member still misses, so its log says why it goes on."""
    wide = [f"{k} ± {hw[k]:.3g} > {float(stop['targets'][k]):g}" for k in hw
            if hw[k] > float(stop["targets"][k])]
    missing = (["the MSER window is not steady"] if not steady else []) + \
        ([f"too few correlation times in the window ({', '.join(few)}: n_eff < "
          f"{float(stop['min_n_eff']):g})"] if few else []) + \
        ([f"half-width wider than its target ({', '.join(wide)})"] if wide else [])
    return "; ".join(missing) or f"before min_time ({float(stop['min_time']):g} s)"


def judge(case: Path, stop: dict[str, Any], t_fork: float, log: Any) -> dict[str, Any]:
    """Post-process ``case`` and apply the rule; the verdict is appended to stop.json."""
    end = float(read_run(case)["simulated_time"])  # type: ignore[arg-type]
    v = verdict(_post(case, log), stop, t_fork, end)
    path = case / STOP_FILE
    record = json.loads(path.read_text()) if path.is_file() else {
        "rule": stop, "fork_time": t_fork, "judgements": []}
    record["judgements"].append(v)
    record["done"], record["reason"] = v["done"], v["reason"]
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(record, indent=2))
    tmp.replace(path)
    log.write(f"# stop rule at t = {end:g} s: {v['reason']} (SI ± {v['half_widths']['SI']:.3g},"
              f" DI ± {v['half_widths']['DI']:.3g})\n")
    log.flush()
    return v


def next_end_time(end: float, stop: dict[str, Any], t_fork: float) -> float:
    """The next stretch's end: ``step`` further, never past the cap."""
    return min(end + float(stop["step"]), t_fork + float(stop["max_time"]))
