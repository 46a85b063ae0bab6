"""Matplotlib figures of a sweep: index vs RPM, force inclusion, property trends, and the
error against run time with its Pareto front."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from stirtank_orchestrator.ert.experiment import DEFAULT_RPM
from stirtank_orchestrator.report.accuracy import CostRow
from stirtank_orchestrator.report.figures import save
from stirtank_orchestrator.report.trends import PROPERTY_KEYS, ForceEffect, Point


def _si_di(ax, pts: Sequence[Point], log: bool = False, label: str = "") -> None:
    x = [p.x for p in pts]
    tag = f" ({label})" if label else ""
    ax.errorbar(x, [p.si for p in pts], yerr=[p.si_std for p in pts], fmt="o-", capsize=3,
                label=f"SI{tag}")
    ax.errorbar(x, [p.di for p in pts], yerr=[p.di_std for p in pts], fmt="s--", capsize=3,
                label=f"DI{tag}")
    if log:
        ax.set_xscale("log")
    ax.grid(alpha=0.3)


def index_vs_rpm(pts: Sequence[Point], path: Path, experiment: Mapping[str, float] | None
                 ) -> Path:
    """Fig. 7/16 style; the experiment's 550 RPM point with its RSD as error bars."""
    fig = Figure(figsize=(6, 3.6))
    ax = fig.add_subplot()
    _si_di(ax, pts)
    if experiment:
        for key, mk in (("SI", "D"), ("DI", "^")):
            ax.errorbar([DEFAULT_RPM], [experiment[key]], yerr=[experiment[key] * experiment[
                f"{key}_rsd"]], fmt=mk, color="k", capsize=4, label=f"{key} experiment")
    ax.set_xlabel("impeller speed (RPM)")
    ax.set_ylabel("index")
    ax.legend(fontsize=8)
    return save(fig, path)


def force_effects(effects: Sequence[ForceEffect], path: Path) -> Path:
    """Fig. 18 style: index differences (with − without) and the error change."""
    fig = Figure(figsize=(7, 3.4))
    ax, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    i = np.arange(len(effects))
    labels = [f"{e.force}\n({e.member})" for e in effects]
    ax.bar(i - 0.2, [e.d_si for e in effects], 0.4, label="ΔSI")
    ax.bar(i + 0.2, [e.d_di for e in effects], 0.4, label="ΔDI")
    ax2.bar(i, [e.d_error for e in effects], 0.5, color="tab:red")
    for a, title in ((ax, "index change (with − without)"), (ax2, "Eq. 67 error change (pp)")):
        a.axhline(0, color="k", lw=0.8)
        a.set_xticks(i, labels, fontsize=7, rotation=30)
        a.set_title(title, fontsize=9)
        a.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    return save(fig, path)


def property_panels(trends: Mapping[str, Sequence[tuple[str, Sequence[Point]]]], path: Path
                    ) -> Path:
    """Figs. 19-21 style: one panel per particle property, one series per common setting."""
    keys = list(trends)
    fig = Figure(figsize=(4 * len(keys), 3.4))
    for j, key in enumerate(keys):
        ax = fig.add_subplot(1, len(keys), j + 1)
        for label, pts in trends[key]:
            _si_di(ax, pts, log=key.endswith("youngs_modulus"), label=label)
            for p in pts:
                ax.annotate(p.member, (p.x, p.si), fontsize=7, xytext=(3, 3),
                            textcoords="offset points")
        ax.set_xlabel(PROPERTY_KEYS[key], fontsize=8)
        ax.legend(fontsize=7)
        if j == 0:
            ax.set_ylabel("index")
    return save(fig, path)


def error_vs_cost(rows: Sequence[CostRow], path: Path) -> Path:
    """|error| against core-seconds; the Pareto front joined and labelled."""
    fig = Figure(figsize=(6, 3.8))
    ax = fig.add_subplot()
    ok = [r for r in rows if np.isfinite(r.core_seconds) and np.isfinite(r.abs_error)]
    for group in dict.fromkeys(r.group for r in ok):
        mine = [r for r in ok if r.group == group]
        dots = ax.plot([r.core_seconds for r in mine], [r.abs_error for r in mine], "o",
                       label=group)
        front = sorted((r for r in mine if r.pareto), key=lambda r: r.core_seconds)
        ax.plot([r.core_seconds for r in front], [r.abs_error for r in front], "o-", ms=11,
                mfc="none", mew=2, mec="tab:red", color=dots[0].get_color(), lw=1.5,
                label=f"Pareto front ({group})")
    for r in ok:
        ax.annotate(r.name, (r.core_seconds, r.abs_error), fontsize=7,
                    xytext=(3, 3), textcoords="offset points")
    positive = [r.core_seconds for r in ok if r.core_seconds > 0]
    if len(positive) > 1 and max(positive) / min(positive) > 20:
        ax.set_xscale("log")
    ax.set_xlabel("cost (core-seconds)")
    ax.set_ylabel("|error| (%)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return save(fig, path)
