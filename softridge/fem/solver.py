"""Newton's method with a residual-only line search and chord steps, and load continuation in gamma_l.

Newton at fixed load.  The tangent K is assembled only at accepted iterates.  The linear system is solved
with the symmetric diagonal scaling D K D (D from |diag K| on the displacement block and from the
Schur-complement diagonal sum_j K_pj^2 / K_jj on the pressure block) by SuperLU (COLAMD ordering, once
per sparsity pattern, :class:`_Linear`; symmetric mode: the pattern is symmetric, the values nearly so).
The line search backtracks on the merit ||D R|| with residual-only evaluations; a trial state with
det F <= 0 anywhere (checked inside the compiled element loop) is rejected.  When a full step contracts the
merit by at least ``chord_contraction`` the next step reuses the same factorisation (a chord step: no assembly
of K, no factorisation); a chord step that does not contract as well is undone by assembling and factorising
the tangent at the current iterate.

With ``NewtonOptions.krylov`` a new tangent is not factorised at once: the step is first solved by GMRES on
the scaled system, right-preconditioned with the latest factorisation (:func:`_krylov`; the tangent changes
little between the iterates of one Newton solve, mostly near the tip, so a few iterations suffice), and the
tangent is factorised only when GMRES does not reach its tolerance in ``krylov_maxiter`` iterations
(``softridge.fem.solution`` uses it on the large levels of the nested solve, ``KRYLOV_MIN_DOFS``).  The
tolerance follows the Newton residual (an inexact Newton method): ``krylov_rtol`` near convergence, up to
``krylov_forcing`` while the normalised residual is above 10 ``krylov_forcing`` (the damped first iterations
on the finest level from the coarser level's state at gamma_l/2gamma_s = 0.9, lam = 1.25: 52 instead of 68
GMRES iterations; benchmarks/README.md, "FEM speed (session 7)").

Convergence is measured on two normalised residuals: the displacement residual divided by the capillary
force scale F_ref = (contact-line length) gamma_s (N), and the incompressibility residual of each
pressure node divided by its lumped volume (a volumetric strain).  A state is accepted only when both
are below ``rtol``.

Continuation in the load fraction t = gamma_l / gamma_l(scene): the predictor for the next step is the
best admissible of the secant extrapolation of the last two converged states, the tangent (Euler) step
with the last factorisation and the last converged state itself (by the residual at the new load); the
next step length follows the Newton work of the last one (x2 after <= 3 iterations, x1.5 after <= 5, x0.7
after > 10; the first contraction is a poor guide here, as it is set by the det F > 0 limit of the line
search near the tip), or, with ``cautious`` (:data:`CAUTIOUS`), only x1.5 after <= 5; a step whose Newton fails with the merit ||D R|| is retried once with the 2-norm of
the normalised residuals as the merit, then halved and retried from the last converged state.  Failures
raise :class:`FemConvergenceError` with the residual history, a diagnosed ``reason`` and the last
converged ``state`` (so a caller may continue from it, e.g. with another tip treatment).

``NewtonOptions.linear_solver = "pardiso"`` factorises with PARDISO (pypardiso) instead, its analysis of the
fixed pattern done once.  The fields ``tangent_predictor``, ``predictor_merit``, ``symmetric_mode`` and
``stagnation`` are switches measured on the paper's scene (benchmarks/README.md): none wins at every stretch,
the defaults are the settings above.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["FemConvergenceError", "NewtonOptions", "newton", "continuation", "REASONS", "CAUTIOUS"]

REASONS = {
    "inversion": "element inversion (det F <= 0 at every line-search trial)",
    "line search": "line search (residual not reduced along the Newton direction)",
    "iterations": "no convergence within the Newton iteration limit",
    "linear solve": "singular or non-finite linear system",
    "time": "time budget max_time exhausted",
}
"""Diagnosed failure categories (``FemConvergenceError.reason`` and each history entry's ``kind``)."""


class FemConvergenceError(RuntimeError):
    """Newton / continuation failure.

    Attributes
    ----------
    history : list of dict
        Every Newton attempt: ``load_fraction``, ``residuals``, ``reason`` (text), ``kind`` (a key of
        :data:`REASONS`, or "converged").
    reason : str
        Diagnosed cause of the final failure (a key of :data:`REASONS`, possibly with details).
    load_fraction : float
        Last converged load fraction.
    state : ndarray or None
        Last converged state vector (at ``load_fraction``).
    """

    def __init__(self, message, history, *, reason="", load_fraction=0.0, state=None, history_start=0):
        super().__init__(message)
        self.history = history
        self.history_start = history_start
        self.reason = reason
        self.load_fraction = load_fraction
        self.state = state


@dataclass
class NewtonOptions:
    rtol: float = 1e-9
    max_iter: int = 25
    max_backtracks: int = 10
    initial_step: float = 0.125
    min_step: float = 1e-4
    max_step: float = 0.5
    deadline: float = math.inf  # time.perf_counter() value after which the solve gives up
    chord_contraction: float = 0.25  # reuse the factorisation after a full step with merit ratio below this
    secant: bool = True  # offer the secant predictor
    cautious: bool = False  # step growth x1.5 after <= 5 iterations only
    tangent_predictor: bool = True  # offer the tangent (Euler) predictor with the latest factorisation
    predictor_merit: str = "max"  # rank the predictors by the max ("max") or 2-norm ("l2") normalised residual
    symmetric_mode: bool = True  # SuperLU symmetric mode (diagonal pivots preferred, threshold 0.1)
    linear_solver: str = "superlu"  # or "pardiso" (pypardiso; see pardiso_available)
    stagnation: int = 0  # from this iteration on, give up when 4 iterations did not halve the best residual (0: off)
    krylov: bool = False  # a new tangent is first solved by GMRES preconditioned with the latest factorisation
    krylov_rtol: float = 1e-4  # its relative residual in the scaled norm ||D (K dx + R)|| / ||D R||, at least
    krylov_forcing: float = 1e-2  # ... and up to min(this, 0.1 x the normalised Newton residual) far from convergence
    krylov_maxiter: int = 12  # GMRES iterations before the tangent is factorised after all


CAUTIOUS = {"secant": False, "cautious": True, "chord_contraction": 0.0, "max_backtracks": 12}
"""NewtonOptions overrides for the untied sliding tip (``softridge.fem.solution``): no secant predictor,
cautious step growth, no chord steps, 12 backtracks; the tangent predictor stays on.  Measured on the paper's
scene: with them the untied tip reaches the full load at lam = 0.75 and 1 without a stall, without them it
stalls near gamma_l/2gamma_s = 0.52; for the tied tip they cost 1.7-3x more factorisations (lam = 1.5, 2), so
the tied tip runs without them.  With the tangent predictor (taken where its residual is lower than the
previous state's) level 0 of the nested solve needs 53 / 65 / 92 factorisations at lam = 0.75 / 1 /
gamma_l/2gamma_s = 0.9 and no tip switch, against 138 / 176 / 391 without it, the same values to the Newton
tolerance; chord steps on top of it bring the stalls back (benchmarks/README.md, "Level-0 continuation
(session 6)")."""


@dataclass
class _Stats:
    solve: float = 0.0
    factor_count: int = 0
    newton_iterations: int = 0
    chord_iterations: int = 0
    krylov_iterations: int = 0  # Newton iterations solved by GMRES with an older factorisation
    krylov_steps: int = 0  # GMRES iterations (one triangular solve and one product with K each)
    history: list = field(default_factory=list)
    lin: object = None  # last factorisation (_Linear)
    checkpoints: list = field(default_factory=list)  # (load fraction, state) of converged steps
    pardiso: dict = None  # {pattern key: _Pardiso} of the PARDISO backend
    csc: _CscMap = None  # the pattern's CSC map and its SuperLU order (_csc_map)




class _Failure(Exception):
    def __init__(self, kind, detail, hist):
        super().__init__(detail)
        self.kind, self.detail, self.hist = kind, detail, hist


def _norm2(v):
    """2-norm without BLAS (a threaded BLAS dot on a shared machine costs milliseconds per call)."""
    return math.sqrt(float(np.sum(v * v)))


def _norms(asm, R, f_ref):
    Ru = R[: asm.n_u][~asm.fixed[: asm.n_u]]
    Rp = R[asm.n_u:] / asm.p_volume
    return max(float(np.max(np.abs(Ru)) / f_ref) if Ru.size else 0.0, float(np.max(np.abs(Rp))))


class _Pardiso:
    """PARDISO (pypardiso, MKL) on one fixed sparsity pattern: the analysis once, then the numerical
    factorisation (phase 22) and the solves (phase 33) of each new set of values (benchmarks/fem_solvers.py).
    Uses pypardiso's ``set_phase`` / ``_call_pardiso``; one live factorisation per pattern."""

    def __init__(self, A):
        import pypardiso

        self.ps = pypardiso.PyPardisoSolver(mtype=11)
        self.key = (A.shape, A.indptr.tobytes(), A.indices.tobytes())
        self.ps.set_phase(11)
        self.ps._call_pardiso(A, np.zeros(A.shape[0]))
        self.A = A

    def factor(self, A):
        self.A = A
        self.ps.set_phase(22)
        self.ps._call_pardiso(A, np.zeros(A.shape[0]))

    def solve(self, b):
        self.ps.set_phase(33)
        return self.ps._call_pardiso(self.A, b)


def pardiso_available() -> bool:
    """Whether pypardiso imports (the optional PARDISO backend of :class:`NewtonOptions`)."""
    try:
        import pypardiso  # noqa: F401
    except ImportError:
        return False
    return True


class _Linear:
    """Scaled LU factorisation of the free-dof tangent: solve(b) = K^-1 b.

    SuperLU in symmetric mode orders the columns (and rows) of the first matrix of a pattern by COLAMD, which
    depends on the pattern only; every later factorisation of that pattern takes the matrix in that order
    with the NATURAL ordering (the same permutation without recomputing it: 13-33 % of a factorisation of the
    tangents of the paper's scene, benchmarks/README.md, "FEM speed (session 7)")."""

    def __init__(self, K, n_u_free, stats, symmetric=True, backend="superlu"):
        from ._numba_bulk import scaled_csc

        t0 = time.perf_counter()
        K = K.tocsr()
        csc = stats.csc
        if csc is None or csc.csr_indptr is not K.indptr:  # the assembler's pattern keeps its indptr array
            csc = _csc_map(K, None)
        elif csc.perm is None and csc.order is not None:  # the pattern's second factorisation: the first one's order
            csc = _csc_map(K, csc.order)
        stats.csc = csc
        perm = csc.perm
        D, data = scaled_csc(K.data, K.indices, K.indptr, n_u_free, csc.to_csc)
        if not np.all(np.isfinite(D[:n_u_free])):
            raise np.linalg.LinAlgError("zero diagonal in the displacement block")
        # D K D on the fixed pattern (no sparse products), in CSC order (permuted by ``perm`` once known)
        Kc = sp.csc_matrix((data, csc.indices, csc.indptr), shape=K.shape)
        self._pardiso = None
        self.perm = None
        if backend == "pardiso":
            Ks = Kc.tocsr()
            key = (Ks.shape, Ks.indptr.tobytes(), Ks.indices.tobytes())
            pd = stats.pardiso.get(key) if stats.pardiso is not None else None
            if pd is None:
                pd = _Pardiso(Ks)
                stats.pardiso = {key: pd}
            pd.factor(Ks)
            self._pardiso = pd
        elif symmetric:
            opts = {"diag_pivot_thresh": 0.1, "options": {"SymmetricMode": True}}
            if perm is None:
                self.lu = spla.splu(Kc, permc_spec="COLAMD", **opts)
                stats.csc = csc._replace(order=np.argsort(self.lu.perm_c))  # the order of the next factorisations
            else:
                self.lu = spla.splu(Kc, permc_spec="NATURAL", **opts)
                self.perm = perm
        else:
            self.lu = spla.splu(Kc, permc_spec="COLAMD")
        self.D = D
        stats.factor_count += 1
        stats.solve += time.perf_counter() - t0
        self._stats = stats

    def solve(self, b):
        t0 = time.perf_counter()
        y = self.D * self.solve_scaled(self.D * b)
        self._stats.solve += time.perf_counter() - t0
        if not np.all(np.isfinite(y)):
            raise np.linalg.LinAlgError("non-finite solution of the linear system")
        return y

    def solve_scaled(self, b):
        """(D K D)^-1 b with the factorised scaled matrix (no D on either side)."""
        if self._pardiso is not None:
            return self._pardiso.solve(b)
        if self.perm is None:
            return self.lu.solve(b)
        z = np.empty_like(b)
        z[self.perm] = self.lu.solve(b[self.perm])
        return z

    def merit(self, R, free):
        """||D R_free||: the line-search merit (an energy-like norm of the residual)."""
        return _norm2(self.D * R[free])


class _CscMap(NamedTuple):
    """The CSC layout of a CSR pattern (:func:`_csc_map`)."""

    csr_indptr: np.ndarray  # the CSR pattern's indptr (identifies the pattern)
    to_csc: np.ndarray  # CSR position of each CSC value
    indices: np.ndarray  # CSC row indices
    indptr: np.ndarray  # CSC indptr
    perm: np.ndarray | None  # the order the rows and columns are taken in (None: as they are)
    order: np.ndarray | None  # the SuperLU order of the pattern, once known


def _csc_map(K, perm) -> _CscMap:
    """The CSC layout of the pattern of the CSR matrix ``K``, its rows and columns taken in the order ``perm``
    (None: as they are)."""
    P = sp.csr_matrix((np.arange(K.nnz, dtype=float), K.indices, K.indptr), shape=K.shape)
    if perm is not None:
        P = P[perm][:, perm]
    P = P.tocsc()
    return _CscMap(K.indptr, P.data.astype(np.int64), P.indices, P.indptr, perm, perm)


def _krylov(K, lin, b, rtol, maxiter, stats):
    """dx with K dx = b by GMRES on the scaled system (D K D) y = D b, dx = D y, right-preconditioned with an
    older factorisation ``lin`` of the same pattern (its D); None if ||D (K dx - b)|| > rtol ||D b|| after
    ``maxiter`` iterations or on a non-finite value."""
    t0 = time.perf_counter()
    D = lin.D
    r0 = D * b
    beta = _norm2(r0)
    if beta == 0.0:
        return np.zeros_like(b)
    n = len(b)
    V = np.empty((maxiter + 1, n))
    Z = np.empty((maxiter, n))
    H = np.zeros((maxiter + 1, maxiter))
    V[0] = r0 / beta
    e1 = np.zeros(maxiter + 1)
    e1[0] = beta
    out = None
    for j in range(maxiter):
        Z[j] = lin.solve_scaled(V[j])
        w = D * (K @ (D * Z[j]))
        for i in range(j + 1):  # modified Gram-Schmidt
            H[i, j] = float(np.sum(V[i] * w))
            w -= H[i, j] * V[i]
        H[j + 1, j] = _norm2(w)
        y = np.linalg.lstsq(H[: j + 2, : j + 1], e1[: j + 2], rcond=None)[0]
        res = _norm2(e1[: j + 2] - H[: j + 2, : j + 1] @ y)
        stats.krylov_steps += 1
        if not math.isfinite(res):
            break
        if res <= rtol * beta or H[j + 1, j] <= 1e-14 * beta:
            out = D * (y @ Z[: j + 1])
            break
        V[j + 1] = w / H[j + 1, j]
    stats.solve += time.perf_counter() - t0
    return out if out is not None and np.all(np.isfinite(out)) else None


def _factor(asm, K, stats, symmetric=True, backend="superlu"):
    try:
        return _Linear(K, int(np.count_nonzero(asm.free < asm.n_u)), stats, symmetric, backend)
    except (np.linalg.LinAlgError, RuntimeError) as exc:
        raise _Failure("linear solve", f"factorisation failed: {exc}", []) from None


def _residual(asm, x, load):
    """(R, admissible) from a residual-only evaluation; R is None where the surface degenerates."""
    try:
        R, _, parts = asm.evaluate(x, load, tangent=False)
    except FloatingPointError:
        return None, False
    return R, parts["margin"] > 0.0 and bool(np.all(np.isfinite(R)))


def _normalised_merit(asm, R, f_ref):
    """2-norm of the normalised residuals (displacement / F_ref, constraint / lumped volume)."""
    Ru = R[: asm.n_u][~asm.fixed[: asm.n_u]] / f_ref
    Rp = R[asm.n_u:] / asm.p_volume
    return math.sqrt(float(np.sum(Ru * Ru) + np.sum(Rp * Rp)))


def newton(asm, x0, load, opts: NewtonOptions, stats: _Stats, f_ref, *, merit="scaled"):
    """Newton iterations at fixed load from ``x0``.  Returns (x, residual history, iterations, theta0):
    theta0 = merit ratio of the first iteration (1 if already converged).  Raises _Failure.

    ``merit``: "scaled" (||D R||, D the solve's scaling) or "normalised" (:func:`_normalised_merit`)."""
    if merit == "scaled":
        def meritf(lin, R):
            return lin.merit(R, asm.free)
    else:
        def meritf(lin, R):
            return _normalised_merit(asm, R, f_ref)
    x = x0.copy()
    R, K, _ = asm.evaluate(x, load)
    res = _norms(asm, R, f_ref)
    hist = [res]
    lin = last_lin = None  # last_lin: the latest factorisation (for the tangent predictor)
    theta0 = 1.0
    it = 0
    while True:
        if res <= opts.rtol and (it > 0 or res <= 0.01 * opts.rtol):
            if lin is None and opts.tangent_predictor:
                lin = last_lin
            stats.lin = lin if lin is not None else stats.lin
            return x, hist, it, theta0
        if it >= opts.max_iter:
            raise _Failure("iterations", f"no convergence in {opts.max_iter} iterations", hist)
        if opts.stagnation and it >= opts.stagnation and min(hist[-4:]) > 0.5 * min(hist[:-4]):
            raise _Failure("iterations", f"no progress in the last 4 of {it} iterations", hist)
        if time.perf_counter() > opts.deadline:
            raise _Failure("time", "time budget exhausted", hist)
        chord = lin is not None and K is None
        dx = krylov = None
        if lin is None or not chord:
            if K is None:
                _, K, _ = asm.evaluate(x, load)
            if opts.krylov and last_lin is not None:  # the new tangent, preconditioned by the last factorisation
                tol = max(opts.krylov_rtol, min(opts.krylov_forcing, 0.1 * res))  # an inexact Newton step far off
                dx = _krylov(K, last_lin, -R[asm.free], tol, opts.krylov_maxiter, stats)
                krylov = dx is not None
            if dx is None:
                try:
                    lin = last_lin = _factor(asm, K, stats, opts.symmetric_mode, opts.linear_solver)
                except _Failure as f:
                    raise _Failure(f.kind, f.detail, hist) from None
            else:
                lin = last_lin
        try:
            if dx is None:
                dx = lin.solve(-R[asm.free])
        except np.linalg.LinAlgError as exc:
            raise _Failure("linear solve", str(exc), hist) from None
        m0 = meritf(lin, R)
        step, accepted, n_inverted, n_trials = 1.0, False, 0, 0
        for _ in range(1 if chord else opts.max_backtracks):
            xt = x.copy()
            xt[asm.free] += step * dx
            Rt, ok = _residual(asm, xt, load)
            n_trials += 1
            if not ok:
                n_inverted += 1
            else:
                mt = meritf(lin, Rt)
                if mt < (1.0 - 1e-4 * step) * m0 or _norms(asm, Rt, f_ref) <= 1e-3 * opts.rtol:
                    accepted = True
                    break
            step *= 0.5
        if chord and (not accepted or mt > opts.chord_contraction * m0):
            # the frozen tangent no longer contracts well enough: assemble and factorise at x, redo the step
            if accepted:
                x, R = xt, Rt
                res = _norms(asm, R, f_ref)
                hist.append(res)
                stats.chord_iterations += 1
                it += 1
            K, lin = None, None
            R, K, _ = asm.evaluate(x, load)
            continue
        if not accepted:
            if n_inverted == n_trials:
                raise _Failure("inversion", REASONS["inversion"], hist)
            raise _Failure("line search", REASONS["line search"] + f" ({n_inverted} of {n_trials} trials "
                           f"inverted elements)", hist)
        if it == 0:
            theta0 = mt / m0 if m0 > 0 else 0.0
        x, R = xt, Rt
        res = _norms(asm, R, f_ref)
        hist.append(res)
        it += 1
        if chord:
            stats.chord_iterations += 1
        elif krylov:
            stats.krylov_iterations += 1
        else:
            stats.newton_iterations += 1
        if step == 1.0 and mt <= opts.chord_contraction * m0:
            K = None  # next iteration: chord step with this factorisation
        else:
            K, lin = None, None
            R, K, _ = asm.evaluate(x, load)


def _predictors(asm, x, x_prev, t, t_prev, t_new, gamma_l, stats, secant=True):
    """Candidate starting points for the step t -> t_new: secant, tangent (Euler), the last state."""
    out = []
    if x_prev is not None and t > t_prev and secant:
        out.append(("secant", x + (t_new - t) / (t - t_prev) * (x - x_prev)))
    if stats.lin is not None:
        try:
            xe = x.copy()
            xe[asm.free] += (t_new - t) * stats.lin.solve(gamma_l * asm.f_unit[asm.free])
            out.append(("tangent", xe))
        except np.linalg.LinAlgError:
            pass
    out.append(("previous", x))
    return out


def continuation(asm, gamma_l, opts: NewtonOptions, *, f_ref, progress=None, x0=None, t0=0.0,
                 stats: _Stats | None = None, max_cuts=None, t_end=1.0, inversion_stop=None):
    """Load continuation in gamma_l from ``x0`` at load fraction ``t0`` (default: the base state u = 0,
    P = mu/lam^4 at t = 0) to the load fraction ``t_end`` (default: the full load ``gamma_l``; module
    docstring).

    ``max_cuts``: give up after that many consecutive failed attempts (default: only below ``min_step``);
    ``inversion_stop``: give up at the first element inversion once the converged load fraction is at least
    that (the next, finer level of :func:`~softridge.fem.solution._nested` takes the rest).

    Returns (x, stats, steps) where ``steps`` is a list of dicts (load_fraction, iterations, residuals,
    predictor).  Raises :class:`FemConvergenceError` (with ``state`` = last converged state).
    """
    stats = _Stats() if stats is None else stats
    history_start = len(stats.history)
    x = asm.base_state() if x0 is None else x0.copy()
    t, dt = float(t0), opts.initial_step
    x_prev, t_prev = None, t
    steps = []
    if gamma_l == 0.0 or t >= 1.0:
        try:
            x, hist, it, _ = newton(asm, x, gamma_l * min(t, 1.0), opts, stats, f_ref)
        except _Failure as fail:
            stats.history.append({"load_fraction": t, "residuals": fail.hist, "reason": fail.detail,
                                  "kind": fail.kind})
            raise FemConvergenceError(f"Newton failed at load fraction {min(t, 1.0):.6g}: {fail.detail}",
                                      stats.history, reason=fail.kind, load_fraction=t, state=x) from None
        steps.append({"load_fraction": 1.0, "iterations": it, "residuals": hist, "predictor": "previous"})
        return x, stats, steps
    last_kind = ""
    cuts = 0
    while t < t_end:
        dt = min(dt, t_end - t)
        t_new = t + dt
        if t_end - t_new < 1e-12:
            t_new = t_end
        load = t_new * gamma_l
        best = None
        for name, xp in _predictors(asm, x, x_prev, t, t_prev, t_new, gamma_l, stats, secant=opts.secant):
            Rp, ok = _residual(asm, xp, load)
            if not ok:
                continue
            m = _norms(asm, Rp, f_ref) if opts.predictor_merit == "max" else _normalised_merit(asm, Rp, f_ref)
            if best is None or m < best[0]:
                best = (m, name, xp, Rp)
        try:
            if best is None:
                raise _Failure("inversion", "no admissible predictor", [])
            try:
                xn, hist, it, theta0 = newton(asm, best[2], load, opts, stats, f_ref)
            except _Failure as fail:
                if fail.kind not in ("line search", "iterations"):
                    raise
                # the same step again with the other line-search merit before cutting the step
                stats.history.append({"load_fraction": t_new, "residuals": fail.hist, "kind": fail.kind,
                                      "reason": fail.detail + " (scaled merit; retried with the normalised one)"})
                xn, hist, it, theta0 = newton(asm, best[2], load, opts, stats, f_ref, merit="normalised")
        except _Failure as fail:
            last_kind = fail.kind
            stats.history.append({"load_fraction": t_new, "residuals": fail.hist, "reason": fail.detail,
                                  "kind": fail.kind})
            if fail.kind == "time":
                raise FemConvergenceError(
                    f"time budget exhausted at gamma_l fraction {t:.6g} (trying {t_new:.6g})", stats.history,
                    reason="time", load_fraction=t, state=x,
                    history_start=history_start) from None
            dt *= 0.5
            cuts += 1
            if dt < opts.min_step:
                limit = f"step {dt:.3g} < min_step {opts.min_step}"
            elif max_cuts is not None and cuts >= max_cuts:
                limit = f"{cuts} consecutive step cuts"
            elif inversion_stop is not None and fail.kind == "inversion" and t >= inversion_stop:
                limit = f"inversion past gamma_l fraction {inversion_stop:.3g}"
            else:
                continue
            raise FemConvergenceError(
                f"load continuation failed at gamma_l fraction {t_new:.6g} ({limit}): {fail.detail}",
                stats.history, reason=last_kind, load_fraction=t, state=x, history_start=history_start) from None
        cuts = 0
        stats.history.append({"load_fraction": t_new, "residuals": hist, "reason": "converged",
                              "kind": "converged"})
        steps.append({"load_fraction": t_new, "iterations": it, "residuals": hist, "predictor": best[1]})
        x_prev, t_prev, x, t = x, t, xn, t_new
        stats.checkpoints.append((t, x))
        if opts.cautious:
            dt = dt * (1.5 if it <= 5 else 1.0)
        else:
            dt = dt * (2.0 if it <= 3 else 1.5 if it <= 5 else 1.0 if it <= 10 else 0.7)
        dt = min(max(dt, opts.min_step), opts.max_step)
        if progress is not None:
            remaining = math.ceil(max(0.0, 1.0 - t) / dt) if t < 1.0 else 0
            progress(len(steps), len(steps) + remaining, t)
    return x, stats, steps
