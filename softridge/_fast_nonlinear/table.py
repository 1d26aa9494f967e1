"""The shipped FEM table and its interpolation (pure numpy: no Numba, no scipy, no FEM).

The table (``softridge/data/fast_nonlinear.npz``, written by :func:`softridge._fast_nonlinear.build.assemble`)
holds, on a tensor grid of (q, lam, H/l_s, u) (:mod:`.coords`), the FEM's phi = (pi - theta)/(2 asin q) at
the tip and at 17 distances delta/l_s = 10**(-4 ... 0) and hn = height mu / gamma_l, with the FEM's own
estimated errors.  A value between the nodes is a tensor product of one-dimensional interpolants, each
linear in the data (weights per axis, :func:`axis_weights`): a natural cubic spline, a local cubic Hermite
(3-point slopes) or piecewise linear, in the axis coordinate of :data:`AXES`, cut at the nodes where the
tabulated function kinks (``breaks``).  Values at q <= Q_SPLIT use the q nodes up to Q_SPLIT only.
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..material import BIOT_STRETCH
from .coords import Q_SPLIT

__all__ = ["Table", "load", "axis_weights", "AXES", "DATA_FILE"]

DATA_FILE = Path(__file__).resolve().parent.parent / "data" / "fast_nonlinear.npz"

# axis -> (coordinate, interpolation[, breaks[, h_min]]): the coordinate maps the group to the axis variable.  The
# angles are interpolated in l_s/H (they level off for thick layers), the height in log(H/l_s) (it grows like log H),
# both in log(lam - lam_B) (lam_B the Biot stretch, where the compressed layer softens: material.BIOT_STRETCH);
# benchmarks/fast_nonlinear_table.py compares the choices on the held-out solves.  The cuts follow the kinks of the
# drop-size scale coords.y_max = min(1/2, lam^2/2, (H/l_s)/10), hence of the scene at fixed u: the H axis is cut at
# H/l_s = 5 (when it is a node; for lam >= 1, rho = 10 l_s / u below, rho = 2 H / u above), the lam axis at lam = 1
# on the lines H/l_s >= 5 only (``h_min``: there y_max = min(1, lam^2)/2 kinks at lam = 1; below, lam^2/2 does not
# bind near lam = 1).  Not-a-knot ends in q and u (the natural end condition M = 0 is wrong at q = 0.8, where the
# angles steepen towards Neumann's limit, and at u = 1, the smallest drop).
AXES = {"q": ("q", "cubic-nak"), "lam": ("loglamb", "cubic", (1.0,), 5.0), "H": ("inv", "cubic", (5.0,)),
        "u": ("id", "cubic-nak")}
HEIGHT_AXES = {"H": ("log", "cubic", (5.0,))}
DELTA_KIND = "cubic-nak"
"""Interpolation in log10(delta) between the tabulated distances: a not-a-knot cubic spline (the natural end
condition M = 0 is wrong at delta = l_s, where theta(delta) curves most: benchmarks/fast_nonlinear_table.py)."""
_COORD = {"q": lambda v: v, "q2": lambda v: v * v, "lam": lambda v: v, "loglam": np.log,
          "loglamb": lambda v: np.log(np.asarray(v, dtype=float) - BIOT_STRETCH), "inv": lambda v: 1.0 / v,
          "log": np.log, "id": lambda v: v}


def _spline_matrix(t: np.ndarray, end: str = "natural") -> np.ndarray:
    """K with M = K y: the second derivatives at the nodes ``t`` of the cubic spline through y, with natural
    (M = 0) or not-a-knot (third derivative continuous at the second and last-but-one nodes) ends."""
    n = len(t)
    if n < 3:
        return np.zeros((n, n))
    h = np.diff(t)
    A = np.zeros((n, n))
    B = np.zeros((n, n))
    A[0, 0] = A[-1, -1] = 1.0
    if end == "not-a-knot" and n >= 4:
        A[0, :3] = 1.0 / h[0], -1.0 / h[0] - 1.0 / h[1], 1.0 / h[1]
        A[-1, -3:] = 1.0 / h[-2], -1.0 / h[-2] - 1.0 / h[-1], 1.0 / h[-1]
    for i in range(1, n - 1):
        A[i, i - 1], A[i, i], A[i, i + 1] = h[i - 1] / 6.0, (h[i - 1] + h[i]) / 3.0, h[i] / 6.0
        B[i, i - 1], B[i, i], B[i, i + 1] = 1.0 / h[i - 1], -1.0 / h[i - 1] - 1.0 / h[i], 1.0 / h[i]
    return np.linalg.solve(A, B)


def _slope_matrix(t: np.ndarray) -> np.ndarray:
    """D with m = D y: the slopes at the nodes ``t`` of the parabola through each node and its two
    neighbours (one-sided parabolas at the ends; the chord for two nodes)."""
    n = len(t)
    D = np.zeros((n, n))
    if n < 3:
        if n == 2:
            D[:, 0], D[:, 1] = -1.0 / (t[1] - t[0]), 1.0 / (t[1] - t[0])
        return D
    for i in range(n):
        j = min(max(i, 1), n - 2)  # the parabola through j-1, j, j+1
        a, b, c = t[j - 1], t[j], t[j + 1]
        x = t[i]
        # derivative at x of the Lagrange basis of (a, b, c)
        D[i, j - 1] = (2 * x - b - c) / ((a - b) * (a - c))
        D[i, j] = (2 * x - a - c) / ((b - a) * (b - c))
        D[i, j + 1] = (2 * x - a - b) / ((c - a) * (c - b))
    return D


class Axis:
    """One axis of the table: nodes in the axis coordinate and the interpolation weights at a value.

    ``split``: a value at or below it is interpolated on the nodes up to ``split`` only (the nodes above
    take weight 0): the q nodes above Q_SPLIT, near Neumann's limit, where the FEM fails on small drops and
    its own error is largest, do not enter the values below it.  ``breaks``: nodes where the tabulated
    function may have a kink: the axis is cut there into pieces, each interpolated on its own nodes (a value
    on a break takes the lower piece)."""

    def __init__(self, nodes, coord: str, kind: str, breaks=(), split: float | None = None):
        self.coord, self.kind = coord, kind
        nodes = np.asarray(nodes, dtype=float)
        self.breaks = tuple(float(b) for b in breaks if nodes.min() < b < nodes.max() and np.any(nodes == b))
        self.pieces = []
        edges = (nodes.min(),) + self.breaks + (nodes.max(),)
        for lo, hi in zip(edges[:-1], edges[1:]) if self.breaks else ():
            index = np.nonzero((nodes >= lo) & (nodes <= hi))[0]
            self.pieces.append((hi, index, Axis(nodes[index], coord, kind)))
        self.split = None
        if split is not None and np.sum(nodes <= split) >= 2 and np.any(nodes > split):
            self.split = float(split)
            self.low_index = np.nonzero(nodes <= split)[0]
            self.low = Axis(nodes[self.low_index], coord, kind, self.breaks)
        self.f = _COORD[coord]
        t = np.asarray(self.f(np.asarray(nodes, dtype=float)), dtype=float)
        self.order = np.argsort(t)
        self.t = t[self.order]
        self.K = (_spline_matrix(self.t, "not-a-knot" if kind == "cubic-nak" else "natural")
                  if kind in ("cubic", "cubic-nak") else None)
        self.D = _slope_matrix(self.t) if kind == "hermite" else None
        self.n = len(t)

    def weights(self, value: float) -> np.ndarray:
        """w with f(value) = sum_j w_j y_j (the nodes' original order)."""
        if self.split is not None and value <= self.split:
            out = np.zeros(self.n)
            out[self.low_index] = self.low.weights(value)
            return out
        for hi, index, piece in self.pieces:
            if value <= hi or hi == self.pieces[-1][0]:
                out = np.zeros(self.n)
                out[index] = piece.weights(value)
                return out
        t = self.t
        if self.n == 1:
            return np.ones(1)
        x = float(self.f(value))
        x = min(max(x, t[0]), t[-1])
        i = min(max(int(np.searchsorted(t, x, side="right")) - 1, 0), self.n - 2)
        h = t[i + 1] - t[i]
        b = (x - t[i]) / h
        a = 1.0 - b
        w = np.zeros(self.n)
        w[i] += a
        w[i + 1] += b
        if self.K is not None:
            w += ((a ** 3 - a) * h * h / 6.0) * self.K[i] + ((b ** 3 - b) * h * h / 6.0) * self.K[i + 1]
        elif self.D is not None:  # local cubic Hermite: values and 3-point slopes at the two ends
            w[i] += a * a * (3.0 - 2.0 * a) - a
            w[i + 1] += b * b * (3.0 - 2.0 * b) - b
            w += (h * b * a * a) * self.D[i] - (h * a * b * b) * self.D[i + 1]
        out = np.empty(self.n)
        out[self.order] = w
        return out

    def cell(self, value: float) -> tuple:
        """The indices (original order) of the nodes around ``value``: the two ends of its interval, or the
        node itself when ``value`` is one."""
        if self.n == 1:
            return (0,)
        x = min(max(float(self.f(value)), self.t[0]), self.t[-1])
        i = min(max(int(np.searchsorted(self.t, x, side="right")) - 1, 0), self.n - 2)
        tol = 1e-12 * max(1.0, abs(self.t[i]), abs(self.t[i + 1]))
        if abs(x - self.t[i]) <= tol:
            return (int(self.order[i]),)
        if abs(x - self.t[i + 1]) <= tol:
            return (int(self.order[i + 1]),)
        return int(self.order[i]), int(self.order[i + 1])


def _spec(spec) -> tuple:
    """An axis spec as (coordinate, interpolation, breaks, h_min or None)."""
    coord, kind, *rest = spec
    return (coord, kind, tuple(float(b) for b in (rest[0] if rest else ())), rest[1] if len(rest) > 1 else None)


def axis_weights(nodes, value, coord="id", kind="cubic", breaks=()) -> np.ndarray:
    """Interpolation weights of ``value`` on ``nodes`` (see :class:`Axis`)."""
    return Axis(nodes, coord, kind, breaks).weights(value)


class Table:
    """The loaded table: node vectors, values, the FEM's estimates, the held-out data and the provenance."""

    def __init__(self, data: dict, axes: dict | None = None, height_axes: dict | None = None):
        self.data = data
        axes = {k: _spec(v) for k, v in dict(AXES, **(axes or {})).items()}
        haxes = {k: _spec(v) for k, v in {**axes, **HEIGHT_AXES, **(height_axes or {})}.items()}
        self.axes_spec, self.height_axes_spec = axes, haxes
        self.h_nodes = np.asarray(data["h_nodes"], dtype=float)
        self._angle_axes, self._height_axes = self._axes(data, axes), self._axes(data, haxes)
        self.q, self.lam, self.h, self.u = self._angle_axes[0]
        self._same = [haxes[a] == axes[a] for a in ("q", "lam", "H", "u")]  # the height reuses those weights
        self.delta_exponents = np.asarray(data["delta_exponents"], dtype=float)
        self.delta_axis = Axis(self.delta_exponents, "id", DELTA_KIND)
        # values: phi (tip + deltas) and hn stacked on the last axis
        self.values = np.concatenate([data["phi"], data["hn"][..., None]], axis=-1)
        self.fem_err = np.concatenate([data["phi_err"], data["hn_err"][..., None]], axis=-1)
        self.fem_err_max = np.nanmax(self.fem_err.reshape(-1, self.fem_err.shape[-1]), axis=0)
        self.provenance = json.loads(str(data["provenance"]))
        self.stated = self.provenance.get("stated_error")

    def _axes(self, data, spec) -> tuple:
        """([q, lam, H, u] axes, (the lam axis without its cuts, the H/l_s from which the cuts apply) or None)."""
        names = (("q", "q_nodes"), ("lam", "lam_nodes"), ("H", "h_nodes"), ("u", "u_nodes"))
        out, plain = [], None
        for a, k in names:
            coord, kind, breaks, *rest = spec[a]
            split = Q_SPLIT if a == "q" else None  # q <= Q_SPLIT: interpolated on the q nodes up to Q_SPLIT only
            out.append(Axis(data[k], coord, kind, breaks, split=split))
            if rest and rest[0] is not None:  # cut only on the lines H/l_s >= rest[0]
                if a != "lam":
                    raise ValueError(f"axis {a!r}: only the lam axis may be cut on part of its lines")
                plain = (Axis(data[k], coord, kind), float(rest[0]))
        return out, plain

    def _interpolate(self, values, axes, weights) -> np.ndarray:
        """``values`` [q, lam, H, u, k] at the point whose per-axis weights are ``weights`` (lam: (cut, plain)):
        the lam and H weights joined into one [lam, H] matrix, the lam weights per H line (cut or not)."""
        plain = axes[1]
        w_lam, w_h = weights[1], weights[2]
        if plain is None:
            m = np.outer(w_lam[0], w_h)
        else:
            cut = self.h_nodes >= plain[1] * (1.0 - 1e-12)
            m = np.where(cut[None, :], w_lam[0][:, None], w_lam[1][:, None]) * w_h[None, :]
        v = np.tensordot(weights[0], values, 1)
        return np.tensordot(weights[3], np.tensordot(m, v, 2), 1)

    @staticmethod
    def _weights(axes, point, known=(None,) * 4) -> list:
        """Per axis [q, lam, H, u] the weights at ``point`` (lam: with and without its cuts), except the ``known``."""
        (aq, al, ah, au), plain = axes
        q, lam, h, u = point
        make = (lambda: aq.weights(q), lambda: (al.weights(lam), plain[0].weights(lam) if plain else None),
                lambda: ah.weights(h), lambda: au.weights(u))
        return [k if k is not None else f() for k, f in zip(known, make)]

    def values_at(self, q, lam, h, u) -> np.ndarray:
        """[phi_tip, phi(delta_0..delta_16), hn] at table coordinates (q, lam, H/l_s, u)."""
        point = (q, lam, h, u)
        wa = self._weights(self._angle_axes, point)
        wh = self._weights(self._height_axes, point, [w if same else None for w, same in zip(wa, self._same)])
        angles = self._interpolate(self.values[..., :-1], self._angle_axes, wa)
        height = self._interpolate(self.values[..., -1:], self._height_axes, wh)
        return np.append(angles, height)

    def cell_filled(self, q, lam, h, u) -> bool:
        """Whether a corner of the cell around the point is a filled node (no converged FEM solve there)."""
        filled = self.data.get("filled")
        if filled is None or not np.any(filled):
            return False
        cq, cl, ch, cu = self.q.cell(q), self.lam.cell(lam), self.h.cell(h), self.u.cell(u)
        return bool(np.asarray(filled)[np.ix_(cq, cl, ch, cu)].any())

    def fem_error_at(self, q, lam, h, u) -> np.ndarray:
        """The largest FEM estimate (same scaling as :meth:`values_at`) over the nodes of the cell around
        the point (its 16 corners; fewer on a face of the grid)."""
        cq, cl, ch, cu = self.q.cell(q), self.lam.cell(lam), self.h.cell(h), self.u.cell(u)
        block = self.fem_err[np.ix_(cq, cl, ch, cu)].reshape(-1, self.fem_err.shape[-1])
        ok = np.isfinite(block)
        # a corner without an estimate (a filled node, a parent solve that failed): the table's largest one
        return np.where(ok.any(axis=0), np.max(np.where(ok, block, -np.inf), axis=0), self.fem_err_max)


@lru_cache(maxsize=4)
def load(path: str | None = None) -> Table:
    """The table at ``path`` (default: the shipped :data:`DATA_FILE`), loaded once."""
    p = Path(path) if path is not None else DATA_FILE
    with np.load(p, allow_pickle=False) as f:
        data = {k: f[k] for k in f.files}
    prov = json.loads(str(data["provenance"]))
    tup = lambda d: {k: tuple(v) for k, v in (d or {}).items()}  # noqa: E731
    return Table(data, axes=tup(prov.get("axes")), height_axes=tup(prov.get("height_axes")))


def log_delta_weights(table: Table, exponent: float) -> np.ndarray:
    """Weights over the tabulated deltas for delta/l_s = 10**exponent (not-a-knot cubic spline in log10
    delta)."""
    return table.delta_axis.weights(exponent)
