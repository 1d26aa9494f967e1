"""Newton's method with symmetric diagonal scaling and back-tracking, and load continuation in gamma_l.

Line search: back-tracking on the merit ||D R|| (D the symmetric diagonal scaling of the solve); a load step
whose Newton iterations fail with it is retried once with the plain normalised residual 2-norm before the
step is cut.  Convergence is measured on two normalised residuals: the displacement residual divided by the total
capillary force scale F_ref = 2 pi rho gamma_s (N), and the incompressibility residual of each pressure
node divided by its lumped volume (a volumetric strain).  A state is accepted only when both are below
``rtol``; anything else raises :class:`FemConvergenceError` with the residual history.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = ["FemConvergenceError", "NewtonOptions", "newton", "continuation"]


class FemConvergenceError(RuntimeError):
    """Newton / continuation failure.  ``history`` holds the residual norms of every attempt:
    a list of dicts ``{"load_fraction", "residuals", "reason"}``."""

    def __init__(self, message, history):
        super().__init__(message)
        self.history = history


@dataclass
class NewtonOptions:
    rtol: float = 1e-9
    max_iter: int = 25
    max_backtracks: int = 12
    initial_step: float = 0.125
    min_step: float = 1e-4
    max_step: float = 0.5
    merit: str = "scaled"  # line-search merit ||D R|| ("scaled"), or the normalised 2-norm ("normalised")


@dataclass
class _Stats:
    solve: float = 0.0
    factor_count: int = 0
    history: list = field(default_factory=list)
    last_solve: object = None
    last_scaling: object = None


def _norms(asm, R, f_ref):
    Ru = R[: asm.n_u][~asm.fixed[: asm.n_u]]
    Rp = R[asm.n_u:] / asm.p_volume
    return float(np.max(np.abs(Ru)) / f_ref) if Ru.size else 0.0, float(np.max(np.abs(Rp)))


def _merit(asm, R, f_ref, D=None):
    """Line-search merit: ||D R_free|| with the solve's diagonal scaling D (an energy-like norm) if given,
    else the 2-norm of the normalised residuals."""
    if D is not None:
        return float(np.linalg.norm(D * R[asm.free]))
    Ru = R[: asm.n_u][~asm.fixed[: asm.n_u]] / f_ref
    Rp = R[asm.n_u:] / asm.p_volume
    return math.sqrt(float(Ru @ Ru + Rp @ Rp))


def _scaled_solve(K, rhs, n_u_free, stats):
    """Solve K dx = rhs with the symmetric diagonal scaling D K D (D from |diag K| on the displacement
    block and from the Schur-complement diagonal sum_j K_pj^2 / K_jj on the pressure block)."""
    t0 = time.perf_counter()
    d = np.abs(K.diagonal())
    du = d[:n_u_free]
    if np.any(du <= 0):
        raise np.linalg.LinAlgError("zero diagonal in the displacement block")
    Kp = K[n_u_free:, :n_u_free]
    sp_ = np.asarray((Kp.multiply(Kp)) @ (1.0 / du)).ravel()
    sp_ = np.where(sp_ > 0, sp_, 1.0)
    D = 1.0 / np.sqrt(np.concatenate([du, sp_]))
    Ds = sp.diags(D)
    Ks = (Ds @ K @ Ds).tocsc()
    lu = spla.splu(Ks, permc_spec="COLAMD")
    y = lu.solve(D * rhs)
    stats.solve += time.perf_counter() - t0
    stats.factor_count += 1
    if not np.all(np.isfinite(y)):
        raise np.linalg.LinAlgError("non-finite solution of the linear system")
    stats.last_solve = lambda b: D * lu.solve(D * b)  # reused by the continuation predictor
    stats.last_scaling = D
    return D * y


def newton(asm, x0, load, opts: NewtonOptions, stats: _Stats, f_ref):
    """Newton iterations at fixed load.  Returns (x, residual history, n_iter) or raises _NewtonFailure."""
    x = x0.copy()
    R, K, _ = asm.evaluate(x, load)
    nu, np_ = _norms(asm, R, f_ref)
    hist = [max(nu, np_)]
    n_u_free = int(np.count_nonzero(asm.free < asm.n_u))
    for it in range(opts.max_iter):
        if max(nu, np_) <= opts.rtol and it > 0:
            return x, hist, it
        if max(nu, np_) <= 0.01 * opts.rtol:  # already converged (e.g. exact base state)
            return x, hist, it
        try:
            dx = _scaled_solve(K, -R[asm.free], n_u_free, stats)
        except (np.linalg.LinAlgError, RuntimeError) as exc:
            raise _NewtonFailure(f"linear solve failed: {exc}", hist) from None
        D = stats.last_scaling if opts.merit == "scaled" else None
        m0 = _merit(asm, R, f_ref, D)
        step = 1.0
        for _ in range(opts.max_backtracks):
            xt = x.copy()
            xt[asm.free] += step * dx
            if asm.admissible(xt):
                try:
                    Rt, Kt, _ = asm.evaluate(xt, load)
                except FloatingPointError:
                    Rt = None
                if Rt is not None and np.all(np.isfinite(Rt)):
                    mt = _merit(asm, Rt, f_ref, D)
                    if mt < (1.0 - 1e-4 * step) * m0 or mt < 1e-3 * opts.rtol:
                        break
            step *= 0.5
        else:
            raise _NewtonFailure("back-tracking failed (residual not reduced or det F <= 0)", hist)
        x, R, K = xt, Rt, Kt
        nu, np_ = _norms(asm, R, f_ref)
        hist.append(max(nu, np_))
    if max(nu, np_) <= opts.rtol:
        return x, hist, opts.max_iter
    raise _NewtonFailure(f"no convergence in {opts.max_iter} iterations", hist)


class _NewtonFailure(Exception):
    def __init__(self, reason, hist):
        super().__init__(reason)
        self.reason, self.hist = reason, hist


def continuation(asm, gamma_l, opts: NewtonOptions, *, f_ref, progress=None):
    """Load continuation in gamma_l from the base state (u = 0, P = mu/lam^4) to ``gamma_l``.

    Adaptive steps in the load fraction t: grow by 1.5 after an easy step (<= 5 iterations), halve on a
    failure (restarting from the last converged state) down to ``opts.min_step``.  A secant predictor
    (Euler step with the last factorised tangent) is used when admissible and better than none.

    Returns (x, stats, steps) where ``steps`` is a list of dicts (load_fraction, iterations, residuals).
    """
    stats = _Stats()
    x = asm.base_state()
    t, dt = 0.0, opts.initial_step
    x_prev = None  # last converged state (the predictor needs one)
    steps = []
    use_predictor = True
    alt_opts = dataclasses.replace(opts, merit="normalised")
    if gamma_l == 0.0:
        x, hist, it = _run(asm, x, 0.0, opts, stats, f_ref, 0.0)
        steps.append({"load_fraction": 1.0, "iterations": it, "residuals": hist})
        return x, stats, steps
    while t < 1.0:
        dt = min(dt, 1.0 - t)
        t_new = t + dt
        if 1.0 - t_new < 1e-12:
            t_new = 1.0
        x0 = x
        if x_prev is not None and use_predictor and stats.last_solve is not None:
            # Euler predictor dx/dt = K^-1 gamma_l f (K from the last Newton iteration of the previous step)
            xp = x.copy()
            xp[asm.free] += (t_new - t) * stats.last_solve(gamma_l * asm.f_unit[asm.free])
            if asm.admissible(xp):
                m_p = _merit(asm, asm.evaluate(xp, t_new * gamma_l, tangent=False)[0], f_ref)
                m_0 = _merit(asm, asm.evaluate(x, t_new * gamma_l, tangent=False)[0], f_ref)
                if m_p < m_0:
                    x0 = xp
        try:
            try:
                xn, hist, it = newton(asm, x0, t_new * gamma_l, opts, stats, f_ref)
            except _NewtonFailure as fail:
                if opts.merit != "scaled":
                    raise
                # same step again with the other line-search merit before cutting the step
                stats.history.append({"load_fraction": t_new, "residuals": fail.hist,
                                      "reason": fail.reason + " (scaled merit; retrying with normalised)"})
                xn, hist, it = newton(asm, x0, t_new * gamma_l, alt_opts, stats, f_ref)
        except _NewtonFailure as fail:
            stats.history.append({"load_fraction": t_new, "residuals": fail.hist, "reason": fail.reason})
            use_predictor = False  # retry the smaller step from the last converged state
            dt *= 0.5
            if dt < opts.min_step:
                err = FemConvergenceError(
                    f"load continuation failed at gamma_l fraction {t_new:.6g} (step {dt:.3g} < min_step "
                    f"{opts.min_step}): {fail.reason}", stats.history)
                err.load_fraction = t
                raise err from None
            continue
        stats.history.append({"load_fraction": t_new, "residuals": hist, "reason": "converged"})
        steps.append({"load_fraction": t_new, "iterations": it, "residuals": hist})
        x_prev, x, t = x, xn, t_new
        use_predictor = True
        if it <= 5:
            dt = min(dt * 1.5, opts.max_step)
        if progress is not None:
            remaining = math.ceil(max(0.0, 1.0 - t) / dt) if t < 1.0 else 0
            progress(len(steps), len(steps) + remaining, t)
    return x, stats, steps


def _run(asm, x, load, opts, stats, f_ref, t):
    try:
        return newton(asm, x, load, opts, stats, f_ref)
    except _NewtonFailure as fail:
        stats.history.append({"load_fraction": t, "residuals": fail.hist, "reason": fail.reason})
        raise FemConvergenceError(f"Newton failed at zero load: {fail.reason}", stats.history) from None
