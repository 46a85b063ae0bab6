"""bench/results.json and bench/results.md from the measured figures.

Why one writer: the markdown is the JSON rendered, so the two never disagree.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

#: figure -> (target, True when larger is better); the coupled figures' are the scaling
#: targets (docs/benchmark.md)
TARGETS = {"coupling_overhead": (0.15, False),
           "coupling_share_of_dem": (0.15, False),
           "particle_steps_per_second_per_core": (2e6, True),
           "parallel_efficiency_np2": (0.85, True),
           "postprocess_particle_frames_per_second": (1e7, True)}
#: at 10 DEM steps per coupling step the DEM does a fifth of the work per step: the
#: coupling may take up to half of it
COUPLING_SHARE_AT_10 = 0.5


def target(name: str, dem_steps: float | None = None) -> tuple[float, bool] | None:
    """The target of a figure (the coupling's share depends on the DEM steps per step)."""
    if name == "coupling_share_of_dem" and dem_steps is not None and dem_steps < 50:
        return COUPLING_SHARE_AT_10, False
    return TARGETS.get(name)
COST_ACCURACY = ("Error against run time: `stirtank sweep cost-accuracy` (docs/sweeps.md) "
                 "measures the accuracy each speed lever costs.")


def met(name: str, value: float, dem_steps: float | None = None) -> bool | None:
    goal = target(name, dem_steps)
    if goal is None:
        return None
    limit, larger = goal
    return value >= limit if larger else value <= limit


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


def _figure_rows(results: dict[str, Any]) -> list[str]:
    lines = ["| figure | scene | value | target | met |", "|---|---|---|---|---|"]
    for row in results["figures"]:
        goal_of = target(row["name"], row.get("dem_steps"))
        ok = met(row["name"], row["value"], row.get("dem_steps"))
        goal = "" if goal_of is None else ("≥ " if goal_of[1] else "≤ ") + _fmt(goal_of[0])
        lines.append(f"| `{row['name']}` | {row['scene']} | {_fmt(row['value'])} | {goal} | "
                     f"{'' if ok is None else ('yes' if ok else 'no')} |")
    return lines


def _phase_rows(results: dict[str, Any]) -> list[str]:
    lines: list[str] = []
    for scene, split in results.get("phase_split", {}).items():
        two = results.get("phase_split_np2", {}).get(scene)
        lines += ["", f"Time split per coupling step, `{scene}` (coupling log, rank 0):", ""]
        if two:
            lines += ["| phase | np 1 s/step | share | np 2 s/step | share |",
                      "|---|---|---|---|---|"]
            lines += [f"| {k} | {v['seconds_per_step']:.3g} | {v['share']:.0%} | "
                      f"{two[k]['seconds_per_step']:.3g} | {two[k]['share']:.0%} |"
                      for k, v in split.items()]
        else:
            lines += ["| phase | np 1 s/step | share |", "|---|---|---|"]
            lines += [f"| {k} | {v['seconds_per_step']:.3g} | {v['share']:.0%} |"
                      for k, v in split.items()]
    return lines


def _force_and_note_rows(results: dict[str, Any]) -> list[str]:
    lines = ["", "Force costs:", ""]
    forces = results.get("force_costs")
    if isinstance(forces, list) and forces:
        keys = list(forces[0])
        lines += ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
        lines += ["| " + " | ".join(_fmt(r[k]) for k in keys) + " |" for r in forces]
    else:
        lines.append(f"- missing: {results.get('force_costs_missing', 'no rows')}")
    if results.get("hot_spots"):
        lines += ["", "Targets missed, and where the time goes:", ""]
        lines += [f"- {h}" for h in results["hot_spots"]]
    notes = [results[k] for k in ("timing_note", "force_costs_note") if results.get(k)]
    notes += [f"`{s}`: {n}" for s, n in results.get("scene_notes", {}).items()]
    if notes:
        lines += ["", "Notes:", ""] + [f"- {n}" for n in notes]
    return lines


def markdown(results: dict[str, Any], cost_accuracy: dict[str, Any] | None = None) -> str:
    """The results table; ``cost_accuracy`` (bench/cost_accuracy.json) adds the lever table."""
    m = results["machine"]
    lines = [
        "# Benchmark results", "",
        f"Machine: {m['cpu']}, {m['cores']} cores, load average {m['load_average']} at the "
        f"start ({m['note']}). Medians of {results['repeats']} runs; "
        "`parallel_efficiency_np2` is the median of each repeat's own np 1 / (2 x np 2), "
        "its two runs timed back to back (`_of_medians`: the ratio of the medians).", "",
        *_figure_rows(results), *_phase_rows(results), *_force_and_note_rows(results)]
    tail, table = COST_ACCURACY, []
    if cost_accuracy is not None:
        from stirtank_orchestrator.bench.cost_accuracy import markdown as lever_table

        tail += (f" Measured (`bench/cost_accuracy.md`; {cost_accuracy.get('measure', '')}, "
                 f"reference `{cost_accuracy['reference']}`):")
        table = ["", lever_table(cost_accuracy)]
    lines += ["", tail, *table, ""]
    return "\n".join(lines)


def write(results: dict[str, Any], folder: Path) -> tuple[Path, Path]:
    folder.mkdir(parents=True, exist_ok=True)
    js, md = folder / "results.json", folder / "results.md"
    js.write_text(json.dumps(results, indent=2) + "\n")
    if results.get("rates"):  # what `stirtank check` prices a run with
        (folder / "rates.json").write_text(json.dumps(results["rates"], indent=2) + "\n")
    lever = folder / "cost_accuracy.json"
    md.write_text(markdown(results, json.loads(lever.read_text()) if lever.is_file() else None))
    return js, md


BEGIN, END = "<!-- bench-table:begin -->", "<!-- bench-table:end -->"


#: the page whose table ``make bench`` refreshes (between BEGIN and END)
PAGE = Path("docs") / "benchmark.md"


def fill_page(page: Path, results: dict[str, Any]) -> bool:
    """The figures table of ``results`` between the bench markers of ``page``; False when
    the page lacks them."""
    text = page.read_text(encoding="utf-8")
    if BEGIN not in text or END not in text:
        return False
    body = markdown(results).split("\n", 2)[2]  # without the page title
    head, rest = text.split(BEGIN, 1)
    page.write_text(f"{head}{BEGIN}\n{body.rstrip()}\n\nFull results: `bench/results.md`.\n"
                    f"{END}{rest.split(END, 1)[1]}", encoding="utf-8")
    return True
