"""Named starting points for ``stirtank init --preset NAME``.

Each preset is the model defaults (the thesis set-up) plus a few overrides, so a preset
never restates what the thesis already fixes and the defaults stay in one place.
"""

from __future__ import annotations

from typing import Any

#: name -> (one-line purpose, overrides by section)
PRESETS: dict[str, tuple[str, dict[str, Any]]] = {
    "thesis-550rpm": (
        "the thesis's base case 1C at 550 RPM (Tran 2017, Tables 4, 7, 8): 5 wt% glass "
        "beads, coarse mesh, 5 s transient spin-up; pressure gradient, virtual mass and "
        "Saffman on as in the thesis's best case (Magnus and Basset off, section 5.2.2)",
        {
            "name": "thesis-550rpm",
            # the thesis's own charge (5 wt% of its tank, Table 7); 5 wt% of this
            # geometry's liquid volume would be 61,849 beads
            "particles": {"count": 62904},
            # implicit particle drag: a bead a blade strikes in a packed cell at the blade
            # relaxes in 0.5 ms, half the coupling interval (pre-flight's dense rule)
            "models": {"drag": "SyamlalOBrien", "pressure_gradient": True,
                       "virtual_mass": True, "saffman": True, "turbulence": "realizableKE",
                       "implicit_particle_drag": True},
            # 1 s of insertion, then 6.1 s of suspension: the first thesis runs were
            # steady from ~3.2 s, which leaves ~3.9 s (~78 dumps) to average; 7.1 s keeps
            # the whole schedule within 3 h on 2 cores (validation/thesis-550rpm)
            "schedule": {"initial_flow": "transient", "spinup_time": 5.0,
                         "insertion_start": 0.0, "insertion_duration": 1.0,
                         "end_time": 7.1},
            # the thesis's interval puts Courant ~6 at the blade tips of the coarse tet
            # mesh: four under-relaxed PIMPLE outer correctors keep each step converged
            # there (one corrector diverges at t = 0.001 s, Co 6.9). One pressure
            # solve in each (no second corrector, no non-orthogonal one: the outer loop
            # iterates both) costs 39 % less fluid time than four and gives the same
            # answer against the 5x smaller step (validation/thesis-550rpm/interval.json).
            # The step's last solves go 3 orders (p) and 2 (U, k, epsilon) below their
            # start, not to 1e-7: the outer loop hands the next step a 10-30 % pressure
            # residual anyway, and the full solve was 22 of the step's 31 GAMG cycles
            # (docs/scaling.md, "The step's last solves to a relative tolerance")
            "numerics": {"dem_dt": 2.0e-5, "cfd_dt": 1.0e-3, "mesh_level": "coarse",
                         "write_interval": 0.5, "dump_interval": 0.05,
                         "n_outer_correctors": 4, "n_correctors": 1,
                         "n_non_orthogonal_correctors": 0, "final_p_rel_tol": 1e-3,
                         "final_u_rel_tol": 1e-2, "max_courant": 10.0},
        },
    ),
    "demo": (
        "the thesis tank, impeller and speed, sized to run end to end in under 15 min on "
        "2 cores: 0.25 wt% beads (~3,000), a ~19k-cell mesh, the liquid flow developed by "
        "a steady MRF solve (400 SIMPLE iterations, ~20 s serial; it replaces a 0.2 s "
        "transient spin-up of ~1 min that is still far from developed), then 0.6 s "
        "coupled; cfd_dt 2e-4 s keeps the Courant number near 1.4 at the blade edges of "
        "this coarse tet mesh (1e-3 s diverges there, also in pimpleFoam)",
        {
            "name": "demo",
            "particles": {"weight_fraction": 0.0025},
            "models": {"drag": "SyamlalOBrien", "pressure_gradient": True,
                       "turbulence": "realizableKE", "void_fraction": "divided"},
            "schedule": {"initial_flow": "steady", "steady_iterations": 400,
                         "spinup_time": 0.2, "insertion_start": 0.0,
                         "insertion_duration": 0.3, "end_time": 0.6},
            "numerics": {"dem_dt": 2.0e-5, "cfd_dt": 2.0e-4, "mesh_size": 0.02,
                         "write_interval": 0.3, "dump_interval": 0.05, "max_courant": 3.0},
        },
    ),
    "single-phase-mrf": (
        "verification scene: the thesis tank and impeller in water, no particles, laminar "
        "at 60 RPM (the solver must be pimpleFoam with MRF)",
        {
            "name": "single-phase-mrf",
            "impeller": {"rpm": 60.0},
            "particles": {"count": 0},
            "models": {"turbulence": "laminar"},
            "schedule": {"initial_flow": "none", "end_time": 0.5},
            "numerics": {"mesh_size": 0.015, "write_interval": 0.5, "dump_interval": 0.5},
        },
    ),
    "settling": (
        "verification scene: one bead settling in a still, unbaffled, unstirred column "
        "(no MRF, no turbulence)",
        {
            "name": "settling",
            "tank": {"diameter": 0.05, "liquid_height": 0.15},
            "baffles": {"count": 0},
            "impeller": {"type": "none"},
            "particles": {"count": 1},
            "models": {"turbulence": "laminar", "drag": "DiFelice", "void_fraction": "centre"},
            "schedule": {"initial_flow": "none", "insertion_duration": 0.01,
                         "insertion_depth": 0.01, "end_time": 0.3},
            "numerics": {"mesh_size": 0.01, "write_interval": 0.3, "dump_interval": 0.01},
            "ert": {"planes": [0.03, 0.06, 0.09, 0.12]},
        },
    ),
    "hindered-settling": (
        "verification scene: a uniform suspension (eps = 0.9) of 2 mm beads settling in a "
        "closed, still column; `stirtank verify hindered-settling` uses a box periodic in "
        "x, y, this preset is the same physics in a small unbaffled cylinder (its wall "
        "slows the suspension near it: compare the middle of the column with "
        "Richardson-Zaki)",
        {
            "name": "hindered-settling",
            "tank": {"diameter": 0.036, "liquid_height": 0.24},
            "baffles": {"count": 0},
            "impeller": {"type": "none"},
            "particles": {"volume_fraction": 0.1},
            "models": {"turbulence": "laminar", "drag": "DiFelice", "void_fraction": "centre"},
            "schedule": {"initial_flow": "none", "insertion_duration": 0.02,
                         "insertion_depth": 0.23, "end_time": 0.35},
            # 3 cells across, 20 high, as the verify scene; 6 d_p (Eq. 25 on tets). Each
            # insertion batch spikes the interstitial Courant number to ~3.4 for one step
            # (measured); it falls to ~0.3 once the suspension is in
            "numerics": {"mesh_size": 0.012, "write_interval": 0.35, "dump_interval": 0.01,
                         "max_courant": 5.0},
            "ert": {"planes": [0.05, 0.1, 0.15, 0.2]},
        },
    ),
    "fluidized-bed": (
        "verification scene: 3,000 beads of 2 mm fluidized by water flowing up through the "
        "bottom at 2 U_mf (U_mf = 0.025 m/s from Ergun at eps_mf = 0.42); `stirtank verify "
        "fluidized-bed` uses a box periodic in x, y, this preset is the same physics in a "
        "small unbaffled cylinder whose bottom is the distributor (tank.inflow): the bed's "
        "pressure drop should carry its buoyant weight. The case writer uses the cell "
        "drag velocity here (dragVelocity flux, the box scene's choice on hexahedra, "
        "diverged on these tetrahedra at its second step)",
        {
            "name": "fluidized-bed",
            "tank": {"diameter": 0.036, "liquid_height": 0.12, "inflow": 0.05},
            "baffles": {"count": 0},
            "impeller": {"type": "none"},
            "particles": {"count": 3000},
            "models": {"turbulence": "laminar", "drag": "DiFelice", "void_fraction": "divided"},
            "schedule": {"initial_flow": "none", "insertion_duration": 0.2,
                         "insertion_depth": 0.03, "end_time": 1.2},
            "numerics": {"mesh_size": 0.012, "write_interval": 0.6, "dump_interval": 0.05},
            "ert": {"planes": [0.02, 0.05, 0.08], "slab_thickness": 0.01},
        },
    ),
}


def _variant(base: str, purpose: str, **changes: dict[str, Any]) -> tuple[str, dict[str, Any]]:
    """Preset ``base`` with some of its sections' keys changed: a variant restates only
    what differs."""
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in PRESETS[base][1].items()}
    for section, keys in changes.items():
        if isinstance(keys, dict):
            data[section] = {**data.get(section, {}), **keys}
        else:
            data[section] = keys
    return purpose, data


PRESETS["thesis-550rpm-pinelli"] = _variant(
    "thesis-550rpm",
    "thesis-550rpm with the drag raised by the liquid's turbulence (Pinelli et al. 2001, "
    "models.turbulent_drag) and without virtual mass, the variant recorded in "
    "validation/thesis-550rpm-pinelli: the explicit virtual mass diverges with the stiffer "
    "drag, and the implicit form came after the run",
    name="thesis-550rpm-pinelli",
    models={"turbulent_drag": "Pinelli", "virtual_mass": False},
)


PRESETS["thesis-550rpm-pinelli-vm"] = _variant(
    "thesis-550rpm",
    "thesis-550rpm (the thesis's force set 1C, virtual mass included) with the Pinelli "
    "turbulent drag; the virtual mass implicit, the form that stays stable with the stiffer "
    "drag (validation/thesis-550rpm-pinelli/implicit_vm_screen.json)",
    name="thesis-550rpm-pinelli-vm",
    models={"turbulent_drag": "Pinelli", "virtual_mass": True,
            "virtual_mass_form": "implicit"},
)

def preset_names() -> list[str]:
    return sorted(PRESETS)


def preset_data(name: str) -> dict[str, Any]:
    """The overrides of preset ``name`` (a fresh copy)."""
    try:
        _, data = PRESETS[name]
    except KeyError:
        raise ValueError(f"unknown preset {name!r}; valid: {preset_names()}") from None
    return {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
