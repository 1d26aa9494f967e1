"""Discretisation-error estimate of a FEM solution: the same problem on the parent (coarser) mesh, and, for the
tip angle, the gap in the tip's force balance.

Two-level estimate.  The parent solution on mesh level r - 1 comes for free from the nested continuation of
:func:`softridge.fem.solve` (``FemOptions.nested``: level r - 1 is solved to the full load before level r starts
from it; its smallest edge is ``COARSE_H_MIN`` = 3 times the finest one's).  Where that level did not reach the
full load (it stalled and handed over to the next level), or without nesting, the solution on level r is
transferred (P2 displacement and P1 pressure interpolated at the nodes) to the mesh of level r - 1, and Newton
is run there at the full load from that state (the two solutions differ only by the discretisation error, so
a few Newton iterations suffice).  For the height and an angle seen at a distance delta the estimate of the
error of the level-r value is

    e_Q = |Q_r - Q_(r-1)|.

Why this estimate: it needs no second continuation and no dual problem (a dual-weighted residual would need the
adjoint of the sliding-tip tangent, which is not symmetric), it estimates every quantity, the angle at any
observation distance included, from the same parent state, and its effectivity can be measured against finer
solutions: the per-level error ratios of the height and theta(1 um) on the paper's scene are 8-20
(benchmarks/fem_accuracy_vs_time.py, levels 1-4; order p ~ 3-4 in the level), so the plain difference
over-estimates the level-r error by about the ratio minus one.

The tip angle.  The opening angle at the tip (the P2 tangents at the tip node) converges to first order in the
smallest edge h_min, not in the level: the innermost fan of elements is the same on every level, and at a fixed
h_min its error grows with the level (about 2x per level; benchmarks/fem_tip_limit.py).  The cause is measured:
the bulk carries a concentrated vertical force T on the tip node (the discrete counterpart of the paper's last
term of eq. BCTL1) that falls about in proportion to h_min, the tip angle converges with the observed order
0.93-1.07, and its limit h_min -> 0 equals the angle at which the surface tensions alone balance the applied
ring force (the Neumann angle of the tip balance, T = 0) to 4e-4 deg (2e-3 deg from the solve at 1e-4 l_s), on
the paper's scene at lam 0.75-2, gamma_l/2gamma_s 0.5-0.9, levels 2 and 3 (27 pairs; the continuum tip carries
no point force, as Pandey et al. 2020 report).  The tip estimate is therefore

    e_theta = C_TIP_BALANCE |theta_N - theta| + |theta_r - theta_(r-1)|,

theta_N - theta the opening-angle change that closes the vertical tip balance (:func:`tip_balance_gap`), the
second term the two-level difference (what the balance cannot see).  Measured effectivity against the limit:
1.9-2.5 for the default solve on 15 scenes (benchmarks/fem_tip_limit.py), 1.9-4.7 at refinements 1-3 on the six
of tests/test_fem_effectivity.py.
"""

from __future__ import annotations

import numpy as np

from .element import affine_map, p1_shape, p2_shape

__all__ = ["transfer", "tip_balance_gap", "C_TIP_BALANCE"]

C_TIP_BALANCE = 2.0
"""Safety factor on the tip-balance gap of the tip-angle estimate (module docstring)."""


def tip_balance_gap(theta_minus, theta_plus, stress_minus, stress_plus, ring_z) -> float:
    """Change of the opening angle (rad) that closes the vertical force balance of the tip (eq. BCTL1 without
    bulk terms, the Neumann balance): ``ring_z`` = Upsilon- sin(theta-) + Upsilon+ sin(theta+), linearised
    in a common change of the two face angles (theta_N - theta of the module docstring).

    ``ring_z`` is the applied vertical ring force per unit current length of contact line (N/m);
    ``stress_minus``, ``stress_plus`` the surface stresses (N/m) of the wet and dry faces at the tip.  Where
    the faces are vertical or overhang (Upsilon- cos theta- + Upsilon+ cos theta+ <= 0) the linearisation
    does not hold and the gap is pi (no bound); it is never larger than pi in size (an opening angle).
    """
    residual = ring_z - stress_minus * np.sin(theta_minus) - stress_plus * np.sin(theta_plus)
    slope = stress_minus * np.cos(theta_minus) + stress_plus * np.cos(theta_plus)
    if not slope > 0.0:
        return float(np.pi)
    # both faces steepen by residual / slope: the opening closes by twice that
    return float(np.clip(-2.0 * residual / slope, -np.pi, np.pi))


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
