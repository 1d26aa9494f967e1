"""Building the table of :mod:`softridge.fast_nonlinear`: FEM solves on the sweep machinery, then one npz.

:func:`build` runs one resumable sweep (``softridge._sweep``, a zipped list of scenes, a process pool) of
:func:`solve_row` over the training nodes (the tensor grid of :mod:`.coords`) and the held-out scenes
(:func:`heldout_points`: drawn at random inside the domain with a fixed seed, never used to fit), into
``DIR/solves.csv``; :func:`assemble` turns that file into ``DIR/fast_nonlinear.npz`` (the shipped table, with
its held-out errors and provenance).  The points are ordered by stretch block (1, 1.5, 1.25, 0.75, 2) with
the held-out scenes each block newly covers right after it, so that a build cut short still gives a table
(over the stretch range its finished blocks span).  Imports the FEM: never imported by ``predict``.
"""

from __future__ import annotations

import datetime
import json
import math
import random
import subprocess
from pathlib import Path

import numpy as np

from . import coords as C

__all__ = ["solve_row", "TASK", "training_points", "heldout_points", "build_points", "build", "assemble",
           "COLUMNS", "DEFAULT_OPTIONS", "N_HELDOUT", "SEED", "LAM_ORDER"]

N_HELDOUT = 64
SEED = 11
N_HELDOUT_2 = 20
SEED_2 = 1111
"""The second held-out draw (stage 2): scenes never used to build the table nor to choose its nodes or
interpolation (the first draw was used to choose them)."""
N_HELDOUT_3 = 24
SEED_3 = 3333
"""The third held-out draw (stage 3, after the drop-size planes): fresh scenes, never used to choose anything."""
LATER_DRAWS = (("ho4", "solves_4.csv", 40, 4444, False), ("hk", "solves_kink.csv", 24, 5555, True),
               ("ho5", "solves_5.csv", 40, 6666, False), ("hk2", "solves_kink_2.csv", 12, 7777, True))
"""The held-out draws after the third, one file each: (npz prefix, file, n, seed, inside the kink zone
``coords.KINK_ZONE`` only).  ``ho4``: drawn after the interpolation was chosen on the first three (it showed the
kink zone); ``hk``: the kink zone, for its own bound; ``ho5``, ``hk2``: drawn after every choice, the check."""
DRAWS = ("ho", "ho2", "ho3") + tuple(d[0] for d in LATER_DRAWS)
"""The held-out draws (array prefixes of the npz), all of which the stated error is measured on."""
KINK_DRAWS = tuple(d[0] for d in LATER_DRAWS if d[4])
STAGE_FILES = ("solves.csv", "solves_2.csv", "solves_3.csv")
OLD_TIP_ESTIMATE = {"solves.csv": (403, 2.5)}
"""(n, factor): the first n rows of that file were solved with a FEM whose tip-angle estimate scaled the
two-level difference by C_theta = 10 (``softridge.fem.estimate``; now 25): their ``theta_err`` is multiplied
by ``factor`` on reading, which is what the current FEM gives (re-solved: the same values to 1e-11, the tip
estimate 2.5 times larger; the other estimates unchanged)."""
LAM_ORDER = (1.0, 1.5, 1.25, 0.75, 2.0)

Q_SPLIT = C.Q_SPLIT
DEFAULT_OPTIONS = {"refinement": 2, "max_time": 600.0}

_DELTA_NAMES = [f"a{k:02d}" for k in range(len(C.DELTA_EXPONENTS))]
COLUMNS = (("theta", "rad"), ("theta_err", "rad"), ("height", "m"), ("height_err", "m"),
           *((n, "rad") for n in _DELTA_NAMES), *((f"e{n[1:]}", "rad") for n in _DELTA_NAMES),
           ("h_min_over_ls", "1"), ("plane", "1"), ("fem_seconds", "s"))


def solve_row(scene, refinement: int = 2, max_time: float = 600.0) -> dict:
    """One FEM solve (``softridge.fem.solve``, its parent-mesh error estimate on) and the tabulated values:
    tip angle, height, ``angle_at(delta)`` at delta = l_s 10**DELTA_EXPONENTS, each with its estimated error.
    A scene with rho/H >= PLANE_RHO_OVER_H is solved as the straight contact line (plane-strain FEM)."""
    from .. import fem

    plane = scene.drop_radius >= C.PLANE_RHO_OVER_H * scene.thickness
    # the narrow mesh family: the meshes every tabulated solve was made on (the default "wide" differs from level 3 on)
    res = fem.solve(scene, refinement=refinement, mesh="narrow", max_time=max_time,
                    **({"geometry": "plane"} if plane else {}))
    ls = scene.elastocapillary_length
    out = {"theta": res.theta, "theta_err": res.error["theta"], "height": res.height,
           "height_err": res.error["height"], "h_min_over_ls": res.h_min / ls, "plane": float(plane),
           "fem_seconds": res.timings["total"]}
    for k, e in enumerate(C.DELTA_EXPONENTS):
        d = ls * 10.0 ** e
        out[f"a{k:02d}"] = res.angle_at(d)
        out[f"e{k:02d}"] = res.angle_error(d)
    return out


def _task():
    from .._sweep.grid import ColumnsTask

    return ColumnsTask("fem", "softridge._fast_nonlinear.build:solve_row", COLUMNS)


TASK = None  # the ColumnsTask, made on first use (the sweep's grid module imports the model registry)


def training_points(lam: float, qs=C.Q_NODES) -> list[tuple]:
    """The tensor-grid nodes (q, lam, H/l_s, u) of one stretch (and the given q nodes)."""
    return [(q, lam, h, u) for q in qs for h in C.H_NODES for u in C.U_NODES]


def heldout_points(n: int = N_HELDOUT, seed: int = SEED, kink: bool = False) -> list[tuple]:
    """``n`` scenes (q, lam, H/l_s, u) drawn at random inside the domain, stratified in q (the same number in
    each band of ``validate.Q_EDGES``: the error grows steeply with q), uniform within a band and in lam,
    log(H/l_s) and u; ``kink``: lam and H/l_s inside ``coords.KINK_ZONE`` instead."""
    from .validate import Q_EDGES

    rnd = random.Random(seed)
    bands = list(zip(Q_EDGES[:-1], Q_EDGES[1:]))
    out = []
    for i in range(n):
        lo, hi = bands[i % len(bands)]
        q = rnd.uniform(lo, hi)
        lam = rnd.uniform(*(C.KINK_ZONE["stretch"] if kink else C.LAM_RANGE))
        h_lo, h_hi = C.KINK_ZONE["H/l_s"] if kink else C.H_RANGE
        h = math.exp(rnd.uniform(math.log(h_lo), math.log(h_hi)))
        u = rnd.uniform(0.0, 1.0)
        out.append((round(q, 6), round(lam, 6), round(h, 6), round(u, 6)))
    return out


def build_points() -> list[tuple]:
    """Every point of the build in its order: (role, (q, lam, H/l_s, u)), role "train" or "heldout".

    Blocks: each stretch of :data:`LAM_ORDER` (the paper's range 1-1.5 first) with the q nodes up to Q_SPLIT, then each stretch with the q
    nodes above it (the hardest solves last); after each block, the held-out scenes that the finished blocks
    now cover (inside their stretch range and q range)."""
    held = heldout_points()
    low = tuple(q for q in C.Q_NODES if q <= Q_SPLIT)
    high = tuple(q for q in C.Q_NODES if q > Q_SPLIT)
    blocks = [(lam, low) for lam in LAM_ORDER] + [(lam, high) for lam in LAM_ORDER]
    out, placed, done_low, done_high = [], set(), [], []
    for lam, qs in blocks:
        out += [("train", p) for p in training_points(lam, qs)]
        (done_low if qs == low else done_high).append(lam)
        for i, p in enumerate(held):
            if i in placed:
                continue
            ok = min(done_low) <= p[1] <= max(done_low) and (
                p[0] <= Q_SPLIT or (done_high and min(done_high) <= p[1] <= max(done_high)))
            if ok:
                placed.add(i)
                out.append(("heldout", p))
    return out


def stage2_points() -> list[tuple]:
    """The points of the build's second stage, in order: (role, (q, lam, H/l_s, u)), role "heldout2" or "train".

    First the second held-out draw (:data:`N_HELDOUT_2` scenes, seed :data:`SEED_2`), then one plane per added
    stretch node (:data:`coords.ADDED_LAM_NODES`: every H/l_s node, the added ones included, every u), then
    one plane per added H/l_s node (:data:`coords.ADDED_H_NODES`: every stretch node of stage 1, every u), each
    over the q nodes up to Q_SPLIT; then the same planes at the q nodes above it (the hardest solves, many
    of which fail on small drops).  A plane enters the table once its solves up to Q_SPLIT have finished
    (its nodes above Q_SPLIT not yet solved are then filled, and refused), so a build cut short still gives
    a table."""
    out = [("heldout2", p) for p in heldout_points(N_HELDOUT_2, SEED_2)]
    hs = sorted(C.H_NODES + C.ADDED_H_NODES)
    for qs in (tuple(q for q in C.Q_NODES if q <= Q_SPLIT), tuple(q for q in C.Q_NODES if q > Q_SPLIT)):
        for lam in C.ADDED_LAM_NODES:
            out += [("train", (q, lam, h, u)) for q in qs for h in hs for u in C.U_NODES]
        for h in C.ADDED_H_NODES:
            out += [("train", (q, lam, h, u)) for lam in LAM_ORDER for q in qs for u in C.U_NODES]
    return out


def _stage2_grid() -> dict:
    """The node vectors of every axis once stages 1 and 2 are complete."""
    return {"q": list(C.Q_NODES), "lam": sorted(C.LAM_NODES + C.ADDED_LAM_NODES),
            "H": sorted(C.H_NODES + C.ADDED_H_NODES), "u": list(C.U_NODES)}


def _plane(axis: str, value: float, grid: dict, qs) -> list[tuple]:
    """The nodes (q, lam, H/l_s, u) of the plane ``axis = value`` over ``grid`` at the q nodes ``qs``."""
    axes = {"q": list(qs), **{a: grid[a] for a in ("lam", "H", "u")}, axis: [value]}
    return [(q, lam, h, u) for q in axes["q"] for lam in axes["lam"] for h in axes["H"] for u in axes["u"]]


def stage3_points() -> list[tuple]:
    """The points of the build's third stage, in order: (role, (q, lam, H/l_s, u)), role "train" or "heldout3".

    The planes of :data:`coords.STAGE3_PLANES` in their order, each over the nodes of stages 1-2 and the
    earlier planes, at the q nodes up to Q_SPLIT, with the third held-out draw (:data:`N_HELDOUT_3` scenes,
    seed :data:`SEED_3`) after the drop-size (u) planes; then the same planes at the q nodes above Q_SPLIT
    (the hardest solves).  A plane enters the table once its solves up to Q_SPLIT have finished
    (:func:`_accepted_planes`)."""
    out = []
    for qs in (tuple(q for q in C.Q_NODES if q <= Q_SPLIT), tuple(q for q in C.Q_NODES if q > Q_SPLIT)):
        grid = _stage2_grid()
        for k, (axis, value) in enumerate(C.STAGE3_PLANES):
            out += [("train", p) for p in _plane(axis, value, grid, qs)]
            grid[axis] = sorted(grid[axis] + [value])
            nxt = C.STAGE3_PLANES[k + 1][0] if k + 1 < len(C.STAGE3_PLANES) else None
            if qs[0] <= Q_SPLIT and axis == "u" and nxt != "u":
                out += [("heldout3", p) for p in heldout_points(N_HELDOUT_3, SEED_3)]
    return out


def later_points(prefix: str) -> list[tuple]:
    """The points (role "heldout", (q, lam, H/l_s, u)) of the held-out draw ``prefix`` of :data:`LATER_DRAWS`."""
    _, _, n, seed, kink = next(d for d in LATER_DRAWS if d[0] == prefix)
    return [("heldout", p) for p in heldout_points(n, seed, kink)]


def _accepted_planes(rows3: dict, grid: dict, planes=None, high: bool = False) -> dict:
    """``grid`` (the node vectors after stages 1-2 as served) with the stage-3 planes added whose every solve up
    to Q_SPLIT (``high``: above it) on that grid has finished (failed ones included), in the order of
    :data:`coords.STAGE3_PLANES` (``planes``: only those of this subset)."""
    pts = stage3_points()
    index = {p: i for i, (r, p) in enumerate(pts) if r == "train"}
    grid = {a: list(v) for a, v in grid.items()}
    for axis, value in C.STAGE3_PLANES:
        if planes is not None and (axis, value) not in planes:
            continue
        need = [index.get(p) for p in _plane(axis, value, grid, [q for q in grid["q"] if (q > Q_SPLIT) == high])]
        if all(i is not None and i in rows3 for i in need):
            grid[axis] = sorted(grid[axis] + [value])
    return grid


def _fields(points):
    scenes = [C.scene_of(*p) for _, p in points]
    return {"gamma_l": [s.gamma_l for s in scenes], "stretch": [s.stretch for s in scenes],
            "thickness": [s.thickness for s in scenes], "drop_radius": [s.drop_radius for s in scenes]}


def build(out_dir, *, workers: int | None = None, resume: bool = False, options: dict | None = None,
          progress=None, assemble_table: bool = True, target=None) -> dict:
    """Run (or resume) the build's FEM solves into ``out_dir/solves*.csv`` and write the table
    ``target`` (default ``out_dir/fast_nonlinear.npz``, :func:`assemble`).  Returns a summary dict (points,
    failures, seconds)."""
    import time

    from .._sweep import sweep

    global TASK
    TASK = TASK or _task()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    points = build_points()
    base = C.scene_of(0.5, 1.0, 5.0, 1.0)
    t0 = time.perf_counter()
    opts = {**DEFAULT_OPTIONS, **(options or {})}
    stages = (points, stage2_points(), stage3_points(), *(later_points(d[0]) for d in LATER_DRAWS))
    for name, pts in zip(STAGE_FILES + tuple(d[1] for d in LATER_DRAWS), stages):
        with sweep(base, _fields(pts), [TASK], zip=True, out=out_dir / name, resume=resume,
                   workers=workers, executor="pool", progress=progress, options={"fem": opts}) as run:
            for _ in run:
                pass
    wall = time.perf_counter() - t0
    summary = {"points": sum(map(len, stages)), "wall_seconds": wall, "workers": workers}
    if assemble_table:
        summary.update(assemble(out_dir, build_wall_seconds=wall, workers=workers, target=target))
    return summary


def _git_rev() -> str:
    try:
        here = Path(__file__).resolve().parent
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=here, capture_output=True, text=True,
                              timeout=5).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _read(out_dir: Path, name: str = "solves.csv"):
    from .._sweep.store import read_sweep

    meta, rows = read_sweep(out_dir / name)
    n_old, factor = OLD_TIP_ESTIMATE.get(name, (0, 1.0))
    for r in rows[:n_old]:  # file order: the rows of the older FEM come first
        if r.get("theta_err") is not None:
            r["theta_err"] = r["theta_err"] * factor
    return meta, {r["index"]: r for r in rows}


def _added_planes(rows2: dict, lam_ok: list) -> tuple[list, list]:
    """The added stretch and H/l_s nodes (stage 2) whose planes have finished up to Q_SPLIT (every solve done,
    failed ones included); an added stretch only between the stage-1 stretches served."""
    pts = stage2_points()
    lams, hs = [], []
    for lam in C.ADDED_LAM_NODES:
        idx = [i for i, (r, p) in enumerate(pts) if r == "train" and p[1] == lam and p[0] <= Q_SPLIT]
        if lam_ok and min(lam_ok) < lam < max(lam_ok) and all(i in rows2 for i in idx):
            lams.append(lam)
    for h in C.ADDED_H_NODES:
        idx = [i for i, (r, p) in enumerate(pts) if r == "train" and p[2] == h and p[0] <= Q_SPLIT
               and (p[1] in lam_ok or p[1] in lams)]
        if all(i in rows2 for i in idx):
            hs.append(h)
    return lams, hs


def assemble(out_dir, *, build_wall_seconds: float | None = None, workers: int | None = None,
             target=None, axes: dict | None = None, height_axes: dict | None = None,
             partial: bool = False, planes=None, next_level=None, stated_draws=DRAWS,
             node_next_level: bool = True) -> dict:
    """``out_dir/solves.csv`` (and ``solves_2.csv``, ``solves_3.csv``: stages 2 and 3, if present) -> ``target``
    (default ``out_dir/fast_nonlinear.npz``).

    Arrays: ``phi`` [q, lam, H, u, 1 + n_delta] ((pi - theta)/(2 asin q): the tip then each delta), ``hn``
    [q, lam, H, u] (height mu / gamma_l), ``phi_err``, ``hn_err`` (the FEM's estimates, same scaling),
    ``solved`` / ``filled`` (nodes with a converged FEM solve / filled by extrapolation, see
    ``validate.fill_holes``), the held-out scenes of every draw (``<prefix>_*``, :data:`DRAWS`),
    the node vectors and ``provenance`` (JSON: package version, git revision, FEM options, date, wall time,
    failures with their reasons, the served domain and the stated error measured on the held-out scenes).

    Only the stretch blocks whose every solve has finished are kept (a build cut short serves the stretch
    range they span; the q nodes above ``Q_SPLIT`` only if all their blocks for those stretches finished),
    and only the stage-2 and stage-3 planes whose every solve has finished (:func:`_added_planes`,
    :func:`_accepted_planes`).  The stated error is measured on every held-out draw.
    ``partial``: keep unfinished stage-1 blocks too, their missing nodes filled (a provisional table, said so).
    ``planes``: keep only these (axis, value) planes of stage 3 (to measure what each adds).
    ``next_level``: a directory of refinement-3 solves of the nodes and the held-out scenes (any ``*.csv`` of the
    build's columns, found by scene; default ``<out_dir>_r3`` next to ``out_dir``, if it exists).  The FEM error of
    a node (``phi_err``, ``hn_err``) and of a held-out scene is then ``validate.two_level_fem_error`` (the
    estimate where no refinement-3 solve is there); the held-out ones are kept as ``ho*_phi_r3``, ``ho*_hn_r3``
    (NaN where missing); ``node_next_level=False``: the nodes keep their estimate (to measure what the term does).
    ``stated_draws``: the held-out draws the stated error is measured on (default all).
    """
    from .. import __version__
    from . import validate as V
    from .table import Table

    out_dir = Path(out_dir)
    meta, rows = _read(out_dir)
    rows2, rows3 = (_read(out_dir, n)[1] if (out_dir / n).exists() else {} for n in STAGE_FILES[1:])
    points = build_points()
    points2 = stage2_points()
    points3 = stage3_points()
    finished = {}
    for index, (role, p) in enumerate(points):
        if role == "train":
            key = (p[1], p[0] > Q_SPLIT)
            finished[key] = finished.get(key, True) and index in rows
    lam_ok = []
    for lam in LAM_ORDER:  # contiguous from the first block
        if not (finished.get((lam, False)) or (partial and any(r < len(points) and points[r][1][1] == lam
                                                               for r in rows))):
            break
        lam_ok.append(lam)
    if not lam_ok:
        raise ValueError(f"{out_dir / 'solves.csv'}: no stretch block has finished yet (the first is lam = "
                         f"{LAM_ORDER[0]}); resume the build")
    high_ok = all(finished.get((lam, True)) for lam in lam_ok)
    if partial:
        have_q = {points[r][1][0] for r in rows if points[r][0] == "train" and points[r][1][1] in lam_ok}
        high_ok = high_ok or any(q > Q_SPLIT for q in have_q)
    q_nodes = [q for q in C.Q_NODES if q <= Q_SPLIT or high_ok]
    add_lam, add_h = _added_planes(rows2, lam_ok)
    grid2 = {"q": q_nodes, "lam": sorted(lam_ok + add_lam), "H": sorted(list(C.H_NODES) + add_h), "u": list(C.U_NODES)}
    grid = _accepted_planes(rows3, grid2, planes)
    lam_nodes, h_nodes, u_nodes = grid["lam"], grid["H"], grid["u"]
    added3 = [[a, v] for a, v in C.STAGE3_PLANES if v in grid[a]]
    # above Q_SPLIT the table uses only the planes whose q > Q_SPLIT solves have finished too
    high = _accepted_planes(rows3, grid2, [tuple(p) for p in added3], high=True) if max(q_nodes) > Q_SPLIT else grid
    keep = {a: np.array([v in high[a] for v in grid[a]]) for a in ("lam", "H", "u")}
    added3_high = [[a, v] for a, v in added3 if v in high[a]]
    nq, nl, nh, nu, nd = len(q_nodes), len(lam_nodes), len(h_nodes), len(u_nodes), len(C.DELTA_EXPONENTS)
    phi = np.full((nq, nl, nh, nu, 1 + nd), np.nan)
    phi_err = np.full_like(phi, np.nan)
    hn = np.full((nq, nl, nh, nu), np.nan)
    hn_err = np.full_like(hn, np.nan)
    failures, draws, node_next = [], {pre: [] for pre in DRAWS}, 0
    stages = [(points, rows, {"heldout": "ho"}), (points2, rows2, {"heldout2": "ho2"}),
              (points3, rows3, {"heldout3": "ho3"})]
    stages += [(later_points(pre), _read(out_dir, name)[1] if (out_dir / name).exists() else {}, {"heldout": pre})
               for pre, name, *_ in LATER_DRAWS]
    nxt = _next_level(Path(next_level) if next_level is not None else out_dir.with_name(out_dir.name + "_r3"))
    q_max = max(q_nodes)
    for stage, (pts, rws, prefix) in enumerate(stages, start=1):
        for index, (role, p) in enumerate(pts):
            row = rws.get(index)
            if row is None:
                continue
            if row.get("fem_error"):
                failures.append({"role": role, "stage": stage, "q": p[0], "lam": p[1], "H/l_s": p[2], "u": p[3],
                                 "reason": row["fem_error"]})
                continue
            vals = _values(row, p)
            if vals is None:
                continue
            if role == "train":
                if p[1] not in lam_nodes or p[0] not in q_nodes or p[2] not in h_nodes or p[3] not in u_nodes:
                    continue
                i = (q_nodes.index(p[0]), lam_nodes.index(p[1]), h_nodes.index(p[2]), u_nodes.index(p[3]))
                phi[i], phi_err[i], hn[i], hn_err[i] = vals
                v3 = _next_values(nxt, p) if node_next_level else None
                if v3 is not None:  # the node's own FEM error: min(estimate, K |FEM(3) - FEM(2)|)
                    phi_err[i], hn_err[i] = V.two_level_fem_error(vals[0], vals[1], vals[2], vals[3], v3[0], v3[2])
                    node_next += 1
            elif min(lam_nodes) <= p[1] <= max(lam_nodes) and p[0] <= q_max:
                v3 = _next_values(nxt, p)
                v3 = (v3[0], v3[2]) if v3 is not None else (np.full(1 + nd, np.nan), np.nan)
                draws[prefix[role]].append((p, vals, v3))
    solved = np.isfinite(phi).all(axis=-1) & np.isfinite(hn)
    if not solved.any():
        raise ValueError(f"{out_dir / 'solves.csv'}: no converged training solve yet")
    vals = np.concatenate([phi, hn[..., None]], axis=-1)
    err = np.concatenate([phi_err, hn_err[..., None]], axis=-1)
    nodes = [q_nodes, lam_nodes, h_nodes, u_nodes]
    vals, err, interpolated = _interpolate_unfinished(vals, err, solved, nodes, keep, axes, height_axes)
    vals, filled = V.fill_holes(vals, solved | interpolated, nodes)
    phi, hn, phi_err, hn_err = vals[..., :-1], vals[..., -1], err[..., :-1], err[..., -1]
    fem_seconds = sum(r.get("fem_seconds") or 0.0 for _, rw, _ in stages for r in rw.values())
    prov = {"softridge_version": __version__, "git_rev": _git_rev(), "fem_options": meta["definition"]["options"],
            "sweep_version": meta.get("version"), "date_utc": datetime.datetime.now(datetime.timezone.utc)
            .strftime("%Y-%m-%d %H:%M UTC"), "build_wall_seconds": build_wall_seconds, "workers": workers,
            "training_nodes": int(solved.size), "training_solved": int(solved.sum()),
            "filled_nodes": [dict(zip(("q", "lam", "H/l_s", "u"), (nodes[a][i[a]] for a in range(4))))
                             for i in zip(*np.nonzero(filled))],
            "interpolated_nodes": [dict(zip(("q", "lam", "H/l_s", "u"), (nodes[a][i[a]] for a in range(4))))
                                   for i in zip(*np.nonzero(interpolated))],
            "added_nodes": {"stretch": add_lam, "H/l_s": add_h, "stage3": added3,
                            "stage3_above_q_split": added3_high},
            "heldout_solved": {pre: len(v) for pre, v in draws.items()}, "failures": failures,
            "rows_done": sum(len(rw) for _, rw, _ in stages), "rows_total": sum(len(pts) for pts, _, _ in stages),
            "node_next_level": {"solved": node_next, "k_angle": V.K_ANGLE, "k_height": V.K_HEIGHT},
            "fem_seconds_total": float(fem_seconds),
            "seed": SEED, "n_heldout": N_HELDOUT, "seed_2": SEED_2, "n_heldout_2": N_HELDOUT_2,
            "seed_3": SEED_3, "n_heldout_3": N_HELDOUT_3,
            "later_draws": [{"prefix": pre, "file": f, "n": n, "seed": sd, "kink_zone": k}
                            for pre, f, n, sd, k in LATER_DRAWS],
            "lam_order": list(LAM_ORDER), "domain": V.served_domain(lam_nodes, q_max)}
    if partial:
        prov["provisional"] = "built from an unfinished build: missing nodes filled by extrapolation"

    def _set(ho_list, prefix):
        return {f"{prefix}_points": np.array([p for p, *_ in ho_list], dtype=float).reshape(-1, 4),
                f"{prefix}_phi": np.array([v[0] for _, v, _ in ho_list]).reshape(-1, 1 + nd),
                f"{prefix}_phi_err": np.array([v[1] for _, v, _ in ho_list]).reshape(-1, 1 + nd),
                f"{prefix}_hn": np.array([v[2] for _, v, _ in ho_list]),
                f"{prefix}_hn_err": np.array([v[3] for _, v, _ in ho_list]),
                f"{prefix}_phi_r3": np.array([w[0] for *_, w in ho_list]).reshape(-1, 1 + nd),
                f"{prefix}_hn_r3": np.array([w[1] for *_, w in ho_list], dtype=float)}

    arrays = dict(
        q_nodes=np.array(q_nodes), lam_nodes=np.array(lam_nodes), h_nodes=np.array(h_nodes),
        u_nodes=np.array(u_nodes), delta_exponents=np.array(C.DELTA_EXPONENTS),
        phi=phi, phi_err=phi_err, hn=hn, hn_err=hn_err, solved=solved, filled=filled,
        **{k: v for pre, ho in draws.items() for k, v in _set(ho, pre).items()})
    table = Table({**arrays, "provenance": np.array(json.dumps(prov))}, axes=axes, height_axes=height_axes)
    both = {k: np.concatenate([arrays[f"{d}_{k}"] for d in DRAWS])
            for k in ("points", "phi", "phi_err", "hn", "hn_err", "phi_r3", "hn_r3")}
    draw_of = np.concatenate([[d] * len(draws[d]) for d in DRAWS]) if len(both["points"]) else np.array([])
    fem_err = V.two_level_fem_error(both["phi"], both["phi_err"], both["hn"], both["hn_err"], both["phi_r3"],
                                    both["hn_r3"])
    errs = V.heldout_errors(table, both["points"], both["phi"], both["hn"], *fem_err)
    prov["heldout_next_level"] = {"solved": int(np.isfinite(both["phi_r3"]).all(axis=1).sum()),
                                  "k_angle": V.K_ANGLE, "k_height": V.K_HEIGHT}
    prov["axes"] = {k: list(v) for k, v in table.axes_spec.items()}
    prov["height_axes"] = {k: list(v) for k, v in table.height_axes_spec.items()}
    if len(both["points"]):
        # the q bands: the scenes of the uniform draws outside the kink zone; the zone: every scene inside it
        sub = lambda e, m: {k: (v[m] if isinstance(v, np.ndarray) else v) for k, v in e.items()}  # noqa: E731
        used = np.isin(draw_of, stated_draws)
        zone = np.array([C.in_kink_zone(p[1], p[2]) for p in both["points"]])
        prov["stated_error"] = V.stated_error(sub(errs, used & ~zone & ~np.isin(draw_of, KINK_DRAWS)))
        if (used & zone).any():
            prov["stated_error"]["kink_zone"] = {**{k: list(v) for k, v in C.KINK_ZONE.items()},
                                                 **V.stated_error(sub(errs, used & zone))}
        prov["stated_error"]["delta_interpolation"] = V.delta_interpolation_error(
            C.DELTA_EXPONENTS, both["points"][used], both["phi"][used][:, 1:])
        prov["heldout_worst"] = {pre: _worst(sub(errs, draw_of == pre)) for pre in DRAWS if draws[pre]}
    else:  # a first block without held-out scenes: a placeholder bound, said to be one
        prov["stated_error"] = V.placeholder_error(len(C.DELTA_EXPONENTS))
        prov["provisional"] = "no held-out solve inside the finished blocks yet: the stated error is a placeholder"
    arrays["provenance"] = np.array(json.dumps(prov))
    target = Path(target) if target is not None else out_dir / "fast_nonlinear.npz"
    np.savez_compressed(target, **arrays)
    return {"table": str(target), "stretch": f"{min(lam_nodes)}-{max(lam_nodes)}", "q_max": q_max,
            "added_stretch": add_lam, "added_H": add_h, "added_stage3": added3,
            "added_stage3_above_q_split": added3_high,
            "training_solved": prov["training_solved"], "filled": int(filled.sum()),
            "heldout": {pre: len(v) for pre, v in draws.items()}, "node_next_level": node_next,
            "failures": len(failures)}


_KEY = ("gamma_l", "stretch", "thickness", "drop_radius")


def _scene_key(scene) -> tuple:
    """How a held-out scene is found among the refinement-3 rows: its four varied fields to 10 digits."""
    return tuple(f"{float(getattr(scene, k)):.9e}" for k in _KEY)


def _next_level(path: Path) -> dict:
    """{scene key: row} of every ``*.csv`` of solves in ``path`` (empty if there is no such directory)."""
    out = {}
    for f in sorted(path.glob("*.csv")) if path.is_dir() else ():
        out.update(_next_level_rows(f))
    return out


def _next_level_rows(path: Path) -> dict:
    """{scene key: row} of one CSV of solves."""
    from .._sweep.store import read_sweep

    return {tuple(f"{float(r[k]):.9e}" for k in _KEY): r for r in read_sweep(path)[1]}


def _interpolate_unfinished(vals, err, solved, nodes, keep, axes=None, height_axes=None):
    """The nodes above Q_SPLIT of the stage-3 planes whose solves above Q_SPLIT have not finished (``keep``: per
    axis, the nodes of the finished planes), interpolated in the table of the finished planes alone (values,
    and the largest FEM estimate of its cell), so that the table stays continuous at Q_SPLIT and serves q above
    it as before those planes; a node whose cell there touches an unsolved node stays a hole.  Returns
    (vals, err, interpolated mask)."""
    from . import validate as V
    from .table import Table

    above = np.asarray(nodes[0]) > Q_SPLIT
    kept = [np.arange(len(nodes[0]))] + [np.nonzero(keep[a])[0] for a in ("lam", "H", "u")]
    sub = np.ix_(*kept)
    in_sub = np.zeros(solved.shape, bool)
    in_sub[sub] = True
    target = above[:, None, None, None] & ~solved & ~in_sub
    interpolated = np.zeros_like(solved)
    if not target.any():
        return vals, err, interpolated
    sub_nodes = [np.asarray(n)[k] for n, k in zip(nodes, kept)]
    sub_vals, sub_filled = V.fill_holes(vals[sub], solved[sub], sub_nodes)
    t = Table({"q_nodes": sub_nodes[0], "lam_nodes": sub_nodes[1], "h_nodes": sub_nodes[2], "u_nodes": sub_nodes[3],
               "delta_exponents": np.array(C.DELTA_EXPONENTS), "phi": sub_vals[..., :-1], "hn": sub_vals[..., -1],
               "phi_err": err[sub][..., :-1], "hn_err": err[sub][..., -1], "filled": sub_filled,
               "provenance": np.array("{}")}, axes=axes, height_axes=height_axes)
    vals, err = vals.copy(), err.copy()
    for i in zip(*np.nonzero(target)):
        p = [float(nodes[a][i[a]]) for a in range(4)]
        if not t.cell_filled(*p):
            vals[i], err[i], interpolated[i] = t.values_at(*p), t.fem_error_at(*p), True
    return vals, err, interpolated


def _next_values(nxt: dict, p):
    """:func:`_values` of the refinement-3 row of the scene at table coordinates ``p`` in ``nxt``, or None."""
    r3 = nxt.get(_scene_key(C.scene_of(*p)))
    return _values(r3, p) if r3 is not None and not r3.get("fem_error") else None


def _worst(errs) -> dict:
    """The largest held-out errors (deg, %) and where."""
    ok = errs["ok"]
    ang, h, pts = errs["angle"][ok], errs["height_rel"][ok], errs["points"][ok]
    i = int(np.argmax(np.max(ang, axis=1)))
    j = int(np.argmax(h))
    return {"angle_deg": float(np.degrees(np.max(ang))), "angle_at": pts[i].tolist(),
            "tip_deg": float(np.degrees(np.max(ang[:, 0]))),
            "height_pct": float(100 * np.max(h)), "height_at": pts[j].tolist(), "n": int(len(pts)),
            "refused": int((~ok).sum())}


def _values(row, p):
    """(phi[1 + nd], phi_err, hn, hn_err) of one solved row, or None if a value is missing."""
    q = p[0]
    dn = C.neumann_deflection(q)
    mu_over_gl = C.scene_of(*p).shear_modulus / row["gamma_l"]
    names = ["theta"] + [f"a{k:02d}" for k in range(len(C.DELTA_EXPONENTS))]
    enames = ["theta_err"] + [f"e{k:02d}" for k in range(len(C.DELTA_EXPONENTS))]
    if any(row.get(n) is None for n in names) or row.get("height") is None:
        return None
    phi = np.array([(math.pi - row[n]) / dn for n in names])
    perr = np.array([(row[n] if row.get(n) is not None else math.nan) / dn for n in enames])
    hn = row["height"] * mu_over_gl
    herr = (row["height_err"] if row.get("height_err") is not None else math.nan) * mu_over_gl
    return phi, perr, hn, herr
