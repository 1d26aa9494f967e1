"""Newton steps solved by GMRES preconditioned with an older factorisation (``NewtonOptions.krylov``), and the
SuperLU column order of a pattern, computed once (COLAMD) and reused by its later factorisations.

References: the residual of the linear system itself (computed here with the matrix), SuperLU's own
permutation (``SuperLU.perm_c``) of the first factorisation, and the same nested solve with every Newton step
factorised (the same discrete problem, so the two agree to the Newton tolerance).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from softridge.fem import solution, solve
from softridge.fem.solver import _factor, _krylov, _Stats
from softridge.scene import PAPER_SCENE


class _Asm:  # what _factor reads of an assembler
    def __init__(self, n, n_u):
        self.free, self.n_u = np.arange(n), n_u


def _saddle(n_u, n_p, seed):
    """A sparse u-p matrix [[A, B^T], [B, 0]] (A symmetric positive definite) and a perturbed copy."""
    rng = np.random.default_rng(seed)
    A = sp.random(n_u, n_u, density=0.02, random_state=rng)
    A = A @ A.T + sp.identity(n_u) * 4.0
    B = sp.random(n_p, n_u, density=0.05, random_state=rng)
    K = sp.bmat([[A, B.T], [B, None]], format="csr")
    dK = sp.diags(np.r_[0.3 * rng.random(20), np.zeros(n_u + n_p - 20)])  # a low-rank change of the tangent
    return K, (K + dK).tocsr()


def test_gmres_with_an_older_factorisation_solves_the_new_system():
    K_old, K_new = _saddle(300, 60, 0)
    stats = _Stats()
    lin = _factor(_Asm(360, 300), K_old, stats)
    b = np.random.default_rng(1).standard_normal(360)
    dx = _krylov(K_new, lin, b, 1e-10, 40, stats)
    assert dx is not None
    assert np.linalg.norm(lin.D * (K_new @ dx - b)) <= 1e-10 * np.linalg.norm(lin.D * b)
    assert 1 < stats.krylov_steps <= 22  # a rank-20 change: GMRES ends after about 21 iterations
    assert _krylov(K_new, lin, b, 1e-10, 3, stats) is None  # not converged: the caller factorises


def test_full_load_newton_with_gmres_gives_the_factorised_solution(monkeypatch):
    scene = PAPER_SCENE.replace(stretch=0.75, gamma_l=2 * 0.8 * PAPER_SCENE.gamma_s)
    ref = solve(scene, refinement=1, error_estimate=False)
    assert ref.timings["krylov_iterations"] == 0  # level 1 (3.7k unknowns) is below KRYLOV_MIN_DOFS
    assert ref.timings["levels"][-1]["factorisations"] == 2
    monkeypatch.setattr(solution, "KRYLOV_MIN_DOFS", 0)
    r = solve(scene, refinement=1, error_estimate=False)
    lv = r.timings["levels"]
    assert lv[-1]["krylov_iterations"] >= 1 and lv[-1]["factorisations"] == 1
    assert lv[0]["factorisations"] == ref.timings["levels"][0]["factorisations"]  # level 0's continuation unchanged
    assert r.theta == pytest.approx(ref.theta, rel=1e-9)
    assert r.angle_at(1e-6) == pytest.approx(ref.angle_at(1e-6), rel=1e-9)
    assert r.height == pytest.approx(ref.height, rel=1e-9)


def test_later_factorisations_of_a_pattern_reuse_the_first_order_and_solve_their_systems():
    K, _ = _saddle(300, 60, 0)
    rng = np.random.default_rng(2)
    K2 = sp.csr_matrix((K.data * (1.0 + 0.3 * rng.random(K.nnz)), K.indices, K.indptr), shape=K.shape)
    stats = _Stats()
    first = _factor(_Asm(360, 300), K, stats)
    assert first.perm is None  # COLAMD on the first matrix of the pattern
    second = _factor(_Asm(360, 300), K2, stats)  # same pattern (the assembler keeps one indptr array)
    np.testing.assert_array_equal(second.perm, np.argsort(first.lu.perm_c))
    assert second.lu.perm_c.tolist() == list(range(360))  # NATURAL on the matrix taken in that order
    b = rng.standard_normal(360)
    for M, lin in ((K, first), (K2, second)):
        assert np.linalg.norm(M @ lin.solve(b) - b) <= 1e-10 * np.linalg.norm(b)
        y = lin.solve_scaled(b)  # (D M D)^-1 b
        assert np.linalg.norm(lin.D * (M @ (lin.D * y)) - b) <= 1e-10 * np.linalg.norm(b)
    assert _factor(_Asm(360, 300), K2.copy(), stats).perm is None  # another pattern array: COLAMD again
