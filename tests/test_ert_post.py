"""`stirtank post DIR` end to end on a synthetic run whose answers are known."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from dump_files import H, R, write_dump

from stirtank_orchestrator.ert import ErtLayout
from stirtank_orchestrator.ert.commands import post_command
from stirtank_orchestrator.ert.post import (
    PostOptions,
    post_process,
    process_frames,
    summary_text,
    write_outputs,
)
from stirtank_orchestrator.ert.readers import find_dumps
from stirtank_orchestrator.ert.store import read_results

N = 4000
STEP = 2500  # DEM steps between dumps: 0.05 s at 2e-5 s
N_FRAMES, SETTLED, WINDOW = 20, 4, 10
OPTS = PostOptions(n_window=WINDOW)


def make_run(
    tmp: Path, n_frames: int = N_FRAMES, settled: int = SETTLED, case: str | None = None
) -> Path:
    """Frames 0..settled-1: all beads on the bottom; then uniformly suspended."""
    dem = tmp / "DEM" / "post"
    dem.mkdir(parents=True)
    rng = np.random.default_rng(1)
    for f in range(n_frames):
        r = (R - 0.001) * np.sqrt(rng.random(N))
        th = 2 * np.pi * rng.random(N)
        z = 0.001 + (0.01 if f < settled else H - 0.002) * rng.random(N)
        write_dump(dem / f"dump{(f + 1) * STEP}.liggghts",
                   (f + 1) * STEP, np.column_stack([r * np.cos(th), r * np.sin(th), z]))
    if case is not None:
        (tmp / "case.toml").write_text(case)
    return tmp


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    return make_run(tmp_path_factory.mktemp("run"), N_FRAMES, SETTLED)


@pytest.fixture(scope="module")
def serial(run_dir) -> dict:
    return post_process(run_dir, OPTS, comm=None)


def test_post_finds_steady_state_after_settled_frames(serial):
    ss = serial["steady_state"]
    assert ss["steady"] and ss["start"] >= SETTLED and ss["n_frames"] == N_FRAMES - ss["start"]
    si = serial["frames"]["indexes"]["SI"]
    assert np.all(si[:SETTLED] == 0)
    xt = serial["X_t"]["value"]
    assert xt == pytest.approx(N * math.pi * 0.002**3 / 6 / (math.pi * R**2 * H), rel=1e-12)
    # beads fill z in [1 mm, H - 1 mm] and r <= R - 1 mm: expected SI = H/(H - 2 mm)
    # for slab interiors; Poisson noise on 4000 beads is a few % per frame, averaged over 16
    assert serial["average"]["mean_of_indexes"]["SI"] == pytest.approx(1.0, abs=0.03)
    assert serial["average"]["n_frames"] == ss["n_frames"]


def test_virtual_ert_sees_a_suspension_too(serial):
    v = serial["virtual_ert"]
    assert v["tomograms"].shape == (N_FRAMES, 4, 316)
    assert v["mean_of_indexes"]["SI"] == pytest.approx(1.0, abs=0.1)
    assert "carletti" in v["elements"]["mean_of_indexes"]


def test_experiment_comparison_uses_eq67(serial):
    e = serial["experiment"]
    m = serial["average"]["mean_of_indexes"]
    assert e["relative_error"] == pytest.approx(
        50 * ((0.947 - m["SI"]) / 0.947 + (0.693 - m["DI"]) / 0.693)
    )


class FakeRoot:
    """Rank 0 of a 3-rank world whose other ranks' shares were computed beforehand."""

    def __init__(self, others):
        self.others = others

    def Get_rank(self):
        return 0

    def Get_size(self):
        return 3

    def gather(self, local, root=0):
        return [local, *self.others]


def test_frames_shared_among_ranks_give_identical_results(run_dir, serial):
    files = find_dumps(str(run_dir / "DEM/post/dump*.liggghts"))
    lay = ErtLayout.default()
    others = [process_frames(files, lay, OPTS, rank, 3) for rank in (1, 2)]
    par = post_process(run_dir, OPTS, comm=FakeRoot(others))
    np.testing.assert_array_equal(par["frames"]["X"], serial["frames"]["X"])
    np.testing.assert_array_equal(par["virtual_ert"]["tomograms"],
                                  serial["virtual_ert"]["tomograms"])
    assert par["average"]["mean_of_indexes"] == serial["average"]["mean_of_indexes"]


def test_results_h5_and_summary_are_written(run_dir, serial):
    h5 = write_outputs(run_dir, serial, "case = 1\n")
    back = read_results(h5)
    np.testing.assert_array_equal(back["frames"]["X"], serial["frames"]["X"])
    assert back["provenance"]["case_spec"] == "case = 1\n"
    assert "numpy" in back["provenance"]["versions"]
    assert back["average"]["mean_of_indexes"]["SI"] == serial["average"]["mean_of_indexes"]["SI"]
    text = (run_dir / "post" / "summary.txt").read_text()
    assert "relative error (Eq. 67)" in text and "steady: True" in text
    assert not [p for p in (run_dir / "post").iterdir() if p.name.startswith(".")]


def test_case_file_sets_layout(tmp_path):
    run = make_run(tmp_path, n_frames=3, settled=0,
                   case='[tank]\ndiameter = 0.251\n[ert]\nrings = 4\nplanes = [0.06, 0.18]\n')
    res = post_process(run, PostOptions(virtual_ert=False, n_window=2), comm=None)
    assert res["frames"]["X"].shape == (3, 2, 4)
    assert res["layout"]["rings"] == 4


def test_cli_writes_outputs(tmp_path):
    run = make_run(tmp_path, n_frames=3, settled=0)
    out = CliRunner().invoke(post_command, [str(run), "--no-virtual-ert", "--xt", "0.0216",
                                            "--window", "3"])
    assert out.exit_code == 0, out.output
    assert (run / "post" / "results.h5").is_file()
    assert read_results(run / "post" / "results.h5")["X_t"]["value"] == 0.0216


def test_cli_bad_frame_leaves_no_results_file(tmp_path):
    run = make_run(tmp_path, n_frames=3, settled=0)
    f = sorted((run / "DEM" / "post").iterdir())[1]
    lines = f.read_text().splitlines()
    parts = lines[9].split()
    parts[2] = "nan"
    lines[9] = " ".join(parts)
    f.write_text("\n".join(lines) + "\n")
    out = CliRunner().invoke(post_command, [str(run), "--no-virtual-ert"])
    assert out.exit_code != 0
    assert "NaN" in out.output
    assert not (run / "post" / "results.h5").exists()


def test_empty_frame_is_skipped_and_counted_unless_kept(tmp_path):
    run = make_run(tmp_path, n_frames=3, settled=0)
    write_dump(run / "DEM/post/dump1.liggghts", 1, np.zeros((0, 3)))
    with pytest.raises(ValueError, match="empty frame"):
        post_process(run, PostOptions(virtual_ert=False, skip_empty=False), comm=None)
    res = post_process(run, PostOptions(virtual_ert=False, n_window=3), comm=None)
    assert len(res["frames"]["timestep"]) == 3
    assert res["frames"]["skipped_empty"] == 1
    assert "skipped 1 empty dump" in summary_text(res)


def test_mismatched_layout_in_case_file_is_an_error(tmp_path):
    run = make_run(tmp_path, n_frames=1, settled=0, case="[ert]\nplanes = [0.1, 0.11]\n")
    with pytest.raises(ValueError, match="overlap"):
        post_process(run, PostOptions(virtual_ert=False), comm=None)


def test_zero_xt_is_rejected(tmp_path):
    run = make_run(tmp_path, n_frames=2, settled=0)
    with pytest.raises(ValueError, match="X_t"):
        post_process(run, PostOptions(virtual_ert=False, xt=0.0), comm=None)


def test_post_is_a_stirtank_subcommand():
    from stirtank_orchestrator.cli import main

    out = CliRunner().invoke(main, ["post", "--help"])
    assert out.exit_code == 0 and "RUN_DIR" in out.output


def test_void_fraction_field_of_the_cfd_case_is_used(tmp_path):
    run = make_run(tmp_path, n_frames=2, settled=0)
    g = np.linspace(-0.12, 0.12, 41)
    zs = np.linspace(0.002, 0.25, 120)
    xx, yy, zz = np.meshgrid(g, g, zs, indexing="ij")
    inside = np.hypot(xx, yy).ravel() < R
    c = np.column_stack([xx.ravel(), yy.ravel(), zz.ravel()])[inside]
    head = "FoamFile { format ascii; }\n"
    for t in ("1", "2"):
        d = run / "CFD" / t
        d.mkdir(parents=True)
        (d / "voidfraction").write_text(head + f"internalField uniform {1 - 0.02};\n")
    vec = " ".join(f"({x!r} {y!r} {z!r})" for x, y, z in c.tolist())
    (run / "CFD" / "1" / "C").write_text(head + f"internalField nonuniform List<vector> "
                                         f"{len(c)}({vec});\n")
    (run / "CFD" / "1" / "V").write_text(head + "internalField uniform 1e-6;\n")
    res = post_process(run, PostOptions(virtual_ert=False, n_window=2, xt=0.02), comm=None)
    f = res["void_fraction"]
    np.testing.assert_allclose(f["X"], 0.02, rtol=1e-12)
    assert f["average"]["mean_of_indexes"]["SI"] == pytest.approx(1.0, rel=1e-12)


@pytest.mark.slow
def test_mpirun_two_ranks_gives_the_serial_results(tmp_path):
    """Frames shared among two real MPI ranks (mpi4py) give the serial numbers exactly."""
    import shutil
    import subprocess
    import sys

    assert shutil.which("mpirun"), "Open MPI's mpirun is part of the toolchain"
    serial = make_run(tmp_path / "serial", n_frames=8, settled=2)
    parallel = make_run(tmp_path / "parallel", n_frames=8, settled=2)
    cmd = [sys.executable, "-m", "stirtank_orchestrator.cli", "post", "--xt", "0.0212"]
    subprocess.run([*cmd, str(serial)], check=True, capture_output=True)
    subprocess.run(["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", *cmd,
                    str(parallel)], check=True, capture_output=True)
    a = read_results(serial / "post" / "results.h5")
    b = read_results(parallel / "post" / "results.h5")
    _assert_same(a, b)


def _assert_same(a: object, b: object, path: str = "") -> None:
    if isinstance(a, dict):
        assert isinstance(b, dict) and sorted(a) == sorted(b), path
        for key in a:
            if key not in ("provenance", "created", "versions"):
                _assert_same(a[key], b[key], f"{path}/{key}")
    elif isinstance(a, np.ndarray | float):
        # NaN equals NaN here, bit for bit otherwise
        np.testing.assert_array_equal(a, b, err_msg=path)
    else:
        assert a == b, path


def test_post_records_and_prints_each_index_mean_with_its_half_width(run_dir, serial):
    from stirtank_orchestrator.ert.uncertainty import mean_with_half_width

    ss, u = serial["steady_state"], serial["uncertainty"]
    for k in ("SI", "DI"):
        window = serial["frames"]["indexes"][k][ss["start"]:ss["stop"]]
        assert u[k] == mean_with_half_width(window).to_mapping()
        assert u[k]["mean"] == pytest.approx(ss["mean"][k], rel=1e-12)
        assert 0 < u[k]["half_width"] < 0.1
    # the settled frames at the start are the transient: MSER cuts them, searching the
    # first half of the record only
    assert SETTLED <= u["mser_start_frame"] <= N_FRAMES // 2
    text = summary_text(serial)
    assert "95 % half-widths" in text and f"SI {u['SI']['mean']:.4f} ±" in text


@pytest.mark.parametrize("args,match", [
    (["--window", "50"], r"--window = 50: the run has 3 dump\(s\); allowed: 2 to 3"),
    (["--rpm", "400"], r"--rpm = 400: the run turned at 550 RPM"),
    (["--dt", "1e-3"], r"--dt = 0.001: the run's DEM step is 2e-05 s"),
    (["--solid-internals-volume", "1"], r"not less than the liquid's"),
])
def test_an_option_the_run_does_not_have_is_bad_input_and_writes_nothing(tmp_path, args,
                                                                         match):
    import re

    run = make_run(tmp_path, n_frames=3, settled=0,
                   case='[impeller]\nrpm = 550\n[numerics]\ndem_dt = 2e-5\n')
    out = CliRunner().invoke(post_command, [str(run), "--no-virtual-ert", *args])
    assert out.exit_code == 2, out.output
    assert re.search(match, out.output), out.output
    assert not (run / "post").exists()


def test_a_binary_dump_is_named_with_the_fix_and_a_truncated_results_file_too(tmp_path):
    import os as _os

    run = make_run(tmp_path, n_frames=3, settled=0)
    (run / "DEM/post/dump9999999.liggghts").write_bytes(_os.urandom(4096) + b"\xff\xfe")
    out = CliRunner().invoke(post_command, [str(run), "--no-virtual-ert"])
    assert out.exit_code == 2, out.output
    assert "dump9999999.liggghts: not a LIGGGHTS text dump" in out.output
    (run / "DEM/post/dump9999999.liggghts").unlink()
    out = CliRunner().invoke(post_command, [str(run), "--no-virtual-ert", "--window", "3"])
    assert out.exit_code == 0, out.output
    h5 = run / "post" / "results.h5"
    h5.write_bytes(h5.read_bytes()[: h5.stat().st_size // 3])
    from stirtank_orchestrator.exit_status import BadInput

    with pytest.raises(BadInput, match=r"results.h5: damaged, not a readable HDF5 file.*"
                                       r"hint: stirtank post"):
        read_results(h5)


def test_no_window_reaches_back_into_the_insertion(tmp_path):
    """Beads still entering are no suspension: 12 frames every 0.05 s, the last bead in at
    0.3 s (frame 6 of 12), a 10-frame window that cannot fit after it. Not steady, and its
    window is the 7 frames from 0.3 s on, not the last 10 (which start at 0.15 s)."""
    case = "[schedule]\ninsertion_duration = 0.3\nend_time = 2.0\n"
    run = make_run(tmp_path, n_frames=12, settled=0, case=case)
    res = post_process(run, PostOptions(virtual_ert=False, n_window=10), comm=None)
    ss, t = res["steady_state"], res["frames"]["time"]
    assert ss["insertion_end"] == pytest.approx(0.3)
    assert not ss["steady"]
    assert t[ss["start"]] == pytest.approx(0.3) and ss["n_frames"] == 7
    # with every frame before the last bead is in, the record is judged whole, not steady
    early = make_run(tmp_path / "early", n_frames=5, settled=0,
                     case="[schedule]\ninsertion_duration = 1.0\nend_time = 2.0\n")
    res = post_process(early, PostOptions(virtual_ert=False, n_window=2), comm=None)
    assert not res["steady_state"]["steady"] and res["steady_state"]["start"] >= 0
