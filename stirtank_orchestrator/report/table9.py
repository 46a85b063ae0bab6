"""Table 9 of the thesis beside our numbers: SI, DI and Eq. 67 error per Table 8 case.

Thesis numbers come from the packaged data (ert/experiment.py), printed with the digits the
thesis gives (three for SI/DI, one for the error) and a true minus sign, so the table reads
exactly like the thesis's own (Tran, MASc thesis, Ryerson University, 2017, Table 9). Sweep
members are matched by name (1A ... 3I, as the shipped ``thesis-table8`` sweep names them);
differences are ours minus thesis.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from stirtank_orchestrator.ert.experiment import DEFAULT_RPM, experiment_reference, thesis_data
from stirtank_orchestrator.indexes import relative_error
from stirtank_orchestrator.report.inputs import RunData

MINUS = "\u2212"


def fmt(value: float | None, digits: int, unit: str = "") -> str:
    """Fixed digits, true minus sign; an em dash for a missing value."""
    if value is None or not math.isfinite(value):
        return "\u2014"
    text = f"{value:.{digits}f}".replace("-", MINUS)
    return f"{text} {unit}".rstrip() if unit else text


@dataclass(frozen=True)
class Table9Row:
    case: str
    change: str
    thesis_si: float
    thesis_di: float
    thesis_error: float
    si: float | None = None
    di: float | None = None
    error: float | None = None

    def diffs(self) -> tuple[float | None, float | None, float | None]:
        def d(a: float | None, b: float) -> float | None:
            return None if a is None else a - b

        return (d(self.si, self.thesis_si), d(self.di, self.thesis_di),
                d(self.error, self.thesis_error))

    def cells(self) -> list[str]:
        dsi, ddi, derr = self.diffs()
        return [self.case, self.change,
                fmt(self.thesis_si, 3), fmt(self.thesis_di, 3), fmt(self.thesis_error, 1, "%"),
                fmt(self.si, 3), fmt(self.di, 3), fmt(self.error, 1, "%"),
                fmt(dsi, 3), fmt(ddi, 3), fmt(derr, 1, "%")]


HEADER = ["case", "change from base", "SI thesis", "DI thesis", "rel. error thesis",
          "SI ours", "DI ours", "rel. error ours", "ΔSI", "ΔDI", "Δ rel. error"]


def table9_rows(members: Mapping[str, RunData]) -> list[Table9Row]:
    """All 17 thesis rows, with ours filled where a member of that name has results."""
    exp = experiment_reference(DEFAULT_RPM)
    rows = []
    for case, t in thesis_data()["table9"].items():
        run = members.get(case)
        means = run.means if run is not None else None
        si = di = err = None
        if means is not None:
            si, di = float(means["SI"]), float(means["DI"])
            err = relative_error(si, di, exp["SI"], exp["DI"])
        change = t["change"].replace("mu_s", "μ_s").replace("mu_r", "μ_r")  # as the thesis
        rows.append(Table9Row(case, change, t["SI"], t["DI"], t["relative_error"],
                              si, di, err))
    return rows
