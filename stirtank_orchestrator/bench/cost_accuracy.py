"""The lever table of the `cost-accuracy` sweep: error and speed-up of each speed lever.

``stirtank bench cost-accuracy SWEEP_DIR [--out bench/cost_accuracy]``
reads a finished sweep folder the way `stirtank report` does (post-processing members that
have dumps and no results), and writes ``<out>.json`` and ``<out>.md``.

Why SI and DI are kept, not only the error: Eq. 67 is the mean of the signed SI and DI
errors, and a member that mixes worse raises SI and lowers DI, so the two can cancel; the
table shows both differences beside it. The speed-up is the reference's core-seconds over
the member's (run.json: initial flow + coupled run, the mesh not counted), and the error is
recomputed from the stored SI/DI by :func:`rows`, so the JSON and every table built from it
agree.
"""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path
from typing import Any

from stirtank_orchestrator.contracts import CASE_FILE, INIT_DIR, MESH_FILE
from stirtank_orchestrator.indexes import relative_error

_EXEC = re.compile(r"^ExecutionTime = ([\d.eE+-]+) s", re.MULTILINE)
#: case key -> (lever name, how its value reads)
LEVERS: dict[str, tuple[str, Any]] = {
    "numerics.mesh_size": ("mesh", lambda v: f"{1000 * v:g} mm cells"),
    "numerics.mesh_level": ("mesh", str),
    "numerics.dem_dt_rayleigh_fraction": ("DEM step", lambda v: f"{v:g} x Rayleigh"),
    "numerics.dem_dt": ("DEM step", lambda v: f"{v:.3g} s"),
    "particles.youngs_modulus": ("stiffness", lambda v: f"Y = {v / 1e6:g} MPa"),
    "schedule.initial_flow": ("initial flow", str),
}


def lever(settings: dict[str, Any]) -> tuple[str, str]:
    """(lever, value) of a member from the keys it sets; the reference sets none."""
    named = [(LEVERS[k][0], LEVERS[k][1](v)) for k, v in settings.items() if k in LEVERS]
    if not named:
        return "reference", "-"
    return " + ".join(n for n, _ in named), ", ".join(v for _, v in named)


def cpu_seconds(case: Path) -> float:
    """CPU seconds of the initial flow and the coupled solver (the last ``ExecutionTime`` of
    each OpenFOAM log; LIGGGHTS runs inside the solver's process). Why beside wall time: on
    a shared machine wall time also counts the waits for a core."""
    total = math.nan
    for log in [*sorted((case / INIT_DIR).glob("log.*")), case / "log.stirtankDemFoam"]:
        found = _EXEC.findall(log.read_text(errors="replace")) if log.is_file() else []
        if found:
            total = (0.0 if math.isnan(total) else total) + float(found[-1])
    return total


def _member(run: Any) -> dict[str, Any]:
    from stirtank_orchestrator.case_model import load, plan
    from stirtank_orchestrator.report.accuracy import run_cost

    wall, core, sim, _ = run_cost(run.run)
    name, value = lever(run.settings)
    row: dict[str, Any] = {"name": run.name, "lever": name, "value": value,
                           "status": (run.run or {}).get("status", "not run"),
                           "n_procs": (run.run or {}).get("n_procs"),
                           "wall_time_s": wall, "core_seconds": core, "simulated_time": sim,
                           "cpu_seconds": cpu_seconds(run.path)}
    if (run.path / CASE_FILE).is_file():
        row["dem_dt"] = plan(load(run.path)).dem_dt
    mesh = run.path / MESH_FILE
    if mesh.is_file():
        row["cells"] = json.loads(mesh.read_text()).get("check", {}).get("cells")
    if run.results is not None:
        avg = run.results["average"]
        n = int(avg["n_frames"])
        ss = run.results["steady_state"]
        times = run.results["frames"]["time"]  # post's: timestep x the plan's DEM step
        row.update(
            SI=float(avg["mean_of_indexes"]["SI"]), DI=float(avg["mean_of_indexes"]["DI"]),
            SI_sem=float(avg["std_of_indexes"]["SI"]) / math.sqrt(n),
            DI_sem=float(avg["std_of_indexes"]["DI"]) / math.sqrt(n),
            n_frames=n, steady=bool(ss["steady"]),
            window_s=[float(times[int(ss["start"])]), float(times[int(ss["stop"]) - 1])])
    return row


def merge_repeats(data: dict[str, Any], repeats: list[dict[str, Any]]) -> dict[str, Any]:
    """Cost = the least over the repeats (the run least slowed by other work on a shared
    machine); SI and DI must agree (a member is deterministic), else ValueError."""
    by_name = [{m["name"]: m for m in r["members"]} for r in repeats]
    for m in data["members"]:
        others = [b[m["name"]] for b in by_name if m["name"] in b]
        for o in others:
            for key in ("SI", "DI"):
                if _finite(m.get(key), o.get(key)) and not math.isclose(m[key], o[key],
                                                                       rel_tol=1e-9):
                    raise ValueError(f"member {m['name']}: {key} {m[key]!r} in one repeat, "
                                     f"{o[key]!r} in another: the runs are not the same")
        for key in ("wall_time_s", "core_seconds", "cpu_seconds"):
            values = [x[key] for x in [m, *others] if _finite(x.get(key))]
            m[f"{key}_repeats"] = values
            if values:
                m[key] = min(values)
    data["repeats"] = 1 + len(repeats)
    data["rows"] = rows(data)
    return data


def collect(sweep_dir: Path) -> dict[str, Any]:
    """The figures of every member of a sweep folder (post-processing where needed)."""
    from stirtank_orchestrator.report.inputs import load_sweep

    sweep = load_sweep(sweep_dir, post=True)
    if sweep.reference is None:
        raise ValueError(f"{sweep_dir}: sweep.json names no reference member; the lever "
                         "table needs one (a numerical sweep's `reference = ...`)")
    data = {"sweep": sweep.name, "folder": str(sweep_dir), "reference": sweep.reference,
            "measure": "Eq. 67 with the reference member's SI and DI (mean of per-frame "
                       "indexes over the steady window of `stirtank post`)",
            "members": [_member(m) for m in sweep.members]}
    data["rows"] = rows(data)
    return data


def rows(data: dict[str, Any]) -> list[dict[str, Any]]:
    """Each member with ``error_percent`` (Eq. 67 vs the reference), ``dSI_percent``,
    ``dDI_percent`` (signed, member vs reference), ``scatter_percent`` (Eq. 67 of one
    standard error of the member's SI and DI: a floor, frames are correlated) and
    ``speed_up`` (reference core-seconds / member core-seconds; ``speed_up_cpu`` the same
    with CPU seconds)."""
    members = data["members"]
    ref = next((m for m in members if m["name"] == data["reference"]), None)
    if ref is None:
        raise ValueError(f"reference {data['reference']!r} is not among the members "
                         f"{[m['name'] for m in members]}")
    out = []
    for m in members:
        row = dict(m)
        row["speed_up"] = _ratio(ref.get("core_seconds"), m.get("core_seconds"))
        row["speed_up_cpu"] = _ratio(ref.get("cpu_seconds"), m.get("cpu_seconds"))
        if _finite(m.get("SI"), m.get("DI"), ref.get("SI"), ref.get("DI")) and ref["SI"] and \
                ref["DI"]:
            row["error_percent"] = relative_error(m["SI"], m["DI"], ref["SI"], ref["DI"])
            row["dSI_percent"] = 100.0 * (m["SI"] - ref["SI"]) / ref["SI"]
            row["dDI_percent"] = 100.0 * (m["DI"] - ref["DI"]) / ref["DI"]
            if _finite(m.get("SI_sem"), m.get("DI_sem")):
                row["scatter_percent"] = 50.0 * (m["SI_sem"] / abs(ref["SI"])
                                                 + m["DI_sem"] / abs(ref["DI"]))
        else:
            row["error_percent"] = math.nan
        out.append(row)
    return out


def _finite(*values: Any) -> bool:
    return all(isinstance(v, (int, float)) and math.isfinite(v) for v in values)


def _ratio(a: Any, b: Any) -> float:
    return a / b if _finite(a, b) and b > 0 else math.nan


def _num(v: Any, spec: str = ".0f") -> str:
    return format(v, spec) if _finite(v) else "-"


def _pct(v: Any) -> str:
    return f"{v + 0.0:+.2f}" if _finite(v) else "-"  # + 0.0: no "-0.00"


def markdown(data: dict[str, Any]) -> str:
    """The lever table (rows recomputed from the members' figures)."""
    lines = ["| member | lever | value | cells | Δt_DEM s | error % (Eq. 67) | ΔSI % | ΔDI % | "
             "± % | core-s | speed-up | CPU s | speed-up (CPU) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows(data):
        scatter = r.get("scatter_percent")
        if r.get("status", "complete") != "complete":
            r["value"] = f"{r['value']} ({r['status']})"
        lines.append(
            f"| `{r['name']}` | {r['lever']} | {r['value']} | {_num(r.get('cells'))} | "
            f"{_num(r.get('dem_dt'), '.3g')} | {_pct(r['error_percent'])} | "
            f"{_pct(r.get('dSI_percent'))} | {_pct(r.get('dDI_percent'))} | "
            f"{f'{scatter:.1f}' if _finite(scatter) else '-'} | "
            f"{r['core_seconds']:.0f} | {r['speed_up']:.2f} | {_num(r.get('cpu_seconds'))} | "
            f"{_num(r.get('speed_up_cpu'), '.2f')} |"
            if _finite(r.get("core_seconds"), r.get("speed_up")) else
            f"| `{r['name']}` | {r['lever']} | {r['value']} | {_num(r.get('cells'))} | "
            f"{_num(r.get('dem_dt'), '.3g')} | - | - | - | - | - | - | - | - |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:  # pragma: no cover - run by hand
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep_dir", type=Path)
    ap.add_argument("--repeat", type=Path, action="append", default=[],
                    help="another run of the same sweep: costs are the least of the repeats")
    ap.add_argument("--out", type=Path, default=Path("bench/cost_accuracy"))
    args = ap.parse_args(argv)
    from stirtank_orchestrator.bench.host import machine

    data = collect(args.sweep_dir)
    if args.repeat:
        data = merge_repeats(data, [collect(d) for d in args.repeat])
    data["machine"] = machine()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".json").write_text(json.dumps(data, indent=2) + "\n")
    m = data["machine"]
    args.out.with_suffix(".md").write_text(
        f"# Error against run time: `stirtank sweep {data['sweep']}`\n\n{data['measure']}; "
        f"reference `{data['reference']}`. Costs: the least of {data.get('repeats', 1)} "
        f"run(s) of the sweep, np 1, on {m['cpu']} ({m['cores']} cores, load average "
        f"{m['load_average']} at the end: shared). ± %: Eq. 67 of one standard error of the "
        f"member's SI and DI over its window (frames are correlated: a floor).\n\n"
        f"{markdown(data)}\n")
    print(markdown(data))


if __name__ == "__main__":  # pragma: no cover
    main()
