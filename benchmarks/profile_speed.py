"""Speed of softridge.incremental.profile (eq. solution) and of its Numba cache.

Prints a table:
* warm time for N points uniformly on [0, 3 rho] (paper scene, lam = 1 and 1.5) at several rtol,
  best of --repeat runs, and the cost per point;
* the first call in a fresh process, twice, with NUMBA_CACHE_DIR pointing at an empty directory:
  run 1 compiles and writes the cache (cold), run 2 loads it (warm).  The difference is the
  compilation a cached second process does not pay.

Usage:  .venv/bin/python benchmarks/profile_speed.py [--points 2000] [--repeat 5]
(2 cores shared with other jobs: quote ratios from one run, not absolute times across runs.)
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

FIRST_CALL = r"""
import time
t0 = time.perf_counter()
import numpy as np
from softridge import PAPER_SCENE
from softridge.incremental import profile
r = np.linspace(0.0, 3.0 * PAPER_SCENE.drop_radius, {n})
t1 = time.perf_counter()
res = profile(PAPER_SCENE, r)
t2 = time.perf_counter()
print(f"{{t1 - t0:.3f}} {{t2 - t1:.3f}} {{res.height:.15e}}")
"""


def first_call(n, cache_dir):
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    out = subprocess.run([sys.executable, "-c", FIRST_CALL.format(n=n)], env=env, capture_output=True,
                         text=True, check=True)
    t_import, t_call, height = out.stdout.split()
    return float(t_import), float(t_call), float(height)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)

    import numpy as np

    from softridge import PAPER_SCENE
    from softridge.incremental import profile

    n = args.points
    print(f"# softridge.incremental.profile, {n} points on [0, 3 rho], paper scene; "
          f"{os.cpu_count()} CPUs, NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', 'default')}")
    print(f"{'case':<14}{'rtol':>8}{'warm [ms]':>12}{'per point [us]':>16}{'max err/height':>16}{'nodes':>8}"
          f"{'U0':>8}")
    r = np.linspace(0.0, 3.0 * PAPER_SCENE.drop_radius, n)
    for lam in (1.0, 1.5):
        scene = PAPER_SCENE.replace(stretch=lam)
        for rtol in (1e-6, 1e-9, 1e-10):
            try:
                profile(scene, r, rtol=rtol)  # compile / load
            except RuntimeError as exc:
                print(f"lam={lam:<10}{rtol:>8.0e}  {exc}")
                continue
            best = np.inf
            for _ in range(args.repeat):
                t = time.perf_counter()
                res = profile(scene, r, rtol=rtol)
                best = min(best, time.perf_counter() - t)
            print(f"lam={lam:<10}{rtol:>8.0e}{best * 1e3:>12.1f}{best / n * 1e6:>16.2f}"
                  f"{res.max_error / res.height:>16.1e}{res.metadata['real_nodes']:>8d}"
                  f"{res.metadata['U0']:>8.0f}")

    print("\n# first call in a fresh process (import + profile of the points above, rtol 1e-9)")
    with tempfile.TemporaryDirectory() as cache:
        for label in ("cold cache (compiles)", "warm cache (loads)"):
            t_imp, t_call, h = first_call(n, cache)
            print(f"{label:<24} import {t_imp:6.2f} s   first profile() {t_call:7.2f} s   height {h:.12e} m")


if __name__ == "__main__":
    main()
