"""A walk over bad inputs as a new user makes them, through the real ``stirtank`` entry
point: each is refused with exit 2, names the key (or option) the user set and the
limit, writes nothing, and no traceback reaches the screen."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest
from click.testing import CliRunner

from stirtank_orchestrator.cli import main

#: (case-file text below ``name``, the key the message must name, the limit it must give)
CASE_FILE_CASES = [
    ("[tank]\ndiameter = -0.2", "tank.diameter", "(0, 20] m"),
    ("[tank]\ndiameter = 0", "tank.diameter", "(0, 20] m"),
    ("[tank]\nliquid_height = 100", "tank.liquid_height", "(0, 50] m"),
    ('[tank]\ndiameter = "25 s"', "tank.diameter", "wrong unit"),
    ('[tank]\ndiameter = "25 furlong"', "tank.diameter", "unknown unit"),
    ("[tank]\ndiamter = 0.25", "tank.diamter", "one of"),
    ("[tank]\ninflow = -1", "tank.inflow", "[0, 10] m/s"),
    ("[baffles]\ncount = 40", "baffles.count", "[0, 16]"),
    ("[baffles]\nwidth = 0.2", "baffles.width", "< T/2 - wall_gap"),
    ("[impeller]\ndiameter = 0.3", "impeller.diameter", "< T = 0.251 m"),
    ("[impeller]\ndiameter = 0.2", "impeller.diameter", "blade tip radius"),
    ("[impeller]\nclearance = 0.3", "impeller.clearance", ") m"),
    ("[impeller]\nblade_width = 0.2", "impeller.blade_width", "<= D/2"),
    ("[impeller]\nblade_thickness = 0.03", "impeller.blade_thickness", "< blade_width"),
    ("[impeller]\nrpm = nan", "impeller.rpm", "(0, 20000] rpm"),
    ("[impeller]\nrpm = inf", "impeller.rpm", "(0, 20000] rpm"),
    ("[impeller]\nrpm = -550", "impeller.rpm", "(0, 20000] rpm"),
    ('[impeller]\nrotation = "left"', "impeller.rotation", "clockwise"),
    ("[mrf]\nradius = 0.11", "mrf.radius", ") m"),
    ("[mrf]\nheight = -0.01", "mrf.height", "(0, inf) m"),
    ("[particles]\ndiameter = -0.002", "particles.diameter", "(0, 0.1] m"),
    ("[particles]\nweight_fraction = 1.2", "particles.weight_fraction", "(0, 1)"),
    ("[particles]\nweight_fraction = 0.6", "particles.weight_fraction", "X_t < 0.55"),
    ("[particles]\ncount = 40000000", "particles.count", "X_t < 0.55"),
    ("[particles]\nweight_fraction = 0.05\ncount = 10", "particles", "exactly one"),
    ("[particles]\nrestitution = 1.5", "particles.restitution", "(0, 1]"),
    ("[particles]\npoisson_ratio = 0.5", "particles.poisson_ratio", "(0, 0.5)"),
    ('[models]\ndrag = "Stokes"', "models.drag", "SyamlalOBrien"),
    ('[models]\npressure_gradient = "yes"', "models.pressure_gradient", "boolean"),
    ("[models]\nbuoyancy = true", "models.buoyancy", "one of them"),
    ("[models]\nvoidfraction_min = 1.0", "models.voidfraction_min", "(0, 1)"),
    ('[models]\nturbulence = "kOmega"', "models.turbulence", "realizableKE"),
    ("[numerics]\ncfd_dt = 0.1\ndem_dt = 1e-5", "numerics.cfd_dt", "[10, 1000]"),
    ("[numerics]\ncfd_dt = 1e-4", "numerics.cfd_dt", "[10, 1000]"),
    ("[numerics]\ndem_dt = 1e-4\ncfd_dt = 1e-2", "numerics.dem_dt", "Rayleigh step"),
    ("[numerics]\nmesh_size = 0", "numerics.mesh_size", "(0, inf) m"),
    ("[numerics]\nmax_courant = 0", "numerics.max_courant", ""),
    ("[numerics]\nn_outer_correctors = 50", "numerics.n_outer_correctors", "[1, 20]"),
    ("[numerics]\nwrite_interval = 0.0015", "numerics.write_interval", "multiple of cfd_dt"),
    ("[schedule]\ninsertion_start = 20.0", "schedule.insertion_start", "< end_time = 10 s"),
    ("[schedule]\nend_time = 0.5", "schedule.insertion_duration", "end_time - insertion"),
    ("[schedule]\ninitial_bed_fraction = 0.5", "schedule.initial_bed_fraction", "[0, 0.3]"),
    ('[schedule]\ninitial_flow = "later"', "schedule.initial_flow", "transient"),
    ("[ert]\nplanes = [0.045, 0.3]", "ert.planes", "inside the liquid"),
    ("[ert]\nrings = 0", "ert.rings", ""),
]

#: (argv after ``stirtank``, with {case} for a valid case folder; the option it must name)
OPTION_CASES = [
    (["post", "{case}", "--dt", "-1"], "--dt"),
    (["post", "{case}", "--window", "0"], "--window"),
    (["post", "{case}", "--xt", "2"], "--xt"),
    (["run", "{case}", "--np", "0"], "--np"),
    (["mesh", "{case}", "--np", "0"], "--np"),
    (["init", "--preset", "thesis", "{case}/new"], "--preset"),
    (["sweep", "thesis-table8", "--np", "0"], "--np"),
    (["sweep", "thesis-table8", "--backend", "pbs"], "--backend"),
    (["sweep", "thesis-table8", "--backend", "slurm", "--time", "1h; id"], "--time"),
    (["sweep", "no-such-sweep", "--dry-run"], "no-such-sweep"),
]


def _files(folder: Path) -> dict[str, str]:
    """Every path under ``folder`` with its content's SHA-256 (folders: "dir"): a refusal
    leaves names and contents as they were."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            if p.is_file() else "dir" for p in sorted(folder.rglob("*"))}


@pytest.mark.parametrize("command", ["check", "mesh", "run"])
@pytest.mark.parametrize(("text", "key", "limit"), CASE_FILE_CASES,
                         ids=[c[1] + ":" + c[0].split("\n")[-1] for c in CASE_FILE_CASES])
def test_bad_case_file_is_refused_naming_key_and_limit(tmp_path, text, key, limit, command):
    (tmp_path / "case.toml").write_text(f'name = "walk"\n{text}\n')
    before = _files(tmp_path)
    result = CliRunner().invoke(main, [command, str(tmp_path)])
    out = result.output
    assert result.exit_code == 2, out
    assert isinstance(result.exception, SystemExit), result.exception  # no traceback
    assert f"{key} = " in out and limit in out, out
    assert "allowed:" in out or "exactly one" in out
    assert _files(tmp_path) == before


@pytest.mark.parametrize(("argv", "option"), OPTION_CASES,
                         ids=[" ".join(c[0][:1] + c[0][2:]) for c in OPTION_CASES])
def test_bad_option_is_refused_naming_it(tmp_path, argv, option):
    case = tmp_path / "case"
    case.mkdir()
    (case / "case.toml").write_text('name = "walk"\n')
    before = _files(tmp_path)
    result = CliRunner().invoke(main, [a.format(case=case) for a in argv])
    assert result.exit_code == 2, result.output
    assert isinstance(result.exception, SystemExit), result.exception
    assert option in result.output, result.output
    assert _files(tmp_path) == before


def test_the_walk_covers_at_least_forty_inputs():
    assert len(CASE_FILE_CASES) + len(OPTION_CASES) >= 40
