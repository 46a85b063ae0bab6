"""Everything ERT-like for one run (``stirtank post DIR``), into DIR/post/results.h5 + summary.

Data flow: dumps → per-frame X[P, R] (and virtual-ERT tomograms) → per-frame indexes →
steady-state window → both time-averaging orders → comparison with the thesis's experiment.
The case file is read as the validated case (``case_model.load``): the ERT layout, the DEM time
step of the plan (also when the case gives it as a Rayleigh fraction) and the impeller
speed; options given on the command line win. Without a case file, or with one that is
refused, the dumps are still post-processed with the options and the thesis's defaults,
and the summary says why (the ERT planes must come from the case file's own ``[tank]`` and
``[ert]`` when it has them: results on other planes would be another measurement).
Frames are independent, so under MPI each rank takes a round-robin share and rank 0
gathers them back into timestep order: the results equal the serial run bit for bit.
Nothing is written unless every step succeeded. scipy and h5py are imported only when a
run is actually post-processed, so ``stirtank --help`` stays fast.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from stirtank_orchestrator.case_model import CaseSpec, SpecError, load, plan, read_raw
from stirtank_orchestrator.case_model.model import Ert, Tank
from stirtank_orchestrator.contracts import CASE_FILE, PLAN_FILE, RESULTS_FILE, SUMMARY_FILE
from stirtank_orchestrator.ert.experiment import (
    DEFAULT_RPM,
    experiment_reference,
    tomogram_indexes,
)
from stirtank_orchestrator.ert.layout import ErtLayout
from stirtank_orchestrator.ert.parallel import my_share, world_comm
from stirtank_orchestrator.ert.readers import find_dumps, read_liggghts_dump
from stirtank_orchestrator.ert.rings import (
    particle_volume,
    ring_concentrations,
    validate_particles,
)
from stirtank_orchestrator.ert.steady import detect_steady_state, mser_steady_state
from stirtank_orchestrator.ert.uncertainty import mean_with_half_width, mser_truncation
from stirtank_orchestrator.indexes import (
    INDEX_NAMES,
    mixing_indexes,
    relative_error,
    time_averaged_indexes,
)

DEFAULT_DUMP_GLOB = "DEM/post/dump*.liggghts"
DEFAULT_DEM_DT = 2e-5  # thesis Table 7


@dataclass(frozen=True)
class PostOptions:
    dump_glob: str = DEFAULT_DUMP_GLOB
    radial: str = "centre"
    virtual_ert: bool = True
    xt: float | None = None
    solid_internals_volume: float = 0.0
    dem_dt: float | None = None
    n_window: int = 30
    drift_tol: float = 0.02
    rpm: int | None = None
    skip_empty: bool = True  # a dump before the first bead is in holds none
    foam_case: str | None = None  # relative to the run; None: "CFD" if it has voidfraction
    steady_rule: str = "drift"  # "mser": the window starts where MSER-5 ends the transient


# case file ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class RunCase:
    """What post takes from a run's case file."""

    layout: ErtLayout
    spec: CaseSpec | None = None  # the validated case; None: no case file, or a refused one
    text: str = ""  # the file as read, kept in results.h5's provenance
    dem_dt: float | None = None  # the plan's DEM step (plan.json's when there is no spec)
    dem_dt_source: str = ""
    problem: str | None = None  # why the case file was not used


def layout_of(tank: Tank, ert: Ert) -> ErtLayout:
    """The ERT layout of a case's validated ``[tank]`` and ``[ert]``."""
    return ErtLayout(tank_radius=tank.radius, liquid_height=tank.liquid_height,
                     plane_heights=tuple(sorted(ert.planes)), slab_thickness=ert.slab_thickness,
                     n_rings=ert.rings, ring_spacing=ert.ring_spacing)


def _written_dem_dt(run_dir: Path) -> dict[str, Any]:
    """The DEM step of the case as last written (plan.json), if the folder has one."""
    try:
        dt = json.loads((run_dir / PLAN_FILE).read_text()).get("dem_dt")
    except (OSError, ValueError, AttributeError):
        return {}
    if isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0:
        return {"dem_dt": float(dt), "dem_dt_source": f"{PLAN_FILE} (the case as last written)"}
    return {}


def _refused_layout(path: Path, refusal: SpecError) -> ErtLayout:
    """The ERT layout of a refused case file: its own ``[tank]`` and ``[ert]``, each checked
    by its model alone. Refused when those cannot be read: results on the thesis's planes
    would not be the ones the case asks for."""
    try:
        data = read_raw(path)
        tank = Tank.model_validate(data.get("tank", {}))
        ert = Ert.model_validate(data.get("ert", {}))
    except (SpecError, ValidationError, AttributeError):
        raise ValueError(f"{refusal}\nstirtank post places the ERT planes by the case file's "
                         f"[tank] and [ert]; fix them (`stirtank check {path.parent}`)") from None
    return layout_of(tank, ert)


def read_case(run_dir: Path) -> RunCase:
    """The run's case as post uses it; without a usable case file, the thesis's defaults
    (and the DEM step of plan.json when the case was written) with the reason why."""
    path = Path(run_dir) / CASE_FILE
    if not path.is_file():
        return RunCase(ErtLayout.default(), problem=f"no {CASE_FILE}: the thesis's ERT layout",
                       **_written_dem_dt(Path(run_dir)))
    text = path.read_text(errors="replace")
    try:
        spec = load(path)
    except SpecError as exc:
        first = str(exc.issues[0]) if exc.issues else str(exc)
        more = f" (and {len(exc.issues) - 1} more)" if len(exc.issues) > 1 else ""
        return RunCase(_refused_layout(path, exc), text=text,
                       problem=f"{CASE_FILE} refused: {first}{more}; the ERT layout of "
                               "its [tank] and [ert]",
                       **_written_dem_dt(Path(run_dir)))
    return RunCase(layout_of(spec.tank, spec.ert), spec, text, plan(spec).dem_dt,
                   f"{CASE_FILE} (the plan's DEM step)")


# per-frame work ----------------------------------------------------------------------------
def process_frames(
    files: Sequence[str],
    layout: ErtLayout,
    options: PostOptions,
    rank: int = 0,
    size: int = 1,
) -> list[tuple[int, dict[str, Any]]]:
    """(file index, frame result) for this rank's share of ``files``."""
    with one_blas_thread():
        return _process_frames(files, layout, options, rank, size)


def one_blas_thread() -> Any:
    """BLAS on one thread: BLAS blocks its sums by its thread count, and under mpirun each
    rank gets fewer threads than a serial run, so the same frame came out 1 ulp apart.
    With one thread every frame's numbers are fixed by construction."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")


def _process_frames(
    files: Sequence[str],
    layout: ErtLayout,
    options: PostOptions,
    rank: int,
    size: int,
) -> list[tuple[int, dict[str, Any]]]:
    from stirtank_orchestrator.ert.virtual_ert import VirtualErt  # scipy: only when used

    vert = VirtualErt(layout) if options.virtual_ert else None
    out = []
    for i in my_share(len(files), rank, size):
        frames = read_liggghts_dump(files[i])
        if len(frames) != 1:
            raise ValueError(f"{files[i]}: expected one frame per dump file, got {len(frames)}")
        fr = frames[0]
        if fr.n == 0:
            if options.skip_empty:
                continue
            raise ValueError(f"{files[i]}: empty frame (0 particles); drop --keep-empty to "
                             "skip such frames")
        if fr.diameters is None:
            raise ValueError(f"{files[i]}: dump has no 'radius' (or 'diameter') column")
        pos, d = validate_particles(fr.positions, fr.diameters, layout)
        res: dict[str, Any] = {
            "timestep": fr.timestep,
            "n_particles": fr.n,
            "particle_volume": particle_volume(d),
            "X": ring_concentrations(pos, d, layout, radial=options.radial),  # type: ignore[arg-type]
        }
        if vert is not None:
            res["tomograms"] = vert.tomograms(pos, d)
        out.append((i, res))
    return out


def _gather(local: list[tuple[int, dict[str, Any]]], comm: Any | None):
    if comm is None:
        return local
    parts = comm.gather(local, root=0)
    if comm.Get_rank() != 0:
        return None
    return sorted((item for part in parts for item in part), key=lambda t: t[0])


# assembling ---------------------------------------------------------------------------------
def check_options(case: RunCase, options: PostOptions, n_dumps: int,
                  window_given: bool = False) -> None:
    """The options against the run they post-process: BadInput naming the option and the
    range it allows (a speed, a DEM step or a volume the run does not have would give
    numbers that look right and are not)."""
    from stirtank_orchestrator.exit_status import BadInput

    if window_given and options.n_window > n_dumps:
        raise BadInput(f"--window = {options.n_window}: the run has {n_dumps} dump(s); "
                       f"allowed: 2 to {n_dumps}")
    spec = case.spec
    if options.rpm and spec is not None and spec.impeller is not None and \
            int(spec.impeller.rpm) != int(options.rpm):
        raise BadInput(f"--rpm = {options.rpm}: the run turned at {spec.impeller.rpm:g} RPM "
                       f"({CASE_FILE} impeller.rpm); allowed: {int(spec.impeller.rpm)}, or "
                       "leave it out")
    if options.dem_dt and case.dem_dt and \
            abs(options.dem_dt - case.dem_dt) > 1e-9 * case.dem_dt:
        raise BadInput(f"--dt = {options.dem_dt:g}: the run's DEM step is {case.dem_dt:g} s "
                       f"({case.dem_dt_source}), and its dumps count steps of that size; "
                       f"allowed: {case.dem_dt:g}, or leave it out")
    if options.solid_internals_volume >= case.layout.liquid_volume:
        raise BadInput(f"--solid-internals-volume = {options.solid_internals_volume:g} m3: "
                       f"not less than the liquid's {case.layout.liquid_volume:.4g} m3; "
                       f"allowed: [0, {case.layout.liquid_volume:.4g}) m3 (the baffles' and "
                       "impeller's volume)")


def post_process(
    run_dir: str | Path, options: PostOptions | None = None, comm: Any | None = "auto",
    window_given: bool = False,
) -> dict[str, Any] | None:
    """Compute all results for a run; returns them on rank 0 (None on other ranks)."""
    options = options or PostOptions()
    run = Path(run_dir)
    if not run.is_dir():
        raise ValueError(f"run directory {run} does not exist")
    case = read_case(run)
    layout = case.layout
    files = find_dumps(str(run / options.dump_glob))
    if not files:
        raise ValueError(f"no particle dumps match {run / options.dump_glob}")
    check_options(case, options, len(files), window_given)
    if comm == "auto":
        comm = world_comm()
    rank, size = (comm.Get_rank(), comm.Get_size()) if comm is not None else (0, 1)
    local = process_frames(files, layout, options, rank, size)
    merged = _gather(local, comm)
    if merged is None:
        return None
    if not merged:
        raise ValueError("every frame was empty; nothing to post-process")
    with one_blas_thread():
        results = assemble(merged, files, layout, options, case)
    results["frames"]["skipped_empty"] = len(files) - len(merged)
    field = void_fraction_results(run, layout, options, results["X_t"]["value"])
    if field is not None:
        results["void_fraction"] = field
    return results


def void_fraction_results(
    run: Path, layout: ErtLayout, options: PostOptions, xt: float
) -> dict[str, Any] | None:
    """X[P, R] from the CFD void-fraction field per written time, plus both averages over
    the last ``n_window`` times. Skipped when the default folder has no such field."""
    from stirtank_orchestrator.ert.readers import foam_time_dirs, read_void_fraction_series
    from stirtank_orchestrator.ert.rings import ring_concentrations_from_field

    case_dir = run / (options.foam_case or "CFD")
    if options.foam_case is None and not (case_dir.is_dir() and foam_time_dirs(case_dir)):
        return None
    times, c, v, fields = read_void_fraction_series(case_dir)
    X = np.stack([ring_concentrations_from_field(c, v, eps, layout) for eps in fields])
    win = slice(max(0, len(times) - options.n_window), len(times))
    avg = time_averaged_indexes(X[win], xt, times=times[win])
    return {
        "time": times,
        "X": X,
        "indexes": {k: np.array([mixing_indexes(x, xt)[k] for x in X]) for k in INDEX_NAMES},
        "average": {
            "n_frames": avg["n_frames"],
            "window": np.array(avg["window"]),
            "index_of_mean": avg["index_of_mean"],
            "mean_of_indexes": avg["mean_of_indexes"],
            "std_of_indexes": avg["std_of_indexes"],
        },
    }


def _dem_step(options: PostOptions, case: RunCase) -> tuple[float, str]:
    if options.dem_dt:
        return float(options.dem_dt), "given (--dt)"
    if case.dem_dt:
        return case.dem_dt, case.dem_dt_source
    return DEFAULT_DEM_DT, f"default {DEFAULT_DEM_DT:g} s (thesis Table 7)"


def _true_fraction(pvol: np.ndarray, liquid: float, options: PostOptions) -> tuple[float, str]:
    if options.xt is not None:
        xt, source = float(options.xt), "given (--xt)"
    else:
        xt, source = float(pvol.max() / liquid), "max particle volume over frames / liquid"
    if not (math.isfinite(xt) and 0 < xt < 1):
        raise ValueError(f"X_t = {xt!r} ({source}); need 0 < X_t < 1")
    return xt, source


def _speed(options: PostOptions, case: RunCase) -> tuple[int, str]:
    if options.rpm:
        return int(options.rpm), "given (--rpm)"
    if case.spec is not None and case.spec.impeller is not None:
        return int(case.spec.impeller.rpm), f"{CASE_FILE} impeller.rpm"
    return DEFAULT_RPM, "default, the thesis's experiment"


def _virtual_ert(rows: list[dict[str, Any]], win: slice, xt: float, layout: ErtLayout,
                 times: np.ndarray) -> dict[str, Any]:
    tomo = np.stack([r["tomograms"] for r in rows])
    vi = tomogram_indexes(tomo[win], xt, layout, times=times[win])
    return {
        "tomograms": tomo,
        "X_zones_mean": vi["X_zones"].mean(axis=0),
        "index_of_mean": vi["rings"]["index_of_mean"],
        "mean_of_indexes": vi["rings"]["mean_of_indexes"],
        "std_of_indexes": vi["rings"]["std_of_indexes"],
        "elements": {k: vi["elements"][k] for k in
                     ("index_of_mean", "mean_of_indexes", "std_of_indexes")},
    }


def _experiment(results: dict[str, Any], rpm: int) -> dict[str, Any] | None:
    """Eq. 67 against the experiment at ``rpm`` (None where the thesis measured none)."""
    try:
        ref = experiment_reference(rpm)
    except ValueError:
        return None
    m = results["average"]["mean_of_indexes"]
    comp: dict[str, Any] = {"rpm": rpm, "SI_exp": ref["SI"], "DI_exp": ref["DI"],
                            "relative_error": relative_error(m["SI"], m["DI"], ref["SI"],
                                                             ref["DI"])}
    if "virtual_ert" in results:
        v = results["virtual_ert"]["mean_of_indexes"]
        comp["relative_error_virtual_ert"] = relative_error(v["SI"], v["DI"], ref["SI"],
                                                            ref["DI"])
    return comp


def _insertion_end(case: RunCase) -> float | None:
    """When the last bead is in (s), from the case file; None without one."""
    if case.spec is None:
        return None
    sch = case.spec.schedule
    return float(sch.insertion_start + sch.insertion_duration)


def assemble(
    merged: list[tuple[int, dict[str, Any]]],
    files: Sequence[str],
    layout: ErtLayout,
    options: PostOptions,
    case: RunCase,
) -> dict[str, Any]:
    rows = [r for _, r in merged]
    timesteps = np.array([r["timestep"] for r in rows], dtype=np.int64)
    dt, dt_source = _dem_step(options, case)
    times = timesteps * dt
    X = np.stack([r["X"] for r in rows])
    liquid = layout.liquid_volume - options.solid_internals_volume
    xt, xt_source = _true_fraction(np.array([r["particle_volume"] for r in rows]), liquid,
                                   options)
    per = [mixing_indexes(x, xt) for x in X]
    series = {k: np.array([p[k] for p in per]) for k in INDEX_NAMES}
    rule = mser_steady_state if options.steady_rule == "mser" else detect_steady_state
    # no window, steady or not, reaches back into the insertion: beads still entering
    # are not a suspension (a record with no frame after it is judged whole, not steady)
    ends = _insertion_end(case)
    first = int(np.searchsorted(times, ends - 1e-9)) if ends is not None else 0
    during = times.size - first < 2  # (almost) every frame is before the last bead is in
    first = 0 if during else first
    ss = rule(
        times[first:], {"SI": series["SI"][first:], "DI": series["DI"][first:]},
        n_window=options.n_window, drift_tol=options.drift_tol,
    )
    ss = replace(ss, start=ss.start + first, stop=ss.stop + first,
                 steady=ss.steady and not during)
    win = slice(ss.start, ss.stop)
    avg = time_averaged_indexes(X[win], xt, times=times[win])
    results: dict[str, Any] = {
        "layout": layout.to_mapping(),
        "options": {k: v for k, v in asdict(options).items() if v is not None},
        "X_t": {"value": xt, "source": xt_source, "thesis_value": 0.0216,
                "liquid_volume": liquid},
        "dem_dt": {"value": dt, "source": dt_source},
        "frames": {
            "timestep": timesteps,
            "time": times,
            "file": np.array([Path(files[i]).name for i, _ in merged]),
            "n_particles": np.array([r["n_particles"] for r in rows]),
            "X": X,
            "indexes": series,
        },
        "steady_state": {**ss.to_mapping(), "insertion_end": ends},
        "uncertainty": _uncertainty(times, series, win),
        "average": {
            "n_frames": avg["n_frames"],
            "window": np.array(avg["window"]),
            "X_mean": X[win].mean(axis=0),
            "index_of_mean": avg["index_of_mean"],
            "mean_of_indexes": avg["mean_of_indexes"],
            "std_of_indexes": avg["std_of_indexes"],
        },
    }
    if options.virtual_ert:
        results["virtual_ert"] = _virtual_ert(rows, win, xt, layout, times)
    rpm, rpm_source = _speed(options, case)
    results["case"] = {"file": CASE_FILE, "validated": case.spec is not None,
                       "rpm": rpm, "rpm_source": rpm_source}
    if case.problem is not None:
        results["case"]["note"] = (f"{case.problem}; times use {dt_source}, the experiment "
                                   f"match {rpm} RPM ({rpm_source})")
    experiment = _experiment(results, rpm)
    if experiment is not None:
        results["experiment"] = experiment
    return results


# output ---------------------------------------------------------------------------------------
def _frame_notes(results: Mapping[str, Any]) -> list[str]:
    """Plain words for a case file not used, frames left out and slabs no bead reached."""
    notes = []
    note = results.get("case", {}).get("note")
    if note:
        notes.append(str(note))
    skipped = int(results["frames"].get("skipped_empty", 0))
    if skipped:
        notes.append(f"skipped {skipped} empty dump(s): written before the first bead was in")
    x = np.asarray(results["frames"]["X"])
    if x.size and not np.any(x > 0):
        notes.append("no bead reached any ERT slab in any frame: SI is 0 and DI undefined "
                     "(NaN); run longer, past the insertion and the fall to the planes")
    return notes


def _uncertainty(times: np.ndarray, series: Mapping[str, np.ndarray],
                 win: slice) -> dict[str, Any]:
    """SI's and DI's means over the window with 95 % half-widths that count the frames'
    correlation (``ert.uncertainty``), and where MSER-5 puts the transient's end."""
    out: dict[str, Any] = {
        k: mean_with_half_width(series[k][win]).to_mapping() for k in ("SI", "DI")}
    cut = max(mser_truncation(series[k]) for k in ("SI", "DI"))
    out["mser_start_frame"] = cut
    out["mser_start_time"] = float(times[min(cut, len(times) - 1)])
    return out


def _uncertainty_line(results: Mapping[str, Any]) -> list[str]:
    u = results.get("uncertainty")
    if not u:  # results written before the half-widths were recorded
        return []
    si, di = u["SI"], u["DI"]
    return [f"95 % half-widths (frames' correlation counted): SI {si['mean']:.4f} ± "
            f"{si['half_width']:.4f} (n_eff {si['n_eff']:.3g}), DI {di['mean']:.4f} ± "
            f"{di['half_width']:.4f} (n_eff {di['n_eff']:.3g}); MSER-5 transient ends at "
            f"t = {u['mser_start_time']:.4g} s"]


def _steady_test(results: Mapping[str, Any]) -> str:
    ss = results["steady_state"]
    if results.get("options", {}).get("steady_rule") == "mser":
        return (f"MSER-5 ends the transient inside the first half, >= {ss['n_window']} "
                "frames left")
    return f"drift over {ss['n_window']} frames <= {ss['drift_tol']}"


def summary_text(results: Mapping[str, Any]) -> str:
    ss = results["steady_state"]
    avg = results["average"]
    lines = [
        "stirtank post: ERT-style summary",
        f"frames: {len(results['frames']['timestep'])}, X_t = {results['X_t']['value']:.5f} "
        f"({results['X_t']['source']}; thesis 0.0216)",
        *_frame_notes(results),
        *([f"times: timestep × {results['dem_dt']['value']:.6g} s "
           f"({results['dem_dt']['source']})"] if "dem_dt" in results else []),
        f"steady: {ss['steady']} from t = {ss['t_start']:.4g} s to {ss['t_end']:.4g} s "
        f"({ss['n_frames']} frames; test: {_steady_test(results)})"
        + (f"; the last bead was in at t = {ss['insertion_end']:.4g} s, no window starts "
           "before" if ss.get("insertion_end") is not None else ""),
        "index        mean-of-frames ± std    index-of-mean",
    ]
    tail = _uncertainty_line(results)
    for k in INDEX_NAMES:
        lines.append(
            f"{k:<12} {avg['mean_of_indexes'][k]:>8.4f} ± {avg['std_of_indexes'][k]:<8.4f}"
            f"      {avg['index_of_mean'][k]:>8.4f}"
        )
    if "virtual_ert" in results:
        v = results["virtual_ert"]
        lines.append(
            f"virtual ERT: SI {v['mean_of_indexes']['SI']:.4f} ± {v['std_of_indexes']['SI']:.4f},"
            f" DI {v['mean_of_indexes']['DI']:.4f} ± {v['std_of_indexes']['DI']:.4f}, "
            f"Carletti {v['elements']['mean_of_indexes']['carletti']:.4f}"
        )
    if "void_fraction" in results:
        f = results["void_fraction"]["average"]["mean_of_indexes"]
        lines.append(f"void-fraction field: SI {f['SI']:.4f}, DI {f['DI']:.4f}")
    if "experiment" in results:
        e = results["experiment"]
        line = (
            f"experiment ({e['rpm']} RPM): SI {e['SI_exp']}, DI {e['DI_exp']}; "
            f"relative error (Eq. 67) {e['relative_error']:.1f} %"
        )
        if "relative_error_virtual_ert" in e:
            line += f", virtual ERT {e['relative_error_virtual_ert']:.1f} %"
        lines.append(line)
    return "\n".join(lines + tail) + "\n"


def write_outputs(run_dir: str | Path, results: Mapping[str, Any], case_text: str = "") -> Path:
    """DIR/post/results.h5 and DIR/post/summary.txt, each written atomically."""
    from stirtank_orchestrator.ert.store import atomic_path, write_results  # h5py: lazily

    h5 = write_results(Path(run_dir) / RESULTS_FILE, results, case_spec=case_text)
    with atomic_path(Path(run_dir) / SUMMARY_FILE) as tmp:
        tmp.write_text(summary_text(results))
    return h5
