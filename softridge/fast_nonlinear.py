"""The full nonlinear answer (the axisymmetric FEM of eq. 1) in well under a millisecond: an interpolated table.

:func:`predict` returns, for a scene inside :data:`DOMAIN`, the FEM's tip angle (``FemResult.theta``), its
chord angle seen at a distance delta from the tip (``FemResult.angle_at``, delta from the smallest FEM
element 1e-4 l_s to l_s = gamma_s / 2 mu) and its ridge height (``FemResult.height``), interpolated from a
table of axisymmetric FEM solves shipped with the package (``softridge/data/fast_nonlinear.npz``, built by
``softridge tables build``), with a stated error.

The tabulated groups (alpha = pi/2, gamma_sl = gamma_s, no Shuttleworth effect): q = gamma_l / (2 gamma_s),
the stretch lam, H / l_s and rho / H (see ``softridge._fast_nonlinear.coords``).  The stated error of each
quantity is a bound measured on held-out FEM solves (scenes drawn at random inside the domain, never used
to build the table): a safety factor times the largest |table - FEM| + E over the held-out scenes of the same q
band outside the kink zone (continuous in q: linear between the band edges, the larger of two bands at an edge);
inside the kink zone (``coords.KINK_ZONE``: lam < 1 and 2.5 < H/l_s < 5, where the drop-size scale kinks between
nodes) the larger of that and the same bound over the held-out scenes inside the zone; plus the FEM's own error
at the table nodes around the scene.  E, the FEM's own error of a held-out solve or of a node (refinement 2), is
per quantity the smaller of its estimate (parent mesh, ``FemResult.error``) and K times its measured change to
refinement 3, where that solve exists (``_fast_nonlinear.validate.two_level_fem_error``; K = 3 for the angles, 2
for the height: on the paper's scenes |FEM(2) - FEM(4)| is at most 2.5, 1.2 and 1.1 times |FEM(3) - FEM(2)| for
the tip, theta(1 um) and the height).  Outside the domain :class:`OutOfDomain` (a ValueError naming the
parameter, its value and the range) is raised: fall back to ``softridge.fem.solve``.  It is also raised inside the ranges
of :data:`DOMAIN` next to a table node where the FEM itself did not converge (small drops, rho/l_s ~ 10, at
large q and stretch: ``table_info()["filled_nodes"]`` lists them).

This module imports numpy and the scene only (no Numba, no scipy, no FEM): it serves the CLI's cold path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._fast_nonlinear import coords as _C
from ._fast_nonlinear import table as _T
from .scene import Scene

__all__ = ["OutOfDomain", "DOMAIN", "check_domain", "predict", "Prediction", "opening_angle", "ridge_height",
           "table_info"]


class OutOfDomain(ValueError):
    """The scene (or the observation distance) is outside what the table serves; the message names the
    parameter, its value and the range."""


def _table():
    return _T.load()


def _domain() -> dict:
    """The served domain: the table's own (``provenance["domain"]``, narrowed to what was solved) or the
    coordinates' defaults."""
    dom = {"gamma_l/2gamma_s": (0.0, _C.Q_MAX), "stretch": _C.LAM_RANGE, "H/l_s": _C.H_RANGE,
           "rho/H": (_C.RHO_OVER_H_MIN, math.inf), "rho/h": (_C.RHO_OVER_PRESTRETCHED_H_MIN, math.inf),
           "rho/l_s": (_C.RHO_OVER_LS_MIN, math.inf), "contact_angle": (math.pi / 2, math.pi / 2),
           "gamma_sl/gamma_s": (1.0, 1.0), "shuttleworth": (0.0, 0.0), "delta/l_s": (1e-4, 1.0)}
    try:
        served = _table().provenance.get("domain") or {}
    except OSError:
        served = {}
    for k, v in served.items():
        dom[k] = (float(v[0]), float(v[1]) if v[1] is not None else math.inf)
    return dom


DOMAIN: dict = _domain()
"""What :func:`predict` serves: {group: (lo, hi)} (both ends included).  ``rho/h``: the drop radius over the
prestretched thickness h = H / lam^2 (the FEM's mesh needs rho >= 2 h); ``rho/l_s``: the FEM does not
converge on smaller drops near Neumann's limit; ``delta/l_s``: the observation distances of ``angle_at``."""

_TOL = 1e-9


def _fmt(v: float) -> str:
    return f"{v:.6g}"


def _range_text(lo, hi, unit=""):
    if lo == hi:
        return f"only {_fmt(lo)}{unit}"
    if math.isinf(hi):
        return f">= {_fmt(lo)}{unit}"
    return f"[{_fmt(lo)}, {_fmt(hi)}]{unit}"


def _check(name: str, value: float, *, unit: str = "", scale: float = 1.0, what: str = "") -> None:
    lo, hi = DOMAIN[name]
    tol = _TOL * max(1.0, abs(lo), abs(hi) if math.isfinite(hi) else 0.0)
    if not (lo - tol <= value <= hi + tol):
        raise OutOfDomain(f"{name} = {_fmt(value * scale)}{unit} is outside the fast nonlinear model's domain "
                          f"({name} {_range_text(lo * scale, hi * scale, unit)}){what}; use the FEM "
                          f"(softridge.fem.solve) there")


def check_domain(scene: Scene) -> None:
    """Raise :class:`OutOfDomain` unless ``scene`` is inside :data:`DOMAIN`."""
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a softridge Scene, got {type(scene).__name__}")
    if scene.half_space:
        raise OutOfDomain(f"thickness = inf (half-space) is outside the fast nonlinear model's domain (H/l_s "
                          f"{_range_text(*DOMAIN['H/l_s'])}); use the FEM (softridge.fem.solve) there")
    _check("contact_angle", scene.contact_angle, unit=" deg", scale=180.0 / math.pi)
    if not isinstance(scene.shuttleworth, (int, float)):
        raise OutOfDomain("shuttleworth: a surface law is outside the fast nonlinear model's domain "
                          "(shuttleworth only 0); use the FEM (softridge.fem.solve) there")
    _check("shuttleworth", float(scene.shuttleworth))
    _check("gamma_sl/gamma_s", scene.gamma_sl / scene.gamma_s)
    g = _C.groups(scene)
    _check("gamma_l/2gamma_s", g["q"])
    _check("stretch", g["lam"])
    _check("H/l_s", g["H/l_s"])
    _check("rho/H", g["rho/H"])
    _check("rho/h", g["rho/H"] * g["lam"] ** 2, what=" (h = H/lam^2, the prestretched thickness)")
    _check("rho/l_s", g["rho/l_s"])


@dataclass(frozen=True)
class Prediction:
    """The interpolated FEM answer for one scene (:func:`predict`).

    Attributes
    ----------
    scene : Scene
    theta : float
        Tip angle (rad), the definition of ``FemResult.theta`` (P2 tangents at the tip on the smallest
        element) as the table's solves had it: 1e-4 l_s, the FEM default before session 8 (now l_s / 3e4).  Its
        first-order h_min error (<= 0.135 deg against the h_min -> 0 limit) is inside the stated error: its FEM
        term at a node is min(the FEM estimate, 3 |r3 - r2|), and that error is 1.4-1.8 |r3 - r2| at a fixed
        h_min (softridge.fem.estimate, "The tip angle").
    height : float
        Ridge height zeta(tip) - zeta(far) (m), the definition of ``FemResult.height``.
    error : dict
        Stated errors ``{"theta": rad, "height": m}`` against the converged FEM: held-out bound plus the
        FEM's own estimate (module docstring).
    """

    scene: Scene
    theta: float
    height: float
    error: dict
    _deflection: float = field(repr=False, default=0.0)
    _phi: tuple = field(repr=False, default=())
    _phi_error: tuple = field(repr=False, default=())

    def _exponent(self, delta: float) -> float:
        ls = self.scene.elastocapillary_length
        lo, hi = DOMAIN["delta/l_s"]
        if not (isinstance(delta, (int, float, np.floating)) and math.isfinite(delta) and delta > 0):
            raise ValueError(f"delta must be a finite length > 0 (m), got {delta!r}")
        r = delta / ls
        if not (lo * (1 - _TOL) <= r <= hi * (1 + _TOL)):
            raise OutOfDomain(f"delta = {_fmt(delta * 1e6)} um = {_fmt(r)} l_s is outside the tabulated distances "
                              f"(delta/l_s in [{_fmt(lo)}, {_fmt(hi)}], l_s = {_fmt(ls * 1e6)} um); use the FEM "
                              f"(softridge.fem.solve) there")
        return min(max(math.log10(r), math.log10(lo)), math.log10(hi))

    def angle_at(self, delta: float) -> float:
        """Opening angle (rad) seen at Euclidean distance ``delta`` (m) from the deformed tip, the definition
        of ``FemResult.angle_at`` (cubic spline in log delta between the 17 tabulated distances);
        :class:`OutOfDomain` outside delta/l_s in DOMAIN["delta/l_s"]."""
        w = _T.log_delta_weights(_table(), self._exponent(delta))
        return float(math.pi - self._deflection * float(np.dot(w, self._phi)))

    def angle_error(self, delta: float) -> float:
        """Stated error (rad) of :meth:`angle_at` ``(delta)``: the larger of the stated errors at the two
        tabulated distances around delta, plus (between them) the bound of the spline in log delta."""
        t = _table()
        e = self._exponent(delta)
        cell = t.delta_axis.cell(e)
        extra = 0.0
        if len(cell) == 2:  # between two tabulated distances: the spline's own bound there
            extra = float((t.stated or {}).get("delta_interpolation", [0.0] * len(t.delta_exponents))[min(cell)])
        return float(max(self._phi_error[k] for k in cell)) + extra


def _band_bound(st: dict, q: float) -> tuple[np.ndarray, float]:
    """(angle bounds, relative height bound) of the q bands of ``st`` at ``q``, joined continuously in q."""
    edges = st["q_edges"]
    ang = np.asarray(st["angle"], dtype=float)
    hei = np.asarray(st["height_rel"], dtype=float)
    ang_e = np.vstack([ang[:1], np.maximum(ang[:-1], ang[1:]), ang[-1:]])
    hei_e = np.concatenate([hei[:1], np.maximum(hei[:-1], hei[1:]), hei[-1:]])
    k = min(max(int(np.searchsorted(edges, q, side="right")) - 1, 0), len(edges) - 2)
    s = min(max((q - edges[k]) / (edges[k + 1] - edges[k]), 0.0), 1.0)
    return (1.0 - s) * ang_e[k] + s * ang_e[k + 1], float((1.0 - s) * hei_e[k] + s * hei_e[k + 1])


def _stated(table, q: float, lam: float | None = None, h_over_ls: float | None = None) -> tuple[np.ndarray, float]:
    """(held-out bound for [tip, deltas] in rad, relative height bound) at ``q``: piecewise linear in q between
    the band edges, where it takes the larger bound of the two bands that meet there (the outer edges: their
    band's), so it is continuous in q and nowhere below the bound of the scene's own q band.  Inside the kink
    zone (``coords.KINK_ZONE``, given ``lam`` and ``h_over_ls``) the larger of that and the zone's own bound
    (the same construction on the held-out scenes inside it)."""
    st = table.stated
    if not st:
        raise OutOfDomain("the shipped table has no stated error (provisional table); use the FEM there")
    ang, hei = _band_bound(st, q)
    zone = st.get("kink_zone")
    if zone and lam is not None and _C.in_kink_zone(lam, h_over_ls):
        za, zh = _band_bound(zone, q)
        ang, hei = np.maximum(ang, za), max(hei, zh)
    return ang, hei


def predict(scene: Scene) -> Prediction:
    """The FEM's tip angle, chord angles and height for ``scene``, interpolated from the shipped table.

    Parameters
    ----------
    scene : Scene
        Inside :data:`DOMAIN` (alpha = 90 deg, gamma_sl = gamma_s, no Shuttleworth effect).

    Returns
    -------
    Prediction
        ``theta``, ``height``, ``error``, ``angle_at(delta)``, ``angle_error(delta)``.

    Raises
    ------
    OutOfDomain
        Outside :data:`DOMAIN`; the message names the parameter, its value and the range.
    """
    check_domain(scene)
    t = _table()
    g = _C.groups(scene)
    q, lam, h = g["q"], g["lam"], g["H/l_s"]
    u = min(_C.to_unit(lam, h, g["rho/H"]), 1.0)
    if t.cell_filled(q, lam, h, u):
        raise OutOfDomain(f"the FEM did not converge at a table node next to this scene (q = {_fmt(q)}, lam = "
                          f"{_fmt(lam)}, H/l_s = {_fmt(h)}, rho/l_s = {_fmt(g['rho/l_s'])}; the unsolved nodes: "
                          f"softridge.fast_nonlinear.table_info()['filled_nodes']), so the table does not serve it: "
                          f"use the FEM (softridge.fem.solve) there")
    v = t.values_at(q, lam, h, u)
    fe = t.fem_error_at(q, lam, h, u)
    dn = _C.neumann_deflection(q)
    ang_bound, h_rel = _stated(t, q, lam, h)
    nd = len(t.delta_exponents)
    phi = v[1:1 + nd]
    height = float(v[-1] * scene.gamma_l / scene.shear_modulus)
    ang_err = ang_bound + dn * fe[:1 + nd]
    h_err = h_rel * abs(height) + fe[-1] * scene.gamma_l / scene.shear_modulus
    theta = float(math.pi - dn * v[0])
    if not (math.isfinite(theta) and math.isfinite(height) and np.isfinite(phi).all()):
        raise OutOfDomain(f"the table has no converged FEM solves around this scene (q = {_fmt(q)}, lam = "
                          f"{_fmt(lam)}, H/l_s = {_fmt(h)}, rho/H = {_fmt(g['rho/H'])}); use the FEM there")
    return Prediction(scene=scene, theta=theta, height=height,
                      error={"theta": float(ang_err[0]), "height": float(h_err)},
                      _deflection=dn, _phi=tuple(float(x) for x in phi),
                      _phi_error=tuple(float(x) for x in ang_err[1:]))


def opening_angle(scene: Scene, *, delta: float | None = None) -> float:
    """The tip angle (rad) of :func:`predict`, or its ``angle_at(delta)`` (delta in m): the entry of the
    "nonlinear" model of :mod:`softridge.inverse`."""
    p = predict(scene)
    return p.theta if delta is None else p.angle_at(delta)


def ridge_height(scene: Scene) -> float:
    """The ridge height (m) of :func:`predict`: the entry of the "nonlinear" height model of
    :mod:`softridge.inverse`."""
    return predict(scene).height


def table_info() -> dict:
    """The shipped table's provenance (package version, git revision, FEM options, date, solves, failures,
    stated errors)."""
    return dict(_table().provenance)
