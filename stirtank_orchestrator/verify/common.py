"""What every verification scene shares: parameters, case writing, the result record."""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path

import numpy as np

from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.liggghts.scripts import Contact
from stirtank_orchestrator.openfoam.coupling import write_coupling_properties
from stirtank_orchestrator.openfoam.dictionaries import BOX_FACES, Patch, write_dict, write_field
from stirtank_orchestrator.physics.drag import DRAG_LAWS


@dataclass(frozen=True)
class SceneParameters:
    """Every physical and numerical input of a scene, by name (``--set key=value``)."""

    dp: float = 0.002  # particle diameter [m]
    rho_p: float = 2500.0  # particle density [kg/m3]
    rho_f: float = 998.2  # fluid density [kg/m3]
    mu: float = 0.001003  # fluid dynamic viscosity [Pa s]
    drag: str = "DiFelice"
    g: float = 9.81
    dt_dem: float = 2.0e-5
    dt_cfd: float = 1.0e-3
    end_time: float = 0.0  # [s]; 0: the scene sizes its own run
    youngs_modulus: float = 1.0e7
    restitution: float = 0.9
    sliding_friction: float = 0.3
    rolling_friction: float = 0.1
    model_type: str = "A"
    void_fraction_model: str = "centre"
    smoothing_length: float = 0.0
    implicit_particle_drag: bool = False
    n_procs: int = 1
    cell_size: float = 0.01  # fluid cell edge [m]
    u_over_umf: float = 2.0  # fluidized-bed: inlet superficial velocity / U_mf (< 1: Ergun)
    particles: int = 0  # particle count; 0: the scene decides
    voidfraction: float = 0.9  # hindered-settling: the suspension's fluid fraction
    extra: Mapping[str, float] = field(default_factory=dict)

    def with_overrides(self, overrides: Mapping[str, str]) -> SceneParameters:
        """Apply ``key=value`` strings, refusing unknown keys and bad values by name."""
        known = {f.name: f for f in fields(self) if f.name != "extra"}
        changes: dict[str, object] = {}
        for key, raw in overrides.items():
            if key not in known:
                raise BadInput(f"--set {key}: unknown parameter; valid: {sorted(known)}")
            kind = type(getattr(self, key))
            try:
                if kind is bool:
                    changes[key] = raw.lower() in ("1", "true", "yes", "on")
                else:
                    changes[key] = kind(raw)
            except ValueError:
                raise BadInput(f"--set {key}={raw}: expected a {kind.__name__}") from None
        return replace(self, **changes).validated()

    def validated(self) -> SceneParameters:
        """Refuse unphysical inputs before anything is written."""
        positive = ("dp", "rho_p", "rho_f", "mu", "dt_dem", "dt_cfd", "cell_size",
                    "youngs_modulus")
        if not (self.end_time >= 0 and math.isfinite(self.end_time)):
            raise BadInput(f"end_time = {self.end_time}: must be >= 0 (0: the scene decides)")
        for name in positive:
            value = getattr(self, name)
            if not (value > 0 and math.isfinite(value)):
                raise BadInput(f"{name} = {value}: must be a finite number > 0")
        if self.drag not in DRAG_LAWS:
            raise BadInput(f"drag = {self.drag!r}: valid laws are {sorted(DRAG_LAWS)}")
        if self.model_type not in ("A", "B"):
            raise BadInput(f"model_type = {self.model_type!r}: must be 'A' or 'B'")
        if self.void_fraction_model not in ("centre", "divided"):
            raise BadInput(
                f"void_fraction_model = {self.void_fraction_model!r}: 'centre' or 'divided'"
            )
        ratio = self.dt_cfd / self.dt_dem
        if abs(ratio - round(ratio)) > 1e-6 * ratio or not 10 <= round(ratio) <= 1000:
            raise BadInput(
                f"dt_cfd/dt_dem = {ratio:.6g}: must be a whole number in [10, 1000]; "
                "change dt_cfd or dt_dem"
            )
        if not 0 < self.restitution <= 1:
            raise BadInput(f"restitution = {self.restitution}: allowed (0, 1]")
        if not 0 < self.u_over_umf <= 20:
            raise BadInput(f"u_over_umf = {self.u_over_umf}: allowed (0, 20]")
        if not 0.5 <= self.voidfraction < 1:
            raise BadInput(f"voidfraction = {self.voidfraction}: allowed [0.5, 1)")
        if self.particles < 0:
            raise BadInput(f"particles = {self.particles}: must be >= 0 (0: scene default)")
        if self.n_procs < 1:
            raise BadInput(f"n_procs = {self.n_procs}: must be >= 1")
        return self

    @property
    def nu(self) -> float:
        return self.mu / self.rho_f

    @property
    def contact(self) -> Contact:
        """The Hertz-Mindlin material of the scene's beads (Poisson ratio as the thesis)."""
        return Contact(self.youngs_modulus, 0.25, self.restitution, self.sliding_friction,
                       self.rolling_friction)

    @property
    def dem_steps(self) -> int:
        return round(self.dt_cfd / self.dt_dem)


@dataclass
class SceneResult:
    """The JSON record a scene writes (``stirtank verify ... --json``)."""

    scene: str
    parameters: dict[str, object]
    measured: dict[str, float]
    reference: dict[str, float]
    relative_error: dict[str, float]
    target: dict[str, float]
    wall_time_s: float
    voidfraction: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return all(abs(self.relative_error[k]) <= self.target[k] for k in self.target)

    def to_json(self) -> str:
        record = asdict(self)
        record["passed"] = self.passed
        return json.dumps(record, indent=2, sort_keys=True)


def rel_err(measured: float, reference: float) -> float:
    return (measured - reference) / reference


@contextmanager
def scratch_case(keep: Path | None) -> Iterator[Path]:
    """A case folder: ``keep`` if given (left for inspection), else a temporary one."""
    if keep is not None:
        if keep.exists():
            shutil.rmtree(keep)
        keep.mkdir(parents=True)
        yield keep
        return
    tmp = Path(tempfile.mkdtemp(prefix="stirtank-verify-"))
    try:
        yield tmp
    finally:
        if not os.environ.get("STIRTANK_KEEP_CASES"):
            shutil.rmtree(tmp, ignore_errors=True)


def write_common_dicts(case: Path, p: SceneParameters, write_every: int, functions: str = "",
                       coupled: bool = True, force_models: str = "pressureGradient",
                       checks: Mapping[str, float] | None = None,
                       extra_coupling: str = "") -> None:
    """controlDict, schemes, solution, transport, laminar flow, g and (if coupled) coupling."""
    write_dict(case, "system/controlDict", end_time=p.end_time, delta_t=p.dt_cfd,
               write_every=write_every, purge_write=0, functions=functions)
    write_dict(case, "system/fvSchemes", div_u="Gauss limitedLinearV 1")
    write_dict(case, "system/fvSolution", p_tolerance=1e-8, u_tolerance=1e-8, n_outer=1,
               n_correctors=2, pimple_extra="")
    write_dict(case, "system/decomposeParDict", n_procs=p.n_procs, split=f"1 1 {p.n_procs}")
    write_dict(case, "constant/transportProperties", nu=f"[0 2 -1 0 0 0 0] {p.nu!r}")
    write_dict(case, "constant/turbulenceProperties", simulation_type="laminar", ras_block="")
    if not coupled:
        return
    write_dict(case, "constant/g", gx=0.0, gy=0.0, gz=-p.g)
    c = {"max_courant": 1.0, "min_voidfraction_raw": 0.05, "max_lost_particles": 0}
    c.update(checks or {})
    write_coupling_properties(
        case, dem_time_step=p.dt_dem, rho_fluid=p.rho_f,
        reference_diameter=p.dp, model_type=p.model_type,
        implicit_particle_drag=p.implicit_particle_drag, drag_model=p.drag,
        void_fraction_model=p.void_fraction_model, voidfraction_min=0.3,
        force_models=force_models, model_coeffs=extra_coupling,
        insertion=(),  # the scenes' scripts create their particles
        smoothing_length=p.smoothing_length,
        **c,
    )


def write_flow_fields(case: Path, u_bc: Mapping[str, str], p_bc: Mapping[str, str],
                      u0: str = "(0 0 0)") -> None:
    write_field(case, "U", "volVectorField", "[0 1 -1 0 0 0 0]", u0, u_bc)
    write_field(case, "p", "volScalarField", "[0 2 -2 0 0 0 0]", "0", p_bc)


def periodic_column_patches(bottom: tuple[str, str], top: tuple[str, str]) -> list[Patch]:
    """A column periodic in x and y, with given (U, p) conditions on its bottom and top."""
    return [
        Patch("xmin", "cyclic", "type cyclic;", "type cyclic;", BOX_FACES["xmin"],
              "        neighbourPatch xmax;\n"),
        Patch("xmax", "cyclic", "type cyclic;", "type cyclic;", BOX_FACES["xmax"],
              "        neighbourPatch xmin;\n"),
        Patch("ymin", "cyclic", "type cyclic;", "type cyclic;", BOX_FACES["ymin"],
              "        neighbourPatch ymax;\n"),
        Patch("ymax", "cyclic", "type cyclic;", "type cyclic;", BOX_FACES["ymax"],
              "        neighbourPatch ymin;\n"),
        Patch("bottom", "patch" if "fixedValue" in bottom[0] else "wall", bottom[0], bottom[1],
              BOX_FACES["zmin"]),
        Patch("top", "patch" if "fixedValue" in top[1] else "wall", top[0], top[1],
              BOX_FACES["zmax"]),
    ]


def write_patch_fields(case: Path, patches: list[Patch]) -> None:
    write_flow_fields(case, {pt.name: pt.u for pt in patches}, {pt.name: pt.p for pt in patches})


def area_average_function(name: str, patch: str, every: int) -> str:
    """controlDict function object: area-averaged p on a patch, every N steps."""
    return (
        f"    {name}\n    {{\n        type surfaceFieldValue;\n"
        '        libs ("libfieldFunctionObjects.so");\n'
        f"        writeControl timeStep;\n        writeInterval {every};\n"
        f"        regionType patch;\n        name {patch};\n        operation areaAverage;\n"
        "        fields (p);\n        writeFields false;\n        log false;\n    }"
    )


def read_function_series(case: Path, name: str) -> np.ndarray:
    """(time, value) rows a function object wrote under postProcessing/<name>/."""
    rows = []
    for path in sorted((case / "postProcessing" / name).glob("*/*.dat")):
        for line in path.read_text().splitlines():
            if line and not line.startswith("#"):
                t, v = line.split()[:2]
                rows.append((float(t), float(v)))
    return np.array(sorted(rows))
