"""The fourth held-out draw of the fast table: fresh scenes solved at refinement 2 and 3 (mesh "narrow").

    OMP_NUM_THREADS=1 PYTHONPATH=$PWD nice -n 10 .venv/bin/python benchmarks/fast_nonlinear_fresh.py [--resume]

Solves ``build.heldout_points(build.N_HELDOUT_4, build.SEED_4)`` (drawn after every choice of the interpolation
was made on the first three draws) with ``build.solve_row`` at refinement 2 into
``benchmarks/fast_nonlinear_build/solves_4.csv`` (the build's fourth held-out file, read by ``build.assemble``),
then at refinement 3 into ``benchmarks/fast_nonlinear_build_r3/solves_heldout4.csv`` (the two-level FEM term of
those scenes).  One worker, resumable.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from softridge._fast_nonlinear import build as B
from softridge._fast_nonlinear import coords as C

HERE = Path(__file__).resolve().parent
OUT = ((HERE / "fast_nonlinear_build" / "solves_4.csv", 2), (HERE / "fast_nonlinear_build_r3" / "solves_heldout4.csv", 3))


def main(argv=None):
    from softridge._sweep import sweep

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resume", action="store_true")
    args = ap.parse_args(argv)
    B.TASK = B.TASK or B._task()
    pts = B.heldout_points(B.N_HELDOUT_4, B.SEED_4)
    fields = B._fields([("heldout4", p) for p in pts])
    for path, refinement in OUT:
        opts = {**B.DEFAULT_OPTIONS, "refinement": refinement}
        with sweep(C.scene_of(0.5, 1.0, 5.0, 1.0), fields, [B.TASK], zip=True, out=path, resume=args.resume,
                   workers=1, executor="pool", options={"fem": opts}) as run:
            for _ in run:
                pass
        print(f"{path}: {len(pts)} scenes at refinement {refinement}", flush=True)


if __name__ == "__main__":
    main()
