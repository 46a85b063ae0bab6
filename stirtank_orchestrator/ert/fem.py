"""2-D electrical forward problem on a disc: linear triangles + complete electrode model.

Solves ∇·(σ∇u) = 0 in the plane with, on electrode l, u + z_l σ ∂u/∂n = U_l, ∫σ ∂u/∂n = I_l,
and no current elsewhere on the wall (the complete electrode model). The last electrode is
grounded (U = 0) to fix the constant. One sparse LU factorisation serves every drive pattern.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.spatial import Delaunay


@dataclass(frozen=True, eq=False)
class DiscMesh:
    radius: float
    nodes: np.ndarray  # (N, 2)
    tris: np.ndarray  # (M, 3)
    areas: np.ndarray  # (M,)
    grads: np.ndarray  # (M, 3, 2) gradients of the three hat functions
    electrode_edges: tuple[np.ndarray, ...]  # per electrode, (E_l, 2) boundary node pairs
    delaunay: Delaunay

    @property
    def n_electrodes(self) -> int:
        return len(self.electrode_edges)

    @property
    def centroids(self) -> np.ndarray:
        return self.nodes[self.tris].mean(axis=1)

    def find_element(self, xy: np.ndarray) -> np.ndarray:
        """Element index of each point, -1 outside the mesh."""
        return self.delaunay.find_simplex(np.asarray(xy, dtype=float))


def disc_mesh(
    radius: float,
    n_electrodes: int = 16,
    electrode_width: float = 0.0254,
    *,
    edges_per_electrode: int = 4,
    edges_per_gap: int = 4,
    n_layers: int = 20,
) -> DiscMesh:
    """Layered disc mesh whose boundary nodes fall exactly on the electrode ends.

    Electrode l (0-based) is centred at angle 2πl/n_electrodes; the width is an arc length.
    """
    if not radius > 0:
        raise ValueError(f"radius must be > 0 (got {radius})")
    pitch = 2 * math.pi * radius / n_electrodes
    if not 0 < electrode_width < pitch:
        raise ValueError(
            f"electrode_width must be in (0, {pitch:.4g}) m for {n_electrodes} electrodes "
            f"on radius {radius} m (got {electrode_width})"
        )
    half = 0.5 * electrode_width / radius
    step = 2 * math.pi / n_electrodes
    ang: list[float] = []
    elec_idx: list[list[int]] = []
    for el in range(n_electrodes):
        c = el * step
        start = len(ang)
        ang.extend(np.linspace(c - half, c + half, edges_per_electrode + 1).tolist())
        elec_idx.append(list(range(start, len(ang))))
        gap = np.linspace(c + half, c + step - half, edges_per_gap + 1)[1:-1]
        ang.extend(gap.tolist())
    ang_arr = np.asarray(ang)
    n_b = len(ang_arr)
    pts = [np.column_stack([radius * np.cos(ang_arr), radius * np.sin(ang_arr)])]
    for k in range(n_layers - 1, 0, -1):
        rk = radius * k / n_layers
        nk = max(6, int(round(n_b * k / n_layers)))
        th = (np.arange(nk) + 0.5 * (k % 2)) * 2 * math.pi / nk
        pts.append(np.column_stack([rk * np.cos(th), rk * np.sin(th)]))
    pts.append(np.zeros((1, 2)))
    nodes = np.vstack(pts)
    tri = Delaunay(nodes)
    tris = tri.simplices.astype(np.int64)
    p = nodes[tris]
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    det = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    areas = 0.5 * np.abs(det)
    keep = areas > 1e-14 * radius**2
    tris, p, det, areas = tris[keep], p[keep], det[keep], areas[keep]
    # hat-function gradients: rows of inv([x1-x0, x2-x0]^T) give ∇φ1, ∇φ2; ∇φ0 = -(∇φ1 + ∇φ2)
    g1 = np.column_stack([p[:, 2, 1] - p[:, 0, 1], -(p[:, 2, 0] - p[:, 0, 0])]) / det[:, None]
    g2 = np.column_stack([-(p[:, 1, 1] - p[:, 0, 1]), p[:, 1, 0] - p[:, 0, 0]]) / det[:, None]
    grads = np.stack([-(g1 + g2), g1, g2], axis=1)
    edges = tuple(
        np.column_stack([np.asarray(ix[:-1]), np.asarray(ix[1:])]).astype(np.int64)
        for ix in elec_idx
    )
    # boundary node indices are 0..n_b-1 in angle order, so electrode edges are consecutive
    return DiscMesh(radius, nodes, tris, areas, grads, edges, tri)


class CemSolver:
    """Complete-electrode forward solver for one conductivity distribution."""

    def __init__(self, mesh: DiscMesh, sigma: np.ndarray, contact_impedance: float) -> None:
        s = np.asarray(sigma, dtype=float)
        if s.shape != (mesh.tris.shape[0],):
            raise ValueError(f"sigma must have one value per element ({mesh.tris.shape[0]})")
        if not (np.isfinite(s).all() and (s > 0).all()):
            raise ValueError("element conductivities must be finite and > 0")
        if not contact_impedance > 0:
            raise ValueError(f"contact_impedance must be > 0 (got {contact_impedance})")
        self.mesh = mesh
        n = mesh.nodes.shape[0]
        L = mesh.n_electrodes
        ke = (s * mesh.areas)[:, None, None] * np.einsum("mik,mjk->mij", mesh.grads, mesh.grads)
        rows = np.repeat(mesh.tris, 3, axis=1).ravel()
        cols = np.tile(mesh.tris, (1, 3)).ravel()
        vals = ke.ravel()
        r_l, c_l, v_l = [rows], [cols], [vals]
        zinv = 1.0 / contact_impedance
        for el, ed in enumerate(mesh.electrode_edges):
            a, b = ed[:, 0], ed[:, 1]
            length = np.linalg.norm(mesh.nodes[a] - mesh.nodes[b], axis=1)
            # ∫φiφj ds on an edge: length/3 (i = j), length/6 (i ≠ j)
            for i, j, f in ((a, a, 1 / 3), (b, b, 1 / 3), (a, b, 1 / 6), (b, a, 1 / 6)):
                r_l.append(i)
                c_l.append(j)
                v_l.append(zinv * f * length)
            e = np.full(a.shape, n + el)
            for i in (a, b):  # C: -1/z ∫φi ds, both blocks
                r_l += [i, e]
                c_l += [e, i]
                v_l += [-zinv * 0.5 * length, -zinv * 0.5 * length]
            r_l.append(np.array([n + el]))
            c_l.append(np.array([n + el]))
            v_l.append(np.array([zinv * length.sum()]))
        size = n + L
        A = sp.coo_matrix(
            (np.concatenate(v_l), (np.concatenate(r_l), np.concatenate(c_l))), shape=(size, size)
        ).tocsc()
        self._n = n
        self._lu = spla.splu(A[:-1, :-1].tocsc())  # ground the last electrode

    def solve(self, currents: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """currents (L, K) electrode currents for K patterns -> (node potentials (N, K),
        electrode potentials (L, K))."""
        cur = np.asarray(currents, dtype=float)
        L = self.mesh.n_electrodes
        if cur.ndim != 2 or cur.shape[0] != L:
            raise ValueError(f"currents must have shape ({L}, K) (got {cur.shape})")
        rhs = np.zeros((self._n + L - 1, cur.shape[1]))
        rhs[self._n :] = cur[:-1]
        x = self._lu.solve(rhs)
        u = x[: self._n]
        U = np.vstack([x[self._n :], np.zeros((1, cur.shape[1]))])
        return u, U
