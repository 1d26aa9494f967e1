"""Surface energy of the solid with a surface law gamma(J) = gamma0 f(J) and per-edge gamma0, both kinematics.

``softridge.surface_law`` defines the law.  On a P2 top edge, at each line quadrature point, the current
area density is a = m(r) |dx/dt| (m = 2 pi r axisymmetric, 1 in plane strain, r the current radius) and
the prestretched one a' = m(r') |dX'/dt|; the area stretch from the unstretched state is
J = lam^2 a / a' (the prestretch multiplies areas by lam^2).  The energy is

    E = sum_q w_q gamma0 (a'_q / lam^2) J_q f(J_q) = sum_q w_q gamma0 a_q f(J_q),

so with Upsilon = gamma0 (f + J f') and dJ/dx = (lam^2 / a') da/dx,

    dE/dx = sum_q w_q Upsilon(J_q) da/dx,
    d2E/dx2 = sum_q w_q [Upsilon(J_q) d2a/dx2 + (dUpsilon/dJ)(J_q) (lam^2 / a'_q) da/dx (x) da/dx].

For the constant law (f = 1) this is the constant-gamma form of ``softridge.fem.geometry``, which the
assembler keeps using then (same numbers bit for bit).
"""

from __future__ import annotations

import math

import numpy as np

from .element import LINE_QUAD, line_p2_shape

__all__ = ["surface_law_terms", "area_stretch", "tip_surface_state"]


def _tangents(Xe, Ue, dN):
    a = np.einsum("qa,eai->eqi", dN, Xe) + np.einsum("qa,eai->eqi", dN, Ue)
    s = np.sqrt((a**2).sum(-1))
    if np.any(s <= 0.0):
        raise FloatingPointError("degenerate surface edge")
    return a, s


def _densities(Xe, Ue, N, dN, axisymmetric):
    """Current area density a, its gradient da (ne, nq, 3, 2), the pieces of its Hessian, and a'."""
    tvec, s = _tangents(Xe, Ue, dN)
    ahat = tvec / s[..., None]
    s0 = np.sqrt((np.einsum("qa,eai->eqi", dN, Xe) ** 2).sum(-1))
    if axisymmetric:
        r = np.einsum("qa,ea->eq", N, (Xe + Ue)[..., 0])
        r0 = np.einsum("qa,ea->eq", N, Xe[..., 0])
        m, m0 = 2.0 * math.pi * r, 2.0 * math.pi * r0
    else:
        r = None
        m = m0 = np.ones_like(s)
    a = m * s
    a0 = m0 * s0
    da = np.einsum("eq,qa,eqi->eqai", m, dN, ahat)
    if axisymmetric:
        da[..., 0] += 2.0 * math.pi * np.einsum("eq,qa->eqa", s, N)
    return a, a0, da, ahat, s, m


def _hessian_density(N, dN, ahat, s, m, axisymmetric):
    """d2a/dx2 per quadrature point, (ne, nq, 6, 6) node-major."""
    ne, nq = s.shape
    proj = np.eye(2) - np.einsum("eqi,eqj->eqij", ahat, ahat)
    H = np.einsum("eq,qa,qb,eqij->eqaibj", m / s, dN, dN, proj)
    if axisymmetric:
        k = 2.0 * math.pi
        H[:, :, :, 0, :, :] += k * np.einsum("qa,qb,eqj->eqabj", N, dN, ahat)
        H[:, :, :, :, :, 0] += k * np.einsum("qa,qb,eqi->eqaib", dN, N, ahat)
    return H.reshape(ne, nq, 6, 6)


def surface_law_terms(Xe, Ue, gamma0, law, lam, axisymmetric, *, hessian=True):
    """Surface energy, gradient and Hessian of P2 top edges with the law ``law`` (module docstring).

    Parameters
    ----------
    Xe, Ue : ndarray (n_edges, 3, 2)
        Prestretched positions and displacements of the edge nodes (left, right, mid).
    gamma0 : float or ndarray (n_edges,)
        Energy of the unstretched surface of each edge, N/m.
    law : softridge.surface_law.SurfaceLaw
    lam : float
        Prestretch.
    axisymmetric : bool

    Returns
    -------
    E (n_edges,), g (n_edges, 3, 2), K (n_edges, 6, 6) or None.
    """
    t, wq = LINE_QUAD
    N, dN = line_p2_shape(t)
    a, a0, da, ahat, s, m = _densities(Xe, Ue, N, dN, axisymmetric)
    J = lam**2 * a / a0
    f, df, d2f = law.factors(J)
    g0 = np.broadcast_to(np.asarray(gamma0, dtype=float), (len(Xe),))[:, None]
    ups = g0 * (f + J * df)
    E = (wq * g0 * a * f).sum(-1)
    g = np.einsum("q,eq,eqai->eai", wq, ups, da)
    if not hessian:
        return E, g, None
    H = _hessian_density(N, dN, ahat, s, m, axisymmetric)
    dups = g0 * (2.0 * df + J * d2f)
    daf = da.reshape(da.shape[0], da.shape[1], 6)
    K = (np.einsum("q,eq,eqab->eab", wq, ups, H)
         + np.einsum("q,eq,eqa,eqb->eab", wq, dups * lam**2 / a0, daf, daf))
    return E, g, K


def area_stretch(Xe, Ue, t, lam, axisymmetric):
    """Area stretch J from the unstretched state at edge parameters ``t`` (n_edges, len(t))."""
    N, dN = line_p2_shape(np.atleast_1d(np.asarray(t, dtype=float)))
    a, a0, *_ = _densities(Xe, Ue, N, dN, axisymmetric)
    return lam**2 * a / a0


def tip_surface_state(mesh, u, lam, axisymmetric, law, gamma0_minus, gamma0_plus):
    """Area stretches and surface stresses of the two solid surfaces at the tip (the tip ends of its two
    top edges): dict ``J_minus``, ``J_plus`` (from the unstretched state), ``stress_minus``,
    ``stress_plus`` (Upsilon, N/m), ``gamma0_minus``, ``gamma0_plus`` (N/m).  Minus: r' < rho (wet)."""
    te = mesh.top_edges
    out = {}
    for side, e, tt, g0 in (("minus", mesh.tip_edge - 1, 1.0, gamma0_minus), ("plus", mesh.tip_edge, -1.0, gamma0_plus)):
        nodes = te[e][None]
        J = float(area_stretch(mesh.nodes[nodes], u[nodes], tt, lam, axisymmetric)[0, 0])
        out[f"J_{side}"] = J
        out[f"stress_{side}"] = float(g0 * law.stress_factor(J))
        out[f"gamma0_{side}"] = float(g0)
    return out
