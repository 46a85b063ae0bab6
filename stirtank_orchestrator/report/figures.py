"""Matplotlib figures of one run (Agg, no pyplot state): each function writes one PNG.

Figures follow the thesis: SI/DI against time with the steady window (§5.1), ring
concentrations per plane scaled by X_t (Fig. 14b), indexes with their frame scatter (Fig. 7
error bars), virtual-ERT tomograms beside the ideal ring picture (Fig. 14a).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from stirtank_orchestrator.indexes import INDEX_NAMES

DPI = 100


def save(fig: Figure, path: Path) -> Path:
    fig.savefig(path, dpi=DPI, bbox_inches="tight", format="png")
    return path


def timeseries(results: Mapping[str, Any], path: Path,
               experiment: Mapping[str, float] | None = None) -> Path:
    """SI and DI per frame, steady window shaded, experiment as dashed lines."""
    fr, ss = results["frames"], results["steady_state"]
    t = np.asarray(fr["time"], dtype=float)
    fig = Figure(figsize=(7, 3.6))
    ax = fig.add_subplot()
    for key, colour in (("SI", "tab:blue"), ("DI", "tab:orange")):
        ax.plot(t, fr["indexes"][key], "o-", ms=3, color=colour, label=key)
        if experiment and key in experiment:
            ax.axhline(experiment[key], ls="--", color=colour, lw=1,
                       label=f"{key} experiment {experiment[key]:g}")
    label = "steady window" if ss["steady"] else "last window (not steady)"
    ax.axvspan(ss["t_start"], ss["t_end"], color="0.85", label=label, zorder=0)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("index")
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    return save(fig, path)


def rings(results: Mapping[str, Any], path: Path, experiment_rings: np.ndarray | None = None
          ) -> Path:
    """X_{R,P}/X_t per ring, one panel per plane (Plane 1 = top), Fig. 14b style."""
    xt = float(results["X_t"]["value"])
    xm = np.asarray(results["average"]["X_mean"], dtype=float) / xt  # (P, R), Plane 1 first
    n_p, n_r = xm.shape
    ring_no = np.arange(1, n_r + 1)
    heights = sorted(np.asarray(results["layout"]["planes"], dtype=float).tolist(),
                     reverse=True)  # Plane 1 is the highest
    fig = Figure(figsize=(7, 1.9 * n_p))
    for p in range(n_p):
        ax = fig.add_subplot(n_p, 1, p + 1)
        ax.plot(ring_no, xm[p], "o-", label="simulation")
        if experiment_rings is not None:
            ax.plot(ring_no, experiment_rings[p] / xt, "s--", color="k", label="experiment")
        ax.axhline(1.0, color="0.6", lw=0.8)
        at = f"\nz = {1000 * heights[p]:.0f} mm" if len(heights) == n_p else ""
        ax.set_ylabel(f"Plane {p + 1}{at}\nX/X_t")
        ax.grid(alpha=0.3)
        if p == 0:
            ax.legend(fontsize=8)
    ax.set_xlabel("ring (1 = centre)")
    return save(fig, path)


def index_scatter(results: Mapping[str, Any], path: Path) -> Path:
    """Every index: per-frame values in the steady window, their mean and ± 1 std."""
    ss, avg = results["steady_state"], results["average"]
    win = slice(int(ss["start"]), int(ss["stop"]))
    fig = Figure(figsize=(7, 3.4))
    ax = fig.add_subplot()
    rng = np.random.default_rng(0)  # fixed jitter: the same picture every time
    for i, key in enumerate(INDEX_NAMES):
        vals = np.asarray(results["frames"]["indexes"][key], dtype=float)[win]
        ax.plot(i + 0.15 * rng.uniform(-1, 1, vals.size), vals, ".", color="0.55", ms=4)
        ax.errorbar(i, avg["mean_of_indexes"][key], yerr=avg["std_of_indexes"][key], fmt="o",
                    color="tab:red", capsize=5)
    ax.set_xticks(range(len(INDEX_NAMES)), list(INDEX_NAMES))
    ax.set_ylabel("index (frames in the window; mean ± std)")
    ax.grid(alpha=0.3, axis="y")
    return save(fig, path)


def ert_images(ideal: np.ndarray, virtual: np.ndarray, xt: float, path: Path) -> Path:
    """Rows: planes; left: ideal ring concentrations, right: virtual-ERT tomogram (X/X_t)."""
    n_p = ideal.shape[0]
    # back-projection rings at the electrodes; a 95th percentile keeps the bulk readable
    vmax = float(max(np.nanmax(ideal), np.nanpercentile(virtual, 95)) / xt) or 1.0
    fig = Figure(figsize=(5, 2.3 * n_p))
    for p in range(n_p):
        for j, (img, title) in enumerate(((ideal[p], "ideal rings"), (virtual[p], "virtual ERT"))):
            ax = fig.add_subplot(n_p, 2, 2 * p + j + 1)
            im = ax.imshow(img / xt, vmin=0, vmax=vmax, cmap="viridis")
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(f"Plane {p + 1}: {title}", fontsize=9)
    fig.colorbar(im, ax=fig.axes, shrink=0.6, label="X / X_t")
    return save(fig, path)
