"""The case file as typed, validated models: one class per TOML section.

Why pydantic with ``extra="forbid"``: a misspelt key must be refused, not silently
ignored (a typo in ``rolling_friction`` would otherwise run the thesis default). Every
field states its unit, its allowed range and a hint; ``case_model.errors`` turns pydantic's
errors into messages that name the TOML key path. Checks that involve more than one
section (impeller inside the tank, time-step ratio ...) live in ``case_model.checks``.
"""

from __future__ import annotations

import math
import re
from typing import Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StrictBool,
    ValidationInfo,
    field_validator,
    model_validator,
)

from stirtank_orchestrator.case_model import registry
from stirtank_orchestrator.case_model.units import (
    Angle,
    Density,
    Length,
    Pressure,
    Speed,
    Time,
    Velocity,
    Viscosity,
)

#: Brucato's coefficient K_B by its source: Brucato, Grisafi & Montante (1998, Chem. Eng.
#: Sci. 53, 3295) fitted 8.76e-4; Khopkar et al. (2006, Ind. Eng. Chem. Res. 45, 4416) use a
#: tenth of it for solid suspension in stirred tanks
BRUCATO_K = {"Khopkar2006": 8.76e-5, "Brucato1998": 8.76e-4}
BrucatoSource = Literal["Khopkar2006", "Brucato1998"]
BRUCATO_K_MAX = 1e-2


def _f(default: Any, description: str, unit: str = "", hint: str = "", **limits: Any) -> Any:
    """A field with its unit and hint kept for messages and for the commented TOML."""
    extra = {"unit": unit, "hint": hint}
    return Field(default, description=description, json_schema_extra=extra, **limits)


class Section(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=True,
                              allow_inf_nan=False)


class Tank(Section):
    """Flat-bottom cylindrical tank, axis = z, bottom at z = 0 (thesis §3.1)."""

    diameter: Length = _f(0.251, "tank diameter T", "m", "thesis: 0.251 m", gt=0, le=20)
    liquid_height: Length = _f(0.251, "liquid height H (free surface, symmetry plane)", "m",
                               "thesis: H = T", gt=0, le=50)
    bottom: Literal["flat"] = _f("flat", "bottom shape", "", "only 'flat' so far")
    inflow: Velocity = _f(0.0, "superficial liquid velocity up through the bottom "
                          "(a distributor: liquid passes, particles do not); the free "
                          "surface becomes the outlet", "m/s",
                          "0: closed tank; fluidized beds: 1-10 x U_mf", ge=0, le=10)

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter


class Baffles(Section):
    """Wall baffles, equally spaced, full liquid height, standing off the wall by a gap."""

    count: int = _f(4, "number of baffles (0: none)", "", "thesis: 4", ge=0, le=16)
    width: Length = _f(0.021, "radial width W", "m", "thesis: T/12", gt=0)
    thickness: Length = _f(0.003, "thickness", "m", "thesis: T/84", gt=0)
    wall_gap: Length = _f(0.006, "gap between baffle and tank wall", "m",
                          "thesis: T/42", ge=0)


class Impeller(Section):
    """Pitched-blade turbine on a central shaft (thesis Fig. 4; unstated sizes defaulted)."""

    type: Literal["PBT"] = _f("PBT", "impeller type", "", "only 'PBT' (pitched blade) so far")
    diameter: Length = _f(0.103, "impeller diameter D (tip to tip)", "m", "thesis: T/2.4",
                          gt=0)
    clearance: Length = _f(0.063, "off-bottom clearance C (to the hub centre)", "m",
                           "thesis: T/4", gt=0)
    blades: int = _f(4, "number of blades", "", "usual: 4", ge=1, le=12)
    pitch_angle: Angle = _f(45.0, "blade angle to the horizontal", "deg", "usual: 45", gt=0,
                            le=90)
    blade_width: Length = _f(0.0206, "blade width (along its chord)", "m", "usual: D/5", gt=0)
    blade_thickness: Length = _f(0.002, "blade thickness", "m", "a few mm", gt=0)
    hub_diameter: Length = _f(0.022, "hub diameter", "m", "about D/5", gt=0)
    hub_height: Length = _f(0.02, "hub height", "m", "at least the blade's projected height",
                            gt=0)
    shaft_diameter: Length = _f(0.01, "shaft diameter (shaft runs from hub to surface)", "m",
                                "about D/10", gt=0)
    rotation: Literal["clockwise", "counterclockwise"] = _f(
        "clockwise", "sense of rotation seen from above", "",
        "thesis: clockwise (down-pumping with the blade pitch)")
    rpm: Speed = _f(550.0, "impeller speed N", "rpm", "thesis: 250-800 RPM", gt=0, le=20000)

    @property
    def omega(self) -> float:
        """Angular speed [rad/s] (magnitude)."""
        return 2.0 * math.pi * self.rpm / 60.0


class Mrf(Section):
    """The rotating cell zone: a cylinder about the shaft, centred on the impeller."""

    radius: Length = _f(0.07, "MRF zone radius", "m",
                        "between the blade tips and the baffles' inner edges", gt=0)
    height: Length = _f(0.05, "MRF zone height (centred on the clearance)", "m",
                        "covers the blades with some margin", gt=0)


class Particles(Section):
    """Spherical particles and their contact (thesis Table 7: Hertz-Mindlin).

    Give exactly one of ``weight_fraction``, ``volume_fraction``, ``count``; the count
    is then derived from the geometry's liquid volume.
    """

    diameter: Length = _f(0.002, "particle diameter d_p", "m", "thesis: 2 mm glass beads",
                          gt=0, le=0.1)
    density: Density = _f(2500.0, "particle density", "kg/m3", "glass: 2500", gt=0, le=25000)
    weight_fraction: float | None = _f(
        None, "solids mass / (solids + liquid mass)", "", "thesis: 0.05 (5 wt%)",
        gt=0, lt=1)
    volume_fraction: float | None = _f(
        None, "solids volume / liquid volume (X_t)", "", "thesis: 0.0216", gt=0, lt=1)
    count: int | None = _f(None, "particle count (0: no particles, single phase)", "",
                           "prefer weight_fraction", ge=0, le=50_000_000)
    youngs_modulus: Pressure = _f(1.0e7, "Young's modulus Y", "Pa",
                                  "thesis: 10 MPa (softened for the DEM step)", gt=0, le=1e12)
    poisson_ratio: float = _f(0.25, "Poisson's ratio", "", "thesis: 0.25", gt=0, lt=0.5)
    restitution: float = _f(0.9, "coefficient of restitution e", "", "thesis: 0.9", gt=0,
                            le=1)
    contact_model: Literal["hertz", "hooke/stiffness"] = _f(
        "hertz", "contact law: Hertz-Mindlin from Y, nu and e (thesis Eqs. 40-52); or a "
        "linear spring-dashpot with the Hertz contact's duration at the collision speed "
        "(softer where its dashpot needs it), damped to rebound at e between beads at the "
        "DEM step, never attractive (LIGGGHTS takes e <= 0.05 only so)", "",
        "hertz (thesis) | hooke/stiffness (any e)")
    sliding_friction: float = _f(0.3, "sliding friction mu_s", "", "thesis: 0.3", ge=0, le=10)
    rolling_friction: float = _f(0.1, "rolling friction mu_r", "", "thesis: 0.1", ge=0, le=10)

    @model_validator(mode="after")
    def _one_amount(self) -> Particles:
        given = [k for k in ("weight_fraction", "volume_fraction", "count")
                 if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of weight_fraction, volume_fraction, count "
                f"(got {given or 'none'}); hint: thesis uses weight_fraction = 0.05")
        return self


class Fluid(Section):
    """Newtonian liquid."""

    density: Density = _f(998.2, "liquid density rho_f", "kg/m3", "water: 998.2", gt=0,
                          le=25000)
    viscosity: Viscosity = _f(0.001003, "dynamic viscosity mu_f", "Pa s",
                              "water at 20 C: 0.001003", gt=0, le=1e4)

    @property
    def nu(self) -> float:
        return self.viscosity / self.density


VoidFractionName = Literal[registry.names("void_fraction")]  # type: ignore[valid-type]
TurbulenceName = Literal["laminar", "kEpsilon", "realizableKE"]
#: a model name the solver's selection table can hold (a C++ identifier)
_MODEL_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class Models(Section):
    """Which physics the solver uses; only the named models are built."""

    libraries: list[str] = _f(
        [], "the user's own model libraries the solver loads (controlDict libs), e.g. "
        "[\"lib/libmyDrag.so\"]; their models may then be named here", "",
        "built with scripts/build_models.sh; relative paths from the case folder")
    coefficients: dict[str, dict[str, float]] = _f(
        {}, "per-model coefficients, written as <Model>Coeffs { key value; }, e.g. "
        "{ myDrag = { factor = 2.0 } }", "", "for a library model's own constants")
    drag: str = _f(registry.default("drag"), "drag law (thesis Table 2)", "",
                   registry.hint("drag") + " | a model of models.libraries")
    pressure_gradient: StrictBool = _f(True, "pressure-gradient force (includes buoyancy)", "",
                                 "thesis base: on")
    buoyancy: StrictBool = _f(False, "plain buoyancy force (exclusive with pressure_gradient)", "",
                        "use pressure_gradient instead")
    virtual_mass: StrictBool = _f(False, "virtual (added) mass force (Eq. 21)", "",
                            "thesis: on")
    virtual_mass_form: Literal["explicit", "implicit"] = _f(
        "explicit", "how the solver couples virtual mass: explicit lags dv/dt and DU/Dt a "
        "coupling step (the thesis's form); implicit moves each bead with its added mass and "
        "gives the liquid its dU/dt on the diagonal", "",
        "explicit (thesis) | implicit (needed with a turbulent drag correction)")
    saffman: StrictBool = _f(False, "Saffman shear lift (Eq. 23)", "", "thesis: on")
    magnus: StrictBool = _f(False, "Magnus spin lift (needs spin_coupling)", "",
                      "thesis: off (Eq. 24 opposes Saffman, section 5.2.2)")
    magnus_form: Literal["thesis", "own_spin"] = _f(
        "own_spin", "Magnus form: Eq. 24 on 0.5 curl u - omega, or own spin only", "",
        "own_spin (Rubinow-Keller) does not count the shear twice with Saffman")
    spin_coupling: StrictBool = _f(False, "fluid torque on the particles, omega to the fluid", "",
                             "pi mu d^3 (0.5 curl u - omega); needed by magnus")
    basset: StrictBool = _f(False, "Basset history force (van Hinsberg window + tail)", "",
                      "costs 57 numbers per particle")
    vans_form: Literal["A", "B"] = _f("A", "volume-averaged NS form (thesis Eq. 10 / 13)", "",
                                      "A | B")
    void_fraction: VoidFractionName = _f(registry.default("void_fraction"),
                                         "void-fraction model", "",
                                         registry.hint("void_fraction"))
    smoothing_length: float = _f(0.0, "void-fraction smoothing length (particle diameters)",
                                 "d_p", "0: off; 2-3 on fine meshes", ge=0, le=20)
    voidfraction_min: float = _f(0.3, "lower bound of the void fraction the fluid sees", "",
                                 "random close packing is ~0.36", gt=0, lt=1)
    implicit_particle_drag: StrictBool = _f(False, "implicit drag in the particle update", "",
                                      "helps stiff drag")
    turbulence: TurbulenceName = _f("realizableKE", "turbulence model", "",
                                    "laminar | kEpsilon | realizableKE (thesis)")
    turbulent_drag: Literal[registry.names("turbulent_drag")] = _f(  # type: ignore[valid-type]
        "none", "drag raised by the liquid's turbulence, from d_p over the Kolmogorov length "
        "lambda of the cell's epsilon: Brucato et al. 1998, 1 + K (d_p/lambda)^3; Pinelli et"
        " al. 2001, (0.4 tanh(16 lambda/d_p - 1) + 0.6)^-2, at most 11.5", "",
        "none (thesis) | Brucato | Pinelli (both need a k-epsilon turbulence model)")
    brucato_k: float | BrucatoSource = _f(
        "Khopkar2006", "K of the Brucato correction, a number or its source by name "
        "(Pinelli has none)", "",
        "Khopkar2006 = 8.76e-5 (default; Khopkar et al. 2006, solid suspension in stirred "
        "tanks) | Brucato1998 = 8.76e-4 (Brucato et al.'s own fit) | a number in [0, 0.01]")

    @field_validator("drag")
    @classmethod
    def _drag_known(cls, name: str, info: ValidationInfo) -> str:
        """A shipped law, or any model name once a library of the user's is loaded."""
        if name in registry.names("drag"):
            return name
        if info.data.get("libraries") and _MODEL_NAME.match(name):
            return name
        raise ValueError(f"unknown name; allowed: {', '.join(registry.names('drag'))}, or "
                         "a model of models.libraries (a C++ identifier)")

    @field_validator("coefficients")
    @classmethod
    def _coefficient_names(cls, coeffs: dict[str, dict[str, float]]
                           ) -> dict[str, dict[str, float]]:
        for model, table in coeffs.items():
            bad = [n for n in (model, *table) if not _MODEL_NAME.match(n)]
            if bad:
                raise ValueError(f"{bad[0]!r}: model and coefficient names are C++ "
                                 "identifiers (letters, digits, '_')")
        return coeffs

    @field_validator("libraries")
    @classmethod
    def _libraries_are_paths(cls, libs: list[str]) -> list[str]:
        for lib in libs:
            if not lib or any(c in lib for c in ' "\'\n;'):
                raise ValueError(f"library {lib!r}: a path without spaces, quotes or ';'")
        return libs

    @field_validator("brucato_k")
    @classmethod
    def _brucato_k_in_range(cls, k: float | str) -> float | str:
        if isinstance(k, float) and not 0 <= k <= BRUCATO_K_MAX:
            raise ValueError(f"must be in [0, {BRUCATO_K_MAX}] or one of {sorted(BRUCATO_K)}")
        return k

    @property
    def brucato_k_value(self) -> float:
        """K_B as a number (a named source resolved)."""
        k = self.brucato_k
        return BRUCATO_K[k] if isinstance(k, str) else float(k)


class Numerics(Section):
    """Time steps, mesh and output. ``dem_dt`` or ``dem_dt_rayleigh_fraction``, not both."""

    dem_dt: Time | None = _f(None, "DEM time step (absolute)", "s", "thesis: 2e-5 s",
                             gt=0, le=1e-2)
    dem_dt_rayleigh_fraction: float | None = _f(
        None, "DEM time step as a fraction of the Rayleigh step", "",
        "0.1-0.4 is usual", gt=0, le=1)
    cfd_dt: Time = _f(1.0e-3, "CFD and coupling time step", "s", "thesis: 1e-3 s", gt=0,
                      le=1)
    mesher: Literal["gmsh", "snappy", "polymesh"] = _f(
        "gmsh", "mesher", "", "gmsh (tetrahedra) | snappy (snappyHexMesh) | polymesh (your "
        "own mesh: numerics.polymesh)")
    polymesh: str | None = _f(
        None, "with mesher = \"polymesh\": your OpenFOAM polyMesh folder, relative to the "
        "case folder", "", "it needs the tank's patches and, stirred, the cellZone rotor")
    mesh_level: Literal["coarse", "medium", "fine"] | None = _f(
        None, "mesh level: the thesis's three meshes", "",
        "coarse ~45k, medium ~263k, fine ~468k cells")
    mesh_size: Length | None = _f(None, "bulk cell size (instead of mesh_level)", "m",
                                  "thesis rule: > 5 d_p", gt=0)
    write_interval: Time = _f(0.5, "fluid fields + LIGGGHTS restart every", "s", "", gt=0)
    dump_interval: Time = _f(0.05, "particle dumps (for ERT) every", "s", "", gt=0)
    dump_digits: int = _f(6, "significant digits of the particle dumps", "",
                          "6 (1 um in a 0.3 m tank; ERT needs no more) | 17 (exact: "
                          "comparing runs bead by bead)", ge=6, le=17)
    max_courant: float = _f(2.0, "stop the run above this Courant number", "",
                            "1-5", gt=0, le=50)
    n_correctors: int = _f(2, "PIMPLE pressure correctors per outer corrector", "",
                           "2 | 1 with outer correctors", ge=1, le=10)
    n_non_orthogonal_correctors: int = _f(
        1, "pressure solves per corrector beyond the first (the tet meshes' explicit "
        "non-orthogonal part)", "", "1 | 0 with outer correctors, whose loop already "
        "iterates that part", ge=0, le=5)
    n_outer_correctors: int = _f(
        1, "PIMPLE outer correctors per CFD step (above 1: under-relaxed, last one not)", "",
        "1 (PISO-like, Courant < ~2) | 3-6 for Courant 2-10 (thesis interval on the "
        "coarse mesh)", ge=1, le=20)
    relax_p: float = _f(0.3, "pressure under-relaxation of the outer correctors but the "
                        "last (n_outer_correctors > 1)", "", "0.2-0.5", gt=0, le=1)
    relax_u: float = _f(0.7, "U, k, epsilon under-relaxation of the outer correctors "
                        "but the last (n_outer_correctors > 1)", "", "0.5-0.9", gt=0, le=1)
    final_p_rel_tol: float = _f(
        0.0, "relative tolerance of the step's last pressure solve (pFinal); 0: solved to "
        "the absolute tolerance, 1e-7", "", "0 (OpenFOAM's usual) | 1e-3 with outer "
        "correctors, whose loop leaves the next step a 10-30 % pressure residual anyway",
        ge=0, le=0.1)
    final_u_rel_tol: float = _f(
        0.0, "relative tolerance of the last outer corrector's U, k and epsilon solves "
        "(UFinal ...); 0: to the absolute tolerance, 1e-7", "", "0 | 1e-2 with outer "
        "correctors", ge=0, le=0.1)

    @model_validator(mode="before")
    @classmethod
    def _defaults(cls, data: Any) -> Any:
        """Thesis defaults only when the user gave neither alternative."""
        if isinstance(data, dict):
            data = dict(data)
            if data.get("dem_dt") is None and data.get("dem_dt_rayleigh_fraction") is None:
                data["dem_dt"] = 2.0e-5
            if data.get("mesh_level") is None and data.get("mesh_size") is None:
                data["mesh_level"] = "coarse"
        return data

    @model_validator(mode="after")
    def _one_dem_step(self) -> Numerics:
        given = [k for k in ("dem_dt", "dem_dt_rayleigh_fraction") if getattr(self, k)]
        if len(given) != 1:
            raise ValueError(f"give exactly one of dem_dt, dem_dt_rayleigh_fraction (got "
                             f"{given or 'none'}); hint: thesis dem_dt = 2e-5")
        given = [k for k in ("mesh_level", "mesh_size") if getattr(self, k)]
        if len(given) != 1:
            raise ValueError(f"give exactly one of mesh_level, mesh_size (got "
                             f"{given or 'none'}); hint: mesh_level = 'coarse'")
        return self


class Schedule(Section):
    """Times of the coupled run; t = 0 is the moment the developed liquid flow is ready."""

    initial_flow: Literal["steady", "transient", "steady-transient", "none"] = _f(
        "steady", "how the liquid flow is developed before particles enter", "",
        "steady (MRF simpleFoam, fast) | transient (thesis: 5 s spin-up) | steady-transient "
        "(the steady solve, then a spin-up of spinup_time from it: ~1 s instead of 5 s from "
        "rest, for fine meshes) | none")
    spinup_time: Time = _f(5.0, "liquid-only transient spin-up (initial_flow = transient or "
                           "steady-transient)", "s", "thesis: 5 s", gt=0, le=1000)
    steady_iterations: int = _f(400, "SIMPLE iterations (initial_flow = steady or "
                                "steady-transient)", "", "200-1000", ge=10, le=100000)
    insertion_start: Time = _f(0.0, "particles start entering at", "s", "", ge=0)
    insertion_duration: Time = _f(1.0, "particles enter over", "s", "thesis: 1 s", gt=0)
    insertion_depth: Length = _f(0.03, "insertion band: this deep below the surface", "m",
                                 "a few cm", gt=0)
    end_time: Time = _f(10.0, "end of the coupled run", "s",
                        "thesis: 3-12 s after insertion", gt=0, le=1e5)
    initial_bed_fraction: float = _f(
        0.0, "solids fraction of a bed packed on the bottom at t = 0 (0: insert through "
        "the band instead; the bed's height follows from the charge)", "",
        "0 | 0.1-0.3 (LIGGGHTS packs by random trial: it places no more than ~0.32)",
        ge=0, le=0.3)
    initial_bed_settle: Time = _f(
        0.0, "the bed packed at t = 0 first settles under gravity, DEM only, for", "s",
        "0 (as packed) | ~0.1 s (a 2 mm bed comes to rest near 0.5-0.6 solids)",
        ge=0, le=1.0)
    initial_suspension: StrictBool = _f(
        False, "the whole charge spread through the liquid at t = 0 (outside the MRF zone"
        " and clear of the walls) instead of entering through the band", "",
        "false (thesis: insertion) | true: a suspension's start without the insertion ramp"
        " (benchmarks of the suspended state, a quick look at a steady state)")

    @model_validator(mode="after")
    def _one_start(self) -> Schedule:
        if self.initial_suspension and self.initial_bed_fraction > 0:
            raise ValueError(
                "initial_suspension and initial_bed_fraction > 0 exclude each other (the "
                "charge starts either spread through the liquid or packed on the bottom); "
                "hint: set initial_bed_fraction = 0")
        return self

    @property
    def all_in_at_start(self) -> bool:
        """The whole charge is placed before the first step (bed or suspension)."""
        return self.initial_bed_fraction > 0 or self.initial_suspension


class Ert(Section):
    """ERT sensing planes and rings (read by ``stirtank post``, see ert/layout.py)."""

    planes: list[Length] = _f([0.045, 0.09, 0.135, 0.18], "plane heights above the bottom",
                              "m", "thesis: 0.045 m apart")
    slab_thickness: Length = _f(0.0254, "slab thickness around each plane", "m",
                                "thesis: 1 inch electrodes", gt=0)
    rings: int = _f(6, "concentric rings per plane", "", "thesis: 6", ge=2, le=100)
    ring_spacing: Literal["equal-width", "equal-area"] = _f(
        "equal-width", "ring spacing", "", "equal-width | equal-area")


class CaseSpec(BaseModel):
    """The whole case file. ``impeller`` and ``mrf`` absent: an unstirred tank."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    name: str = Field("case", description="case name", pattern=r"^[A-Za-z0-9_.-]+$")
    tank: Tank = Tank()
    baffles: Baffles = Baffles()
    impeller: Impeller | None = Impeller()
    mrf: Mrf | None = Mrf()
    particles: Particles = Particles(weight_fraction=0.05)
    fluid: Fluid = Fluid()
    models: Models = Models()
    numerics: Numerics = Numerics.model_validate({})
    schedule: Schedule = Schedule()
    ert: Ert = Ert()

    @model_validator(mode="before")
    @classmethod
    def _no_impeller(cls, data: Any) -> Any:
        """``[impeller] type = "none"`` is how a case file says: unstirred, no MRF zone."""
        if isinstance(data, dict):
            imp = data.get("impeller")
            if isinstance(imp, dict) and imp.get("type") == "none":
                extra = sorted(set(imp) - {"type"})
                if extra:
                    raise ValueError(f"impeller.type = 'none' takes no other keys (got {extra})")
                if data.get("mrf") is not None:
                    raise ValueError("impeller.type = 'none': remove the [mrf] section")
                data = {**data, "impeller": None, "mrf": None}
        return data

    @model_validator(mode="after")
    def _mrf_needs_impeller(self) -> CaseSpec:
        if (self.impeller is None) != (self.mrf is None):
            raise ValueError("[impeller] and [mrf] go together: give both or neither")
        return self


SECTIONS = ("tank", "baffles", "impeller", "mrf", "particles", "fluid", "models",
            "numerics", "schedule", "ert")
