"""A virtual ERT instrument: simulate what the thesis's 16-electrode P2000-style system would
have imaged, so simulation and experiment are compared at the same (poor) resolution.

Per plane: solid fraction per FEM element from the particles in the slab → conductivity by
the inverse of Maxwell's Eq. 28 → adjacent drive / adjacent measure voltages from the 2-D
complete-electrode forward solve (``fem``) → linear back-projection (Eqs. 26-27) onto the
20 × 20 pixel grid → volume fraction by Eq. 28 → Fig. 6 zones → the usual indexes.

Back-projection (Eq. 27 made dimensionally explicit): with the reference (liquid-only)
potentials u_d, u_m of drive pair d and measure pair m, the pixel sensitivity (Eq. 26) is
S_{dm,k} = ∫_k ∇u_d·∇u_m dA. Eq. 27 is read as

    ln(σ_k/σ_liq) = -Σ_dm S_{dm,k} ln(V_dm/V_ref,dm) / Σ_dm S_{dm,k}

(S oriented by the sign of V_ref). A uniformly scaled conductivity, which scales every
ln(V/V_ref) alike, is reproduced exactly; weighting by S/V_ref instead (the linearised
Jacobian) was tried and pulls inclusions to the wall, so the thesis's plain S is kept.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stirtank_orchestrator.ert.fem import CemSolver, DiscMesh, disc_mesh
from stirtank_orchestrator.ert.layout import DEFAULT_TANK_RADIUS, ErtLayout
from stirtank_orchestrator.ert.maxwell import (
    conductivity_from_fraction,
    fraction_from_conductivity,
)
from stirtank_orchestrator.ert.rings import _cap_below, validate_particles
from stirtank_orchestrator.ert.tomogram import (
    N_PIXELS,
    PixelGrid,
    pixel_grid,
    zone_concentrations,
    zone_of_pixels,
)

#: Tap-water-like conductivity (S/m); the images depend only on ratios to it.
DEFAULT_SIGMA_LIQUID = 0.05
#: Largest solid fraction mapped to a conductivity (random close packing); keeps σ > 0.
MAX_FRACTION = 0.64


@dataclass(frozen=True)
class ErtInstrument:
    """Hardware description; defaults are the thesis's (§3.2): 16 electrodes, 1-inch wide."""

    n_electrodes: int = 16
    electrode_width: float = 0.0254
    sigma_liquid: float = DEFAULT_SIGMA_LIQUID
    # nearly ideal electrodes: z_c σ_liq / w = 2e-5; a uniform field images uniform to 1e-4
    contact_impedance: float = 1e-5
    n_pixels: int = N_PIXELS
    mesh_layers: int = 20

    @classmethod
    def for_radius(cls, radius: float) -> ErtInstrument:
        """The thesis's instrument on a tank of ``radius``: its 1-inch electrodes cover
        half of the thesis tank's wall, and on a smaller tank (a test scene, a scaled
        tank) they would overlap, so there they shrink to keep that share of the wall."""
        thesis = cls()
        return cls(electrode_width=thesis.electrode_width * min(1.0, radius /
                                                                 DEFAULT_TANK_RADIUS))


def adjacent_protocol(n_electrodes: int) -> tuple[np.ndarray, np.ndarray]:
    """(drive, measure) pair indices: drive pair d = (d, d+1); measure pair m = (m, m+1) for
    every m whose pair shares no electrode with the drive pair: n(n-3) measurements."""
    n = n_electrodes
    d_list, m_list = [], []
    for d in range(n):
        busy = {d, (d + 1) % n}
        for m in range(n):
            if {m, (m + 1) % n} & busy:
                continue
            d_list.append(d)
            m_list.append(m)
    return np.asarray(d_list), np.asarray(m_list)


class VirtualErt:
    """One instrument on one tank cross-section; reused for every plane and frame."""

    def __init__(self, layout: ErtLayout | None = None, instrument: ErtInstrument | None = None):
        self.layout = layout or ErtLayout.default()
        self.instrument = inst = instrument or ErtInstrument.for_radius(
            self.layout.tank_radius)
        R = self.layout.tank_radius
        self.mesh: DiscMesh = disc_mesh(
            R, inst.n_electrodes, inst.electrode_width, n_layers=inst.mesh_layers
        )
        self.grid: PixelGrid = pixel_grid(R, inst.n_pixels)
        self.zones = zone_of_pixels(self.grid, self.layout)
        self.drive, self.meas = adjacent_protocol(inst.n_electrodes)
        L = inst.n_electrodes
        self._patterns = np.zeros((L, L))
        for d in range(L):
            self._patterns[d, d] = 1.0
            self._patterns[(d + 1) % L, d] = -1.0
        self._pix = self._element_to_pixel()
        n_el = self.mesh.tris.shape[0]
        self.v_ref = self.measure(np.full(n_el, inst.sigma_liquid))
        u, _ = self._solve(np.full(n_el, inst.sigma_liquid))
        g = np.einsum("mij,mik->mkj", self.mesh.grads, u[self.mesh.tris])  # (M, L, 2)
        s_el = (
            g[:, self.drive, 0] * g[:, self.meas, 0] + g[:, self.drive, 1] * g[:, self.meas, 1]
        ) * self.mesh.areas[:, None]  # (M, n_meas): S per element
        s_pix = self._pix @ s_el  # (K, n_meas)
        self.sensitivity = s_pix.T  # Eq. 26, (n_meas, K)
        # Eq. 27 weights: S itself, oriented so that every weight sum is positive
        W = self.sensitivity * np.sign(self.v_ref)[:, None]
        self._W = W
        self._Wsum = W.sum(axis=0)
        if (self._Wsum <= 0).any():
            raise RuntimeError("non-positive back-projection weight; refine the mesh")

    # geometry helpers -------------------------------------------------------------------
    def _element_to_pixel(self, n_sub: int = 6) -> np.ndarray:
        """(K, M) share of each element's area in each inside pixel (sub-sampled triangles)."""
        i, j = np.meshgrid(np.arange(n_sub), np.arange(n_sub), indexing="ij")
        m = (i + j) < n_sub
        b1 = (i[m] + 1 / 3) / n_sub
        b2 = (j[m] + 1 / 3) / n_sub
        # points of a regular sub-triangulation (upward sub-triangles' centroids)
        b0 = 1 - b1 - b2
        p = self.mesh.nodes[self.mesh.tris]
        xy = (
            b0[None, :, None] * p[:, None, 0]
            + b1[None, :, None] * p[:, None, 1]
            + b2[None, :, None] * p[:, None, 2]
        )
        k = self.grid.index_of(xy[..., 0], xy[..., 1])  # (M, S)
        n_el = p.shape[0]
        w = 1.0 / b0.size
        out = np.zeros((self.grid.n_inside, n_el))
        el = np.broadcast_to(np.arange(n_el)[:, None], k.shape)
        ok = k >= 0
        np.add.at(out, (k[ok], el[ok]), w)
        return out

    def _solve(self, sigma: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        solver = CemSolver(self.mesh, sigma, self.instrument.contact_impedance)
        return solver.solve(self._patterns)

    # forward / inverse --------------------------------------------------------------------
    def measure(self, sigma: np.ndarray) -> np.ndarray:
        """Adjacent-protocol voltages (n(n-3),) for element conductivities ``sigma``."""
        _, U = self._solve(sigma)
        L = self.instrument.n_electrodes
        return U[self.meas, self.drive] - U[(self.meas + 1) % L, self.drive]

    def reconstruct_log_conductivity(self, voltages: np.ndarray) -> np.ndarray:
        """Eq. 27: per inside pixel, ln(σ/σ_liq) by linear back-projection."""
        v = np.asarray(voltages, dtype=float)
        ratio = v / self.v_ref
        if (ratio <= 0).any():
            raise ValueError("measured voltages changed sign against the reference")
        return -(np.log(ratio) @ self._W) / self._Wsum

    def reconstruct(self, voltages: np.ndarray) -> np.ndarray:
        """Pixel solid fractions (K,) from voltages (back-projection, then Eq. 28)."""
        sig = self.instrument.sigma_liquid * np.exp(self.reconstruct_log_conductivity(voltages))
        return fraction_from_conductivity(sig, self.instrument.sigma_liquid)

    def image_fractions(self, element_fraction: np.ndarray) -> np.ndarray:
        """Simulated tomogram (K,) of an element-wise solid-fraction map."""
        x = np.clip(np.asarray(element_fraction, dtype=float), 0.0, MAX_FRACTION)
        sigma = conductivity_from_fraction(x, self.instrument.sigma_liquid)
        return self.reconstruct(self.measure(sigma))

    def element_fractions(
        self, positions: np.ndarray, diameters: np.ndarray | float, plane: int
    ) -> np.ndarray:
        """Solid fraction per FEM element in slab ``plane`` (0 = Plane 1): exact slab cut,
        each particle's slab volume given to the element holding its centre."""
        pos, d = validate_particles(positions, diameters, self.layout)
        z0, z1 = self.layout.slab_bounds[plane]
        a = 0.5 * d
        vol = _cap_below(z1 - pos[:, 2], a) - _cap_below(z0 - pos[:, 2], a)
        sel = np.flatnonzero(vol > 0)
        n_el = self.mesh.tris.shape[0]
        if sel.size == 0:
            return np.zeros(n_el)
        xy = pos[sel, :2]
        r = np.hypot(xy[:, 0], xy[:, 1])
        lim = self.layout.tank_radius * (1 - 1e-9)
        xy = np.where((r > lim)[:, None], xy * (lim / np.maximum(r, lim))[:, None], xy)
        el = self.mesh.find_element(xy)
        el = np.where(el < 0, self.mesh.find_element(xy * (1 - 1e-3)), el)
        v = np.bincount(el[el >= 0], weights=vol[sel][el >= 0], minlength=n_el)
        return v / (self.mesh.areas * self.layout.slab_thickness)

    def tomograms(self, positions: np.ndarray, diameters: np.ndarray | float) -> np.ndarray:
        """(P, K) simulated tomograms of one particle frame, Plane 1 first."""
        return np.stack(
            [
                self.image_fractions(self.element_fractions(positions, diameters, p))
                for p in range(self.layout.n_planes)
            ]
        )

    def zone_concentrations(self, XK: np.ndarray) -> np.ndarray:
        """(..., K) tomogram pixels -> (..., R) zone concentrations (Fig. 6)."""
        return zone_concentrations(XK, self.zones, self.layout.n_rings)
