"""Is the nonlinear correction local?  FEM minus incremental theory at fixed delta / l_s over the scene sizes.

Usage::

    python benchmarks/fast_nonlinear_study.py [--refinement 1] [--quick] [--json FILE] [--figure FILE.png]
        [--fresh] [--check] [--max-time S]

The inner-outer hypothesis for a fast nonlinear model: the nonlinearity sits near the contact line (scale
l_s = gamma_s / 2 mu), the far field is the incremental solution, so the differences

    d_theta(delta) = theta_FEM(delta) - theta_inc(delta)        (chord angle seen at distance delta)
    d_h            = h_FEM - h_inc                              (ridge height)

at fixed delta / l_s should depend on (gamma_l / 2 gamma_s, lam) only once H / l_s and rho / l_s are large.
This script measures them on the paper's material (mu = 1 kPa, gamma_s = 30 mN/m, alpha = 90 deg) over
H / l_s in {1, 2, 5, 10} x rho / H in {2, 5, 17} plus (20, 17) and (10, 50) (gamma_l / 2 gamma_s = 0.8, lam = 1
and 1.5), four sizes at gamma_l / 2 gamma_s = 0.2 and 0.5, and the plane-strain local FEM (``geometry="plane"``)
at rho / H = 17 (and 2, 5 at H / l_s = 10).

Definitions.
- theta_FEM(delta) = ``FemResult.angle_at(delta)``: the angle at the deformed tip between the chords to the
  deformed surface points at Euclidean distance delta, one on each side (current configuration); its error is
  ``FemResult.angle_error(delta)`` (difference to the parent-mesh solution), the height's ``error["height"]``.
- theta_inc(delta): the same definition on the incremental profile (``softridge.incremental.profile``, eq.
  (solution); the surface point of prestretched radius r' is at (r', zeta(r')), the theory has no radial
  displacement): on each side the x > 0 with x^2 + (zeta(rho +- x) - zeta(rho))^2 = delta^2 (brentq), then
  the angle between the two chords.  h_inc = ``ProfileResult.height`` = zeta(rho).
- h_FEM = ``FemResult.height`` = zeta(tip) - zeta(L), L = rho + 40 h.

Every solve is appended to the JSON-lines file (``--json``) as it finishes; a re-run reuses the rows of the
same refinement (resumable) unless ``--fresh``.  ``--check`` also re-runs ten of the gamma_l/2gamma_s = 0.8
cases one refinement finer and prints the change, to tell size effects from discretisation error.  The table and the figure are drawn from that file.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

MU = 1e3
GAMMA_S = 30e-3
L_S = GAMMA_S / (2 * MU)  # 15 um
DELTAS = (1e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0)  # delta / l_s
HERE = Path(__file__).resolve().parent


def scene_of(ratio, lam, h_ls, rho_h):
    from softridge.scene import Scene

    H = h_ls * L_S
    return Scene(shear_modulus=MU, thickness=H, gamma_s=GAMMA_S, gamma_l=2 * ratio * GAMMA_S,
                 drop_radius=rho_h * H, stretch=lam, contact_angle=math.pi / 2)


def cases(quick):
    """(geometry, ratio, lam, H/l_s, rho/H) in the order they are run (most informative first)."""
    sizes = [(h, r) for h in (1, 2, 5, 10) for r in (2, 5, 17)]
    if quick:
        return [("axi", 0.8, 1.0, h, r) for h, r in ((2, 5), (10, 17))] + [("plane", 0.8, 1.0, 10, 17)]
    out = []
    for lam in (1.0, 1.5):
        out += [("axi", 0.8, lam, h, r) for h, r in sizes]
    for lam in (1.0, 1.5):
        out += [("plane", 0.8, lam, h, 17) for h in (1, 2, 5, 10)]
    for lam in (1.0, 1.5):  # larger layers and drops: does the size dependence die out?
        out += [("axi", 0.8, lam, 20, 17), ("axi", 0.8, lam, 10, 50), ("plane", 0.8, lam, 20, 17)]
    for lam in (1.0, 1.5):  # does the plane model (rho only in the Laplace pressure) follow rho/H?
        out += [("plane", 0.8, lam, 10, 2), ("plane", 0.8, lam, 10, 5)]
    for ratio in (0.5, 0.2):
        for lam in (1.0, 1.5):
            out += [("axi", ratio, lam, h, r) for h, r in ((1, 17), (2, 5), (5, 17), (10, 17))]
    for ratio in (0.5, 0.2):
        for lam in (1.0, 1.5):
            out += [("plane", ratio, lam, 10, 17)]
    return out


def check_cases(quick):
    """Cases re-run one refinement finer (``--check``): are the size effects larger than the FEM error?"""
    if quick:
        return [("axi", 0.8, 1.0, 10, 17)]
    return [("axi", 0.8, lam, h, r) for lam in (1.0, 1.5) for h, r in ((2, 17), (5, 17), (10, 17), (10, 5), (10, 2))]


def incremental_angles(scene, deltas, rtol=1e-9):
    """Chord angles (rad) of the incremental profile at Euclidean distances ``deltas`` (m), and the height."""
    from scipy.optimize import brentq

    from softridge.incremental import profile

    rho = scene.drop_radius
    z0 = float(profile(scene, rho, rtol=rtol).zeta)

    def zeta(r):
        return float(profile(scene, r, rtol=rtol).zeta)

    out = []
    for d in deltas:
        chords = []
        for side in (-1.0, 1.0):
            def f(x):
                return x * x + (zeta(rho + side * x) - z0) ** 2 - d * d
            x = brentq(f, 1e-9 * d, d, xtol=1e-15 * d, rtol=1e-13)
            chords.append(np.array([side * x, zeta(rho + side * x) - z0]))
        a, b = chords
        c = float(a @ b) / (np.linalg.norm(a) * np.linalg.norm(b))
        out.append(math.acos(max(-1.0, min(1.0, c))))
    return out, profile(scene, rho, rtol=rtol).height


def run_case(case, refinement, max_time):
    from softridge import fem

    geom, ratio, lam, h_ls, rho_h = case
    scene = scene_of(ratio, lam, h_ls, rho_h)
    deltas = [q * L_S for q in DELTAS]
    row = {"geometry": geom, "ratio": ratio, "lam": lam, "H_ls": h_ls, "rho_H": rho_h,
           "rho_ls": rho_h * h_ls, "refinement": refinement}
    t0 = time.perf_counter()
    inc, h_inc = incremental_angles(scene, deltas)
    row["inc_time"] = time.perf_counter() - t0
    row["inc_theta"] = [math.degrees(v) for v in inc]
    row["inc_height"] = h_inc
    t0 = time.perf_counter()
    try:
        r = fem.solve(scene, refinement=refinement, geometry=geom, max_time=max_time)
    except (fem.FemConvergenceError, ValueError, FloatingPointError) as exc:
        row["failed"] = str(exc).split("\n")[0][:300]
        row["fem_time"] = time.perf_counter() - t0
        return row
    row["fem_time"] = time.perf_counter() - t0
    row["fem_theta"] = [math.degrees(r.angle_at(d)) for d in deltas]
    row["fem_theta_err"] = [math.degrees(r.angle_error(d)) for d in deltas]
    row["fem_theta_tip"] = math.degrees(r.theta)
    row["fem_height"] = r.height
    row["fem_height_err"] = r.error["height"]
    row["cost"] = r.cost
    row["notes"] = list(r.notes)
    return row


def key(row):
    return (row["geometry"], row["ratio"], row["lam"], row["H_ls"], row["rho_H"], row["refinement"])


def load(path):
    rows = {}
    if path.exists():
        for line in path.read_text().splitlines():
            if line.strip():
                row = json.loads(line)
                rows[key(row)] = row
    return rows


def d_theta(row):
    return [f - i for f, i in zip(row["fem_theta"], row["inc_theta"])]


def table(rows, log=print):
    hdr = ("geom ratio lam  H/ls rho/H rho/ls " + " ".join(f"dth@{q:g}".rjust(9) for q in DELTAS)
           + "  max_err   dh/h_%  err_%   dh/ls  time_s")
    log("## FEM - incremental: chord angle theta(delta) [deg] at delta/l_s, height; max_err = largest FEM "
        "angle_error over the deltas [deg]; err_% = FEM height error")
    log(hdr)
    for row in rows:
        head = (f"{row['geometry']:5s} {row['ratio']:4.1f} {row['lam']:4.1f} {row['H_ls']:4g} {row['rho_H']:5g} "
                f"{row['rho_ls']:6g} ")
        if "failed" in row:
            log(head + f"FAILED ({row['fem_time']:.0f} s): {row['failed'][:120]}")
            continue
        dth = d_theta(row)
        dh = row["fem_height"] - row["inc_height"]
        log(head + " ".join(f"{v:9.3f}" for v in dth)
            + f" {max(row['fem_theta_err']):8.4f} {100 * dh / row['inc_height']:8.3f} "
            f"{100 * row['fem_height_err'] / row['fem_height']:6.3f} {dh / L_S:7.4f} {row['fem_time']:7.1f}")


def error_table(rows, log=print):
    """The FEM's own estimated errors at each delta (``FemResult.angle_error``)."""
    log("## FEM estimated angle error angle_error(delta) [deg] (parent-mesh difference)")
    log("geom ratio lam  H/ls rho/H ref " + " ".join(f"err@{q:g}".rjust(9) for q in DELTAS))
    for row in rows:
        if "failed" in row:
            continue
        log(f"{row['geometry']:5s} {row['ratio']:4.1f} {row['lam']:4.1f} {row['H_ls']:4g} {row['rho_H']:5g} "
            f"{row['refinement']:3d} " + " ".join(f"{v:9.4f}" for v in row["fem_theta_err"]))


def refinement_table(coarse, fine, log=print):
    """FEM at refinement + 1 minus refinement: the actual change, to compare with the size effects."""
    by = {key(r)[:5]: r for r in coarse if "failed" not in r}
    log("## refinement + 1 minus refinement: theta(delta) [deg], height [%]")
    log("geom ratio lam  H/ls rho/H " + " ".join(f"d@{q:g}".rjust(9) for q in DELTAS) + "   dh/h_%")
    for f in fine:
        c = by.get(key(f)[:5])
        if c is None or "failed" in f:
            continue
        log(f"{f['geometry']:5s} {f['ratio']:4.1f} {f['lam']:4.1f} {f['H_ls']:4g} {f['rho_H']:5g} "
            + " ".join(f"{x - y:9.4f}" for x, y in zip(f["fem_theta"], c["fem_theta"]))
            + f" {100 * (f['fem_height'] - c['fem_height']) / c['fem_height']:8.4f}")


def plane_table(rows, log=print):
    """Plane-strain local FEM minus the axisymmetric FEM of the same scene."""
    axi = {(r["ratio"], r["lam"], r["H_ls"], r["rho_H"]): r for r in rows
           if r["geometry"] == "axi" and "failed" not in r}
    lines = []
    for p in rows:
        if p["geometry"] != "plane" or "failed" in p:
            continue
        a = axi.get((p["ratio"], p["lam"], p["H_ls"], p["rho_H"]))
        if a is None:
            continue
        lines.append(f"{p['ratio']:4.1f} {p['lam']:4.1f} {p['H_ls']:4g} {p['rho_H']:5g} "
                     + " ".join(f"{x - y:9.4f}" for x, y in zip(p["fem_theta"], a["fem_theta"]))
                     + f" {100 * (p['fem_height'] - a['fem_height']) / a['fem_height']:8.3f}")
    if lines:
        log("## plane-strain FEM - axisymmetric FEM (same scene): theta(delta) [deg], height [%]")
        log("ratio lam H/ls rho/H " + " ".join(f"dth@{q:g}".rjust(9) for q in DELTAS) + "   dh/h_%")
        for s in lines:
            log(s)


def spread(rows, log=print):
    """Spread of d_theta over the sizes at each (ratio, lam), for sizes with rho/l_s >= a threshold."""
    log("## spread (max - min) of FEM - incremental over the axisymmetric sizes with rho/l_s >= R and H/l_s >= Hm")
    log("ratio lam   Hm    R   n " + " ".join(f"sp@{q:g}".rjust(8) for q in DELTAS) + "  sp_dh/h_%  sp_dh/ls")
    groups = sorted({(r["ratio"], r["lam"]) for r in rows if r["geometry"] == "axi"})
    for ratio, lam in groups:
        for hm, rm in ((1, 0), (1, 10), (2, 10), (2, 25), (5, 25), (5, 80)):
            sel = [r for r in rows if r["geometry"] == "axi" and "failed" not in r and r["ratio"] == ratio
                   and r["lam"] == lam and r["rho_ls"] >= rm and r["H_ls"] >= hm]
            if len(sel) < 2:
                continue
            d = np.array([d_theta(r) for r in sel])
            rel = np.array([(r["fem_height"] - r["inc_height"]) / r["inc_height"] for r in sel])
            ab = np.array([(r["fem_height"] - r["inc_height"]) / L_S for r in sel])
            log(f"{ratio:4.1f} {lam:4.1f} {hm:4g} {rm:4g} {len(sel):3d} "
                + " ".join(f"{v:8.3f}" for v in d.max(0) - d.min(0))
                + f" {100 * (rel.max() - rel.min()):10.3f} {ab.max() - ab.min():9.4f}")


def figure(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if "failed" not in r]
    fig, axes = plt.subplots(2, 3, figsize=(18, 10))
    colours = {1: "tab:red", 2: "tab:orange", 5: "tab:green", 10: "tab:blue", 20: "k"}
    styles = {2: ":", 5: "--", 17: "-", 50: "-."}
    q = np.array(DELTAS)
    for j, lam in enumerate((1.0, 1.5)):
        ref = next((r for r in ok if r["geometry"] == "axi" and r["ratio"] == 0.8 and r["lam"] == lam
                    and r["H_ls"] == 10 and r["rho_H"] == 50), None)
        for ax, dev in ((axes[0, j], False), (axes[1, j], True)):
            if dev and ref is None:
                continue
            base = np.array(d_theta(ref)) if dev else 0.0
            for r in ok:
                if r["ratio"] != 0.8 or r["lam"] != lam:
                    continue
                y = np.array(d_theta(r)) - base
                if r["geometry"] == "axi":
                    ax.plot(q, y, styles[r["rho_H"]], color=colours[r["H_ls"]], marker="o", ms=3,
                            label=f"H/ls={r['H_ls']:g}, rho/H={r['rho_H']:g}")
                else:
                    ax.plot(q, y, "x", color=colours[r["H_ls"]], ms=8,
                            label=f"plane FEM, H/ls={r['H_ls']:g}, rho/H={r['rho_H']:g}")
            ax.set_xscale("log")
            ax.set_xlabel("delta / l_s")
            if dev:
                ax.set_yscale("symlog", linthresh=0.1)
                for v in (-0.1, 0.1):
                    ax.axhline(v, color="gray", lw=0.8)
                ax.set_ylabel("(FEM - inc) - (FEM - inc at H/ls=10, rho/H=50)  (deg)")
                ax.set_title(f"deviation from the largest scene, lam = {lam:g} (grey: +-0.1 deg)")
            else:
                ax.set_ylabel("theta_FEM - theta_inc (deg)")
                ax.set_title(f"gamma_l/2gamma_s = 0.8, lam = {lam:g} (colour H/l_s, line rho/H, x plane)")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=6, ncol=2)
    ax = axes[0, 2]
    rc = {0.2: "tab:purple", 0.5: "tab:brown", 0.8: "tab:gray"}
    for r in ok:
        if r["geometry"] != "axi" or r["ratio"] == 0.8:
            continue
        ax.plot(q, d_theta(r), "-" if r["lam"] == 1.0 else "--", color=rc[r["ratio"]], marker="o", ms=3,
                alpha=0.4 + 0.06 * r["H_ls"],
                label=f"ratio {r['ratio']:g}, lam {r['lam']:g}, H/ls={r['H_ls']:g}, rho/H={r['rho_H']:g}")
    ax.set_xscale("log")
    ax.set_xlabel("delta / l_s")
    ax.set_ylabel("theta_FEM - theta_inc (deg)")
    ax.set_title("gamma_l/2gamma_s = 0.2, 0.5 (solid lam = 1, dashed 1.5)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=5, ncol=2)
    ax = axes[1, 2]
    marks = {(0.8, 1.0): ("o", "k"), (0.8, 1.5): ("s", "k"), (0.5, 1.0): ("o", "tab:brown"),
             (0.5, 1.5): ("s", "tab:brown"), (0.2, 1.0): ("o", "tab:purple"), (0.2, 1.5): ("s", "tab:purple")}
    seen = set()
    for r in ok:
        if r["geometry"] != "axi":
            continue
        m, c = marks[(r["ratio"], r["lam"])]
        lab = f"ratio {r['ratio']:g}, lam {r['lam']:g}"
        ax.plot(r["rho_ls"], 100 * (r["fem_height"] - r["inc_height"]) / r["inc_height"], m, color=c,
                mfc="none" if r["rho_H"] != 17 else c, label=None if lab in seen else lab)
        seen.add(lab)
    ax.set_xscale("log")
    ax.set_xlabel("rho / l_s  (filled: rho/H = 17)")
    ax.set_ylabel("(h_FEM - h_inc) / h_inc (%)")
    ax.set_title("height")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--refinement", type=int, default=1)
    ap.add_argument("--quick", action="store_true", help="3 solves only (smoke test)")
    ap.add_argument("--json", type=Path, default=None,
                    help="JSON-lines results (default benchmarks/fast_nonlinear_study[_quick].jsonl)")
    ap.add_argument("--figure", type=Path, default=None,
                    help="PNG (default benchmarks/fast_nonlinear_study[_quick].png)")
    ap.add_argument("--fresh", action="store_true", help="ignore rows already in the JSON file")
    ap.add_argument("--check", action="store_true",
                    help="also re-run a few cases one refinement finer and compare (the size effects vs the FEM error)")
    ap.add_argument("--max-time", type=float, default=60.0, help="FEM time budget per solve (s)")
    a = ap.parse_args(argv)
    stem = "fast_nonlinear_study" + ("_quick" if a.quick else "")
    jpath = a.json or HERE / f"{stem}.jsonl"
    fpath = a.figure or HERE / f"{stem}.png"
    done = {} if a.fresh else load(jpath)
    if a.fresh and jpath.exists():
        jpath.unlink()
    t_start = time.perf_counter()
    todo = [(c, a.refinement) for c in cases(a.quick)]
    if a.check:
        todo += [(c, a.refinement + 1) for c in check_cases(a.quick)]
    rows, fine = [], []
    for i, (c, ref) in enumerate(todo):
        k = tuple(c) + (ref,)
        if k in done:
            row = done[k]
        else:
            row = run_case(c, ref, a.max_time * 4 ** (ref - a.refinement))
            with open(jpath, "a") as fh:
                fh.write(json.dumps(row) + "\n")
            status = "FAILED" if "failed" in row else f"{row['fem_time']:.1f} s"
            print(f"# [{i + 1}/{len(todo)}] {c} refinement {ref}: {status}  "
                  f"(elapsed {time.perf_counter() - t_start:.0f} s)", file=sys.stderr, flush=True)
        (rows if ref == a.refinement else fine).append(row)
    table(rows)
    print()
    spread(rows)
    print()
    plane_table(rows)
    print()
    error_table(rows)
    if fine:
        print()
        table(fine)
        print()
        spread(fine)
        print()
        refinement_table(rows, fine)
    figure(rows, fpath)
    fem_total = sum(r["fem_time"] for r in rows + fine)
    print(f"\n# {len(rows) + len(fine)} cases, {sum('failed' not in r for r in rows + fine)} converged; FEM wall time "
          f"{fem_total:.0f} s, this run {time.perf_counter() - t_start:.0f} s; figure {fpath}")


if __name__ == "__main__":
    main()
