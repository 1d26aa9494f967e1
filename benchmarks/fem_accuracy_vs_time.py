"""What accuracy costs in time: the FEM (softridge.fem) against every other model of the ridge.

Usage::

    python benchmarks/fem_accuracy_vs_time.py [--lam 1 1.5] [--ratio 0.8] [--refinements 1 2 3 4]
        [--figure FILE.png] [--table] [--table-refinement N] [--invert] [--json FILE]

1. Convergence / accuracy-time study (always): for each lam, gamma_l/2gamma_s = ``--ratio`` on the
   paper's scene, the FEM at each refinement (theta at the tip, theta at delta = 1 um, height, kink
   force, dofs, wall time, assembly throughput in elements/s, fraction of the time in the linear solver
   (factorisation + triangular solves)) and the observed order of convergence from the three finest
   refinements; then ONE table of every model -- Neumann, linear, the approximate formula
   (softridge.nonlinear_approx), the incremental profile (softridge.incremental.profile), the
   plane-strain FEM (at the second finest refinement) and the FEM at each refinement -- with its error
   against the finest FEM and its time.  ``--figure``: errors against wall time and dofs.
2. ``--table``: the closing-note table, lam in {1, 1.2, 1.5} x gamma_l/2gamma_s in {0.2, 0.5, 0.8}: FEM
   theta at the tip and at 1 um beside linear, Neumann and approx; FEM height beside the incremental
   one; kink force; the Eshelby force f^E_z (EDI) beside eq. eshelbyfinal.
3. ``--invert``: the gamma_s for which the FEM gives theta = 91.2 deg with gamma_l = 41 mN/m at lam = 1
   (Xu et al.; the paper says 24 mN/m, Neumann 29 mN/m), for the tip angle and for the angle at 1 um:
   FEM solves on a gamma_s grid, interpolated (monotone), then one check solve at each root.

4. ``--compare REV``: the default solve (``softridge.fem.solve(scene)``, default refinement) of this tree
   and of git revision REV (checked out in a temporary git worktree, run in a child process with its
   PYTHONPATH) side by side, interleaved, at each ``--lam`` (default 0.75 1 1.5 2) on the paper's scene:
   wall time, Newton iterations per load step, factorisations, theta at the tip, theta(1 um), height and
   their errors against this tree's refinement ``--reference`` (default 3) solve of the same run; plus this
   tree's own error estimate (FemResult.error) and its effectivity.  ``--compare-levels 1 2`` compares
   those refinements (each with the tree's other defaults, the error estimate included where the tree has
   one); ``--reference-data tests/data/fem_reference.json`` takes the reference values from that file
   (made by tests/data/make_fem_reference.py) instead of solving them; ``--figure`` then draws the error
   of each quantity against wall time for both trees; ``--best-of N`` runs every solve N times, the two trees
   alternating, and reports the fastest (factorisations: total, and on the finest level in brackets);
   ``--solve-options '{"mesh": "wide"}'`` passes further options to both trees' solves.

Timings are wall-clock on a shared machine: compare rows of one run, not runs.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

from softridge import nonlinear_approx as na
from softridge.scene import PAPER_SCENE

DELTA = 1e-6


def _scene(lam, ratio, gamma_s=PAPER_SCENE.gamma_s, gamma_l=None):
    gl = 2 * ratio * gamma_s if gamma_l is None else gamma_l
    return PAPER_SCENE.replace(stretch=lam, gamma_s=gamma_s, gamma_l=gl)


def fem_run(scene, **opts):
    """One FEM solve with its numbers (dict); ``failed`` with the reason if it did not converge."""
    from softridge import fem
    from softridge.fem.balance import tip_balances

    t0 = time.perf_counter()
    try:
        r = fem.solve(scene, **opts)
    except fem.FemConvergenceError as exc:
        return {"failed": " ".join(str(exc).split())[:120], "time": time.perf_counter() - t0, **opts}
    wall = time.perf_counter() - t0
    tm = r.timings
    out = {"refinement": r.options.refinement, "geometry": r.options.geometry, "ndofs": r.ndofs,
           "n_elements": r.mesh.n_elements, "theta": math.degrees(r.theta), "theta_1um": math.degrees(r.angle_at(DELTA)),
           "height": r.height, "kink_force": r.kink_force, "time": wall,
           "assembly_time": tm.get("assembly", float("nan")), "solve_time": tm.get("solve", float("nan")),
           "n_assembly": tm.get("n_assembly", 0), "steps": len(r.steps),
           "newton": sum(s["iterations"] for s in r.steps), "h_min": r.h_min, "min_angle": r.min_angle_deg}
    out["throughput"] = out["n_assembly"] * out["n_elements"] / out["assembly_time"] if out["assembly_time"] else float("nan")
    out["solver_fraction"] = out["solve_time"] / wall
    t1 = time.perf_counter()
    b = tip_balances(r)
    out.update(eshelby_r=b["bctl2"]["eshelby_r"], eshelby_r_spread=b["bctl2"]["eshelby_r_spread"],
               eshelby_z=b["bctl1"]["eshelby_z"], eshelby_z_spread=b["bctl1"]["eshelby_z_spread"],
               eshelbyfinal=b["eshelbyfinal"], bctl2=b["bctl2"]["residual"], bctl1=b["bctl1"]["residual"],
               bctl1_no_eshelby=b["bctl1"]["residual_without_eshelby"], global_z=b["global_z"]["residual_rel"],
               post_time=time.perf_counter() - t1)
    return out


def incremental_run(scene):
    """theta (slopes), theta at 1 um (chords of the linear profile) and height of eq. (solution)."""
    from softridge.incremental import profile

    t0 = time.perf_counter()
    rho = scene.drop_radius
    pr = profile(scene, np.array([rho - DELTA, rho, rho + DELTA]))
    z = pr.zeta
    a = np.array([-DELTA, z[0] - z[1]])
    b = np.array([DELTA, z[2] - z[1]])
    th1 = math.acos(float(a @ b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    return {"theta": math.degrees(pr.theta), "theta_1um": math.degrees(th1), "height": pr.height,
            "time": time.perf_counter() - t0}


def closed_forms(scene):
    out = {}
    for name, fn in (("neumann", na.neumann_angle), ("linear", na.linear_angle), ("approx", na.opening_angle)):
        t0 = time.perf_counter()
        try:
            v = math.degrees(fn(scene))
        except ValueError:
            v = float("nan")
        out[name] = {"theta": v, "theta_1um": v, "height": float("nan"), "time": time.perf_counter() - t0}
    out["approx"]["height"] = na.ridge_height_estimate(scene)
    return out


def _fmt(v, spec):
    width = int("".join(c for c in spec.split(".")[0] if c.isdigit()) or 0)
    return ("n/a".rjust(width) if v is None or (isinstance(v, float) and not math.isfinite(v))
            else format(v, spec))


def convergence_study(lam, ratio, refinements, log):
    scene = _scene(lam, ratio)
    runs = []
    for ref in refinements:
        out = fem_run(scene, refinement=ref)
        runs.append(out)
        log(f"  lam={lam} refinement {ref}: " + (f"FAILED {out['failed']}" if "failed" in out else
            f"theta {out['theta']:.5f}, theta_1um {out['theta_1um']:.5f} deg, height {out['height'] * 1e6:.6f} um, "
            f"kink {out['kink_force'] * 1e3:.5f} mN/m, {out['ndofs']} dofs, {out['time']:.1f} s, "
            f"linsolve fraction {out['solver_fraction']:.2f}, {out['throughput']:.3g} elements/s"))
    ok = [r for r in runs if "failed" not in r]
    plane = None
    if len(ok) >= 2:
        plane = fem_run(scene, refinement=ok[-2]["refinement"], geometry="plane")
    elif ok:
        plane = fem_run(scene, refinement=ok[-1]["refinement"], geometry="plane")
    inc = incremental_run(scene)
    return {"lam": lam, "ratio": ratio, "scene": scene, "runs": runs, "plane": plane, "incremental": inc,
            "closed": closed_forms(scene)}


def print_study(st):
    lam, ratio = st["lam"], st["ratio"]
    ok = [r for r in st["runs"] if "failed" not in r]
    print(f"\n## FEM convergence, lam = {lam}, gamma_l/2gamma_s = {ratio} (paper's scene)")
    print(f"{'ref':>3} {'dofs':>8} {'theta_tip':>11} {'theta_1um':>11} {'height_um':>11} {'kink_mN/m':>10} "
          f"{'steps':>5} {'newton':>6} {'time_s':>8} {'elem/s':>10} {'linsolve':>8}")
    for r in st["runs"]:
        if "failed" in r:
            print(f"{r.get('refinement', '?'):>3} FAILED after {r['time']:.1f} s: {r['failed']}")
            continue
        print(f"{r['refinement']:>3} {r['ndofs']:>8} {r['theta']:>11.5f} {r['theta_1um']:>11.5f} "
              f"{r['height'] * 1e6:>11.6f} {r['kink_force'] * 1e3:>10.5f} {r['steps']:>5} {r['newton']:>6} "
              f"{r['time']:>8.1f} {r['throughput']:>10.3g} {r['solver_fraction']:>8.2f}")
    if len(ok) >= 3:
        for key in ("theta", "theta_1um", "height"):
            a, b, c = (ok[i][key] for i in (-3, -2, -1))
            d1, d2 = abs(b - a), abs(c - b)
            order = math.log2(d1 / d2) if d1 > 0 and d2 > 0 else float("nan")
            print(f"# {key}: change between the two finest {c - b:+.3g}{' deg' if key != 'height' else ' m'}, "
                  f"observed order {order:.2f}")
    if not ok:
        return
    ref = ok[-1]
    print(f"\n## Every model vs the finest FEM (refinement {ref['refinement']}), lam = {lam}, "
          f"gamma_l/2gamma_s = {ratio}")
    print(f"{'model':<18} {'theta_tip':>10} {'err_deg':>9} {'theta_1um':>10} {'err_deg':>9} {'height_um':>10} "
          f"{'err_%':>8} {'time_s':>10}")
    rows = [(k, v) for k, v in st["closed"].items()]
    rows.append(("incremental", st["incremental"]))
    if st["plane"] is not None and "failed" not in st["plane"]:
        rows.append((f"plane FEM ref {st['plane']['refinement']}", st["plane"]))
    rows += [(f"FEM ref {r['refinement']}", r) for r in ok]
    for name, r in rows:
        eh = 100 * (r["height"] / ref["height"] - 1) if math.isfinite(r["height"]) else float("nan")
        print(f"{name:<18} {_fmt(r['theta'], '10.4f')} {_fmt(r['theta'] - ref['theta'], '+9.4f')} "
              f"{_fmt(r['theta_1um'], '10.4f')} {_fmt(r['theta_1um'] - ref['theta_1um'], '+9.4f')} "
              f"{_fmt(r['height'] * 1e6, '10.5f')} {_fmt(eh, '+8.3f')} {r['time']:>10.3g}")
    print(f"# Eshelby force (finest FEM): f_r = {ref['eshelby_r'] * 1e3:.3g} +- {ref['eshelby_r_spread'] * 1e3:.2g} mN/m, "
          f"f_z = {ref['eshelby_z'] * 1e3:.3g} +- {ref['eshelby_z_spread'] * 1e3:.2g} mN/m (spread over 4 EDI domains); "
          f"eq. eshelbyfinal {ref['eshelbyfinal'] * 1e3:.3g} mN/m")
    print(f"# BCTL2 residual {ref['bctl2'] * 1e3:.3g} mN/m (= kink force - f_r), BCTL1 residual {ref['bctl1'] * 1e3:.3g} "
          f"mN/m ({ref['bctl1_no_eshelby'] * 1e3:.3g} without f^E_z), global vertical balance {ref['global_z']:.1e}")


def closing_table(refinement, log):
    rows = []
    for lam in (1.0, 1.2, 1.5):
        for ratio in (0.2, 0.5, 0.8):
            s = _scene(lam, ratio)
            opts = {} if refinement is None else {"refinement": refinement}
            f = fem_run(s, **opts)
            inc = incremental_run(s)
            cf = closed_forms(s)
            rows.append({"lam": lam, "ratio": ratio, "fem": f, "inc": inc, "closed": cf})
            log(f"  table lam={lam} ratio={ratio}: " + ("FAILED" if "failed" in f else f"{f['time']:.1f} s"))
    print("\n## Closing-note table (paper's scene; angles in deg, heights in um, forces in mN/m)")
    print(f"{'lam':>4} {'gl/2gs':>6} {'FEM_tip':>8} {'FEM_1um':>8} {'linear':>8} {'neumann':>8} {'approx':>8} "
          f"{'FEM_h':>8} {'inc_h':>8} {'kink':>8} {'fE_z':>9} {'eshfinal':>9} {'time_s':>7}")
    for row in rows:
        f, inc, cf = row["fem"], row["inc"], row["closed"]
        failed = "failed" in f
        g = (lambda k, spec, scale=1.0: "failed" if failed else _fmt(f[k] * scale, spec))
        print(f"{row['lam']:>4} {row['ratio']:>6} {g('theta', '8.3f')} {g('theta_1um', '8.3f')} "
              f"{cf['linear']['theta']:>8.3f} {_fmt(cf['neumann']['theta'], '8.3f')} {cf['approx']['theta']:>8.3f} "
              f"{g('height', '8.4f', 1e6)} {inc['height'] * 1e6:>8.4f} {g('kink_force', '8.4f', 1e3)} "
              f"{g('eshelby_z', '9.4f', 1e3)} {g('eshelbyfinal', '9.4f', 1e3)} {f['time']:>7.1f}")
    return rows


def invert_91(refinement, log, grid=(22e-3, 25e-3, 28e-3, 31e-3)):
    from scipy.interpolate import PchipInterpolator

    target = 91.2
    gl = 41e-3
    opts = {} if refinement is None else {"refinement": refinement}
    pts = []
    for gs in grid:
        f = fem_run(_scene(1.0, None, gamma_s=gs, gamma_l=gl), **opts)
        log(f"  invert: gamma_s = {gs * 1e3:.1f} mN/m: " + ("FAILED" if "failed" in f else f"theta {f['theta']:.3f}, "
            f"theta_1um {f['theta_1um']:.3f} deg, {f['time']:.1f} s"))
        if "failed" not in f:
            pts.append((gs, f["theta"], f["theta_1um"]))
    print("\n## gamma_s reproducing theta = 91.2 deg, gamma_l = 41 mN/m, lam = 1 (paper: 24 mN/m; Neumann: "
          f"{gl / (2 * math.sin((math.pi - math.radians(target)) / 2)) * 1e3:.2f} mN/m; linear: "
          f"{gl / (math.pi - math.radians(target)) * 1e3:.2f} mN/m)")
    print(f"{'gamma_s_mN/m':>12} {'theta_tip':>10} {'theta_1um':>10}")
    for gs, a, b in pts:
        print(f"{gs * 1e3:>12.2f} {a:>10.4f} {b:>10.4f}")
    out = {}
    if len(pts) >= 2:
        gs_arr = np.array([p[0] for p in pts])
        for k, name in ((1, "tip"), (2, "1um")):
            th = np.array([p[k] for p in pts])
            if not (th.min() <= target <= th.max()):
                print(f"# {name}: 91.2 deg outside the grid's range [{th.min():.3f}, {th.max():.3f}]")
                continue
            inv = PchipInterpolator(th, gs_arr) if np.all(np.diff(th) > 0) else None
            if inv is None:
                print(f"# {name}: theta not monotone on the grid")
                continue
            gs0 = float(inv(target))
            chk = fem_run(_scene(1.0, None, gamma_s=gs0, gamma_l=gl), **opts)
            val = chk.get("theta" if k == 1 else "theta_1um", float("nan"))
            out[name] = (gs0, val)
            print(f"# angle at the {name}: gamma_s = {gs0 * 1e3:.3f} mN/m (check solve: theta = {_fmt(val, '.4f')} deg)")
    return pts, out


def make_figure(path, studies):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.3))
    for st, mk in zip(studies, "os^v"):
        ok = [r for r in st["runs"] if "failed" not in r]
        if len(ok) < 2:
            continue
        ref = ok[-1]
        for key, col, label in (("theta", "C0", "theta tip"), ("theta_1um", "C1", "theta 1 um")):
            e = [abs(r[key] - ref[key]) for r in ok[:-1]]
            axes[0].loglog([r["time"] for r in ok[:-1]], e, mk + "-", color=col, label=f"{label}, lam={st['lam']}")
        eh = [abs(r["height"] / ref["height"] - 1) for r in ok[:-1]]
        axes[1].loglog([r["ndofs"] for r in ok[:-1]], eh, mk + "-", color="C2", label=f"height, lam={st['lam']}")
        for name, r in st["closed"].items():
            if math.isfinite(r["theta"]):
                axes[0].axhline(abs(r["theta"] - ref["theta"]), ls=":", lw=0.8, color="gray")
                axes[0].text(axes[0].get_xlim()[0] if False else ok[0]["time"], abs(r["theta"] - ref["theta"]),
                             f"{name} lam={st['lam']}", fontsize=6, color="gray")
    axes[0].set_xlabel("wall time per solve [s]")
    axes[0].set_ylabel("|theta - theta(finest FEM)| [deg]")
    axes[1].set_xlabel("dofs")
    axes[1].set_ylabel("|height / height(finest) - 1|")
    for a in axes:
        a.legend(fontsize=7)
        a.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"FEM accuracy vs cost, gamma_l/2gamma_s = {studies[0]['ratio']} (paper's scene)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


_CHILD = r"""
import json, math, sys, time
from softridge import fem
from softridge.scene import PAPER_SCENE
lam, ratio, ref = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
fem.solve(PAPER_SCENE.replace(gamma_l=1e-3), refinement=1)  # compile / load the Numba cache
s = PAPER_SCENE.replace(stretch=lam, gamma_l=2 * ratio * PAPER_SCENE.gamma_s)
est = len(sys.argv) > 4 and sys.argv[4] == "est"  # a compared solve: the tree's own defaults otherwise
opts = {} if ref == "default" else {"refinement": int(ref), **({} if est else {"error_estimate": False})}
opts.update(json.loads(sys.argv[5]) if len(sys.argv) > 5 else {})  # --solve-options
t0 = time.perf_counter()
try:
    r = fem.solve(s, **opts)
except Exception as exc:
    print(json.dumps({"failed": " ".join(str(exc).split())[:160], "time": time.perf_counter() - t0}))
    sys.exit(0)
wall = time.perf_counter() - t0
tm = r.timings
its = [st["iterations"] for st in r.steps]
import softridge
out = {"file": softridge.__file__, "time": wall, "theta": r.theta, "theta_1um": r.angle_at(1e-6), "height": r.height, "ndofs": r.ndofs,
       "refinement": r.options.refinement, "steps": len(its), "newton": sum(its), "n_factor": tm.get("n_factor"),
       "krylov": tm.get("krylov_iterations", 0), "fine_factor": tm["levels"][-1]["factorisations"] if "levels" in tm else None,
       "error": getattr(r, "error", None), "notes": r.notes}
print(json.dumps(out, default=float))
"""


def _child(pythonpath, lam, ratio, ref, est=False, options=None):
    import os
    import subprocess

    env = dict(os.environ, PYTHONPATH=pythonpath)
    # cwd = the tree itself: "python -c" puts the working directory first on sys.path
    out = subprocess.run([sys.executable, "-c", _CHILD, str(lam), str(ratio), str(ref), "est" if est else "-",
                          json.dumps(options or {})],
                         env=env,
                         capture_output=True, text=True, cwd=pythonpath)
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith("{")]
    if lines:
        doc = json.loads(lines[-1])
        doc["code"] = pythonpath
        return doc
    return json.loads(lines[-1]) if lines else {"failed": out.stderr.strip().splitlines()[-1:], "time": float("nan")}


def _print_rows(lam, ref, new, prev, deg):
    for name, r in (("new", new), ("old", prev)):
        if "failed" in r or "failed" in ref:
            print(f"| {lam} | {name} | | | {r.get('time', float('nan')):.1f} | failed: "
                  f"{r.get('failed', ref.get('failed'))} |", flush=True)
            continue
        print(f"| {lam} | {name} | {r['refinement']} | {r['ndofs']} | {r['time']:.2f} | {r['steps']} | "
              f"{r['newton'] / max(r['steps'], 1):.1f} | {r['n_factor']}"
              f"{'' if r.get('fine_factor') is None else ' (%d)' % r['fine_factor']} | {deg(r['theta']):.4f} | "
              f"{deg(r['theta'] - ref['theta']):+.4f} | {deg(r['theta_1um']):.4f} | "
              f"{deg(r['theta_1um'] - ref['theta_1um']):+.4f} | {r['height'] * 1e6:.5f} | "
              f"{100 * (r['height'] / ref['height'] - 1):+.4f} |", flush=True)
    e = new.get("error") or {}
    if e and "failed" not in new and "failed" not in ref:
        def eff(est, act):
            return f"{est:.2e} ({est / act:.1f}x)" if act else f"{est:.2e}"
        print(f"| {lam} | new est. | | | | | | | | {eff(deg(e['theta']), abs(deg(new['theta'] - ref['theta'])))} | "
              f"| {eff(deg(e['theta_1um']), abs(deg(new['theta_1um'] - ref['theta_1um'])))} | | "
              f"{eff(100 * e['height'] / ref['height'], abs(100 * (new['height'] / ref['height'] - 1)))} |",
              flush=True)


def _stored_reference(path, lam, ratio):
    """The reference values of tests/data/fem_reference.json for (lam, ratio), or None; the tip angle's is the
    converged one (h_min -> 0, ``tip_limit``) where the file has it."""
    if not path:
        return None
    doc = json.loads(open(path).read())
    for entry in doc["scenes"].values():
        sc = entry["scene"]
        if math.isclose(sc["stretch"], lam) and math.isclose(sc["gamma_l"], 2 * ratio * sc["gamma_s"]) and all(
                math.isclose(sc[k], getattr(PAPER_SCENE, k)) for k in ("shear_modulus", "thickness", "drop_radius")):
            tip = {"theta": entry["tip_limit"]["theta"]} if "tip_limit" in entry else {}
            return {**entry["reference"], **tip, "refinement": entry["level"], "source": path}
    return None


def compare_figure(path, rows, rev):
    """Error against wall time, one panel per quantity, both trees, every lam and compared level."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    quantities = (("theta", "theta at the tip [deg]", math.degrees), ("theta_1um", "theta(1 um) [deg]", math.degrees),
                  ("height", "height [%]", None))
    colors = {}
    for lam, ref, runs in rows:
        c = colors.setdefault(lam, f"C{len(colors)}")
        for code, marker, ls in (("new", "o", "-"), ("old", "s", "--")):
            pts = [(r["time"], r) for level, new, old in runs for r in ((new if code == "new" else old),)
                   if "failed" not in r]
            pts.sort(key=lambda p: p[0])
            for ax, (q, label, f) in zip(axes, quantities):
                err = [abs(f(r[q] - ref[q])) if f else abs(100 * (r[q] / ref[q] - 1)) for _, r in pts]
                ax.loglog([p[0] for p in pts], err, marker=marker, ls=ls, color=c,
                          label=f"lam {lam:g} {'this tree' if code == 'new' else rev}")
    from matplotlib.ticker import NullFormatter, ScalarFormatter

    for ax, (q, label, _) in zip(axes, quantities):
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel(f"|error| of {label}")
        ax.grid(True, which="both", alpha=0.3)
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_formatter(NullFormatter())  # the labels of a narrow decade overlap
    axes[0].legend(fontsize=7)
    fig.suptitle("FEM error vs wall time (paper scene, gamma_l/2gamma_s = 0.8; points: the compared refinements)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def _best(runs):
    """The fastest of repeated child runs of one solve (the others only give the spread, ``times``)."""
    ok = [r for r in runs if "failed" not in r]
    if not ok:
        return runs[0]
    return {**min(ok, key=lambda r: r["time"]), "times": [r["time"] for r in runs]}


def compare(rev, lams, ratio, reference, log, levels=("default",), reference_data=None, figure=None, best_of=1,
            options=None):
    """--compare REV (module docstring, item 4); ``best_of``: each solve that many times, the trees alternating."""
    import os
    import subprocess
    import tempfile

    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    tmp = tempfile.mkdtemp(prefix="fem_compare_")
    old = os.path.join(tmp, "rev")
    subprocess.run(["git", "-C", here, "worktree", "add", "--detach", "-f", old, rev], check=True,
                   capture_output=True)
    deg = math.degrees
    against = (f"the stored reference values of {reference_data}" if reference_data
               else f"this tree's refinement {reference}")
    print(f"# default solve, paper scene, gamma_l/2gamma_s = {ratio}; errors against {against}; "
          f"'new' = this tree, 'old' = {rev}; est = this tree's FemResult.error (effectivity)")
    print("| lam | code | ref | dofs | time [s] | load steps | Newton it. per step | factorisations | theta tip "
          "[deg] | err | theta(1um) [deg] | err | height [um] | err [%] |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|", flush=True)
    rows = []
    try:
        for lam in lams:
            ref = _stored_reference(reference_data, lam, ratio)
            if ref is None:
                log(f"lam = {lam}: reference (refinement {reference}) ...")
                ref = _child(here, lam, ratio, reference)
            runs = []
            for level in levels:
                pairs = [(_child(here, lam, ratio, level, est=True, options=options),
                          _child(old, lam, ratio, level, est=True, options=options)) for _ in range(best_of)]
                new, prev = _best([a for a, _ in pairs]), _best([b for _, b in pairs])
                runs.append((level, new, prev))
                log(f"lam = {lam}, {level}: new {new.get('times', new.get('time'))} s, "
                    f"{rev} {prev.get('times', prev.get('time'))} s")
                _print_rows(lam, ref, new, prev, deg)
            rows.append((lam, ref, runs))
    finally:
        subprocess.run(["git", "-C", here, "worktree", "remove", "--force", old], capture_output=True)
    if figure:
        compare_figure(figure, rows, rev)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lam", type=float, nargs="+", default=[1.0, 1.5])
    ap.add_argument("--ratio", type=float, default=0.8)
    ap.add_argument("--refinements", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--figure", default=None)
    ap.add_argument("--table", action="store_true")
    ap.add_argument("--table-refinement", type=int, default=None)
    ap.add_argument("--invert", action="store_true")
    ap.add_argument("--skip-study", action="store_true", help="only --table / --invert")
    ap.add_argument("--json", default=None, help="write all numbers to this JSON file")
    ap.add_argument("--compare", default=None, metavar="REV", help="default solve side by side with git REV")
    ap.add_argument("--reference", type=int, default=3, help="--compare: refinement of the reference solve")
    ap.add_argument("--compare-levels", nargs="+", default=["default"],
                    help="--compare: the solves compared (refinements and/or 'default'), each with the tree's defaults")
    ap.add_argument("--best-of", type=int, default=1, help="--compare: each solve N times (trees alternating), the fastest")
    ap.add_argument("--solve-options", default="{}", help="--compare: JSON of further fem.solve options of both trees")
    ap.add_argument("--reference-data", default=None,
                    help="--compare: take the reference values from this JSON (tests/data/fem_reference.json) "
                         "where it has the scene")
    args = ap.parse_args(argv)

    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    doc = {}
    studies = []
    if args.compare:
        lams = args.lam if any(a.startswith("--lam") for a in (argv or sys.argv[1:])) else [0.75, 1.0, 1.5, 2.0]
        doc["compare"] = compare(args.compare, lams, args.ratio, args.reference, log, levels=args.compare_levels,
                                 reference_data=args.reference_data, figure=args.figure, best_of=args.best_of,
                                 options=json.loads(args.solve_options))
        args.skip_study = True
    if not args.skip_study:
        for lam in args.lam:
            st = convergence_study(lam, args.ratio, args.refinements, log)
            print_study(st)
            sys.stdout.flush()
            studies.append(st)
        doc["studies"] = [{k: v for k, v in st.items() if k != "scene"} for st in studies]
        if args.figure and studies:
            make_figure(args.figure, studies)
    if args.table:
        doc["table"] = closing_table(args.table_refinement, log)
        sys.stdout.flush()
    if args.invert:
        pts, roots = invert_91(args.table_refinement, log)
        doc["invert"] = {"grid": pts, "roots": roots}
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(doc, fh, indent=1, default=str)


if __name__ == "__main__":
    main()
