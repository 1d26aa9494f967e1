"""Axisymmetric forms: bulk neo-Hookean + pressure (eq. 1), surface energy, drop loads.

Everything is written in the prestretched coordinates (r', z') with the displacement u from the
prestretched state.  Component ordering (r, z, theta).  At a point

    A = I + grad' u  (2 x 2 in (r, z)),   w = u_r / r',
    F = diag(A . diag(lam, lam^-2), lam (1 + w)),   det F = det(A) (1 + w)   (F' is isochoric),

so with the "strain vector" e = (A_rr, A_rz, A_zr, A_zz, w) the energy density of eq. (1) is

    W(e, P) = mu/2 (sum_ij A_ij^2 c_j^2 + lam^2 (1 + w)^2 - 3) - P (det A (1 + w) - 1),
    c = (lam, lam^-2),

integrated with dV0 = dV' = 2 pi r' dr' dz'.  The surface term is gamma_s times the current area
2 pi Int r |dx| of the top surface; the drop acts by dead loads on the prestretched surface (ring force
at r' = rho and the Laplace pressure 2 gamma_l sin(alpha) / rho on r' < rho, see PHYSICS.md for the 2).

This module is the axisymmetric counterpart of the plane forms (kept apart, as FElupe's assembly/_axi.py).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["TRI_QUAD", "LINE_QUAD", "p2_shape", "p1_shape", "bulk_density", "surface_energy_terms",
           "line_p2_shape", "ring_and_laplace_loads"]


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


def bulk_density(A, w, P, mu, lam, *, hessian=True):
    """Neo-Hookean + pressure energy density of eq. (1) and its derivatives in e = (A, w) and P.

    Parameters
    ----------
    A : ndarray (..., 2, 2)
        I + grad' u.
    w : ndarray (...)
        u_r / r'.
    P : ndarray (...)
        Pressure (Lagrange multiplier of det F = 1), Pa.
    mu, lam : float
        Shear modulus and prestretch.

    Returns
    -------
    dict with ``W`` (...), ``dW`` (..., 5) = dW/de, ``c`` (...) = dW/dP = -(J - 1), and if ``hessian``:
    ``H`` (..., 5, 5) = d2W/de2 and ``hP`` (..., 5) = d2W/de dP.  ``J`` = det F.
    """
    c2 = np.array([lam**2, lam**-4])
    detA = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    opw = 1.0 + w
    J = detA * opw
    cof = np.stack([A[..., 1, 1], -A[..., 1, 0], -A[..., 0, 1], A[..., 0, 0]], axis=-1)  # d detA / dA (flat)
    Af = A.reshape(A.shape[:-2] + (4,))
    cc = np.array([c2[0], c2[1], c2[0], c2[1]])  # c_j^2 for flat index 2i+j
    W = 0.5 * mu * ((Af**2 * cc).sum(-1) + lam**2 * opw**2 - 3.0) - P * (J - 1.0)
    dW = np.empty(A.shape[:-2] + (5,))
    dW[..., :4] = mu * Af * cc - (P * opw)[..., None] * cof
    dW[..., 4] = mu * lam**2 * opw - P * detA
    out = {"W": W, "dW": dW, "c": -(J - 1.0), "J": J, "detA": detA}
    if hessian:
        H = np.zeros(A.shape[:-2] + (5, 5))
        for k in range(4):
            H[..., k, k] = mu * cc[k]
        Po = P * opw
        H[..., 0, 3] = H[..., 3, 0] = -Po
        H[..., 1, 2] = H[..., 2, 1] = Po
        H[..., :4, 4] = H[..., 4, :4] = -P[..., None] * cof
        H[..., 4, 4] = mu * lam**2
        hP = np.empty(A.shape[:-2] + (5,))
        hP[..., :4] = -opw[..., None] * cof
        hP[..., 4] = -detA
        out["H"] = H
        out["hP"] = hP
    return out


def surface_energy_terms(Xe, Ue, gamma_s, *, hessian=True):
    """Surface energy 2 pi gamma_s Int r |dx| of P2 top edges in the current configuration.

    Parameters
    ----------
    Xe, Ue : ndarray (n_edges, 3, 2)
        Prestretched positions and displacements (r, z) of the edge nodes (left, right, mid).  They are
        kept apart so that the tangent dx/dt = dN.X + dN.U of nm-sized edges near the tip is not
        computed from differences of the mm-sized current coordinates (round-off floor ~1e-10 otherwise).
    gamma_s : float
        Solid surface energy per current area, N/m.

    Returns
    -------
    E (n_edges,), g (n_edges, 3, 2) = dE/dx, and if ``hessian`` K (n_edges, 6, 6) (dof order node-major).
    """
    t, wq = LINE_QUAD
    N, dN = line_p2_shape(t)
    a = np.einsum("qa,eai->eqi", dN, Xe) + np.einsum("qa,eai->eqi", dN, Ue)  # dx/dt (ne, nq, 2)
    xe = Xe + Ue
    r = np.einsum("qa,ea->eq", N, xe[..., 0])
    s = np.sqrt((a**2).sum(-1))
    if np.any(s <= 0.0):
        raise FloatingPointError("degenerate surface edge")
    k = 2.0 * math.pi * gamma_s
    E = k * (wq * r * s).sum(-1)
    ahat = a / s[..., None]
    g = k * (np.einsum("q,eq,qa,i->eai", wq, s, N, np.array([1.0, 0.0]))
             + np.einsum("q,eq,qa,eqi->eai", wq, r, dN, ahat))
    if not hessian:
        return E, g, None
    ne = len(xe)
    K = np.zeros((ne, 3, 2, 3, 2))
    # d/dx_b of [s N_a e_r + r N'_a ahat]
    # s term: N_a e_r (x) N'_b ahat ; r term: N'_a ahat (x) N_b e_r + r N'_a N'_b (I - ahat ahat)/s
    er_ahat = np.einsum("q,qa,qb,eqj->eabj", wq, N, dN, ahat)  # (ne, 3, 3, 2): i = r component
    K[:, :, 0, :, :] += er_ahat
    K[:, :, :, :, 0] += np.einsum("q,qa,qb,eqi->eaib", wq, dN, N, ahat)
    proj = np.eye(2) - np.einsum("eqi,eqj->eqij", ahat, ahat)
    K += np.einsum("q,eq,qa,qb,eqij->eaibj", wq, r / s, dN, dN, proj)
    return E, g, k * K.reshape(ne, 6, 6)


def ring_and_laplace_loads(mesh, contact_angle, *, laplace_pressure=True):
    """Dead-load vector per unit gamma_l on the displacement dofs (node-major, 2 per node).

    Ring force gamma_l (sin(alpha) e_z - cos(alpha) e_r) per unit length on the contact line r' = rho
    (total 2 pi rho times it, on the tip node) and the Laplace pressure 2 gamma_l sin(alpha)/rho pushing
    down on r' < rho (integrated exactly with P2 edge shape functions and the 2 pi r' weight).
    """
    f = np.zeros(2 * mesh.n_nodes)
    rho = mesh.drop_radius
    sa, ca = math.sin(contact_angle), math.cos(contact_angle)
    f[2 * mesh.tip] += 2 * math.pi * rho * (-ca)
    f[2 * mesh.tip + 1] += 2 * math.pi * rho * sa
    if laplace_pressure:
        t, wq = LINE_QUAD
        N, dN = line_p2_shape(t)
        wet = mesh.top_edges[: mesh.tip_edge]
        X = mesh.nodes[wet][..., 0]  # r' of (left, right, mid)
        rq = X @ N.T
        jac = X @ dN.T
        nodal = np.einsum("q,eq,eq,qa->ea", wq, rq, jac, N) * 2 * math.pi * (2 * sa / rho)
        np.add.at(f, 2 * wet + 1, -nodal)
    return f
