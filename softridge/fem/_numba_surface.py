"""Numba kernel of the surface-energy forms of both kinematics (``softridge.fem.geometry``).

Per P2 top edge (nodes left, right, mid) and Gauss point q on [-1, 1], with a = dx/dt = dN.X + dN.U
(prestretched positions and displacements kept apart), s = |a|, ahat = a / s and r = N.x_r:

* axisymmetric, E = 2 pi gamma_s Int r s dt:
  g_ai = k sum_q w_q (s N_a delta_i0 + r N'_a ahat_i),
  K_aibj = k sum_q w_q (N_a delta_i0 N'_b ahat_j + N'_a ahat_i N_b delta_j0
                        + (r / s) N'_a N'_b (delta_ij - ahat_i ahat_j)),   k = 2 pi gamma_s;
* plane strain, E = gamma_s Int s dt:
  g_ai = gamma_s sum_q w_q N'_a ahat_i,   K_aibj = gamma_s sum_q w_q N'_a N'_b (delta_ij - ahat_i ahat_j) / s.
"""

from __future__ import annotations

import math

import numpy as np
from .._jit import njit


@njit(cache=True)
def surface_terms(Xe, Ue, N, dN, wq, gamma_s, axi, hessian, E, g, K):
    """Fill E (ne,), g (ne, 3, 2) and, if ``hessian``, K (ne, 6, 6) (node-major dofs).  Returns False if an
    edge is degenerate (s <= 0 at a Gauss point), True otherwise."""
    ne = Xe.shape[0]
    nq = wq.shape[0]
    k = 2.0 * math.pi * gamma_s if axi else gamma_s
    ah = np.zeros(2)
    for e in range(ne):
        E[e] = 0.0
        for a in range(3):
            g[e, a, 0] = 0.0
            g[e, a, 1] = 0.0
        if hessian:
            for i in range(6):
                for j in range(6):
                    K[e, i, j] = 0.0
        for q in range(nq):
            a0 = 0.0
            a1 = 0.0
            b0 = 0.0
            b1 = 0.0
            r = 0.0
            for a in range(3):
                a0 += dN[q, a] * Xe[e, a, 0]
                a1 += dN[q, a] * Xe[e, a, 1]
                b0 += dN[q, a] * Ue[e, a, 0]
                b1 += dN[q, a] * Ue[e, a, 1]
                r += N[q, a] * (Xe[e, a, 0] + Ue[e, a, 0])
            a0 += b0
            a1 += b1
            s = math.sqrt(a0 * a0 + a1 * a1)
            if not s > 0.0:
                return False
            ah[0] = a0 / s
            ah[1] = a1 / s
            w = wq[q] * k
            if axi:
                E[e] += w * r * s
                for a in range(3):
                    g[e, a, 0] += w * (s * N[q, a] + r * dN[q, a] * ah[0])
                    g[e, a, 1] += w * r * dN[q, a] * ah[1]
            else:
                E[e] += w * s
                for a in range(3):
                    g[e, a, 0] += w * dN[q, a] * ah[0]
                    g[e, a, 1] += w * dN[q, a] * ah[1]
            if hessian:
                c = w * (r / s if axi else 1.0 / s)
                for a in range(3):
                    for i in range(2):
                        for b in range(3):
                            for j in range(2):
                                v = c * dN[q, a] * dN[q, b] * ((1.0 if i == j else 0.0) - ah[i] * ah[j])
                                if axi:
                                    if i == 0:
                                        v += w * N[q, a] * dN[q, b] * ah[j]
                                    if j == 0:
                                        v += w * dN[q, a] * N[q, b] * ah[i]
                                K[e, 2 * a + i, 2 * b + j] += v
    return True
