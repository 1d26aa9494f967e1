"""The assembler's CSR pattern and scatter map (``_numba_bulk.csr_pattern``) against a sort of every key.

Reference (independent of the code under test): the pattern of the kept element entries by ``np.unique`` on
the keys row * n + col (rows ascending, columns ascending within a row), its inverse giving each entry's slot,
written out here from the element dof lists; and scipy's own COO -> CSR summation of the element tangents.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from softridge.fem.assembly import Assembler
from softridge.fem.mesh import build_mesh
from softridge.scene import PAPER_SCENE


def _reference_pattern(asm):
    """(indptr, indices, slots) by np.unique on the keys of the kept entries (bulk, surface, tie)."""
    ne, nte, td = len(asm.edofs), len(asm.sdofs), asm._tie_dofs
    rows = np.concatenate([np.broadcast_to(asm.edofs[:, :, None], (ne, 15, 15)).ravel(),
                           np.broadcast_to(asm.sdofs[:, :, None], (nte, 6, 6)).ravel(), np.repeat(td, len(td))])
    cols = np.concatenate([np.broadcast_to(asm.edofs[:, None, :], (ne, 15, 15)).ravel(),
                           np.broadcast_to(asm.sdofs[:, None, :], (nte, 6, 6)).ravel(), np.tile(td, len(td))])
    g = asm.gidx
    keep = (g[rows] >= 0) & (g[cols] >= 0)
    if asm.tip_model == "sliding":
        surf = slice(ne * 225, ne * 225 + nte * 36)
        keep[surf] &= rows[surf] != asm.tip_rdof
    kept = np.nonzero(keep)[0]
    ukeys, inverse = np.unique(g[rows[kept]] * asm.nfree + g[cols[kept]], return_inverse=True)
    slots = np.full(len(rows), -1, dtype=np.int64)
    slots[kept] = inverse.ravel()
    indptr = np.concatenate([[0], np.cumsum(np.bincount(ukeys // asm.nfree, minlength=asm.nfree))])
    return indptr, ukeys % asm.nfree, slots, rows, cols, keep


@pytest.mark.parametrize("tip, tie, refinement", [("sliding", False, 1), ("sliding", True, 1),
                                                  ("material", False, 2)])
def test_pattern_and_slots_equal_the_sorted_keys(tip, tie, refinement):
    lam = 1.2
    h = PAPER_SCENE.thickness / lam**2
    m = build_mesh(4 * h, h, 8 * h, refinement=refinement, h_min=h / 50)
    asm = Assembler(m, 1e3, lam, 0.03, 1.3, tip=tip, tip_tie=tie)
    indptr, indices, slots, rows, cols, keep = _reference_pattern(asm)
    assert np.array_equal(asm._indptr, indptr) and np.array_equal(asm._indices, indices)
    assert np.array_equal(asm._slots, slots)
    assert asm._indptr.dtype == asm._indices.dtype == np.int32
    # the assembled tangent is scipy's sum of the kept element entries, to the last bit in its order
    x = asm.base_state()
    rng = np.random.default_rng(1)
    x[: asm.n_u] += 1e-3 * h * rng.standard_normal(asm.n_u)
    x[asm.fixed] = 0.0
    _, K, _ = asm.evaluate(x, 0.02)
    _, Ke, _ = asm._bulk_numba(x, True)
    te = m.top_edges
    _, _, Ks = asm.surface_terms(m.nodes[te], x[: asm.n_u].reshape(-1, 2)[te], asm._gamma_surf)
    vals = np.concatenate([Ke.ravel(), Ks.ravel(), asm._tie_k * np.outer(asm._tie_c, asm._tie_c).ravel()])
    ref = sp.coo_matrix((vals[keep], (asm.gidx[rows[keep]], asm.gidx[cols[keep]])),
                        shape=(asm.nfree, asm.nfree)).tocsr()
    ref.sum_duplicates()
    assert np.array_equal(K.indptr, ref.indptr) and np.array_equal(K.indices, ref.indices)
    assert np.max(np.abs(K.data - ref.data)) <= 1e-14 * np.max(np.abs(ref.data))
    assert np.array_equal(K.data, np.bincount(slots[keep], weights=vals[keep], minlength=len(indices)))
