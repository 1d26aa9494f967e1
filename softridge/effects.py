"""Which physics a scene calls for: every effect's impact on theta or the ridge height, and the cheapest
model whose stated error fits a tolerance.

``assess(scene, quantity="theta" | "height", tolerance=None) -> Assessment``.  Each :class:`Effect` says
whether the chosen model includes it, why it matters or not, how large its impact is (in SI: m for the
height, rad for theta; ``None`` when unknown) and how that number was obtained (``basis``):

* ``"exact: ..."``          -- a theorem of the incremental theory (e.g. theta does not depend on H);
* ``"computed: ..."``       -- the difference of two calculations done here (the codes named);
* ``"bound: ..."``          -- an upper bound (e.g. a sum of |impacts|);
* ``"reported: ..."``       -- a number the paper reports, not verified here;
* ``"indicator: ..."``      -- a scale of the effect (e.g. the spread of the closed-form models), NOT a
  measured error;
* ``"not estimated: ..."``  -- nothing cheap is known; says what to run.

Effects (impacts on the ridge height zeta(rho) - zeta(inf); on theta at incremental order)
-----------------------------------------------------------------------------------------
``thickness``     finite H vs a half-space: incremental height(H) - height(inf) (``softridge.incremental``).
                  theta: exactly 0 at incremental order (theta = pi - gamma_l sin(alpha)/gamma_s for all H).
``curvature``     axisymmetric (finite rho) vs a straight contact line (plane strain): incremental
                  height(axisymmetric) - height(plane strain), see :func:`plane_strain_height`.  On a
                  half-space the plane-strain height is infinite (log far field), so the comparison is
                  not made.  theta: exactly 0 at incremental order (the slope jump is local).
``laplace_pressure``  2 gamma_l sin(alpha)/rho under the drop (always included, it is free): height with
                  minus height without it, :func:`tip_parts`.  theta: exactly 0 at incremental order (a
                  bounded load does not change the slope jump); its nonlinear trace is the kink force.
``tangential_force``  the ring's gamma_l cos(alpha) e_r part, neglected by eq. (solution) (and by the FEM's
                  default sliding tip, which withholds all horizontal contact-line forces): computed at
                  incremental order here (:func:`tangential_coupling`, :func:`tip_parts`).  Zero at
                  alpha = pi/2.  The classical claim "a tangential load does not move the surface of an
                  incompressible half-space vertically" (Cerruti, factor 1 - 2 nu) holds ONLY for the
                  unstretched half-space: with prestretch the half-space couples with
                  chi = (lam^3 - 1)/(lam^3 + 1), and a finite layer couples at every lam (thin film:
                  chi -> 3/(2 h k)).  For a straight contact line the response to a tangential line load,
                  zeta_t(x) = (tau/pi) Int_0^inf sin(kx) chi/(k (2 mu g + k gamma_s)) dk, is ODD in x: it
                  leaves the height zeta(0) - zeta(inf) unchanged and its slope is even, so there is no
                  slope jump (only a symmetric, log-singular tilt of the tip where chi_inf != 0).  Hence
                  theta: exactly 0 at incremental order; height: an O(1/rho) curvature effect on a finite
                  layer (checked: rho * impact -> const as rho -> inf).  On a half-space the odd response
                  keeps a step between the two far fields, +-chi_inf tau/(4 mu g_inf) (k -> 0 limit of the
                  integral), so there the impact tends to chi_inf gamma_l cos(alpha)/(4 mu g_inf) as
                  rho -> inf (checked).  The FEM applies it with tip="material" only.
``nonlinearity``  gamma_l/(2 gamma_s) not small, prestretch: computed with the fast nonlinear model
                  (:mod:`softridge.fast_nonlinear`, a table of FEM solves with a stated error from held-out
                  solves) inside its domain: its tip angle minus the linear one, its height minus the
                  incremental one; computed against the FEM when ``fem=True``.  Outside the fast model's
                  domain: theta: indicator = spread of the closed forms (linear, approx, Neumann); height: not
                  estimated (the paper reports < 5 % at lam = 1 up to gamma_l/(2 gamma_s) ~ 0.9).
``shuttleworth``  a surface energy that grows with the area stretch (``Scene.shuttleworth`` = k1,
                  ``softridge.surface_law``): theta: computed at incremental order, linear theta with the base
                  surface stress Upsilon0 = gamma0 (1 + k1 (2 lam^2 - 1)) minus with gamma0; height: computed,
                  incremental height with the surface law (Upsilon0 and the surface elasticity) minus without.
                  For k1 = 0 the impact is exactly 0 and ``why`` says what k1 = 0.5 would change.
``wet_dry``       gamma_SL (Young's value gamma_SV - gamma_l cos(alpha)) under the drop against gamma_SV outside:
                  theta: computed, linear theta with the two surface stresses minus with gamma_SV on both sides;
                  height: indicator, incremental height with the mean surface stress minus with gamma_SV (the
                  two-surface incremental problem is not diagonal in Hankel space: only the FEM solves it).
                  Exactly 0 at alpha = pi/2.

Model ladder (by cost): closed forms linear/neumann/approx/estimate (us) < incremental, incremental on a
half-space, incremental plane strain, the fast nonlinear model (ms) < FEM plane strain (s, if available) < FEM
axisymmetric (tens of s).  A model's stated error is the sum of the |impacts| of the effects it neglects plus
its own numerical error (a bound); unknown if any of those is unknown.  With the fast model as the reference
(no FEM run) the nonlinearity term is |fast - model| plus the fast model's stated error.  Without a tolerance
the assessment describes the default model: the fast nonlinear model inside its domain, else linear (theta)
and incremental (height).

The incremental tip integrals the effects need (ring-only, pressure-only, tangential parts) are in
:mod:`softridge.incremental`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from . import nonlinear_approx as na
from .scene import Scene
from .incremental import plane_strain_height, tangential_coupling_half_space, tip_parts

__all__ = [
    "Effect", "ModelEstimate", "Assessment", "assess", "EFFECT_NAMES", "MODEL_LADDER",
]

EFFECT_NAMES = ("thickness", "curvature", "laplace_pressure", "tangential_force", "nonlinearity", "shuttleworth",
                "wet_dry")


# ---- result types ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Effect:
    """One piece of physics and what neglecting it would cost for this scene.

    Attributes
    ----------
    name : str
        One of ``EFFECT_NAMES``.
    included : bool
        Whether the assessment's model includes it.
    why : str
        One or two sentences: what the effect is and why it matters (or not) here.
    impact : float or None
        Signed change of the quantity caused by the effect (quantity with it minus without), SI (m for
        the height, rad for theta); None when not estimated.
    unit : str
        "m" or "rad".
    basis : str
        How ``impact`` was obtained: starts with "exact:", "computed:", "bound:", "reported:",
        "indicator:" or "not estimated:".
    """

    name: str
    included: bool
    why: str
    impact: float | None
    unit: str
    basis: str


@dataclass(frozen=True)
class ModelEstimate:
    """A model of the quantity with its stated error.

    ``value`` (SI, None if the model has no answer here or is too slow to run by default), ``error`` (SI, a
    bound; None when unknown), ``basis`` (how the error was obtained), ``cost`` (typical time), ``neglects``
    (effect names), ``available`` (False if the code is not there), ``fits`` (error <= tolerance; None if
    no tolerance or unknown error), ``seconds`` (measured warm wall time of one evaluation on this machine,
    best of a few repeats; None if not run).
    """

    name: str
    description: str
    cost: str
    value: float | None
    error: float | None
    basis: str
    neglects: tuple
    available: bool = True
    fits: bool | None = None
    seconds: float | None = None


@dataclass(frozen=True)
class Assessment:
    """What a scene needs for one quantity.

    Attributes
    ----------
    scene : Scene
    quantity : {"theta", "height"}
    unit : str
        "rad" or "m".
    tolerance : float or None
        Absolute tolerance (SI) the recommendation was made for.
    tolerance_text : str or None
        The tolerance as given ("0.5deg", "1%").
    effects : tuple of Effect
    models : tuple of ModelEstimate
        The ladder, cheapest first.
    model : str
        The recommended model (cheapest whose stated error fits the tolerance); without a tolerance the
        default model (``linear`` for theta, ``incremental`` for the height).
    model_error : float or None
        That model's stated error (SI).
    model_error_basis : str
    notes : tuple of str
    """

    scene: Scene
    quantity: str
    unit: str
    tolerance: float | None
    tolerance_text: str | None
    effects: tuple
    models: tuple
    model: str
    model_error: float | None
    model_error_basis: str
    notes: tuple = field(default=())

    def effect(self, name: str) -> Effect:
        """The effect called ``name``."""
        for e in self.effects:
            if e.name == name:
                return e
        raise ValueError(f"unknown effect {name!r} (known: {', '.join(EFFECT_NAMES)})")

    def model_estimate(self, name: str) -> ModelEstimate:
        """The ladder entry called ``name``."""
        for m in self.models:
            if m.name == name:
                return m
        raise ValueError(f"unknown model {name!r} (known: {', '.join(m.name for m in self.models)})")


# ---- tolerances -----------------------------------------------------------------------------------------
def _read_tolerance(text: str) -> tuple[str, float]:
    """A tolerance string: '1%' -> ("relative", 0.01), '0.5deg' -> ("angle", rad), '0.1um' -> ("length", m)."""
    from .units import parse_quantity

    s = str(text).strip()
    value, kind = None, "relative"
    if s.endswith("%"):
        try:
            value = float(s[:-1]) / 100.0
        except ValueError:
            pass
    elif any(c.isalpha() for c in s):
        for kind in ("angle", "length"):
            try:
                value = parse_quantity(s, kind, "tolerance")
                break
            except ValueError:
                continue
    if value is None:
        raise ValueError(f"tolerance {text!r}: give a percentage (1%), an angle (0.5deg) or a length (0.1um)")
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"tolerance must be > 0, got {text!r}")
    return kind, value


# ---- the assessment -------------------------------------------------------------------------------------
MODEL_LADDER = {
    "theta": ("linear", "neumann", "approx", "nonlinear", "fem-plane", "fem-axi"),
    "height": ("estimate", "incremental-half-space", "incremental-plane", "incremental", "nonlinear", "fem-plane",
               "fem-axi"),
}

_DESCRIPTIONS = {
    "linear": ("pi - gamma_l sin(alpha)/gamma_s (= the incremental theta)", "~1 us"),
    "neumann": ("Neumann triangle pi - 2 arcsin(gamma_l/(2 gamma_s))", "~1 us"),
    "approx": ("Peach-Koehler estimate, eq. (opening angle)", "~1 us"),
    "estimate": ("closed form a gamma_l sin(alpha)/(mu g_inf), a = 0.25 (paper)", "~1 us"),
    "incremental-half-space": ("eq. (solution) with g_inf (H -> inf)", "~ms"),
    "incremental-plane": ("incremental, straight contact line (plane strain)", "~ms"),
    "incremental": ("eq. (solution), axisymmetric, finite H", "~ms"),
    "nonlinear": ("fast model of the full nonlinear problem (softridge.fast_nonlinear: a table of axisymmetric "
                  "FEM solves)", "~1 ms"),
    "fem-plane": ("nonlinear FEM, plane strain", "~5 s-5 min"),
    "fem-axi": ("nonlinear FEM, axisymmetric (the reference)", "~10-60 s"),
}

# which effects each model neglects
_NEGLECTS = {
    "linear": ("tangential_force", "nonlinearity"),
    "neumann": ("thickness", "curvature", "laplace_pressure", "tangential_force", "nonlinearity"),
    "approx": ("thickness", "curvature", "laplace_pressure", "tangential_force", "nonlinearity", "shuttleworth",
               "wet_dry"),
    "estimate": ("thickness", "curvature", "laplace_pressure", "tangential_force", "nonlinearity", "shuttleworth",
                 "wet_dry"),
    "incremental-half-space": ("thickness", "tangential_force", "nonlinearity", "wet_dry"),
    "incremental-plane": ("curvature", "tangential_force", "nonlinearity", "wet_dry"),
    "incremental": ("tangential_force", "nonlinearity", "wet_dry"),
    "nonlinear": ("tangential_force",),  # its table is of the FEM's default sliding tip
    "fem-plane": ("curvature",),
    "fem-axi": (),
}
_DEFAULT_MODEL = {"theta": "linear", "height": "incremental"}

_FEM_TANGENTIAL = ("the FEM applies the ring's tangential part to the material only with tip='material'; its "
                   "default sliding tip withholds it with the other horizontal contact-line forces (eq. BCTL2)")


def _fast(scene, quantity):
    """The fast nonlinear model's ``quantity`` ("theta" or "height"): (Prediction or None, value, stated error,
    why there is none, warm wall time of one prediction in s)."""
    try:
        from .fast_nonlinear import predict

        pred, seconds = _timed(predict, scene, reps=5)
    except (ValueError, OSError) as exc:  # OutOfDomain names the parameter and the range; OSError: no table
        return None, None, None, " ".join(str(exc).split()), None
    value, error = float(getattr(pred, quantity)), float(pred.error[quantity])
    if not (math.isfinite(value) and math.isfinite(error)):
        what = "tip angle" if quantity == "theta" else "height"
        return None, None, None, f"the fast nonlinear model states no finite {what} or error here", seconds
    return pred, value, error, None, seconds


def _fast_basis(error, fmt):
    return f"softridge.fast_nonlinear, stated error {fmt(error)} from held-out FEM solves and the FEM's own estimate"


def _neglects(name, fem_options):
    """Effects the model neglects; the FEMs neglect the tangential ring force unless tip='material'."""
    neg = _NEGLECTS[name]
    if name.startswith("fem") and (fem_options or {}).get("tip", "sliding") != "material":
        neg = neg + ("tangential_force",)
    return neg


def _fem_available(geometry: str) -> bool:
    try:
        import inspect

        from . import fem
    except Exception:
        return False
    if geometry == "axi":
        return hasattr(fem, "solve")
    params = inspect.signature(fem.solve).parameters
    fields = getattr(fem, "FemOptions", None)
    names = set(params) | set(getattr(fields, "__dataclass_fields__", {}) or {})
    return "geometry" in names


def _timed(fn, *args, reps=3, **kw):
    """(fn(*args, **kw), best wall time of ``reps`` calls in s)."""
    import time

    best, value = math.inf, None
    for _ in range(reps):
        t0 = time.perf_counter()
        value = fn(*args, **kw)
        best = min(best, time.perf_counter() - t0)
    return value, best


def _closed_theta(scene):
    out = {}
    for name, fn in (("linear", na.linear_angle), ("neumann", na.neumann_angle), ("approx", na.opening_angle)):
        try:
            value, out[name + "_s"] = _timed(fn, scene, reps=50)
            out[name] = float(value)
        except ValueError as exc:
            out[name] = None
            out[name + "_why"] = " ".join(str(exc).split())
    return out


def _fmt_len(m):
    return f"{m * 1e6:.4g} um"


def _fmt_deg(rad):
    return f"{math.degrees(rad):.4g} deg"


def assess(scene: Scene, quantity: str = "theta", tolerance=None, *, fem: bool = False,
           fem_options: dict | None = None) -> Assessment:
    """Which effects matter for ``quantity`` in ``scene`` and the cheapest model that fits ``tolerance``.

    Parameters
    ----------
    scene : Scene
    quantity : {"theta", "height"}
        The opening angle (rad) or the ridge height zeta(rho) - zeta(inf) (m).
    tolerance : float, str or None
        Absolute (SI: rad or m) as a float, or text: "1%" (relative to the quantity), "0.5deg", "0.1um".
        None: no recommendation; the assessment describes the default model (linear for theta,
        incremental for the height).
    fem : bool or FemResult
        True: also run the axisymmetric FEM (tens of seconds): the nonlinearity's impact is then computed
        (FEM minus incremental) instead of indicated, and the closed forms' errors are measured against it.
        A ``softridge.fem.solve`` result of this scene is used as is (run it once for both quantities).
    fem_options : dict, optional
        Keyword options for ``softridge.fem.solve`` (e.g. ``refinement``).

    Returns
    -------
    Assessment

    Raises
    ------
    ValueError
        Unknown quantity, a tolerance with the wrong kind of unit (a length for theta...), or <= 0.
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a softridge.Scene, got {type(scene).__name__}")
    if quantity not in MODEL_LADDER:
        raise ValueError(f"quantity must be 'theta' or 'height', got {quantity!r}")
    tol_kind, tol_value, tol_text = None, None, None
    if tolerance is not None:
        if isinstance(tolerance, str):
            tol_text = tolerance
            tol_kind, tol_value = _read_tolerance(tolerance)
            wanted = "angle" if quantity == "theta" else "length"
            if tol_kind not in ("relative", wanted):
                raise ValueError(f"tolerance {tolerance!r} is {'an angle' if tol_kind == 'angle' else 'a length'}"
                                 f", but the quantity {quantity} needs {'an angle' if wanted == 'angle' else 'a length'}"
                                 f" or a percentage")
        else:
            tol_value = float(tolerance)
            tol_kind = "absolute"
            tol_text = repr(tol_value)
            if not (math.isfinite(tol_value) and tol_value > 0.0):
                raise ValueError(f"tolerance must be > 0, got {tolerance!r}")
    if quantity == "theta":
        return _assess_theta(scene, tol_kind, tol_value, tol_text, fem, fem_options or {})
    return _assess_height(scene, tol_kind, tol_value, tol_text, fem, fem_options or {})


def _run_fem(scene, fem_options, notes):
    """softridge.fem.solve, or None (with a note) if it does not converge: the effects then stay indicated."""
    from . import fem as _fem

    try:
        return _fem.solve(scene, **fem_options)
    except (RuntimeError, ArithmeticError) as exc:  # FemConvergenceError and kin: report, do not guess
        notes.append("the FEM did not converge (" + " ".join(str(exc).split())[:300] + "); its impacts are "
                     "not used")
        return None


def _fem_reference(scene, fem, fem_options, notes):
    """(FEM result or None, wall time or None): run it if ``fem is True``, reuse it if a result is given."""
    if fem is False or fem is None:
        return None, None
    if fem is True:
        result, seconds = _timed(_run_fem, scene, fem_options, notes, reps=1)
        return result, (seconds if result is not None else None)
    if not (hasattr(fem, "theta") and hasattr(fem, "height")):
        raise ValueError("fem must be True, False or a softridge.fem result (with .theta and .height)")
    if getattr(fem, "scene", scene) != scene:
        raise ValueError("fem: the given FEM result belongs to another scene")
    return fem, (getattr(fem, "timings", None) or {}).get("total")


def _shuttleworth_theta(scene):
    """(why, impact, basis) of the Shuttleworth effect on theta (module docstring)."""
    from .surface_law import base_surface_stress, law_of

    law = law_of(scene)
    if law.constant:
        hyp = scene.replace(shuttleworth=0.5)
        try:
            d_lin = na.linear_angle(hyp) - na.linear_angle(scene)
            d_neu = na.neumann_angle(hyp) - na.neumann_angle(scene)
            what = (f"; with k1 = 0.5 the linear theta would change by {_fmt_deg(d_lin)} and Neumann's by "
                    f"{_fmt_deg(d_neu)} (Upsilon0 = {1e3 * base_surface_stress(hyp):.4g} mN/m)")
        except ValueError:
            what = ""
        return ("k1 = 0: a constant surface energy per current area (the paper's assumption), surface stress = "
                "surface energy" + what, 0.0, "exact: k1 = 0 (Scene.shuttleworth)")
    ups0 = base_surface_stress(scene)
    try:
        impact = na.linear_angle(scene) - na.linear_angle(scene.replace(shuttleworth=0.0))
        basis = ("computed: linear theta with the surface stresses Upsilon(lam^2) minus with gamma0 "
                 "(softridge.nonlinear_approx.linear_angle); the FEM resolves the stretch at the tip")
    except ValueError as exc:
        impact, basis = None, "not estimated: " + " ".join(str(exc).split())
    return (f"surface law {law!r}: base surface stress Upsilon0 = {1e3 * ups0:.4g} mN/m against gamma0 = "
            f"{1e3 * scene.gamma_s:.4g} mN/m; the paper's approximate formula ignores it", impact, basis)


def _shuttleworth_height(scene):
    from .incremental import ridge_height
    from .surface_law import law_of

    if law_of(scene).constant:
        return ("k1 = 0: a constant surface energy per current area (the paper's assumption)", 0.0,
                "exact: k1 = 0 (Scene.shuttleworth)")
    try:
        with_law = ridge_height(scene)
        without = ridge_height(scene.replace(shuttleworth=0.0))
    except RuntimeError as exc:
        return ("surface law of the scene", None, "not estimated: " + " ".join(str(exc).split()))
    return (f"surface law {law_of(scene)!r}: the surface stress Upsilon0 in the normal balance and the surface "
            f"elasticity through the layer's coupling", with_law - without,
            f"computed: incremental height with the surface law minus with gamma0 = {_fmt_len(with_law)} - "
            f"{_fmt_len(without)} (softridge.incremental.ridge_height, softridge.surface_law)")


def _wet_dry_theta(scene):
    if scene.gamma_sl == scene.gamma_s:
        return ("gamma_SL = gamma_SV (alpha = pi/2 with Young's law): one solid surface energy", 0.0,
                "exact: gamma_SL = gamma_SV")
    from .surface_law import base_surface_stress

    why = (f"gamma_SL = {1e3 * scene.gamma_sl:.4g} mN/m under the drop (Young's law) against gamma_SV = "
           f"{1e3 * scene.gamma_s:.4g} mN/m outside: Neumann's triangle has three sides; the incremental profile "
           f"keeps gamma_SV on both sides (the two-surface problem is not diagonal in Hankel space: only the FEM "
           f"solves it)")
    try:
        one = math.pi - _normal_load(scene) / base_surface_stress(scene)
        impact = na.linear_angle(scene) - one
        basis = ("computed: linear theta with the two surface stresses minus with gamma_SV on both sides "
                 "(softridge.nonlinear_approx.linear_angle)")
    except ValueError as exc:
        impact, basis = None, "not estimated: " + " ".join(str(exc).split())
    return why, impact, basis


def _wet_dry_height(scene, h_full):
    if scene.gamma_sl == scene.gamma_s:
        return ("gamma_SL = gamma_SV (alpha = pi/2 with Young's law)", 0.0, "exact: gamma_SL = gamma_SV")
    from .incremental import ridge_height

    mean = 0.5 * (scene.gamma_s + scene.gamma_sl)
    try:
        h_mean = ridge_height(scene.replace(gamma_s=mean, gamma_sl=None, contact_angle=math.pi / 2,
                                            gamma_l=scene.gamma_l * math.sin(scene.contact_angle)))
    except (RuntimeError, ValueError) as exc:
        return ("two solid surfaces", None, "not estimated: " + " ".join(str(exc).split()))
    return (f"gamma_SL = {1e3 * scene.gamma_sl:.4g} mN/m under the drop against gamma_SV = {1e3 * scene.gamma_s:.4g} "
            f"mN/m outside; the incremental height keeps gamma_SV on both sides (only the FEM resolves the two)",
            h_mean - h_full,
            "indicator: incremental height with the mean gamma (gamma_SL + gamma_SV)/2 minus with gamma_SV; "
            "the two-surface incremental problem is not diagonal in Hankel space (run the FEM)")


def _normal_load(scene):
    return scene.gamma_l * math.sin(scene.contact_angle)


def _pick(models, tol_abs, default, neglect_costs=None):
    """The cheapest available model whose stated error fits; returns (name, notes, fitted models).

    ``neglect_costs``: {FEM model: bound of the impacts of what it neglects (None if unknown)}, used when no
    stated error fits (the FEMs' discretisation errors are not estimated here)."""
    fitted = []
    choice = None
    for m in models:
        fits = None
        if tol_abs is not None and m.error is not None:
            fits = m.error <= tol_abs
        fitted.append(ModelEstimate(**{**m.__dict__, "fits": fits}))
    notes = []
    if tol_abs is None:
        return default, notes, tuple(fitted)
    for m in fitted:
        if m.available and m.fits:
            choice = m.name
            if "indicator" in m.basis or "reported" in m.basis:
                notes.append(f"{m.name} is recommended on an indicator or a reported number (see its basis), not on a "
                             f"measured error: run with --fem to measure it")
            break
    if choice is None:
        # no stated error fits: the cheapest FEM whose neglected physics is known to fit (the plane-strain
        # FEM when the incremental curvature impact is below the tolerance), else the reference
        avail = [m for m in fitted if m.available]
        choice = avail[-1].name if avail else default
        why = "the most complete model"
        for m in avail:
            cost = (neglect_costs or {}).get(m.name)
            if m.name.startswith("fem") and cost is not None and cost <= tol_abs:
                choice, why = m.name, "the cheapest FEM whose neglected effects fit"
                break
        else:
            cost = (neglect_costs or {}).get(choice)
            if cost is not None and cost > tol_abs:
                why += f" (even it neglects effects worth {cost:.3g} in SI units, above the tolerance)"
        notes.append(f"no model's stated error is known to fit the tolerance; recommending {choice}, {why}; its "
                     f"discretisation error is not estimated here: check mesh convergence")
    return choice, notes, tuple(fitted)


def _assess_theta(scene, tol_kind, tol_value, tol_text, run_fem, fem_options):
    cf = _closed_theta(scene)
    theta_lin = cf["linear"]
    notes = []
    fem_result, fem_seconds = _fem_reference(scene, run_fem, fem_options, notes)
    fast, fast_theta, fast_err, fast_why, fast_seconds = _fast(scene, "theta")
    # tolerance in rad
    scale = fem_result.theta if fem_result is not None else fast_theta if fast is not None else theta_lin
    tol_abs = None
    if tol_kind is not None:
        if tol_kind == "relative" and scale is None:
            raise ValueError("tolerance: a relative tolerance needs a theta value and the linear theory has none "
                             "here (gamma_l sin(alpha)/gamma_s >= pi); give an angle, e.g. 0.5deg")
        tol_abs = tol_value * abs(scale) if tol_kind == "relative" else tol_value

    # nonlinearity: spread of the closed forms (indicator) or FEM - linear (computed)
    # the spread means something only with the Neumann triangle (at lam = 1 approx == linear)
    vals = [v for k, v in cf.items() if k in ("linear", "neumann", "approx") and v is not None]
    spread = max(vals) - min(vals) if cf["neumann"] is not None and len(vals) >= 2 else None
    ratio = scene.gamma_l / (2 * scene.gamma_s)
    if fem_result is not None:
        nl_impact = fem_result.theta - theta_lin if theta_lin is not None else None
        nl_basis = (f"computed: FEM theta (tip, softridge.fem.solve {fem_options or 'defaults'}) minus the linear "
                    f"theta; the FEM's discretisation error is not included")
    elif fast is not None and theta_lin is not None:
        nl_impact = fast_theta - theta_lin
        nl_basis = (f"computed: fast nonlinear tip angle {_fmt_deg(fast_theta)} minus the linear (= incremental) "
                    f"{_fmt_deg(theta_lin)} ({_fast_basis(fast_err, _fmt_deg)})")
    else:
        if fast_why is not None:
            notes.append(f"the fast nonlinear model does not cover this scene ({fast_why}): the nonlinearity is "
                         f"indicated only; the FEM computes it (softridge explain --fem, softridge fem)")
        nl_impact = spread
        if spread is None:
            nl_basis = ("not estimated: no Neumann triangle (gamma_l > 2 gamma_s) or no linear angle, so the "
                        "closed forms give no spread; far from the linear regime: run with --fem")
        else:
            nl_basis = ("indicator: spread max - min of the closed forms (linear, approx, Neumann) = "
                        + _fmt_deg(spread) + "; not a measured error, the FEM is the reference (run with --fem)")
    z = "exact: 0 at incremental order"
    effects_raw = {
        "thickness": ("theta = pi - gamma_l sin(alpha)/gamma_s for every H at incremental order; H enters only "
                      "through the nonlinear terms (part of 'nonlinearity')", 0.0,
                      z + " (eq. solution: the slope jump at the tip is gamma_l sin(alpha)/gamma_s whatever g)"),
        "curvature": ("the slope jump is local, so rho does not change theta at incremental order", 0.0,
                      z + " (plane strain and axisymmetry have the same slope jump)"),
        "laplace_pressure": ("a bounded distributed load does not change the slope jump; nonlinearly it makes "
                             "the ridge slightly asymmetric (the kink force, reported by the FEM)", 0.0,
                             z + " (only the line force makes the corner)"),
        "tangential_force": ("alpha = pi/2: the ring force is vertical" if abs(math.cos(scene.contact_angle)) < 1e-15
                             else f"gamma_l cos(alpha) = {scene.gamma_l * math.cos(scene.contact_angle) * 1e3:.4g} mN/m "
                             f"radially; at incremental order it tilts the tip (a symmetric log-singular slope when "
                             f"the half-space coupling (lam^3-1)/(lam^3+1) = "
                             f"{tangential_coupling_half_space(scene.stretch):.3g} is nonzero) but adds no slope jump; "
                             f"{_FEM_TANGENTIAL}", 0.0,
                             "exact: 0 at alpha = pi/2" if abs(math.cos(scene.contact_angle)) < 1e-15 else
                             z + " (its vertical response has no delta part at the tip: no slope jump); the "
                             "nonlinear effect is not estimated (run the FEM)"),
        "nonlinearity": (f"gamma_l/(2 gamma_s) = {ratio:.3g} and lam = {scene.stretch:.4g}: the linear theta is first "
                         f"order in gamma_l/gamma_s and blind to lam; the paper reports the linear theta within ~5 % "
                         f"of the nonlinear one at lam = 1 up to gamma_l/(2 gamma_s) ~ 0.9, and theta growing with lam",
                         nl_impact, nl_basis),
        "shuttleworth": _shuttleworth_theta(scene),
        "wet_dry": _wet_dry_theta(scene),
    }
    for name in ("linear", "neumann", "approx"):
        if cf[name] is None:
            notes.append(f"{name}: {cf[name + '_why']}")

    models = []
    for name in MODEL_LADDER["theta"]:
        desc, cost = _DESCRIPTIONS[name]
        neg = _neglects(name, fem_options)
        if name in ("linear", "neumann", "approx"):
            value = cf[name]
            if value is None:
                err, basis = None, "no value"
            elif fem_result is not None:
                err = abs(fem_result.theta - value)
                basis = "computed: |theta_FEM - theta| (FEM at the tip; its own discretisation error not included)"
            elif fast is not None:
                err = abs(fast_theta - value) + fast_err
                basis = (f"bound: |theta_fast - theta| + the fast model's stated error "
                         f"({_fast_basis(fast_err, _fmt_deg)}), at the tip")
            else:
                others = [v for k, v in cf.items() if k in ("linear", "neumann", "approx") and v is not None]
                err = max(abs(value - v) for v in others) if spread is not None else None
                basis = ("indicator: largest distance to the other closed forms (linear, approx, Neumann); the "
                         "nonlinear theta is not computed (use --fem)") if err is not None else \
                    "not estimated: no Neumann triangle to compare with (gamma_l > 2 gamma_s); use --fem"
            models.append(ModelEstimate(name, desc, cost, value, err, basis, neg, seconds=cf.get(name + "_s")))
        elif name == "nonlinear":
            if fast is None:
                models.append(ModelEstimate(name, desc, cost, None, None, f"not estimated: the fast model has no "
                                            f"answer here ({fast_why}); use the FEM", neg, available=False))
            else:
                own = [effects_raw[n][1] for n in neg]
                err = None if any(t is None for t in own) else fast_err + sum(abs(t) for t in own)
                models.append(ModelEstimate(name, desc, cost, fast_theta, err,
                                            "bound: " + _fast_basis(fast_err, _fmt_deg) +
                                            (" + the |impacts| of " + ", ".join(neg) if neg else ""), neg,
                                            seconds=fast_seconds))
        elif name == "fem-plane":
            avail = _fem_available("plane")
            models.append(ModelEstimate(name, desc, cost, None, None,
                                        "not estimated: neglects the drop curvature beyond incremental order (0 at "
                                        "incremental order); discretisation error from a refinement study", neg,
                                        available=avail))
        else:
            value = fem_result.theta if fem_result is not None else None
            models.append(ModelEstimate(name, desc, cost, value, None,
                                        "not estimated: discretisation error; check convergence under refinement "
                                        "(benchmarks/fem_accuracy_vs_time.py)", neg,
                                        available=_fem_available("axi"), seconds=fem_seconds))
    choice, pick_notes, models = _pick(models, tol_abs, "nonlinear" if fast is not None else _DEFAULT_MODEL["theta"],
                                       {"fem-axi": 0.0, "fem-plane": None})  # theta: nonlinear curvature unknown
    notes += pick_notes
    if fast is not None:
        try:
            seen = fast.angle_at(1e-6)
            notes.append(f"seen at 1 um from the tip the fast nonlinear angle is {_fmt_deg(seen)} (+- "
                         f"{_fmt_deg(fast.angle_error(1e-6))}) against {_fmt_deg(fast_theta)} at the tip: the angle "
                         f"depends on the observation scale (softridge theta --at)")
        except ValueError:
            pass
    notes.append("the incremental profile gives the same theta as 'linear' (pi - gamma_l sin(alpha)/gamma_s); it is "
                 "not listed separately")
    notes.append("angles: linear/approx/Neumann are tip angles of their theories; the FEM's is the tip angle "
                 "(its angle_at(delta) gives the angle seen at an observation scale delta)")
    chosen = next(m for m in models if m.name == choice)
    neglected = set(_neglects(choice, fem_options))
    effects = tuple(Effect(n, n not in neglected, *effects_raw[n][:1],
                           effects_raw[n][1], "rad", effects_raw[n][2]) for n in EFFECT_NAMES)
    return Assessment(scene, "theta", "rad", tol_abs, tol_text, effects, models, choice, chosen.error,
                      chosen.basis, tuple(notes))


def _incremental_height(scene, half_space, parts=None):
    """(height, source): softridge.incremental.ridge_height, or this module's quadrature if it refuses."""
    from .incremental import ridge_height

    try:
        return ridge_height(scene, rtol=1e-9, half_space=half_space), "softridge.incremental.ridge_height"
    except RuntimeError:
        if parts is None:
            parts = tip_parts(scene, half_space=half_space)
        return parts["ring"] + parts["pressure"], "softridge.incremental.tip_parts (ridge_height refused the scene)"


def _assess_height(scene, tol_kind, tol_value, tol_text, run_fem, fem_options):
    notes = []
    parts = tip_parts(scene)
    h_full, src_full = _incremental_height(scene, False, parts)
    h_half, src_half = _incremental_height(scene, True)
    if src_full != src_half or "refused" in src_full:
        notes.append(f"incremental heights from {src_full} (finite H) and {src_half} (half-space)")
    fem_result, fem_seconds = _fem_reference(scene, run_fem, fem_options, notes)
    fast, fast_h, fast_err, fast_why, fast_seconds = _fast(scene, "height")
    scale = fem_result.height if fem_result is not None else fast_h if fast is not None else h_full
    tol_abs = None
    if tol_kind is not None:
        tol_abs = tol_value * abs(scale) if tol_kind == "relative" else tol_value

    half = scene.half_space
    try:
        h_plane = None if half else plane_strain_height(scene)
    except ValueError:
        h_plane = None
    ratio = scene.gamma_l / (2 * scene.gamma_s)
    # warm wall times of the cheap models (the heights above also loaded the Numba caches)
    times = {"estimate": _timed(na.ridge_height_estimate, scene, reps=50)[1],
             "incremental": _timed(_incremental_height, scene, False, reps=1)[1],
             "incremental-half-space": _timed(_incremental_height, scene, True, reps=1)[1],
             "fem-axi": fem_seconds, "nonlinear": fast_seconds}
    if not half:
        times["incremental-plane"] = _timed(plane_strain_height, scene, reps=3)[1]

    eff = {}
    if half:
        eff["thickness"] = ("the scene is a half-space (H = inf)", 0.0, "exact: no finite thickness to neglect")
    else:
        eff["thickness"] = (f"h = H/lam^2 = {_fmt_len(scene.prestretched_thickness)} against l_s = "
                            f"{_fmt_len(scene.elastocapillary_length)} and rho = {_fmt_len(scene.drop_radius)}: "
                            f"the rigid base stiffens the long waves", h_full - h_half,
                            f"computed: incremental height(H) - height(inf) = {_fmt_len(h_full)} - {_fmt_len(h_half)} "
                            f"({src_full}, error ~1e-9 relative)")
    if h_plane is not None:
        eff["curvature"] = ("a contact line of radius rho against a straight one (plane strain, same layer and "
                            "loads)", h_full - h_plane,
                            f"computed: incremental height(axisymmetric) - height(plane strain) = {_fmt_len(h_full)} - "
                            f"{_fmt_len(h_plane)} (softridge.incremental.plane_strain_height)")
    else:
        eff["curvature"] = ("on a half-space the drop radius is the outer scale of the ridge (height ~ ln(rho/l_s)): "
                            "a straight contact line has no finite height", None,
                            "not estimated: the plane-strain height diverges on a half-space; the axisymmetric "
                            "incremental model includes the curvature")
    eff["laplace_pressure"] = (f"2 gamma_l sin(alpha)/rho = {2 * scene.gamma_l * math.sin(scene.contact_angle) / scene.drop_radius:.4g} Pa "
                               f"under the drop (always included: free); its nonlinear trace is the kink force",
                               h_full - parts["ring"],
                               f"computed: incremental height with minus without the pressure = {_fmt_len(h_full)} - "
                               f"{_fmt_len(parts['ring'])} (ring only, softridge.incremental.tip_parts)")
    cos_a = math.cos(scene.contact_angle)
    chi_inf = tangential_coupling_half_space(scene.stretch)
    if abs(cos_a) < 1e-15:
        eff["tangential_force"] = ("alpha = pi/2: the ring force is vertical", 0.0, "exact: gamma_l cos(alpha) = 0")
    else:
        eff["tangential_force"] = (f"gamma_l cos(alpha) = {scene.gamma_l * cos_a * 1e3:.4g} mN/m radially, left out by "
                                   f"eq. (solution); it moves the surface vertically through the layer's coupling "
                                   f"(half-space: (lam^3-1)/(lam^3+1) = {chi_inf:.3g}, zero only at lam = 1; a finite "
                                   f"layer couples at every lam); for a straight contact line its response is odd "
                                   f"about the tip, so on a layer it changes the height only at O(1/rho); "
                                   f"{_FEM_TANGENTIAL}", parts["tangential"],
                                   "computed: incremental height of the tangential ring load alone "
                                   "(softridge.incremental.tip_parts, coupling chi derived from the incremental equations)")
    if fem_result is not None:
        eff["nonlinearity"] = (f"gamma_l/(2 gamma_s) = {ratio:.3g}, lam = {scene.stretch:.4g}",
                               fem_result.height - h_full,
                               f"computed: FEM height minus the incremental height (softridge.fem.solve "
                               f"{fem_options or 'defaults'}; its discretisation error not included)")
    elif fast is not None:
        eff["nonlinearity"] = (f"gamma_l/(2 gamma_s) = {ratio:.3g}, lam = {scene.stretch:.4g}: the nonlinear ridge "
                               f"differs from the incremental one most with prestretch", fast_h - h_full,
                               f"computed: fast nonlinear height {_fmt_len(fast_h)} minus the incremental "
                               f"{_fmt_len(h_full)} ({_fast_basis(fast_err, _fmt_len)})")
    elif scene.stretch == 1.0 and ratio <= 0.9:
        eff["nonlinearity"] = (f"gamma_l/(2 gamma_s) = {ratio:.3g} at lam = 1",
                               0.05 * h_full,
                               "reported: the paper finds the incremental height within ~5 % of the nonlinear one at "
                               "lam = 1 up to gamma_l/(2 gamma_s) ~ 0.9 (a bound taken from the paper, not verified "
                               "here; run with --fem to compute it)")
    else:
        eff["nonlinearity"] = (f"gamma_l/(2 gamma_s) = {ratio:.3g}, lam = {scene.stretch:.4g}: the incremental height "
                               f"is first order in the load; with prestretch the paper finds the nonlinear ridge "
                               f"markedly lower (Fig. 2C-D)", None,
                               "not estimated: run with --fem (softridge.fem.solve) to compute FEM - incremental")
    eff["shuttleworth"] = _shuttleworth_height(scene)
    eff["wet_dry"] = _wet_dry_height(scene, h_full)

    if fast is None and fem_result is None:
        notes.append(f"the fast nonlinear model does not cover this scene ({fast_why}); the FEM computes the "
                     f"nonlinearity (softridge explain --fem, softridge fem)")
    nl_from_fast = fem_result is None and fast is not None

    def impact(name):
        return eff[name][1]

    def term(name):  # a neglected effect's contribution to a stated error (bound)
        t = impact(name)
        if t is not None and name == "nonlinearity" and nl_from_fast:
            return abs(t) + fast_err  # the fast model is the reference: its own error counts too
        return t

    models = []
    for name in MODEL_LADDER["height"]:
        desc, cost = _DESCRIPTIONS[name]
        neg = _neglects(name, fem_options)
        available = True
        if name == "estimate":
            value = na.ridge_height_estimate(scene)
            own = abs(value - h_full)
            terms = [own] + [term(n) for n in ("tangential_force", "nonlinearity")]
            basis0 = f"computed: |estimate - incremental| = {_fmt_len(own)}"
        elif name == "incremental-half-space":
            value = h_half
            terms = [term(n) for n in neg]
            basis0 = "bound: sum of |impacts| of " + ", ".join(neg)
        elif name == "incremental-plane":
            value = h_plane
            terms = [term(n) for n in neg] if h_plane is not None else [None]
            basis0 = "bound: sum of |impacts| of " + ", ".join(neg)
        elif name == "incremental":
            value = h_full
            terms = [term(n) for n in neg] + [1e-9 * abs(h_full)]
            basis0 = "bound: quadrature (1e-9) + sum of |impacts| of " + ", ".join(neg)
        elif name == "nonlinear":
            available = fast is not None
            value = fast_h
            terms = [fast_err] + [term(n) for n in neg] if available else [None]
            basis0 = ("bound: " + _fast_basis(fast_err, _fmt_len) + " + the |impacts| of " + ", ".join(neg)) \
                if available else f"not estimated: the fast model has no answer here ({fast_why}); use the FEM"
        elif name == "fem-plane":
            value, terms = None, [None]
            available = _fem_available("plane")
            basis0 = "not estimated: discretisation error; the curvature impact at incremental order is " + \
                     (_fmt_len(impact("curvature")) if impact("curvature") is not None else "not known")
        else:
            value, terms = (fem_result.height if fem_result is not None else None), [None]
            available = _fem_available("axi") and not half
            basis0 = "not estimated: discretisation error; check convergence (benchmarks/fem_accuracy_vs_time.py)"
        if value is None and name == "nonlinear":
            err, basis = None, basis0
        elif value is None and name not in ("fem-plane", "fem-axi"):
            err, basis = None, "no value for this scene"
        elif any(t is None for t in terms):
            unknown = [n for n in neg if impact(n) is None]
            err = None
            basis = basis0 if name.startswith("fem") else \
                f"not estimated: the impact of {', '.join(unknown) or 'the model'} is unknown (run with --fem)"
        else:
            err = float(sum(abs(t) for t in terms))
            basis = basis0
            if eff["nonlinearity"][2].startswith("reported") and "nonlinearity" in neg:
                basis += " (the nonlinearity term is the paper's reported 5 %)"
            elif nl_from_fast and "nonlinearity" in neg:
                basis += " (the nonlinearity term: |fast nonlinear - incremental| + the fast model's stated error)"
        models.append(ModelEstimate(name, desc, cost, value, err, basis, neg, available=available,
                                    seconds=times.get(name)))
    def neglect_cost(name):
        terms = [impact(n) for n in _neglects(name, fem_options) if n != "nonlinearity"]
        return None if any(t is None for t in terms) else float(sum(abs(t) for t in terms))

    choice, pick_notes, models = _pick(models, tol_abs, "nonlinear" if fast is not None else _DEFAULT_MODEL["height"],
                                       {n: neglect_cost(n) for n in ("fem-plane", "fem-axi")})
    notes += pick_notes
    notes.append("height = zeta(rho) - zeta(inf) in the prestretched coordinates (zeta(inf) = 0 for these loads)")
    chosen = next(m for m in models if m.name == choice)
    neglected = set(_neglects(choice, fem_options))
    effects = tuple(Effect(n, n not in neglected, eff[n][0], eff[n][1], "m", eff[n][2])
                    for n in EFFECT_NAMES)
    return Assessment(scene, "height", "m", tol_abs, tol_text, effects, models, choice, chosen.error, chosen.basis,
                      tuple(notes))
