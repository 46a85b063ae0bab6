"""The cases of the stability matrix: one parameter pushed to an extreme per case.

Where a raw case is refused and a remedy exists, the remedied case follows it (suffix
``-raw`` / the remedy's name). Cell size over d_p below the base's 6 is varied through d_p
on the base mesh (12 mm cells), so those cases keep the seconds-long mesh of the base.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from stirtank_orchestrator.exit_status import BadInput

#: numerics that let the DEM step follow the Rayleigh limit (the stiff-contact remedy)
RAYLEIGH_STEP = {"dem_dt": None, "dem_dt_rayleigh_fraction": 0.3}
BIG_BEADS = {"insertion_depth": 0.045}
IMPLICIT = {"implicit_particle_drag": True}
#: small beads whose response time is below the coupling interval: a viscous liquid
#: (a 2 Pa s syrup) keeps them large enough for the DEM's neighbour bins; half the
#: base's end time (their bins make every DEM step slow)
SMALL = {"particles": {"diameter": 6e-4}, "fluid": {"viscosity": 2.0, "density": 1260.0},
         "numerics": {**RAYLEIGH_STEP, "write_interval": 0.01},
         "schedule": {"end_time": 0.01}}

#: the thesis tank itself, as shipped: coarse 45.7k-cell mesh, dt_CFD 1e-3 s = 50 DEM
#: steps, Courant limit 10, PIMPLE with 4 outer correctors, implicit drag. The liquid
#: starts from rest for 0.05 s (the stiffest part of the 5 s spin-up, Courant ~6.7 at the
#: blade tips); then the charge's first insertion batch, 6,290 beads (a tenth of 62,904:
#: the preset inserts in 10 batches), enters as the preset's band holds it and is
#: followed for 10 coupled steps
THESIS_TANK = {"particles": {"count": 6290},
               "schedule": {"spinup_time": 0.05, "insertion_duration": 0.001,
                            "end_time": 0.01},
               "numerics": {"write_interval": 0.01, "dump_interval": 0.005}}

#: a settled bed at t = 0: the charge packed on the bottom, below the blades, at 0.28
#: (random trial packing places no more) and settled dry for 0.08 s (4000 DEM steps)
DENSE_BED = {"particles": {"count": 4000},
             "schedule": {"initial_bed_fraction": 0.28, "initial_bed_settle": 0.08}}


@dataclass(frozen=True)
class Case:
    """One matrix entry: overrides by section on the base scene, and what it shows."""

    name: str
    purpose: str
    overrides: dict[str, Any] = field(default_factory=dict)
    ci: bool = False  # run by the CI subset (tests/test_stability_matrix.py)
    #: a preset the overrides apply to instead of the scaled tank (the real case itself)
    base: str | None = None


def _p(**kw: Any) -> dict[str, Any]:
    return {"particles": kw}


CASES: tuple[Case, ...] = (
    Case("base", "scaled thesis tank, 2 mm glass, Y 10 MPa, dt_DEM 2e-5 s", ci=True),
    Case("youngs-1MPa", "soft contacts (thesis 3F, Y 1 MPa): LIGGGHTS' soft_particles",
         _p(youngs_modulus=1e6), ci=True),
    Case("youngs-5MPa", "the softest contacts LIGGGHTS takes without override (Y 5 MPa)",
         _p(youngs_modulus=5e6)),
    Case("youngs-100MPa-raw", "Y 100 MPa at the thesis dt_DEM", _p(youngs_modulus=1e8)),
    Case("youngs-100MPa-rayleigh", "remedy: dt_DEM = 0.3 Rayleigh step",
         {**_p(youngs_modulus=1e8), "numerics": RAYLEIGH_STEP}),
    Case("youngs-1GPa-raw", "Y 1 GPa at the thesis dt_DEM", _p(youngs_modulus=1e9), ci=True),
    Case("youngs-1GPa-rayleigh", "remedy: dt_DEM = 0.3 Rayleigh step",
         {**_p(youngs_modulus=1e9), "numerics": RAYLEIGH_STEP}, ci=True),
    Case("glass-60GPa-raw", "real glass (Y 60 GPa) at the thesis dt_DEM: the step it needs",
         _p(youngs_modulus=6e10), ci=True),
    Case("glass-60GPa-rayleigh", "remedy: dt_DEM = 0.3 Rayleigh step (604 DEM steps per "
         "coupling step), LIGGGHTS' hard_particles",
         {**_p(youngs_modulus=6e10), "numerics": RAYLEIGH_STEP}),
    Case("restitution-0.01-raw", "nearly plastic contacts: below LIGGGHTS' floor",
         _p(restitution=0.01)),
    Case("restitution-0.1", "nearly plastic contacts LIGGGHTS takes", _p(restitution=0.1)),
    Case("restitution-0.99", "nearly elastic contacts", _p(restitution=0.99), ci=True),
    Case("sliding-0.01", "low sliding friction (unstable in the thesis)",
         _p(sliding_friction=0.01), ci=True),
    Case("sliding-1", "high sliding friction", _p(sliding_friction=1.0)),
    Case("rolling-0.001", "low rolling friction", _p(rolling_friction=0.001)),
    Case("rolling-1", "high rolling friction", _p(rolling_friction=1.0)),
    Case("cells-8", "cell / d_p = 8 (d_p 1.5 mm, dt_DEM 0.3 Rayleigh step)",
         {**_p(diameter=0.0015), "numerics": RAYLEIGH_STEP}, ci=True),
    Case("cells-5", "cell / d_p = 5, the thesis Eq. 25 limit (d_p 2.4 mm)",
         {**_p(diameter=0.0024), "schedule": BIG_BEADS}, ci=True),
    Case("cells-3-centre", "cell / d_p = 3, centre void fraction (d_p 4 mm)",
         {**_p(diameter=0.004, count=40), "models": {"void_fraction": "centre"},
          "schedule": BIG_BEADS}),
    Case("cells-1.5-centre-raw", "cell / d_p = 1.5, centre void fraction (the thesis's "
         "unstable fine mesh; d_p 8 mm)",
         {**_p(diameter=0.008, count=20), "models": {"void_fraction": "centre"},
          "schedule": BIG_BEADS}, ci=True),
    Case("cells-1.5-smoothed", "remedy: cell / d_p = 1.5 (the thesis's unstable fine "
         "mesh), divided void fraction smoothed over 2 d_p",
         {**_p(diameter=0.008, count=20), "models": {"smoothing_length": 2.0},
          "schedule": BIG_BEADS}, ci=True),
    Case("density-1.05", "nearly neutrally buoyant (rho_p/rho_f 1.05)",
         _p(density=1.05 * 998.2)),
    Case("density-8", "heavy particles (rho_p/rho_f 8)", _p(density=8 * 998.2)),
    Case("dense-bed", "dense packing: 4,000 beads packed on the bottom (solids 0.28, "
         "14.4 mm = 7.2 d_p high, below the blades), settled dry 0.08 s before t = 0",
         DENSE_BED, ci=True),
    Case("rpm-1000", "1000 RPM (tip speed 2.2 m/s)", {"impeller": {"rpm": 1000.0}}, ci=True),
    Case("small-particles-30um-raw", "30 um beads in water: the DEM's neighbour bins",
         {**_p(diameter=3e-5), "numerics": RAYLEIGH_STEP, "models": IMPLICIT}, ci=True),
    Case("small-particles-explicit", "0.6 mm beads in a 2 Pa s liquid: response time "
         "2.5e-5 s below the coupling interval, explicit drag", SMALL, ci=True),
    Case("small-particles-implicit", "remedy: implicit particle drag",
         {**SMALL, "models": IMPLICIT}, ci=True),
    Case("suspended-start", "the charge spread through the liquid at t = 0 (outside the "
         "MRF zone): every bead moving in the stirred flow from the first step",
         {"schedule": {"initial_suspension": True}}, ci=True),
    Case("thesis-tank", "the thesis tank as shipped (thesis-550rpm: 45.7k cells, dt_CFD "
         "1e-3 s, 50 DEM steps): its first insertion batch after a 0.05 s liquid start",
         THESIS_TANK, ci=True, base="thesis-550rpm"),
)


def by_name(names: list[str] | None = None) -> list[Case]:
    """The cases named (all when None), refusing an unknown name with the valid ones."""
    if not names:
        return list(CASES)
    index = {c.name: c for c in CASES}
    unknown = [n for n in names if n not in index]
    if unknown:
        raise BadInput(f"--only {', '.join(unknown)}: unknown case; valid: {sorted(index)}")
    return [index[n] for n in names]
