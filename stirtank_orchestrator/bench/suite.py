"""``make bench``: every benchmark figure (docs/benchmark.md), into bench/results.{json,md}.

Per scene: case generation (timed), then ``repeats`` times, each on a fresh copy of the
written case: coupled np 1, coupled np 2, LIGGGHTS alone, CFD alone, over the same window.
``BENCH_QUICK=1``: demo only, one repeat, a shorter window. ``BENCH_SCENES=a,b``: only
those scenes, measured anew and merged into the existing bench/results.json (the other
scenes keep their figures and the date they were measured).
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from typing import Any

from stirtank_orchestrator.bench import metrics, timing
from stirtank_orchestrator.bench.host import machine
from stirtank_orchestrator.bench.profile import iteration_note
from stirtank_orchestrator.bench.scenes import (
    INSERT_STEPS,
    QUICK_WINDOW,
    SCENES,
    THESIS_WINDOW,
    WINDOW,
    bench_spec,
)
from stirtank_orchestrator.bench.tables import TARGETS
from stirtank_orchestrator.case_model import plan
from stirtank_orchestrator.cost.estimate import fluid_iteration_weight, pressure_solves
from stirtank_orchestrator.runner.progress import read_coupling_log


def bench_scene(scene: str, work: Path, repeats: int, window: int, np2: bool = True,
                echo: Any = print) -> dict[str, Any]:
    from stirtank_orchestrator.case.writer import write_case
    from stirtank_orchestrator.flow.spinup import develop_flow

    spec = bench_spec(scene, window)
    pl = plan(spec)
    n = round(spec.numerics.cfd_dt / pl.dem_dt)
    t_start = INSERT_STEPS * spec.numerics.cfd_dt
    base = work / scene / "written"
    t0 = time.perf_counter()
    written = write_case(base, spec, n_procs=2)
    generation = time.perf_counter() - t0
    develop_flow(base, spec, 2, echo=lambda line: None)  # into base/0, shared by the copies
    echo(f"{scene}: {pl.n_particles} particles planned, {written.mesh.cells} cells, written in "
         f"{generation:.1f} s; window {window} coupling steps x {n} DEM steps")
    runs: dict[str, list[float]] = {"coupled_np1": [], "coupled_np2": [], "dem": [], "cfd": []}
    split_rows: list[dict[str, float]] = []
    split_rows_np2: list[dict[str, float]] = []
    for r in range(repeats):
        c1 = timing.fresh_copy(base, work / scene / f"np1-{r}")
        runs["coupled_np1"].append(timing.coupled(c1, 1, t_start))
        rows = read_coupling_log(c1 / "postProcessing" / "coupling.dat")
        split_rows += [row for row in rows if row["time"] > t_start + 1e-12]
        if np2:
            c2 = timing.fresh_copy(base, work / scene / f"np2-{r}")
            runs["coupled_np2"].append(timing.coupled(c2, 2, t_start))
            rows2 = read_coupling_log(c2 / "postProcessing" / "coupling.dat")
            split_rows_np2 += [row for row in rows2 if row["time"] > t_start + 1e-12]
        dem_seconds, _ = timing.dem_alone(timing.fresh_copy(base, work / scene / f"dem-{r}"),
                                          spec)
        runs["dem"].append(dem_seconds)
        cfd_case = timing.fresh_copy(base, work / scene / f"cfd-{r}")
        runs["cfd"].append(timing.cfd_alone(cfd_case, spec, t_start))
        echo(f"  repeat {r + 1}: " + ", ".join(f"{k} {v[-1]:.2f} s" for k, v in runs.items()
                                                if v))
    med = {k: metrics.median(v) for k, v in runs.items() if v}
    iterations, note = iteration_note(scene, c1 / "log.stirtankDemFoam", cfd_case / "log.cfd")
    # particle-steps: the count the coupling log holds for each timed coupling step
    particles = metrics.median([r["nParticles"] for r in split_rows])
    dem_steps = window * n
    split = metrics.phase_split(split_rows)
    return {
        "scene": scene, "n_particles_planned": pl.n_particles,
        "n_particles_in_window": particles, "cells": written.mesh.cells,
        "window_coupling_steps": window, "dem_steps_per_coupling_step": n,
        "case_generation_s": generation, "runs_s": runs,
        **metrics.scene_figures(med, particles, dem_steps, split,
                                metrics.phase_split(split_rows_np2) if np2 else None,
                                runs if np2 else None),
        "n_outer_correctors": spec.numerics.n_outer_correctors,
        "pressure_solves_per_outer": pressure_solves(spec.numerics),
        "fluid_iteration_weight": fluid_iteration_weight(spec.numerics),
        "iterations": iterations, "iteration_note": note,
    }


def _force_costs(work: Path) -> tuple[Any, str]:
    try:
        from stirtank_orchestrator.bench.forces import force_cost_rows  # type: ignore
    except ImportError as err:
        return None, f"stirtank_orchestrator.bench.forces not importable ({err})"
    try:
        return force_cost_rows(work / "forces"), ""
    except Exception as err:  # the forces engineer's code: record, do not stop the bench
        return None, f"force_cost_rows() failed: {err}"


def hot_spots(scene: dict[str, Any]) -> list[str]:
    """Plain-words diagnosis of each missed target from the phase split."""
    out = [scene["iteration_note"]] if scene.get("iteration_note") else []
    split = scene["phase_split"]
    top = sorted(split.items(), key=lambda kv: -kv[1]["share"])[:3]
    shares = ", ".join(f"{k} {v['share']:.0%}" for k, v in top)
    name = scene["scene"]
    if scene["coupling_overhead"] > 0.15:
        glue = sum(split[k]["share"] for k in ("locate", "void_fraction", "forces",
                                                 "exchange"))
        out.append(f"{name}: coupling overhead {scene['coupling_overhead']:.0%} > 15 %; "
                   f"coupling phases (locate + void fraction + forces + exchange) take "
                   f"{glue:.0%} of a step; largest phases: {shares}")
    steps_goal = TARGETS["particle_steps_per_second_per_core"][0]
    if scene["particle_steps_per_second_per_core"] < steps_goal:
        out.append(f"{name}: {scene['particle_steps_per_second_per_core']:.3g} particle-steps"
                   f"/s/core < {steps_goal:g}; LIGGGHTS alone does "
                   f"{scene['dem_alone_particle_steps_per_second']:.3g}; largest phases: "
                   f"{shares}")
    efficiency_goal = TARGETS["parallel_efficiency_np2"][0]
    if scene.get("parallel_efficiency_np2", 1.0) < efficiency_goal:
        # what each phase loses against perfect halving, largest first
        two = scene.get("phase_split_np2", {})
        lost = sorted(((two[k]["seconds_per_step"] - v["seconds_per_step"] / 2, k)
                       for k, v in split.items() if k in two), reverse=True)[:3]
        worst = ", ".join(f"{k} {split[k]['seconds_per_step']:.3g} -> "
                          f"{two[k]['seconds_per_step']:.3g} s/step" for _, k in lost)
        out.append(f"{name}: parallel efficiency {scene['parallel_efficiency_np2']:.0%} < "
                   f"{efficiency_goal:.0%}; np 1 -> np 2 (rank 0), the phases furthest from "
                   f"halving: {worst}")
        if "floor_parallel_efficiency_np2" in scene:
            out.append(f"{name}: on this host the floor itself scales np 1 -> np 2 at "
                       f"{scene['floor_parallel_efficiency_np2']:.0%} (LIGGGHTS alone "
                       f"{scene['dem_alone_parallel_efficiency_np2']:.0%}, CFD alone "
                       f"{scene['cfd_alone_parallel_efficiency_np2']:.0%}), the bound of "
                       "the coupled run's efficiency while the coupling sits at the floor")
    return out


def machine_rates(scene: dict[str, Any]) -> dict[str, Any]:
    """Per-core rates of the moving thesis scene at np 2 (``stirtank check``'s cost
    estimate reads them from bench/rates.json): fluid cell-iterations, DEM particle-steps
    and coupled particles per second and core."""
    split = scene.get("phase_split_np2") or scene["phase_split"]
    ranks = 2 if scene.get("phase_split_np2") else 1
    beads, cells = scene["n_particles_in_window"], scene["cells"]
    coupling = sum(split[k]["seconds_per_step"] for k in metrics.COUPLING_PHASES)
    return {
        # in the rates' iterations of 4 pressure solves (cost.estimate.fluid_iteration_weight)
        "cfd_cell_iterations_per_core_s": cells * scene["n_outer_correctors"]
        * scene.get("fluid_iteration_weight", 1.0)
        / (split["fluid"]["seconds_per_step"] * ranks),
        "dem_particle_steps_per_core_s": beads * scene["dem_steps_per_coupling_step"]
        / (split["dem"]["seconds_per_step"] * ranks),
        "coupling_particles_per_core_s": beads / (coupling * ranks),
        "source": f"make bench, scene {scene['scene']} at np {ranks}",
    }


#: a run of thesis-550rpm past its insertion (its folder), for the scenes taken from it
THESIS_RUN_ENV = "BENCH_THESIS_RUN"
#: a comma-separated subset of the scenes to measure (the rest kept from results.json)
SCENES_ENV = "BENCH_SCENES"


def selected_scenes(raw: str) -> set[str] | None:
    """The scenes named in ``BENCH_SCENES`` (None: every scene); an unknown name is
    refused before anything runs."""
    from stirtank_orchestrator.bench.from_run import RUN_SCENES
    from stirtank_orchestrator.exit_status import BadInput

    names = {n.strip() for n in raw.split(",") if n.strip()}
    if not names:
        return None
    known = set(SCENES) | set(RUN_SCENES)
    if names - known:
        raise BadInput(f"{SCENES_ENV} = {raw!r}: unknown scene(s) "
                       f"{', '.join(sorted(names - known))}; allowed: {', '.join(sorted(known))}")
    return names


def merged(previous: dict[str, Any], results: dict[str, Any]) -> dict[str, Any]:
    """The scenes just measured over those of an earlier results.json, with the summary
    figures rebuilt from all of them; what only a whole bench measures (post-processing,
    force costs) is kept from the earlier one."""
    out = dict(previous)
    scenes = {**previous.get("scenes", {}), **results["scenes"]}
    out.update({"machine": results["machine"], "repeats": results["repeats"],
                "scenes": {}, "figures": [], "phase_split": {}})
    out.pop("phase_split_np2", None)
    for name, r in scenes.items():
        _add_scene(out, name, r)
    if "postprocess_particle_frames_per_second" in previous:
        out["figures"].append({"name": "postprocess_particle_frames_per_second",
                               "scene": "thesis", "value":
                               previous["postprocess_particle_frames_per_second"]["value"]})
    for key in ("failed", "scene_notes"):
        kept = {k: v for k, v in previous.get(key, {}).items() if k not in results["scenes"]}
        kept.update(results.get(key, {}))
        if kept:
            out[key] = kept
        else:
            out.pop(key, None)
    return out
FIGURES = ("coupling_overhead", "coupling_share_of_dem", "particle_steps_per_second_per_core",
           "parallel_efficiency_np2", "parallel_efficiency_np2_of_medians",
           "floor_parallel_efficiency_np2", "case_generation_s")


def _add_scene(results: dict[str, Any], scene: str, r: dict[str, Any]) -> None:
    results["scenes"][scene] = r
    results["phase_split"][scene] = r["phase_split"]
    if r.get("phase_split_np2"):
        results.setdefault("phase_split_np2", {})[scene] = r["phase_split_np2"]
    for key in FIGURES:
        if key in r:
            results["figures"].append({"name": key, "scene": scene, "value": r[key],
                                       "dem_steps": r["dem_steps_per_coupling_step"]})


def run_scenes(results: dict[str, Any], work: Path, repeats: int, window: int, quick: bool,
               echo: Any = print, only: set[str] | None = None) -> None:
    """The scenes taken from a real thesis run (bench.from_run), when one is named."""
    from stirtank_orchestrator.bench.from_run import RUN_SCENES, bench_run_scene

    if quick:
        return
    run = os.environ.get(THESIS_RUN_ENV, "")
    for scene in RUN_SCENES:
        if only is not None and scene not in only:
            continue
        if not run:
            results.setdefault("scene_notes", {})[scene] = (
                f"not measured: set {THESIS_RUN_ENV} to a thesis-550rpm run past its "
                "insertion (its suspended charge is what these scenes time)")
            continue
        try:
            r = bench_run_scene(scene, Path(run), work, repeats,
                                min(window, THESIS_WINDOW), echo=echo)
        except Exception as err:  # record the scene as missing, keep the others
            results.setdefault("failed", {})[scene] = str(err)[-1000:]
            echo(f"{scene}: failed: {err}")
            continue
        _add_scene(results, scene, r)


def _summaries(results: dict[str, Any]) -> None:
    """The per-figure dicts, the rates and the hot spots, from the scenes."""
    for rated in ("thesis-run", "thesis-moving"):  # a real run's state first
        if rated in results["scenes"]:
            results["rates"] = machine_rates(results["scenes"][rated])
            break
    for key in ("coupling_overhead", "coupling_share_of_dem",
                "particle_steps_per_second_per_core", "parallel_efficiency_np2"):
        results[key] = {s: r[key] for s, r in results["scenes"].items() if key in r}
    results["hot_spots"] = [h for r in results["scenes"].values() for h in hot_spots(r)]


def run_bench(out: Path, work: Path, quick: bool, echo: Any = print,
              only: set[str] | None = None) -> dict[str, Any]:
    """Every scene (or those in ``only``, merged into out/results.json) into
    out/results.{json,md}."""
    import json

    from stirtank_orchestrator.ert.throughput import ring_concentration_throughput

    scenes = ["demo"] if quick else [s for s in SCENES if only is None or s in only]
    repeats = 1 if quick else 3
    window = QUICK_WINDOW if quick else WINDOW
    results: dict[str, Any] = {"machine": machine(), "repeats": repeats, "quick": quick,
                               "scenes": {}, "figures": [], "phase_split": {}}
    for scene in scenes:
        # the thesis-size scene over a shorter window: its coupling steps take ~0.5 s
        big = scene.startswith("thesis")
        try:
            r = bench_scene(scene, work, repeats,
                            min(window, THESIS_WINDOW) if big else window, echo=echo)
        except Exception as err:  # record the scene as missing, keep the others
            results.setdefault("failed", {})[scene] = str(err)[-1000:]
            echo(f"{scene}: failed: {err}")
            continue
        _add_scene(results, scene, r)
    run_scenes(results, work, repeats, window, quick, echo, only)
    for r in results["scenes"].values():
        r["measured"] = results["machine"].get("date") or time.strftime("%Y-%m-%d")
    previous = out / "results.json"
    if only is not None and previous.is_file():
        results = merged(json.loads(previous.read_text()), results)
        _summaries(results)
        results["machine"]["load_average_end"] = [round(x, 2) for x in os.getloadavg()]
        from stirtank_orchestrator.bench.tables import write

        write(results, out)
        return results
    post = ring_concentration_throughput(repeats=3)
    results["postprocess_particle_frames_per_second"] = {"scene": "thesis (62,904 "
                                                         "synthetic particles)", "value": post}
    results["figures"].append({"name": "postprocess_particle_frames_per_second",
                               "scene": "thesis", "value": post})
    _summaries(results)
    rows, missing = _force_costs(work)
    results["force_costs"] = rows
    if missing:
        results["force_costs_missing"] = missing
    results["machine"]["load_average_end"] = [round(x, 2) for x in os.getloadavg()]
    from stirtank_orchestrator.bench.tables import write

    write(results, out)
    return results


def main() -> int:  # pragma: no cover - `make bench`
    import tempfile

    from stirtank_orchestrator.exit_status import BadInput, ExitStatus

    quick = os.environ.get("BENCH_QUICK", "") not in ("", "0")
    try:
        only = selected_scenes(os.environ.get(SCENES_ENV, ""))
    except BadInput as err:
        print(f"make bench: {err}", file=sys.stderr)
        return int(ExitStatus.BAD_INPUT)
    with tempfile.TemporaryDirectory(prefix="stirtank-bench-") as tmp:
        work = Path(os.environ.get("BENCH_WORK", tmp))
        results = run_bench(Path("bench"), work, quick, only=only)
    from stirtank_orchestrator.bench.tables import PAGE, fill_page

    filled = not quick and PAGE.is_file() and fill_page(PAGE, results)
    print("wrote bench/results.json and bench/results.md"
          + (f", the table in {PAGE}" if filled else ""))
    return int(ExitStatus.DONE)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
