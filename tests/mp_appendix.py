"""The paper's appendix kernel g(x, lam) in mpmath at high precision: the one transcription of the formula
that the tests, the reference-data generator (tests/data/make_profile_reference.py) and
benchmarks/kernel_g.py compare softridge.kernels.g against.  Independent of softridge."""

from __future__ import annotations

import mpmath as mp


def g_appendix(x, lam, dps: int = 200):
    """Appendix formula for g(x, lam) at ``dps`` digits (inputs converted exactly; a complex x gives the
    analytic continuation); lam = 1 exactly: its limit, the classical layer kernel
    (cosh 2x + 2x^2 + 1) / (sinh 2x - 2x)."""
    with mp.workdps(dps):
        X = mp.mpc(x.real, x.imag) if isinstance(x, complex) else mp.mpf(x)
        L = mp.mpf(lam)
        if L == 1:
            return (mp.cosh(2 * X) + 2 * X**2 + 1) / (mp.sinh(2 * X) - 2 * X)
        k = L**3
        sx, cx, skx, ckx = mp.sinh(X), mp.cosh(X), mp.sinh(k * X), mp.cosh(k * X)
        num = -(k**4 + 6 * k**2 + 1) * sx * skx + (k**4 + 2 * k**2 + 5) * k * cx * ckx - 4 * (k**3 + k)
        den = 2 * L**4 * (k**2 - 1) * (k * sx * ckx - cx * skx)
        return num / den
