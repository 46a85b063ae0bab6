"""What a run will cost before it starts: wall time per phase and core-hours.

Why: a user who sets ``end_time = 1e5`` or a mesh of millions of cells should hear the
price at ``stirtank check``, not after a day. The estimate multiplies the work the plan
asks for (cell-iterations of the liquid, particle-steps of the DEM, particle-couplings)
by this machine's measured rates, per core: from ``bench/rates.json`` when present (or
the file ``STIRTANK_RATES`` names), else the rates of the thesis run on the 2-core
development machine (:data:`DEFAULT_RATES`). Ranks are taken to scale ideally; the rates
were measured at ``--np 2`` and already carry that parallel efficiency.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path

from stirtank_orchestrator.case_model import CaseSpec, plan
from stirtank_orchestrator.case_model.model import Numerics
from stirtank_orchestrator.contracts import PLAN_FILE
from stirtank_orchestrator.templates import REPO_ROOT

#: per core, measured on the thesis run (validation/thesis-550rpm/rerun-loose-final-solves:
#: a fresh run of the whole schedule with the preset's loose last solves, np 2, coarse
#: 45,697-cell mesh, 62,904 beads, the DEM's cutoff-wide neighbour bins from t = 2.02 s on;
#: its phase totals over the 7,100 coupled steps): DEM 2,209 s, coupling phases 281 s. The liquid
#: rate is the one that prices both fluid phases at what they cost together: the 5 s spin-up
#: (825 s wall) and the coupled fluid (985 s); alone, the spin-up is priced 9 % low and the
#: coupled fluid 7 % high. These rates price that run at 1.20 h (it took 1.20 h).
#: ``make bench`` writes bench/rates.json, which overrides these on the machine it ran on;
#: its moving scene spreads the charge evenly, so its DEM rate is higher than a real
#: suspension's, and it is not committed as the default.
DEFAULT_RATES = {
    "cfd_cell_iterations_per_core_s": 3.00e5,
    "dem_particle_steps_per_core_s": 4.70e6,
    "coupling_particles_per_core_s": 7.39e5,
    "source": "thesis-550rpm rerun, np 2 (validation/thesis-550rpm/rerun-loose-final-solves)",
}
#: what each option a case turns on adds to a coupling step, in core-seconds per bead,
#: beyond the base (the thesis preset's explicit virtual mass, Saffman, pressure gradient):
#: the force and exchange phases of the thesis run's suspended state, all 62,904 beads in,
#: each option forked alone from its 7.1 s checkpoint, 30 steps x 3 rounds at np 2 on the
#: development machine (validation/option-costs, checked against windows from 6.5 s).
#: Each is 1-3 % of a 0.6 s step: the Basset history 0.017 s, the implicit virtual mass
#: 0.009 s; the turbulent drag (on top of the implicit virtual mass) and the spin (on top
#: of the explicit drag it needs) are within the rounds' spread of nothing.
DEFAULT_OPTION_RATES: dict[str, float] = {
    "turbulent_drag": 0.0,
    "implicit_virtual_mass": 2.86e-07,
    "basset": 5.39e-07,
    "spin_coupling": 3.83e-08,
}
OPTION_NAMES = {"turbulent_drag": "turbulent drag", "implicit_virtual_mass":
                "implicit virtual mass", "basset": "Basset", "spin_coupling": "spin"}
RATES_FILE = REPO_ROOT / "bench" / "rates.json"
#: the rates' fluid iteration (an outer corrector) holds 4 pressure solves (2 correctors,
#: each with one non-orthogonal solve); the rest of it (momentum, turbulence, assembly)
#: costs about as much as this many solves: on the thesis run's 7 s state at np 1 a step
#: of 4 outer correctors took 0.837 / 0.642 / 0.509 s with 4 / 2 / 1 solves in each
#: (2026-12-18), which (4 + k) / 8 gives within 3 %
RATES_PRESSURE_SOLVES = 4
OTHER_WORK_IN_SOLVES = 4.0
#: the step's last solves stopped at relative tolerances (``numerics.final_p_rel_tol``,
#: ``final_u_rel_tol``) of at least these (p; U, k, epsilon) instead of the absolute 1e-7
#: the rates' steps reached: the thesis preset's single-phase step took 0.156 s against
#: 0.200 s at np 2, interleaved A/B (docs/scaling.md, "The step's last solves to a relative
#: tolerance"). Looser settings are priced the same; tighter ones, between these and 0, as
#: the full solve (an upper bound)
LOOSE_FINAL_TOLERANCES = (1e-3, 1e-2)
LOOSE_FINAL_FACTOR = 0.78
#: cells of a gmsh tet mesh with bulk size h in a liquid volume V: 9.0 V/h^3, plus the
#: refinement about an impeller; fitted to the thesis tank's meshes at h = 20, 14.2, 7.6
#: and 6.2 mm (19,132 / 45,697 / 262,510 / 470,488 cells) within 10 %
CELLS_PER_BULK_CELL_VOLUME = 9.0
IMPELLER_REFINEMENT_CELLS = 7000
#: ``check`` warns above this wall time at the chosen ``--np``
WARN_WALL_H = 12.0
#: seconds each solver launch spends before its first step (mpirun, OpenFOAM's mesh and
#: fields, LIGGGHTS' set-up; ~5-15 s on small cases here)
STARTUP_S = 10.0


@dataclass(frozen=True)
class CostEstimate:
    """Seconds of wall time per phase at ``n_procs`` ranks, and the core-hours."""

    n_procs: int
    cells: int
    cells_measured: bool  # from the written mesh, not the size rule
    initial_flow_s: float
    coupled_s: float
    core_hours: float
    rates_source: str
    #: wall seconds each priced option adds (included in ``coupled_s``)
    options_s: dict[str, float] = field(default_factory=dict)

    @property
    def wall_s(self) -> float:
        return self.initial_flow_s + self.coupled_s

    def to_dict(self) -> dict[str, object]:
        return {**asdict(self), "wall_s": self.wall_s}

    def line(self) -> str:
        cells = f"{self.cells:,} cells" + ("" if self.cells_measured else " (estimated)")
        options = "".join(f", {OPTION_NAMES[k]} +{duration_text(v)}"
                          for k, v in self.options_s.items())
        return (f"estimated cost at --np {self.n_procs}: wall {duration_text(self.wall_s)} "
                f"(initial flow {duration_text(self.initial_flow_s)}, coupled "
                f"{duration_text(self.coupled_s)}{options}), {self.core_hours:.3g} core-hours;"
                f" {cells}; rates: {self.rates_source}")

    def warning(self) -> str | None:
        if self.wall_s <= WARN_WALL_H * 3600:
            return None
        return (f"this run is estimated at {duration_text(self.wall_s)} of wall time on "
                f"{self.n_procs} rank(s) (over {WARN_WALL_H:g} h): check schedule.end_time"
                ", the mesh and --np, or run it on Slurm (stirtank sweep --backend slurm)")


def duration_text(seconds: float) -> str:
    """A duration for people: seconds, minutes, hours or days ("—" when unknown)."""
    if not math.isfinite(seconds):
        return "—"
    if seconds < 60:
        return f"{seconds:.0f} s"
    if seconds < 3600:
        return f"{seconds / 60:.3g} min"
    if seconds < 48 * 3600:
        return f"{seconds / 3600:.3g} h"
    return f"{seconds / 86400:.3g} days"


def machine_rates() -> dict[str, object]:
    """This machine's measured rates, or the defaults (with where they came from)."""
    path = Path(os.environ.get("STIRTANK_RATES") or RATES_FILE)
    try:
        found = json.loads(path.read_text())
    except (OSError, ValueError):
        return dict(DEFAULT_RATES)
    rates = dict(DEFAULT_RATES)
    for key in DEFAULT_RATES:
        if key != "source" and isinstance(found.get(key), (int, float)) and found[key] > 0:
            rates[key] = float(found[key])
    rates["source"] = str(found.get("source", path))
    options = found.get("option_core_s_per_bead_step")
    if isinstance(options, dict):
        rates["option_core_s_per_bead_step"] = {
            k: float(v) for k, v in options.items()
            if k in DEFAULT_OPTION_RATES and isinstance(v, (int, float)) and v >= 0}
    return rates


def priced_options(spec: CaseSpec) -> list[str]:
    """The options of ``spec`` the estimate prices beyond the base rates."""
    m = spec.models
    on = {"turbulent_drag": m.turbulent_drag != "none",
          "implicit_virtual_mass": m.virtual_mass and m.virtual_mass_form == "implicit",
          "basset": m.basset, "spin_coupling": m.spin_coupling}
    return [k for k in DEFAULT_OPTION_RATES if on[k]]


def option_rates(rates: dict[str, object]) -> dict[str, float]:
    """Core-seconds per bead and coupling step of each option: the rates' own, else the
    defaults."""
    given = rates.get("option_core_s_per_bead_step")
    return DEFAULT_OPTION_RATES | (given if isinstance(given, dict) else {})


def estimated_cells(spec: CaseSpec) -> int:
    """Cells the gmsh mesher makes for this spec (the fit above)."""
    from stirtank_orchestrator.mesh.gmsh_tet import bulk_size

    h = bulk_size(spec)
    extra = IMPELLER_REFINEMENT_CELLS if spec.impeller is not None else 0
    return int(round(CELLS_PER_BULK_CELL_VOLUME * plan(spec).liquid_volume / h**3 + extra))


def mean_beads(spec: CaseSpec) -> float:
    """Beads in the tank averaged over the coupled run (they enter at a steady rate over
    the insertion window, or are all there at t = 0 for a packed bed)."""
    s, n = spec.schedule, plan(spec).n_particles
    if s.end_time <= 0 or n == 0:
        return 0.0
    if s.all_in_at_start:
        return float(n)
    start, end = s.insertion_start, s.insertion_start + s.insertion_duration
    in_window = max(0.0, min(end, s.end_time) - start)
    ramp = 0.5 * in_window * (in_window / max(s.insertion_duration, 1e-300))
    full = max(0.0, s.end_time - end)
    return n * (ramp + full) / s.end_time


def meshed_cells(case_dir: Path) -> int | None:
    """Cells of the mesh written into ``case_dir`` (its plan.json), if there is one."""
    try:
        cells = json.loads((Path(case_dir) / PLAN_FILE).read_text()).get("cells")
    except (OSError, ValueError):
        return None
    return int(cells) if isinstance(cells, (int, float)) and cells > 0 else None


def pressure_solves(num: Numerics) -> int:
    """Pressure solves per outer corrector."""
    return num.n_correctors * (1 + num.n_non_orthogonal_correctors)


def loose_final_solves(num: Numerics) -> bool:
    """Whether the step's last solves stop at the relative tolerances
    :data:`LOOSE_FINAL_FACTOR` was measured with, or looser."""
    p_tol, u_tol = LOOSE_FINAL_TOLERANCES
    return num.final_p_rel_tol >= p_tol and num.final_u_rel_tol >= u_tol


def fluid_iteration_weight(num: Numerics) -> float:
    """One outer corrector of ``num`` in the rates' fluid iterations (1 at 4 solves, the
    step's last ones to the absolute tolerance)."""
    weight = ((OTHER_WORK_IN_SOLVES + pressure_solves(num))
              / (OTHER_WORK_IN_SOLVES + RATES_PRESSURE_SOLVES))
    return weight * LOOSE_FINAL_FACTOR if loose_final_solves(num) else weight


def estimate(spec: CaseSpec, n_procs: int, cells: int | None = None,
             rates: dict[str, object] | None = None) -> CostEstimate:
    """The cost of ``spec`` at ``n_procs`` ranks; ``cells`` from the mesh when known."""
    rates = rates or machine_rates()
    cfd = float(rates["cfd_cell_iterations_per_core_s"])  # type: ignore[arg-type]
    dem = float(rates["dem_particle_steps_per_core_s"])  # type: ignore[arg-type]
    couple = float(rates["coupling_particles_per_core_s"])  # type: ignore[arg-type]
    n_cells = cells if cells is not None else estimated_cells(spec)
    s, num, pl = spec.schedule, spec.numerics, plan(spec)
    outer = num.n_outer_correctors * fluid_iteration_weight(num)
    if spec.impeller is None or s.initial_flow == "none":
        flow_iterations = 0.0
    else:
        flow_iterations = 0.0 if s.initial_flow == "steady" else (
            math.ceil(s.spinup_time / num.cfd_dt) * outer)
        if s.initial_flow in ("steady", "steady-transient"):
            flow_iterations += float(s.steady_iterations)
    steps = math.ceil(s.end_time / num.cfd_dt - 1e-9)
    beads = mean_beads(spec)
    flow_core_s = flow_iterations * n_cells / cfd
    coupled_core_s = steps * (outer * n_cells / cfd
                              + beads * pl.dem_steps_per_cfd / dem
                              + (beads / couple if pl.coupled else 0.0))
    per_option = option_rates(rates)
    options_s = {k: steps * beads * per_option[k] / n_procs
                 for k in (priced_options(spec) if pl.coupled else [])}
    flow_s = flow_core_s / n_procs + (STARTUP_S if flow_iterations else 0.0)
    coupled_s = coupled_core_s / n_procs + STARTUP_S + sum(options_s.values())
    return CostEstimate(n_procs=n_procs, cells=n_cells, cells_measured=cells is not None,
                        initial_flow_s=flow_s, coupled_s=coupled_s,
                        core_hours=(flow_s + coupled_s) * n_procs / 3600,
                        rates_source=str(rates["source"]), options_s=options_s)
