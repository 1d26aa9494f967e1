"""Where does the fast nonlinear table lose its accuracy?  Per axis, without new FEM solves.

Three measurements on a table (default: the shipped ``softridge/data/fast_nonlinear.npz``):

1. Leave one node out along each axis: each inner node of an axis removed in turn, the table interpolated
   there from the others (on twice the spacing) and compared with the FEM value at the node, over every
   node of the other axes (nodes next to one the FEM could not solve are skipped).  Worst and median over
   those nodes, angles (tip and every tabulated delta) in deg, height in %.
2. At each held-out scene of the first draw (``ho_*``), its error and, per axis, |cubic - linear| along that
   axis alone: a proxy of the interpolation's uncertainty along that axis at the scene (the axis with the
   largest value is the one whose spacing limits the scene).
3. The FEM's own refinement-2 estimate (``FemResult.error``, parent mesh) at the table nodes, per q node
   and per stretch node: the part of the stated error that no interpolation can remove.

    PYTHONPATH=$PWD .venv/bin/python benchmarks/fast_nonlinear_diagnosis.py [TABLE.npz]
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np

from softridge._fast_nonlinear import coords as C
from softridge._fast_nonlinear import table as T
from softridge._fast_nonlinear import validate as V

NAMES = ("q_nodes", "lam_nodes", "h_nodes", "u_nodes")
AXES = ("q", "lam", "H", "u")


def leave_one_out(t):
    d = t.data
    filled = d["filled"]
    print("# 1. leave one node out along each axis (interpolated from the other nodes of that axis):")
    print("#    axis, node dropped | angle worst [deg], median, where (q, lam, H/l_s, u) | height worst [%], median")
    for ax in range(4):
        nodes = d[NAMES[ax]]
        for k in range(1, len(nodes) - 1):
            keep = [j for j in range(len(nodes)) if j != k]
            sub = dict(d)
            sub[NAMES[ax]] = nodes[keep]
            for key in ("phi", "phi_err", "hn", "hn_err", "filled", "solved"):
                sub[key] = np.take(d[key], keep, axis=ax)
            tt = T.Table(sub, axes=t.axes_spec, height_axes=t.height_axes_spec)
            ang, hei, where = [], [], []
            for idx in itertools.product(*[range(len(d[n])) for n in NAMES]):
                if idx[ax] != k or filled[idx]:
                    continue
                p = [float(d[NAMES[a]][idx[a]]) for a in range(4)]
                if tt.cell_filled(*p):
                    continue
                v = tt.values_at(*p)
                dn = C.neumann_deflection(p[0])
                ang.append(np.degrees(np.max(np.abs(dn * (v[:-1] - d["phi"][idx])))))
                hei.append(100 * abs(v[-1] - d["hn"][idx]) / d["hn"][idx] if d["hn"][idx] else 0.0)
                where.append(p)
            i = int(np.argmax(ang))
            print(f"  {AXES[ax]:3s} {nodes[k]:5g} | {ang[i]:6.3f} {np.median(ang):6.3f} at "
                  f"({', '.join(f'{x:g}' for x in where[i])}) | {max(hei):6.2f} {np.median(hei):6.2f}")


def per_axis_at_heldout(t, prefix="ho"):
    d = t.data
    pts = d[f"{prefix}_points"]
    if not len(pts):
        return
    base = V.heldout_errors(t, pts, d[f"{prefix}_phi"], d[f"{prefix}_hn"], d[f"{prefix}_phi_err"], d[f"{prefix}_hn_err"])
    lin = {}
    for a in AXES:
        ax, hax = dict(t.axes_spec), dict(t.height_axes_spec)
        ax[a], hax[a] = (ax[a][0], "linear"), (hax[a][0], "linear")
        lin[a] = T.Table(d, axes=ax, height_axes=hax)
    print(f"# 2. held-out scenes ({prefix}_*), worst angle first: q, lam, H/l_s, u | error: angle [deg], height [%] "
          "| the held-out FEM's own estimate: angle, height | |cubic - linear| per axis: angle [deg] (height [%])")
    order = np.argsort(-np.nan_to_num(np.max(base["angle"], axis=1), nan=-1.0))
    for i in order:
        if not base["ok"][i]:
            continue
        p = pts[i]
        v0 = t.values_at(*p)
        dn = C.neumann_deflection(p[0])
        parts = []
        for a, tt in lin.items():
            v = tt.values_at(*p)
            parts.append(f"{a}:{np.degrees(dn * np.max(np.abs(v[:-1] - v0[:-1]))):.3f}"
                         f"({100 * abs(v[-1] - v0[-1]) / v0[-1]:.2f})")
        print(f"  {p[0]:.3f} {p[1]:.3f} {p[2]:6.2f} {p[3]:.2f} | {np.degrees(np.max(base['angle'][i])):6.3f} "
              f"{100 * base['height_rel'][i]:5.2f} | {np.degrees(np.max(base['angle_fem'][i])):6.3f} "
              f"{100 * base['height_rel_fem'][i]:5.2f} | " + " ".join(parts))


def fem_estimates(t):
    d = t.data
    dn = np.array([C.neumann_deflection(q) for q in d["q_nodes"]])[:, None, None, None, None]
    e = np.degrees(np.abs(d["phi_err"]) * dn)
    h = 100 * np.abs(d["hn_err"] / d["hn"])
    print("# 3. the FEM's own estimate at the table nodes (refinement 2): median and worst; angle = worst over "
          "tip and deltas [deg]; height [%]; 'tip>0.1': share of nodes whose tip estimate exceeds 0.1 deg")
    for ax, name in ((0, "q"), (1, "lam")):
        for k, v in enumerate(d[NAMES[ax]]):
            ek = np.take(e, k, axis=ax).max(axis=-1)
            tip = np.take(e, k, axis=ax)[..., 0]
            hk = np.take(h, k, axis=ax)
            print(f"  {name} {v:5g}: angle median {np.nanmedian(ek):.3f} worst {np.nanmax(ek):.3f} | tip>0.1 "
                  f"{np.nanmean(tip > 0.1):.2f} | height median {np.nanmedian(hk):.3f} worst {np.nanmax(hk):.3f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("table", nargs="?", default=None)
    a = ap.parse_args()
    T.load.cache_clear()
    t = T.load(a.table)
    print(f"# table: {a.table or T.DATA_FILE}; nodes q {list(t.data['q_nodes'])}, lam {list(t.data['lam_nodes'])}, "
          f"H/l_s {list(t.data['h_nodes'])}, u {list(t.data['u_nodes'])}")
    leave_one_out(t)
    per_axis_at_heldout(t, "ho")
    fem_estimates(t)


if __name__ == "__main__":
    main()
