"""Which interpolation of the FEM table is best?  Held-out errors of several choices, side by side.

For a build directory (``softridge tables build --out DIR``; its ``solves*.csv``), assembles the table once and
interpolates it with each choice of axis coordinates, interpolation kind and cuts (``softridge._fast_nonlinear.
table.AXES``), or with the height divided by a closed-form baseline, and prints per held-out draw
(``build.DRAWS``) the largest and the median |table - FEM| of the angles (tip and angle_at(delta) over
delta/l_s in [1e-4, 1]) and of the height.  Also: the error of the cubic spline in log10(delta) between the 17
tabulated distances (each inner distance left out in turn, on the held-out FEM rows themselves), and the worst
held-out scenes of the chosen table.

    PYTHONPATH=$PWD .venv/bin/python benchmarks/fast_nonlinear_table.py DIR [--partial]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from softridge._fast_nonlinear import build as B
from softridge._fast_nonlinear import coords as C
from softridge._fast_nonlinear import validate as V
from softridge._fast_nonlinear.table import Table, axis_weights
from softridge.material import g_inf

OLD = {"q": ("q", "cubic"), "lam": ("loglam", "cubic"), "H": ("inv", "cubic", (5.0,)), "u": ("id", "cubic")}
OLD_H = {**OLD, "H": ("log", "cubic", (5.0,))}
LAMB = ("loglamb", "cubic", (1.0,), 5.0)  # log(lam - lam_B), cut at lam = 1 on the lines H/l_s >= 5
CHOICES = {  # (angle axes, height axes), complete
    "session 7 (default): q, u not-a-knot; log(lam - lam_B) cut at 1 on H >= 5": ({}, {}),
    "session 6: natural cubic in q, log lam, l_s/H | log H, u": (OLD, OLD_H),
    "s6 + q not-a-knot": ({**OLD, "q": ("q", "cubic-nak")}, {**OLD_H, "q": ("q", "cubic-nak")}),
    "s6 + u not-a-knot": ({**OLD, "u": ("id", "cubic-nak")}, {**OLD_H, "u": ("id", "cubic-nak")}),
    "s6 + lam not-a-knot": ({**OLD, "lam": ("loglam", "cubic-nak")}, {**OLD_H, "lam": ("loglam", "cubic-nak")}),
    "s6 + H not-a-knot": ({**OLD, "H": ("inv", "cubic-nak", (5.0,))}, {**OLD_H, "H": ("log", "cubic-nak", (5.0,))}),
    "s6 + lam in log(lam - lam_B)": ({**OLD, "lam": ("loglamb", "cubic")}, {**OLD_H, "lam": ("loglamb", "cubic")}),
    "s6 + lam cut at 1 (every line)": ({**OLD, "lam": ("loglam", "cubic", (1.0,))},
                                       {**OLD_H, "lam": ("loglam", "cubic", (1.0,))}),
    "s6 + lam cut at 1 on H >= 5": ({**OLD, "lam": ("loglam", "cubic", (1.0,), 5.0)},
                                    {**OLD_H, "lam": ("loglam", "cubic", (1.0,), 5.0)}),
    "s6 + q, u not-a-knot, log(lam - lam_B), no lam cut": (
        {**OLD, "q": ("q", "cubic-nak"), "u": ("id", "cubic-nak"), "lam": ("loglamb", "cubic")},
        {**OLD_H, "q": ("q", "cubic-nak"), "u": ("id", "cubic-nak"), "lam": ("loglamb", "cubic")}),
    "every axis not-a-knot (log lam)": (
        {"q": ("q", "cubic-nak"), "lam": ("loglam", "cubic-nak"), "H": ("inv", "cubic-nak", (5.0,)),
         "u": ("id", "cubic-nak")},
        {"q": ("q", "cubic-nak"), "lam": ("loglam", "cubic-nak"), "H": ("log", "cubic-nak", (5.0,)),
         "u": ("id", "cubic-nak")}),
    "local cubic Hermite in q (s6 otherwise)": ({**OLD, "q": ("q", "hermite")}, {**OLD_H, "q": ("q", "hermite")}),
    "height / g_inf(lam)^-1/2 (s6 otherwise)": (OLD, OLD_H),  # the baseline is applied in _report
}
BASELINE = {"height / g_inf(lam)^-1/2 (s6 otherwise)": lambda lam: g_inf(lam) ** -0.5}
"""Choices that tabulate the height divided by a closed-form baseline of lam (and multiply it back)."""


def _load(path):
    with np.load(path, allow_pickle=False) as f:
        return {k: f[k] for k in f.files}


def _report(name, data, axes, draws):
    """One line per choice: per draw, served scenes, worst angle (tip and every delta) [deg] / median, worst
    height [%] / median."""
    d = dict(data)
    base = BASELINE.get(name)
    if base is not None:
        d["hn"] = data["hn"] / base(data["lam_nodes"])[None, :, None, None]
    t = Table(d, axes=axes[0], height_axes=axes[1])
    line = [f"{name:58s}"]
    for pre in draws:
        pts = d[f"{pre}_points"]
        e = V.heldout_errors(t, pts, d[f"{pre}_phi"], d[f"{pre}_hn"] / (base(pts[:, 1]) if base else 1.0))
        ok = e["ok"]
        ang, hr = np.degrees(e["angle"][ok]).max(axis=1), 100 * e["height_rel"][ok]
        line.append(f"{pre}: {ok.sum():2d} {ang.max():.3f}/{np.median(ang):.3f} {hr.max():.2f}/{np.median(hr):.3f}")
    print(" | ".join(line))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", type=Path)
    ap.add_argument("--partial", action="store_true", help="assemble an unfinished build (missing nodes filled)")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / "t.npz"
        summary = B.assemble(a.dir, target=target, partial=a.partial)
        print(f"# table: {summary}")
        data = _load(target)
    draws = [pre for pre in B.DRAWS if len(data.get(f"{pre}_points", ()))]
    print(f"# per choice and draw: served, worst angle / median [deg], worst height / median [%]; draws ho-ho3 were "
          f"used to choose (ho4 showed the kink zone after; hk: drawn inside it; ho5, hk2: never used to choose)")
    for name, axes in CHOICES.items():
        _report(name, data, axes, draws)

    # the spline in log10(delta): leave each inner tabulated distance out, on the held-out FEM rows
    ex = np.asarray(C.DELTA_EXPONENTS)
    phi = data["ho_phi"][:, 1:]
    dn = np.array([C.neumann_deflection(p[0]) for p in data["ho_points"]])
    for kind in ("cubic", "cubic-nak"):
        worst = []
        for k in range(1, len(ex) - 1):
            keep = [j for j in range(len(ex)) if j != k]
            w = axis_weights(ex[keep], ex[k], "id", kind)
            worst.append(float(np.degrees(np.abs(dn * (phi[:, keep] @ w - phi[:, k])).max())))
        print(f"# spline in log10(delta) ({'natural' if kind == 'cubic' else 'not-a-knot'}), each inner distance "
              f"left out (spacing 0.5 decade instead of 0.25), worst over {len(phi)} held-out rows [deg], "
              f"delta/l_s = 10^-3.75 ... 10^-0.25: " + " ".join(f"{w:.4f}" for w in worst))

    t = Table(data)
    print("# worst held-out scenes (default table), every draw: draw q, lam, H/l_s, u | worst angle (tip) [deg] | "
          "height [%] | in the kink zone")
    rows = []
    for pre in draws:
        e = V.heldout_errors(t, data[f"{pre}_points"], data[f"{pre}_phi"], data[f"{pre}_hn"])
        rows += [(pre, p, a, h) for p, a, h, ok in zip(e["points"], e["angle"], e["height_rel"], e["ok"]) if ok]
    for key in (lambda r: -r[2].max(), lambda r: -r[3]):
        for pre, p, a, h in sorted(rows, key=key)[:6]:
            print(f"  {pre:4s} {p[0]:.3f} {p[1]:.3f} {p[2]:6.2f} {p[3]:.2f} | {np.degrees(a.max()):6.3f} "
                  f"({np.degrees(a[0]):6.3f}) | {100 * h:6.3f} | {C.in_kink_zone(p[1], p[2])}")

if __name__ == "__main__":
    main()
