"""What accuracy costs in time: the incremental ridge profile zeta(r') by several quadrature methods.

Every method integrates the same integral, eq. (solution) of the paper::

    zeta(r') = gamma_l sin(alpha) Int_0^inf J0(s r') (rho J0(s rho) - 2 J1(s rho)/s) K(s) ds,
    K(s) = 1 / (2 mu g(h s, lam) + s gamma_s),       rho J0 - 2 J1/s = -rho J2(s rho),

on the same scene (``PAPER_SCENE`` at lam = 1, optionally 1.5) and the same points r' in [0, 3 rho]: a
uniform grid (step 0.1 rho, r' = 0 and r' = rho included) plus rho (1 +- 1e-3), rho (1 +- 1e-4) and
rho (1 +- 1e-6).  "near tip" below means |r' - rho| <= 1e-3 rho (7 points, the tip included).

Methods (side by side in one process):

* ``softridge``: ``softridge.incremental.profile(scene, r, rtol)`` at several rtol (Numba, warmed up first).
* ``scipy quad``: ``scipy.integrate.quad`` on [0, S] with a subdivision limit (the truncation at S is
  the weak point: the integrand decays like s^-2 and, at r' = rho, part of it does not oscillate), and the
  variant a careful user who knows the Weber-Schafheitlin integral would write: subtract the large-s
  asymptote 1/(gamma_s s) of K, add back Int J0(s r) J2(s rho)/s ds = (1 - r^2/rho^2)/2 (r < rho, else 0)
  in closed form, and integrate the remainder (which decays like s^-3) with quad.
* ``mpmath quadosc``: ``mpmath.quadosc`` at 15 digits on [0, inf) (a few points only: it is slow).
* ``hankel (Ogata)``: ``hankel.HankelTransform(nu=0, N, h).transform`` (Ogata 2005 double-exponential
  quadrature at the zeros of J0), several (N, h).  r' = 0 is not a Hankel transform (k = 0): skipped.
* ``mcfit (FFTLog)``: ``mcfit.Hankel`` on a log grid in s; the output lands on its own log grid in r' and is
  INTERPOLATED (cubic in ln r') to the points; r' = 0 is off the log grid: skipped.

The integrand of the third-party methods uses the kernel ``softridge.kernels.g`` (vectorised; the lam = 1
closed form (cosh 2x + 2x^2 + 1)/(sinh 2x - 2x) if that module is missing).

The REFERENCE is this script's own computation, independent of softridge's quadrature and kernel code:
    Int_0^inf J0 J2 K ds = Int_0^S J0 J2 K ds + Int_S^inf J0 J2 K ds,
with S past the exponential decay of the finite-thickness part (exp(-2 h S min(1, lam^3)) < e^-80).
The first part is a composite 20-point Gauss-Legendre rule on panels of width pi/(r_max + rho), with K at the
nodes from the appendix formula (lam = 1: the closed form) evaluated by mpmath at 40 digits; J0, J2 from
scipy.special in double precision.  The tail uses the half-space kernel 1/(2 mu g_inf + gamma_s s) expanded
in powers of 1/s, the Hankel asymptotic series of J0 and J2, and the exact integrals
Int_S^inf e^{i w s} s^-n ds = S^(1-n) E_n(-i w S) (mpmath.expint), 30 terms at 40 digits.  Its accuracy is
checked in the run (printed): changing S -> 2S and the rule 20 -> 28 nodes moves it by ~1e-15 of max|zeta|,
and ``--crosscheck`` recomputes two points (r' = rho and 0.5 rho) entirely in mpmath (30-digit nodes,
weights and Bessel functions).

Usage::

    .venv/bin/python benchmarks/profile_accuracy_vs_time.py [--lam 1 1.5] [--figure FILE.png] [--crosscheck]
"""

from __future__ import annotations

import argparse
import datetime
import math
import platform
import sys
import time
import warnings

import mpmath as mp
import numpy as np
from numpy.polynomial.legendre import leggauss
from scipy import integrate, special

from softridge import PAPER_SCENE

TIP_OFFSETS = (-1e-3, -1e-4, -1e-6, 1e-6, 1e-4, 1e-3)
NEAR_TIP = 1e-3


# ---- the scene's integrand, in plain numpy --------------------------------------------------------------
def kernel_g():
    """The vectorised g(x, lam): softridge.kernels.g, or the lam = 1 closed form if that is missing."""
    try:
        from softridge.kernels import g

        return g, "softridge.kernels.g"
    except ImportError:  # pragma: no cover - before the kernel module landed
        def g1(x, lam):
            if np.any(np.asarray(lam) != 1.0):
                raise RuntimeError("only lam = 1 without softridge.kernels")
            x = np.asarray(x, float)
            with np.errstate(over="ignore", invalid="ignore"):
                out = (np.cosh(2 * x) + 2 * x * x + 1) / (np.sinh(2 * x) - 2 * x)
            return np.where(2 * x > 700, 1.0, out)

        return g1, "closed form (lam = 1)"


class Integrand:
    """F(s) = -gamma_l sin(alpha) rho J2(s rho) K(s): zeta(r) = Int_0^inf J0(s r) F(s) ds."""

    def __init__(self, scene):
        self.scene = scene
        self.g, self.g_source = kernel_g()
        self.c = scene.gamma_l * math.sin(scene.contact_angle)
        self.rho = scene.drop_radius
        self.h = scene.prestretched_thickness
        self.two_mu = 2.0 * scene.shear_modulus
        self.gs = scene.gamma_s
        self.lam = scene.stretch

    def K(self, s):
        s = np.asarray(s, float)
        x = np.maximum(self.h * s, 1e-90)  # g ~ 1/x^3 overflows below ~1e-103; K -> 0 there anyway
        return 1.0 / (self.two_mu * self.g(x, self.lam) + self.gs * s)

    def F(self, s):
        s = np.asarray(s, float)
        return -self.c * self.rho * special.jv(2, s * self.rho) * self.K(s)

    def scalar(self, r):
        """A fast scalar integrand s -> J0(s r) F(s) for quad (scalar scipy.special calls)."""
        rho, c, gs, two_mu, h, lam, g = self.rho, self.c, self.gs, self.two_mu, self.h, self.lam, self.g
        try:
            from softridge.kernels import g_scalar
        except ImportError:  # pragma: no cover
            g_scalar = None
        j0, jv = special.j0, special.jv

        def f(s):
            if s <= 0.0:
                return 0.0
            x = max(h * s, 1e-90)
            gg = g_scalar(x, lam) if g_scalar is not None else float(g(x, lam))
            return -c * rho * j0(s * r) * jv(2, s * rho) / (two_mu * gg + gs * s)

        return f


# ---- the reference --------------------------------------------------------------------------------------
def g_mp(x, lam):
    """The appendix kernel g(x, lam) at the working mpmath precision (lam = 1: the closed-form limit)."""
    x = mp.mpf(x)
    lam = mp.mpf(lam)
    if lam == 1:
        return (mp.cosh(2 * x) + 2 * x**2 + 1) / (mp.sinh(2 * x) - 2 * x)
    k = lam**3
    num = (-(lam**12 + 6 * lam**6 + 1) * mp.sinh(x) * mp.sinh(k * x)
           + (lam**12 + 2 * lam**6 + 5) * k * mp.cosh(x) * mp.cosh(k * x) - 4 * (lam**9 + lam**3))
    den = 2 * lam**4 * (lam**6 - 1) * (k * mp.sinh(x) * mp.cosh(k * x) - mp.cosh(x) * mp.sinh(k * x))
    return num / den


def g_inf_mp(lam):
    lam = mp.mpf(lam)
    return (lam**9 + lam**6 + 3 * lam**3 - 1) / (2 * (lam**7 + lam**4))


def _hankel_coeffs(nu, n):
    """a_k(nu): H_nu^(1)(x) ~ sqrt(2/(pi x)) e^{i (x - nu pi/2 - pi/4)} sum_k i^k a_k(nu) x^-k."""
    out = [mp.mpf(1)]
    m = 4 * mp.mpf(nu) ** 2
    for k in range(1, n):
        out.append(out[-1] * (m - (2 * k - 1) ** 2) / (8 * k))
    return out


def tail_mp(r, rho, A, b, S, nterms=30):
    """Int_S^inf J0(s r) J2(s rho) / (A + b s) ds (half-space kernel), by asymptotic series and E_n.

    1/(A + b s) = sum_j (1/b)(-A/b)^j s^(-1-j) (needs A/(b S) < 1); J0 J2 from the Hankel expansions
    (needs S r, S rho >> 1); Int_S^inf e^{i w s} s^-n ds = S^(1-n) E_n(-i w S).
    """
    r, rho, A, b, S = (mp.mpf(v) for v in (r, rho, A, b, S))
    q = -A / b
    ker = [q**j / b for j in range(nterms)]
    a2 = _hankel_coeffs(2, nterms)
    i = mp.mpc(0, 1)

    def E(w, n):
        if w == 0:
            return S ** (1 - n) / (n - 1)
        return S ** (1 - n) * mp.expint(n, -i * w * S)

    total = mp.mpc(0)
    if r == 0:
        pref = mp.sqrt(2 / (mp.pi * rho)) * mp.exp(-5 * i * mp.pi / 4)
        for l in range(nterms):
            cl = i**l * a2[l] * rho ** (-l)
            for j in range(nterms - l):
                total += pref * cl * ker[j] * E(rho, mp.mpf(1.5) + l + j)
        return mp.re(total)
    a0 = _hankel_coeffs(0, nterms)
    c = [mp.mpc(0)] * nterms  # U V coefficients (frequency r + rho, phase -3 pi/2)
    d = [mp.mpc(0)] * nterms  # U conj(V) coefficients (frequency r - rho, phase pi)
    for k in range(nterms):
        for l in range(nterms - k):
            t = i**k * a0[k] * r ** (-k) * a2[l] * rho ** (-l)
            c[k + l] += t * i**l
            d[k + l] += t * (-i) ** l
    for n in range(nterms):
        co = sum((c[m] * ker[n - m] for m in range(n + 1)), mp.mpc(0))
        do = sum((d[m] * ker[n - m] for m in range(n + 1)), mp.mpc(0))
        total += co * mp.exp(-1.5j * mp.pi) * E(r + rho, 2 + n) - do * E(r - rho, 2 + n)
    return mp.re(total / (mp.pi * mp.sqrt(r * rho)))


class Reference:
    """The reference zeta(r) (see the module docstring): Gauss-Legendre on [0, S] + analytic tail."""

    def __init__(self, scene, r_max, S=None, nodes=20, dps=40):
        mp.mp.dps = dps
        self.scene = scene
        self.c = scene.gamma_l * math.sin(scene.contact_angle)
        self.rho = rho = scene.drop_radius
        self.b = scene.gamma_s
        lam = scene.stretch
        self.A = 2 * scene.shear_modulus * float(g_inf_mp(lam))
        h = scene.prestretched_thickness
        if S is None:
            S = 400.0 / rho
            if not scene.half_space:
                S = max(S, 80.0 / (2 * h * min(1.0, lam**3)))
            S = max(S, 20.0 * self.A / self.b)
        self.S = S
        width = math.pi / (r_max + rho)
        npan = int(math.ceil(S / width))
        t, w = leggauss(nodes)
        edges = np.linspace(0.0, S, npan + 1)
        lo, hi = edges[:-1, None], edges[1:, None]
        self.s = (0.5 * (hi - lo) * t + 0.5 * (hi + lo)).ravel()
        w = (0.5 * (hi - lo) * w).ravel()
        two_mu, b, hm, lm = 2 * mp.mpf(scene.shear_modulus), mp.mpf(self.b), mp.mpf(h), mp.mpf(lam)
        kvals = np.empty_like(self.s)
        for j, s in enumerate(self.s):
            sm = mp.mpf(s)
            if scene.half_space:
                kvals[j] = float(1 / (mp.mpf(self.A) + b * sm))
            else:
                kvals[j] = float(1 / (two_mu * g_mp(hm * sm, lm) + b * sm))
        self.wk = w * kvals * special.jv(2, self.s * rho)
        self.nodes = self.s.size

    def __call__(self, r):
        r = np.atleast_1d(np.asarray(r, float))
        out = np.empty_like(r)
        for j, rj in enumerate(r):
            finite = float(np.dot(self.wk, special.j0(self.s * rj)))
            tail = float(tail_mp(rj, self.rho, self.A, self.b, self.S))
            out[j] = -self.c * self.rho * (finite + tail)
        return out


def crosscheck_mp(scene, r, S, panel, dps=30):
    """zeta(r) entirely in mpmath: 24-point Gauss-Legendre (dps digits) on panels of width ``panel``."""
    from mpmath.calculus.quadrature import GaussLegendre

    mp.mp.dps = dps
    nodes = GaussLegendre(mp.mp).calc_nodes(4, mp.mp.prec)  # 3 * 2^3 = 24 nodes on [-1, 1]
    rho, r = mp.mpf(scene.drop_radius), mp.mpf(r)
    two_mu, b = 2 * mp.mpf(scene.shear_modulus), mp.mpf(scene.gamma_s)
    h, lam = mp.mpf(scene.prestretched_thickness), mp.mpf(scene.stretch)
    npan = int(math.ceil(S / panel))
    half = mp.mpf(S) / npan / 2
    total = mp.mpf(0)
    for p in range(npan):
        mid = (2 * p + 1) * half
        for x, w in nodes:
            s = mid + half * x
            with mp.workdps(dps + 15):  # the appendix formula cancels at small h s
                gg = g_mp(h * s, lam)
            total += w * mp.besselj(0, s * r) * mp.besselj(2, s * rho) / (two_mu * gg + b * s)
    total *= half
    A = 2 * mp.mpf(scene.shear_modulus) * g_inf_mp(scene.stretch)
    total += tail_mp(r, rho, A, b, S)
    return float(-mp.mpf(scene.gamma_l) * mp.sin(scene.contact_angle) * rho * total)


# ---- the methods ------------------------------------------------------------------------------------------
def timed(fn, repeat=1):
    """(result, best wall time in s) over ``repeat`` calls."""
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return out, best


def run_softridge(scene, r, rtols):
    try:
        from softridge.incremental import profile
    except ImportError as exc:
        print(f"# softridge.incremental.profile not available ({exc}): skipped")
        return []
    profile(scene, r[:3], rtol=1e-9)  # warm up (compile / load the Numba cache)
    rows = []
    for rtol in rtols:
        try:
            res, t = timed(lambda: profile(scene, r, rtol=rtol), repeat=5)
        except RuntimeError as exc:  # the estimate cannot reach rtol: softridge says so instead of guessing
            print(f"# softridge rtol={rtol:.0e}: RuntimeError: {' '.join(str(exc).split())[:160]}")
            continue
        rows.append(dict(method="softridge", setting=f"rtol={rtol:.0e}", r=r, zeta=np.asarray(res.zeta),
                         time=t, est=np.asarray(res.error)))
    try:  # the speed target: 2000 points, warm
        r2000 = np.linspace(0.0, 3.0 * scene.drop_radius, 2000)
        _, t = timed(lambda: profile(scene, r2000, rtol=1e-9), repeat=5)
        print(f"softridge, 2000 points on [0, 3 rho] at rtol=1e-9, warm: {t * 1e3:.1f} ms "
              f"({t / 2000 * 1e6:.2f} us per point)")
    except RuntimeError as exc:
        print(f"# softridge 2000 points: RuntimeError: {exc}")
    return rows


def run_quad(integ, r, S, limit, epsabs, subtract):
    """scipy.integrate.quad on [0, S] at each point; optionally the 1/(gamma_s s) asymptote subtracted."""
    rho, c, gs = integ.rho, integ.c, integ.gs
    out = np.empty_like(r)
    warnings.simplefilter("ignore", integrate.IntegrationWarning)  # roundoff warnings at tight epsabs
    for j, rj in enumerate(r):
        f = integ.scalar(rj)
        if subtract:
            j0, jv = special.j0, special.jv

            def fs(s, f=f, rj=rj):
                return f(s) + c * rho * j0(s * rj) * jv(2, s * rho) / (gs * s) if s > 0 else 0.0

            w1 = 0.5 * (1.0 - (rj / rho) ** 2) if rj < rho else 0.0
            val = integrate.quad(fs, 0.0, S, limit=limit, epsabs=epsabs, epsrel=0.0)[0]
            out[j] = val - c * rho * w1 / gs
        else:
            out[j] = integrate.quad(f, 0.0, S, limit=limit, epsabs=epsabs, epsrel=0.0)[0]
    return out


def run_quadosc(integ, r, dps=15):
    mp.mp.dps = dps
    sc = integ.scene
    rho, two_mu, b = mp.mpf(integ.rho), mp.mpf(integ.two_mu), mp.mpf(integ.gs)
    h, lam, c = mp.mpf(integ.h), mp.mpf(integ.lam), mp.mpf(integ.c)
    g_inf = g_inf_mp(sc.stretch)
    out = np.empty_like(r)
    for j, rj in enumerate(r):
        rm = mp.mpf(rj)

        def f(s):
            x = h * s
            gg = g_mp(x, lam) if x < 200 else g_inf  # e^-400 below double precision
            return mp.besselj(0, s * rm) * mp.besselj(2, s * rho) / (two_mu * gg + b * s)

        # zeros of the product are irregular; quadosc sums periods of the faster factor and extrapolates
        val = mp.quadosc(f, [0, mp.inf], omega=max(rm, rho))
        out[j] = float(-c * rho * val)
    return out


def run_hankel(integ, r, N, h):
    import hankel

    ht = hankel.HankelTransform(nu=0, N=N, h=h)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return np.asarray(ht.transform(lambda s: integ.F(s) / s, k=r, ret_err=False), float)


def run_mcfit(integ, r, n, top):
    """FFTLog on s in [1e-4/rho, top/rho], n log points; cubic interpolation in ln r' to the points."""
    import mcfit
    from scipy.interpolate import CubicSpline

    rho = integ.rho
    s = np.geomspace(1e-4 / rho, top / rho, n, endpoint=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        H = mcfit.Hankel(s, nu=0, lowring=True)
        y, G = H(integ.F(s) / s, extrap=False)
    return CubicSpline(np.log(y), G)(np.log(r))


# ---- the run ------------------------------------------------------------------------------------------
def points(rho):
    r = np.concatenate([np.linspace(0.0, 3.0, 31), 1.0 + np.array(TIP_OFFSETS)]) * rho
    r = np.sort(r)
    r[np.argmin(np.abs(r - rho))] = rho  # exactly at the tip
    return r


def bench_one(scene, args):
    rho = scene.drop_radius
    r = points(rho)
    tip = np.abs(r - rho) <= NEAR_TIP * rho * (1 + 1e-12)
    integ = Integrand(scene)
    print(f"\n## lam = {scene.stretch:g}: {len(r)} points r'/rho in [0, 3] ({int(tip.sum())} within 1e-3 rho "
          f"of the tip, the tip itself included); integrand kernel: {integ.g_source}")

    t0 = time.perf_counter()
    ref = Reference(scene, r.max())
    zref = ref(r)
    t_ref = time.perf_counter() - t0
    scale = np.max(np.abs(zref))
    print(f"reference: {ref.nodes} Gauss-Legendre nodes on [0, S = {ref.S:.3g} /m] + analytic tail, "
          f"{t_ref:.1f} s; max|zeta| = {scale:.10g} m (zeta(rho) = {zref[r == rho][0]:.12g} m)")
    ref2 = Reference(scene, r.max(), S=2 * ref.S, nodes=28)
    print(f"reference self-check (S -> 2S, 20 -> 28 nodes): max change = "
          f"{np.max(np.abs(ref2(r) - zref)) / scale:.2e} of max|zeta|")
    if args.crosscheck:
        for x in (1.0, 0.5):
            t0 = time.perf_counter()
            zx = crosscheck_mp(scene, x * rho, ref.S * 0.6, 1.2 * math.pi / (r.max() + rho))
            print(f"reference vs all-mpmath (30 digits, 0.6 S, 24-node panels 1.2x wider) at r' = {x:g} rho: "
                  f"{abs(zx - zref[np.argmin(np.abs(r - x * rho))]) / scale:.2e} of max|zeta| "
                  f"({time.perf_counter() - t0:.0f} s)")

    rows = []
    rows += run_softridge(scene, r, args.rtols)
    pos = r > 0
    for N, h in ((120, 0.05), (600, 0.01), (2000, 3e-3), (6000, 1e-3), (20000, 3e-4)):
        z, t = timed(lambda: run_hankel(integ, r[pos], N, h), repeat=3)
        rows.append(dict(method="hankel (Ogata)", setting=f"N={N},h={h:g}", r=r[pos], zeta=z, time=t))
    for n, top in ((2**12, 300), (2**14, 1000), (2**16, 3000), (2**18, 10000)):
        z, t = timed(lambda: run_mcfit(integ, r[pos], n, top), repeat=3)
        rows.append(dict(method="mcfit (FFTLog)", setting=f"n=2^{int(math.log2(n))},s<{top}/rho",
                         r=r[pos], zeta=z, time=t))
    for S_rho, limit, eps in ((1e3, 2000, 1e-6), (1e4, 20000, 1e-9)):
        z, t = timed(lambda: run_quad(integ, r, S_rho / rho, limit, eps * scale, False))
        rows.append(dict(method="scipy quad", setting=f"[0,{S_rho:g}/rho],limit={limit},epsabs={eps:g}z",
                         r=r, zeta=z, time=t))
    for S_rho, limit, eps in ((1e3, 2000, 1e-9), (1e4, 20000, 1e-12)):
        z, t = timed(lambda: run_quad(integ, r, S_rho / rho, limit, eps * scale, True))
        rows.append(dict(method="scipy quad, W-S tail", setting=f"[0,{S_rho:g}/rho],limit={limit},epsabs={eps:g}z",
                         r=r, zeta=z, time=t))
    few = np.array([0.5, 1.0 - 1e-3, 1.0, 2.0]) * rho
    z, t = timed(lambda: run_quadosc(integ, few))
    rows.append(dict(method="mpmath quadosc", setting="dps=15,omega=max(r,rho)", r=few, zeta=z, time=t))

    ref_of = dict(zip(r.tolist(), zref))
    for row in rows:
        zr = np.array([ref_of[x] if x in ref_of else ref(np.array([x]))[0] for x in row["r"].tolist()])
        err = np.abs(row["zeta"] - zr) / scale
        near = np.abs(row["r"] - rho) <= NEAR_TIP * rho * (1 + 1e-12)
        row["err"] = float(np.max(err))
        row["where"] = float(row["r"][int(np.argmax(err))] / rho)
        row["err_tip"] = float(np.max(err[near])) if near.any() else math.nan
        row["n"] = len(row["r"])
        if "est" in row:
            row["est_ratio"] = float(np.max(np.abs(row["zeta"] - zr) / np.maximum(row["est"], 1e-300)))
    return rows, len(r)


def print_table(rows, lam):
    print("\n| method | setting | points | max err / max abs(zeta) | worst at r'/rho | near tip | time [s] | per point [us] |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for row in rows:
        tip = "n/a" if math.isnan(row["err_tip"]) else f"{row['err_tip']:.1e}"
        extra = f" (actual/estimate <= {row['est_ratio']:.2g})" if "est_ratio" in row else ""
        print(f"| {row['method']} | {row['setting']}{extra} | {row['n']} | {row['err']:.1e} | {row['where']:.7g} | {tip} | "
              f"{row['time']:.3g} | {row['time'] / row['n'] * 1e6:.3g} |")


def figure(path, results):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(results), figsize=(6.4 * len(results), 4.8), squeeze=False)
    markers = dict(zip(["softridge", "scipy quad", "scipy quad, W-S tail", "mpmath quadosc",
                        "hankel (Ogata)", "mcfit (FFTLog)"], "o^vDsP"))
    for ax, (lam, rows) in zip(axes[0], results):
        for method, m in markers.items():
            sel = [x for x in rows if x["method"] == method]
            if not sel:
                continue
            t = [x["time"] / x["n"] for x in sel]
            e = [max(x["err"], 1e-17) for x in sel]
            ax.loglog(t, e, marker=m, label=method)
        ax.set_xlabel("time per point [s]")
        ax.set_ylabel("max |zeta - ref| / max |zeta| over all points")
        ax.set_title(f"incremental profile, paper scene, lam = {lam:g}")
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"\nfigure written to {path}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lam", type=float, nargs="+", default=[1.0], help="stretches (default 1)")
    ap.add_argument("--rtols", type=float, nargs="+", default=[1e-3, 1e-6, 1e-9, 1e-10, 1e-11, 1e-12])
    ap.add_argument("--figure", help="write the error-vs-time figure (PNG)")
    ap.add_argument("--crosscheck", action="store_true",
                    help="recompute two reference points entirely in mpmath (slow: ~1 min)")
    args = ap.parse_args(argv)
    print(f"# profile_accuracy_vs_time: {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, "
          f"{platform.processor() or platform.machine()}, {platform.python_version()}, numpy {np.__version__}")
    results = []
    for lam in args.lam:
        scene = PAPER_SCENE.replace(stretch=lam)
        rows, _ = bench_one(scene, args)
        print_table(rows, lam)
        results.append((lam, rows))
    if args.figure:
        figure(args.figure, results)


if __name__ == "__main__":
    main(sys.argv[1:])
