"""The bed packed at t = 0 (``schedule.initial_bed_fraction``): its LIGGGHTS script
holds the plan's count in a region whose height gives the asked solids fraction, settles
it dry before t = 0 when asked, and a resume never packs or settles it again."""

import math

import pytest

from stirtank_orchestrator.case.insertion import SETUP_STEP, batches, insertion_band
from stirtank_orchestrator.case.liggghts_script import bed_height, write_script
from stirtank_orchestrator.case_model import plan
from stirtank_orchestrator.geometry.tank import TankGeometry
from stirtank_orchestrator.stability.matrix import DENSE_BED
from stirtank_orchestrator.stability.scene import scene_spec


@pytest.fixture
def bed():
    spec = scene_spec("bed", DENSE_BED)
    return spec, TankGeometry.from_spec(spec), plan(spec)


def test_bed_height_gives_the_asked_fraction(bed):
    spec, geo, pl = bed
    _, r_out, _, _ = insertion_band(spec, geo)
    h = bed_height(spec, geo, pl)
    solids = 4000 * math.pi * 0.002**3 / 6
    assert solids / (math.pi * r_out**2 * h) == pytest.approx(0.28, rel=1e-12)
    # below the blades: the impeller does not cut into the bed at t = 0
    assert h < geo.clearance - geo.blade_half_height


def test_fresh_script_packs_the_whole_charge_once_and_resume_does_not(bed, tmp_path):
    spec, geo, pl = bed
    fresh = write_script(tmp_path, spec, geo, pl, ["tank"]).read_text()
    pack = [ln for ln in fresh.splitlines() if "insert/pack" in ln]
    assert len(pack) == 1 and "insert_every once" in pack[0]
    assert "particles_in_region 4000 " in pack[0] and "insert/rate" not in fresh
    # settled dry for 0.08 s = 4000 steps of 2e-5 s, then the counter restarts at 0
    lines = fresh.splitlines()
    at = lines.index("run 4000")
    assert lines[at - 1] == "fix settle all nve/sphere" and "reset_timestep 0" in lines[at:]
    assert "unfix ins" in lines[at:]
    resumed = write_script(tmp_path, spec, geo, pl, ["tank"], restart="DEM/restart/r").read_text()
    assert "insert/" not in resumed and "read_restart" in resumed
    assert "run 4000" not in resumed


# the charge spread through the liquid at t = 0 (``schedule.initial_suspension``) ------------
@pytest.fixture
def suspended():
    spec = scene_spec("suspended", {"schedule": {"initial_suspension": True}})
    return spec, TankGeometry.from_spec(spec), plan(spec)


def test_suspension_fills_the_liquid_outside_the_mrf_zone(suspended):
    """Two slabs of the annulus between shaft and baffles: below and above the rotating
    zone (no bead placed inside a blade or the hub), 1.5 d_p clear of bottom and top."""
    from stirtank_orchestrator.case.liggghts_script import suspension_regions

    spec, geo, _ = suspended
    d, mrf = spec.particles.diameter, spec.mrf
    (lo0, lo1), (hi0, hi1) = suspension_regions(spec, geo)
    assert lo0 == pytest.approx(1.5 * d) and hi1 == pytest.approx(geo.liquid_height - 1.5 * d)
    assert lo1 == pytest.approx(geo.clearance - 0.5 * mrf.height - 1.5 * d)
    assert hi0 == pytest.approx(geo.clearance + 0.5 * mrf.height + 1.5 * d)


def test_suspension_is_one_batch_at_the_set_up_step_and_resume_places_none(suspended,
                                                                          tmp_path):
    """The solver packs the charge into the two slabs at its set-up step (one fix, dropped
    after it); neither script inserts, and a resume's checkpoint is past that step."""
    spec, geo, pl = suspended
    fresh = write_script(tmp_path, spec, geo, pl, ["tank"]).read_text()
    assert "region ins union 2 sus0 sus1" in fresh and "insert/" not in fresh
    (only,) = batches(spec, geo, pl)
    assert only.step == SETUP_STEP and only.count == pl.n_particles
    assert "insert/pack" in only.command and "insert_every once" in only.command
    assert f"particles_in_region {pl.n_particles} " in only.command
    assert only.command.endswith("region ins")
    resumed = write_script(tmp_path, spec, geo, pl, ["tank"], restart="DEM/restart/r").read_text()
    assert "insert/" not in resumed and "read_restart" in resumed
    assert "region ins union 2 sus0 sus1" in resumed


def test_a_settled_bed_is_the_scripts_and_an_unsettled_one_the_solvers(bed):
    spec, geo, pl = bed
    assert batches(spec, geo, pl) == []  # packed and settled in the script
    quick = scene_spec("bed", {**DENSE_BED, "schedule": {**DENSE_BED["schedule"],
                                                          "initial_bed_settle": 0.0}})
    (only,) = batches(quick, TankGeometry.from_spec(quick), plan(quick))
    assert only.step == SETUP_STEP and "particles_in_region 4000 " in only.command


def test_suspension_excludes_a_packed_bed():
    from stirtank_orchestrator.case_model import SpecError

    with pytest.raises(SpecError, match="initial_suspension and initial_bed_fraction"):
        scene_spec("both", {"schedule": {"initial_suspension": True,
                                         "initial_bed_fraction": 0.2}})
