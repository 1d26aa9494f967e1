"""The held-out FEM error term of the fast table's stated error: its refinement-2 estimate against the measured
change to refinement 3 (``validate.two_level_fem_error``).

    PYTHONPATH=$PWD .venv/bin/python benchmarks/fast_nonlinear_fem_term.py [DIR]

DIR (default benchmarks/fast_nonlinear_build) and its refinement-3 companion ``DIR_r3`` (solves of the held-out
scenes at refinement 3, mesh "narrow").  Prints the held-out scenes whose FEM term changed most (tip: the
refinement-2 estimate, |r3 - r2| and the term used), the stated error per q band with the estimate alone and with
the two-level term, and, per draw, the largest |table - FEM| / stated error (``fast_nonlinear.predict``'s: the
held-out bound at the scene's q + the FEM estimate at the cell's nodes) against the refinement-2 and the
refinement-3 solves.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from softridge import fast_nonlinear as F
from softridge._fast_nonlinear import build as B
from softridge._fast_nonlinear import coords as C
from softridge._fast_nonlinear import validate as V
from softridge._fast_nonlinear.table import load

DRAWS = B.DRAWS
CHECK = ("ho5", "hk2")
"""The draws never used to choose anything (drawn after every choice): also checked against the bound without them."""


def _bound(t, p):
    """``fast_nonlinear.predict``'s stated error at a held-out scene (rad: tip + each tabulated delta; relative
    height): the held-out bound at its q plus the FEM estimate at the cell's nodes."""
    ang, h_rel = F._stated(t, p[0], p[1], p[2])
    fe = t.fem_error_at(*p)
    return ang + C.neumann_deflection(p[0]) * fe[:-1], h_rel + fe[-1] / abs(t.values_at(*p)[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", type=Path, nargs="?", default=Path(__file__).resolve().parent / "fast_nonlinear_build")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        B.assemble(a.dir, target=Path(tmp) / "est.npz", next_level=Path(tmp) / "none")
        B.assemble(a.dir, target=Path(tmp) / "held.npz", node_next_level=False)
        B.assemble(a.dir, target=Path(tmp) / "two.npz")
        B.assemble(a.dir, target=Path(tmp) / "chk.npz", stated_draws=[d for d in DRAWS if d not in CHECK])
        load.cache_clear()
        t0, th, t, tchk = (load(str(Path(tmp) / f"{n}.npz")) for n in ("est", "held", "two", "chk"))
    d = t.data
    print("# held-out scenes, largest tip estimate first: draw q lam H/l_s u | tip [deg]: r2 estimate, "
          "|r3 - r2|, term used; |table - r2| | height [%]: estimate, |r3 - r2|")
    rows = []
    for pre in DRAWS:
        dn = np.array([C.neumann_deflection(p[0]) for p in d[f"{pre}_points"]])
        for i, p in enumerate(d[f"{pre}_points"]):
            est = abs(d[f"{pre}_phi_err"][i, 0]) * dn[i]
            d32 = abs(d[f"{pre}_phi_r3"][i, 0] - d[f"{pre}_phi"][i, 0]) * dn[i]
            tab = abs(t.values_at(*p)[0] - d[f"{pre}_phi"][i, 0]) * dn[i] if not t.cell_filled(*p) else np.nan
            hn = d[f"{pre}_hn"][i]
            rows.append((est, pre, p, d32, min(est, V.K_ANGLE * d32) if np.isfinite(d32) else est, tab,
                         abs(d[f"{pre}_hn_err"][i] / hn), abs(d[f"{pre}_hn_r3"][i] - hn) / abs(hn)))
    rows.sort(key=lambda r: -np.nan_to_num(r[0]))
    for est, pre, p, d32, used, tab, he, h32 in rows[:10]:
        print(f"  {pre:4s} {p[0]:.3f} {p[1]:.3f} {p[2]:6.2f} {p[3]:.2f} | {np.degrees(est):7.3f} "
              f"{np.degrees(d32):7.3f} {np.degrees(used):7.3f}; {np.degrees(tab):6.3f} | {100 * he:5.3f} {100 * h32:5.3f}")
    print(f"# refinement-3 solves of the held-out scenes: {t.provenance['heldout_next_level']}")
    print("# stated error per q band: n | estimate alone: tip, every delta [deg], height [%] | two-level term: same")
    s0, s = t0.stated, t.stated
    for k, (lo, hi) in enumerate(zip(s["q_edges"][:-1], s["q_edges"][1:])):
        print(f"  ({lo}, {hi}]: {s['heldout_n'][k]:3d} | " + " | ".join(
            f"{np.degrees(x['angle'][k][0]):6.3f} {np.degrees(x['angle'][k][1]):6.3f} {100 * x['height_rel'][k]:6.3f}"
            for x in (s0, s)))
    print(f"# refinement-3 solves of the nodes: {t.provenance['node_next_level']}")
    print("# the FEM term at the cell's nodes, over the held-out scenes of each q band: median / max of the tip, "
          "the worst delta [deg] and the height [%]: estimate at the nodes | two-level at the nodes")
    pts = np.concatenate([d[f"{pre}_points"] for pre in DRAWS])
    for lo, hi in zip(s["q_edges"][:-1], s["q_edges"][1:]):
        m = [p for p in pts if lo <= p[0] <= hi and not t.cell_filled(*p)]
        cols = []
        for tb in (th, t):
            fe = np.array([tb.fem_error_at(*p) for p in m])
            dn = np.array([C.neumann_deflection(p[0]) for p in m])
            hn = np.array([abs(tb.values_at(*p)[-1]) for p in m])
            tip, dl, hh = np.degrees(dn * fe[:, 0]), np.degrees(dn * fe[:, 1:-1].max(axis=1)), 100 * fe[:, -1] / hn
            cols.append(" ".join(f"{np.median(x):.3f}/{x.max():.3f}" for x in (tip, dl, hh)))
        print(f"  ({lo}, {hi}]: {len(m):3d} | " + " | ".join(cols))
    print("# per draw, largest |table - FEM| / stated error (angles: tip and every delta; height), stated = predict's "
          "(held-out bound at q + FEM estimate at the cell's nodes): against refinement 2 | against refinement 3; "
          "then the same with the bound without the draws " + ", ".join(CHECK))
    for pre in DRAWS:
        out = []
        if not len(d[f"{pre}_points"]):
            continue
        for tb in (t, tchk):
            for ref in ("", "_r3"):
                ra, rh = [], []
                for i, p in enumerate(d[f"{pre}_points"]):
                    phi, hn = d[f"{pre}_phi{ref}"][i], d[f"{pre}_hn{ref}"][i]
                    if tb.cell_filled(*p) or not (np.isfinite(phi).all() and np.isfinite(hn)):
                        continue
                    v = tb.values_at(*p)
                    ba, bh = _bound(tb, p)
                    ra.append(np.max(C.neumann_deflection(p[0]) * np.abs(v[:-1] - phi) / ba))
                    rh.append(abs(v[-1] - hn) / abs(hn) / bh)
                out.append(f"{max(ra):.2f} {max(rh):.2f} ({len(ra)} scenes)" if ra else "-")
        print(f"  {pre:4s} " + " | ".join(out))

if __name__ == "__main__":
    main()
