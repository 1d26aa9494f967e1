"""Nonlinear elasticity or a Shuttleworth effect?  theta(lam) on the paper's scene for k1 = 0, 0.25, 0.5, 1.

For each k1 of the linear law gamma(J) = gamma0 (1 + k1 (J - 1)) (``softridge.surface_law``; gamma0 =
30 mN/m, gamma_l = 48 mN/m, H = 80 um, 5 uL drop, alpha = 90 deg, mu = 1 kPa) and lam in [1, 1.5]:
the FEM's opening angle at the tip and at 1 um (``FemResult.angle_at``), Neumann's three-tension angle
with the surface stresses of the flat prestretched state Upsilon0 = gamma0 (1 + k1 (2 lam^2 - 1)), and the
paper's approximate formula (eq. opening angle, k1 = 0 by construction).  Then the gamma0 each
hypothesis infers from theta = 91.2 deg (Xu et al.: glycerol, gamma_l = 41 mN/m, lam = 1), from the FEM
tip angle, the FEM angle at 1 um and the closed forms (root find in gamma0 with brentq).

    PYTHONPATH=$PWD python benchmarks/shuttleworth_study.py [--refinement 1] [--lams 1,1.1,1.2,1.3,1.4,1.5]
        [--png benchmarks/shuttleworth_study.png] [--json benchmarks/shuttleworth_study.json] [--no-infer]
        [--replot]

Prints a table (degrees) and writes a PNG of theta(lam) (tip: solid, 1 um: dashed) per k1.
"""

from __future__ import annotations

import argparse
import json
import math
import time

from scipy.optimize import brentq

from softridge import nonlinear_approx as na
from softridge.fem import solve
from softridge.inverse import surface_energy_from_angle
from softridge.scene import PAPER_SCENE

K1S = (0.0, 0.25, 0.5, 1.0)
DELTA = 1e-6


def _fem(scene, refinement):
    res = solve(scene, refinement=refinement)
    return res


def table(lams, refinement):
    rows = []
    for k1 in K1S:
        for lam in lams:
            s = PAPER_SCENE.replace(stretch=lam, shuttleworth=k1)
            t0 = time.perf_counter()
            res = _fem(s, refinement)
            ts = res.tip_surface
            row = {"k1": k1, "lam": lam, "theta_tip": math.degrees(res.theta),
                   "theta_1um": math.degrees(res.angle_at(DELTA)), "neumann": math.degrees(na.neumann_angle(s)),
                   "linear": math.degrees(na.linear_angle(s)),
                   "approx": math.degrees(na.opening_angle(PAPER_SCENE.replace(stretch=lam))),
                   "J_minus": ts["J_minus"], "J_plus": ts["J_plus"], "stress_minus": ts["stress_minus"],
                   "stress_plus": ts["stress_plus"], "neumann_residual_z_rel": ts["neumann_residual_z_rel"],
                   "height": res.height, "seconds": time.perf_counter() - t0, "notes": res.notes}
            rows.append(row)
            print(f"k1={k1:<5g} lam={lam:<5g} tip {row['theta_tip']:8.3f}  1um {row['theta_1um']:8.3f}  "
                  f"Neumann(Ups0) {row['neumann']:8.3f}  approx {row['approx']:8.3f}  J-/J+ {ts['J_minus']:.3f}/"
                  f"{ts['J_plus']:.3f}  Neumann residual {100 * ts['neumann_residual_z_rel']:+.3f} %  "
                  f"({row['seconds']:.1f} s)", flush=True)
    return rows


def infer(refinement, theta_deg=91.2, gamma_l=41e-3):
    """gamma0 from theta = 91.2 deg at lam = 1 for each k1: FEM tip, FEM at 1 um, Neumann(Ups0), linear."""
    target = math.radians(theta_deg)
    out = []
    for k1 in K1S:
        tmpl = PAPER_SCENE.replace(gamma_l=gamma_l, stretch=1.0, shuttleworth=k1)
        g_neu = surface_energy_from_angle(target, gamma_l, 1.0, scene=tmpl, model="neumann")
        g_lin = surface_energy_from_angle(target, gamma_l, 1.0, scene=tmpl, model="linear")
        row = {"k1": k1, "neumann": g_neu, "linear": g_lin}
        for name, read in (("fem_tip", lambda r: r.theta), ("fem_1um", lambda r: r.angle_at(DELTA))):
            def f(g0):
                return read(_fem(tmpl.replace(gamma_s=g0), refinement)) - target

            lo, hi = 0.8 * g_neu, 1.25 * g_neu
            row[name] = brentq(f, lo, hi, xtol=1e-7, rtol=1e-6)
        out.append(row)
        print(f"k1={k1:<5g} gamma0 from 91.2 deg: FEM tip {1e3 * row['fem_tip']:.3f}  FEM 1um {1e3 * row['fem_1um']:.3f}"
              f"  Neumann(Ups0) {1e3 * g_neu:.3f}  linear {1e3 * g_lin:.3f} mN/m", flush=True)
    return out


def plot(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9.5, 4.8))
    colors = dict(zip(K1S, ("k", "tab:blue", "tab:orange", "tab:red")))
    for k1 in K1S:
        rs = [r for r in rows if r["k1"] == k1]
        lam = [r["lam"] for r in rs]
        ax.plot(lam, [r["theta_tip"] for r in rs], "-o", color=colors[k1], ms=3, label=f"FEM tip, k1 = {k1:g}")
        ax.plot(lam, [r["theta_1um"] for r in rs], "--s", color=colors[k1], ms=3, label=f"FEM at 1 um, k1 = {k1:g}")
        ax.plot(lam, [r["neumann"] for r in rs], ":", color=colors[k1], lw=1)
    rs = [r for r in rows if r["k1"] == 0.0]
    ax.plot([r["lam"] for r in rs], [r["approx"] for r in rs], "-^", color="tab:green", ms=4,
            label="paper's approximate formula (k1 = 0)")
    ax.set_xlabel("prestretch lambda")
    ax.set_ylabel("opening angle theta (deg)")
    ax.set_title("paper's scene, gamma_l/2gamma0 = 0.8; dotted: Neumann with Upsilon(lam^2)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--refinement", type=int, default=1)
    ap.add_argument("--lams", default="1,1.1,1.2,1.3,1.4,1.5")
    ap.add_argument("--png", default="benchmarks/shuttleworth_study.png")
    ap.add_argument("--json", default="benchmarks/shuttleworth_study.json")
    ap.add_argument("--no-infer", action="store_true")
    ap.add_argument("--replot", action="store_true", help="only redraw the PNG from the JSON")
    a = ap.parse_args()
    if a.replot:
        with open(a.json) as fh:
            plot(json.load(fh)["rows"], a.png)
        return
    lams = [float(v) for v in a.lams.split(",")]
    print(f"FEM refinement {a.refinement}; angles in degrees; tip = P2 tangents at the tip (scale h_min), "
          f"1um = chords at 1 um")
    rows = table(lams, a.refinement)
    plot(rows, a.png)
    inferred = [] if a.no_infer else infer(a.refinement)
    with open(a.json, "w") as fh:
        json.dump({"refinement": a.refinement, "rows": rows, "inferred_gamma0": inferred}, fh, indent=1)
    print("\n| k1 | lam | FEM theta tip | FEM theta(1 um) | Neumann(Upsilon0) | approx (paper) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['k1']:g} | {r['lam']:g} | {r['theta_tip']:.2f} | {r['theta_1um']:.2f} | {r['neumann']:.2f} | "
              f"{r['approx']:.2f} |")
    if inferred:
        print("\n| k1 | gamma0 from FEM tip | from FEM 1 um | Neumann(Upsilon0) | linear(Upsilon0) | (mN/m) |")
        print("|---|---|---|---|---|---|")
        for r in inferred:
            print(f"| {r['k1']:g} | {1e3 * r['fem_tip']:.2f} | {1e3 * r['fem_1um']:.2f} | {1e3 * r['neumann']:.2f} | "
                  f"{1e3 * r['linear']:.2f} | |")


if __name__ == "__main__":
    main()
