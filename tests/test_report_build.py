"""`stirtank report` on real post-processing of synthetic dumps: a run and a small sweep.

Fixtures: particle dumps like tests/test_ert_post.py's, post-processed by the real
``stirtank post`` code; a blockMesh box with a solid-body-rotation U for the flow slice;
run.json and sweep.json written as docs/contracts.md says.
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
from html import unescape
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from dump_files import H, R, write_dump
from PIL import Image

from stirtank_orchestrator.case_model.io import write_preset
from stirtank_orchestrator.ert.post import PostOptions, post_process, write_outputs
from stirtank_orchestrator.ert.store import read_results
from stirtank_orchestrator.report.build import build_report
from stirtank_orchestrator.report.commands import report_command
from stirtank_orchestrator.report.table9 import fmt
from stirtank_orchestrator.runner.local import foam_env

STEP = 2500
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
OMEGA = 2.0  # rad/s of the fixture's solid-body rotation


def make_member(folder: Path, *, n: int, frames: int, lift: float, seed: int,
                wall_s: float, procs: int, virtual_ert: bool, post: bool = True) -> Path:
    """Beads on the bottom for 2 frames, then spread up to ``lift`` × H; post-processed."""
    dem = folder / "DEM" / "post"
    dem.mkdir(parents=True)
    rng = np.random.default_rng(seed)
    for f in range(frames):
        r = (R - 0.001) * np.sqrt(rng.random(n))
        th = 2 * np.pi * rng.random(n)
        top = 0.01 if f < 2 else lift * H - 0.002
        z = 0.001 + top * rng.random(n)
        write_dump(dem / f"dump{(f + 1) * STEP}.liggghts", (f + 1) * STEP,
              np.column_stack([r * np.cos(th), r * np.sin(th), z]))
    write_preset("demo", folder)
    (folder / "run.json").write_text(json.dumps({
        "status": "complete", "initial_flow": {"method": "transient", "seconds": 0.2},
        "n_procs": procs, "end_time": 0.6, "simulated_time": 0.6, "wall_time_s": wall_s,
        "core_seconds": wall_s * procs, "solver_wall_time_s": wall_s * 0.9,
        "particles_final": n, "lost_particles_max": 0, "max_courant": 0.4,
        "resumed_from": None, "error": None}))
    if post:
        res = post_process(folder, PostOptions(n_window=4, virtual_ert=virtual_ert), comm=None)
        write_outputs(folder, res)
    return folder


def add_flow_case(folder: Path) -> None:
    """A 6³ blockMesh box over the tank with U = Ω ẑ × r at t = 0.1."""
    head = "FoamFile {{ version 2.0; format ascii; class {}; object {}; }}\n"
    sysd = folder / "system"
    sysd.mkdir()
    (sysd / "controlDict").write_text(head.format("dictionary", "controlDict") +
                                      "application none; startTime 0; endTime 1; deltaT 1;"
                                      " writeControl timeStep; writeInterval 1;\n")
    (sysd / "blockMeshDict").write_text(head.format("dictionary", "blockMeshDict") + f"""
scale 1; vertices ((-{R} -{R} 0) ({R} -{R} 0) ({R} {R} 0) (-{R} {R} 0)
(-{R} -{R} {H}) ({R} -{R} {H}) ({R} {R} {H}) (-{R} {R} {H}));
blocks (hex (0 1 2 3 4 5 6 7) (6 6 6) simpleGrading (1 1 1));
boundary (walls {{ type wall; faces ((0 4 7 3) (1 2 6 5) (0 1 5 4) (3 7 6 2) (0 3 2 1)
(4 5 6 7)); }});
""")
    subprocess.run(["blockMesh"], cwd=folder, env=foam_env(), check=True, capture_output=True)
    c = -R + (np.arange(6) + 0.5) * (2 * R / 6)
    zc = (np.arange(6) + 0.5) * (H / 6)
    z, y, x = np.meshgrid(zc, c, c, indexing="ij")  # blockMesh: x fastest, then y, then z
    u = np.column_stack([-OMEGA * y.ravel(), OMEGA * x.ravel(), 0 * z.ravel()])
    body = "\n".join(f"({a!r} {b!r} {w!r})" for a, b, w in u.tolist())
    t = folder / "0.1"
    t.mkdir()
    (t / "U").write_text(head.format("volVectorField", "U") +
                         "dimensions [0 1 -1 0 0 0 0];\n"
                         f"internalField nonuniform List<vector> {len(u)}\n(\n{body}\n);\n"
                         "boundaryField { walls { type noSlip; } }\n")


class Balanced(HTMLParser):
    VOID = {"meta", "img", "br", "hr", "link", "input"}

    def __init__(self) -> None:
        super().__init__()
        self.stack: list[str] = []
        self.errors: list[str] = []
        self.images: list[str] = []
        self.tables: list[list[list[str]]] = []
        self._cell: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs)["src"])
        if tag == "table":
            self.tables.append([])
        if tag == "tr":
            self.tables[-1].append([])
        if tag in ("td", "th"):
            self._cell = []
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1][-1].append("".join(self._cell))
            self._cell = None
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1:] or 'nothing'}")
        else:
            self.stack.pop()

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def parse(html: Path) -> Balanced:
    p = Balanced()
    p.feed(html.read_text(encoding="utf-8"))
    p.close()
    assert p.errors == [] and p.stack == [], (p.errors, p.stack)
    return p


def assert_valid_pngs(folder: Path, names: list[str]) -> None:
    assert names, "the report references no image"
    for name in names:
        png = folder / name
        assert png.is_file() and png.stat().st_size > 0, name
        assert png.read_bytes()[:8] == PNG_SIGNATURE, name
        with Image.open(png) as im:
            px = np.asarray(im.convert("L"), dtype=float)
        assert px.shape[0] > 50 and px.shape[1] > 50, name
        assert px.std() > 1.0, f"{name} is a blank picture"  # something was drawn


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    d = make_member(tmp_path_factory.mktemp("run"), n=800, frames=8, lift=0.8, seed=3,
                    wall_s=120.0, procs=2, virtual_ert=True)
    add_flow_case(d)
    return d


@pytest.fixture(scope="module")
def run_report(run_dir):
    return build_report(run_dir, run_dir / "report")


def test_run_report_images_exist_and_are_valid_pngs(run_report):
    html = parse(run_report.html)
    assert set(html.images) == {p.name for p in run_report.images}
    assert {"timeseries.png", "rings.png", "indexes.png", "ert.png", "error_vs_cost.png",
            "particles.png", "flow_slice.png"} <= set(html.images)
    assert_valid_pngs(run_report.html.parent, html.images)


def test_run_report_states_eq67_error_against_cost(run_dir, run_report):
    m = read_results(run_dir / "post" / "results.h5")["average"]["mean_of_indexes"]
    (row,) = run_report.cost
    assert row.error == pytest.approx(50 * ((0.947 - m["SI"]) / 0.947
                                            + (0.693 - m["DI"]) / 0.693), rel=1e-12)
    assert (row.wall_time_s, row.core_seconds, row.pareto) == (120.0, 240.0, True)
    text = run_report.html.read_text(encoding="utf-8")
    assert "Error against run time" in text and "Eq. 67 vs experiment 550 RPM" in text
    assert "initial flow: method" in text and "transient" in text
    first = text[text.index("</h1>"):][:400]  # the headline opens the report
    assert f"{row.name}: {fmt(row.error, 2, '%')} (Eq. 67 vs experiment 550 RPM) at 240.0 " \
        "core-seconds (120.0 s wall)" in first


def _slice_speed_caption() -> str:
    # the slice y = 0 lies on the faces between the two middle rows of the 6³ box; the cells
    # it cuts have |y| = h/2 and |x| = h/2, 3h/2, 5h/2 (h = 2R/6): |U| = Ω r runs from
    # Ω h/2 √2 to Ω h/2 √26
    h = 2 * R / 6
    lo, hi = OMEGA * h / 2 * math.sqrt(2), OMEGA * h / 2 * math.sqrt(26)
    return f"|U| from {lo:.4g} to {hi:.4g} m/s"


def test_flow_slice_shows_solid_body_rotation_speeds(run_report):
    assert _slice_speed_caption() in unescape(run_report.html.read_text(encoding="utf-8"))
    with Image.open(run_report.html.parent / "flow_slice.png") as im:
        rgb = np.asarray(im.convert("RGB")).reshape(-1, 3)
    assert len(np.unique(rgb // 32, axis=0)) > 4  # a colour map, not one flat colour


def test_flow_slice_of_a_decomposed_run(run_dir, tmp_path):
    import shutil

    run = tmp_path / "par"
    shutil.copytree(run_dir, run, ignore=shutil.ignore_patterns("report"))
    (run / "system" / "decomposeParDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
        "numberOfSubdomains 2; method simple; coeffs { n (2 1 1); }\n")
    subprocess.run(["decomposePar", "-time", "0.1"], cwd=run, env=foam_env(), check=True,
                   capture_output=True)
    shutil.rmtree(run / "0.1")  # only processor*/0.1 is left, as after `stirtank run --np 2`
    rep = build_report(run, tmp_path / "out")
    assert "flow_slice.png" in parse(rep.html).images
    assert _slice_speed_caption() in unescape(rep.html.read_text(encoding="utf-8"))


def test_run_without_results_says_run_post_first(tmp_path):
    run = tmp_path / "bare"
    run.mkdir()
    write_preset("demo", run)
    rep = build_report(run, tmp_path / "out", render=False)
    html = parse(rep.html)
    assert html.images == []  # nothing to draw, and no dangling <img>
    assert any("stirtank post" in m and "first" in m for m in rep.missing)
    assert any("stirtank run" in m for m in rep.missing)


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("sweep")
    spec = {  # name: (settings, lift, wall s)
        "1C": ({}, 0.6, 100.0),
        "2D": ({"models.magnus": True}, 0.5, 60.0),
        "3A": ({"particles.sliding_friction": 0.15}, 0.9, 90.0),
        "rpm450": ({"impeller.rpm": 450}, 0.4, 100.0),
    }
    members = []
    for i, (name, (settings, lift, wall)) in enumerate(spec.items()):
        make_member(root / "members" / name, n=400, frames=6, lift=lift, seed=10 + i,
                    wall_s=wall, procs=1, virtual_ert=False)
        members.append({"name": name, "settings": settings, "dir": f"members/{name}"})
    members.append({"name": "3B", "settings": {"particles.sliding_friction": 0.9},
                    "dir": "members/3B"})  # listed, never run
    (root / "sweep.json").write_text(json.dumps({
        "name": "mini-table8", "file": "mini.toml", "base": {}, "reference": None,
        "experiment": True, "members": members}))
    return root


@pytest.fixture(scope="module")
def sweep_report(sweep_dir):
    return build_report(sweep_dir, sweep_dir / "report", render=False)


# Table 9 of the thesis (Tran, MASc thesis, Ryerson University, 2017, Table 9) as it prints
# it: case | change | SI | DI | rel. error, three decimals with a true minus sign, one for
# the error
REFERENCE_TABLE9 = """\
| 1A | Di Felice drag | 0.466 | −0.111 | 83.4 % |
| 1B | Gidaspow drag | 0.549 | −0.165 | 82.9 % |
| 1C | base | 0.571 | 0.024 | 68.1 % |
| 2A | no pressure gradient | 0.517 | −0.207 | 87.6 % |
| 2B | no virtual mass | 0.481 | −0.228 | 91.1 % |
| 2C | no Saffman | 0.482 | −0.109 | 82.4 % |
| 2D | + Magnus | 0.546 | −0.043 | 74.3 % |
| 2E | + Basset | 0.556 | 0.050 | 67.1 % |
| 3A | μ_s 0.15 | 0.632 | 0.055 | 62.7 % |
| 3B | μ_s 0.9 | 0.551 | 0.026 | 69.0 % |
| 3C | μ_s 0.9, μ_r 0.01 | 0.688 | 0.084 | 57.6 % |
| 3D | μ_s 0.9, μ_r 0.5 | 0.292 | −0.321 | 107.7 % |
| 3E | μ_s 0.9, μ_r 1 | 0.329 | −0.897 | 147.3 % |
| 3F | μ_s 0.9, Y 1 MPa | 0.558 | −0.010 | 71.3 % |
| 3G | μ_s 0.9, Y 100 MPa | 0.523 | −0.011 | 73.2 % |
| 3H | μ_s 0.9, e 0.01 | 0.481 | −0.094 | 81.4 % |
| 3I | μ_s 0.9, e 0.7 | 0.509 | −0.066 | 77.9 % |
"""


def _reference_rows() -> dict[str, list[str]]:
    rows = [[c.strip() for c in line.strip("|").split("|")]
            for line in REFERENCE_TABLE9.splitlines()]
    return {r[0]: [r[2], r[3], r[4]] for r in rows}


def _thesis_style(value: float, digits: int) -> str:
    text = f"{value:.{digits}f}"
    return text.replace("-", "\u2212")


def test_reference_copy_matches_the_packaged_thesis_data():
    """The copy above and stirtank_orchestrator/data/thesis_ert.json hold the same Table 9."""
    table9 = json.loads((Path(__file__).resolve().parents[1] / "stirtank_orchestrator" / "data"
                         / "thesis_ert.json").read_text(encoding="utf-8"))["table9"]
    packaged = {case: [_thesis_style(row["SI"], 3), _thesis_style(row["DI"], 3),
                       f"{_thesis_style(row['relative_error'], 1)} %"]
                for case, row in table9.items()}
    assert _reference_rows() == packaged
    assert len(packaged) == 17


def test_table9_holds_the_thesis_numbers_exactly(sweep_report):
    html = parse(sweep_report.html)
    table = next(t for t in html.tables if t[0][:3] == ["case", "change from base",
                                                         "SI thesis"])
    got = {row[0]: row[2:5] for row in table[1:]}
    assert got == _reference_rows()


def test_table9_ours_and_difference_from_member_results(sweep_dir, sweep_report):
    html = parse(sweep_report.html)
    table = next(t for t in html.tables if t[0][:3] == ["case", "change from base",
                                                         "SI thesis"])
    row = next(r for r in table[1:] if r[0] == "3A")
    m = read_results(sweep_dir / "members/3A/post/results.h5")["average"]["mean_of_indexes"]
    assert float(row[5].replace("−", "-")) == pytest.approx(m["SI"], abs=5e-4)
    assert float(row[8].replace("−", "-")) == pytest.approx(m["SI"] - 0.632, abs=5e-4)
    assert next(r for r in table[1:] if r[0] == "3B")[5] == "—"  # listed but never run


def test_sweep_report_images_valid_and_sections_degrade(sweep_report):
    html = parse(sweep_report.html)
    assert {"index_vs_rpm.png", "force_inclusion.png", "property_trends.png",
            "error_vs_cost.png"} <= set(html.images)
    assert_valid_pngs(sweep_report.html.parent, html.images)
    assert any("members/3B" in m and "stirtank post" in m for m in sweep_report.missing)


def test_sweep_error_vs_cost_front(sweep_dir, sweep_report):
    rows = {r.name: r for r in sweep_report.cost}
    assert math.isnan(rows["rpm450"].error)  # no experiment at 450 RPM: no Eq. 67
    assert not rows["rpm450"].pareto
    finite = [r for r in rows.values() if math.isfinite(r.error)]
    for r in finite:  # the definition, checked pairwise
        beaten = any(o.core_seconds <= r.core_seconds and o.abs_error <= r.abs_error and
                     (o.core_seconds < r.core_seconds or o.abs_error < r.abs_error)
                     for o in finite)
        assert r.pareto == (not beaten), r.name
    # hand-read from the fixture: 2D is cheapest (60 core-s), 3A has the smallest |error|
    # and costs 90 < 1C's 100, so 1C is dominated by 3A
    assert [n for n, r in rows.items() if r.pareto] == ["2D", "3A"]


def test_cli_json_and_bad_input(sweep_dir, tmp_path):
    out = CliRunner().invoke(report_command, [str(sweep_dir), "--out", str(tmp_path / "r"),
                                              "--no-render", "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    assert Path(data["report"]).is_file()
    assert {r["name"] for r in data["error_vs_cost"]} == {"1C", "2D", "3A", "rpm450", "3B"}
    bad = CliRunner().invoke(report_command, [str(tmp_path / "nope"),
                                              "--out", str(tmp_path / "r2")])
    assert bad.exit_code == 2 and "does not exist" in bad.output
    assert not (tmp_path / "r2").exists()


def test_numerical_sweep_errors_are_against_the_reference_member(sweep_dir, tmp_path):
    root = tmp_path / "numerical"
    (root / "members").mkdir(parents=True)
    for name in ("1C", "3A"):
        (root / "members" / name).symlink_to(sweep_dir / "members" / name)
    (root / "sweep.json").write_text(json.dumps({
        "name": "cost-accuracy", "file": "c.toml", "base": {}, "reference": "3A",
        "experiment": False, "members": [
            {"name": "1C", "settings": {}, "dir": "members/1C"},
            {"name": "3A", "settings": {"numerics.mesh_size": 0.01}, "dir": "members/3A"}]}))
    rep = build_report(root, root / "report", render=False)
    rows = {r.name: r for r in rep.cost}
    m = read_results(sweep_dir / "members/1C/post/results.h5")["average"]["mean_of_indexes"]
    f = read_results(sweep_dir / "members/3A/post/results.h5")["average"]["mean_of_indexes"]
    assert rows["1C"].error == pytest.approx(
        50 * ((f["SI"] - m["SI"]) / f["SI"] + (f["DI"] - m["DI"]) / f["DI"]), rel=1e-12)
    assert rows["3A"].error == 0.0 and rows["1C"].measure == "Eq. 67 vs member 3A"
    assert "reference member '3A'" in unescape(rep.html.read_text(encoding="utf-8"))


def test_verification_records_report_error_against_analytic_references(tmp_path):
    recs = tmp_path / "verify"
    recs.mkdir()
    for scene, err, wall in (("settling", 0.012, 20.0), ("fluidized-bed", -0.018, 80.0)):
        (recs / f"{scene}.json").write_text(json.dumps({
            "scene": scene, "relative_error": {"value": err}, "wall_time_s": wall,
            "parameters": {"n_procs": 1}, "measured": {}, "reference": {}, "target": {}}))
    rep = build_report(recs, render=False)
    assert rep.html == recs / "report" / "report.html"
    got = {r.name: (round(r.error, 6), r.core_seconds, r.pareto) for r in rep.cost}
    assert got == {"settling": (1.2, 20.0, True), "fluidized-bed": (1.8, 80.0, True)}
    html = parse(rep.html)
    assert html.images == ["error_vs_cost.png"]
    assert_valid_pngs(rep.html.parent, html.images)


def test_experiment_tomograms_are_drawn_against_the_rings(run_dir, tmp_path):
    from stirtank_orchestrator.ert.experiment import write_tomogram_csv

    csv = tmp_path / "exp.csv"
    write_tomogram_csv(csv, np.full((2, 4, 316), 0.0216))
    rep = build_report(run_dir, tmp_path / "out", experiment_csv=csv, render=False)
    assert not any("No experimental ring" in m for m in rep.missing)
    assert "against the experiment" in rep.html.read_text(encoding="utf-8")
    assert_valid_pngs(rep.html.parent, parse(rep.html).images)


def test_bad_verification_record_is_refused_before_writing(run_dir, tmp_path):
    bad = tmp_path / "v.json"
    bad.write_text(json.dumps({"scene": "settling"}))
    out = CliRunner().invoke(report_command, [str(run_dir), "--verify", str(bad),
                                              "--out", str(tmp_path / "r")])
    assert out.exit_code == 2 and "relative_error" in out.output
    assert not (tmp_path / "r").exists()


def test_report_of_the_shipped_table8_sweep_layout(tmp_path):
    """The sweep engineer's real layout (sweep.json, member case files, state markers)."""
    from stirtank_orchestrator.sweep.expand import write_sweep
    from stirtank_orchestrator.sweep.sweep_file import load_sweep

    root = write_sweep(load_sweep("thesis-table8"), tmp_path / "t8")
    # 2A runs on the implicit virtual mass: its force effect is told against 1C-implicit
    for i, (name, lift) in enumerate((("1C", 0.6), ("1C-implicit", 0.55), ("2A", 0.5),
                                      ("3A", 0.7))):
        folder = root / "members" / name
        case = (folder / "case.toml").read_text()
        make_member(folder, n=300, frames=6, lift=lift, seed=40 + i, wall_s=50.0 + i,
                    procs=1, virtual_ert=False)
        (folder / "case.toml").write_text(case)  # keep the member's own case file
    rep = build_report(root, render=False)
    html = parse(rep.html)
    table = next(t for t in html.tables if t[0][:3] == ["case", "change from base",
                                                         "SI thesis"])
    filled = [r[0] for r in table[1:] if r[5] != "—"]
    assert filled == ["1C", "2A", "3A"]
    assert {"force_inclusion.png", "property_trends.png", "error_vs_cost.png"} <= set(
        html.images)
    assert_valid_pngs(rep.html.parent, html.images)
    members = next(t for t in html.tables if t[0][0] == "member")
    states = {r[0]: r[2] for r in members[1:]}
    # 17 cases, 1C-implicit, 2A-buoyant and 2D-no-Magnus
    assert states["3E"] == "pending" and len(states) == 20


def test_results_of_another_format_cost_one_section_not_the_report(run_dir, tmp_path):
    import shutil

    import h5py

    run = tmp_path / "old"
    shutil.copytree(run_dir, run, ignore=shutil.ignore_patterns("report", "0.1"))
    with h5py.File(run / "post" / "results.h5", "a") as fh:
        del fh["steady_state"]  # as if written by an older stirtank post
    rep = build_report(run, tmp_path / "out", render=False)
    assert any("time series" in m and "steady_state" in m for m in rep.missing)
    html = parse(rep.html)
    assert "rings.png" in html.images and "timeseries.png" not in html.images
    assert_valid_pngs(rep.html.parent, html.images)


def test_post_flag_post_processes_runs_that_have_dumps_only(tmp_path):
    run = make_member(tmp_path / "raw", n=300, frames=4, lift=0.7, seed=7, wall_s=10.0,
                      procs=1, virtual_ert=False, post=False)
    write_dump(run / "DEM" / "post" / "dump0.liggghts", 0, np.zeros((0, 3)))  # before insertion
    before = build_report(run, tmp_path / "a", render=False)
    assert any("stirtank post" in m for m in before.missing)
    assert not (run / "post" / "results.h5").exists()
    out = CliRunner().invoke(report_command, [str(run), "--out", str(tmp_path / "b"),
                                              "--post", "--no-render", "--json"])
    assert out.exit_code == 0, out.output
    assert (run / "post" / "results.h5").is_file()
    data = json.loads(out.output)
    assert "timeseries.png" in {Path(p).name for p in data["images"]}
    m = read_results(run / "post" / "results.h5")["average"]["mean_of_indexes"]
    (row,) = data["error_vs_cost"]
    assert row["error_percent"] == pytest.approx(
        50 * ((0.947 - m["SI"]) / 0.947 + (0.693 - m["DI"]) / 0.693), rel=1e-12)


def test_without_pyvista_the_renders_say_how_to_get_them(run_dir, tmp_path, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "pyvista" else real(name, *a))
    rep = build_report(run_dir, tmp_path / "out")
    images = parse(rep.html).images
    assert "particles.png" not in images and "flow_slice.png" not in images
    assert sum("[viz]" in m for m in rep.missing) == 2


# the report in a real browser -------------------------------------------------------------
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
PROBE = ("<script>window.addEventListener('load', () => {const all = [...document.images];"
         "const ok = all.filter(i => i.complete && i.naturalWidth > 0).length;"
         "document.body.setAttribute('data-images', ok + '/' + all.length);});</script>")


def _chromium(*args: str) -> subprocess.CompletedProcess[str]:
    assert CHROMIUM, "chromium is not installed: make toolchain (scripts/toolchain.sh)"
    return subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
                           "--hide-scrollbars", *args], capture_output=True, text=True,
                          timeout=120, check=False)


def test_report_renders_in_headless_chromium_with_every_image_and_the_answer(
        run_dir, run_report, tmp_path):
    """The page loads in Chromium, every <img> decodes, and the answer panel that leads
    the page holds results.h5's SI, DI and Eq. 67 error."""
    page = tmp_path / "report"
    shutil.copytree(run_report.html.parent, page)
    html = page / "report.html"
    html.write_text(html.read_text(encoding="utf-8").replace("</body>", PROBE + "</body>"),
                    encoding="utf-8")
    dom = _chromium("--virtual-time-budget=10000", "--dump-dom", html.as_uri())
    assert dom.returncode == 0, dom.stderr[-2000:]
    n_images = len(parse(run_report.html).images)
    assert n_images >= 5 and f'data-images="{n_images}/{n_images}"' in dom.stdout
    text = unescape(dom.stdout)
    answer = text[text.index("The answer"):text.index("SI and DI against time")]
    res = read_results(run_dir / "post" / "results.h5")
    si, di = (res["average"]["mean_of_indexes"][k] for k in ("SI", "DI"))
    for figure in (f"{si:.3g} ± ", f"{di:.3g} ± ", f"{res['experiment']['relative_error']:.3g} %",
                   "0.947", "0.693"):
        assert figure in answer, (figure, answer[:600])
    assert ('class="steady"' in answer) != ('class="unsteady"' in answer)
    shot = tmp_path / "shot.png"
    out = _chromium("--window-size=1100,1400", f"--screenshot={shot}", html.as_uri())
    assert out.returncode == 0 and shot.is_file(), out.stderr[-2000:]
    pixels = np.asarray(Image.open(shot).convert("L"), dtype=float)
    assert pixels.shape == (1400, 1100) and pixels.std() > 10  # drawn, not a blank page


def test_a_not_steady_banner_never_prints_inf_or_nan_and_the_case_table_folds():
    from stirtank_orchestrator.report.answer import _steadiness
    from stirtank_orchestrator.report.html import Page
    from stirtank_orchestrator.report.inputs import RunData
    from stirtank_orchestrator.report.sections import summary

    page = Page("t")
    _steadiness(page, {"steady": False, "t_start": 0.3, "t_end": 0.6, "n_frames": 30,
                       "drift": {"SI": 0.05, "DI": float("inf")}, "drift_tol": 0.02})
    text = "".join(page.parts)
    assert "NOT steady" in text and "SI 0.05" in text and "DI not defined" in text
    assert "inf" not in text.lower().replace("info", "") and "nan" not in text.lower()
    page = Page("t")
    run = RunData("r", Path("r"))
    run.case = {"tank": {"diameter": 0.251, "liquid_height": 0.251}}
    summary(page, run)
    html = "".join(page.parts)
    assert "<details><summary>The case file: 2 keys (click to open)</summary>" in html
