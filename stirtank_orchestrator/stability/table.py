"""The matrix as JSON (``stirtank stability --json``) and as the markdown table of
docs/stability.md (``stirtank stability --page docs/stability.md``).

Why generated: the table on that page is the JSON of the last full run, never typed by hand.
"""

from __future__ import annotations

import json
import platform
from pathlib import Path
from typing import Any

from stirtank_orchestrator.stability.matrix_run import VERDICTS

BEGIN, END = "<!-- stability-table:begin -->", "<!-- stability-table:end -->"
#: the page that holds the markers
PAGE = Path("docs") / "stability.md"


def document(records: list[dict[str, Any]], n_procs: int) -> dict[str, Any]:
    return {"n_procs": n_procs, "machine": platform.processor() or platform.machine(),
            "verdicts": list(VERDICTS), "cases": records}


def write_json(path: Path, records: list[dict[str, Any]], n_procs: int) -> None:
    path.write_text(json.dumps(document(records, n_procs), indent=2) + "\n")


def _figures(rec: dict[str, Any]) -> str:
    f = rec.get("figures", {})
    parts = []
    if "rayleigh_fraction" in f:
        parts.append(f"Δt_DEM {f['dem_dt']:.3g} s = {f['rayleigh_fraction']:.0%} Rayleigh")
        parts.append(f"{f['contact_steps']:.1f} steps/contact")
        parts.append(f"Δx/d_p {f['cell_to_particle']:.2g}")
        parts.append(f"τ_p/Δt_CFD {f['response_to_coupling']:.2g}")
    return ", ".join(parts)


def _result(rec: dict[str, Any]) -> str:
    if rec["verdict"] == "refused":
        return f"{rec['reason']}; fix: {rec['fix']}"
    checks = {c["name"]: c for c in rec.get("checks", [])}
    c = checks.get(rec["criterion"])
    if c is None:
        return rec.get("reason", "")
    rel = "≤" if c["upper"] else "≥"
    return f"{c['name']} {c['value']:.3g} {rel} {c['limit']:.3g}"


def markdown(records: list[dict[str, Any]]) -> str:
    lines = ["| case | verdict | limiting criterion | result | figures | wall s |",
             "|---|---|---|---|---|---|"]
    for r in records:
        lines.append(f"| `{r['name']}` | {r['verdict']} | `{r['criterion']}` | "
                     f"{_result(r).replace('|', '/')} | {_figures(r)} | "
                     f"{r['wall_time_s']:.1f} |")
    return "\n".join(lines)


def replace_in_page(page: Path, table: str) -> bool:
    """Put ``table`` between the markers in ``page``; False when the markers are absent."""
    text = page.read_text(encoding="utf-8")
    if BEGIN not in text or END not in text:
        return False
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    page.write_text(f"{head}{BEGIN}\n{table}\n{END}{tail}", encoding="utf-8")
    return True
