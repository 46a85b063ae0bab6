"""The benchmark's figures from measured times: pure functions, unit-tested.

Why ratios and medians: the machine is shared, so single times wander; the median of
repeated runs and ratios of times taken side by side carry over between machines.
"""

from __future__ import annotations

import statistics
from collections.abc import Iterable, Mapping, Sequence

#: coupling.dat timing columns -> phase names of the per-step split
PHASES = {"tDEM": "dem", "tLocate": "locate", "tVoidfraction": "void_fraction",
          "tForces": "forces", "tExchange": "exchange", "tFluid": "fluid"}


def median(values: Iterable[float]) -> float:
    data = list(values)
    if not data:
        raise ValueError("median of no values")
    return float(statistics.median(data))


def coupling_overhead(coupled: float, dem: float, cfd: float) -> float:
    """coupled / (DEM alone + CFD alone) - 1: what running them together costs extra."""
    if dem <= 0 or cfd <= 0 or coupled <= 0:
        raise ValueError(f"times must be > 0 (coupled {coupled}, dem {dem}, cfd {cfd})")
    return coupled / (dem + cfd) - 1.0


def parallel_efficiency(t_serial: float, t_parallel: float, n_procs: int) -> float:
    """Speed-up over the rank count: t1 / (n t_n); 1 is perfect scaling."""
    return t_serial / (n_procs * t_parallel)


def paired_parallel_efficiency(serial: Sequence[float], parallel: Sequence[float],
                               n_procs: int) -> float:
    """The median over repeats of t1 / (n t_n), each repeat's np 1 and np n run back to back.
    Why: the shared host drifts by up to 30 % within the minutes a bench takes, so a ratio of
    medians can pair an np 1 run from a slow minute with an np 2 run from a quick one; the
    runs of one repeat were timed side by side."""
    if len(serial) != len(parallel) or not serial:
        raise ValueError(f"{len(serial)} np 1 runs, {len(parallel)} np {n_procs} runs: "
                         "one of each per repeat")
    return median(parallel_efficiency(a, b, n_procs) for a, b in zip(serial, parallel, strict=True))


def particle_steps_per_second_per_core(n_particles: float, dem_steps: int, seconds: float,
                                       cores: int) -> float:
    return n_particles * dem_steps / (seconds * cores)


def phase_split(rows: Sequence[Mapping[str, float]]) -> dict[str, dict[str, float]]:
    """Per-step mean seconds and share of each phase over the coupling-log rows."""
    totals = {name: sum(r[col] for r in rows) for col, name in PHASES.items()}
    whole = sum(totals.values())
    n = max(len(rows), 1)
    return {name: {"seconds_per_step": t / n, "share": t / whole if whole > 0 else 0.0}
            for name, t in totals.items()}


#: the coupling's own phases (what neither LIGGGHTS nor the fluid solver would do alone)
COUPLING_PHASES = ("locate", "void_fraction", "forces", "exchange")


def coupling_share_of_dem(split: Mapping[str, Mapping[str, float]]) -> float:
    """The coupling's own work per step over the DEM's (target: <= 15 % at 50 DEM steps
    per coupling step, <= 50 % at 10)."""
    dem = split["dem"]["seconds_per_step"]
    if dem <= 0:
        raise ValueError("no DEM time in the split")
    return sum(split[k]["seconds_per_step"] for k in COUPLING_PHASES) / dem


def scene_figures(med: Mapping[str, float], particles: float, dem_steps: int,
                  split: dict[str, dict[str, float]],
                  split_np2: dict[str, dict[str, float]] | None = None,
                  runs: Mapping[str, Sequence[float]] | None = None) -> dict[str, object]:
    """A scene's figures from its median window seconds (``coupled_np1``, ``dem``,
    ``cfd``, and ``coupled_np2`` with ``split_np2``) and its phase splits; with the
    repeats' own times (``runs``) the np 2 efficiencies are taken repeat by repeat
    (``paired_parallel_efficiency``), the ratio of medians kept beside them."""
    out: dict[str, object] = {
        "median_s": dict(med),
        "coupling_overhead": coupling_overhead(med["coupled_np1"], med["dem"], med["cfd"]),
        "particle_steps_per_second_per_core": particle_steps_per_second_per_core(
            particles, dem_steps, med["coupled_np1"], 1),
        "dem_alone_particle_steps_per_second": particle_steps_per_second_per_core(
            particles, dem_steps, med["dem"], 1),
        "phase_split": split, "coupling_share_of_dem": coupling_share_of_dem(split)}
    if split_np2 is not None and "coupled_np2" in med:
        out.update({
            "particle_steps_per_second_per_core_np2": particle_steps_per_second_per_core(
                particles, dem_steps, med["coupled_np2"], 2),
            "phase_split_np2": split_np2,
            "coupling_share_of_dem_np2": coupling_share_of_dem(split_np2),
            "parallel_efficiency_np2": parallel_efficiency(med["coupled_np1"],
                                                           med["coupled_np2"], 2)})
        if runs is not None:
            out["parallel_efficiency_np2_of_medians"] = out["parallel_efficiency_np2"]
            out["parallel_efficiency_np2"] = paired_parallel_efficiency(
                runs["coupled_np1"], runs["coupled_np2"], 2)
    if "dem_np2" in med and "cfd_np2" in med:
        out.update(floor_scaling(med))
        if runs is not None:
            out["floor_parallel_efficiency_np2"] = paired_parallel_efficiency(
                [a + b for a, b in zip(runs["dem"], runs["cfd"], strict=True)],
                [a + b for a, b in zip(runs["dem_np2"], runs["cfd_np2"], strict=True)], 2)
    return out


def floor_scaling(med: Mapping[str, float]) -> dict[str, float]:
    """np 1 -> np 2 efficiency of LIGGGHTS alone, of the CFD alone, and of the floor (their
    sum): with the coupling at the floor (coupled ~ DEM + CFD), the coupled run cannot
    scale better than its two halves do on the same host."""
    return {
        "dem_alone_parallel_efficiency_np2": parallel_efficiency(med["dem"], med["dem_np2"], 2),
        "cfd_alone_parallel_efficiency_np2": parallel_efficiency(med["cfd"], med["cfd_np2"], 2),
        "floor_parallel_efficiency_np2": parallel_efficiency(
            med["dem"] + med["cfd"], med["dem_np2"] + med["cfd_np2"], 2)}
