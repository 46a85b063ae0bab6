"""The thesis's insertion schedule as batches the solver defines (``case.insertion``).

From the definitions: the batches add up to the plan's count exactly, start at
``insertion_start`` and are evenly spread over ``insertion_duration`` at whole DEM steps;
each fix has its own seed, so no two batches (or ranks, which add 0..p-1 to a seed) draw
the same stream; and the couplingProperties the solver reads lists them in step order.
"""

from __future__ import annotations

import re

import pytest

from stirtank_orchestrator.case.insertion import (
    MIN_BATCHES,
    SEED_STRIDE,
    SETUP_STEP,
    batches,
    last_batch_time,
)
from stirtank_orchestrator.case_model import CaseSpec, plan
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.geometry.tank import TankGeometry
from stirtank_orchestrator.openfoam.coupling import write_coupling_properties


@pytest.fixture
def thesis():
    spec = CaseSpec.model_validate(preset_data("thesis-550rpm"))
    return spec, TankGeometry.from_spec(spec), plan(spec)


def test_thesis_batches_cover_the_charge_on_its_schedule(thesis):
    spec, geo, pl = thesis
    out = batches(spec, geo, pl)
    s = spec.schedule
    assert len(out) >= MIN_BATCHES
    assert sum(b.count for b in out) == pl.n_particles == 62904
    assert max(b.count for b in out) - min(b.count for b in out) <= 1
    steps = [b.step for b in out]
    gaps = {b - a for a, b in zip(steps, steps[1:], strict=False)}
    assert len(gaps) == 1  # evenly spaced
    (gap,) = gaps
    assert steps[0] == max(SETUP_STEP, round(s.insertion_start / pl.dem_dt))
    assert gap == round(s.insertion_duration / pl.dem_dt) // len(out)
    assert last_batch_time(spec, geo, pl) < s.insertion_start + s.insertion_duration
    seeds = [int(re.search(r"seed (\d+)", b.command).group(1)) for b in out]
    assert min(b - a for a, b in zip(seeds, seeds[1:], strict=False)) >= SEED_STRIDE - 300
    # LIGGGHTS aborts on any other seed: no divisor up to the square root
    assert all(all(s % f for f in range(2, int(s**0.5) + 1)) for s in seeds)
    for b in out:
        assert b.command.startswith(f"fix {b.fix} all insert/rate/region ")
        assert f" nparticles {b.count} " in b.command and f" start {b.step} " in b.command
        # twice the batch offered per step from its step on: all in at once unless the band
        # is crowded (the cap is nparticles)
        rate = float(re.search(r"particlerate (\S+)", b.command).group(1))
        assert rate * pl.dem_dt == pytest.approx(2 * b.count, rel=1e-12)


def test_coupling_properties_list_every_batch_for_the_solver(thesis, tmp_path):
    spec, geo, pl = thesis
    out = batches(spec, geo, pl)
    (tmp_path / "constant").mkdir()
    path = write_coupling_properties(
        tmp_path, dem_time_step=pl.dem_dt, rho_fluid=1000.0, reference_diameter=0.002,
        model_type="B", implicit_particle_drag=True, drag_model="DiFelice",
        void_fraction_model="divided", voidfraction_min=0.3, force_models="", model_coeffs="",
        insertion=out, smoothing_length=0.0, max_courant=10.0, min_voidfraction_raw=0.05,
        max_lost_particles=62)
    text = path.read_text()
    block = text[text.index("insertion\n{"):]
    found = re.findall(r"^    (ins\d+)\n    \{\n        step\s+(\d+);\n        count\s+(\d+);"
                       r"\n        command\s+\"([^\"]+)\";", block, re.M)
    assert [(f, int(s), int(c), cmd) for f, s, c, cmd in found] == \
        [(b.fix, b.step, b.count, b.command) for b in out]
