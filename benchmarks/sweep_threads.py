"""Pool workers and native thread pools: FEM solves on a 2-worker process pool with each worker's BLAS/OpenMP
pools at the share of the cores (what ``softridge._sweep`` does: cores // workers threads) or at all the cores
(numpy/scipy's OpenBLAS default: 2 workers x 2 threads on 2 cores oversubscribe them).

Runs the same sweep (``--solves`` FEM solves, refinement ``--refinement``, one per task) alternately in the
two settings (ABAB...), each on a fresh pool, and prints the wall time of each run.  "all cores" is obtained
by setting OPENBLAS_NUM_THREADS / OMP_NUM_THREADS to the core count in the environment (the pool respects an
explicit setting).

    PYTHONPATH=$PWD .venv/bin/python benchmarks/sweep_threads.py [--solves 6] [--refinement 2] [--repeat 2]
"""

from __future__ import annotations

import argparse
import os
import time

from softridge import sweep
from softridge._sweep.execute import cpu_count
from softridge.scene import PAPER_SCENE


def run(n, refinement, workers, threads):
    env = {k: os.environ.get(k) for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    try:
        if threads is not None:
            for k in env:
                os.environ[k] = str(threads)
        t0 = time.perf_counter()
        gls = [0.024 + 0.012 * i / max(1, n - 1) for i in range(n)]  # gamma_l/2gamma_s 0.4 .. 0.6
        rows = list(sweep(PAPER_SCENE, {"gamma_l": gls}, ["fem"], executor="pool", workers=workers,
                          options={"fem": {"refinement": refinement}}))
        wall = time.perf_counter() - t0
        failed = sum(r["theta_fem_error"] is not None for r in rows)
        return wall, failed
    finally:
        for k, v in env.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--solves", type=int, default=6)
    ap.add_argument("--refinement", type=int, default=2)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=2)
    a = ap.parse_args()
    cores = cpu_count()
    print(f"# {a.solves} FEM solves (refinement {a.refinement}) on {a.workers} pool workers, {cores} cores; "
          f"load average before: {os.getloadavg()[0]:.2f}")
    print("setting                         run  wall_s  failed")
    res = {"share": [], "all": []}
    for k in range(a.repeat):
        for name, threads in (("share", None), ("all", cores)):
            wall, failed = run(a.solves, a.refinement, a.workers, threads)
            res[name].append(wall)
            label = (f"BLAS threads = cores//workers = {max(1, cores // a.workers)}" if name == "share"
                     else f"BLAS threads = cores = {cores}")
            print(f"{label:31s} {k:3d} {wall:7.1f} {failed:7d}", flush=True)
    print(f"# mean wall: share {sum(res['share']) / len(res['share']):.1f} s, all cores "
          f"{sum(res['all']) / len(res['all']):.1f} s; load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
