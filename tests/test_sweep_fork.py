"""Forked members: a member starts from a parent run's checkpoint with its own changes.

What a fork must keep (the beads: ids, count, positions at the fork) and what it must
change (the member's forces and contacts) are checked on the real solver with one bead
settling: after the fork it falls at the terminal velocity of the member's drag law, not
the parent's. The sweep-file syntax, the refusals and the stop rule are checked on their
own, with hand-made inputs."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import tomli_w

from stirtank_orchestrator.case.liggghts_script import RESET_STEP_VARIABLE
from stirtank_orchestrator.case_model import load, loads
from stirtank_orchestrator.case_model.presets import preset_data
from stirtank_orchestrator.ert.steady import mser_steady_state
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.physics.references import terminal_velocity
from stirtank_orchestrator.sweep.fork import _set_shaft_omega, fork_case, fork_changes
from stirtank_orchestrator.sweep.stop_rule import next_end_time, verdict
from stirtank_orchestrator.sweep.sweep_file import Overrides, SweepError, load_sweep

DP, RHO_P, RHO_F, MU = 0.002, 2500.0, 1000.0, 1.0e-3
T_FORK, T_PARENT_END, T_MEMBER_END = 0.125, 0.25, 0.35
#: one bead in a 10 mm cell makes eps >= 0.995 there: the drag it feels differs from the
#: eps = 1 law by at most eps^-4.7 - 1 ~ 2.4 % (Di Felice's exponent at Re ~ 460 plus
#: one), the terminal speed (drag ~ w^1.5 at that Re) by at most ~1.6 %; 3 % holds it
#: with margin, and the two laws' speeds (0.232, 0.267 m/s) differ by 15 %
SPEED_TOL = 0.03


def _settling_case(folder: Path, drag: str, end: float, numerics: dict | None = None,
                   models: dict | None = None, **particles: float) -> None:
    data = preset_data("settling")
    data["models"]["drag"] = drag
    data["models"].update(models or {})
    data["particles"].update(particles)
    data["schedule"]["end_time"] = end
    data["numerics"]["write_interval"] = T_FORK
    data["numerics"].update(numerics or {})
    folder.mkdir(parents=True)
    (folder / "case.toml").write_text(tomli_w.dumps(data))


def _last_bead(case: Path) -> tuple[np.ndarray, int]:
    """(id x y z vx vy vz of the one bead, bead count) in the last dump."""
    dumps = sorted((case / "DEM" / "post").glob("dump*.liggghts"),
                   key=lambda p: int(p.stem[4:]))
    lines = dumps[-1].read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    rows = [line.split() for line in lines[start:] if line.strip()]
    return np.array([float(v) for v in rows[0][:1] + rows[0][2:8]]), len(rows)


def _run(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", *argv],
                          capture_output=True, text=True, check=False)


@pytest.mark.slow
@pytest.mark.solver
def test_a_forked_member_keeps_the_beads_and_falls_at_its_own_drag_laws_speed(tmp_path):
    parent, member = tmp_path / "parent", tmp_path / "member"
    _settling_case(parent, "Gidaspow", T_PARENT_END)
    proc = _run("run", str(parent), "--np", "1")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    _settling_case(member, "DiFelice", T_MEMBER_END, restitution=0.5)
    record = fork_case(parent, member, load(member / "case.toml"), 1, at=T_FORK)
    assert record["time"] == T_FORK and record["parent"] == str(parent.resolve())
    assert record["changes"] == {"models.drag": ["Gidaspow", "DiFelice"],
                                 "particles.restitution": [0.9, 0.5]}
    proc = _run("run", str(member), "--np", "1", "--resume")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"resuming from the checkpoint at t = {T_FORK:g} s" in proc.stdout
    run = json.loads((member / "run.json").read_text())
    assert run["status"] == "complete" and run["forked_from"] == record
    assert run["particles_final"] == 1  # the bead of the parent, none inserted again
    # the member's dumps start after the fork: none of the parent's is copied
    steps = sorted(int(p.stem[4:]) for p in (member / "DEM" / "post").glob("dump*"))
    assert steps[0] * 2.0e-5 >= T_FORK - 1e-9
    bead_p, n_p = _last_bead(parent)
    bead_m, n_m = _last_bead(member)
    assert n_p == n_m == 1 and bead_p[0] == bead_m[0]  # the same bead, by id
    w_parent = terminal_velocity("Gidaspow", 1.0, DP, RHO_P, RHO_F, MU)
    w_member = terminal_velocity("DiFelice", 1.0, DP, RHO_P, RHO_F, MU)
    assert abs(-bead_p[6] / w_parent - 1) < SPEED_TOL
    assert abs(-bead_m[6] / w_member - 1) < SPEED_TOL
    assert abs(w_parent / w_member - 1) > 4 * SPEED_TOL  # the change is seen, not noise
    # the script the member ran holds its own contact property, and on the parent's DEM
    # step no reset of the step count (LIGGGHTS takes one only right before a run)
    script = (member / "in.liggghts.resume").read_text()
    assert "coefficientRestitution peratomtypepair 1 0.5" in script
    assert "reset_timestep" not in script and RESET_STEP_VARIABLE not in script


@pytest.mark.slow
@pytest.mark.solver
@pytest.mark.parametrize("virtual_mass", [False, True], ids=["no-vm", "explicit-vm"])
def test_a_fork_onto_a_shorter_dem_step_keeps_the_clock_and_the_bead(tmp_path,
                                                                      virtual_mass):
    """Table 8's 3G needs a 2.5x shorter DEM step than its parent: the member's dumps
    must still say the fluid's time (step x its own DEM step), so its bead is where the
    parent's is at the same time, and nothing is inserted again. With the base's
    explicit virtual mass the solver defines a fix (the kept velocity) after the script,
    and LIGGGHTS takes a restart's reset_timestep only right before a run: the reset is
    the solver's, at its first run (3G stopped there when the script held it)."""
    parent, member = tmp_path / "parent", tmp_path / "member"
    models = {"virtual_mass": True, "virtual_mass_form": "explicit"} if virtual_mass else {}
    _settling_case(parent, "Gidaspow", T_PARENT_END, models=models)
    proc = _run("run", str(parent), "--np", "1")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    dt_parent = json.loads((parent / "plan.json").read_text())["dem_dt"]
    _settling_case(member, "Gidaspow", T_PARENT_END, {"dem_dt": dt_parent / 2.5},
                   models=models, youngs_modulus=1.0e8)
    spec = load(member / "case.toml")
    record = fork_case(parent, member, spec, 1, at=T_FORK)
    assert record["changes"]["numerics.dem_dt"][1] == pytest.approx(dt_parent / 2.5)
    proc = _run("run", str(member), "--np", "1", "--resume")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    n_fork = round(T_FORK / (dt_parent / 2.5))
    script = (member / "in.liggghts.resume").read_text()
    assert f"variable        {RESET_STEP_VARIABLE} string {n_fork}" in script
    assert "reset_timestep" not in script
    # the solver's clock reads the asked-for step before its first run, and LIGGGHTS
    # got the reset right before that run
    assert f"Resumed at DEM step {n_fork} " in (member / "log.stirtankDemFoam").read_text()
    log = (member / "log.liggghts").read_text().splitlines()
    at = log.index(f"reset_timestep {n_fork}")
    assert log[at + 1].startswith("run ")
    run = json.loads((member / "run.json").read_text())
    assert run["status"] == "complete" and run["particles_final"] == 1
    dump_dt = spec.numerics.dump_interval
    times = {}
    for case, dt in ((parent, dt_parent), (member, dt_parent / 2.5)):
        for path in (case / "DEM" / "post").glob("dump*.liggghts"):
            times.setdefault(case.name, {})[round(int(path.stem[4:]) * dt / dump_dt)] = path
    # the member's dumps fall on the dump grid after the fork, on its own step
    assert min(times["member"]) * dump_dt >= T_FORK - 1e-9
    common = sorted(set(times["member"]) & set(times["parent"]))
    assert len(common) >= 8
    for k in common:
        a, b = (np.array(_bead_of(times[c][k])) for c in ("parent", "member"))
        assert a[0] == b[0]  # the same bead, by id
        # the drag is held over each coupling interval, and velocity Verlet integrates a
        # constant force exactly at any step: the two agree to the dumps' 6 digits
        # (measured: identical). A dump read at the wrong time is off by the 2.6 mm the
        # bead falls between dumps, or more
        assert np.abs(a[1:4] - b[1:4]).max() < 1e-4, (k, a, b)


def _bead_of(path: Path) -> list[float]:
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    row = lines[start].split()
    return [float(v) for v in row[:1] + row[2:8]]


def _spec(**changes: object):
    data = preset_data("thesis-550rpm")
    for key, value in changes.items():
        section, name = key.split(".")
        data.setdefault(section, {})[name] = value
    return loads(tomli_w.dumps(data), "test")


@pytest.mark.parametrize("key,value", [("particles.diameter", 0.003),
                                       ("numerics.mesh_level", "medium"),
                                       ("models.turbulence", "laminar"),
                                       ("particles.density", 2600.0)])
def test_a_change_the_restart_cannot_take_is_refused_by_name(key, value):
    parent = _spec().model_dump(mode="json")
    with pytest.raises(BadInput, match=key.replace(".", r"\.") + r".*start this member"):
        fork_changes(parent, _spec(**{key: value}))


def test_the_dem_step_may_change_on_a_fork_that_falls_on_the_new_step():
    from stirtank_orchestrator.sweep.fork import check_fork_time

    parent = _spec().model_dump(mode="json")
    g = _spec(**{"particles.youngs_modulus": 1.0e8, "numerics.dem_dt": 8.0e-6})
    assert fork_changes(parent, g)["numerics.dem_dt"][1] == 8.0e-6
    check_fork_time(7.1, g)  # 887,500 steps of 8 us
    with pytest.raises(BadInput, match=r"t = 7\.100003 s is not a whole number.*8e-06"):
        check_fork_time(7.1 + 3e-6, g)


def test_forces_contacts_and_speed_may_change_on_a_fork():
    parent = _spec().model_dump(mode="json")
    changes = fork_changes(parent, _spec(**{"models.drag": "DiFelice",
                                            "particles.sliding_friction": 0.15,
                                            "impeller.rpm": 650.0}))
    assert changes["models.drag"] == ["SyamlalOBrien", "DiFelice"]
    assert changes["particles.sliding_friction"] == [0.3, 0.15]
    assert changes["impeller.rpm"] == [550.0, 650.0]


def test_fork_refuses_a_checkpoint_before_the_suspension_and_a_folder_with_results(
        tmp_path):
    parent = tmp_path / "parent"
    _settling_case(parent, "Gidaspow", T_PARENT_END)
    (parent / ".stirtank").mkdir()
    spec = load(parent / "case.toml")
    (parent / ".stirtank" / "spec.json").write_text(json.dumps(spec.model_dump(mode="json")))
    member = tmp_path / "m"
    member.mkdir()
    (member / "run.json").write_text("{}")
    with pytest.raises(BadInput, match="already holds run.json"):
        fork_case(parent, member, spec, 1)
    with pytest.raises(BadInput, match="no checkpoint"):
        fork_case(parent, tmp_path / "m2", spec, 1)
    assert not (tmp_path / "m2" / "run.json").exists()


def test_a_new_speed_reaches_the_shaft_wall_of_the_checkpoint(tmp_path):
    (tmp_path / "U").write_text(
        "boundaryField\n{\n    shaft\n    {\n        type rotatingWallVelocity; origin (0 0 0);"
        "\n        axis (0 0 -1); omega 57.595865; value uniform (0 0 0);\n    }\n"
        "    tank { type noSlip; }\n}\n")
    _set_shaft_omega(tmp_path, 68.067841)
    text = (tmp_path / "U").read_text()
    assert "omega 68.067841;" in text and "57.59" not in text and "type noSlip;" in text


def _sweep_file(tmp_path: Path, extra: str) -> Path:
    path = tmp_path / "s.toml"
    path.write_text('name = "s"\n[base]\npreset = "thesis-550rpm"\n' + extra +
                    '[[variants]]\nname = "a"\nmodels.drag = "DiFelice"\n'
                    '[[variants]]\nname = "a-rest"\nmodels.drag = "DiFelice"\n'
                    'start = "rest"\n')
    return path


def _parent_record(folder: Path) -> None:
    """A parent's written-case record, as the case writer leaves it."""
    (folder / ".stirtank").mkdir(parents=True)
    (folder / ".stirtank" / "spec.json").write_text(json.dumps(_spec().model_dump(mode="json")))


def test_the_sweep_file_names_the_parent_and_members_fork_unless_told_rest(tmp_path):
    _parent_record(tmp_path / "runs" / "1c")
    sweep = load_sweep(str(_sweep_file(
        tmp_path, '[fork]\nparent = "runs/1c"\ntime = 7.1\n[stop]\nmax_time = 2.5\nSI = 0.02\n')))
    assert sweep.fork is not None and sweep.fork.parent == str((tmp_path / "runs/1c").resolve())
    assert sweep.fork.time == 7.1 and sweep.fork.stop.max_time == 2.5
    assert sweep.fork.stop.targets == {"SI": 0.02, "DI": 0.05}
    assert [m.start for m in sweep.members] == ["fork", "rest"]
    assert "start" not in sweep.members[1].settings


def test_a_member_the_restart_cannot_take_starts_from_rest_and_says_why(tmp_path):
    _parent_record(tmp_path / "p")
    path = tmp_path / "s.toml"
    path.write_text('name = "s"\n[base]\npreset = "thesis-550rpm"\n[[variants]]\nname = "g"\n'
                    'particles.density = 2600.0\n[[variants]]\nname = "f"\n'
                    'particles.sliding_friction = 0.9\n')
    sweep = load_sweep(str(path), Overrides(fork_from=str(tmp_path / "p")))
    starts = {m.name: (m.start, m.start_note) for m in sweep.members}
    assert starts["f"] == ("fork", "")
    assert starts["g"][0] == "rest" and "particles.density" in starts["g"][1]
    # asked for a fork in so many words, the same member is refused
    path.write_text(path.read_text().replace("particles.density = 2600.0", "particles."
                                             'density = 2600.0\nstart = "fork"'))
    with pytest.raises(SweepError, match="member g: fork: particles.density"):
        load_sweep(str(path), Overrides(fork_from=str(tmp_path / "p")))


@pytest.mark.parametrize("extra,match", [
    ('[stop]\nSI = 0.02\n', r"\[stop\] judges forked members"),
    ('[fork]\ntime = 7.1\n', r"\[fork\] takes parent"),
    ('[fork]\nparent = "p"\n[stop]\nSI = -1\n', r"stop\.SI = -1: allowed a number"),
    ('[fork]\nparent = "p"\n[stop]\nmin_time = 3\nmax_time = 2\n', r"min_time = 3 is after"),
    ('[fork]\nparent = "p"\n[stop]\nmin_n_eff = 1\n', r"stop\.min_n_eff = 1: allowed"),
])
def test_a_bad_fork_or_stop_table_is_refused_naming_the_key(tmp_path, extra, match):
    with pytest.raises(SweepError, match=match):
        load_sweep(str(_sweep_file(tmp_path, extra)))


STOP = {"min_time": 1.0, "max_time": 3.0, "step": 0.5, "targets": {"SI": 0.03, "DI": 0.05},
        "min_n_eff": 5.0}


def _results(steady: bool, hw_si: float, hw_di: float, n_eff: float = 8.0) -> dict:
    return {"steady_state": {"steady": steady, "t_start": 7.5},
            "uncertainty": {"SI": {"half_width": hw_si, "mean": 0.9, "n_eff": n_eff},
                            "DI": {"half_width": hw_di, "mean": 0.2, "n_eff": n_eff}}}


def test_the_stop_rule_waits_for_min_time_steadiness_and_both_targets_or_the_cap():
    assert verdict(_results(True, 0.01, 0.01), STOP, 7.1, 8.1)["done"]
    assert not verdict(_results(True, 0.01, 0.01), STOP, 7.1, 7.6)["done"]  # before min
    assert not verdict(_results(False, 0.01, 0.01), STOP, 7.1, 8.6)["done"]  # not steady
    assert not verdict(_results(True, 0.01, 0.06), STOP, 7.1, 8.6)["done"]  # DI too wide
    few = verdict(_results(True, 0.01, 0.01, n_eff=2.8), STOP, 7.1, 8.6)  # tau not known
    assert not few["done"] and "n_eff < 5" in few["reason"]
    cap = verdict(_results(True, 0.01, 0.06), STOP, 7.1, 10.1)
    assert cap["done"] and cap["reason"] == "cap reached"


def test_a_waiting_member_is_told_every_condition_it_misses():
    """The reason names what is missing, each once: a window that is not steady with
    half-widths inside their targets must not read as a half-width too wide."""
    unsteady = verdict(_results(False, 0.01, 0.01), STOP, 7.1, 8.6)["reason"]
    assert unsteady == "the MSER window is not steady"
    both = verdict(_results(False, 0.01, 0.06, n_eff=3.0), STOP, 7.1, 8.6)["reason"]
    assert both == ("the MSER window is not steady; too few correlation times in the "
                    "window (SI, DI: n_eff < 5); half-width wider than its target "
                    "(DI ± 0.06 > 0.05)")
    early = verdict(_results(True, 0.01, 0.01), STOP, 7.1, 7.6)["reason"]
    assert early == "before min_time (1 s)"
    assert next_end_time(8.1, STOP, 7.1) == pytest.approx(8.6)
    assert next_end_time(9.9, STOP, 7.1) == pytest.approx(10.1)  # never past the cap


def test_the_mser_window_starts_after_a_decaying_transient():
    rng = np.random.default_rng(7)
    t = np.arange(200) * 0.05
    # a jump that decays with tau = 0.5 s (10 frames) over white noise of 0.01
    si = 0.9 - 0.2 * np.exp(-t / 0.5) + 0.01 * rng.standard_normal(t.size)
    di = 0.2 + 0.1 * np.exp(-t / 0.5) + 0.01 * rng.standard_normal(t.size)
    ss = mser_steady_state(t, {"SI": si, "DI": di})
    # before t = 1 s the transient (0.2 e^-2 = 0.027) is well above the noise: it must be
    # cut; the window keeps at least half the record (MSER searches the first half only)
    assert ss.steady and 1.0 <= ss.t_start <= 5.0
    assert ss.mean["SI"] == pytest.approx(0.9, abs=0.005)
    # a series still drifting at its end is not steady: MSER's cut hits its search limit
    ramp = 0.5 + 0.002 * np.arange(200) + 0.01 * rng.standard_normal(200)
    assert not mser_steady_state(t, {"SI": ramp, "DI": di}).steady


def test_a_launch_of_some_members_keeps_the_others_in_the_manifest(tmp_path):
    from stirtank_orchestrator.sweep.expand import write_sweep
    from stirtank_orchestrator.sweep.state import read_manifest

    path = _sweep_file(tmp_path, "")
    write_sweep(load_sweep(str(path), Overrides(only=("a",))), tmp_path / "out")
    write_sweep(load_sweep(str(path), Overrides(only=("a-rest",))), tmp_path / "out")
    names = [m["name"] for m in read_manifest(tmp_path / "out")["members"]]
    assert sorted(names) == ["a", "a-rest"]


def test_a_member_recorded_elsewhere_is_not_launched_again(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('name = "s"\n[base]\npreset = "settling"\n[axes]\n'
                    'drag = ["DiFelice", "Gidaspow"]\n')
    records = tmp_path / "records"
    for name in ("drag-DiFelice", "drag-Gidaspow"):
        (records / name).mkdir(parents=True)
        (records / name / "summary.json").write_text("{}")
    proc = subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", "sweep",
                           str(path), "--out", str(tmp_path / "out"), "--recorded",
                           str(records)], capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert "0 to run" in proc.stdout and "not launched again: drag-DiFelice, drag-Gidaspow" \
        in proc.stdout
    assert not list((tmp_path / "out" / "members").glob("*/run.json"))
