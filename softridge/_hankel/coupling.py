"""The tangential coupling chi of the prestretched layer: vertical surface response to a tangential load
relative to the response to a normal load (incremental equations; numpy only)."""

from __future__ import annotations

import numpy as np

__all__ = ["tangential_coupling", "tangential_coupling_half_space"]


def tangential_coupling_half_space(lam):
    """chi_inf(lam) = (lam^3 - 1)/(lam^3 + 1): vertical response of the prestretched half-space to a
    tangential surface load, relative to its response to a normal load (see :func:`tangential_coupling`).

    Derived here from the incremental equations (module docstring of :func:`tangential_coupling`): with
    k = lam^3 the two decaying modes e^{kz}, e^{lam^3 kz} give zeta = (q - i chi tau)/(2 mu g_inf k) for a
    plane-wave load (q normal, tau tangential along the wavevector).  Zero at lam = 1 only (Cerruti's
    incompressible result).
    """
    lam = np.asarray(lam, dtype=float)
    k = lam**3
    out = (lam - 1.0) * (lam * lam + lam + 1.0) / (k + 1.0)
    return float(out) if out.ndim == 0 else out


def _em(eps, y):
    """expm1(eps y)/eps, -> y as eps -> 0 (no cancellation)."""
    if eps == 0.0:
        return y
    return np.expm1(eps * y) / eps


def tangential_coupling(x, lam):
    """chi(x, lam): vertical surface response of the prestretched layer to a tangential load, relative to
    its response to a normal load, at dimensionless wavenumber x = h k.

    The incremental problem (prestretched incompressible neo-Hookean layer, base bonded) for a plane-wave
    surface load ``(tau, q) e^{i k x}`` (tangential along the wavevector, normal) gives

        zeta = (q - i chi(hk, lam) tau) / (k (2 mu g(hk, lam) + k gamma_s)),

    with the paper's g of eq. (solution) (reproduced by the same 4x4 system: a check made in
    tests/test_effects.py).  Equations used (Ogden's incremental form, B = diag(lam^2, lam^2, lam^-4),
    p* = mu/lam^4): ``mu (lam^2 d_xx + lam^-4 d_zz) u_i = d_i p``, ``div u = 0``; top tractions
    ``t_x = mu lam^-4 (u_x,z + u_z,x)``, ``t_z = 2 mu lam^-4 u_z,z - p``; stream function with modes
    e^{+-kz}, e^{+-lam^3 kz} (written as exponentials decaying from each face and divided differences in
    lam^3 - 1, so lam = 1 needs no special case).

    Limits: chi -> (lam^3 - 1)/(lam^3 + 1) for x -> inf (:func:`tangential_coupling_half_space`);
    chi -> 3/(2x) for x -> 0 (thin film: the surface shear drives a flux h^2 tau lam^4/(2 mu)).  Used with
    the leading term 3/(2x) below x = 1e-3 (relative error < 2e-5 for lam <= 3); elsewhere a 4x4 solve in
    double precision (relative error < 1e-6 against 60-digit mpmath, checked in the tests).

    Parameters
    ----------
    x : float or array_like
        h k > 0.
    lam : float
        Stretch (> Biot).
    """
    xa = np.atleast_1d(np.asarray(x, dtype=float)).reshape(-1)
    if not np.all(xa > 0.0):
        raise ValueError("x must be > 0")
    lam = float(lam)
    out = np.empty_like(xa)
    smin = min(1.0, lam**3)
    thin = xa < 1e-3
    far = smin * xa > 40.0
    mid = ~(thin | far)
    out[thin] = 1.5 / xa[thin]
    out[far] = tangential_coupling_half_space(lam)
    if mid.any():
        top, _, c = layer_solution(xa[mid], lam)
        phi_n = np.einsum("nj,nj->n", top, c[:, :, 0])  # = 1/(2 g)
        phi_t = np.einsum("nj,nj->n", top, c[:, :, 1])
        out[mid] = phi_t / phi_n
    return float(out[0]) if np.ndim(x) == 0 else out.reshape(np.shape(x))


def layer_solution(xm, lam):
    """The 4 x 4 incremental problem of the prestretched layer at x = h k > 0 (array ``xm``), bonded base,
    unit surface loads: ``(top, dtop, c)`` with ``top`` and ``dtop`` the basis functions and their first
    derivatives at the surface (n, 4) and ``c`` (n, 4, 2) the coefficients for a normal (column 0) and a
    tangential (column 1) load; the normal surface displacement is ``top . c``, the tangential ``dtop . c``.
    """
    L = lam**3
    eps = (lam - 1.0) * (lam * lam + lam + 1.0)
    lam4 = lam**4

    def basis(z, d):
        w = z - xm
        s_d = sum(L**j for j in range(d))  # (L^d - 1)/(L - 1)
        sign = -1.0 if d % 2 else 1.0
        p1 = np.exp(w)
        p2 = sign * np.exp(-z)
        p3 = s_d * np.exp(L * w) + np.exp(w) * _em(eps, w)
        p4 = sign * (s_d * np.exp(-L * z) + np.exp(-z) * _em(eps, -z))
        return np.stack([p1, p2, p3, p4], axis=-1)

    z0 = np.zeros_like(xm)
    m = np.empty((xm.size, 4, 4))
    m[:, 0] = basis(z0, 0)                                  # psi(0) = 0
    m[:, 1] = basis(z0, 1)                                  # psi'(0) = 0
    m[:, 2] = basis(xm, 2) + basis(xm, 0)                   # lam^4 t_x / (i mu k^2)
    m[:, 3] = (2.0 + L * L) * basis(xm, 1) - basis(xm, 3)   # lam^4 t_z / (mu k^2)
    rhs = np.zeros((xm.size, 4, 2))
    rhs[:, 3, 0] = lam4
    rhs[:, 2, 1] = lam4
    return basis(xm, 0), basis(xm, 1), np.linalg.solve(m, rhs)
