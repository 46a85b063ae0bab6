"""Virtual ERT: Maxwell, FEM forward solve, back-projection, zones."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stirtank_orchestrator.ert import ErtLayout, conductivity_from_fraction
from stirtank_orchestrator.ert.fem import CemSolver, disc_mesh
from stirtank_orchestrator.ert.maxwell import fraction_from_conductivity
from stirtank_orchestrator.ert.tomogram import pixel_grid, zone_of_pixels
from stirtank_orchestrator.ert.virtual_ert import VirtualErt, adjacent_protocol

PIXEL = 0.251 / 20
#: LBP blurs by about a pixel; an inclusion's centroid must fall within 1.2 pixels.
LOCATE_TOL = 1.2 * PIXEL


@pytest.fixture(scope="module")
def vert() -> VirtualErt:
    return VirtualErt(ErtLayout.default())


def inclusion_sigma(v: VirtualErt, x0: float, y0: float, radius: float) -> np.ndarray:
    c = v.mesh.centroids
    sig = np.full(len(c), v.instrument.sigma_liquid)
    sig[np.hypot(c[:, 0] - x0, c[:, 1] - y0) < radius] = 1e-6 * v.instrument.sigma_liquid
    return sig


def test_maxwell_round_trip():
    x = np.linspace(0, 1, 101)
    np.testing.assert_allclose(fraction_from_conductivity(conductivity_from_fraction(x, 0.05),
                                                          0.05), x, atol=1e-14)
    # Eq. 28 limits: liquid only -> 0; non-conducting -> 1
    assert fraction_from_conductivity(0.05, 0.05) == 0.0
    assert fraction_from_conductivity(0.0, 0.05) == 1.0


def test_maxwell_rejects_fractions_outside_unit_interval():
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        conductivity_from_fraction(np.array([0.1, 1.2]), 0.05)


def test_grid_has_316_pixel_centres_inside_the_circle():
    g = pixel_grid(0.1255, 20)
    assert g.n_inside == 316
    img = g.to_image(np.arange(316.0))
    np.testing.assert_array_equal(g.from_image(img), np.arange(316.0))


def test_zone_scheme_covers_every_ring_and_is_symmetric():
    g = pixel_grid(0.1255, 20)
    z = zone_of_pixels(g, ErtLayout.default())
    counts = np.bincount(z, minlength=6)
    assert counts.sum() == 316 and (counts > 0).all()
    assert (counts % 4 == 0).all()  # 4-fold symmetric grid


def test_adjacent_protocol_has_16_times_13_measurements():
    d, m = adjacent_protocol(16)
    assert len(d) == 208
    for di, mi in zip(d, m, strict=True):
        assert not ({di, (di + 1) % 16} & {mi, (mi + 1) % 16})


def test_fem_conserves_current_and_obeys_reciprocity():
    mesh = disc_mesh(0.1255)
    s = CemSolver(mesh, np.full(len(mesh.tris), 0.05), 1e-5)
    cur = np.zeros((16, 2))
    cur[0, 0], cur[1, 0] = 1, -1  # drive 0 -> 1
    cur[5, 1], cur[6, 1] = 1, -1  # drive 5 -> 6
    _, U = s.solve(cur)
    # transfer impedance: voltage at pair (5, 6) driven by (0, 1) equals the converse
    assert U[5, 0] - U[6, 0] == pytest.approx(U[0, 1] - U[1, 1], rel=1e-9)


def test_fem_potential_halves_when_conductivity_doubles():
    mesh = disc_mesh(0.1255)
    cur = np.zeros((16, 1))
    cur[0, 0], cur[8, 0] = 1, -1
    _, u1 = CemSolver(mesh, np.full(len(mesh.tris), 0.05), 1e-9).solve(cur)
    _, u2 = CemSolver(mesh, np.full(len(mesh.tris), 0.10), 1e-9).solve(cur)
    # exact but for the (tiny, fixed) contact impedance, which does not scale with σ
    np.testing.assert_allclose(u2[2:8], 0.5 * u1[2:8], rtol=1e-5)


def test_uniform_field_returns_uniform_image(vert):
    x = vert.image_fractions(np.full(len(vert.mesh.tris), 0.0216))
    assert x.shape == (316,)
    np.testing.assert_allclose(x, 0.0216, rtol=1e-3)


@pytest.mark.parametrize("r0, angle_deg", [(0.0, 0.0), (0.03, 200.0), (0.06, 100.0)])
def test_back_projection_locates_non_conductive_inclusion(vert, r0, angle_deg):
    x0, y0 = r0 * math.cos(math.radians(angle_deg)), r0 * math.sin(math.radians(angle_deg))
    X = vert.reconstruct(vert.measure(inclusion_sigma(vert, x0, y0, 0.02)))
    hot = X > 0.5 * X.max()
    cen = (vert.grid.centres[hot] * X[hot, None]).sum(axis=0) / X[hot].sum()
    assert math.hypot(cen[0] - x0, cen[1] - y0) < LOCATE_TOL
    # off-centre: the mirror image across the axis stays much lower (LBP blurs ~ 0.05 m)
    far = np.hypot(vert.grid.centres[:, 0] + x0, vert.grid.centres[:, 1] + y0) < 0.02
    if r0 >= 0.05:
        assert X[far].mean() < 0.2 * X[hot].mean()


def test_particles_in_outer_ring_show_up_in_outer_zone(vert):
    th = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    pos = np.vstack([np.column_stack([r * np.cos(th), r * np.sin(th), 0.135 + 0 * th])
                     for r in (0.108, 0.113, 0.118)])
    tomo = vert.tomograms(pos, 0.002)
    zones = vert.zone_concentrations(tomo)
    assert tomo.shape == (4, 316) and zones.shape == (4, 6)
    assert np.argmax(zones[1]) == 5  # Plane 2 (z = 0.135), outermost zone
    assert abs(tomo[0]).max() < 1e-9  # Plane 1 saw nothing


def test_a_small_tank_gets_the_thesis_instrument_shrunk_to_fit():
    """The thesis's 16 one-inch electrodes cover half the thesis tank's wall; on a 25 mm
    radius (the settling scene) they would overlap (pitch 9.8 mm), so they shrink to the
    same share, and a uniform field still images uniform. The thesis tank keeps 1 inch."""
    from stirtank_orchestrator.ert.layout import DEFAULT_TANK_RADIUS
    from stirtank_orchestrator.ert.virtual_ert import ErtInstrument

    assert ErtInstrument.for_radius(DEFAULT_TANK_RADIUS) == ErtInstrument()
    assert ErtInstrument.for_radius(0.5).electrode_width == 0.0254
    small = ErtLayout(tank_radius=0.025, liquid_height=0.05, plane_heights=(0.015, 0.035),
                      slab_thickness=0.01)
    v = VirtualErt(small)
    share = 16 * v.instrument.electrode_width / (2 * math.pi * 0.025)
    assert share == pytest.approx(16 * 0.0254 / (2 * math.pi * DEFAULT_TANK_RADIUS))
    x = v.image_fractions(np.full(len(v.mesh.tris), 0.0216))
    np.testing.assert_allclose(x, 0.0216, rtol=1e-3)
