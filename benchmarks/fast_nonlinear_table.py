"""Which interpolation of the FEM table is best?  Held-out errors of several choices, side by side.

For a build directory (``softridge tables build --out DIR``; its ``solves.csv``), assembles the table with
each choice of axis coordinates and interpolation (``softridge._fast_nonlinear.table.AXES``) and prints, over
the held-out FEM solves of the first draw (never used to fit; used to choose), then of the second draw (never
used at all) and the third for the default choice, the largest |table - FEM| of the tip angle, of angle_at(delta)
over delta/l_s in [1e-4, 1] and of the height, per q band.  Also: the error of the cubic spline in
log10(delta) between the 17 tabulated distances (each inner distance left out in turn, on the held-out
FEM rows themselves), and the worst held-out scenes of the chosen table.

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

CHOICES = {  # (angle axes, height axes) overrides
    "cubic: q, log lam, l_s/H (height: log H), u (default)": ({}, {}),
    "cubic, height also in l_s/H": ({}, {"H": ("inv", "cubic")}),
    "linear everywhere": ({"q": ("q", "linear"), "lam": ("loglam", "linear"), "H": ("inv", "linear"),
                           "u": ("id", "linear")}, {"q": ("q", "linear"), "lam": ("loglam", "linear"),
                                                    "H": ("log", "linear"), "u": ("id", "linear")}),
    "cubic: q^2 instead of q": ({"q": ("q2", "cubic")}, {}),
    "cubic: lam instead of log lam": ({"lam": ("lam", "cubic")}, {}),
    "cubic: angles in log H": ({"H": ("log", "cubic")}, {}),
    "cubic, u linear": ({"u": ("id", "linear")}, {"u": ("id", "linear")}),
    "local cubic Hermite in q": ({"q": ("q", "hermite")}, {"q": ("q", "hermite")}),
    "local cubic Hermite in q, lam": ({"q": ("q", "hermite"), "lam": ("loglam", "hermite")},
                                      {"q": ("q", "hermite"), "lam": ("loglam", "hermite")}),
    "local cubic Hermite in q, lam, H, u": ({"q": ("q", "hermite"), "lam": ("loglam", "hermite"), "H": ("inv", "hermite"),
                                            "u": ("id", "hermite")},
                                           {"q": ("q", "hermite"), "lam": ("loglam", "hermite"), "H": ("log", "hermite"),
                                            "u": ("id", "hermite")}),
    "not-a-knot cubic in q, lam, H": ({"q": ("q", "cubic-nak"), "lam": ("loglam", "cubic-nak"),
                                       "H": ("inv", "cubic-nak")},
                                      {"q": ("q", "cubic-nak"), "lam": ("loglam", "cubic-nak"),
                                       "H": ("log", "cubic-nak")}),
}


def _load(path):
    with np.load(path, allow_pickle=False) as f:
        return {k: f[k] for k in f.files}


def _report(name, data, axes, prefix="ho"):
    t = Table(data, axes=axes[0], height_axes=axes[1])
    e = V.heldout_errors(t, data[f"{prefix}_points"], data[f"{prefix}_phi"], data[f"{prefix}_hn"])
    ok = e["ok"]  # served scenes (not next to a node the FEM could not solve)
    ang, hr, pts = np.degrees(e["angle"][ok]), 100 * e["height_rel"][ok], e["points"][ok]
    line = [f"{name:36s}"]
    for lo, hi in zip(V.Q_EDGES[:-1], V.Q_EDGES[1:]):
        m = (pts[:, 0] >= lo) & (pts[:, 0] <= hi)
        if m.any():
            line.append(f"{m.sum():3d} {ang[m, 0].max():6.3f} {ang[m, 1:].max():6.3f} {hr[m].max():6.3f}")
        else:
            line.append(f"{'-':>24s}")
    line.append(f"| all {len(pts):3d} {ang[:, 0].max():6.3f} {ang[:, 1:].max():6.3f} {hr.max():6.3f}"
                f" (refused {int((~ok).sum())})")
    print(" ".join(line))
    return e


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", type=Path)
    ap.add_argument("--partial", action="store_true", help="assemble an unfinished build (missing nodes filled)")
    a = ap.parse_args()
    print("# held-out |table - FEM|: per q band: n, tip [deg], worst angle_at over delta [deg], height [%]")
    print("# (an estimate 'nan' below: the held-out solve's parent mesh did not converge)")
    print("# bands " + ", ".join(f"q in [{lo}, {hi}]" for lo, hi in zip(V.Q_EDGES[:-1], V.Q_EDGES[1:])))
    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / "t.npz"
        summary = B.assemble(a.dir, target=target, partial=a.partial)
        print(f"# table: {summary}")
        data = _load(target)
    for name, axes in CHOICES.items():
        _report(name, data, axes)
    for prefix, name in (("ho2", "second"), ("ho3", "third")):
        if len(data.get(f"{prefix}_points", ())):
            print(f"# the {name} held-out draw (never used to choose the nodes nor the interpolation), default table:")
            _report(f"{name} draw, default", data, CHOICES[next(iter(CHOICES))], prefix)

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

    e = V.heldout_errors(Table(data), data["ho_points"], data["ho_phi"], data["ho_hn"])
    order = [i for i in np.argsort(-np.nan_to_num(np.max(e["angle"], axis=1), nan=-1.0)) if e["ok"][i]][:8]
    print("# worst held-out scenes (default table): q, lam, H/l_s, u | tip, worst delta [deg] | height [%] | "
          "FEM's own estimate there: worst angle [deg], height [%]")
    for i in order:
        p = e["points"][i]
        fe = np.degrees(np.max(data["ho_phi_err"][i] * C.neumann_deflection(p[0])))  # nan: no estimate
        he = 100 * data["ho_hn_err"][i] / data["ho_hn"][i]
        print(f"  {p[0]:.3f} {p[1]:.3f} {p[2]:6.2f} {p[3]:.2f} | {np.degrees(e['angle'][i, 0]):6.3f} "
              f"{np.degrees(e['angle'][i, 1:].max()):6.3f} | {100 * e['height_rel'][i]:6.3f} | {fe:6.3f} {he:6.3f}")


if __name__ == "__main__":
    main()
