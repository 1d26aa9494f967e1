"""Bulk energy density of eq. (1) for the prestretched incompressible neo-Hookean layer, in both geometries.

Everything is written in the prestretched coordinates (r', z') (plane strain: (x', z')) with the
displacement u from the prestretched state.  Component ordering (r, z, theta).  At a point

    A = I + grad' u  (2 x 2 in (r, z)),   w = hoop strain (u_r / r' axisymmetric, 0 in plane strain),
    F = diag(A . diag(lam, lam^-2), lam (1 + w)),   det F = det(A) (1 + w)   (F' is isochoric),

so with the "strain vector" e = (A_rr, A_rz, A_zr, A_zz, w) the energy density of eq. (1) is

    W(e, P) = mu/2 (sum_ij A_ij^2 c_j^2 + lam^2 (1 + w)^2 - 3) - P (det A (1 + w) - 1),
    c = (lam, lam^-2),

integrated with the measure of the kinematics (``softridge.fem.geometry``: dV' = 2 pi r' dr' dz' or
dx' dz' per unit length).  In plane strain the out-of-plane direction keeps the prestretch, F_yy = lam,
which is the same density with w = 0.
"""

from __future__ import annotations

import numpy as np

__all__ = ["bulk_density"]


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
