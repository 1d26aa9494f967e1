"""Refinement-3 FEM solves (mesh "narrow") of the second and third held-out draws of the fast table.

    OMP_NUM_THREADS=1 PYTHONPATH=$PWD nice -n 19 .venv/bin/python benchmarks/fast_nonlinear_heldout_r3.py \
        [--workers 1] [--resume]

writes (resumable) into benchmarks/fast_nonlinear_build_r3/, with the build's columns (``build.solve_row`` at
refinement 3): ``solves_heldout23.csv``, the scenes of ``build.heldout_points(N_HELDOUT_2, SEED_2)`` then of
``build.heldout_points(N_HELDOUT_3, SEED_3)``; ``solves_heldout1_rest.csv``, the scenes of the first draw that
the refinement-3 build of stage 1 there (``solves.csv``) did not reach.  They give each held-out scene's
measured change to the next level, the FEM error term of the stated error (``validate.two_level_fem_error``,
read by ``build.assemble`` from ``<build dir>_r3``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from softridge._fast_nonlinear import build as B
from softridge._fast_nonlinear import coords as C

DIR = Path(__file__).resolve().parent / "fast_nonlinear_build_r3"
OUT = {"solves_heldout23.csv": "draws 2 and 3", "solves_heldout1_rest.csv": "draw 1, the scenes solves.csv lacks"}


def points(name: str) -> list[tuple]:
    """The held-out scenes (q, lam, H/l_s, u) of one output file, in its order: draws 2 and 3; or the scenes of
    draw 1 that the refinement-3 build of stage 1 (``solves.csv``, cut short) did not reach."""
    if name == "solves_heldout23.csv":
        return B.heldout_points(B.N_HELDOUT_2, B.SEED_2) + B.heldout_points(B.N_HELDOUT_3, B.SEED_3)
    done = B._next_level_rows(DIR / "solves.csv")
    return [p for p in B.heldout_points() if B._scene_key(C.scene_of(*p)) not in done]


def main(argv=None):
    from softridge._sweep import sweep

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--resume", action="store_true")
    args = ap.parse_args(argv)
    B.TASK = B.TASK or B._task()
    for name in OUT:
        pts = points(name)
        scenes = [C.scene_of(*p) for p in pts]
        fields = {k: [getattr(sc, k) for sc in scenes] for k in ("gamma_l", "stretch", "thickness", "drop_radius")}
        with sweep(C.scene_of(0.5, 1.0, 5.0, 1.0), fields, [B.TASK], zip=True, out=DIR / name, resume=args.resume,
                   workers=args.workers, executor="pool", options={"fem": {"refinement": 3, "max_time": 300.0}}) as run:
            for _ in run:
                pass
        print(f"{DIR / name}: {len(pts)} scenes ({OUT[name]})")


if __name__ == "__main__":
    main()
