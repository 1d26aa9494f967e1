"""What the executors of ``softridge.sweep`` cost: an 11-point theta(lambda) FEM sweep on 1 and 2 local workers
and on a 2-worker dask.distributed LocalCluster, side by side, and the overhead per point of each executor for
a closed-form model against a plain loop.

    PYTHONPATH=$PWD python benchmarks/sweep_overhead.py [--refinement N] [--points N] [--skip-fem]

The FEM sweep: the paper's scene (gamma_l/2gamma_s = 0.8), stretch 1:1.5:11, model "fem" at mesh level
``--refinement`` (default 1: level 2 takes minutes per stretch on a shared 2-core machine).  Every wall time
includes starting the executor (pool processes or cluster) and the workers' first import of the FEM and its
Numba cache, as a user would see it.  Closed form: ``--points`` stretches (default 20000) of the "approx" model
(eq. opening angle); overhead = (sweep time - plain loop time) / points.  Run it alone on the machine: the
numbers are wall times (the mean solve time per point shows how much the workers shared the cores).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time

from softridge import nonlinear_approx as na
from softridge._sweep import sweep
from softridge._sweep.execute import cpu_count
from softridge.scene import PAPER_SCENE


def _cluster():
    import distributed

    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, silence_logs=50)
    return cluster, distributed.Client(cluster)


def _timed(run):
    start = time.perf_counter()
    rows = sorted(run, key=lambda r: r["index"])
    return time.perf_counter() - start, rows


def _mean_solve(rows) -> float:
    """Mean wall time of one point inside its worker: it grows when the workers share busy cores."""
    return sum(r["seconds"] for r in rows) / len(rows)


def fem_table(refinement: int) -> None:
    vary = {"stretch": "1:1.5:11"}
    options = {"fem": {"refinement": refinement}}
    print(f"# FEM theta(lambda), paper scene (gamma_l/2gamma_s = {PAPER_SCENE.gamma_l / (2 * PAPER_SCENE.gamma_s):g}),"
          f" stretch 1:1.5:11, refinement {refinement}; {cpu_count()} cores")
    results = {}
    for label, kwargs in (("pool, 1 worker", dict(executor="pool", workers=1)),
                          ("pool, 2 workers", dict(executor="pool", workers=2))):
        results[label] = _timed(sweep(PAPER_SCENE, vary, "fem", options=options, **kwargs))
        print(f"  {label:<28s} {results[label][0]:8.2f} s  (mean solve {_mean_solve(results[label][1]):.2f} s/point)",
              flush=True)
    start = time.perf_counter()
    cluster, client = _cluster()
    up = time.perf_counter() - start
    try:
        seconds, rows = _timed(sweep(PAPER_SCENE, vary, "fem", options=options, executor=client))
    finally:
        client.close()
        cluster.close()
    results["LocalCluster, 2 workers"] = (seconds + up, rows)
    print(f"  {'LocalCluster, 2 workers':<28s} {seconds + up:8.2f} s  (mean solve {_mean_solve(rows):.2f} s/point;"
          f" cluster start {up:.2f} s included)")
    first = None
    for label, (_, rows) in results.items():
        thetas = [r["theta_fem"] for r in rows]
        failed = [r["index"] for r in rows if r["theta_fem"] is None]
        if failed:
            print(f"  {label}: no FEM value at points {failed}: {rows[failed[0]]['theta_fem_error']}")
        first = thetas if first is None else first
        assert thetas == first, f"{label} gives other angles than the first executor"
    print("  theta_fem [deg]: " + ", ".join("n/a" if t is None else f"{math.degrees(t):.4f}" for t in first))


def closed_form_table(points: int) -> None:
    lams = [1.0 + 0.5 * i / (points - 1) for i in range(points)]
    # start-up first (this process has no forkserver yet): the fixed cost that decides when a closed-form
    # sweep runs inline
    small = {"stretch": "1:1.5:11"}
    first, _ = _timed(sweep(PAPER_SCENE, small, "approx", executor="pool", workers=2))
    again, _ = _timed(sweep(PAPER_SCENE, small, "approx", executor="pool", workers=2))
    inline, _ = _timed(sweep(PAPER_SCENE, small, "approx", executor="inline"))
    print(f"# 11 points 'approx': first pool of 2 workers in a process {first * 1e3:.0f} ms (forkserver start "
          f"included), next pool {again * 1e3:.0f} ms, inline {inline * 1e3:.2f} ms")
    print(f"# closed form 'approx', {points} points: overhead per point against a plain loop")
    start = time.perf_counter()
    for lam in lams:
        na.opening_angle(PAPER_SCENE.replace(stretch=lam))
    loop = time.perf_counter() - start
    print(f"  {'plain loop':<34s} {loop:8.3f} s  {loop / points * 1e6:8.2f} us/point")
    vary = {"stretch": lams}
    with tempfile.TemporaryDirectory() as tmp:
        runs = [("sweep inline", dict(executor="inline")),
                ("sweep inline, CSV out", dict(executor="inline", out=os.path.join(tmp, "a.csv"))),
                ("sweep pool, 2 workers", dict(executor="pool", workers=2)),
                ("sweep pool, 2 workers, CSV out", dict(executor="pool", workers=2, out=os.path.join(tmp, "b.csv")))]
        for label, kwargs in runs:
            seconds, rows = _timed(sweep(PAPER_SCENE, vary, "approx", **kwargs))
            assert len(rows) == points
            print(f"  {label:<34s} {seconds:8.3f} s  {(seconds - loop) / points * 1e6:8.2f} us/point overhead")
        start = time.perf_counter()
        cluster, client = _cluster()
        up = time.perf_counter() - start
        try:
            seconds, rows = _timed(sweep(PAPER_SCENE, vary, "approx", executor=client))
        finally:
            client.close()
            cluster.close()
        print(f"  {'dask LocalCluster, 2 workers':<34s} {seconds:8.3f} s  {(seconds - loop) / points * 1e6:8.2f}"
              f" us/point overhead (cluster start {up:.2f} s not counted)")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--refinement", type=int, default=1)
    parser.add_argument("--points", type=int, default=20000)
    parser.add_argument("--skip-fem", action="store_true")
    args = parser.parse_args(argv)
    print(f"# python {sys.version.split()[0]}, softridge sweep executors")
    closed_form_table(args.points)
    if not args.skip_fem:
        fem_table(args.refinement)


if __name__ == "__main__":
    main()
