"""The FEM tip angle: its limit h_min -> 0, the tip balance, and the default solve's error against that limit.

The tip angle (P2 tangents at the tip node, ``FemResult.theta``) converges in the smallest edge h_min, not in the
mesh level.  For each scene (the paper's scene, softridge.scene.PAPER_SCENE, at gamma_l/2gamma_s = q and stretch
lam) and mesh level this prints, at h_min = 1e-4, 1e-4/3, 1e-4/9 l_s (``tests/data/make_fem_reference.py``,
``TIP_H_MIN``):

* the tip angle, the bulk's concentrated vertical force on the tip node T (``softridge.fem.balance``, per
  gamma_l) and the Neumann angle of the tip balance theta_N = theta + ``FemResult.tip_balance_gap()``;
* the h_min -> 0 limit (Richardson with the observed order) and that order; where the three solves are not one
  discrete family (a finest level that fell back to the coarser levels' h_min, or tied and untied tips: they
  differ by up to 0.004 deg in the tip angle at q = 0.9), the limit is theta_N at the smallest h_min instead
  and the order is blank;

then the default solve (``softridge.fem.solve(scene)``): its tip angle, error against the limit, error estimate
and effectivity, and its wall time (one run, warm).

Run:  PYTHONPATH=. .venv/bin/python benchmarks/fem_tip_limit.py [--levels 2 3] [--scenes 1:0.8 0.75:0.9 ...]
      [--json out.json] [--figure out.png]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "data"))

from make_fem_reference import TIP_H_MIN, richardson  # noqa: E402

from softridge.fem import solve  # noqa: E402
from softridge.fem.balance import tip_bulk_force  # noqa: E402
from softridge.scene import PAPER_SCENE as P  # noqa: E402

SCENES = ("0.75:0.8", "1:0.8", "1.5:0.8", "2:0.8", "1.2:0.5", "1:0.9", "0.75:0.9", "0.875:0.9", "1.125:0.9",
          "1.25:0.9", "1.5:0.9", "1.75:0.9", "2:0.9", "0.75:0.5", "2:0.5")


def tip_row(scene, level, f):
    ls = scene.elastocapillary_length
    r = solve(scene, refinement=level, h_min=f * ls, max_time=600.0)
    t_z = tip_bulk_force(r.mesh, r.u, r.p, scene.shear_modulus, scene.stretch)[1] / (2 * math.pi * scene.drop_radius)
    return {"theta": r.theta, "T_over_gamma_l": t_z / scene.gamma_l, "theta_N": r.theta + r.tip_balance_gap(),
            "h_min_over_ls": r.h_min / ls, "tip_tie": r.tip_tie}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", nargs="*", default=SCENES, help="lam:q pairs")
    ap.add_argument("--levels", nargs="*", type=int, default=[3])
    ap.add_argument("--json")
    ap.add_argument("--figure")
    args = ap.parse_args(argv)
    solve(P.replace(gamma_l=0.3 * 2 * P.gamma_s), refinement=1)  # compile
    deg = math.degrees
    rows = []
    print("| lam | q | level | tip at h_min = 1e-4, 1e-4/3, 1e-4/9 l_s [deg] | T/gamma_l at 1e-4 | theta_N at 1e-4 "
          "[deg] | limit [deg] | order | default tip [deg] | error [deg] | estimate [deg] | effectivity | "
          "time [s] |")
    print("|" + "---:|" * 14)
    for text in args.scenes:
        lam, q = (float(v) for v in text.split(":"))
        scene = P.replace(stretch=lam, gamma_l=2 * q * P.gamma_s)
        t0 = time.perf_counter()
        d = solve(scene)
        wall = time.perf_counter() - t0
        for level in args.levels:
            per_h = [tip_row(scene, level, f) for f in TIP_H_MIN]
            # one discrete family: the requested h_min (no finest-level fallback) and one tip treatment
            clean = (all(math.isclose(v["h_min_over_ls"], f, rel_tol=1e-6) for v, f in zip(per_h, TIP_H_MIN))
                     and len({v["tip_tie"] for v in per_h}) == 1)
            limit, order = richardson([v["theta"] for v in per_h]) if clean else (per_h[-1]["theta_N"], math.nan)
            row = {"lam": lam, "q": q, "level": level, "h_min_over_ls": list(TIP_H_MIN), "per_h_min": per_h,
                   "limit": limit, "order": order, "default_theta": d.theta, "default_error": d.theta - limit,
                   "default_estimate": d.error["theta"], "default_h_min_over_ls": d.h_min / scene.elastocapillary_length,
                   "default_wall_time": wall, "default_notes": d.notes}
            rows.append(row)
            print(f"| {lam:g} | {q:g} | {level} | " + ", ".join(f"{deg(v['theta']):.4f}" for v in per_h)
                  + f" | {per_h[0]['T_over_gamma_l']:.1e} | {deg(per_h[0]['theta_N']):.4f} | {deg(limit):.4f} | "
                  f"{'' if math.isnan(order) else f'{order:.2f}'} | {deg(d.theta):.4f} | {deg(d.theta - limit):+.4f} | {deg(d.error['theta']):.4f} | "
                  f"{d.error['theta'] / abs(d.theta - limit):.1f} | {wall:.2f} |", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    if args.figure:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4.5))
        for row in rows:
            err = [abs(v["theta"] - row["limit"]) for v in row["per_h_min"]]
            ax.loglog(row["h_min_over_ls"], [math.degrees(e) for e in err], "o-", lw=1,
                      label=f"lam {row['lam']:g}, q {row['q']:g}, level {row['level']}")
        h = [1e-5, 1e-4]
        ax.loglog(h, [0.1 * x / 1e-4 for x in h], "k--", lw=1, label="first order")
        ax.set_xlabel("smallest edge h_min / l_s")
        ax.set_ylabel("|tip angle - limit h_min -> 0| [deg]")
        ax.legend(fontsize=6, ncol=2)
        fig.tight_layout()
        fig.savefig(args.figure, dpi=130)
        print("wrote", args.figure)


if __name__ == "__main__":
    main()
