"""Discretisation-error estimate of a FEM solution: the same problem on the parent (coarser) mesh.

Two-level estimate.  The parent solution on mesh level r - 1 (same smallest edge) comes for free from
the nested continuation of :func:`softridge.fem.solve` (``FemOptions.nested``: level r - 1 is solved to the
full load before level r starts from it).  Where that level did not reach the full load (it stalled and
handed over to the next level), or without nesting, the solution on level r is transferred (P2 displacement
and P1 pressure interpolated at the nodes) to the mesh of level r - 1, and Newton is run there at the full
load from that state (the two solutions differ only by the discretisation error, so a few Newton
iterations suffice).  For a quantity Q
the estimate of the error of the level-r value is

    e_Q = C_Q |Q_r - Q_(r-1)|.

Why this estimate: it needs no second continuation and no dual problem (a dual-weighted residual for the
tip angle would need the adjoint of the sliding-tip tangent, which is not symmetric), it estimates every
quantity, the angle at any observation distance included, from the same parent state, and its effectivity
can be measured against finer solutions.  C_Q: the measured per-level error ratios on the paper's scene
(benchmarks/fem_accuracy_vs_time.py, levels 1-4) are 8-20 for the height and theta(1 um) (order p ~ 3-4
in the level), so the plain difference (C = 1) over-estimates the level-r error by about the ratio minus
one; the tip angle (P2 tangents at the tip node) converges slowly, if at all, because the innermost fan of
elements is the same at every level: its per-level change does not shrink (0.0034, 0.013, 0.019 deg from
levels 1-2, 2-3, 3-4 at lam = 1; 0.0043, 0.0093, 0.013 at lam = 1.5), so its difference is scaled by
C_theta = 25, the ratio (level-1 value - level-4 value) / (level-1 value - level-0 value) measured there
(23 at lam = 1, 14 at lam = 1.5).  Should the parent's tip elements invert (the level-0 parent at lam = 2),
the parent is solved with 3x (then 10x) the fine mesh's smallest edge; the height and theta(1 um) do not
depend on it, and the tip-angle difference, which then contains the h_min change, is used unscaled.
"""

from __future__ import annotations

import numpy as np

from .element import affine_map, p1_shape, p2_shape

__all__ = ["transfer", "C_THETA_TIP"]

C_THETA_TIP = 25.0
"""Scale of the two-level difference of the tip angle (module docstring)."""


def _locate(mesh, points, k=24, k_first=6):
    """Element index and reference coordinates (n, 2) of ``points`` (n, 2) in ``mesh`` (nearest element by
    barycentric distance among the ``k`` nearest centroids).  The ``k_first`` nearest are tried first; only
    the points inside none of them (to 1e-12) are searched among ``k``."""
    from scipy.spatial import cKDTree

    tri = mesh.triangles
    emap = affine_map(mesh.nodes[tri])
    v0 = emap.nodes[:, 0]
    tree = cKDTree(emap.nodes[:, :3].mean(axis=1))

    def nearest(pts, kk):
        kk = min(kk, len(tri))
        _, cand = tree.query(pts, k=kk)
        cand = cand.reshape(len(pts), kk)
        d = pts[:, None, :] - v0[cand]  # (n, kk, 2)
        xi = np.einsum("nkij,nkj->nki", emap.inv[cand], d)
        lam3 = np.stack([1.0 - xi[..., 0] - xi[..., 1], xi[..., 0], xi[..., 1]], axis=-1)
        outside = np.maximum(-lam3, 0.0).sum(-1)  # 0 inside
        best = np.argmin(outside, axis=1)
        rows = np.arange(len(pts))
        return cand[rows, best], xi[rows, best], outside[rows, best]

    el, xi, out = nearest(points, k_first)
    again = out > 1e-12  # rounding: a point on an edge may read 1e-16 outside its element
    if again.any() and k > k_first:
        el[again], xi[again], out[again] = nearest(points[again], k)
    return el, xi, out


def transfer(fine_mesh, u, p, coarse_mesh) -> np.ndarray:
    """State vector on ``coarse_mesh`` interpolating the fine P2 displacement ``u`` (n_nodes, 2) and P1
    pressure ``p`` (n_vertices,) at its nodes; the coordinates of both meshes are prestretched (m)."""
    pts = coarse_mesh.nodes
    el, xi, _ = _locate(fine_mesh, pts)
    tri = fine_mesh.triangles[el]
    N, _ = p2_shape(xi)
    uc = np.einsum("na,nai->ni", N, u[tri])
    nv = coarse_mesh.n_vertices
    pc = np.einsum("na,na->n", p1_shape(xi[:nv]), p[tri[:nv, :3]])
    return np.concatenate([uc.ravel(), pc])
