"""``softridge explain``: which physics the scene calls for, what each neglect costs, and which model to use.

Prints, for the opening angle theta and/or the ridge height, every effect of :mod:`softridge.effects`
(included in the chosen model or neglected), its impact in lab units (deg, um) with how it was obtained,
the model ladder with each model's stated error, and the recommended model for ``--tolerance``
(``0.5deg``, ``0.1um`` or ``1%``).  Inside the fast nonlinear model's domain (:mod:`softridge.fast_nonlinear`)
the nonlinearity's impact is computed with it and it is the default model; the FEM is recommended only outside
that domain or for a tolerance below its stated error.  ``--json`` prints the same as JSON (SI values and
display values).
softridge.effects (scipy, Numba) is imported inside the command.
"""

import math
from typing import Annotated, Optional

import typer

from ..units import parse_quantity
from ._support import (
    JsonOpt, QuietOpt, build_scene, cli_errors, describe_scene, json_text, parse_tolerance, scene_options, warn,
)

__all__ = ["explain_command", "assessment_to_dict", "format_assessment", "VARIADIC", "SUMMARY"]

VARIADIC = ()
SUMMARY = "Which physics the scene needs, and the cheapest model within a tolerance."

_DISPLAY = {"rad": ("deg", math.degrees), "m": ("um", lambda v: v * 1e6)}


def _show(value, unit):
    if value is None:
        return None
    return _DISPLAY[unit][1](value)


def _fmt(value, unit, signed=False):
    if value is None:
        return "n/a"
    shown = _show(value, unit)
    return f"{shown:+.4g} {_DISPLAY[unit][0]}" if signed else f"{shown:.4g} {_DISPLAY[unit][0]}"


def assessment_to_dict(a) -> dict:
    """One result row of ``explain --json``: an Assessment in display units (deg for theta, um for heights).

    Unknown numbers are null; each effect's ``basis`` and each model's ``basis`` say how a number was
    obtained or why it is unknown.
    """
    return {
        "quantity": a.quantity,
        "unit": _DISPLAY[a.unit][0],
        "tolerance": _show(a.tolerance, a.unit),
        "tolerance_text": a.tolerance_text,
        "recommended_model": a.model,
        "model_error": _show(a.model_error, a.unit),
        "model_error_basis": a.model_error_basis,
        "effects": [{"name": e.name, "included": bool(e.included), "why": e.why, "impact": _show(e.impact, e.unit),
                     "basis": e.basis} for e in a.effects],
        "models": [{"name": m.name, "description": m.description, "cost": m.cost, "seconds": m.seconds,
                    "value": _show(m.value, a.unit), "error": _show(m.error, a.unit), "basis": m.basis,
                    "neglects": list(m.neglects), "available": bool(m.available),
                    "fits": None if m.fits is None else bool(m.fits)} for m in a.models],
        "notes": list(a.notes),
    }


def _fmt_seconds(t):
    for scale, unit in ((1.0, "s"), (1e-3, "ms"), (1e-6, "us")):
        if t >= scale:
            return f"{t / scale:.3g} {unit}"
    return f"{t * 1e9:.3g} ns"


def format_assessment(a) -> str:
    """Plain-text report of one Assessment."""
    title = "opening angle theta" if a.quantity == "theta" else "ridge height zeta(rho) - zeta(inf)"
    tol = f" (tolerance {a.tolerance_text} = {_fmt(a.tolerance, a.unit)})" if a.tolerance is not None else ""
    lines = [f"## {title}{tol}", "effects:"]
    width = max(len(e.name) for e in a.effects)
    for e in a.effects:
        state = "included" if e.included else "neglected"
        approx = e.basis.startswith(("indicator", "reported"))
        shown = ("~" + _fmt(abs(e.impact), e.unit)) if approx and e.impact is not None else \
            _fmt(e.impact, e.unit, signed=True)
        lines.append(f"  {e.name.ljust(width)}  {state:9s}  impact {shown:>14s}  [{e.basis}]")
        lines.append(f"  {' ' * width}  {'':9s}  {e.why}")
    lines.append("models (cheapest first; measured warm wall time where run, else typical):")
    mw = max(len(m.name) for m in a.models)
    for m in a.models:
        fits = "" if m.fits is None else ("  fits" if m.fits else "  does not fit")
        avail = "" if m.available else "  (not available)"
        err = "error unknown" if m.error is None else f"error <= {_fmt(m.error, a.unit)}"
        cost = m.cost if m.seconds is None else _fmt_seconds(m.seconds)
        lines.append(f"  {m.name.ljust(mw)}  {cost:>9s}  value {_fmt(m.value, a.unit):>12s}  {err}{fits}{avail}")
        lines.append(f"  {' ' * mw}  {'':9s}  {m.description}; {m.basis}")
    label = "recommended model" if a.tolerance is not None else "default model (give --tolerance to choose)"
    err = "unknown" if a.model_error is None else _fmt(a.model_error, a.unit)
    lines.append(f"{label}: {a.model} (stated error {err}: {a.model_error_basis})")
    lines += [f"# {n}" for n in a.notes]
    return "\n".join(lines) + "\n"


@scene_options()
@cli_errors
def explain_command(
    scene_flags: dict,
    quantity: Annotated[str, typer.Option("--quantity", metavar="theta|height|both",
                                          help="Which quantity to assess (default both).")] = "both",
    tolerance: Annotated[Optional[str], typer.Option(
        "--tolerance", metavar="TOL", help="Accuracy wanted: an angle (0.5deg: theta only), a length (0.1um: "
                                           "height only) or a percentage (1%: both); picks the cheapest model.")] = None,
    stretch: Annotated[Optional[str], typer.Option("--stretch", metavar="LAM",
                                                   help="Equibiaxial prestretch (default: the scene's).")] = None,
    fem: Annotated[bool, typer.Option("--fem", help="Also run the axisymmetric FEM (tens of seconds) to compute "
                                                    "the nonlinear impact instead of indicating it.")] = False,
    refinement: Annotated[Optional[str], typer.Option("--refinement", metavar="N",
                                                      help="FEM refinement level with --fem.")] = None,
    json: JsonOpt = False,
    quiet: QuietOpt = False,
):
    """Which physics the scene needs: each effect's impact on theta and the ridge height, and the cheapest
    model whose stated error fits --tolerance."""
    if quantity not in ("theta", "height", "both"):
        raise ValueError(f"--quantity must be theta, height or both, got {quantity!r}")
    lam = None
    if stretch is not None:
        lam = parse_quantity(stretch, "dimensionless", "--stretch")
    scene = build_scene(**scene_flags, stretch=lam)
    fem_options = {}
    if refinement is not None:
        if not fem:
            raise ValueError("--refinement needs --fem")
        try:
            fem_options["refinement"] = int(refinement)
        except ValueError:
            raise ValueError(f"--refinement must be an integer, got {refinement!r}") from None
    from ..effects import assess

    quantities = ["theta", "height"] if quantity == "both" else [quantity]
    tol_for = {q: None for q in quantities}
    if tolerance is not None:
        kind, _ = parse_tolerance(tolerance)
        if kind == "angle":
            if "theta" not in quantities:
                raise ValueError(f"--tolerance {tolerance!r} is an angle: it applies to theta, not the height")
            tol_for["theta"] = tolerance
        elif kind == "length":
            if "height" not in quantities:
                raise ValueError(f"--tolerance {tolerance!r} is a length: it applies to the height, not theta")
            tol_for["height"] = tolerance
        else:
            tol_for = {q: tolerance for q in quantities}
    if fem and scene.half_space:
        raise ValueError("--fem needs a finite --thickness (the FEM solves a layer)")
    from . import _progress

    show = _progress.enabled(quiet)
    try:
        reference = fem
        if fem:  # one FEM solve shared by both quantities
            from ..effects import _run_fem

            fem_notes: list[str] = []
            with _progress.FemProgress("explain: FEM", show) as bar:
                reference = _run_fem(scene, {**fem_options, "progress": bar}, fem_notes)
            if reference is None:
                warn(fem_notes[0])
                reference = False
        with _progress.numba_status("explain: assessing the effects", show):
            results = [assess(scene, q, tol_for[q], fem=reference, fem_options=fem_options) for q in quantities]
    except RuntimeError as exc:  # a solver that refused the scene: one line, exit 2
        raise ValueError(str(exc)) from None
    header = f"# scene: {describe_scene(scene, stretch=True)}"
    if json:
        rows = [assessment_to_dict(a) for a in results]
        units = {"theta": "deg", "height": "um", "seconds": "s"}
        params = {"quantity": (quantity, None), "tolerance": (tolerance, None), "fem": (bool(fem), None)}
        typer.echo(json_text("explain", scene, rows, units, title=header[2:], parameters=params,
                             notes=["results: one assessment per quantity; its numbers are in units[quantity], "
                                    "'seconds' in s"]), nl=False)
        return
    typer.echo(header)
    for a in results:
        typer.echo(format_assessment(a), nl=False)
