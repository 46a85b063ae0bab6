"""What each option the cost estimate prices adds to a coupling step, at tank scale.

Why: the base rates (``cost.estimate.DEFAULT_RATES``) come from the thesis preset's own
force set; a case that turns on the turbulent drag, the implicit virtual mass, the Basset
history or the spin coupling costs more per bead, and ``check`` must say how much. Each
option is run alone, forked from the same checkpoint of a real thesis run (its suspended
charge, its mesh and step), for the same window as the base; the solver's coupling log
times every phase of every step, so the rows are read from it, not timed around the
process. An option's rate is what its window spends in the phases options work in (the
forces and the exchange) less the same in the window it is priced against (the turbulent
drag runs on the implicit virtual mass, the spin on the explicit drag it needs), in
core-seconds per bead. Each window runs in turn with the others, ``rounds`` times.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from stirtank_orchestrator.case_model import CaseSpec, load
from stirtank_orchestrator.case_model.io import dumps, validate
from stirtank_orchestrator.contracts import CASE_FILE
from stirtank_orchestrator.ert.store import atomic_path
from stirtank_orchestrator.launch.run_case import run_case
from stirtank_orchestrator.runner.checkpoint import COUPLING_LOG
from stirtank_orchestrator.runner.progress import read_coupling_log
from stirtank_orchestrator.sweep.fork import fork_case

#: window -> its case changes (dotted keys) from the parent's; each is forked alone
WINDOWS: dict[str, dict[str, Any]] = {
    "base": {},
    "implicit_virtual_mass": {"models.virtual_mass": True,
                              "models.virtual_mass_form": "implicit"},
    "turbulent_drag": {"models.virtual_mass": True, "models.virtual_mass_form": "implicit",
                       "models.turbulent_drag": "Pinelli"},
    "basset": {"models.basset": True},
    # the spin coupling needs the explicit particle drag, and that a shorter interval
    # (Table 8's 2D): its price is taken against that set-up without the spin
    "explicit_drag": {"models.implicit_particle_drag": False, "numerics.cfd_dt": 5.0e-4},
    "spin_coupling": {"models.implicit_particle_drag": False, "numerics.cfd_dt": 5.0e-4,
                      "models.spin_coupling": True},
}
#: priced option -> the window it is priced against
PRICED_AGAINST: dict[str, str] = {
    "implicit_virtual_mass": "base", "turbulent_drag": "implicit_virtual_mass",
    "basset": "base", "spin_coupling": "explicit_drag"}
PHASES = ("tDEM", "tLocate", "tVoidfraction", "tForces", "tExchange", "tFluid")
#: the phases an option works in: the force models, and what goes to and from LIGGGHTS
#: (spin and torque). The DEM and the liquid run the same algorithms with any of them, and
#: their step-to-step spread (~10 % of a step between rounds here) would hide costs of ~1 %
OPTION_PHASES = ("tForces", "tExchange")
#: steps left out at the start of each window: LIGGGHTS' neighbour lists, the first
#: touch of the fields, the Basset history filling
SKIP_STEPS = 3


def member_spec(parent: CaseSpec, name: str, changes: dict[str, Any], t_fork: float,
                steps: int) -> CaseSpec:
    """The parent's case with ``changes`` (dotted keys), run ``steps`` coupling steps past
    ``t_fork``, writing no dumps or fields on the way (the checkpoint at the end only)."""
    data = parent.model_dump(mode="json")
    for key, value in changes.items():
        section, field = key.split(".")
        data[section][field] = value
    data["name"] = f"{parent.name}-{name}"
    end = round(t_fork + steps * float(data["numerics"]["cfd_dt"]), 9)
    data["schedule"]["end_time"] = end
    data["numerics"].update(dump_interval=end, write_interval=end)
    return validate(data, f"the {name} window")


def window(case: Path, t_fork: float) -> dict[str, float]:
    """Mean seconds of a whole coupling step and of each phase over the window's steps
    after ``t_fork`` (the first SKIP_STEPS left out), and the beads in."""
    rows = [r for r in read_coupling_log(case / COUPLING_LOG) if r["time"] > t_fork + 1e-9]
    kept = rows[SKIP_STEPS:]
    if not kept:
        raise ValueError(f"{case}: no coupling steps after t = {t_fork} beyond the first "
                         f"{SKIP_STEPS}")
    out = {k: float(np.mean([r[k] for r in kept])) for k in PHASES}
    step = np.array([sum(r[k] for k in PHASES) for r in kept])
    out["step_s"] = float(step.mean())
    # standard error of that mean (steps taken as independent: the phases' times carry
    # no slow drift over a window of tens of steps at a steady suspension)
    out["step_s_se"] = float(step.std(ddof=1) / np.sqrt(len(step))) if len(step) > 1 else 0.0
    option = np.array([sum(r[k] for k in OPTION_PHASES) for r in kept])
    out["option_s"] = float(option.mean())
    out["option_s_se"] = float(option.std(ddof=1) / np.sqrt(len(option))) \
        if len(option) > 1 else 0.0
    out["beads"] = float(np.mean([r["nParticles"] for r in kept]))
    out["steps"] = len(kept)
    return out


def run_window(parent: Path, work: Path, name: str, changes: dict[str, Any], at: str,
               steps: int, n_procs: int) -> dict[str, float]:
    """Fork ``parent`` at ``at`` into ``work/name`` with ``changes`` and run ``steps``
    coupling steps; the window's timings."""
    spec = load(parent / CASE_FILE)
    t_fork = float(at)
    case = work / name
    if case.exists():
        shutil.rmtree(case)
    case.mkdir(parents=True)
    member = member_spec(spec, name, changes, t_fork, steps)
    (case / CASE_FILE).write_text(dumps(member))
    fork_case(parent, case, member, n_procs, at=t_fork)
    run_case(case, member, n_procs, echo=lambda _: None, resume=True)
    return window(case, t_fork)


def option_rates(rows: dict[str, dict[str, float]], n_procs: int) -> dict[str, float]:
    """Core-seconds per bead and step each option adds: its phases (OPTION_PHASES) less
    those of the window it is priced against."""
    return {option: max(0.0, (rows[option]["option_s"] - rows[against]["option_s"])
                        * n_procs / rows[option]["beads"])
            for option, against in PRICED_AGAINST.items()}


def measure(parent: Path, work: Path, at: str, steps: int = 30, n_procs: int = 2,
            rounds: int = 3) -> dict[str, Any]:
    """Every window from ``parent``'s checkpoint ``at``, ``rounds`` times in turn (so a
    slow spell of the machine falls on every window alike), and the rates they give (the
    record ``stirtank bench option-costs`` writes)."""
    runs: dict[str, list[dict[str, float]]] = {name: [] for name in WINDOWS}
    for _ in range(rounds):
        for name, changes in WINDOWS.items():
            runs[name].append(run_window(parent, work, name, changes, at, steps, n_procs))
    rows = {name: combined(found) for name, found in runs.items()}
    return {"parent": parent.name, "checkpoint": float(at), "steps": steps,
            "skip_steps": SKIP_STEPS, "n_procs": n_procs, "rounds": rounds, "windows": rows,
            "priced_against": PRICED_AGAINST,
            "option_core_s_per_bead_step": option_rates(rows, n_procs)}


def combined(found: list[dict[str, float]]) -> dict[str, float]:
    """One window's rounds: the median of each mean, and for the whole step and the
    option's phases the standard error of that median (1.2533 sigma / sqrt(n) of the
    rounds' means; one round: its own)."""
    out: dict[str, Any] = {k: float(np.median([w[k] for w in found])) for k in found[0]}
    for key in ("step_s", "option_s"):
        values = np.array([w[key] for w in found])
        if len(values) > 1:
            out[f"{key}_se"] = float(1.2533 * values.std(ddof=1) / np.sqrt(len(values)))
        out[f"rounds_{key}"] = [float(v) for v in values]
    return out


def check(rates: dict[str, float], windows: dict[str, dict[str, float]],
          n_procs: int) -> dict[str, dict[str, float | bool]]:
    """Each option's extra seconds per step as priced by ``rates`` (measured elsewhere)
    against what ``windows`` measured, with the tolerance their noise allows: twice the
    combined standard error of the two windows' means."""
    out: dict[str, dict[str, float | bool]] = {}
    for option, against in PRICED_AGAINST.items():
        w, base = windows[option], windows[against]
        priced = rates[option] * w["beads"] / n_procs
        measured = w["option_s"] - base["option_s"]
        tol = 2.0 * float(np.hypot(w["option_s_se"], base["option_s_se"]))
        out[option] = {"priced_s": priced, "measured_s": measured, "tolerance_s": tol,
                       "within": bool(abs(priced - measured) <= tol)}
    return out


def write_record(record: dict[str, Any], out: Path) -> Path:
    """``out`` (JSON), written whole or not at all."""
    with atomic_path(out) as tmp:
        tmp.write_text(json.dumps(record, indent=2) + "\n")
    return out
