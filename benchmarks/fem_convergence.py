"""Mesh convergence, domain length and tip-model study of softridge.fem on the paper's scene.

Prints, for lam in {1, 1.5} at gamma_l/(2 gamma_s) = 0.8 (PAPER_SCENE):
  1. refinements (default 1..3): theta at the tip, theta at delta = 5 h_min, 1 um and 10 um, height, kink force, dofs,
     Newton iterations, wall time (assembly / linear solve), differences between successive levels and the
     observed order p = log2(|d_{k-1}| / |d_k|) (the refinement halves the element size);
  2. far_gap L - rho = 40 h vs 80 h at the default refinement (theta change must be < 0.01 deg);
  3. h_min = 1e-3, 1e-4, 3e-5, 1e-5 l_s at the default refinement (the tip angle is measured at the scale h_min);
  4. tip="material" against tip="sliding" at small loads on a coarse and a fine h_min (the tip spike).

Usage: python benchmarks/fem_convergence.py [--levels 1 2 3] [--stretch 1 1.5] [--quick]
"""

from __future__ import annotations

import argparse
import math
import time


from softridge.fem import FemConvergenceError, solve
from softridge.scene import PAPER_SCENE


def row(res):
    return {"theta": math.degrees(res.theta), "theta_5h": math.degrees(res.angle_at(5 * res.h_min)),
            "theta_1um": math.degrees(res.angle_at(1e-6)),
            "theta_10um": math.degrees(res.angle_at(1e-5)), "height_um": res.height * 1e6,
            "kink_mN_per_m": res.kink_force * 1e3, "ndofs": res.ndofs,
            "iters": sum(s["iterations"] for s in res.steps), "time": res.timings["total"],
            "t_asm": res.timings["assembly"], "t_solve": res.timings["solve"],
            "h_min_ls": res.h_min / res.scene.elastocapillary_length, "tie": res.tip_tie, "notes": res.notes}


def refinement_study(lam, levels):
    scene = PAPER_SCENE.replace(stretch=lam)
    print(f"\n== refinement study, lam = {lam}, gamma_l/2gamma_s = {scene.gamma_l / (2 * scene.gamma_s):.2f}, "
          f"default h_min (1e-4 l_s) and tip tie (on a stall) ==")
    print(f"{'ref':>3} {'ndofs':>7} {'theta_tip':>10} {'theta_5h':>10} {'theta_1um':>10} {'theta_10um':>10} {'height_um':>11} "
          f"{'kink_mN/m':>10} {'iters':>5} {'time_s':>7} {'asm_s':>6} {'solve_s':>7}")
    rows = []
    for k in levels:
        try:
            res = solve(scene, refinement=k)
        except FemConvergenceError as exc:
            print(f"{k:>3} FAILED: {exc}")
            continue
        r = row(res)
        rows.append((k, r))
        print(f"{k:>3} {r['ndofs']:>7} {r['theta']:>10.4f} {r['theta_5h']:>10.4f} {r['theta_1um']:>10.4f} {r['theta_10um']:>10.4f} "
              f"{r['height_um']:>11.5f} {r['kink_mN_per_m']:>10.5f} {r['iters']:>5} {r['time']:>7.1f} "
              f"{r['t_asm']:>6.1f} {r['t_solve']:>7.1f}  h_min {r['h_min_ls']:.0e} l_s{', tied' if r['tie'] else ''}")
        for note in r["notes"]:
            print(f"      note: {note}")
    for key in ("theta", "theta_5h", "theta_1um", "height_um"):
        d = [rows[i + 1][1][key] - rows[i][1][key] for i in range(len(rows) - 1)]
        txt = " ".join(f"{v:+.2e}" for v in d)
        order = ""
        if len(d) >= 2 and d[-1] != 0 and d[-2] != 0:
            order = f"  observed order {math.log2(abs(d[-2] / d[-1])):.2f}"
        rel = f" (last {100 * d[-1] / rows[-1][1][key]:+.4f} %)" if d and key == "height_um" else ""
        print(f"   successive differences of {key}: {txt}{rel}{order}")
    return rows


def length_study(lam, refinement):
    scene = PAPER_SCENE.replace(stretch=lam)
    h = scene.prestretched_thickness
    print(f"\n== domain length, lam = {lam}, refinement {refinement} ==")
    out = []
    for gap in (20, 40, 80):
        res = solve(scene, refinement=refinement, far_gap=gap * h)
        out.append(row(res))
        print(f"  L - rho = {gap:>3} h: theta {out[-1]['theta']:.5f}  theta_1um {out[-1]['theta_1um']:.5f}  "
              f"height {out[-1]['height_um']:.6f} um")
    print(f"  40h -> 80h: d theta = {out[2]['theta'] - out[1]['theta']:+.2e} deg, d theta_1um = "
          f"{out[2]['theta_1um'] - out[1]['theta_1um']:+.2e} deg, d height = "
          f"{100 * (out[2]['height_um'] / out[1]['height_um'] - 1):+.2e} %")


def hmin_study(lam, refinement):
    scene = PAPER_SCENE.replace(stretch=lam)
    ls = scene.elastocapillary_length
    print(f"\n== smallest element, lam = {lam}, refinement {refinement} ==")
    for f in (1e-3, 1e-4, 3e-5, 1e-5):
        try:
            res = solve(scene, refinement=refinement, h_min=f * ls)
        except FemConvergenceError as exc:
            print(f"  h_min = {f:g} l_s: FAILED {exc}")
            continue
        r = row(res)
        print(f"  h_min = {f:g} l_s{', tied' if r['tie'] else ''}: theta_tip {r['theta']:.4f}  theta(10 h_min) "
              f"{math.degrees(res.angle_at(10 * f * ls)):.4f}  theta_1um {r['theta_1um']:.4f}  "
              f"height {r['height_um']:.5f} um  kink {r['kink_mN_per_m']:.5f} mN/m")


def tip_model_study(lam):
    scene = PAPER_SCENE.replace(stretch=lam)
    ls = scene.elastocapillary_length
    print(f"\n== tip models at small load, lam = {lam} (refinement 2) ==")
    print("  material: the kink force acts on the tip node; sliding: withheld (module docstring)")
    print("  (FAILED = the continuation could not proceed with load steps >= 1 %, 15 Newton iterations each)")
    for f in (1e-2, 1e-3, 1e-4):
        for eps in (0.01, 0.04, 0.1):
            s = scene.replace(gamma_l=2 * scene.gamma_s * eps)
            line = f"  h_min = {f:g} l_s, gamma_l/2gamma_s = {eps:<5}"
            for tip in ("sliding", "material"):
                try:
                    res = solve(s, refinement=2, h_min=f * ls, tip=tip, min_step=0.01, max_iter=15)
                except FemConvergenceError:
                    line += f" | {tip}: FAILED (Newton/continuation)"
                    continue
                m, u = res.mesh, res.u
                # tip spike: horizontal displacement of the tip relative to its two surface neighbours
                e = m.top_edges
                nb = (e[m.tip_edge - 1, 0], e[m.tip_edge, 1])
                spike = (u[m.tip, 0] - 0.5 * (u[nb[0], 0] + u[nb[1], 0])) / res.h_min
                line += (f" | {tip}: theta {math.degrees(res.theta):8.4f} theta_1um "
                         f"{math.degrees(res.angle_at(1e-6)):8.4f} spike/h_min {spike:+.3f}")
            print(line)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--stretch", type=float, nargs="+", default=[1.0, 1.5])
    ap.add_argument("--skip", nargs="*", default=[], choices=["refinement", "length", "hmin", "tip"])
    args = ap.parse_args()
    t0 = time.perf_counter()
    for lam in args.stretch:
        if "refinement" not in args.skip:
            refinement_study(lam, args.levels)
        if "length" not in args.skip:
            length_study(lam, 2)
        if "hmin" not in args.skip:
            hmin_study(lam, 2)
    if "tip" not in args.skip:
        tip_model_study(1.0)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
