"""The inverse problem: which solid surface energy gamma_s reproduces a measured opening angle (or height)?

Design: a registry of *angle models*, ``{name: angle_function(scene) -> theta}``.  Every model maps a
complete :class:`softridge.Scene` to an opening angle (rad).  Inverting a model means finding the gamma_s
for which ``angle_function(scene.replace(gamma_s=gamma_s)) == theta`` with the other fields held fixed.
A model may register a closed-form inverse; otherwise a bracketed root find (``scipy.optimize.brentq``,
imported only then) is used, on the assumption that theta increases with gamma_s (a stiffer surface
flattens the ridge, theta -> pi).

Built-in models: ``"linear"``, ``"neumann"``, ``"approx"`` (softridge.nonlinear_approx; all three have
closed-form inverses), ``"nonlinear"`` (:func:`softridge.fast_nonlinear.opening_angle`, the fast model of the
full nonlinear problem: the tip angle, or with ``options={"delta": d}`` the angle seen at distance d from the
tip; root find, milliseconds; outside its domain it raises ``OutOfDomain``, a ValueError naming the
parameter) and ``"fem"`` (:func:`softridge.fem.opening_angle`, the full nonlinear FEM's tip angle; root
find, one FEM solve per evaluation).  Neither of the last two is in the default listings.  Other models join with
:func:`register_angle_model`, e.g. the FEM's own registration::

    register_angle_model("fem", "softridge.fem:opening_angle", uses_scene=True, default=False,
                         description="full nonlinear FEM, tip angle")

A ``"module:function"`` string is imported on first use, so registering costs nothing at import time
(the FEM, scipy.sparse and Numba are imported only when the model is evaluated).  Models whose angle
depends on mu, H or rho (the FEM, the incremental profile) read them from the ``scene`` argument of
:func:`surface_energy_from_angle`; the closed forms ignore them.  Keyword ``options`` of the inversions are
passed to the model function (``model(scene, **options)``, e.g. ``{"refinement": 1}`` for the FEM).

Height inversion (:func:`surface_energy_from_height`) uses a second registry, :data:`HEIGHT_MODELS`, with
the same machinery (height decreases with gamma_s); built in: ``"incremental"`` (eq. solution).
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass
from typing import Callable, Union

from . import nonlinear_approx as na
from .scene import PAPER_SCENE, Scene

__all__ = [
    "AngleModel",
    "ANGLE_MODELS",
    "HEIGHT_MODELS",
    "register_angle_model",
    "register_height_model",
    "get_angle_model",
    "surface_energy_from_angle",
    "surface_energy_from_height",
    "invert_monotone",
]

SceneFunction = Callable[[Scene], float]


def resolve_entry(target):
    """``target`` itself, or for a ``"module:attribute"`` string that attribute (the module imported now)."""
    if isinstance(target, str):
        module, _, name = target.partition(":")
        target = getattr(importlib.import_module(module), name)
    return target


@dataclass(frozen=True)
class AngleModel:
    """A registered model of an observable (opening angle, rad; or ridge height, m) as a function of a Scene.

    Attributes
    ----------
    name : str
    function : callable or str
        ``function(scene, **options) -> value`` (SI), or a ``"module:attribute"`` path imported on first use.
        May raise ValueError where the model has no answer (e.g. Neumann with gamma_l > 2 gamma_s).
    inverse : callable or str or None
        Optional closed form ``inverse(value, template_scene) -> gamma_s`` (the template's gamma_s is a
        placeholder); must raise ValueError naming the attainable range when no gamma_s fits.
    description : str
        One line for listings and ``--help``.
    uses_scene : bool
        True when the value depends on mu, H or rho (then the caller should pass a ``scene``).
    default : bool
        Whether listings (``softridge invert`` without ``--model``) include it; False for slow models.
    """

    name: str
    function: Union[SceneFunction, str]
    inverse: Union[Callable[[float, Scene], float], str, None] = None
    description: str = ""
    uses_scene: bool = False
    default: bool = True

    def _resolve(self, attr):
        return resolve_entry(getattr(self, attr))

    def __call__(self, scene: Scene, **options) -> float:
        """The model's value at ``scene``; keyword ``options`` go to the model function."""
        return float(self._resolve("function")(scene, **options))

    def closed_inverse(self):
        """The closed-form inverse (callable) or None."""
        return None if self.inverse is None else self._resolve("inverse")


ANGLE_MODELS: dict[str, AngleModel] = {}
"""name -> AngleModel for the opening angle (rad)."""

HEIGHT_MODELS: dict[str, AngleModel] = {}
"""name -> AngleModel for the ridge height zeta(rho) - zeta(far) (m)."""


def _register(registry, name, function, inverse, description, uses_scene, default, replace):
    if name in registry and not replace:
        raise ValueError(f"model {name!r} is already registered (pass replace=True to override)")
    registry[name] = AngleModel(name, function, inverse, description, uses_scene, default)
    return registry[name]


def register_angle_model(name: str, function, *, inverse=None, description: str = "", uses_scene: bool = False,
                         default: bool = True, replace: bool = False) -> AngleModel:
    """Register an opening-angle model ``function(scene) -> theta (rad)``; see :class:`AngleModel`."""
    return _register(ANGLE_MODELS, name, function, inverse, description, uses_scene, default, replace)


def register_height_model(name: str, function, *, inverse=None, description: str = "", uses_scene: bool = True,
                          default: bool = True, replace: bool = False) -> AngleModel:
    """Register a ridge-height model ``function(scene) -> height (m)``; see :class:`AngleModel`."""
    return _register(HEIGHT_MODELS, name, function, inverse, description, uses_scene, default, replace)


def get_angle_model(name: str) -> AngleModel:
    """The registered angle model ``name``; ValueError listing the known ones otherwise."""
    try:
        return ANGLE_MODELS[name]
    except KeyError:
        raise ValueError(f"unknown model {name!r} (known: {', '.join(ANGLE_MODELS)})") from None


def incremental_height(scene: Scene) -> float:
    """Incremental ridge height zeta(rho) of eq. (solution) (``softridge.incremental.ridge_height``, rtol 1e-9).

    A scene the quadrature cannot resolve to that accuracy raises ValueError (outside the model's range), which
    the root search of :func:`invert_monotone` treats as the edge of the model's domain.
    """
    from .incremental import ridge_height  # Numba: imported only when a height is asked for

    try:
        return ridge_height(scene)
    except RuntimeError as exc:
        raise ValueError(str(exc)) from None


register_height_model("incremental", incremental_height,
                      description="incremental ridge height zeta(rho), eq. (solution)")
register_height_model("nonlinear", "softridge.fast_nonlinear:ridge_height", default=False,
                      description="fast nonlinear model (FEM table), ridge height")


# ---- closed-form inverses of the built-in models ------------------------------------------------------
def _deg(x: float) -> str:
    return f"{math.degrees(x):.6g} deg"


def _load(template: Scene) -> float:
    c = template.gamma_l * math.sin(template.contact_angle)
    if not c > 0.0:
        raise ValueError("gamma_l sin(alpha) must be > 0 to infer gamma_s from an angle (no load, no ridge)")
    return c


def _surfaces(template: Scene):
    """(c, d): the surface-law stress factor Upsilon(lam^2)/gamma0 and Young's gamma_SV - gamma_SL =
    gamma_l cos(alpha) of the template (``softridge.surface_law``)."""
    from .surface_law import law_of, young_gamma_sl

    law = law_of(template)
    c = 1.0 if law.constant else float(law.stress_factor(template.stretch**2))
    return c, template.gamma_l - young_gamma_sl(template.gamma_l, template.gamma_l, template.contact_angle)


def _inverse_linear(theta: float, template: Scene) -> float:
    """theta = pi - gamma_l sin(alpha)/gamma_s  =>  gamma_s = gamma_l sin(alpha)/(pi - theta); any theta in (0, pi).
    Two surfaces and a surface law (``nonlinear_approx.linear_angle``): Upsilon_SL + Upsilon_SV =
    c (2 gamma_SV - d) = 2 gamma_l sin(alpha)/(pi - theta)."""
    c, d = _surfaces(template)
    if c == 1.0 and d == 0.0:
        return _load(template) / (math.pi - theta)
    return _load(template) / ((math.pi - theta) * c) + 0.5 * d


def _inverse_neumann(theta: float, template: Scene) -> float:
    """theta = pi - 2 arcsin(gamma_l/(2 gamma_s))  =>  gamma_s = gamma_l / (2 sin((pi - theta)/2)); any theta in (0, pi).
    Three tensions (``nonlinear_approx.neumann_angle``) with b = c gamma_SV, a = b - D, D = c d: the law of
    cosines is the quadratic 2 (1 + cos theta) b^2 - 2 D (1 + cos theta) b + D^2 - gamma_l^2 = 0."""
    if not template.gamma_l > 0.0:
        raise ValueError("gamma_l must be > 0 to infer gamma_s from an angle (no load, no ridge)")
    c, d = _surfaces(template)
    if c == 1.0 and d == 0.0:
        return template.gamma_l / (2.0 * math.sin(0.5 * (math.pi - theta)))
    p, D, gl = 1.0 + math.cos(theta), c * d, template.gamma_l
    b = 0.5 * D + math.sqrt(D * D * p * p - 2.0 * p * (D * D - gl * gl)) / (2.0 * p)
    return b / c


def _inverse_approx(theta: float, template: Scene) -> float:
    """theta = pi - c/Upsilon, Upsilon = gamma_s + c R(lam) (a = 1/4, c = gamma_l sin(alpha), R = peach_koehler_ratio)
    => gamma_s = c/(pi - theta) - c R(lam), which must be > 0: for lam > 1 theta > pi - 1/R(lam)."""
    c = _load(template)
    ratio = na.peach_koehler_ratio(template.stretch) * 4.0 * na.PAPER_A
    gamma_s = c / (math.pi - theta) - c * ratio
    if not gamma_s > 0.0:
        lowest = max(0.0, math.pi - 1.0 / ratio)
        raise ValueError(f"model 'approx': no gamma_s > 0 gives theta = {_deg(theta)} at stretch "
                         f"{template.stretch:g}; attainable range is ({_deg(lowest)}, 180 deg)")
    return gamma_s


register_angle_model("approx", na.opening_angle, inverse=_inverse_approx,
                     description="Peach-Koehler estimate pi - gamma_l sin(alpha)/Upsilon, eq. (opening angle)")
register_angle_model("linear", na.linear_angle, inverse=_inverse_linear,
                     description="linear theory pi - gamma_l sin(alpha)/gamma_s")
register_angle_model("neumann", na.neumann_angle, inverse=_inverse_neumann,
                     description="Neumann triangle pi - 2 arcsin(gamma_l/(2 gamma_s))")
register_angle_model("fem", "softridge.fem:opening_angle", uses_scene=True, default=False,
                     description="full nonlinear FEM, tip angle")
register_angle_model("nonlinear", "softridge.fast_nonlinear:opening_angle", uses_scene=True, default=False,
                     description="fast nonlinear model (FEM table), tip angle or the angle at delta")


# ---- generic inversion by bracketing ------------------------------------------------------------------
def invert_monotone(model: AngleModel, target: float, template: Scene, *, increasing: bool, guess: float,
                    quantity: str = "theta", fmt: Callable[[float], str] = _deg, options: dict | None = None) -> float:
    """gamma_s such that ``model(template.replace(gamma_s=gamma_s)) == target``, for a model monotone in gamma_s.

    Walks geometrically (factor 2) from ``guess`` towards the target until the sign of
    ``model - target`` changes, then calls ``scipy.optimize.brentq`` (xtol 1e-14 relative).  Where the model
    raises ValueError (outside its domain, e.g. Neumann below gamma_s = gamma_l/2, or the fast nonlinear
    model outside its table), the edge of the domain is located by bisection, on either side of the guess,
    and searched too.  Raises ValueError naming the model and the range of values it attained when no
    gamma_s reproduces ``target``; when the search was stopped by the edge of the model's domain the message
    ends with the model's own reason (e.g. the parameter and its range).  ``options``: keyword arguments of
    every model call.
    """
    seen: list[tuple[float, float]] = []
    refusals: list[str] = []
    options = dict(options or {})

    def value(gs):
        try:
            v = model(template.replace(gamma_s=gs), **options)
        except ValueError as exc:
            refusals.append(" ".join(str(exc).split()))
            raise
        if not math.isfinite(v):
            raise ValueError(f"model {model.name!r} returned {v!r} at gamma_s = {gs:g} N/m")
        seen.append((gs, v))
        return v

    def below(v):  # True if gamma_s must grow to reach the target
        return (v < target) if increasing else (v > target)

    def fail():
        vals = [v for _, v in seen]
        gss = [g for g, _ in seen]
        edge = f"; the search reached the edge of the model's domain: {refusals[-1]}" if refusals else ""
        raise ValueError(f"model {model.name!r}: no gamma_s reproduces {quantity} = {fmt(target)} "
                         f"(gamma_s from {min(gss):.3g} to {max(gss):.3g} N/m gives {quantity} from "
                         f"{fmt(min(vals))} to {fmt(max(vals))}){edge}")

    x = guess
    try:
        v = value(x)
    except ValueError:
        # the guess lies outside the domain: walk both ways (up first: angle models fail at small gamma_s)
        for k in range(1, 61):
            found = False
            for cand in (guess * 2.0**k, guess * 0.5**k):
                try:
                    v = value(cand)
                except ValueError:
                    continue
                x, found = cand, True
                break
            if found:
                break
        else:
            raise ValueError(f"model {model.name!r} refuses every gamma_s tried ({guess * 0.5**60:.2g} to "
                             f"{guess * 2.0**60:.2g} N/m); at the first guess {guess:.3g} N/m: {refusals[0]}") from None
    if v == target:
        return x
    up = below(v)
    lo = hi = x
    for _ in range(200):
        nxt = x * 2.0 if up else x * 0.5
        try:
            w = value(nxt)
        except ValueError:
            # bisect (geometrically) for the domain edge between nxt (invalid) and x (valid)
            bad, good = nxt, x
            for _ in range(60):
                if abs(math.log(bad / good)) < 1e-12:
                    fail()
                mid = math.sqrt(bad * good)
                try:
                    wm = value(mid)
                except ValueError:
                    bad = mid
                    continue
                if below(wm) != up:
                    lo, hi = (good, mid) if up else (mid, good)
                    break
                good = mid
            else:
                fail()
            break
        if w == target:
            return nxt
        if below(w) != up:
            lo, hi = (x, nxt) if up else (nxt, x)
            break
        x = nxt
    else:
        fail()
    if lo == hi:
        fail()
    from scipy.optimize import brentq

    return brentq(lambda gs: value(gs) - target, lo, hi, xtol=1e-300, rtol=1e-14, maxiter=200)


def _template(gamma_l, stretch, contact_angle, scene):
    base = PAPER_SCENE if scene is None else scene
    gl = float(gamma_l)
    if not (math.isfinite(gl) and gl > 0.0):
        raise ValueError(f"gamma_l must be finite and > 0 to infer gamma_s, got {gamma_l!r}")
    return base.replace(gamma_l=gl, stretch=stretch, contact_angle=contact_angle, gamma_s=gl)


def surface_energy_from_angle(theta: float, gamma_l: float, stretch: float = 1.0, contact_angle: float = math.pi / 2,
                              model: str = "approx", scene: Scene | None = None, *, method: str = "auto",
                              options: dict | None = None) -> float:
    """The solid surface energy gamma_s (N/m) for which ``model`` predicts the opening angle ``theta``.

    Parameters
    ----------
    theta : float
        Measured opening angle of the ridge, rad, in (0, pi).
    gamma_l : float
        Liquid surface tension, N/m (> 0).
    stretch, contact_angle : float
        lam and alpha (rad) of the experiment; they override those of ``scene``.
    model : str
        A key of :data:`ANGLE_MODELS` ("approx", "linear", "neumann", and whatever has been registered).
    scene : Scene, optional
        Supplies the fields the model may need besides gamma_s, gamma_l, lam, alpha: mu, H, rho (the
        FEM's and the incremental angle depend on them; the closed forms do not).  Default PAPER_SCENE.
    method : {"auto", "closed", "root"}
        "auto": the closed-form inverse if the model has one, else the bracketed root find;
        "root": always the root find (used by the tests to check the closed forms).
    options : dict, optional
        Keyword arguments of every call of the model function (e.g. ``{"refinement": 1}`` for "fem").  A
        closed-form inverse takes none: with options the root find is used.

    Raises
    ------
    ValueError
        theta outside (0, pi), gamma_l <= 0, an invalid stretch or contact angle, or a theta the model
        cannot give for any gamma_s > 0 (the message names the model and the attainable range).
    """
    m = get_angle_model(model)
    theta = float(theta)
    if not (math.isfinite(theta) and 0.0 < theta < math.pi):
        raise ValueError(f"theta must be in (0, 180) deg, got {_deg(theta)} (theta = 180 deg is a flat surface: "
                         f"no gamma_s gives it for gamma_l > 0)")
    template = _template(gamma_l, stretch, contact_angle, scene)
    if method not in ("auto", "closed", "root"):
        raise ValueError(f"method must be 'auto', 'closed' or 'root', got {method!r}")
    inverse = m.closed_inverse()
    if method == "closed" and inverse is None:
        raise ValueError(f"model {model!r} has no closed-form inverse")
    if inverse is not None and method != "root" and not options:
        return float(inverse(theta, template))
    guess = _inverse_linear(theta, template)
    return invert_monotone(m, theta, template, increasing=True, guess=guess, options=options)


def surface_energy_from_height(height: float, gamma_l: float, stretch: float = 1.0,
                               contact_angle: float = math.pi / 2, model: str = "incremental",
                               scene: Scene | None = None, *, options: dict | None = None) -> float:
    """The gamma_s (N/m) for which a height model (:data:`HEIGHT_MODELS`) predicts the ridge height ``height`` (m).

    Same conventions as :func:`surface_energy_from_angle` (``scene`` supplies mu, H, rho; ``options`` go to
    every call of the model function, a closed-form inverse is then bypassed); the height is
    assumed to decrease with gamma_s (surface tension flattens the ridge).  Built in: ``"incremental"``
    (:func:`incremental_height`).
    """
    if model not in HEIGHT_MODELS:
        known = ", ".join(HEIGHT_MODELS) or "none registered yet"
        raise ValueError(f"unknown height model {model!r} (known: {known})")
    m = HEIGHT_MODELS[model]
    height = float(height)
    if not (math.isfinite(height) and height > 0.0):
        raise ValueError(f"height must be finite and > 0 m, got {height!r}")
    template = _template(gamma_l, stretch, contact_angle, scene)
    inverse = m.closed_inverse()
    if inverse is not None and not options:
        return float(inverse(height, template))
    return invert_monotone(m, height, template, increasing=False, guess=template.gamma_l, quantity="height",
                           fmt=lambda h: f"{h * 1e6:.6g} um", options=options)
