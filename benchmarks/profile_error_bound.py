"""Is profile's per-point error estimate a bound?  Random physical scenes, each against a tighter run.

For N scenes drawn from the physical domain of tests/hard_scenes.py (numpy seed), profile at rtol 1e-9 on
59 points (49 on [0, 3 rho], the tip neighbourhood, 5, 10, 100 rho) is compared with a run at rtol 1e-11
(1e-10 if that is not reachable); the ratio is |difference| / (estimate + tight estimate) at every point,
and |difference| / (estimate - tight estimate) where the tight estimate is below a tenth of the other
(tests/hard_scenes.py:bound_ratio), and zeta(rho) with the tip evaluation (height) of both runs.  Prints the worst ratio, the number of scenes and points, and the
scenes refused (too thin) or not reachable at the default rtol (with C = rho g_inf / l_s).

With --reach RTOL every scene is also run at that rtol (the bottom of the documented range, 1e-12) and the
scenes that raise are listed.

With --thin the thickness is drawn log-uniformly from [0.1 l_s, 1 um] instead (finite layers, mostly in
the contour mode of softridge._hankel.thin).

Usage:  .venv/bin/python benchmarks/profile_error_bound.py [--scenes 300] [--seed 0] [--reach 1e-12] [--thin]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))


def classic_check(scene):
    """For a scene in the contour mode (thin layer) whose real-axis mode still works (U0 <= U0_MAX): the
    largest |zeta_contour - zeta_real_axis| / (sum of both estimates) over the points at rtol 1e-9 (an
    independent method: a pole of k missed by the contours would show here); None otherwise."""
    import softridge._hankel.problem as P
    from hard_scenes import POINTS_X

    from softridge.incremental import profile

    prob = P.Problem(scene, False)
    if not prob.thin or prob.xh / prob.eta > P.U0_MAX:
        return None
    r = POINTS_X * scene.drop_radius
    a = profile(scene, r, rtol=1e-9)
    keep = P.U_THIN
    P.U_THIN = math.inf
    try:
        b = profile(scene, r, rtol=1e-9)
    except RuntimeError:
        return None
    finally:
        P.U_THIN = keep
    return float(np.max(np.abs(a.zeta - b.zeta) / np.maximum(a.error + b.error, 1e-300)))


def main(argv=None):
    from hard_scenes import bound_ratio, scene_from_unit

    from softridge.incremental import g_inf

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=300)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--reach", type=float, default=None,
                    help="also run every scene at this rtol (e.g. 1e-12) and list those that raise")
    ap.add_argument("--thin", action="store_true",
                    help="draw the thickness from [0.1 l_s, 1 um] (thin layers: the contour mode) instead")
    args = ap.parse_args(argv)
    not_reached = []
    n_cross, worst_cross, where_cross = 0, 0.0, None
    rng = np.random.default_rng(args.seed)
    worst, where, ok, points, refused, unreachable, no_ref, cmax = 0.0, None, 0, 0, [], [], 0, 0.0
    t0 = time.perf_counter()
    for i in range(args.scenes):
        u = rng.random(9 if args.thin else 8)
        scene = scene_from_unit(u[:8])
        if args.thin:  # a finite layer with H log-uniform in [0.1 l_s, 1 um]
            ls = scene.gamma_s / (2 * scene.shear_modulus)
            lo, hi = math.log10(0.1 * ls), math.log10(max(1e-6, 0.2 * ls))
            scene = scene.replace(thickness=10 ** (lo + u[8] * (hi - lo)))  # (9 draws a scene: another set)
        cc = 2 * scene.shear_modulus * g_inf(scene.stretch) * scene.drop_radius / scene.gamma_s
        try:
            ratio, x, n = bound_ratio(scene)
        except ValueError as exc:
            refused.append(str(exc).split(",")[0])
            continue
        except RuntimeError:
            unreachable.append(cc)
            continue
        cross = classic_check(scene)
        if cross is not None:
            n_cross += 1
            if cross > worst_cross:
                worst_cross, where_cross = cross, scene
        if args.reach is not None:
            from hard_scenes import POINTS_X

            from softridge.incremental import profile

            try:
                profile(scene, POINTS_X * scene.drop_radius, rtol=args.reach)
            except RuntimeError as exc:
                not_reached.append((cc, str(exc).rsplit("ask ", 1)[-1]))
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
    print(f"thin layers (contour mode) checked against the real-axis mode: {n_cross} scenes, worst "
          f"|difference| / (sum of estimates) = {worst_cross:.3g}" + (f" ({where_cross})" if where_cross else ""))
    if args.reach is not None:
        print(f"rtol {args.reach:g} not reached on {len(not_reached)} of {ok} scenes"
              + "".join(f"\n  C = {c:.3g}: {m}" for c, m in sorted(not_reached)))
    for msg in sorted(set(refused)):
        print("  refusal:", msg)


if __name__ == "__main__":
    main()
