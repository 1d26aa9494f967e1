"""Numba kernel of the bulk element loop, both kinematics (same maths as ``forms.bulk_density`` and the
B-matrix products of the numpy path in ``assembly``, which is the reference it is tested against).

Imported lazily by ``softridge.fem.assembly`` (Numba is never imported by light commands).
"""

from __future__ import annotations

import numpy as np
from .._jit import njit


@njit(cache=True)
def bulk_element_loop(Ue, Pe, dNdx, N, Np, rq, wt, mu, lam, axi, tangent, Re, Ke):
    """Element residuals Re (ne, 15) and tangents Ke (ne, 15, 15) (dofs: 6 nodes x (r, z), then 3 P).

    ``wt`` are the quadrature weights with the measure included; ``axi``: hoop strain w = u_r / r' (r' =
    ``rq``), else w = 0 (plane strain).

    Returns the admissibility margin: the minimum over all quadrature points of min(det A, 1 + w) (both
    must be > 0 for det F = det A (1 + w) > 0 with an orientation-preserving in-plane map).
    """
    ne, nq = rq.shape
    c2r = lam * lam
    c2z = lam ** -4.0
    cc = np.array([c2r, c2z, c2r, c2z])
    B = np.zeros((5, 12))
    H = np.zeros((5, 5))
    HB = np.zeros((5, 12))
    dW = np.zeros(5)
    hP = np.zeros(5)
    cof = np.zeros(4)
    margin = np.inf
    for e in range(ne):
        for i in range(15):
            Re[e, i] = 0.0
        if tangent:
            for i in range(15):
                for j in range(15):
                    Ke[e, i, j] = 0.0
        for q in range(nq):
            # B matrix and fields
            for k in range(5):
                for m in range(12):
                    B[k, m] = 0.0
            A00 = 1.0
            A01 = 0.0
            A10 = 0.0
            A11 = 1.0
            ur = 0.0
            for a in range(6):
                d0 = dNdx[e, q, a, 0]
                d1 = dNdx[e, q, a, 1]
                A00 += Ue[e, a, 0] * d0
                A01 += Ue[e, a, 0] * d1
                A10 += Ue[e, a, 1] * d0
                A11 += Ue[e, a, 1] * d1
                ur += N[q, a] * Ue[e, a, 0]
                B[0, 2 * a] = d0
                B[1, 2 * a] = d1
                B[2, 2 * a + 1] = d0
                B[3, 2 * a + 1] = d1
                if axi:
                    B[4, 2 * a] = N[q, a] / rq[e, q]
            w = ur / rq[e, q] if axi else 0.0
            P = 0.0
            for a in range(3):
                P += Np[q, a] * Pe[e, a]
            detA = A00 * A11 - A01 * A10
            opw = 1.0 + w
            J = detA * opw
            if detA < margin:
                margin = detA
            if opw < margin:
                margin = opw
            cof[0] = A11
            cof[1] = -A10
            cof[2] = -A01
            cof[3] = A00
            Af0, Af1, Af2, Af3 = A00, A01, A10, A11
            Po = P * opw
            dW[0] = mu * Af0 * cc[0] - Po * cof[0]
            dW[1] = mu * Af1 * cc[1] - Po * cof[1]
            dW[2] = mu * Af2 * cc[2] - Po * cof[2]
            dW[3] = mu * Af3 * cc[3] - Po * cof[3]
            dW[4] = mu * lam * lam * opw - P * detA
            c = -(J - 1.0)
            wq = wt[e, q]
            for m in range(12):
                s = 0.0
                for k in range(5):
                    s += dW[k] * B[k, m]
                Re[e, m] += wq * s
            for a in range(3):
                Re[e, 12 + a] += wq * c * Np[q, a]
            if tangent:
                for k in range(5):
                    for l in range(5):
                        H[k, l] = 0.0
                for k in range(4):
                    H[k, k] = mu * cc[k]
                H[0, 3] = -Po
                H[3, 0] = -Po
                H[1, 2] = Po
                H[2, 1] = Po
                for k in range(4):
                    H[k, 4] = -P * cof[k]
                    H[4, k] = -P * cof[k]
                H[4, 4] = mu * lam * lam
                for k in range(4):
                    hP[k] = -opw * cof[k]
                hP[4] = -detA
                for k in range(5):
                    for n in range(12):
                        s = 0.0
                        for l in range(5):
                            s += H[k, l] * B[l, n]
                        HB[k, n] = s
                for m in range(12):
                    for n in range(12):
                        s = 0.0
                        for k in range(5):
                            s += B[k, m] * HB[k, n]
                        Ke[e, m, n] += wq * s
                    s = 0.0
                    for k in range(5):
                        s += B[k, m] * hP[k]
                    for a in range(3):
                        v = wq * s * Np[q, a]
                        Ke[e, m, 12 + a] += v
                        Ke[e, 12 + a, m] += v
    return margin


@njit(cache=True)
def scatter_add(data, slots, vals):
    """data[slots[i]] += vals[i] for every slot >= 0, in order (element tangents into a fixed CSR pattern)."""
    for i in range(len(slots)):
        k = slots[i]
        if k >= 0:
            data[k] += vals[i]
