"""``softridge invert``: the solid surface energy gamma_s that reproduces a measured angle or ridge height.

``--theta``: every angle model of :data:`softridge.inverse.ANGLE_MODELS`
(:func:`softridge.inverse.surface_energy_from_angle`); ``--height``: the incremental ridge height of
eq. (solution), or with ``--model nonlinear`` the fast nonlinear one
(:func:`softridge.inverse.surface_energy_from_height`, :data:`softridge.inverse.HEIGHT_MODELS`).  ``--model nonlinear`` inverts the fast
nonlinear model (:mod:`softridge.fast_nonlinear`): the tip angle, or with ``--at 1um`` the angle seen at that
distance from the tip; its column ``nonlinear_error`` is the gamma_s interval that the model's stated angle
error maps to.  Where the root search leaves the model's domain the refusal names the parameter.
"""

import contextlib
import functools
import math
from typing import Annotated, List, Optional

import typer

from ..inverse import ANGLE_MODELS, HEIGHT_MODELS, surface_energy_from_angle, surface_energy_from_height
from ._nonlinear import short
from ._support import (
    precompute_slow,
    CsvOpt, FemRefinementOpt, JsonOpt, OutputColumn, QuietOpt, Report, build_scene, cli_errors, emit, length_label,
    model_names, model_option, model_table, output_format, parse_models, parse_positive_int, read_quantity,
    scene_options,
    stretches_or_default,
)

__all__ = ["invert_command", "invert_height", "nonlinear_gamma_s_error", "VARIADIC", "SUMMARY"]

VARIADIC = ("--stretch", "--model")
SUMMARY = "Solid surface energy gamma_s that reproduces a measured angle or ridge height."
_UNKNOWN = {"gamma_s": "the unknown: see results (mN/m)"}
_ROOT_FIND = {"fem": "fem (a root find over gamma_s: ~10-20 FEM solves)"}
NONLINEAR = "nonlinear"


ModelOpt = model_option(ANGLE_MODELS)


@scene_options(exclude=("gamma_s",))
@cli_errors
def invert_command(
    scene_flags: dict,
    theta: Annotated[Optional[str], typer.Option(
        "--theta", metavar="ANGLE", help="Measured opening angle, e.g. 91.2deg (a bare number is in rad).")] = None,
    height: Annotated[Optional[str], typer.Option(
        "--height", metavar="LENGTH", help="Instead of --theta: the measured ridge height zeta(rho), e.g. 3.2um "
                                           "(incremental profile of eq. (solution), or --model nonlinear; uses mu, "
                                           "H and rho).")] = None,
    stretch: Annotated[Optional[List[str]], typer.Option(
        "--stretch", metavar="LAM... | START:STOP:N",
        help="Equibiaxial prestretch(es): a list '1 1.1 1.2' and/or ranges start:stop:n (n points, both ends).  "
             "[default: the scene file's stretch, else 1]")] = None,
    model: ModelOpt = None,
    at: Annotated[Optional[str], typer.Option(
        "--at", metavar="LENGTH", help="With --model nonlinear: the distance from the tip at which --theta was "
                                       "measured, e.g. 1um (chords to the surface points at that distance).  "
                                       "[default: the tip angle]")] = None,
    fem_refinement: FemRefinementOpt = None,
    json: JsonOpt = False,
    csv: CsvOpt = False,
    quiet: QuietOpt = False,
):
    """The solid surface energy gamma_s [mN/m] that each model needs to reproduce a measured angle or height.

    Without --stretch: the scene file's stretch if it sets one, else 1.  mu, H and rho matter only for
    models that use them (fem, nonlinear, and the heights of --height: incremental, or --model nonlinear).  A gamma_s with
    gamma_l/(2 gamma_s) > 0.9 is flagged in the notes (beyond the range where the incremental theory is
    validated; above 1 there is no Neumann triangle).  --model nonlinear: the fast nonlinear model (tip angle,
    or the angle at --at), milliseconds per inversion, with the gamma_s interval of its stated error.
    """
    fmt = output_format(json, csv)
    if (theta is None) == (height is None):
        raise ValueError("give exactly one of --theta (opening angle) and --height (ridge height)")
    refinement = parse_positive_int(fem_refinement, "--fem-refinement")
    if height is not None:
        height_model = "incremental"
        if model:
            names = parse_models(model, list(ANGLE_MODELS))
            if len(names) != 1 or names[0] not in HEIGHT_MODELS:
                raise ValueError(f"--model with --height: one of {', '.join(HEIGHT_MODELS)}, got {', '.join(names)}")
            height_model = names[0]
        if refinement is not None:
            raise ValueError("--fem-refinement applies to --theta with --model fem only")
        if at is not None:
            raise ValueError("--at applies to --theta with --model nonlinear only")
        scene = build_scene(**scene_flags)
        invert_height(height, scene, stretches_or_default(stretch, scene_flags["scene_file"], scene, ("1",)), fmt, quiet,
                      model=height_model)
        return
    theta_rad = read_quantity(theta, "angle", "--theta")
    if not (math.isfinite(theta_rad) and 0.0 < theta_rad < math.pi):
        raise ValueError(f"--theta must be in (0, 180) deg, got {theta!r}")
    scene = build_scene(**scene_flags)
    if not scene.gamma_l > 0.0:
        raise ValueError("--gamma-l must be > 0 to infer gamma_s from an angle")
    lams = stretches_or_default(stretch, scene_flags["scene_file"], scene, ("1",))
    names, explicit = model_names(model, ANGLE_MODELS)
    options = {"fem": {"refinement": refinement}} if refinement is not None else {}
    if options and "fem" not in names:
        raise ValueError("--fem-refinement applies to the model fem only (add --model fem)")
    delta = None
    if at is not None:
        if NONLINEAR not in names:
            raise ValueError("--at applies to the model nonlinear (add --model nonlinear)")
        delta = read_quantity(at, "length", "--at")
        if not (math.isfinite(delta) and delta > 0.0):
            raise ValueError(f"--at must be a finite length > 0 (e.g. 1um), got {at!r}")
        options[NONLINEAR] = {"delta": delta}
    for lam in lams:
        scene.replace(stretch=lam)  # validate every stretch first (Biot)
    errors: dict = {}  # (lam) -> gamma_s error (mN/m) or the reason it is unknown

    def compute(name, lam):
        try:
            gs = solved[name, lam] if (name, lam) in solved else surface_energy_from_angle(
                theta_rad, scene.gamma_l, lam, scene.contact_angle, model=name, scene=scene,
                options=options.get(name))
        except ValueError as exc:
            if name == NONLINEAR:
                raise ValueError(f"{short(str(exc))}; invert with --model fem there") from None
            raise
        if name == NONLINEAR:
            errors[lam] = nonlinear_gamma_s_error(theta_rad, gs, scene.replace(stretch=lam), delta)
        return gs * 1e3

    slow = [n for n in names if ANGLE_MODELS[n].uses_scene and n != NONLINEAR]
    with _progress(slow, lams, quiet) as step:
        solved, step = precompute_slow({(n, lam): functools.partial(
            surface_energy_from_angle, theta_rad, scene.gamma_l, lam, scene.contact_angle, model=n, scene=scene,
            options=options.get(n)) for n in slow for lam in lams},
            step, angle_models=[ANGLE_MODELS[n] for n in slow])  # on a process pool
        values, reasons, notes = model_table(names, explicit, lams, compute, progress=step)
    rows = [{"stretch": lam, **v} for lam, v in zip(lams, values)]
    notes += _ratio_notes(scene.gamma_l, rows, names)
    out_cols = [OutputColumn("stretch", "stretch", "", 4)]
    for n in names:
        out_cols.append(OutputColumn(n, n, "mN/m", 3))
        if n == NONLINEAR:
            out_cols.append(OutputColumn(NONLINEAR + "_error", "+-", "mN/m", 3))
    if NONLINEAR in names:
        for row, why, lam in zip(rows, reasons, lams):
            err = errors.get(lam, why.get(NONLINEAR, "no gamma_s"))
            row[NONLINEAR + "_error"] = err if isinstance(err, float) else None
            if not isinstance(err, float):
                why[NONLINEAR + "_error"] = err
        seen = "the tip angle" if delta is None else f"the angle seen at {length_label(delta)} from the tip"
        notes.append(f"nonlinear: gamma_s for which the fast nonlinear model (softridge.fast_nonlinear) gives {seen}; "
                     f"+-: the gamma_s interval of its stated angle error")
    at_text = "" if delta is None else f" seen at {length_label(delta)} (nonlinear; the other models: tip angle)"
    title = (f"gamma_s [mN/m] reproducing theta = {math.degrees(theta_rad):.6g} deg{at_text}; "
             f"gamma_l={scene.gamma_l * 1e3:.4g} mN/m, alpha={math.degrees(scene.contact_angle):.4g} deg")
    parameters = {"theta": (math.degrees(theta_rad), "deg")}
    if delta is not None:
        parameters["at"] = (delta * 1e6, "um")
    report = Report("invert", scene, out_cols, rows, title=title, notes=notes, reasons=reasons, stretch_per_row=True,
                    parameters=parameters, unknown=_UNKNOWN)
    emit(report, fmt)


def nonlinear_gamma_s_error(theta: float, gamma_s: float, scene, delta):
    """The gamma_s error (mN/m) that the fast model's stated angle error maps to at the inverted gamma_s: the
    larger distance to the gamma_s that reproduce theta -+ that error; a string (the reason) if unknown."""
    from ..fast_nonlinear import predict

    def invert(t):
        return surface_energy_from_angle(t, scene.gamma_l, scene.stretch, scene.contact_angle, model=NONLINEAR,
                                         scene=scene, options=None if delta is None else {"delta": delta})

    try:
        pred = predict(scene.replace(gamma_s=gamma_s))
        err = pred.error["theta"] if delta is None else pred.angle_error(delta)
    except ValueError as exc:
        return " ".join(str(exc).split())
    return _gamma_s_interval(theta, err, gamma_s, invert, "angle")


def _gamma_s_interval(target: float, err: float, gamma_s: float, invert, what: str):
    """max |gamma_s(target -+ err) - gamma_s| in mN/m (``invert`` maps a value of the quantity to its gamma_s), or
    a string (the reason) where it is unknown."""
    if not (math.isfinite(err) and err >= 0.0):
        return f"the fast model states no finite {what} error here"
    ends, why = [], ""
    for t in (target - err, target + err):
        try:
            ends.append(invert(t))
        except ValueError as exc:
            why = " ".join(str(exc).split())
    if not ends:
        return f"the {what} +- its stated error leaves the model's domain: {why}"
    return max(abs(g - gamma_s) for g in ends) * 1e3


def _ratio_notes(gamma_l, rows, names) -> list[str]:
    """Notes for every gamma_s (mN/m) with gamma_l/(2 gamma_s) > 0.9: outside the validated range."""
    notes = []
    for row in rows:
        for name in names:
            gs = row.get(name)
            if gs is None or not gs > 0.0:
                continue
            ratio = gamma_l * 1e3 / (2.0 * gs)
            if ratio > 0.9:
                beyond = "beyond the Neumann limit 1 (no Neumann triangle)" if ratio > 1.0 else \
                    "near the Neumann limit 1"
                notes.append(f"{name} at stretch {row['stretch']:g}: gamma_l/(2 gamma_s) = {ratio:.3g}, {beyond}; "
                             f"the incremental theory is validated up to ~0.9 (paper), treat this gamma_s with care")
    return notes


def _progress(slow, points, quiet):
    """A bar over the cells of the models that run solves (fem, incremental) when stderr is a terminal."""
    if not slow:
        return contextlib.nullcontext()
    from ._progress import model_cells

    return model_cells("invert", slow, len(points), quiet, names=_ROOT_FIND)


def invert_height(height_text: str, scene, lams, fmt: str, quiet: bool = False, model: str = "incremental") -> None:
    """``softridge invert --height``: gamma_s (mN/m) per stretch from the ridge height of ``model`` (the incremental
    profile, or the fast nonlinear model with the gamma_s interval of its stated height error).

    A gamma_s for which the linear angle pi - gamma_l sin(alpha)/gamma_s is <= 0 is n/a (no ridge the
    incremental theory can describe); gamma_l/(2 gamma_s) > 0.9 is flagged in the notes.
    """
    height = read_quantity(height_text, "length", "--height")
    if not scene.gamma_l > 0.0:
        raise ValueError("--gamma-l must be > 0 to infer gamma_s from a height")
    scenes = [scene.replace(stretch=lam) for lam in lams]  # validates every stretch (Biot)
    nonlinear = model == NONLINEAR
    errors: dict = {}  # scene -> gamma_s error (mN/m) or the reason it is unknown

    def invert(s, h):
        return surface_energy_from_height(h, s.gamma_l, s.stretch, s.contact_angle, model=model, scene=s)

    def compute(name, s):
        try:
            gs = solved[name, s] if (name, s) in solved else invert(s, height)
        except ValueError as exc:
            if nonlinear:
                raise ValueError(f"{short(str(exc))}; invert with --model fem there") from None
            raise
        load = s.gamma_l * math.sin(s.contact_angle) / gs
        if load >= math.pi:
            raise ValueError(f"gamma_s = {gs * 1e3:.4g} mN/m reproduces the height but gives gamma_l sin(alpha)/"
                             f"gamma_s = {load:.3g} >= pi: no opening angle, far outside the incremental theory")
        if nonlinear:
            errors[s] = _height_gamma_s_error(height, gs, s, invert)
        return gs * 1e3

    slow = [] if nonlinear else [model]
    with _progress(slow, scenes, quiet) as step:
        solved, step = precompute_slow({(model, s): functools.partial(invert, s, height) for s in scenes if slow},
                                       step)  # root finds on a process pool once one takes a second
        values, reasons, notes = model_table([model], False, scenes, compute,
                                             point_label=lambda s: f"{s.stretch:g}", progress=step)
    rows = []
    for lam, s, v, why in zip(lams, scenes, values, reasons):
        gs = v[model]
        rows.append({"stretch": lam, model: gs,
                     "theta_linear": None if gs is None else
                     math.degrees(math.pi - s.gamma_l * math.sin(s.contact_angle) / (gs * 1e-3)),
                     "gamma_l_over_2gamma_s": None if gs is None else s.gamma_l * 1e3 / (2.0 * gs)})
        if nonlinear:
            err = errors.get(s, why.get(model, "no gamma_s"))
            rows[-1][model + "_error"] = err if isinstance(err, float) else None
            if not isinstance(err, float):
                why[model + "_error"] = err
        if model in why:
            why["theta_linear"] = why["gamma_l_over_2gamma_s"] = f"no gamma_s (see {model})"
    notes += _ratio_notes(scene.gamma_l, rows, [model])
    columns = [OutputColumn("stretch", "stretch", "", 4), OutputColumn(model, model, "mN/m", 3)]
    if nonlinear:
        columns.append(OutputColumn(model + "_error", "+-", "mN/m", 3))
        notes.append("nonlinear: gamma_s for which the fast nonlinear model (softridge.fast_nonlinear) gives the "
                     "height; +-: the gamma_s interval of its stated height error")
    columns += [OutputColumn("theta_linear", "theta(linear)", "deg", 3),
                OutputColumn("gamma_l_over_2gamma_s", "gamma_l/2gamma_s", "", 3)]
    h = "inf" if scene.half_space else f"{scene.thickness * 1e6:.4g} um"
    what = "fast nonlinear ridge height (FEM table)" if nonlinear else "incremental ridge height zeta(rho) (eq. solution)"
    title = (f"gamma_s [mN/m] whose {what} is {height * 1e6:.6g} um; "
             f"mu={scene.shear_modulus:.4g} Pa, H={h}, gamma_l={scene.gamma_l * 1e3:.4g} mN/m, "
             f"rho={scene.drop_radius * 1e3:.4g} mm, alpha={math.degrees(scene.contact_angle):.4g} deg")
    notes.append("theta(linear) = pi - gamma_l sin(alpha)/gamma_s with that gamma_s")
    report = Report("invert", scene, columns, rows, title=title, notes=notes, reasons=reasons, stretch_per_row=True,
                    parameters={"height": (height * 1e6, "um")}, unknown=_UNKNOWN)
    emit(report, fmt)


def _height_gamma_s_error(height: float, gamma_s: float, scene, invert):
    """The gamma_s error (mN/m) that the fast model's stated height error maps to (``_gamma_s_interval``)."""
    from ..fast_nonlinear import predict

    try:
        err = predict(scene.replace(gamma_s=gamma_s)).error["height"]
    except ValueError as exc:
        return " ".join(str(exc).split())
    return _gamma_s_interval(height, err, gamma_s, lambda h: invert(scene, h), "height")
