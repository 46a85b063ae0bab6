"""Sweep files: the shipped studies hold the thesis's cases, members are validated by key
path before anything is written, hostile names and paths never reach a file or a shell."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from stirtank_orchestrator.case_model.io import validate
from stirtank_orchestrator.sweep.expand import write_sweep
from stirtank_orchestrator.sweep.local import pool_size
from stirtank_orchestrator.sweep.slurm import BATCH_SCRIPT, sbatch_argv, signal_lead
from stirtank_orchestrator.sweep.state import sweep_status, to_launch, write_marker
from stirtank_orchestrator.sweep.sweep_file import SweepError, load_sweep

# Table 8 (REFERENCE.md): each case's change from the base 1C
TABLE8 = {
    "1A": {"models.drag": "DiFelice"},
    "1B": {"models.drag": "Gidaspow"},
    "1C": {},
    # not in Table 8: the base on the implicit virtual mass, 2A's reference
    "1C-implicit": {"models.virtual_mass_form": "implicit"},
    # without the pressure gradient the beads lose their buoyancy, pack the bottom corner,
    # and the explicit virtual mass diverges there: 2A runs on the implicit form
    "2A": {"models.pressure_gradient": False, "models.virtual_mass_form": "implicit"},
    # not in Table 8: 2A with the buoyancy kept as its own force
    "2A-buoyant": {"models.pressure_gradient": False, "models.buoyancy": True,
                   "models.virtual_mass_form": "implicit"},
    "2B": {"models.virtual_mass": False},
    "2C": {"models.saffman": False},
    # Magnus reads the spin; spin coupling needs explicit drag, explicit drag a shorter
    # interval (the thesis's own numerics differ here: stated in the sweep file)
    # both diverged on the explicit virtual mass in a packed cell: the implicit form
    "2D": {"models.magnus": True, "models.spin_coupling": True,
           "models.implicit_particle_drag": False, "models.virtual_mass_form": "implicit",
           "numerics.cfd_dt": 5.0e-4},
    # not in Table 8: 2D's numerics without the Magnus force, 2D's reference
    "2D-no-Magnus": {"models.spin_coupling": True, "models.implicit_particle_drag": False,
                     "models.virtual_mass_form": "implicit", "numerics.cfd_dt": 5.0e-4},
    "2E": {"models.basset": True, "models.virtual_mass_form": "implicit"},
    "3A": {"particles.sliding_friction": 0.15},
    "3B": {"particles.sliding_friction": 0.9},
    "3C": {"particles.sliding_friction": 0.9, "particles.rolling_friction": 0.01},
    # diverged on the explicit virtual mass 2.77 s after the fork: the implicit form
    "3D": {"particles.sliding_friction": 0.9, "particles.rolling_friction": 0.5,
           "models.virtual_mass_form": "implicit"},
    # twice 3D's rolling friction: the implicit form from the start
    "3E": {"particles.sliding_friction": 0.9, "particles.rolling_friction": 1.0,
           "models.virtual_mass_form": "implicit"},
    "3F": {"particles.sliding_friction": 0.9, "particles.youngs_modulus": 1.0e6},
    # 100 MPa: a 2.5x shorter DEM step (the thesis: 3B ran 60.4 % shorter than 3G)
    "3G": {"particles.sliding_friction": 0.9, "particles.youngs_modulus": 1.0e8,
           "numerics.dem_dt": 8.0e-6},
    "3H": {"particles.sliding_friction": 0.9, "particles.restitution": 0.01,
           "particles.contact_model": "hooke/stiffness"},
    "3I": {"particles.sliding_friction": 0.9, "particles.restitution": 0.7},
}


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "stirtank_orchestrator.cli", *args],
                          capture_output=True, text=True, check=False, cwd=cwd)


def test_table8_ships_the_17_thesis_cases_and_1c_implicit_each_as_in_the_thesis():
    sweep = load_sweep("thesis-table8")
    assert [m.name for m in sweep.members] == list(TABLE8)
    for m in sweep.members:
        assert m.settings == TABLE8[m.name], m.name
    b = sweep.base
    assert (b.models.drag, b.models.pressure_gradient, b.models.virtual_mass,
            b.models.saffman, b.models.magnus, b.models.basset) == (
        "SyamlalOBrien", True, True, True, False, False)
    assert (b.particles.sliding_friction, b.particles.rolling_friction,
            b.particles.youngs_modulus, b.particles.restitution) == (0.3, 0.1, 1.0e7, 0.9)
    assert b.impeller.rpm == 550.0
    assert all(m.spec.impeller.rpm == 550.0 for m in sweep.members)
    assert sweep.experiment is True


def test_thesis_rpm_spans_450_to_800_rpm_in_50_rpm_steps():
    sweep = load_sweep("thesis-rpm")
    assert [m.spec.impeller.rpm for m in sweep.members] == list(range(450, 801, 50))
    assert [m.name for m in sweep.members][2] == "rpm-550"
    assert sweep.members[2].settings == {}  # the base speed


def test_thesis_rpm_pinelli_vm_is_the_same_speeds_on_the_best_force_set():
    """The speed study's second force set: the same eight speeds, every member the
    Pinelli-drag, implicit-virtual-mass preset at its speed and nothing else changed."""
    from stirtank_orchestrator.case_model.presets import preset_data

    base, best = load_sweep("thesis-rpm"), load_sweep("thesis-rpm-pinelli-vm")
    assert [m.name for m in best.members] == [m.name for m in base.members]
    preset = validate(preset_data("thesis-550rpm-pinelli-vm"))
    for m in best.members:
        assert m.spec.models == preset.models and m.spec.particles == preset.particles
        assert m.spec.impeller.rpm == float(m.name[4:])
    assert best.experiment is True


def test_cost_accuracy_thesis_is_the_27_product_with_the_finest_member_as_reference():
    sweep = load_sweep("cost-accuracy-thesis")
    assert len(sweep.members) == 3 * 3 * 3
    ref = next(m for m in sweep.members if m.name == sweep.reference)
    n = ref.spec.numerics
    assert n.mesh_level is None and n.dem_dt is None
    assert n.mesh_size == min(m.spec.numerics.mesh_size for m in sweep.members) == 0.0125
    assert n.dem_dt_rayleigh_fraction == min(m.spec.numerics.dem_dt_rayleigh_fraction
                                             for m in sweep.members) == 0.05
    assert ref.spec.particles.youngs_modulus == max(m.spec.particles.youngs_modulus
                                                    for m in sweep.members) == 1.0e8
    # the thesis's coarse mesh is one of the cell sizes
    assert 0.0142 in {m.spec.numerics.mesh_size for m in sweep.members}


@pytest.mark.parametrize("name, may_refuse", [
    # thesis values beyond LIGGGHTS 3.8's own guards: 3H's e = 0.01 runs with the linear
    # contact, 3F's Y = 1 MPa with soft_particles
    ("thesis-table8", set()),
    ("thesis-rpm", set()),
    ("thesis-rpm-pinelli-vm", set()),
    ("cost-accuracy", set()),
    ("cost-accuracy-thesis", set()),
])
def test_shipped_members_pass_the_pre_flight_but_thesis_values_liggghts_refuses(
        name, may_refuse):
    """`stirtank sweep` refuses a sweep with a member the pre-flight refuses (or, with
    --skip-refused, launches the others): only the thesis's own values that LIGGGHTS 3.8
    stops on may be refused, and then for that reason."""
    from stirtank_orchestrator.case.preflight import preflight

    found = {m.name: [str(i) for i in preflight(m.spec, need_solver=False)[0]]
             for m in load_sweep(name).members}
    found = {k: v for k, v in found.items() if v}
    assert set(found) <= may_refuse
    assert all("LIGGGHTS 3.8 stops" in " ".join(v) for v in found.values())


@pytest.mark.solver
def test_pre_flight_refusal_stops_the_sweep_or_with_skip_refused_only_that_member(tmp_path):
    path = _sweep_file(tmp_path, '[base.case.schedule]\nend_time = 0.01\n'
                                 '[base.case.numerics]\nmesh_size = 0.0125\n'
                                 '[[variants]]\nname = "ok"\n[[variants]]\nname = "soft"\n'
                                 "particles.restitution = 0.01\n")
    out = tmp_path / "out"
    proc = _cli("sweep", str(path), "--out", str(out))
    assert proc.returncode == 2 and "member soft" in proc.stderr
    assert "particles.restitution" in proc.stderr and "--skip-refused" in proc.stderr
    assert not out.exists()
    proc = _cli("sweep", str(path), "--out", str(out), "--np", "1", "--skip-refused", "--json")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)
    assert summary["launched"] == ["ok"] and summary["refused"] == ["soft"]
    rows = {r["name"]: r for r in summary["members"]}
    assert rows["ok"]["state"] == "complete" and rows["ok"]["simulated_time"] == 0.01
    assert rows["soft"]["state"] == "failed" and "0.05" in rows["soft"]["error"]
    assert not (out / "members" / "soft" / "run.json").exists()


def test_dry_run_json_lists_members_with_their_differences_and_writes_nothing(tmp_path):
    proc = _cli("sweep", "thesis-table8", "--dry-run", "--json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert {m["name"]: m["settings"] for m in out["members"]} == TABLE8
    assert list(tmp_path.iterdir()) == []


@pytest.mark.solver
def test_dry_run_marks_the_members_the_launch_refuses(tmp_path):
    """The dry run runs each member's full pre-flight: a member asking e = 0.01 of the
    Hertz contact (LIGGGHTS 3.8 cannot take it) is marked, naming the linear contact as
    the fix, the others pass, and Table 8's 3H (the same e, on the linear contact) is
    not; nothing is written."""
    path = _sweep_file(tmp_path, '[[variants]]\nname = "ok"\n[[variants]]\nname = "soft"\n'
                                 "particles.restitution = 0.01\n")
    work = tmp_path / "work"
    work.mkdir()
    proc = _cli("sweep", str(path), "--dry-run", "--json", cwd=work)
    assert proc.returncode == 0, proc.stderr
    refused = {m["name"]: m["refused"] for m in json.loads(proc.stdout)["members"]
               if m["refused"]}
    assert list(refused) == ["soft"] and "particles.restitution" in refused["soft"]
    assert "hooke/stiffness" in refused["soft"]
    text = _cli("sweep", str(path), "--dry-run", cwd=work)
    assert "1 refused by the pre-flight" in text.stdout and "REFUSED" in text.stdout
    table8 = _cli("sweep", "thesis-table8", "--dry-run", "--json", cwd=work)
    assert [m["name"] for m in json.loads(table8.stdout)["members"] if m["refused"]] == []
    assert list(work.iterdir()) == []


def _sweep_file(tmp_path: Path, body: str) -> Path:
    path = tmp_path / "s.toml"
    path.write_text('name = "s"\n[base]\npreset = "settling"\n' + body)
    return path


@pytest.mark.parametrize("key, value, expected", [
    ("models.drag", '"Stokes"', "allowed: SyamlalOBrien, DiFelice, Gidaspow"),
    ("particles.restitution", "1.5", "(0, 1]"),
    ("models.dragg", '"DiFelice"', "unknown key"),
])
def test_bad_member_value_is_refused_naming_member_key_path_and_range(tmp_path, key, value,
                                                                      expected):
    path = _sweep_file(tmp_path, f'[[variants]]\nname = "ok"\n[[variants]]\nname = "bad"\n'
                                 f"{key} = {value}\n")
    with pytest.raises(SweepError) as err:
        load_sweep(str(path))
    text = str(err.value)
    assert "member bad" in text and key in text and expected in text
    proc = _cli("sweep", str(path), "--out", str(tmp_path / "out"))
    assert proc.returncode == 2 and "member bad" in proc.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("name", ["a b", "x;touch pwned", "$(touch pwned)", "../up",
                                  ".hidden", "-rf", "a`id`", "q'uote"])
def test_hostile_member_names_are_refused_before_anything_is_written(tmp_path, name):
    path = _sweep_file(tmp_path, f"[[variants]]\nname = {json.dumps(name)}\n")
    proc = _cli("sweep", str(path), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert proc.returncode == 2
    assert "not a safe name" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


@pytest.mark.parametrize("out", ["my dir/out", "a;b", "$(touch pwned)", "x/../../esc",
                                 "a|b"])
def test_hostile_output_paths_are_refused_before_anything_is_written(tmp_path, out):
    path = _sweep_file(tmp_path, '[axes]\ndrag = ["DiFelice"]\n')
    proc = _cli("sweep", str(path), "--out", out, cwd=tmp_path)
    assert proc.returncode == 2, proc.stdout
    assert "--out" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_hostile_partition_and_time_limit_are_refused(tmp_path):
    path = _sweep_file(tmp_path, '[axes]\ndrag = ["DiFelice"]\n')
    for option in (["--partition", "debug;id"], ["--time", "1h; id"]):
        proc = _cli("sweep", str(path), "--backend", "slurm", *option, cwd=tmp_path)
        assert proc.returncode == 2 and option[0] in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_sbatch_is_one_array_of_argv_items_around_the_fixed_script(tmp_path):
    argv = sbatch_argv(tmp_path, "s", tmp_path / "list.txt", 3, 2, "debug", "01:00:00")
    assert isinstance(argv, list) and all(isinstance(a, str) for a in argv)
    assert argv[0] == "sbatch" and "--array=0-2" in argv and "--requeue" in argv
    assert "--ntasks=2" in argv and "--time=01:00:00" in argv
    # nothing measured yet: twice the default 60 s checkpoint plus the 10 s margin
    assert "--signal=B:USR1@130" in argv
    assert argv[-5:] == [str(BATCH_SCRIPT), str(tmp_path), str(tmp_path / "list.txt"), "2",
                         sys.executable]
    # the script reads its member by array index from the list; it pastes nothing
    script = BATCH_SCRIPT.read_text()
    assert 'sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$list_file"' in script
    assert "eval" not in script



def test_a_member_spans_the_nodes_asked_for_with_its_ranks_spread_over_them(tmp_path):
    argv = sbatch_argv(tmp_path, "s", tmp_path / "list.txt", 2, 64, None, None, nodes=4)
    assert "--nodes=4" in argv and "--ntasks=64" in argv and "--nodes=1" not in argv
    assert "--nodes=1" in sbatch_argv(tmp_path, "s", tmp_path / "list.txt", 2, 8, None, None)


def test_more_nodes_than_ranks_or_nodes_without_slurm_are_refused(tmp_path):
    path = _sweep_file(tmp_path, '[axes]\ndrag = ["DiFelice"]\n')
    for args in (["--backend", "slurm", "--np", "2", "--nodes", "3"],
                 ["--backend", "local", "--np", "2", "--nodes", "2"]):
        proc = _cli("sweep", str(path), *args, cwd=tmp_path)
        assert proc.returncode == 2, proc.stderr
        assert "--nodes = " in proc.stderr and "allowed" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_signal_lead_follows_the_measured_checkpoint(tmp_path):
    """A member that took 7.2 s to checkpoint makes the next submission's lead
    ceil(2 x 7.2) + 10 = 25 s; the largest member's time counts."""
    for name, seconds in (("a", 3.0), ("b", 7.2)):
        (tmp_path / "members" / name).mkdir(parents=True)
        (tmp_path / "members" / name / "run.json").write_text(
            json.dumps({"status": "interrupted", "checkpoint_seconds": seconds}))
    argv = sbatch_argv(tmp_path, "s", tmp_path / "list.txt", 2, 1, None, "00:10:00")
    assert "--signal=B:USR1@25" in argv
    assert signal_lead(None) == 130 and signal_lead(3600, 0.4) == 11


def test_time_limit_too_short_to_checkpoint_is_refused_with_the_floor():
    """The lead (130 s unmeasured) plus Slurm's up-to-60 s early delivery must leave at
    least half the limit for work: 5 min is refused, naming the 380 s floor."""
    with pytest.raises(ValueError) as err:
        signal_lead(300)
    assert "--time = 300 s" in str(err.value) and "at least 380 s" in str(err.value)
    assert signal_lead(380) == 130


def test_local_pool_is_cores_divided_by_ranks_per_member():
    assert pool_size(2, cores=16) == 8
    assert pool_size(3, cores=16) == 5
    assert pool_size(4, cores=2) == 1


def test_expanded_sweep_has_manifest_cases_and_pending_markers_and_refuses_a_changed_member(
        tmp_path):
    path = _sweep_file(tmp_path, '[axes]\ndrag = ["DiFelice", "Gidaspow"]\n'
                                 '"particles.restitution" = [0.5]\n')
    out = write_sweep(load_sweep(str(path)), tmp_path / "out")
    manifest = json.loads((out / "sweep.json").read_text())
    assert [m["name"] for m in manifest["members"]] == [
        "drag-DiFelice_restitution-0.5", "drag-Gidaspow_restitution-0.5"]
    assert manifest["members"][1]["settings"] == {"models.drag": "Gidaspow",
                                                  "particles.restitution": 0.5}
    assert manifest["members"][0]["dir"] == "members/drag-DiFelice_restitution-0.5"
    assert [s.state for s in sweep_status(out)] == ["pending", "pending"]
    case = out / "members" / "drag-Gidaspow_restitution-0.5" / "case.toml"
    assert 'drag = "Gidaspow"' in case.read_text()
    before = case.read_text()
    path.write_text(path.read_text().replace("[0.5]", "[0.5]\n").replace(
        '"particles.restitution" = [0.5]', '"particles.restitution" = [0.5]\n'
        '[labels]\n"particles.restitution" = "restitution"'))
    write_sweep(load_sweep(str(path)), out)  # same cases: kept as they are
    assert case.read_text() == before
    changed = path.read_text().replace('"settling"\n', '"settling"\n[base.case.fluid]\n'
                                       "density = 1100.0\n", 1)
    path.write_text(changed)
    with pytest.raises(SweepError, match="holds a different case"):
        write_sweep(load_sweep(str(path)), out)


def test_rerun_launches_missing_failed_and_interrupted_members_never_complete_ones(tmp_path):
    path = _sweep_file(tmp_path, '[axes]\ndrag = ["DiFelice", "Gidaspow", "SyamlalOBrien"]\n')
    out = write_sweep(load_sweep(str(path)), tmp_path / "out")
    members = out / "members"
    # what `stirtank run` and the member runner leave behind (docs/contracts.md)
    (members / "drag-DiFelice" / "run.json").write_text(json.dumps(
        {"status": "complete", "simulated_time": 0.3, "end_time": 0.3, "wall_time_s": 4.0}))
    write_marker(out, "drag-DiFelice", "complete", job_id="7_0", backend="slurm")
    (members / "drag-Gidaspow" / "run.json").write_text(json.dumps(
        {"status": "interrupted", "simulated_time": 0.121, "end_time": 0.3,
         "error": "stopped at t = 0.121 s"}))
    write_marker(out, "drag-Gidaspow", "interrupted", job_id="7_1", backend="slurm",
                 error="stopped at t = 0.121 s")
    write_marker(out, "drag-SyamlalOBrien", "failed", job_id="7_2", backend="slurm",
                 error="exit 3")
    rows = sweep_status(out)
    assert [(r.state, r.simulated_time) for r in rows] == [
        ("complete", 0.3), ("interrupted", 0.121), ("failed", None)]
    assert to_launch(rows) == ["drag-Gidaspow", "drag-SyamlalOBrien"]
    # a marker that says complete without a complete run.json is not trusted
    write_marker(out, "drag-SyamlalOBrien", "complete", job_id="7_2", backend="slurm")
    assert to_launch(sweep_status(out)) == ["drag-Gidaspow", "drag-SyamlalOBrien"]


def _fake_squeue(folder: Path, body: str) -> None:
    fake = folder / "squeue"
    fake.write_text("#!/bin/sh\n" + body)
    fake.chmod(0o755)


def test_a_queue_that_cannot_be_read_is_named_never_taken_as_ended(tmp_path, monkeypatch):
    """squeue out of reach (no SLURM_CONF, slurmctld down) must not turn a queued member
    into an ended one, which a re-run sweep would launch a second time: status stops
    (exit 3) naming squeue and the fix, the marker untouched. A queue that answers is
    read whole (squeue -j exits 1 on ids it has forgotten): an element it does not list
    has ended, other users' and other arrays' jobs are not ours."""
    import os

    from stirtank_orchestrator.exit_status import RunFailed
    from stirtank_orchestrator.sweep.state import read_marker

    path = _sweep_file(tmp_path, '[[variants]]\nname = "a"\n[[variants]]\nname = "b"\n')
    out = write_sweep(load_sweep(str(path)), tmp_path / "out")
    write_marker(out, "a", "queued", job_id="15_0", backend="slurm")
    write_marker(out, "b", "queued", job_id="15_1", backend="slurm")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    _fake_squeue(bin_dir, "echo 'squeue: error: fetch_config: DNS SRV lookup failed' >&2\n"
                          "exit 1\n")
    with pytest.raises(RunFailed, match=r"squeue failed \(exit 1: .*DNS SRV.*SLURM_CONF"):
        sweep_status(out)
    status = _cli("status", str(out))
    assert status.returncode == 3 and "squeue failed" in status.stderr
    assert read_marker(out, "a")["state"] == "queued"
    _fake_squeue(bin_dir, 'case "$*" in *-j*) exit 1;; esac\n'
                          "echo '15_1 RUNNING'\necho '16_0 RUNNING'\n")
    rows = {r.name: r.state for r in sweep_status(out)}
    assert rows == {"a": "failed", "b": "running"}


def test_a_variant_added_to_the_sweep_file_later_is_launched_the_finished_one_kept(tmp_path):
    path = _sweep_file(tmp_path, '[[variants]]\nname = "a"\n')
    out = write_sweep(load_sweep(str(path)), tmp_path / "out")
    (out / "members" / "a" / "run.json").write_text(json.dumps({"status": "complete"}))
    path.write_text(path.read_text() + '[[variants]]\nname = "b"\nmodels.drag = "Gidaspow"\n')
    write_sweep(load_sweep(str(path)), out)
    assert to_launch(sweep_status(out)) == ["b"]
    assert [m["name"] for m in json.loads((out / "sweep.json").read_text())["members"]] == [
        "a", "b"]


def test_a_sweep_of_a_million_members_is_refused_before_it_is_expanded(tmp_path):
    def axis(start: float, step: float) -> str:
        return "[" + ", ".join(f"{start + step * i:.4g}" for i in range(32)) + "]"

    path = tmp_path / "huge.toml"
    path.write_text('name = "huge"\n[base]\npreset = "settling"\n[axes]\n'
                    f'"particles.sliding_friction" = {axis(0.1, 0.01)}\n'
                    f'"particles.rolling_friction" = {axis(0.1, 0.01)}\n'
                    f'"particles.restitution" = {axis(0.6, 0.01)}\n'
                    f'"particles.poisson_ratio" = {axis(0.2, 0.002)}\n')
    # counted from the axes' lengths: expanding and validating them took > 100 s and 2 GB
    with pytest.raises(SweepError, match=r"1,048,576 members .* at most --max-members = 1,000"):
        load_sweep(str(path))


def test_status_after_sbatch_refused_says_failed_with_sbatchs_message(tmp_path):
    import os

    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "sbatch").write_text("#!/bin/sh\necho 'sbatch: error: invalid partition' >&2\n"
                                    "exit 1\n")
    (bin_dir / "sbatch").chmod(0o755)
    path = tmp_path / "s.toml"
    path.write_text('name = "s"\n[base]\npreset = "settling"\n[axes]\ndrag = ["DiFelice"]\n')
    env = {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}"}
    cli = [sys.executable, "-m", "stirtank_orchestrator.cli"]
    proc = subprocess.run([*cli, "sweep", str(path), "--out", str(tmp_path / "out"),
                           "--backend", "slurm"], capture_output=True, text=True, env=env,
                          check=False)
    assert proc.returncode == 3 and "invalid partition" in proc.stderr
    proc = subprocess.run([*cli, "status", str(tmp_path / "out"), "--json"],
                          capture_output=True, text=True, env=env, check=False)
    (row,) = json.loads(proc.stdout)
    assert row["state"] == "failed" and "sbatch: error: invalid partition" in row["error"]
