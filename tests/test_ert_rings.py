"""Ring × slab concentrations X[P, R] from particles, against geometry worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stirtank_orchestrator.ert import (
    ErtLayout,
    ring_concentrations,
    ring_concentrations_from_field,
    ring_particle_volumes,
    true_solid_fraction,
)
from stirtank_orchestrator.ert.rings import slab_particle_volumes
from stirtank_orchestrator.indexes import mixing_indexes, time_averaged_indexes

LAYOUT = ErtLayout.default()
D = 0.002
V_P = math.pi * D**3 / 6
ROUND_OFF = 1e-12  # relative: sums of ~1e4 terms in float64
N_THESIS = 62_904


def uniform_in_liquid(n: int, seed: int) -> np.ndarray:
    """Centres uniform over the whole liquid cylinder (so E[X] = X_t exactly)."""
    rng = np.random.default_rng(seed)
    r = LAYOUT.tank_radius * np.sqrt(rng.random(n))
    th = 2 * np.pi * rng.random(n)
    z = LAYOUT.liquid_height * rng.random(n)
    return np.column_stack([r * np.cos(th), r * np.sin(th), z])


def test_rows_are_numbered_from_the_top():
    # one bead at the centre of the lowest plane (z = 0.045) lands in the last row, ring 1
    X = ring_concentrations([[0.0, 0.0, 0.045]], D, LAYOUT)
    assert X.shape == (4, 6)
    assert np.flatnonzero(X.ravel()).tolist() == [3 * 6 + 0]
    ring1 = math.pi * (LAYOUT.tank_radius / 6) ** 2 * LAYOUT.slab_thickness
    assert X[3, 0] == pytest.approx(V_P / ring1, rel=ROUND_OFF)


def test_bead_centred_on_a_slab_face_counts_half():
    z_face = 0.180 + 0.5 * LAYOUT.slab_thickness  # top face of Plane 1
    vol = ring_particle_volumes([[0.05, 0.0, z_face]], D, LAYOUT)
    assert vol.sum() == pytest.approx(0.5 * V_P, rel=ROUND_OFF)


def test_spherical_cap_volume_is_exact():
    # centre 0.4 mm above the top face of Plane 1: inside part is a cap of height 0.6 mm
    a, h = 0.5 * D, 0.0006
    z = 0.180 + 0.5 * LAYOUT.slab_thickness + (a - h)
    vol = ring_particle_volumes([[0.0, 0.03, z]], D, LAYOUT).sum()
    assert vol == pytest.approx(math.pi * h * h * (3 * a - h) / 3, rel=ROUND_OFF)


def test_uniform_particles_give_si_within_2pct_of_one_and_di_near_one():
    frames = np.stack([uniform_in_liquid(N_THESIS, seed) for seed in range(8)])
    xt = true_solid_fraction(D, LAYOUT, n=N_THESIS)
    X = np.stack([ring_concentrations(p, D, LAYOUT) for p in frames])
    avg = time_averaged_indexes(X, xt)
    assert avg["mean_of_indexes"]["SI"] == pytest.approx(1.0, abs=0.02)
    # per-cell Poisson noise: ring 1 of one slab holds ~177 beads -> RSD ~ 7 % per frame
    assert avg["mean_of_indexes"]["DI"] > 0.93
    assert avg["index_of_mean"]["DI"] > 0.97


def test_all_particles_below_lowest_slab_give_si_zero():
    pos = uniform_in_liquid(5000, 3)
    z_max = 0.045 - 0.5 * LAYOUT.slab_thickness - 0.5 * D
    pos[:, 2] = pos[:, 2] * (z_max / LAYOUT.liquid_height)
    m = mixing_indexes(ring_concentrations(pos, D, LAYOUT), true_solid_fraction(D, n=5000))
    assert m["SI"] == 0.0
    assert math.isnan(m["DI"])


def test_outer_ring_only_gives_di_from_definition():
    # same bead set in the outer ring of every slab -> X = c in ring 6, 0 elsewhere:
    # mean c/6, Σ dev² = 20 (c/6)² + 4 (5c/6)² = (120/36) c², RSD = 6 sqrt(120 / (36 · 23))
    th = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    beads = []
    for z in LAYOUT.plane_heights:
        for dz in (-0.008, 0.0, 0.008):
            beads.append(np.column_stack([0.115 * np.cos(th), 0.115 * np.sin(th), z + dz + 0 * th]))
    pos = np.vstack(beads)
    X = ring_concentrations(pos, D, LAYOUT, radial="exact")
    assert np.all(X[:, :5] == 0) and np.allclose(X[:, 5], X[0, 5], rtol=ROUND_OFF)
    m = mixing_indexes(X, true_solid_fraction(D, n=len(pos)))
    assert m["DI"] == pytest.approx(1 - 6 * math.sqrt(120 / (36 * 23)), rel=1e-12)
    ring6 = LAYOUT.ring_areas[5] * LAYOUT.slab_thickness
    assert X[0, 5] == pytest.approx(150 * V_P / ring6, rel=ROUND_OFF)


@pytest.mark.parametrize("radial", ["centre", "exact"])
@pytest.mark.parametrize("spacing", ["equal-width", "equal-area"])
def test_ring_volumes_of_a_slab_sum_to_the_slab_volume(radial, spacing):
    layout = ErtLayout(ring_spacing=spacing)
    rng = np.random.default_rng(7)
    pos = uniform_in_liquid(20_000, 11)
    d = rng.uniform(0.002, 0.006, len(pos))  # big beads: many straddle ring edges
    pos[:, :2] *= ((layout.tank_radius - 0.5 * d) / layout.tank_radius)[:, None]
    vol = ring_particle_volumes(pos, d, layout, radial=radial)
    np.testing.assert_allclose(vol.sum(axis=1), slab_particle_volumes(pos, d, layout),
                               rtol=ROUND_OFF)


def test_exact_split_of_straddling_bead_matches_lens_geometry():
    # bead centred exactly on the ring 1/2 edge: by symmetry about half in each ring, a bit
    # more outside (the outer side of the circle is convex away from the bead)
    edge = LAYOUT.ring_edges[1]
    vol = ring_particle_volumes([[edge, 0.0, 0.135]], 0.01, LAYOUT, radial="exact")
    inner, outer = vol[1, 0], vol[1, 1]
    assert inner + outer == pytest.approx(math.pi * 0.01**3 / 6, rel=ROUND_OFF)
    assert 0.40 < inner / (inner + outer) < 0.5


def test_equal_area_rings_have_equal_areas():
    areas = ErtLayout(ring_spacing="equal-area").ring_areas
    np.testing.assert_allclose(areas, areas[0], rtol=1e-12)


def test_void_fraction_field_gives_solid_fraction_by_ring():
    # a cell cloud on a fine grid with ε = 1 - 0.01·(ring index + 1)
    g = np.linspace(-0.125, 0.125, 101)
    zs = np.linspace(0.001, 0.25, 200)
    xx, yy, zz = np.meshgrid(g, g, zs, indexing="ij")
    c = np.column_stack([xx.ravel(), yy.ravel(), zz.ravel()])
    r = np.hypot(c[:, 0], c[:, 1])
    ring = np.searchsorted(LAYOUT.ring_edges[1:-1], r, side="right")
    eps = 1 - 0.01 * (ring + 1)
    X = ring_concentrations_from_field(c, np.ones(len(c)), eps, LAYOUT)
    np.testing.assert_allclose(X, np.tile(0.01 * np.arange(1, 7), (4, 1)), rtol=1e-12)


def test_true_fraction_of_thesis_beads_is_about_2_pct():
    xt = true_solid_fraction(D, LAYOUT, n=N_THESIS)
    assert xt == pytest.approx(N_THESIS * V_P / (math.pi * 0.1255**2 * 0.251), rel=1e-12)
    assert 0.0212 < xt < 0.0213  # thesis quotes 2.16 vol% (internals not subtracted here)


# bad input ---------------------------------------------------------------------------------
def test_empty_frame_is_an_error():
    with pytest.raises(ValueError, match="empty frame"):
        ring_concentrations(np.zeros((0, 3)), D, LAYOUT)


def test_nan_positions_name_the_count_and_index():
    pos = uniform_in_liquid(100, 1)
    pos[[5, 9], 1] = np.nan
    with pytest.raises(ValueError, match=r"2 particle\(s\) with NaN.*index 5"):
        ring_concentrations(pos, D, LAYOUT)


def test_particles_outside_tank_name_count_and_worst_offender():
    pos = uniform_in_liquid(100, 1)
    pos[3] = [0.2, 0.0, 0.1]
    pos[4] = [0.0, 0.0, -0.01]
    with pytest.raises(ValueError, match=r"2 particle\(s\) outside the tank.*index 3"):
        ring_concentrations(pos, D, LAYOUT)


def test_bad_shapes_and_diameters_are_errors():
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        ring_concentrations(np.zeros((4, 2)), D, LAYOUT)
    with pytest.raises(ValueError, match="diameters"):
        ring_concentrations(np.zeros((4, 3)) + 0.1, [D, D], LAYOUT)
    with pytest.raises(ValueError, match="diameters"):
        ring_concentrations(np.zeros((2, 3)) + 0.1, [D, -D], LAYOUT)


def test_void_fraction_outside_unit_interval_is_an_error():
    with pytest.raises(ValueError, match="voidfraction"):
        ring_concentrations_from_field(np.zeros((2, 3)), np.ones(2), np.array([0.5, 1.5]))


def test_exact_split_agrees_with_monte_carlo_sampling_of_the_sphere():
    # a 10 mm bead across the ring 2/3 edge and the top face of Plane 2 (z = 0.135 + 0.0127)
    centre = np.array([LAYOUT.ring_edges[2] + 0.002, 0.001, 0.135 + 0.0127 - 0.002])
    a = 0.005
    vol = ring_particle_volumes([centre], 2 * a, LAYOUT, radial="exact")[1]
    rng = np.random.default_rng(5)
    p = rng.uniform(-a, a, (2_000_000, 3))
    p = p[(p**2).sum(axis=1) <= a * a] + centre
    p = p[p[:, 2] <= 0.135 + 0.0127]
    ring = np.searchsorted(LAYOUT.ring_edges[1:-1], np.hypot(p[:, 0], p[:, 1]), side="right")
    mc = np.bincount(ring, minlength=6) / len(p)
    np.testing.assert_allclose(vol / vol.sum(), mc, atol=2e-3)  # MC noise ~ 5e-4


def test_exact_split_refuses_beads_wider_than_a_ring():
    with pytest.raises(ValueError, match="narrowest ring width"):
        ring_concentrations([[0.05, 0, 0.135]], 0.03, LAYOUT, radial="exact")
