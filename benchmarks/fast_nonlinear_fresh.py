"""The held-out draws of the fast table after the third (``build.LATER_DRAWS``), solved at refinement 2 and 3.

    OMP_NUM_THREADS=1 PYTHONPATH=$PWD nice -n 10 .venv/bin/python benchmarks/fast_nonlinear_fresh.py \
        [PREFIX ...] [--resume]

For each draw (default: all, in order; its scenes ``build.later_points(prefix)``), ``build.solve_row`` at
refinement 2 into ``benchmarks/fast_nonlinear_build/<file>`` (read by ``build.assemble``), then at refinement 3
(mesh "narrow") into ``benchmarks/fast_nonlinear_build_r3/<file>`` (their two-level FEM term).  One worker,
resumable.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from softridge._fast_nonlinear import build as B
from softridge._fast_nonlinear import coords as C

HERE = Path(__file__).resolve().parent


def main(argv=None):
    from softridge._sweep import sweep

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("draws", nargs="*", default=[d[0] for d in B.LATER_DRAWS])
    ap.add_argument("--resume", action="store_true")
    args = ap.parse_args(argv)
    B.TASK = B.TASK or B._task()
    for prefix in args.draws:
        name = next(d[1] for d in B.LATER_DRAWS if d[0] == prefix)
        pts = B.later_points(prefix)
        for sub, refinement in (("fast_nonlinear_build", 2), ("fast_nonlinear_build_r3", 3)):
            path = HERE / sub / name
            with sweep(C.scene_of(0.5, 1.0, 5.0, 1.0), B._fields(pts), [B.TASK], zip=True, out=path,
                       resume=args.resume, workers=1, executor="pool",
                       options={"fem": {**B.DEFAULT_OPTIONS, "refinement": refinement}}) as run:
                for _ in run:
                    pass
            print(f"{path}: {prefix}, {len(pts)} scenes at refinement {refinement}", flush=True)


if __name__ == "__main__":
    main()
