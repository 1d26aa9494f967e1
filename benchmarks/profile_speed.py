"""Speed of softridge.incremental.profile (eq. solution) and of its Numba cache.

Prints a table:
* warm time for N points uniformly on [0, 3 rho] (paper scene, lam = 1 and 1.5) at several rtol,
  best of --repeat runs, and the cost per point;
* the first call in a fresh process, twice, with NUMBA_CACHE_DIR pointing at an empty directory:
  run 1 compiles and writes the cache (cold), run 2 loads it (warm).  The difference is the
  compilation a cached second process does not pay.

* with --compare REV: the same warm timing (rtol 1e-9, lam = 1 and 1.5) in a subprocess importing the
  package as it was at git revision REV (``git archive`` into a temporary directory), interleaved with
  the current code, so before/after are measured side by side in one run.

Usage:  .venv/bin/python benchmarks/profile_speed.py [--points 2000] [--repeat 5] [--compare REV]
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


WARM = r"""
import time, sys
import numpy as np
import softridge
from softridge import PAPER_SCENE
from softridge.incremental import profile
r = np.linspace(0.0, 3.0 * PAPER_SCENE.drop_radius, {n})
out = []
for lam in (1.0, 1.5):
    sc = PAPER_SCENE.replace(stretch=lam)
    res = profile(sc, r, rtol=1e-9)
    best = 1e9
    for _ in range({repeat}):
        t = time.perf_counter(); res = profile(sc, r, rtol=1e-9); best = min(best, time.perf_counter() - t)
    out.append(f"{{best:.6f}}")
print(softridge.__file__, *out)
"""


def warm_in(pythonpath, n, repeat, cache_dir):
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    out = subprocess.run([sys.executable, "-c", WARM.format(n=n, repeat=repeat)], env=env, capture_output=True,
                         text=True, check=True, cwd=pythonpath or None)
    path, *times = out.stdout.split()
    return path, [float(t) for t in times]


def compare(rev, n, repeat):
    root = subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True, text=True,
                          check=True, cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
    print(f"\n# before/after: warm time for {n} points, rtol 1e-9, best of {repeat}, subprocesses interleaved")
    print(f"{'code':<22}{'lam=1 [ms]':>12}{'us/pt':>8}{'lam=1.5 [ms]':>14}{'us/pt':>8}")
    with tempfile.TemporaryDirectory() as old, tempfile.TemporaryDirectory() as c1, \
            tempfile.TemporaryDirectory() as c2:
        arch = subprocess.run(["git", "archive", rev, "softridge"], capture_output=True, check=True, cwd=root)
        subprocess.run(["tar", "-x", "-C", old], input=arch.stdout, check=True)
        rows = []
        for _ in range(2):  # interleaved: old, new, old, new
            rows.append((f"{rev[:10]} (before)", warm_in(old, n, repeat, c1)))
            rows.append(("working tree (after)", warm_in(None, n, repeat, c2)))
        for label, (path, t) in rows:
            print(f"{label:<22}{t[0] * 1e3:>12.1f}{t[0] / n * 1e6:>8.2f}{t[1] * 1e3:>14.1f}{t[1] / n * 1e6:>8.2f}"
                  f"  ({os.path.dirname(path)})")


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
    ap.add_argument("--compare", metavar="REV", help="also time the package at git revision REV")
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
    if args.compare:
        compare(args.compare, n, args.repeat)


if __name__ == "__main__":
    main()
