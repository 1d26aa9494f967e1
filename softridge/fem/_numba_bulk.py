"""Numba kernels of the assembly: the bulk element loop, both kinematics (same maths as ``forms.bulk_density``
and the B-matrix products of the numpy path in ``assembly``, which is the reference it is tested against);
the CSR pattern with the scatter map of the element entries, and the scatter; the scaling D K D of the
linear solver (``solver._Linear``).

Imported lazily by ``softridge.fem.assembly`` and ``solver`` (Numba is never imported by light commands).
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


@njit(cache=True)
def csr_pattern(eptr, erow, ecol, n):
    """CSR pattern of an assembled matrix and the slot of every element entry in its data array.

    Element k has the dofs ``erow[eptr[k]:eptr[k + 1]]`` (rows) and ``ecol[...]`` (columns, same length m_k)
    and contributes the m_k x m_k entries (a, b) -> (erow[a], ecol[b]), row-major, element after element; a
    negative row or column drops the entry.  Returns ``indptr`` (n + 1,), ``indices`` (columns sorted within
    each row) and ``slots`` (one per entry in that order: its index in the CSR data array, -1 if dropped),
    the same as sorting the keys row * n + col of the kept entries (``np.unique``) but in O(entries).
    """
    n_el = len(eptr) - 1
    m = 0
    for k in range(n_el):
        w = eptr[k + 1] - eptr[k]
        m += w * w
    count = np.zeros(n + 1, np.int64)
    for k in range(n_el):
        for a in range(eptr[k], eptr[k + 1]):
            r = erow[a]
            if r < 0:
                continue
            for b in range(eptr[k], eptr[k + 1]):
                if ecol[b] >= 0:
                    count[r + 1] += 1
    for r in range(n):
        count[r + 1] += count[r]
    # the kept entries bucketed by row (entry index and column), in entry order within a row
    fill = count[:n].copy()
    ent = np.empty(count[n], np.int64)
    col = np.empty(count[n], np.int64)
    i = 0
    for k in range(n_el):
        for a in range(eptr[k], eptr[k + 1]):
            r = erow[a]
            for b in range(eptr[k], eptr[k + 1]):
                c = ecol[b]
                if r >= 0 and c >= 0:
                    ent[fill[r]] = i
                    col[fill[r]] = c
                    fill[r] += 1
                i += 1
    slots = np.full(m, -1, np.int64)
    indptr = np.zeros(n + 1, np.int64)
    indices = np.empty(count[n], np.int64)
    mark = np.full(n, -1, np.int64)
    pos = np.empty(n, np.int64)
    nnz = 0
    for r in range(n):
        start = nnz
        for j in range(count[r], count[r + 1]):
            c = col[j]
            if mark[c] != r:
                mark[c] = r
                indices[nnz] = c
                nnz += 1
        indices[start:nnz] = np.sort(indices[start:nnz])
        for j in range(start, nnz):
            pos[indices[j]] = j
        for j in range(count[r], count[r + 1]):
            slots[ent[j]] = pos[col[j]]
        indptr[r + 1] = nnz
    return indptr, indices[:nnz].copy(), slots


@njit(cache=True)
def scaled_csc(data, indices, indptr, n_u, to_csc):
    """Symmetric diagonal scaling D K D of a CSR u-p tangent and its values in CSC order.

    D = |diag K|^-1/2 on the first ``n_u`` (displacement) rows, (sum_j K_pj^2 / |K_jj|)^-1/2 over the
    displacement columns j of each pressure row p (1 where that sum is 0).  ``to_csc[k]``: the CSR position of
    the k-th CSC value of the pattern.  Returns (D, CSC data of D K D); a displacement diagonal <= 0 gives
    D = inf there (the caller refuses it).
    """
    n = len(indptr) - 1
    du = np.zeros(n_u)
    for r in range(n_u):
        for k in range(indptr[r], indptr[r + 1]):
            if indices[k] == r:
                du[r] = abs(data[k])
    D = np.empty(n)
    for r in range(n_u):
        D[r] = 1.0 / np.sqrt(du[r]) if du[r] > 0 else np.inf
    for r in range(n_u, n):
        s = 0.0
        for k in range(indptr[r], indptr[r + 1]):
            c = indices[k]
            if c < n_u:
                s += data[k] ** 2 / du[c]
        D[r] = 1.0 / np.sqrt(s if s > 0 else 1.0)
    scaled = np.empty(len(data))
    for r in range(n):
        for k in range(indptr[r], indptr[r + 1]):
            scaled[k] = data[k] * (D[r] * D[indices[k]])
    out = np.empty(len(data))
    for k in range(len(data)):
        out[k] = scaled[to_csc[k]]
    return D, out
