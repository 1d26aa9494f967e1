"""What accuracy costs in time: every model of the ridge on the paper's scene, placed by its error and its time.

For theta(1 um) (the opening angle seen at delta = 1 um from the tip) and the ridge height on the paper's
scene (``softridge.scene.PAPER_SCENE``, gamma_l/2gamma_s = 0.8) at lam = 1 and 1.5, each model -- linear,
Neumann, the approximate formula of Masurel et al. (eq. opening angle), the incremental profile, the fast
nonlinear model (``softridge.fast_nonlinear``) and the FEM at refinements 1-3 -- against the converged FEM
(refinement 4 by default, with its own error estimate from its parent mesh), and its warm wall time (median of
repeats, every model timed in the same run).

Usage::

    python benchmarks/accuracy_vs_time.py --reference-only     # the reference solves only (cached, resumable)
    python benchmarks/accuracy_vs_time.py [--lam 1 1.5] [--fem-refinements 1 2 3] [--repeats 5]
        [--figure benchmarks/accuracy_vs_time.png] [--markdown]

The reference solves are cached in ``accuracy_vs_time_reference.json`` next to this script (keyed by lam,
gamma_l/2gamma_s and refinement), so a re-run costs only the timed models.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
CACHE = HERE / "accuracy_vs_time_reference.json"
DELTA = 1e-6  # m: the observation scale of theta(1 um)
RATIO = 0.8   # gamma_l / (2 gamma_s) of the paper's scene
DELTAS_STORED = (1e-8, 1e-7, 1e-6, 3e-6, 1e-5)


def _scene(lam):
    from softridge.scene import PAPER_SCENE

    return PAPER_SCENE.replace(stretch=lam, gamma_l=2 * RATIO * PAPER_SCENE.gamma_s)


def _key(lam, refinement):
    return f"lam={lam:g},ratio={RATIO:g},refinement={refinement}"


def _load_cache() -> dict:
    return json.loads(CACHE.read_text()) if CACHE.exists() else {}


def _commit() -> str:
    try:
        return subprocess.run(["git", "-C", str(HERE), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True).stdout.strip()
    except OSError:
        return "unknown"


def _fem_tree() -> str:
    """The git tree hash of softridge/fem (which FEM code solved), independent of unrelated commits."""
    try:
        return subprocess.run(["git", "-C", str(HERE), "rev-parse", "--short", "HEAD:softridge/fem"],
                              capture_output=True, text=True).stdout.strip()
    except OSError:
        return "unknown"


def reference(lam: float, refinement: int, *, recompute: bool = False) -> dict:
    """The reference FEM solve (``softridge.fem.solve(scene, refinement=...)``, error estimate on): from the
    cache, or solved now and cached (the file is rewritten after every solve: resumable)."""
    cache = _load_cache()
    key = _key(lam, refinement)
    if key in cache and not recompute:
        return cache[key]
    from softridge import fem

    tree = _fem_tree()
    t0 = time.perf_counter()
    r = fem.solve(_scene(lam), refinement=refinement, max_time=6 * 3600.0)
    wall = time.perf_counter() - t0
    entry = {"lam": lam, "ratio": RATIO, "refinement": refinement, "ndofs": r.ndofs,
             "theta_tip": r.theta, "height": r.height,
             "angle_at": {f"{d:g}": r.angle_at(d) for d in DELTAS_STORED},
             "error": {"theta_tip": r.error.get("theta"), "height": r.error.get("height"),
                       "theta_1um": r.angle_error(DELTA)},
             "wall_time_s": wall, "notes": list(r.notes), "commit": _commit(), "fem_tree": tree,
             "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    cache = _load_cache()
    cache[key] = entry
    CACHE.write_text(json.dumps(cache, indent=1, sort_keys=True) + "\n")
    return entry


def incremental_angle(scene, delta):
    """Chord angle (rad) of the incremental profile (eq. solution, ``softridge.incremental.profile``) seen at
    Euclidean distance ``delta`` from the tip: on each side the x > 0 with x^2 + (zeta(rho +- x) - zeta(rho))^2 =
    delta^2 (brentq; the theory has no radial displacement), then the angle between the two chords."""
    from scipy.optimize import brentq

    from softridge.incremental import profile

    rho = scene.drop_radius
    z0 = float(profile(scene, rho).zeta)
    chords = []
    for side in (-1.0, 1.0):
        def f(x):
            return x * x + (float(profile(scene, rho + side * x).zeta) - z0) ** 2 - delta * delta
        x = brentq(f, 1e-9 * delta, delta, xtol=1e-15 * delta, rtol=1e-13)
        chords.append((side * x, float(profile(scene, rho + side * x).zeta) - z0))
    (ax, az), (bx, bz) = chords
    c = (ax * bx + az * bz) / (math.hypot(ax, az) * math.hypot(bx, bz))
    return math.acos(max(-1.0, min(1.0, c)))


def _median_time(fn, repeats):
    """(last value, median wall time of ``repeats`` calls, s)."""
    import statistics

    times, value = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - t0)
    return value, statistics.median(times)


CHEAP = ("linear", "neumann", "approx", "incremental", "fast nonlinear")


def model_rows(lam, fem_refinements, repeats, fem_repeats, models=CHEAP + ("fem",)):
    """Every model's theta(1 um) (rad, None if it has none), height (m or None), stated errors, warm time.

    ``models``: the subset to run (names of :data:`CHEAP` and ``"fem"`` for the FEM rows)."""
    from softridge import fast_nonlinear as fn
    from softridge import nonlinear_approx as na
    from softridge.incremental import ridge_height

    scene = _scene(lam)
    rows = []

    def closed(name, angle, height=None):
        if name not in models:
            return
        def both():
            return angle(scene), (height(scene) if height else None)
        (both(), both())  # warm
        (th, h), t = _median_time(both, 20 * repeats)
        rows.append({"model": name, "theta_1um": th, "height": h, "time": t,
                     "what": "tip angle of the closed form (no observation scale)"})

    closed("linear", na.linear_angle)
    closed("neumann", na.neumann_angle)
    closed("approx", na.opening_angle, na.ridge_height_estimate)
    if "approx" in models:
        rows[-1]["what"] += "; height: the paper's estimate a gamma_l/(mu g_inf), a = 1/4"

    def inc():
        return incremental_angle(scene, DELTA), ridge_height(scene)
    if "incremental" in models:
        inc()  # Numba compilation / cache load
        (th, h), t = _median_time(inc, repeats)
        rows.append({"model": "incremental", "theta_1um": th, "height": h, "time": t,
                     "what": "chord angle of the incremental profile at 1 um; height zeta(rho)"})

    def fast():
        p = fn.predict(scene)
        return p.angle_at(DELTA), p.height, p.angle_error(DELTA), p.error["height"]
    if "fast nonlinear" in models:
        try:
            fast()
        except fn.OutOfDomain as exc:
            rows.append({"model": "fast nonlinear", "theta_1um": None, "height": None, "time": None,
                         "what": " ".join(str(exc).split())})
        else:
            (th, h, e_th, e_h), t = _median_time(fast, 20 * repeats)
            rows.append({"model": "fast nonlinear", "theta_1um": th, "height": h, "time": t, "stated_theta": e_th,
                         "stated_height": e_h, "what": "Prediction.angle_at(1 um), Prediction.height",
                         "table": fn.table_info().get("date_utc") if hasattr(fn, "table_info") else None})
    if "fem" not in models:
        return rows
    from softridge import fem

    fem.solve(scene, refinement=1)  # warm: Numba kernels loaded
    for k in fem_refinements:
        def solve():
            return fem.solve(scene, refinement=k)
        r, t = _median_time(solve, fem_repeats.get(k, 1))
        rows.append({"model": f"FEM ref {k}", "theta_1um": r.angle_at(DELTA), "height": r.height, "time": t,
                     "stated_theta": r.angle_error(DELTA), "stated_height": r.error.get("height"),
                     "ndofs": r.ndofs, "what": "FemResult.angle_at(1 um), FemResult.height (error estimate "
                                               "included in the time)"})
    return rows


def _fmt(v, spec, none="n/a"):
    return none if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, spec)


def table(lam, ref, rows, markdown=False):
    """The rows with their errors against the reference, as text (or a markdown table)."""
    th_ref, h_ref = ref["angle_at"]["1e-06"], ref["height"]
    out = []
    head = ["model", "theta(1um) [deg]", "err [deg]", "stated [deg]", "height [um]", "err [%]", "stated [%]",
            "warm time [s]"]
    if markdown:
        out.append("| " + " | ".join(head) + " |")
        out.append("|" + "|".join(["---"] + ["---:"] * (len(head) - 1)) + "|")
    else:
        out.append(f"{head[0]:<16}" + "".join(f"{h:>17}" for h in head[1:]))
    for r in rows:
        th, h = r["theta_1um"], r["height"]
        cells = [r["model"],
                 _fmt(None if th is None else math.degrees(th), ".4f"),
                 _fmt(None if th is None else math.degrees(th - th_ref), "+.2e"),
                 _fmt(None if r.get("stated_theta") is None else math.degrees(r["stated_theta"]), ".2e", ""),
                 _fmt(None if h is None else h * 1e6, ".5f"),
                 _fmt(None if h is None else 100 * (h - h_ref) / h_ref, "+.2e"),
                 _fmt(None if r.get("stated_height") is None else 100 * r["stated_height"] / h_ref, ".2e", ""),
                 _fmt(r["time"], ".3g")]
        out.append("| " + " | ".join(cells) + " |" if markdown else f"{cells[0]:<16}" + "".join(
            f"{c:>17}" for c in cells[1:]))
    return "\n".join(out)


def figure(path, results):
    """Error against warm time, theta(1 um) and height panels, one marker per model and lam."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    markers = {1.0: "o", 1.5: "s"}
    colors = {}
    for lam_text, res in results.items():
        lam, ref = float(lam_text), res["reference"]
        for ax, key, scale, refval, stated in ((axes[0], "theta_1um", 180 / math.pi, ref["angle_at"]["1e-06"],
                                                "stated_theta"),
                                               (axes[1], "height", None, ref["height"], "stated_height")):
            for r in res["rows"]:
                v = r[key]
                if v is None or r["time"] is None:
                    continue
                err = abs(v - refval) * (scale if scale else 100 / refval)
                c = colors.setdefault(r["model"], f"C{len(colors)}")
                ax.loglog(r["time"], max(err, 1e-6), markers[lam], color=c, ms=7, mfc="none" if lam > 1 else c,
                          label=f"{r['model']}" if lam == 1.0 else None)
                if r.get(stated) is not None:
                    ax.plot([r["time"]] * 2, [max(err, 1e-6), r[stated] * (scale if scale else 100 / refval)],
                            color=c, lw=0.8, alpha=0.6)
            e_ref = ref["error"]["theta_1um" if key == "theta_1um" else "height"]
            ax.axhline(e_ref * (scale if scale else 100 / refval), color="gray", ls=":", lw=0.8)
    axes[0].set_ylabel(r"$|\theta(1\,\mu m) - \theta_{ref}|$ (deg)")
    axes[1].set_ylabel(r"$|h - h_{ref}|/h_{ref}$ (%)")
    for ax in axes:
        ax.set_xlabel("warm wall time per prediction (s)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    refinement = next(iter(results.values()))["reference"]["refinement"]
    fig.suptitle(f"Paper's scene, gamma_l/2gamma_s = {RATIO}: filled lam = 1, open lam = 1.5; reference FEM "
                 f"refinement {refinement} (dotted: its own error estimate; thin bars: a model's stated error)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None) -> None:
    global CACHE
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lam", type=float, nargs="+", default=[1.0, 1.5])
    ap.add_argument("--reference-refinement", type=int, default=4)
    ap.add_argument("--reference-only", action="store_true", help="compute the missing reference solves, then stop")
    ap.add_argument("--fem-refinements", type=int, nargs="*", default=[1, 2, 3])
    ap.add_argument("--repeats", type=int, default=5, help="repeats of the fast models (x20 for the closed forms)")
    ap.add_argument("--fem-repeats", type=str, default="1:3,2:3,3:1", help="repeats per FEM refinement, k:n,...")
    ap.add_argument("--figure", metavar="FILE.png")
    ap.add_argument("--json", metavar="FILE", default=str(HERE / "accuracy_vs_time.json"),
                    help="where the rows of this run are written (and read with --from-json)")
    ap.add_argument("--from-json", action="store_true", help="redraw the tables and figure from --json, no solves")
    ap.add_argument("--models", metavar="A,B", help="run only these (linear, neumann, approx, incremental, "
                                                    "fast nonlinear, fem) and merge their rows into --json")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--cache", metavar="FILE", default=str(CACHE), help="the reference cache (default: next to "
                                                                       "this script)")
    opts = ap.parse_args(argv)
    CACHE = Path(opts.cache)
    if opts.reference_only:
        for lam in opts.lam:
            _print_reference(lam, reference(lam, opts.reference_refinement), opts.reference_refinement)
        return
    if opts.from_json:
        results = json.loads(Path(opts.json).read_text())["results"]
    else:  # the timed run needs no reference: the errors are taken at print time
        fem_repeats = {int(k): int(n) for k, n in (x.split(":") for x in opts.fem_repeats.split(",") if x)}
        models = tuple(m.strip() for m in opts.models.split(",")) if opts.models else CHEAP + ("fem",)
        stamp = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "commit": _commit(),
                 "fem_tree": _fem_tree(), "load_average": round(os.getloadavg()[0], 1)}
        new = {f"{lam:g}": model_rows(lam, opts.fem_refinements, opts.repeats, fem_repeats, models) for lam in opts.lam}
        old = json.loads(Path(opts.json).read_text())["results"] if Path(opts.json).exists() and opts.models else {}
        results = {}
        for lam_text, rows in new.items():  # rows of this run replace those of the same models, others are kept
            for r in rows:
                r["run"] = stamp
            names = {r["model"] for r in rows}
            kept = [r for r in old.get(lam_text, {}).get("rows", []) if r["model"] not in names]
            order = {m: i for i, m in enumerate(CHEAP)}
            results[lam_text] = {"rows": sorted(kept + rows, key=lambda r: (order.get(r["model"], 99), r["model"]))}
        Path(opts.json).write_text(json.dumps({"python": sys.version.split()[0], "results": results}, indent=1)
                                   + "\n")
    cache = _load_cache()
    for lam_text, res in results.items():
        key = _key(float(lam_text), opts.reference_refinement)
        if key not in cache:
            print(f"\n(no reference for lam = {lam_text} yet: run with --reference-only)")
            continue
        res["reference"] = cache[key]
        _print_reference(float(lam_text), cache[key], opts.reference_refinement)
        print(f"## lam = {lam_text}, gamma_l/2gamma_s = {RATIO}: errors against FEM refinement "
              f"{opts.reference_refinement}")
        print(table(float(lam_text), cache[key], res["rows"], markdown=opts.markdown))
        runs = {}
        for r in res["rows"]:
            runs.setdefault(json.dumps(r.get("run"), sort_keys=True), []).append(r["model"])
        for stamp, names in runs.items():
            print(f"# timed in run {stamp}: {', '.join(names)}")
        for r in res["rows"]:
            if r["theta_1um"] is None and r["height"] is None:
                print(f"# {r['model']}: {r['what']}")
    if opts.figure and all("reference" in r for r in results.values()):
        figure(opts.figure, results)
        print(f"\nfigure: {opts.figure}")


def _print_reference(lam, e, refinement):
    print(f"\nreference lam={lam:g} refinement {refinement} ({e['ndofs']} dofs): theta(1um) "
          f"{math.degrees(e['angle_at']['1e-06']):.5f} deg (own estimate {math.degrees(e['error']['theta_1um']):.2g} "
          f"deg), height {e['height'] * 1e6:.6f} um (own estimate {e['error']['height'] * 1e6:.2g} um); solved in "
          f"{e['wall_time_s']:.0f} s (nice 19, shared machine), FEM code tree {e.get('fem_tree', '?')}", flush=True)


if __name__ == "__main__":
    main()
