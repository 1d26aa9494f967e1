"""The Taylor-Hood P2/P1 triangle and P2 edge: shape functions, quadrature rules and the affine element map.

Reference triangle (0, 0), (1, 0), (0, 1); P2 node order: vertices 0, 1, 2, then the mid-edge nodes of
(01), (12), (20); the P1 pressure lives on the vertices.  The mesh's triangles are straight-sided, so the
map x(xi) = x0 + J xi is affine: one Jacobian J and one det J per element, and the physical gradients of the
shape functions are dN/dx = dN/dxi J^-1 (:class:`AffineMap`).  Used by the assembly, the post-processing and
the Eshelby domain integral alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["TRI_QUAD", "LINE_QUAD", "p2_shape", "p1_shape", "line_p2_shape", "AffineMap", "affine_map"]


def _dunavant5():
    """7-point rule on the reference triangle, exact to degree 5 (weights sum to 1/2)."""
    s15 = math.sqrt(15.0)
    a1, a2 = (6.0 - s15) / 21.0, (6.0 + s15) / 21.0
    w1, w2 = (155.0 - s15) / 1200.0, (155.0 + s15) / 1200.0
    pts = [(1 / 3, 1 / 3)]
    wts = [9.0 / 40.0]
    for a, w in ((a1, w1), (a2, w2)):
        b = 1.0 - 2.0 * a
        pts += [(a, a), (b, a), (a, b)]
        wts += [w, w, w]
    return np.array(pts), 0.5 * np.array(wts)


TRI_QUAD = _dunavant5()
"""(points (7, 2), weights (7,)) on the reference triangle (0,0), (1,0), (0,1), degree 5."""

_gl_x, _gl_w = np.polynomial.legendre.leggauss(6)
LINE_QUAD = (_gl_x, _gl_w)
"""6-point Gauss-Legendre on [-1, 1] (degree 11) for the P2 surface edges."""


def p2_shape(xi):
    """P2 shape functions and reference gradients at points ``xi`` (nq, 2).

    Node order: vertices 0, 1, 2 then mid-edges (01), (12), (20).  Returns N (nq, 6), dN (nq, 6, 2).
    """
    x, y = xi[:, 0], xi[:, 1]
    l1, l2, l3 = 1.0 - x - y, x, y
    N = np.stack([l1 * (2 * l1 - 1), l2 * (2 * l2 - 1), l3 * (2 * l3 - 1), 4 * l1 * l2, 4 * l2 * l3,
                  4 * l3 * l1], axis=1)
    # d/dx, d/dy of l1, l2, l3: (-1,-1), (1,0), (0,1)
    dl = np.array([[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]])
    L = np.stack([l1, l2, l3], axis=1)
    dN = np.empty((len(xi), 6, 2))
    for i in range(3):
        dN[:, i, :] = (4 * L[:, i] - 1)[:, None] * dl[i]
    for k, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
        dN[:, 3 + k, :] = 4 * (L[:, i, None] * dl[j] + L[:, j, None] * dl[i])
    return N, dN


def p1_shape(xi):
    """P1 shape functions (nq, 3) at ``xi`` (nq, 2)."""
    return np.stack([1.0 - xi[:, 0] - xi[:, 1], xi[:, 0], xi[:, 1]], axis=1)


def line_p2_shape(t):
    """1D P2 shape functions on [-1, 1], node order (left, right, mid). Returns N (nq, 3), dN/dt (nq, 3)."""
    N = np.stack([0.5 * t * (t - 1), 0.5 * t * (t + 1), 1 - t * t], axis=1)
    dN = np.stack([t - 0.5, t + 0.5, -2 * t], axis=1)
    return N, dN


@dataclass(frozen=True)
class AffineMap:
    """The affine maps of a set of straight-sided triangles.

    Attributes
    ----------
    nodes : ndarray (ne, 6, 2)
        P2 node coordinates (counter-clockwise vertices, then the mid-edge nodes), m.
    det : ndarray (ne,)
        det J = twice the triangle area (> 0 for counter-clockwise triangles), m^2.
    inv : ndarray (ne, 2, 2)
        J^-1, J = [x1 - x0, x2 - x0] (columns dx/dxi_k).
    """

    nodes: np.ndarray
    det: np.ndarray
    inv: np.ndarray

    def gradients(self, dN_ref) -> np.ndarray:
        """Physical gradients dN/dx (ne, nq, n_shape, 2) from reference gradients ``dN_ref`` (nq, n_shape, 2)."""
        return np.einsum("qak,ekj->eqaj", dN_ref, self.inv)

    def points(self, N) -> np.ndarray:
        """Physical points (ne, nq, 2) of the reference points where the P2 shapes take the values ``N`` (nq, 6)."""
        return np.einsum("qa,eai->eqi", N, self.nodes)


def affine_map(nodes) -> AffineMap:
    """:class:`AffineMap` of P2 triangles given by their node coordinates ``nodes`` (ne, 6, 2), vertices first.

    Raises
    ------
    RuntimeError
        If a triangle is clockwise or degenerate (det J <= 0).
    """
    nodes = np.asarray(nodes, dtype=float)
    v = nodes[:, :3]
    Jm = np.stack([v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]], axis=2)
    det = Jm[:, 0, 0] * Jm[:, 1, 1] - Jm[:, 0, 1] * Jm[:, 1, 0]
    if np.any(det <= 0):
        raise RuntimeError("mesh triangles must be counter-clockwise and non-degenerate")
    inv = np.empty_like(Jm)
    inv[:, 0, 0], inv[:, 1, 1] = Jm[:, 1, 1] / det, Jm[:, 0, 0] / det
    inv[:, 0, 1], inv[:, 1, 0] = -Jm[:, 0, 1] / det, -Jm[:, 1, 0] / det
    return AffineMap(nodes=nodes, det=det, inv=inv)
