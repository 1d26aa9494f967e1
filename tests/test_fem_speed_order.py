"""The SuperLU column order of a pattern, computed once (COLAMD) and reused by its later factorisations.

References: the residual of the linear system itself (computed here with the matrix) and SuperLU's own
permutation (``SuperLU.perm_c``) of the first factorisation.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from softridge.fem.solver import _factor, _Stats


class _Asm:  # what _factor reads of an assembler
    def __init__(self, n, n_u):
        self.free, self.n_u = np.arange(n), n_u


def _saddle(n_u, n_p, seed):
    """A sparse u-p matrix [[A, B^T], [B, 0]] (A symmetric positive definite) and a copy with other values."""
    rng = np.random.default_rng(seed)
    A = sp.random(n_u, n_u, density=0.02, random_state=rng)
    A = A @ A.T + sp.identity(n_u) * 4.0
    B = sp.random(n_p, n_u, density=0.05, random_state=rng)
    K = sp.bmat([[A, B.T], [B, None]], format="csr")
    K2 = K.copy()
    K2.data = K.data * (1.0 + 0.3 * rng.random(K.nnz))  # same pattern, other values (not symmetric)
    return K, K2


def test_later_factorisations_of_a_pattern_reuse_the_first_order_and_solve_their_systems():
    K, K2 = _saddle(300, 60, 0)
    K2 = sp.csr_matrix((K2.data, K.indices, K.indptr), shape=K.shape)  # the assembler keeps one indptr array
    stats = _Stats()
    first = _factor(_Asm(360, 300), K, stats)
    assert first.perm is None  # COLAMD on the first matrix of the pattern
    order = np.argsort(first.lu.perm_c)
    second = _factor(_Asm(360, 300), K2, stats)
    np.testing.assert_array_equal(second.perm, order)
    assert second.lu.perm_c.tolist() == list(range(360))  # NATURAL on the matrix taken in that order
    b = np.random.default_rng(1).standard_normal(360)
    for M, lin in ((K, first), (K2, second)):
        x = lin.solve(b)
        assert np.linalg.norm(M @ x - b) <= 1e-10 * np.linalg.norm(b)
        y = lin.solve_scaled(b)  # (D M D)^-1 b
        assert np.linalg.norm(lin.D * (M @ (lin.D * y)) - b) <= 1e-10 * np.linalg.norm(b)
    # a new pattern starts over with COLAMD
    third = _factor(_Asm(360, 300), sp.csr_matrix(K2.toarray()), stats)
    assert third.perm is None
