"""Is profile's per-point error estimate a bound?  Random physical scenes, each against a tighter run.

For N scenes drawn from the physical domain of tests/hard_scenes.py (numpy seed), profile at rtol 1e-9 on
59 points (49 on [0, 3 rho], the tip neighbourhood, 5, 10, 100 rho) is compared with a run at rtol 1e-11
(1e-10 if that is not reachable); the ratio is |difference| / (estimate + tight estimate) at every point,
and |difference| / (estimate - tight estimate) where the tight estimate is below a tenth of the other
(tests/hard_scenes.py:bound_ratio).  Prints the worst ratio, the number of scenes and points, and the
scenes refused (too thin) or not reachable at the default rtol (with C = rho g_inf / l_s).

Usage:  .venv/bin/python benchmarks/profile_error_bound.py [--scenes 300] [--seed 0]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))


def main(argv=None):
    from hard_scenes import bound_ratio, scene_from_unit

    from softridge.incremental import g_inf

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=300)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    worst, where, ok, points, refused, unreachable, no_ref, cmax = 0.0, None, 0, 0, [], [], 0, 0.0
    t0 = time.perf_counter()
    for i in range(args.scenes):
        scene = scene_from_unit(rng.random(8))
        cc = 2 * scene.shear_modulus * g_inf(scene.stretch) * scene.drop_radius / scene.gamma_s
        try:
            ratio, x, n = bound_ratio(scene)
        except ValueError as exc:
            refused.append(str(exc).split(",")[0])
            continue
        except RuntimeError:
            unreachable.append(cc)
            continue
        ok += 1
        points += n
        no_ref += n == 0
        cmax = max(cmax, cc)
        if ratio > worst:
            worst, where = ratio, (x, scene)
    print(f"{ok} scenes, {points} points: worst |error| / estimate = {worst:.3g} at r'/rho = {where[0]:g} of {where[1]}")
    print(f"largest C = rho g_inf / l_s served: {cmax:.3g}; scenes without a tighter reference: {no_ref}")
    print(f"refused (too thin): {len(refused)}; default rtol not reached: {len(unreachable)} "
          f"(C = {', '.join(f'{c:.3g}' for c in sorted(unreachable))}); {time.perf_counter() - t0:.0f} s")
    for msg in sorted(set(refused)):
        print("  refusal:", msg)


if __name__ == "__main__":
    main()
