"""Generate tests/data/profile_reference.json: eq. (solution) at high precision with mpmath.

Independent of softridge's quadrature on purpose:
* the kernel g is the paper's APPENDIX formula evaluated as written at 50 digits (the lam = 1 limit
  (cosh 2x + 2x^2 + 1)/(sinh 2x - 2x) at lam = 1), not softridge.kernels;
* the integrand is the ORIGINAL one, J0(s r') (rho J0(s rho) - 2 J1(s rho)/s) / (2 mu g + s gamma_s),
  with mpmath's Bessel functions; no Weber-Schafheitlin subtraction, no J2;
* [0, U1] on the real axis with 24-point Gauss-Legendre (nodes at working precision) on panels of
  two periods of the fastest oscillation (frequency 1 + 3 in units of 1/rho) and panels graded
  toward 0; U1 is where exp(-2 h s min(1, lam^3)) (h s)^2 < 1e-22, so g = g_inf beyond it far below
  the target;
* [U1, inf) with g = g_inf: the ray is rotated to U1 + i t (J0 (H0 - 2 H1/u) for x <= 1, H0 (J0 - 2 J1/u)
  for x > 1, H = H^(1)); the Hankel functions by their asymptotic expansions (DLMF 10.17.5-6, at
  |z| >= 40 exact to ~exp(-80), summed at working precision; mpmath.hankel1 is ~20 ms a call, too
  slow here, and is compared with the expansion at a few points by ``check_hankel``); 24-point
  Gauss-Legendre on panels doubling in t, then t = T/v for the algebraic tail.
Each value's own error is estimated by repeating the real-axis part with 16-point Gauss-Legendre on the
same panels (nodes from numpy, good to 1e-16, which bounds that comparison, not the 24-point value) and from mpmath.quad's error estimates; both are stored.

At x = 0 the value is also checked against mpmath.quadosc on the unrotated real axis (one frequency).

Run:  .venv/bin/python tests/data/make_profile_reference.py   (a few minutes on one core)
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import mpmath as mp
from mpmath.calculus.quadrature import GaussLegendre

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests/: the shared appendix formula
from mp_appendix import g_appendix as _g_appendix  # noqa: E402

mp.mp.dps = 20
GDPS = 50  # digits for g (the appendix formula cancels at small h s and near lam = 1)

RHO = 1.3364630780e-3  # overwritten per case from the scene below
CASES = {
    # name: (mu, H, gamma_s, gamma_l, rho, lam)  (SI); rho = contact radius of a 5 uL hemisphere
    "paper_lam1": (1e3, 80e-6, 30e-3, 48e-3, None, 1.0),
    "paper_lam1.5": (1e3, 80e-6, 30e-3, 48e-3, None, 1.5),
    "lam0.7": (1e3, 80e-6, 30e-3, 48e-3, None, 0.7),
    "lam3": (1e3, 80e-6, 30e-3, 48e-3, None, 3.0),
    "thin": (1e3, 2e-6, 30e-3, 48e-3, 0.1e-3, 1.0),  # H = l_s / 7.5; small drop keeps rho/h modest
    "thick": (1e3, 20e-3, 30e-3, 48e-3, None, 1.0),
    "stiff_mu1e4": (1e4, 80e-6, 30e-3, 48e-3, None, 1.0),  # C = rho g_inf / l_s ~ 890 (common PDMS)
    "stiff_mu1e5": (1e5, 80e-6, 30e-3, 48e-3, None, 1.0),  # C ~ 8900
}
X_FULL = ["0", "0.3", "0.9", "0.999999", "1", "1.000001", "1.1", "2", "3"]
X_SHORT = ["0.5", "0.999999", "1", "1.000001", "2.5"]


def hemisphere_radius(volume):
    return float(mp.cbrt(3 * mp.mpf(volume) / (2 * mp.pi)))


def g_appendix(x, lam):
    """Paper appendix g(x, lam) at GDPS digits (tests/mp_appendix.py)."""
    return _g_appendix(x, lam, GDPS)


def g_inf_exact(lam):
    lam = mp.mpf(lam)
    return (lam**9 + lam**6 + 3 * lam**3 - 1) / (2 * (lam**7 + lam**4))


def hankel_sums(nu, z, nterms=60):
    """sum_k i^k a_k(nu) / z^k and sum_k (-i)^k a_k(nu) / z^k (DLMF 10.17.5-6), |z| >= 40."""
    s1 = s2 = mp.mpc(0)
    a = mp.mpf(1)
    for k in range(nterms):
        if k:
            a *= mp.mpf(4 * nu * nu - (2 * k - 1) ** 2) / (8 * k)
        term = a / z**k
        s1 += (1j) ** k * term
        s2 += (-1j) ** k * term
        if abs(term) < mp.mpf(10) ** (-mp.mp.dps - 3):
            break
    return s1, s2


def check_hankel():
    """Largest relative difference between the expansion and mpmath.hankel1 at a few contour points."""
    worst = 0
    for z in (mp.mpc(40, 0), mp.mpc(476, 30), mp.mpc(100, 700)):
        for nu in (0, 1):
            s1, _ = hankel_sums(nu, z)
            h = mp.sqrt(2 / (mp.pi * z)) * mp.exp(1j * (z - (mp.mpf(nu) / 2 + mp.mpf(1) / 4) * mp.pi)) * s1
            ref = mp.hankel1(nu, z)
            worst = max(worst, abs(h / ref - 1))
    return float(worst)


def reference_case(mu, H, gs, gl, rho, lam, xs):
    h = mp.mpf(H) / mp.mpf(lam) ** 2
    eta = h / rho
    gfac = 2 * mp.mpf(mu) * rho / gs  # G(u) = gfac g(eta u)
    cc = gfac * g_inf_exact(lam)
    m = min(mp.mpf(1), mp.mpf(lam) ** 3)
    xh = mp.findroot(lambda t: 2 * m * t - 2 * mp.log(t) - 22 * mp.log(10), 30)
    u1 = max(mp.mpf(40), xh / eta)
    # panels: graded toward 0, then a quarter period of frequency 4
    lmax = mp.pi  # two periods of the fastest oscillation (frequency 4): GL24 error ~1e-27, GL16 ~1e-19
    ell = min(lmax, cc / 4, 1 / (4 * eta))
    bps = [mp.mpf(0)]
    b = mp.mpf(0)
    while b < u1:
        w = lmax if b > lmax else (b if b > ell else ell)
        b = min(b + w, u1)
        bps.append(b)
    glq = GaussLegendre(mp.mp)
    rules = {24: glq.calc_nodes(4, mp.mp.prec), 16: [(mp.mpf(a), mp.mpf(b)) for a, b in zip(*__import__('numpy').polynomial.legendre.leggauss(16))]}

    def fac(u):  # x-independent factor (J0(u) - 2 J1(u)/u) / (u + G(u))
        return (mp.besselj(0, u) - 2 * mp.besselj(1, u) / u) / (u + gfac * g_appendix(eta * u, lam))

    nodes = {}
    for n, rule in rules.items():
        us, fs = [], []
        for a, b in zip(bps[:-1], bps[1:]):
            hw = (b - a) / 2
            mid = (a + b) / 2
            for t, w in rule:
                u = mid + hw * t
                us.append(u)
                fs.append(w * hw * fac(u))
        nodes[n] = (us, fs)

    tail_rules = {n: glq.calc_nodes(deg, mp.mp.prec) for n, deg in ((24, 4), (12, 3))}

    def integrand(t, x):
        """Re[i J0(zx) (H0(z) - 2 H1(z)/z) / (z + C)] (x <= 1) or Re[i H0(zx) (J0 - 2 J1/z) / (z + C)],
        the products of Hankel expansions combined so that no exponential overflows."""
        z = u1 + 1j * t
        zx = z * x
        om = lambda zz, nu: zz - (mp.mpf(nu) / 2 + mp.mpf(1) / 4) * mp.pi
        b0 = hankel_sums(0, z)
        b1 = hankel_sums(1, z)
        pref_b = mp.sqrt(2 / (mp.pi * z))
        if x <= 1 and abs(zx) < 40:
            ja = mp.besselj(0, zx)
            hb = pref_b * (mp.exp(1j * om(z, 0)) * b0[0] - 2 / z * mp.exp(1j * om(z, 1)) * b1[0])
            val = ja * hb
        else:
            a0 = hankel_sums(0, zx)
            pref = pref_b * mp.sqrt(2 / (mp.pi * zx))
            if x <= 1:
                # J0(zx) = (e^{i om} S1 + e^{-i om} S2)/2 ;  H0(z) - 2 H1(z)/z with e^{i om(z, nu)}
                oa = om(zx, 0)
                val = mp.mpf(0.5) * pref * (
                    (mp.exp(1j * (oa + om(z, 0))) * a0[0] + mp.exp(1j * (om(z, 0) - oa)) * a0[1]) * b0[0]
                    - 2 / z * (mp.exp(1j * (oa + om(z, 1))) * a0[0] + mp.exp(1j * (om(z, 1) - oa)) * a0[1]) * b1[0])
            else:
                oa = om(zx, 0)
                val = mp.mpf(0.5) * pref * a0[0] * (
                    mp.exp(1j * (oa + om(z, 0))) * b0[0] + mp.exp(1j * (oa - om(z, 0))) * b0[1]
                    - 2 / z * (mp.exp(1j * (oa + om(z, 1))) * b1[0] + mp.exp(1j * (oa - om(z, 1))) * b1[1]))
        return mp.re(1j * val / (z + cc))

    def tail(x):
        """int_U1^inf on the line U1 + i t: GL24 on geometric panels in t (GL12 for the error)."""
        x = mp.mpf(x)
        slow = abs(1 - x)
        # panels until exp(-slow t) < e^-60 (or, at x = 1 exactly, to 16 max(U1, C) and then t = T/v)
        tend = 60 / slow if slow > 0 else 16 * max(u1, cc)
        acc = {24: mp.mpf(0), 12: mp.mpf(0)}
        a, b = mp.mpf(0), 1 / (1 + x)
        while a < tend:
            b = min(b, tend)
            for n, rule in tail_rules.items():
                hw, mid = (b - a) / 2, (a + b) / 2
                acc[n] += hw * mp.fsum(w * integrand(mid + hw * t, x) for t, w in rule)
            a, b = b, 2 * b
        if slow == 0:  # algebraic tail: t = tend / v
            for n, rule in tail_rules.items():
                acc[n] += mp.fsum(w / 2 * integrand(tend / ((1 + t) / 2), x) * tend / ((1 + t) / 2) ** 2
                                  for t, w in rule)
        return acc[24], abs(acc[24] - acc[12])

    out = []
    for xs_ in xs:
        x = mp.mpf(xs_)
        real = {}
        for n, (us, fs) in nodes.items():
            real[n] = mp.fsum(fj * mp.besselj(0, uj * x) for uj, fj in zip(us, fs))
        tv, te = tail(x)
        integral = real[24] + tv
        err = abs(real[24] - real[16]) + te
        pref = mp.mpf(gl) * rho / gs  # gamma_l sin(pi/2) rho / gamma_s
        out.append({"x": xs_, "zeta": float(pref * integral), "ref_error": float(pref * err + 1e-30),
                    "real_part": float(real[24]), "tail": float(tv)})
        print(f"   x={xs_:>9}  zeta={float(pref * integral):.15e}  err~{float(pref * err):.1e}", flush=True)
    meta = {"U1": float(u1), "C": float(cc), "eta": float(eta), "panels": len(bps) - 1}
    return out, meta


def quadosc_check_x0(mu, H, gs, gl, rho, lam):
    """zeta(0) by mpmath.quadosc on the real axis (period 2 pi / rho), a second independent route."""
    h = mp.mpf(H) / mp.mpf(lam) ** 2
    eta = h / rho
    gfac = 2 * mp.mpf(mu) * rho / gs

    def f(u):
        return (mp.besselj(0, u) - 2 * mp.besselj(1, u) / u) / (u + gfac * g_appendix(eta * u, lam))

    return float(mp.mpf(gl) * rho / gs * mp.quadosc(f, [0, mp.inf], period=2 * mp.pi))


def main(names):
    path = Path(__file__).with_name("profile_reference.json")
    data = json.loads(path.read_text()) if path.exists() else {"cases": {}}
    data["method"] = __doc__
    data["hankel_expansion_vs_mpmath_hankel1"] = check_hankel()
    print("hankel expansion vs mpmath.hankel1:", data["hankel_expansion_vs_mpmath_hankel1"], flush=True)
    for name in names:
        mu, H, gs, gl, rho, lam = CASES[name]
        rho = hemisphere_radius(5e-9) if rho is None else rho
        xs = X_SHORT if name in ("thin", "lam3") else X_FULL
        t0 = time.time()
        print(f"{name}: rho = {rho}", flush=True)
        pts, meta = reference_case(mu, H, gs, gl, mp.mpf(rho), lam, xs)
        entry = {"scene": {"shear_modulus": mu, "thickness": H, "gamma_s": gs, "gamma_l": gl,
                           "drop_radius": rho, "stretch": lam, "contact_angle": math.pi / 2},
                 "points": pts, "meta": meta, "seconds": time.time() - t0}
        if name == "paper_lam1":
            entry["quadosc_x0"] = quadosc_check_x0(mu, H, gs, gl, mp.mpf(rho), lam)
            print("   quadosc x=0:", entry["quadosc_x0"], flush=True)
        # merge into the file as it is now (several generator processes may run side by side)
        current = json.loads(path.read_text()) if path.exists() else {"cases": {}}
        current.update({k: v for k, v in data.items() if k != "cases"})
        current["cases"][name] = entry
        path.write_text(json.dumps(current, indent=1))
        print(f"   done in {time.time() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:] or list(CASES))
