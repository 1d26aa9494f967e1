"""What the denser nodes of the build's third stage buy: held-out errors with the stage-3 planes added one by one.

For a build directory (``softridge tables build --out DIR``: ``solves.csv``, ``solves_2.csv``, ``solves_3.csv``),
assembles the table with the planes of ``coords.STAGE3_PLANES`` added cumulatively (first none: the table of
stages 1-2), and prints for each, per held-out draw (``ho``: the first, used to choose; ``ho2``, ``ho3``: never used
to choose anything), the scenes served, the worst and median |table - FEM| of the angles (tip and angle_at over
delta/l_s in [1e-4, 1], deg) and of the height (%), and per q band the worst.  Then, for the full table: its worst
held-out scenes, the stated error per q band (``validate.stated_error``: 1.5 x the largest (error + held-out
FEM error, ``validate.two_level_fem_error``); every draw), the bound of the first two draws alone against the
third draw, and the FEM's own refinement-2 estimate at the nodes around the held-out scenes (the part of the
stated error no node can remove); last, the full table interpolated with breaks (kinks allowed) at the nodes
where ``coords.y_max`` kinks.

    PYTHONPATH=$PWD .venv/bin/python benchmarks/fast_nonlinear_denser.py DIR
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from softridge._fast_nonlinear import build as B
from softridge._fast_nonlinear import coords as C
from softridge._fast_nonlinear import validate as V
from softridge._fast_nonlinear.table import Table, load

DRAWS = ("ho", "ho2", "ho3")
BREAKS = {  # (angle axes, height axes) overrides: kinks of coords.y_max allowed at nodes
    "no breaks": ({"H": ("inv", "cubic")}, {"H": ("log", "cubic")}),
    "H break at 5 (default)": ({}, {}),
    "lam break at 1, no H break": ({"lam": ("loglam", "cubic", [1.0]), "H": ("inv", "cubic")},
                                   {"lam": ("loglam", "cubic", [1.0]), "H": ("log", "cubic")}),
    "lam break at 1, H break at 5": ({"lam": ("loglam", "cubic", [1.0])}, {"lam": ("loglam", "cubic", [1.0])}),
}


def _errors(t, prefix):
    d = t.data
    fem_err = V.two_level_fem_error(*(d[f"{prefix}_{k}"] for k in ("phi", "phi_err", "hn", "hn_err", "phi_r3",
                                                                    "hn_r3")))
    return V.heldout_errors(t, d[f"{prefix}_points"], d[f"{prefix}_phi"], d[f"{prefix}_hn"], *fem_err)


def _line(e):
    ok = e["ok"]
    if not ok.any():
        return f"{0:3d}/{len(ok):<3d} {'-':>29s}"
    ang, hr, pts = np.degrees(np.max(e["angle"][ok], axis=1)), 100 * e["height_rel"][ok], e["points"][ok]
    bands = []
    for lo, hi in zip(V.Q_EDGES[:-1], V.Q_EDGES[1:]):
        m = (pts[:, 0] >= lo) & (pts[:, 0] <= hi)
        bands.append(f"{ang[m].max():5.3f}/{hr[m].max():4.2f}" if m.any() else f"{'-':>10s}")
    return (f"{ok.sum():3d}/{len(ok):<3d} {ang.max():6.3f} {np.median(ang):6.3f} {hr.max():6.3f} "
            f"{np.median(hr):6.3f} | " + " ".join(bands))


def _table(d, planes, tmp):
    target = Path(tmp) / f"t{len(planes)}.npz"
    B.assemble(d, target=target, planes=planes)
    load.cache_clear()
    return load(str(target))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", type=Path)
    a = ap.parse_args()
    print("# per draw: served/n, angle worst, median [deg], height worst, median [%] | per q band "
          + ", ".join(f"({lo}, {hi}]" for lo, hi in zip(V.Q_EDGES[:-1], V.Q_EDGES[1:])) + ": worst angle/height")
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(len(C.STAGE3_PLANES) + 1):
            planes = list(C.STAGE3_PLANES[:k])
            t = _table(a.dir, planes, tmp)
            have = t.provenance["added_nodes"]["stage3"]
            print(f"## stage-3 planes {have or 'none'} (nodes q {len(t.data['q_nodes'])}, lam "
                  f"{len(t.data['lam_nodes'])}, H {len(t.data['h_nodes'])}, u {len(t.data['u_nodes'])}; "
                  f"solved {int(t.data['solved'].sum())}, filled {int(t.data['filled'].sum())})")
            if [list(p) for p in planes] != have:
                print("#   (a plane of this list has not finished: the same table as above)")
            for prefix in DRAWS:
                if len(t.data.get(f"{prefix}_points", ())):
                    print(f"  {prefix:4s} {_line(_errors(t, prefix))}")
        _full(t)
        print("# kinks of y_max (u's scale) at nodes, on the full table: the first draw chooses, the others confirm")
        for name, (ax, hax) in BREAKS.items():
            tb = Table(t.data, axes={**t.axes_spec, **ax}, height_axes={**t.height_axes_spec, **hax})
            for prefix in DRAWS:
                if len(t.data.get(f"{prefix}_points", ())):
                    print(f"  {name:30s} {prefix:4s} {_line(_errors(tb, prefix))}")


def _full(t):
    d = t.data
    errs = {p: _errors(t, p) for p in DRAWS if len(d.get(f"{p}_points", ()))}
    print("# worst held-out scenes of the full table, per draw: q, lam, H/l_s, u, rho/l_s | worst angle (tip) [deg] "
          "| height [%] | the held-out FEM's estimate: angle [deg], height [%] | FEM estimate at the cell's nodes: "
          "tip, "
          "worst delta [deg], height [%]")
    for p, e in errs.items():
        ok = np.nonzero(e["ok"])[0]
        worst = ok[np.argsort(-np.max(e["angle"][ok], axis=1))][:4].tolist()
        worst += [i for i in ok[np.argsort(-e["height_rel"][ok])][:2] if i not in worst]
        for i in worst:
            q, lam, h, u = e["points"][i]
            rho_ls = h / (u * C.y_max(lam, h)) if u > 0 else np.inf
            fe = t.fem_error_at(q, lam, h, u)
            dn = C.neumann_deflection(q)
            hn = t.values_at(q, lam, h, u)[-1]
            print(f"  {p:4s} {q:.3f} {lam:.3f} {h:6.2f} {u:.2f} {rho_ls:7.1f} | {np.degrees(e['angle'][i].max()):6.3f} "
                  f"({np.degrees(e['angle'][i, 0]):6.3f}) | {100 * e['height_rel'][i]:5.2f} | "
                  f"{np.degrees(e['angle_fem'][i].max()):6.3f} {100 * e['height_rel_fem'][i]:5.2f} | "
                  f"{np.degrees(dn * fe[0]):6.3f} {np.degrees(dn * fe[1:-1].max()):6.3f} {100 * fe[-1] / hn:5.2f}")
    st = t.stated
    exact = {k: np.concatenate([e[k] for e in errs.values()]) for k in ("points", "ok", "angle_fem", "height_rel_fem")}
    floor = V.stated_error({**exact, "angle": 0.0 * exact["angle_fem"], "height_rel": 0.0 * exact["height_rel_fem"]})
    print("# stated error per q band (every draw): n, tip [deg], every delta [deg], height [%] | the same with the "
          "interpolation exact (1.5 x the held-out FEM's own estimate alone): tip, every delta, height")
    for k, (lo, hi) in enumerate(zip(st["q_edges"][:-1], st["q_edges"][1:])):
        print(f"  ({lo}, {hi}]: {st['heldout_n'][k]:3d} {np.degrees(st['angle'][k][0]):6.3f} "
              f"{np.degrees(st['angle'][k][1]):6.3f} {100 * st['height_rel'][k]:6.3f} | "
              f"{np.degrees(floor['angle'][k][0]):6.3f} {np.degrees(floor['angle'][k][1]):6.3f} "
              f"{100 * floor['height_rel'][k]:6.3f}")
    if "ho3" in errs and "ho2" in errs:
        cat = {k: np.concatenate([errs["ho"][k], errs["ho2"][k]]) for k in ("angle", "height_rel", "points", "ok",
                                                                            "angle_fem", "height_rel_fem")}
        b = V.stated_error(cat)
        e3 = errs["ho3"]
        ratios = []
        for i in np.nonzero(e3["ok"])[0]:
            q = e3["points"][i, 0]
            k = min(max(int(np.searchsorted(b["q_edges"], q, side="right")) - 1, 0), len(b["q_edges"]) - 2)
            fe = t.fem_error_at(*e3["points"][i])
            dn = C.neumann_deflection(q)
            hn = t.values_at(*e3["points"][i])[-1]
            bound_a = np.asarray(b["angle"][k]) + dn * fe[:-1]
            ratios.append((float(np.max(e3["angle"][i] / bound_a)),
                           float(e3["height_rel"][i] / (b["height_rel"][k] + fe[-1] / hn))))
        r = np.array(ratios)
        print(f"# third draw against the bound of the first two draws (band bound + FEM estimate at the cell's nodes): "
              f"largest error / bound: angle {r[:, 0].max():.2f}, height {r[:, 1].max():.2f} ({len(r)} scenes)")
    print("# the FEM's own refinement-2 estimate at the nodes around each held-out scene (every draw), per q band: "
          "median / max [deg] and share above 0.1 deg of the tip angle's, of the worst over delta's | height [%]: "
          "median / max, share above 0.2 %")
    pts = np.concatenate([e["points"][e["ok"]] for e in errs.values()])
    fe = np.array([t.fem_error_at(*p) for p in pts])
    dn = np.array([C.neumann_deflection(p[0]) for p in pts])
    tip, dl = np.degrees(dn * fe[:, 0]), np.degrees(dn * fe[:, 1:-1].max(axis=1))
    fh = 100 * fe[:, -1] / np.array([t.values_at(*p)[-1] for p in pts])
    for lo, hi in zip(V.Q_EDGES[:-1], V.Q_EDGES[1:]):
        m = (pts[:, 0] >= lo) & (pts[:, 0] <= hi)
        if m.any():
            print(f"  ({lo}, {hi}]: {m.sum():3d} | " + " | ".join(
                f"{np.median(x[m]):6.3f} {x[m].max():6.3f} {np.mean(x[m] > c):4.2f}"
                for x, c in ((tip, 0.1), (dl, 0.1), (fh, 0.2))))

if __name__ == "__main__":
    main()
