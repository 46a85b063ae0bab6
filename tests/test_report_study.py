"""The study summary from member records: directions told only beyond the half-widths,
compared with the thesis's Table 9, and the cost projected by Amdahl's law."""

import json

import pytest

from stirtank_orchestrator.report.study import (
    amdahl_time_ratio,
    direction,
    table8_study,
    write_table8_study,
)


def test_a_direction_is_told_only_beyond_the_differences_half_width():
    # |0.04| against sqrt(0.03^2 + 0.04^2) = 0.05: not beyond it, no sign
    assert direction(0.64, 0.03, 0.60, 0.04) == 0
    assert direction(0.66, 0.03, 0.60, 0.04) == 1
    assert direction(0.54, 0.03, 0.60, 0.04) == -1
    assert direction(None, 0.03, 0.60, 0.04) is None


def test_amdahl_ratio_reproduces_the_measured_two_rank_efficiency():
    # t2 / t1 = 1 / (2 E2) by construction of the serial share
    assert amdahl_time_ratio(1, 2, 0.8) == pytest.approx(1 / 1.6)
    # s = 0.25: t8 / t2 = (0.25 + 0.75 / 8) / (0.25 + 0.75 / 2)
    assert amdahl_time_ratio(2, 8, 0.8) == pytest.approx(0.34375 / 0.625)


def _record(folder, name, si, hsi, di, hdi, wall=1800.0, changes=None):
    (folder / name).mkdir()
    (folder / name / "summary.json").write_text(json.dumps({
        "SI": si, "SI_half_width_95": hsi, "DI": di, "DI_half_width_95": hdi,
        "relative_error_eq67_percent": 50.0, "wall_time_s": {"total": wall},
        "core_seconds": 2 * wall, "n_procs": 2,
        "start": {"from": "fork", "time": 7.1, "changes": changes or {}}}))


IMPLICIT_VM = {"models.virtual_mass_form": ["explicit", "implicit"]}


def test_a_member_on_another_form_is_told_against_the_base_on_that_form(tmp_path):
    """2A leaves the explicit virtual mass (it diverges there): its sign is told against
    1C on the implicit form, never against the explicit 1C."""
    _record(tmp_path, "1C", 0.80, 0.02, 0.20, 0.03)
    _record(tmp_path, "2A", 0.70, 0.02, 0.10, 0.03, changes={
        "models.pressure_gradient": [True, False], **IMPLICIT_VM})
    # against the explicit 1C both would be told (0.10 apart, half-width 0.028 / 0.042)
    rows = {e["case"]: e for e in table8_study(tmp_path)["table9"]}
    assert rows["2A"]["reference"] is None and "direction" not in rows["2A"]
    _record(tmp_path, "1C-implicit", 0.71, 0.02, 0.11, 0.03, changes=IMPLICIT_VM)
    study = table8_study(tmp_path)
    rows = {e["case"]: e for e in study["table9"]}
    assert rows["2A"]["reference"] == "1C-implicit"
    assert rows["2A"]["form"] == {"models.virtual_mass_form": "implicit"}
    # 0.01 from 1C-implicit in both: within sqrt(2) h, no sign told
    assert rows["2A"]["direction"]["SI"]["ours"] == 0
    assert rows["2A"]["direction"]["DI"]["ours"] == 0
    assert "reference" not in rows["1C"]
    assert [e["case"] for e in study["beyond_table9"]] == ["1C-implicit"]
    write_table8_study(tmp_path)
    md = (tmp_path / "summary.md").read_text()
    assert "told against 1C-implicit" in md and "| 1C-implicit | base on" in md
    assert "†" not in md  # the records say nothing of steadiness: nothing is marked
    record = json.loads((tmp_path / "2A" / "summary.json").read_text())
    (tmp_path / "2A" / "summary.json").write_text(json.dumps({**record, "steady": False}))
    write_table8_study(tmp_path)
    md = (tmp_path / "summary.md").read_text()
    assert "1C-implicit) †" in md and "† the member's window was not steady" in md


def test_a_member_beyond_table9_tells_its_direction_and_is_not_counted(tmp_path):
    """2A-buoyant (2A with the buoyancy kept) is not in Table 9: its sign against
    1C-implicit is told, with no thesis's sign to agree with, so the count stays 0."""
    buoyant = {"models.pressure_gradient": [True, False], "models.buoyancy": [False, True],
               **IMPLICIT_VM}
    _record(tmp_path, "1C", 0.80, 0.02, 0.20, 0.03)
    _record(tmp_path, "2A-buoyant", 0.60, 0.02, 0.19, 0.03, changes=buoyant)
    extra = table8_study(tmp_path)["beyond_table9"][0]
    assert extra["reference"] is None and "direction" not in extra  # 1C-implicit missing
    _record(tmp_path, "1C-implicit", 0.70, 0.02, 0.20, 0.03, changes=IMPLICIT_VM)
    study = table8_study(tmp_path)
    extra = {e["case"]: e for e in study["beyond_table9"]}
    assert extra["2A-buoyant"]["reference"] == "1C-implicit"
    assert extra["2A-buoyant"]["changes"] == {"models.pressure_gradient": False,
                                              "models.buoyancy": True}
    # SI 0.10 below, beyond sqrt(2) 0.02 = 0.028; DI 0.01 within sqrt(2) 0.03 = 0.042
    assert extra["2A-buoyant"]["direction"]["SI"]["ours"] == -1
    assert extra["2A-buoyant"]["direction"]["DI"]["ours"] == 0
    assert "reference" not in extra["1C-implicit"]  # the base on a form: a row of its own
    assert study["directions"] == {**study["directions"], "told": 0, "agree": 0}
    write_table8_study(tmp_path)
    md = (tmp_path / "summary.md").read_text()
    assert ("| 2A-buoyant | pressure_gradient false, buoyancy true (on virtual_mass_form "
            "implicit, told against 1C-implicit; not in Table 9) |") in md
    assert "| ↓ / — | · / — |" in md


def test_2d_is_told_against_its_own_numerics_without_the_magnus_force(tmp_path):
    """2D changes the drag's form, the interval and the spin coupling with the Magnus
    force: its sign is the Magnus force's only against the member with all of those
    and no Magnus (2D-no-Magnus), never against 1C or 1C-implicit."""
    forms = {"models.spin_coupling": [False, True],
             "models.implicit_particle_drag": [True, False],
             "numerics.cfd_dt": [1e-3, 5e-4], **IMPLICIT_VM}
    _record(tmp_path, "1C", 0.60, 0.01, 0.20, 0.03)
    _record(tmp_path, "1C-implicit", 0.60, 0.01, 0.20, 0.03, changes=IMPLICIT_VM)
    _record(tmp_path, "2D", 0.70, 0.01, 0.20, 0.03,
            changes={"models.magnus": [False, True], **forms})
    rows = {e["case"]: e for e in table8_study(tmp_path)["table9"]}
    assert rows["2D"]["reference"] is None and "direction" not in rows["2D"]
    _record(tmp_path, "2D-no-Magnus", 0.69, 0.01, 0.20, 0.03, changes=forms)
    study = table8_study(tmp_path)
    rows = {e["case"]: e for e in study["table9"]}
    assert rows["2D"]["reference"] == "2D-no-Magnus"
    # 0.01 apart, within sqrt(2) 0.01: no sign, where against 1C it would be up
    assert rows["2D"]["direction"]["SI"]["ours"] == 0
    extra = {e["case"]: e for e in study["beyond_table9"]}
    assert extra["2D-no-Magnus"]["changes"] == {}  # all of it is numerics


def test_the_study_counts_the_directions_that_agree_with_table9(tmp_path):
    # thesis: 1A lowers SI (0.466 < 0.571) and DI (-0.111 < 0.024); 2A lowers SI (0.565)
    # and raises DI (0.104)
    _record(tmp_path, "1C", 0.80, 0.02, 0.20, 0.03)
    _record(tmp_path, "1A", 0.70, 0.02, 0.30, 0.03)  # SI down (agrees), DI up (disagrees)
    _record(tmp_path, "2A", 0.81, 0.02, 0.21, 0.03)  # neither beyond its half-width
    study = table8_study(tmp_path)
    rows = {e["case"]: e for e in study["table9"]}
    assert rows["1A"]["direction"]["SI"] == {"ours": -1, "thesis": -1, "agree": True}
    assert rows["1A"]["direction"]["DI"] == {"ours": 1, "thesis": -1, "agree": False}
    assert rows["2A"]["direction"]["SI"]["agree"] is None
    assert study["directions"] == {**study["directions"], "told": 2, "agree": 1}
    assert rows["3I"]["ours"] is None  # not run yet: the thesis row stands alone
    assert study["cost"]["core_hours_here"] == pytest.approx(3 * 3600 / 3600)
    path = write_table8_study(tmp_path)
    assert json.loads(path.read_text())["n_members"] == 3
    assert "| 1A | Di Felice drag |" in (tmp_path / "summary.md").read_text()
    assert (tmp_path / "error_vs_cost.png").stat().st_size > 1000


def test_eq67_half_width_is_the_linear_propagation_of_si_and_di():
    from stirtank_orchestrator.report.study import eq67_half_width

    # E = 50 (2 - SI/0.947 - DI/0.693): dE/dSI = -50/0.947, dE/dDI = -50/0.693
    assert eq67_half_width(0.03, 0.0, 0.947, 0.693) == pytest.approx(50 * 0.03 / 0.947)
    assert eq67_half_width(0.03, 0.04, 0.947, 0.693) == pytest.approx(
        50 * ((0.03 / 0.947) ** 2 + (0.04 / 0.693) ** 2) ** 0.5)


def test_fork_check_compares_each_member_run_both_ways(tmp_path):
    from stirtank_orchestrator.report.study import fork_check

    _record(tmp_path, "2B", 0.80, 0.02, 0.20, 0.03)
    (tmp_path / "from-rest").mkdir()
    _record(tmp_path / "from-rest", "2B", 0.82, 0.02, 0.10, 0.03)
    check = fork_check(tmp_path)
    m = check["members"]["2B"]
    assert m["SI"]["agree"] and m["SI"]["difference"] == pytest.approx(-0.02)
    assert not m["DI"]["agree"]  # 0.10 apart against sqrt(2) 0.03 = 0.042
    assert not check["all_agree"]


def test_the_level_off_speed_is_where_si_stays_within_the_tops_uncertainty():
    from stirtank_orchestrator.report.study import level_off_speed

    pts = [{"rpm": n, "SI": si, "SI_half_width_95": 0.02} for n, si in
           [(450, 0.70), (550, 0.85), (650, 0.93), (700, 0.95), (800, 0.96)]]
    # within sqrt(2) 0.02 = 0.028 of the top, 0.96: 0.95 is (0.01 short), 0.93 is not
    # (0.03 short): SI levels off from 700 RPM
    assert level_off_speed(pts) == 700
    assert level_off_speed(pts[:1]) is None


def test_the_rpm_study_gathers_each_force_sets_speeds(tmp_path):
    from stirtank_orchestrator.report.study import write_rpm_study

    (tmp_path / "1C").mkdir()
    for n, si in ((450, 0.5), (550, 0.6)):
        _record(tmp_path / "1C", f"rpm-{n}", si, 0.02, 0.1, 0.03)
    path = write_rpm_study(tmp_path)
    study = json.loads(path.read_text())
    assert [p["rpm"] for p in study["force_sets"]["1C"]["points"]] == [450.0, 550.0]
    assert study["thesis"]["max_SI"] == 0.979
    assert (tmp_path / "si_di_vs_rpm.png").is_file()
    assert (tmp_path / "error_vs_cost.png").is_file()
    assert "](error_vs_cost.png)" in (tmp_path / "summary.md").read_text()


def test_a_record_names_runs_outside_its_repository_by_their_folder(tmp_path):
    """Committed records must not hold paths a clone lacks: a fork's parent or a flow
    donor elsewhere is named by its folder; paths inside the repository and other text
    stay as they are."""
    from stirtank_orchestrator.report.validation import portable

    repo = tmp_path / "repo"
    record = {"start": {"parent": "/scratch/runs/rerun-1c", "time": 7.1},
              "initial_flow": {"reused_from": "/scratch/runs/spinup-550"},
              "figures": [str(repo / "validation" / "x.png"), "/other/a.png"],
              "note": "a/b", "error": "/x/y\nwhat failed"}
    out = portable(record, repo)
    assert out["start"] == {"parent": "rerun-1c", "time": 7.1}
    assert out["initial_flow"]["reused_from"] == "spinup-550"
    assert out["figures"] == [str(repo / "validation" / "x.png"), "a.png"]
    assert out["note"] == "a/b" and out["error"] == "/x/y\nwhat failed"
