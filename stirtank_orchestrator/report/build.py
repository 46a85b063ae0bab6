"""Assemble report.html for a run, a sweep or a set of verification records.

Everything is drawn into a hidden temp folder beside the output and moved into place at
the end (report.html last), so a failure leaves the previous report, never half of one.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from stirtank_orchestrator.contracts import CASE_FILE, REPORT_DIR, RUN_FILE, SWEEP_FILE
from stirtank_orchestrator.ert.experiment import DEFAULT_RPM, experiment_reference
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.report import sections, sweep_figures
from stirtank_orchestrator.report.accuracy import (
    CostRow,
    mark_pareto,
    run_rows,
    sweep_rows,
    verify_row,
)
from stirtank_orchestrator.report.html import Page
from stirtank_orchestrator.report.inputs import (
    RunData,
    SweepData,
    is_sweep,
    load_run,
    load_sweep,
    load_verify,
)
from stirtank_orchestrator.report.table9 import HEADER, fmt, table9_rows
from stirtank_orchestrator.report.trends import (
    PROPERTY_KEYS,
    base_member,
    force_inclusion,
    property_trends,
    rpm_series,
)

REPORT_FILE = "report.html"


@dataclass
class Report:
    html: Path
    images: list[Path]
    cost: list[CostRow]
    missing: list[str] = field(default_factory=list)

    def to_mapping(self) -> dict[str, Any]:
        def num(x: float) -> float | None:
            return x if math.isfinite(x) else None

        return {
            "report": str(self.html), "images": [str(p) for p in self.images],
            "missing": self.missing,
            "error_vs_cost": [{"name": r.name, "error_percent": num(r.error),
                               "measure": r.measure, "wall_time_s": num(r.wall_time_s),
                               "core_seconds": num(r.core_seconds), "group": r.group,
                               "pareto": r.pareto} for r in self.cost],
        }


def _cost_section(page: Page, rows: list[CostRow], out: Path, why: str) -> None:
    page.h(2, "Error against run time")
    page.p(why + ". Cost is core-seconds (wall time × MPI ranks, run.json); the Pareto front "
           "(bold) holds the runs no other run of the same error measure beats on both "
           "|error| and cost.")
    if not rows:
        page.missing("No runs to compare.")
        return
    mark_pareto(rows)
    page.table(["run", "error (%)", "measured against", "wall time (s)", "core-seconds",
                "simulated time (s)", "Pareto", "note"],
               [[r.name, fmt(r.error, 2), r.measure, fmt(r.wall_time_s, 1),
                 fmt(r.core_seconds, 1), fmt(r.simulated_time, 3), "yes" if r.pareto else "",
                 r.note] for r in rows],
               ["pareto" if r.pareto else "" for r in rows])
    if any(math.isfinite(r.abs_error) and math.isfinite(r.core_seconds) for r in rows):
        page.figure(sweep_figures.error_vs_cost(rows, out / "error_vs_cost.png"),
                    "|error| against cost (core-seconds), Pareto front joined")
    else:
        page.missing("No run has both an error and a cost yet: the plot needs run.json "
                     "(stirtank run) and post/results.h5 (stirtank post).")


def _safe(page: Page, run: RunData, section: Callable[..., None], *args: Any) -> None:
    """A results file of another format version must cost one section, not the report."""
    try:
        section(page, run, *args)
    except (KeyError, IndexError, TypeError, ValueError) as exc:
        page.missing(f"{section.__name__.replace('_', ' ')} of {run.name}: cannot be drawn "
                     f"from {run.path} ({type(exc).__name__}: {exc}); run `stirtank post "
                     f"{run.path}` again with this version")


def _run_body(page: Page, run: RunData, out: Path, tag: str, exp_rings: np.ndarray | None,
              render: bool, full: bool = True) -> None:
    if not full:  # a sweep member beside others: what it is, then its indexes
        _safe(page, run, sections.summary)
        _safe(page, run, sections.impeller)
        _safe(page, run, sections.time_series, out, tag)
        return
    # one run: the evidence for the answer panel first, then what the run was
    _safe(page, run, sections.time_series, out, tag)
    _safe(page, run, sections.ring_profiles, out, tag, exp_rings)
    _safe(page, run, sections.index_table, out, tag)
    _safe(page, run, sections.ert_images, out, tag)
    _safe(page, run, sections.impeller)
    _safe(page, run, sections.summary)
    if render:
        _safe(page, run, sections.snapshots, out, tag)


def _run_report(page: Page, run: RunData, out: Path, exp_rings, render: bool,
                verify: Sequence[dict[str, Any]]) -> list[CostRow]:
    from stirtank_orchestrator.report.answer import answer

    _safe(page, run, answer)
    _run_body(page, run, out, "", exp_rings, render)
    rows = run_rows([run]) + [verify_row(v) for v in verify]
    _cost_section(page, rows, out, "Error: Eq. 67 against the thesis experiment where one "
                  "exists at the run's speed" + ("; verification scenes against their "
                                                 "analytic references" if verify else ""))
    return rows


def _table9(page: Page, sweep: SweepData) -> None:
    page.h(2, "Table 9: thesis against ours")
    rows = table9_rows({m.name: m for m in sweep.members})
    page.p("Thesis values exactly as its Table 9 (550 RPM); ours are means of per-frame "
           "indexes over the steady window, Eq. 67 against the experiment (SI 0.947, DI "
           "0.693); differences are ours minus thesis.")
    page.table(HEADER, [r.cells() for r in rows])
    if all(r.si is None for r in rows):
        page.missing("No member is named like a Table 8 case (1A … 3I) with results: run "
                     "the shipped thesis-table8 sweep and `stirtank post` each member.")


def _sweep_report(page: Page, sweep: SweepData, out: Path, exp_rings, render: bool,
                  verify: Sequence[dict[str, Any]]) -> list[CostRow]:
    page.h(2, "Members")
    page.table(["member", "settings", "state", "run status", "results"],
               [[m.name, sections.as_text(m.settings) or "(base)",
                 str((m.state or {}).get("state", "—")), str((m.run or {}).get("status", "—")),
                 "yes" if m.results is not None else "no"] for m in sweep.members])
    page.items(sweep.problems)
    _table9(page, sweep)
    page.h(2, "Index against impeller speed (Fig. 7/16 style)")
    pts = rpm_series(sweep.members)
    if len({p.x for p in pts}) >= 2:
        page.figure(sweep_figures.index_vs_rpm(pts, out / "index_vs_rpm.png",
                                               experiment_reference(DEFAULT_RPM)),
                    "SI and DI (mean ± std over the steady window) against RPM; black: "
                    "experiment at 550 RPM with its RSD")
    else:
        page.missing("Fewer than two impeller speeds with results in this sweep.")
    page.h(2, "Force inclusion (Fig. 18 style)")
    effects = force_inclusion(sweep.members)
    if effects:
        page.figure(sweep_figures.force_effects(effects, out / "force_inclusion.png"),
                    "Change of SI, DI and Eq. 67 error when the force is included")
    else:
        page.missing("No member switches exactly one force (models.*) against a base member "
                     "with results.")
    page.h(2, "Particle property trends (Figs. 19–21 style)")
    trends = property_trends(sweep.members)
    if trends:
        page.figure(sweep_figures.property_panels(trends, out / "property_trends.png"),
                    "SI and DI against " + ", ".join(PROPERTY_KEYS[k] for k in trends))
    else:
        page.missing("No member changes a particle property with results.")
    rows, why = sweep_rows(sweep)
    rows += [verify_row(v) for v in verify]
    _cost_section(page, rows, out, why)
    lead = base_member(sweep.members) or (sweep.members[0] if sweep.members else None)
    page.h(2, "Members in detail")
    for i, m in enumerate(sweep.members):
        _run_body(page, m, out, f"m{i:02d}_", exp_rings, render and m is lead, full=m is lead)
    return rows


def _verify_report(page: Page, records: Sequence[dict[str, Any]], out: Path) -> list[CostRow]:
    rows = [verify_row(v) for v in records]
    _cost_section(page, rows, out, "Verification scenes: error against each scene's "
                  "analytic reference (stirtank verify --json)")
    return rows


def _experiment_rings(path: Path | None) -> np.ndarray | None:
    if path is None:
        return None
    from stirtank_orchestrator.ert.experiment import load_tomogram_csv, tomogram_indexes

    tomo = load_tomogram_csv(path)
    # X_t only scales the indexes; the zone means do not depend on it
    return tomogram_indexes(tomo.pixels, 0.0216, times=tomo.times)["X_zones"].mean(axis=0)


def _verify_files(target: Path) -> list[Path]:
    if target.is_file():
        return [target]
    return sorted(target.glob("*.json"))


def _kind(target: Path) -> str:
    """What ``target`` is: a sweep folder, a run (case) folder, or verification records."""
    if not target.exists():
        raise BadInput(f"RUN_OR_SWEEP = {str(target)!r} does not exist; give a case "
                       "folder, a sweep folder or a `stirtank verify --json` file")
    if target.is_dir() and is_sweep(target):
        return "sweep"
    if target.is_dir() and ((target / CASE_FILE).is_file() or (target / RUN_FILE).is_file()):
        return "run"
    return "verify"


def _page(kind: str, target: Path, tmp: Path, exp_rings: Any, render: bool, post: bool,
          records: list[dict[str, Any]]) -> tuple[Page, list[CostRow]]:
    if kind == "sweep":
        sweep = load_sweep(target, post=post)
        page = Page(f"stirtank report: sweep {sweep.name}")
        return page, _sweep_report(page, sweep, tmp, exp_rings, render, records)
    if kind == "run":
        run = load_run(target, post=post)
        page = Page(f"stirtank report: run {run.name}")
        return page, _run_report(page, run, tmp, exp_rings, render, records)
    page = Page(f"stirtank report: verification ({len(records)} scene(s))")
    return page, _verify_report(page, records, tmp)


def _publish(tmp: Path, out: Path) -> None:
    """The new report and its PNGs replace the old ones (never half of each)."""
    out.mkdir(parents=True, exist_ok=True)
    for old in [*out.glob("*.png"), out / REPORT_FILE]:
        old.unlink(missing_ok=True)
    for png in tmp.glob("*.png"):
        os.replace(png, out / png.name)
    os.replace(tmp / REPORT_FILE, out / REPORT_FILE)


def build_report(target: Path, out: Path | None = None, *, verify: Sequence[Path] = (),
                 experiment_csv: Path | None = None, render: bool = True,
                 post: bool = False) -> Report:
    """Write ``out``/report.html (default ``target``/report) and its PNGs; with ``post``,
    run `stirtank post` first on runs that have dumps but no results."""
    kind = _kind(target)
    records = [load_verify(p) for p in verify]
    exp_rings = _experiment_rings(experiment_csv)
    if kind == "verify":
        files = _verify_files(target)
        if not files:
            raise BadInput(f"{target}: no {CASE_FILE}, {RUN_FILE}, {SWEEP_FILE} or "
                           "verification JSON here; hint: point at a case or sweep folder")
        records = [load_verify(p) for p in files] + records
    out = out or (target.parent if target.is_file() else target) / REPORT_DIR
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".report-", dir=out.parent))
    try:
        page, rows = _page(kind, target, tmp, exp_rings, render, post, records)
        page.parts.insert(0, _headline(rows))
        (tmp / REPORT_FILE).write_text(page.render(), encoding="utf-8")
        missing = [s for s in page.parts if 'class="missing"' in s]
        _publish(tmp, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return Report(out / REPORT_FILE, [out / n for n in page.images], rows,
                  [_strip(m) for m in missing])


def _headline(rows: Sequence[CostRow]) -> str:
    """First line of every report: the best error and what it cost."""
    from html import escape

    finite = [r for r in rows if math.isfinite(r.error)]
    ok = [r for r in finite if r.group == "runs"] or finite  # runs before verify scenes
    if not ok:
        return ('<p class="missing"><b>Error against run time:</b> no run has an error yet '
                "(see the section below for what is missing).</p>")
    best = min(ok, key=lambda r: (r.abs_error, r.core_seconds))
    cost = (f"{best.core_seconds:.1f} core-seconds ({best.wall_time_s:.1f} s wall)"
            if math.isfinite(best.core_seconds) else "unknown cost")
    more = f" (best of {len(ok)})" if len(ok) > 1 else ""
    return (f"<p><b>Error against run time:</b> {escape(best.name)}{escape(more)}: "
            f"{escape(fmt(best.error, 2, '%'))} ({escape(best.measure)}) at "
            f"{escape(cost)}.</p>")


def _strip(fragment: str) -> str:
    import re
    from html import unescape

    return unescape(re.sub(r"<[^>]+>", "", fragment))
