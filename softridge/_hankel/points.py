"""Per-point sums of eq. (solution)'s quadrature (Numba): Z(x) and its error estimate at each point from
the real-axis nodes, the rotated tail and the closed form w1; the tip slopes dZ/dx at x = 1-+.  The error
terms are listed in the package docstring."""

from __future__ import annotations

import math

import numpy as np
from .._jit import njit, prange

from .bessel import _A0, _INV_SQRT2, _SQRT_2_PI, X_ASYM, _pq_inv, j0, j01_phase, j012
from .closed_form import w1
from .tail import tail_adaptive
from .thin import thin_tail

RND_SAFETY = 10.0  # safety factor (standard deviations) on the root-sum-square of the node-position rounding


@njit(cache=True)
def _node_factors(u, f):
    """1/u_j and F_j sqrt(2/pi) / sqrt(2 u_j) (Hankel's form of F_j J0(u_j x) without the x parts)."""
    iu = np.empty(u.size)
    fs = np.empty(u.size)
    for j in range(u.size):
        iu[j] = 1.0 / u[j]
        fs[j] = f[j] * (_SQRT_2_PI * _INV_SQRT2) / math.sqrt(u[j])
    return iu, fs


@njit(cache=True)
def _tail(xi, u0, cc, deriv, form, rx, rw, rn, tol, full, tp, snodes):
    """[u0, inf): the half-space tail on u0 + i t (``tail``), or, for a thin layer (tp[0] > 0: U0, gfac,
    eta, lam, T), the contours of ``thin`` with the real-axis slow nodes snodes = (u, F, S) x (32, 16)."""
    if tp[0] > 0.0:
        return thin_tail(xi, u0, tp[0], cc, tp[1], tp[2], tp[3], tp[4], deriv, form, rx, rw, rn, tol, full,
                         snodes[0], snodes[1], snodes[2], snodes[3], snodes[4], snodes[5])
    return tail_adaptive(xi, u0, cc, deriv, form, rx, rw, rn, tol, full)


@njit(cache=True)
def _point(xi, u, f, iu, fs, mids, hws, hw_u, gx, egl, fabs, fabs_u, fabs_uu, u0, cc, etrunc, rx, rw, rn,
           tol, full, tp, snodes):
    """(Z(xi), error estimate) for one point; see ``profile_z``."""
    npan = mids.size
    ng = gx.size
    ck = np.empty(ng)
    sk = np.empty(ng)
    for k in range(ng):
        ck[k] = math.cos(hw_u * gx[k] * xi)
        sk[k] = math.sin(hw_u * gx[k] * xi)
    s = 0.0
    comp = 0.0  # Neumaier compensated sum of the panel sums: rounding independent of the panel count
    sa = 0.0
    ixi = 1.0 / xi if xi > 0.0 else 0.0
    sxi = math.sqrt(ixi)
    for p in range(npan):
        mid = mids[p]
        base = p * ng
        fast = hws[p] == hw_u and (mid - hw_u) * xi >= X_ASYM
        sp = 0.0  # plain sum over the panel's ng nodes (rounding <= eps sum of |partial sums|)
        if fast:
            cm = math.cos(mid * xi)
            sm = math.sin(mid * xi)
            for k in range(ng):
                j = base + k
                ca = cm * ck[k] - sm * sk[k]
                sn = sm * ck[k] + cm * sk[k]
                pp, qq = _pq_inv(_A0, iu[j] * ixi)
                v = (fs[j] * sxi) * (pp * (ca + sn) - qq * (sn - ca))
                sp += v
                sa += abs(sp)
        else:
            for k in range(ng):
                j = base + k
                v = f[j] * j0(u[j] * xi)
                sp += v
                sa += abs(sp)
        t = s + sp
        if abs(s) >= abs(sp):
            comp += (s - t) + sp
        else:
            comp += (sp - t) + s
        s = t
    s += comp
    form = 0 if xi <= 1.0 else 1
    tv, te = _tail(xi, u0, cc, False, form, rx, rw, rn, tol, full, tp, snodes)
    a1 = 0.0 if full else w1(xi)
    # rounding and function accuracy.  Bounded linearly: the plain panel sums (eps times the sum of
    # the |partial sums|, ``sa``), compensated across panels (~2 eps |s|), the products F_j J0 (eps |F|),
    # J0 (<= 5e-16 absolute, tests/test_bessel.py) and F_j (J2 Rh, ~5e-16 relative): 1e-15 sum|F|; the
    # final additions.  The rounding of u x in J0 (~2e-16 sqrt(u x) |F|) and of the node positions
    # (~2e-16 u |F|) has a pseudo-random sign from node to node and grows with u, where there are
    # 1e3-1e6 nodes: estimated as RND_SAFETY times its root-sum-square (the linear sum is ~sqrt(N)
    # times larger than the actual error).  The node positions enter through J2'(u) J0(u x): beyond
    # X_ASYM J2's phase is formed from cos/sin of the exact panel mid and of hw t_k (``panels``), so its
    # error is ~eps (1 + hw), not eps u; fabs_uu = (sum (F_j e_j)^2)^(1/2) with e_j = 1 + hw there, u_j
    # below; with |J0(y)| <= min(1, sqrt(2 / (pi y))) the term is <= min(fabs_uu, sqrt(2/(pi x)) fabs_u)
    node = fabs_uu
    if xi > 0.0:
        node = min(fabs_uu, math.sqrt(2.0 / (math.pi * xi)) * fabs_u)
    rnd = (1.2e-16 * sa + 1.2e-15 * fabs + 3e-16 * abs(s) + 4e-16 * abs(tv) + 1e-16 * abs(a1)
           + RND_SAFETY * 2e-16 * (math.sqrt(xi) * fabs_u + node))
    return a1 + s + tv, te + egl + rnd + etrunc


@njit(cache=True)
def _max_hw(hws):
    m = 0.0
    for p in range(hws.size):
        if hws[p] > m:
            m = hws[p]
    return m


@njit(cache=True, parallel=True)
def profile_z(x, u, f, mids, hws, gx, egl, fabs, fabs_u, fabs_uu, u0, cc, etrunc, rx, rw, rn, tol, full, tp,
              snodes, out_z, out_err):
    """Z(x_i) and its absolute error estimate for every x_i (nodes u, f, panels from ``real_nodes``).

    On full-length panels with (mid - hw) x >= X_ASYM, J0(u x) is Hankel's expansion with
    cos(u x) = cos(mid x) cos(hw t_k x) - sin(mid x) sin(hw t_k x): the second factors are computed
    once per point, so each node costs no trigonometric call.  Parallel over the points.
    """
    hw_u = _max_hw(hws)
    iu, fs = _node_factors(u, f)
    for i in prange(x.size):
        out_z[i], out_err[i] = _point(x[i], u, f, iu, fs, mids, hws, hw_u, gx, egl, fabs, fabs_u, fabs_uu, u0, cc,
                                      etrunc, rx, rw, rn, tol, full, tp, snodes)


@njit(cache=True)
def profile_z_serial(x, u, f, mids, hws, gx, egl, fabs, fabs_u, fabs_uu, u0, cc, etrunc, rx, rw, rn, tol,
                     full, tp, snodes, out_z, out_err):
    """``profile_z`` in one thread (a handful of points: waking the thread pool costs more)."""
    hw_u = _max_hw(hws)
    iu, fs = _node_factors(u, f)
    for i in range(x.size):
        out_z[i], out_err[i] = _point(x[i], u, f, iu, fs, mids, hws, hw_u, gx, egl, fabs, fabs_u, fabs_uu, u0, cc,
                                      etrunc, rx, rw, rn, tol, full, tp, snodes)


@njit(cache=True)
def tip_slopes_z(u, f, mids, hws, gx, egl_d, u0, cc, rx, rw, rn, full, tp, snodes):
    """dZ/dx at x = 1- and 1+ (w1' = -1 | 0, the remainder derivative from both tail forms; ``full``:
    no w1, the jump comes from the two tail forms of the whole kernel).

    Returns (inner, outer, err_inner, err_outer).
    """
    s = 0.0
    sa = 0.0
    # root-sum-square of the node-position rounding through J1 (|J1'| <= 1, ~0.8/sqrt(u) beyond 3): beyond
    # X_ASYM J1's phase is formed from cos/sin of the exact panel mid and of hw t_k (as F's J2 in
    # ``panels``), so the position error there is ~eps (1 + hw), not eps u
    rs = 0.0
    ng = gx.size
    for p in range(mids.size):
        mid = mids[p]
        hw = hws[p]
        split = mid - hw >= X_ASYM
        if split:
            cm = math.cos(mid)
            sm = math.sin(mid)
        for k in range(ng):
            j = p * ng + k
            if split:
                tk = hw * gx[k]
                ct = math.cos(tk)
                st = math.sin(tk)
                _, jj1 = j01_phase(u[j], cm * ct - sm * st, sm * ct + cm * st)
                ej = 1.0 + hw
            else:
                _, jj1, _ = j012(u[j])
                ej = u[j]
            v = -f[j] * u[j] * jj1
            s += v
            sa += abs(v)
            d = f[j] * u[j] * ej * (min(1.0, 0.8 / math.sqrt(u[j])) if u[j] > 0.0 else 1.0)
            rs += d * d
    t_in, e_in = _tail(1.0, u0, cc, True, 0, rx, rw, rn, 0.0, full, tp, snodes)
    t_out, e_out = _tail(1.0, u0, cc, True, 1, rx, rw, rn, 0.0, full, tp, snodes)
    rnd = 4e-16 * (sa + 1.0) + 1e-15 * sa + RND_SAFETY * 2.2e-16 * math.sqrt(rs)
    w1d = 0.0 if full else -1.0
    return w1d + s + t_in, s + t_out, e_in + egl_d + rnd, e_out + egl_d + rnd


