"""Throughput of ring concentrations, in particle-frames per second (target ≥ 1e7)."""

from __future__ import annotations

import time

import numpy as np

from stirtank_orchestrator.ert.layout import ErtLayout
from stirtank_orchestrator.ert.rings import ring_concentrations

THESIS_PARTICLES = 62_904


def synthetic_frames(
    n_particles: int = THESIS_PARTICLES, n_frames: int = 20, seed: int = 0,
    layout: ErtLayout | None = None, diameter: float = 0.002,
) -> np.ndarray:
    """(F, N, 3) particle centres uniform in the liquid, one radius clear of the walls."""
    layout = layout or ErtLayout.default()
    rng = np.random.default_rng(seed)
    a = 0.5 * diameter
    rmax, h = layout.tank_radius - a, layout.liquid_height
    r = rmax * np.sqrt(rng.random((n_frames, n_particles)))
    th = 2 * np.pi * rng.random((n_frames, n_particles))
    z = a + (h - 2 * a) * rng.random((n_frames, n_particles))
    return np.stack([r * np.cos(th), r * np.sin(th), z], axis=-1)


def ring_concentration_throughput(
    n_particles: int = THESIS_PARTICLES, n_frames: int = 20, radial: str = "centre",
    repeats: int = 3, seed: int = 0,
) -> float:
    """Best-of-``repeats`` particle-frames/s of ``ring_concentrations`` (validation included)."""
    layout = ErtLayout.default()
    frames = synthetic_frames(n_particles, n_frames, seed, layout)
    d = np.full(n_particles, 0.002)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for pos in frames:
            ring_concentrations(pos, d, layout, radial=radial)  # type: ignore[arg-type]
        best = min(best, time.perf_counter() - t0)
    return n_particles * n_frames / best


def main() -> None:  # pragma: no cover - wired into `make bench`
    for radial in ("centre", "exact"):
        rate = ring_concentration_throughput(radial=radial)
        print(f"ring_concentrations[{radial}]: {rate:.3e} particle-frames/s "
              f"({THESIS_PARTICLES} particles)")


if __name__ == "__main__":  # pragma: no cover
    main()
