"""Particle snapshot and flow-field slice, rendered off-screen with pyvista.

pyvista's VTK must never share a process with LIGGGHTS (Debian VTK 9.1, see
docs/notes), so the parent only writes a small JSON job and runs this module as a
subprocess (``python -m stirtank_orchestrator.report.render3d JOB``). The VTK wheel renders
without an X server (it falls back to off-screen OpenGL); ``PYVISTA_OFF_SCREEN`` is set so
no window is ever asked for. A missing ``viz`` extra or a failed render becomes a sentence
in the report, never a crash.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

RENDER_TIMEOUT_S = 120
WINDOW = (800, 600)


def _latest_dump(run: Path) -> Path | None:
    from stirtank_orchestrator.ert.readers import find_dumps

    files = find_dumps(str(run / "DEM" / "post" / "dump*.liggghts"))
    return Path(files[-1]) if files else None


def _flow_time(run: Path) -> tuple[Path, str, bool] | None:
    """(case folder, latest time with U, decomposed?) of the run's OpenFOAM case (root or
    CFD/; reconstructed times first, else those of processor0 from a parallel run)."""
    from stirtank_orchestrator.ert.readers import foam_time_dirs

    for case in (run, run / "CFD"):
        if (case / "constant" / "polyMesh").is_dir():
            dirs = foam_time_dirs(case, "U")
            if dirs:
                return case, dirs[-1].name, False
        proc = case / "processor0"
        if (proc / "constant" / "polyMesh").is_dir():
            dirs = foam_time_dirs(proc, "U")
            if dirs:
                return case, dirs[-1].name, True
    return None


def _tank(run: Path) -> list[float] | None:
    """[radius, liquid height] of the validated case, for the outline in the particle
    picture; None without a case file or with a refused one."""
    from stirtank_orchestrator.case_model import SpecError, load

    try:
        tank = load(run).tank
    except (OSError, SpecError):
        return None
    return [tank.radius, tank.liquid_height]


def render_snapshots(run: Path, out: Path) -> dict[str, Any]:
    """{"particles": png or why not, "flow": png or why not, "flow_range": (min, max) of
    |U| on the slice when drawn}."""
    shown: dict[str, Any] = {}
    dump, flow = _latest_dump(run), _flow_time(run)
    if dump is None:
        shown["particles"] = "no particle dumps under DEM/post/ (the run wrote none yet)"
    if flow is None:
        shown["flow"] = (f"no OpenFOAM time folder with U in {run}, {run / 'CFD'} or their "
                         "processor0 (the run has written none yet)")
    if importlib.util.find_spec("pyvista") is None:
        why = "pyvista is not installed: pip install 'stirtank-orchestrator[viz]'"
        return {k: shown.get(k, why) for k in ("particles", "flow")}
    job: dict[str, Any] = {}
    if dump is not None:
        job["particles"] = {"dump": str(dump), "png": str(out / "particles.png"),
                            "tank": _tank(run)}
    if flow is not None:
        job["flow"] = {"case": str(flow[0]), "time": flow[1], "decomposed": flow[2],
                       "png": str(out / "flow_slice.png")}
    if not job:
        return shown
    with tempfile.TemporaryDirectory(prefix="stirtank-render-") as tmp:
        job_file = Path(tmp) / "job.json"
        job_file.write_text(json.dumps(job))
        env = dict(os.environ, PYVISTA_OFF_SCREEN="true")
        try:
            proc = subprocess.run(
                [sys.executable, "-m", "stirtank_orchestrator.report.render3d", str(job_file)],
                capture_output=True, text=True, timeout=RENDER_TIMEOUT_S, env=env, check=False)
            answer = json.loads(proc.stdout.strip().splitlines()[-1]) if proc.stdout else {}
        except subprocess.TimeoutExpired:
            proc, answer = None, {}
        except json.JSONDecodeError:
            answer = {}
    for key, item in job.items():
        png = Path(item["png"])
        if answer.get(key) == "ok" and png.is_file() and png.stat().st_size > 0:
            shown[key] = png
            if key == "flow" and "flow_range" in answer:
                shown["flow_range"] = tuple(answer["flow_range"])
        else:
            tail = proc.stderr.strip().splitlines()[-1:] if proc is not None else ["timed out"]
            shown[key] = f"render failed: {answer.get(key) or ' '.join(tail)}"
    return shown


# worker side (runs in the subprocess) ---------------------------------------------------------
def _particles(item: dict[str, Any]) -> None:
    import numpy as np
    import pyvista as pv

    from stirtank_orchestrator.ert.readers import read_liggghts_dump

    frame = read_liggghts_dump(item["dump"])[-1]
    if frame.n == 0:
        raise ValueError(f"{item['dump']}: no particles in the frame")
    cloud = pv.PolyData(np.asarray(frame.positions, dtype=float))
    d = frame.diameters if frame.diameters is not None else np.full(frame.n, 0.002)
    cloud["diameter"] = np.asarray(d, dtype=float)
    cloud["z"] = cloud.points[:, 2]
    spheres = cloud.glyph(geom=pv.Sphere(radius=0.5, theta_resolution=8, phi_resolution=8),
                          scale="diameter", orient=False)
    plot = pv.Plotter(off_screen=True, window_size=WINDOW)
    plot.add_mesh(spheres, scalars="z", cmap="viridis",
                  scalar_bar_args={"title": "z (m)", "vertical": True})
    if item.get("tank"):
        radius, height = item["tank"]
    else:  # no case file: the particles' own extent
        radius = float(max(np.hypot(cloud.points[:, 0], cloud.points[:, 1]).max(), 1e-3))
        height = float(max(cloud.points[:, 2].max(), 1e-3))
    tank = pv.Cylinder(center=(0, 0, height / 2), direction=(0, 0, 1), radius=radius,
                       height=height, resolution=48)
    plot.add_mesh(tank.extract_feature_edges(), color="grey")
    _ruler(plot, (-radius, -radius, 0.0), (radius, -radius, 0.0))
    plot.add_text(f"timestep {frame.timestep}: {frame.n} particles", font_size=10)
    plot.camera_position = "xz"
    plot.camera.elevation = 20
    plot.screenshot(item["png"])
    plot.close()


def _ruler(plot: Any, a: tuple[float, float, float], b: tuple[float, float, float]) -> None:
    """A length scale along the bottom: a picture of a tank says nothing without one."""
    length = float(sum((q - p) ** 2 for p, q in zip(a, b, strict=True)) ** 0.5)
    plot.add_ruler(a, b, title=f"{1000 * length:.0f} mm (ticks in m)", number_labels=3,
                   label_format="%.2f", font_size_factor=0.5)


def _flow(item: dict[str, Any]) -> list[float]:
    import numpy as np
    import pyvista as pv

    case = Path(item["case"])
    with tempfile.TemporaryDirectory(prefix="stirtank-foam-") as tmp:
        view = Path(tmp)  # a read-only view of the case: the reader wants a .foam file
        names = ["constant", "system"]
        if item.get("decomposed"):
            names += sorted(p.name for p in case.glob("processor*") if p.is_dir())
        else:
            names.append(item["time"])
        for name in names:
            (view / name).symlink_to((case / name).resolve(), target_is_directory=True)
        (view / "case.foam").touch()
        if item.get("decomposed"):  # processor* folders of a parallel run
            reader = pv.POpenFOAMReader(str(view / "case.foam"))
            reader.case_type = "decomposed"
        else:
            reader = pv.OpenFOAMReader(str(view / "case.foam"))
        reader.set_active_time_value(float(item["time"]))
        reader.enable_all_cell_arrays()
        mesh = reader.read()["internalMesh"]
    if "U" not in mesh.cell_data:
        raise ValueError(f"{case}/{item['time']}: no U field")
    mesh.cell_data["|U|"] = np.linalg.norm(np.asarray(mesh.cell_data["U"]), axis=1)
    cut = mesh.slice(normal=(0, 1, 0), origin=mesh.center)
    plot = pv.Plotter(off_screen=True, window_size=WINDOW)
    plot.add_mesh(cut, scalars="|U|", cmap="coolwarm", show_edges=False,
                  scalar_bar_args={"title": "|U| (m/s)", "vertical": True})
    plot.add_mesh(mesh.outline(), color="grey")
    lo = mesh.bounds
    _ruler(plot, (lo[0], lo[2], lo[4]), (lo[1], lo[2], lo[4]))
    plot.add_text(f"vertical slice y = {mesh.center[1]:.3g} m, t = {item['time']} s",
                  font_size=10)
    plot.camera_position = "xz"
    plot.screenshot(item["png"])
    plot.close()
    speed = np.asarray(cut["|U|"], dtype=float)
    return [float(speed.min()), float(speed.max())]


def main(argv: list[str]) -> int:
    job = json.loads(Path(argv[0]).read_text())
    answer: dict[str, Any] = {}
    for key, fn in (("particles", _particles), ("flow", _flow)):
        if key in job:
            try:
                got = fn(job[key])
                answer[key] = "ok"
                if got is not None:
                    answer[f"{key}_range"] = got
            except Exception as exc:  # noqa: BLE001 - reported back, never raised
                answer[key] = f"{type(exc).__name__}: {exc}"
    print(json.dumps(answer))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
