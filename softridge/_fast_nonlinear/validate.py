"""The table against its held-out FEM solves: errors, the stated bound, the served domain, hole filling.

Pure numpy (used by the build and by benchmarks/fast_nonlinear_table.py to choose the interpolation).
"""

from __future__ import annotations

import numpy as np

from . import coords as C

__all__ = ["heldout_errors", "stated_error", "two_level_fem_error", "placeholder_error", "fill_holes", "served_domain",
           "SAFETY", "Q_EDGES", "K_ANGLE", "K_HEIGHT"]

SAFETY = 1.5
"""Stated interpolation error = SAFETY x the largest held-out error of the q band."""

Q_EDGES = (0.0, 0.5, 0.7, 0.8, 0.9)
"""The q bands of the stated error (the error grows steeply with q)."""


K_ANGLE = 3.0
"""Scale of |FEM(3) - FEM(2)| bounding the refinement-2 error of the tip angle and of every angle_at(delta).
On the six scenes of tests/data/fem_reference.json |FEM(2) - FEM(4)| / |FEM(3) - FEM(2)| is 2.0-2.5 for the tip
(whose per-level change does not shrink: a ratio to refinement 4, like the FEM's own C_theta) and 0.8-1.2 for
theta(1 um); the angles near the tip behave like the tip (benchmarks/fast_nonlinear_two_level.py)."""

K_HEIGHT = 2.0
"""Scale of |FEM(3) - FEM(2)| bounding the refinement-2 error of the height (measured ratio to refinement 4:
1.0-1.1; the change falls by 0.02-0.10 per level)."""


def two_level_fem_error(phi, phi_err, hn, hn_err, phi_next, hn_next, k_angle=K_ANGLE, k_height=K_HEIGHT):
    """The held-out FEM's own error, per quantity: min(its estimate, K x the measured change to the next mesh
    level), the estimate alone where the next level is missing (NaN), the measured change alone where the
    estimate is.  All in the table's scaling (``phi``, ``hn``); returns ``(phi_err, hn_err)``."""
    phi, phi_next, hn, hn_next = (np.asarray(a, dtype=float) for a in (phi, phi_next, hn, hn_next))
    pe = np.fmin(np.abs(np.asarray(phi_err, dtype=float)), k_angle * np.abs(phi_next - phi))
    he = np.fmin(np.abs(np.asarray(hn_err, dtype=float)), k_height * np.abs(hn_next - hn))
    return pe, he


def heldout_errors(table, points, phi, hn, phi_err=None, hn_err=None) -> dict:
    """|table - FEM| at the held-out scenes: ``angle`` [n, 1 + n_delta] (rad; tip then each delta), ``height_rel``
    [n] (relative), ``points`` [n, 4] (q, lam, H/l_s, u), ``ok`` (served: finite, no unsolved node in its
    cell); with the held-out FEM's
    own estimates (same scaling as ``phi``, ``hn``), also ``angle_fem`` and ``height_rel_fem``."""
    pts = np.asarray(points, dtype=float).reshape(-1, 4)
    n = len(pts)
    nd1 = phi.shape[1] if n else 1 + len(table.delta_exponents)
    ang = np.full((n, nd1), np.nan)
    hrel = np.full(n, np.nan)
    for i, (q, lam, h, u) in enumerate(pts):
        if table.cell_filled(q, lam, h, u):  # predict refuses these scenes
            continue
        v = table.values_at(q, lam, h, u)
        dn = C.neumann_deflection(q)
        ang[i] = np.abs(dn * (v[:nd1] - phi[i]))
        hrel[i] = abs(v[-1] - hn[i]) / abs(hn[i]) if hn[i] else np.nan
    out = {"angle": ang, "height_rel": hrel, "points": pts, "ok": np.isfinite(ang).all(axis=1)}
    if phi_err is not None and n:
        dn = np.array([C.neumann_deflection(p[0]) for p in pts])
        out["angle_fem"] = np.nan_to_num(np.abs(dn[:, None] * np.asarray(phi_err)[:, :nd1]), nan=0.0)
        out["height_rel_fem"] = np.nan_to_num(np.abs(np.asarray(hn_err)) / np.abs(hn), nan=0.0)
    return out


def stated_error(errs: dict, q_edges=Q_EDGES, safety: float = SAFETY) -> dict:
    """Per q band: SAFETY x the largest held-out error (rad, one bound for the tip and one for every distance;
    relative for the height) plus,
    scene by scene, the held-out FEM's own estimate (the held-out value is itself off the converged FEM by up
    to that), the number of held-out scenes behind it and the raw maxima; a band without held-out scenes
    takes the largest bound of the other bands (and says so)."""
    pts, ok = errs["points"], errs["ok"]
    ang = errs["angle"] + errs.get("angle_fem", 0.0)
    hrel = errs["height_rel"] + errs.get("height_rel_fem", 0.0)
    bands = []
    for lo, hi in zip(q_edges[:-1], q_edges[1:]):
        m = ok & (pts[:, 0] >= lo) & (pts[:, 0] <= hi) if len(pts) else np.zeros(0, bool)
        if m.any():
            bands.append({"n": int(m.sum()), "angle_max": np.max(ang[m], axis=0), "height_max": float(np.max(hrel[m]))})
        else:
            bands.append(None)
    filled = []
    for k, b in enumerate(bands):
        if b is None:
            near = [x for x in bands if x is not None]
            if not near:
                raise ValueError("no held-out solve: cannot state an error")
            b = {"n": 0, "angle_max": np.max([x["angle_max"] for x in near], axis=0),
                 "height_max": max(x["height_max"] for x in near), "borrowed": True}
            bands[k] = b
            filled.append(k)
    # two angle bounds per band: the tip angle's, and one for every distance (the largest over them): ~20
    # held-out scenes per band do not resolve the error by distance (a separate check, 24 random scenes
    # against refinement-2 solves, found one angle at 1e-4 l_s 17 % above a per-distance bound: a small drop
    # of the low-q band, where the held-out scenes near the tip had been drawn on larger drops); the tip angle
    # is another quantity (the P2 tangents at the tip, whose FEM estimate is scaled by C_theta = 25), and its
    # held-out estimates would otherwise set the bound of every distance
    return {"q_edges": list(q_edges), "safety": safety,
            "angle": [[safety * float(b["angle_max"][0])] + [safety * float(np.max(b["angle_max"][1:]))]
                      * (len(b["angle_max"]) - 1) for b in bands],
            "height_rel": [safety * b["height_max"] for b in bands],
            "heldout_max_angle": [b["angle_max"].tolist() for b in bands],
            "heldout_max_height_rel": [b["height_max"] for b in bands],
            "heldout_n": [b["n"] for b in bands], "borrowed_bands": filled}


def delta_interpolation_error(exponents, points, phi) -> list:
    """Per interval of the tabulated distances: an error bound (rad) of the spline in log10(delta) between two
    tabulated distances, from the held-out FEM rows: each inner distance left out in turn (the spline on
    twice the spacing) gives its error there; divided by 4 (the error of a cubic spline falls at least like
    the spacing squared; 16 for smooth data), the larger of the two ends of each interval, the largest over
    the rows.  The end intervals take their inner neighbour's value x 2."""
    from .table import DELTA_KIND, axis_weights

    ex = np.asarray(exponents, dtype=float)
    pts = np.asarray(points, dtype=float).reshape(-1, 4)
    if not len(pts):
        return [0.0] * (len(ex) - 1)
    dn = np.array([C.neumann_deflection(p[0]) for p in pts])
    node = np.zeros(len(ex))
    for k in range(1, len(ex) - 1):
        keep = [j for j in range(len(ex)) if j != k]
        w = axis_weights(ex[keep], ex[k], "id", DELTA_KIND)
        node[k] = float(np.nanmax(np.abs(dn * (phi[:, keep] @ w - phi[:, k])))) / 4.0
    node[0], node[-1] = 2 * node[1], 2 * node[-2]
    return [float(max(node[i], node[i + 1])) for i in range(len(ex) - 1)]


def placeholder_error(n_delta: int, angle: float = 0.1745, height_rel: float = 0.2) -> dict:
    """A stated error for a provisional table without held-out solves: 10 deg and 20 %, every band."""
    nb = len(Q_EDGES) - 1
    return {"q_edges": list(Q_EDGES), "safety": None, "angle": [[angle] * (1 + n_delta)] * nb,
            "height_rel": [height_rel] * nb, "heldout_n": [0] * nb, "placeholder": True}


def fill_holes(values: np.ndarray, solved: np.ndarray, nodes) -> tuple[np.ndarray, np.ndarray]:
    """Nodes without a converged FEM solve filled by linear extrapolation along u (from the two other u nodes),
    else along H/l_s, else along q (from the two nodes below); returns (values, filled mask).  A filled
    node is not a FEM value: the served domain excludes cells that touch one unless the held-out scenes
    there say otherwise (:func:`served_domain`)."""
    v = values.copy()
    have = solved.copy()
    filled = np.zeros_like(solved)
    for _ in range(3):
        for idx in zip(*np.nonzero(~have)):
            for axis in (3, 2, 0):
                n = v.shape[axis]
                line = [tuple(list(idx[:axis]) + [j] + list(idx[axis + 1:])) for j in range(n)]
                ok = [j for j in range(n) if have[line[j]]]
                k = idx[axis]
                lower = [j for j in ok if j < k]
                upper = [j for j in ok if j > k]
                if len(lower) >= 2:
                    a, b = lower[-2], lower[-1]
                elif lower and upper:
                    a, b = lower[-1], upper[0]
                elif len(upper) >= 2:
                    a, b = upper[0], upper[1]
                else:
                    continue
                t = np.asarray(nodes[axis], dtype=float)
                v[idx] = v[line[b]] + (v[line[b]] - v[line[a]]) * (t[k] - t[b]) / (t[b] - t[a])
                have[idx] = True
                filled[idx] = True
                break
    return v, filled


def served_domain(solved_lam: list, q_max: float) -> dict:
    """The domain entries narrowed by the build: the stretch range of the finished blocks, q up to q_max."""
    return {"stretch": [min(solved_lam), max(solved_lam)], "gamma_l/2gamma_s": [0.0, q_max]}
