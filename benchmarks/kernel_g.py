"""Accuracy and cost of softridge.kernels.g (the appendix kernel of eq. (solution)).

1. Worst relative error of ``g`` against the paper's appendix formula evaluated with 200-digit mpmath
   (inputs converted exactly; lam = 1 exactly uses the classical limit (cosh 2x + 2x^2 + 1)/(sinh 2x - 2x))
   over a dense grid: log-spaced x in [1e-8, 1e8] times a lam grid covering the Biot neighbourhood,
   lam = 1 exactly and |lam - 1| = 1e-12 ... 1e-3, up to lam = 3; plus random points.
2. Warm cost per element of ``g`` on 1e6 elements (x log-uniform over [1e-8, 1e8], lam uniform in
   [0.67, 3]) next to the naive appendix formula in numpy on the same arrays (its time, its max error
   against ``g`` where finite, and how many of its values are NaN/inf).

Usage: python benchmarks/kernel_g.py [--quick]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import mpmath as mp
import numpy as np

from softridge.material import BIOT_STRETCH
from softridge.kernels import g, g_array

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))  # the tests' appendix formula
from mp_appendix import g_appendix  # noqa: E402


def g_naive(x, lam):
    """The appendix formula in plain numpy double precision."""
    k = lam**3
    num = (-(k**4 + 6 * k**2 + 1) * np.sinh(x) * np.sinh(k * x)
           + (k**4 + 2 * k**2 + 5) * k * np.cosh(x) * np.cosh(k * x) - 4 * (k**3 + k))
    den = 2 * lam**4 * (k**2 - 1) * (k * np.sinh(x) * np.cosh(k * x) - np.cosh(x) * np.sinh(k * x))
    return num / den


def accuracy(n_x: int, n_random: int) -> None:
    biot_up = np.nextafter(BIOT_STRETCH, 2.0)
    lams = [biot_up, BIOT_STRETCH + 1e-12, BIOT_STRETCH + 1e-8, 0.6662, 0.667, 0.67, 0.7, 0.8, 0.9, 0.95]
    lams += [1 + s * d for d in (1e-3, 1e-6, 1e-9, 1e-12) for s in (-1, 1)] + [1.0]
    lams += [1.01, 1.1, 1.2, 1.5, 2.0, 2.5, 3.0]
    xs = np.logspace(-8, 8, n_x)
    rng = np.random.default_rng(2026)
    xr = 10 ** rng.uniform(-8, 8, n_random)
    lr = rng.uniform(0.67, 3.0, n_random)
    X = np.concatenate([np.repeat(xs[None, :], len(lams), 0).ravel(), xr])
    L = np.concatenate([np.repeat(np.array(lams)[:, None], n_x, 1).ravel(), lr])
    t0 = time.perf_counter()
    G = g(X, L)
    ref = [g_appendix(float(a), float(b)) for a, b in zip(X, L)]
    err = np.array([float(abs(mp.mpf(v) - r) / r) for v, r in zip(G, ref)])
    dt = time.perf_counter() - t0
    i = int(err.argmax())
    print(f"accuracy vs 200-digit mpmath of the appendix formula: {X.size} points "
          f"({len(lams)} lam x {n_x} x + {n_random} random), {dt:.1f} s")
    print(f"  worst relative error {err[i]:.3e} at x = {float(X[i])!r}, lam = {float(L[i])!r}")
    inside = (L >= 0.67) & (L <= 3.0)
    j = int(np.flatnonzero(inside)[err[inside].argmax()])
    print(f"  worst for lam in [0.67, 3]: {err[j]:.3e} at x = {float(X[j])!r}, lam = {float(L[j])!r}")
    print(f"  median {np.median(err):.2e}, 99th percentile {np.percentile(err, 99):.2e}")
    print(f"  {'lam':>22} {'max rel err':>12} {'at x':>10}")
    for j, lam in enumerate(lams):
        e = err[j * n_x:(j + 1) * n_x]
        print(f"  {float(lam)!r:>22} {e.max():12.2e} {xs[e.argmax()]:10.3g}")


def speed(n: int = 1_000_000, repeat: int = 5) -> None:
    rng = np.random.default_rng(7)
    x = 10 ** rng.uniform(-8, 8, n)
    lam = rng.uniform(0.67, 3.0, n)
    g(x[:10], lam[:10])  # compile / load the cache
    t_fast, t_core, t_naive = [], [], []
    out = np.empty(n)
    for _ in range(repeat):  # interleaved: all see the same machine load
        t0 = time.perf_counter(); G = g(x, lam); t_fast.append(time.perf_counter() - t0)
        t0 = time.perf_counter(); g_array(x, lam, out); t_core.append(time.perf_counter() - t0)
        with np.errstate(all="ignore"):
            t0 = time.perf_counter(); N = g_naive(x, lam); t_naive.append(time.perf_counter() - t0)
    tf, tc, tn = min(t_fast), min(t_core), min(t_naive)
    finite = np.isfinite(N)
    with np.errstate(all="ignore"):
        rel = np.abs(N[finite] - G[finite]) / G[finite]
    print(f"warm cost on {n:.0e} elements (x log-uniform 1e-8..1e8, lam uniform 0.67..3), best of {repeat}:")
    print(f"  {'method':<28} {'ns/element':>10} {'max rel err':>12} {'non-finite':>10}")
    print(f"  {'softridge.kernels.g':<28} {1e9 * tf / n:10.1f} {'(see above)':>12} {0:10d}")
    print(f"  {'g_array (no validation)':<28} {1e9 * tc / n:10.1f} {'':>12} {0:10d}")
    print(f"  {'naive appendix (numpy)':<28} {1e9 * tn / n:10.1f} {rel.max():12.2e} {int((~finite).sum()):10d}")
    print(f"  time ratio naive / g = {tn / tf:.2f}")


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    accuracy(n_x=31 if quick else 201, n_random=100 if quick else 200)
    speed(n=200_000 if quick else 1_000_000)
