"""``softridge theta``: the opening angle theta(stretch) of the ridge by every model, side by side.

The model columns come from the registries of :mod:`softridge.inverse`: every angle model of
:data:`~softridge.inverse.ANGLE_MODELS` (the default ones shown without ``--model``) and every height model
of :data:`~softridge.inverse.HEIGHT_MODELS` (opt-in; ``incremental`` is the column ``height``).  The model
``nonlinear`` (:mod:`softridge.fast_nonlinear`) is shown by default, first: its tip angle and the angle seen
at each ``--at`` distance (default 1 um), each with its stated error (:mod:`softridge.commands._nonlinear`);
outside its domain the cells say ``out of domain`` and a note names the parameter and the FEM command.  The
default models are closed forms and the fast model: ``softridge theta`` imports neither numba, scipy nor the
FEM (cold start).
"""

import contextlib
import functools
import math
from dataclasses import dataclass
from typing import Annotated, List, Optional

import typer

from ..inverse import ANGLE_MODELS, HEIGHT_MODELS, AngleModel
from . import _nonlinear
from ._support import (
    precompute_slow,
    CsvOpt, DEFAULT_STRETCHES, FemRefinementOpt, JsonOpt, OutputColumn, PlotOpt, QuietOpt, Report, build_scene,
    check_plot_path, check_thickness, cli_errors, describe_scene, emit, length_label, model_names, model_option,
    model_table, output_format, parse_lengths, parse_positive_int, scene_options, stretches_or_default,
)

__all__ = ["theta_command", "theta_columns", "ThetaColumn", "VARIADIC", "SUMMARY"]

VARIADIC = ("--stretch", "--model", "--at")
DEFAULT_AT = ("1um",)
SUMMARY = "Opening angle theta(lambda) of the ridge by every model, side by side."

@dataclass(frozen=True)
class ThetaColumn:
    """A model column of ``softridge theta``: a registered model and how to print it.

    Angle columns (``quantity="angle"``) print in deg, or rad with ``--radians``; length columns print
    ``value * scale`` in ``unit``.  ``default``: shown when ``--model`` is not given.
    """

    name: str
    model: AngleModel
    quantity: str = "angle"
    unit: str = ""
    scale: float = 1.0
    decimals: int = 4
    default: bool = True


def _height_column_name(name: str) -> str:
    return "height" if name == "incremental" else f"height-{name}"


def theta_columns() -> dict[str, ThetaColumn]:
    """The columns of ``softridge theta``, from the registries at call time: the fast nonlinear model first
    (shown by default), the other angle models, then heights."""
    columns = {}
    if _nonlinear.NAME in ANGLE_MODELS:
        columns[_nonlinear.NAME] = ThetaColumn(_nonlinear.NAME, ANGLE_MODELS[_nonlinear.NAME], default=True)
    columns.update({name: ThetaColumn(name, m, default=m.default) for name, m in ANGLE_MODELS.items()
                    if name != _nonlinear.NAME})
    for name, m in HEIGHT_MODELS.items():
        key = _height_column_name(name)
        columns[key] = ThetaColumn(key, m, quantity="length", unit="um", scale=1e6, default=False)
    return columns


ModelOpt = model_option(theta_columns())


@scene_options()
@cli_errors
def theta_command(
    scene_flags: dict,
    stretch: Annotated[Optional[List[str]], typer.Option(
        "--stretch", metavar="LAM... | START:STOP:N",
        help="Equibiaxial prestretch(es): a list '1 1.1 1.2' and/or ranges start:stop:n (n points, both ends).  "
             "[default: the scene file's stretch, else 1:1.5:6]")] = None,
    model: ModelOpt = None,
    at: Annotated[Optional[List[str]], typer.Option(
        "--at", metavar="LENGTH...",
        help="Observation distance(s) from the tip at which the nonlinear model's angle is also shown, e.g. "
             "--at 1um --at 10um (chords to the surface points at that distance).  [default: 1um]")] = None,
    radians: Annotated[bool, typer.Option("--radians", help="Print angles in radians (default degrees).")] = False,
    fem_refinement: FemRefinementOpt = None,
    json: JsonOpt = False,
    csv: CsvOpt = False,
    plot: PlotOpt = None,
    quiet: QuietOpt = False,
):
    """Opening angle theta(stretch) of the ridge by every model, side by side.

    Without --stretch: the scene file's stretch if it sets one, else 1:1.5:6.  Models: nonlinear (the fast
    model of the full nonlinear problem: the tip angle and the angle seen at --at, each +- its stated error;
    'out of domain' outside its table, then use softridge fem), approx (eq. opening angle, Peach-Koehler),
    linear, neumann (n/a where gamma_l > 2 gamma_s unless asked for with --model).
    """
    fmt = output_format(json, csv)
    check_plot_path(plot)
    scene = build_scene(**scene_flags)
    lams = stretches_or_default(stretch, scene_flags["scene_file"], scene, DEFAULT_STRETCHES)
    columns = theta_columns()
    names, explicit = model_names(model, columns)
    refinement = parse_positive_int(fem_refinement, "--fem-refinement")
    options = {"fem": {"refinement": refinement}} if refinement is not None else {}
    if options and "fem" not in names:
        raise ValueError("--fem-refinement applies to the model fem only (add --model fem)")
    scenes = [scene.replace(stretch=lam) for lam in lams]  # Scene validates each stretch (Biot)
    angle_unit = "rad" if radians else "deg"
    with_nonlinear = _nonlinear.NAME in names
    if at and not with_nonlinear:
        raise ValueError("--at applies to the model nonlinear (add --model nonlinear)")
    deltas = parse_lengths(at or DEFAULT_AT, "--at") if with_nonlinear else []
    others = [n for n in names if n != _nonlinear.NAME]

    def display(name, s):
        col = columns[name]
        if col.quantity == "length":
            check_thickness(s)  # refuse at once what the quadrature cannot resolve
        value = solved[name, s] if (name, s) in solved else float(col.model(s, **options.get(name, {})))
        if col.quantity == "angle":
            return value if radians else math.degrees(value)
        return value * col.scale

    label = lambda s: f"{s.stretch:g}"  # noqa: E731
    nl_values, nl_reasons, texts, nl_notes = (_nonlinear.evaluate(scenes, deltas, radians=radians, point_label=label)
                                              if with_nonlinear else ([{}] * len(scenes), [{}] * len(scenes),
                                                                      None, []))
    slow = [n for n in others if n == "fem" or columns[n].quantity == "length"]
    with _progress(slow, scenes, quiet) as step:
        calls = {(n, s): functools.partial(columns[n].model, s, **options.get(n, {})) for n in others
                 if columns[n].model.uses_scene and columns[n].quantity == "angle" for s in scenes}
        solved, step = precompute_slow(calls, step)  # slow solves (the FEM) on a process pool
        if others:
            values, reasons, notes = _model_table(others, explicit, scenes, display, label, step, nl_values)
        else:
            values, reasons, notes = [{} for _ in scenes], [{} for _ in scenes], []
    if with_nonlinear and not others and all(v is None for row in nl_values for v in row.values()):
        raise ValueError(_nonlinear.short(next(r for row in nl_reasons for r in row.values())) + "; " +
                         _nonlinear.fem_hint(scenes[0]))
    rows = [{"stretch": lam, **nl, **v} for lam, nl, v in zip(lams, nl_values, values)]
    reasons = [{**a, **b} for a, b in zip(nl_reasons, reasons)]
    if with_nonlinear:
        notes = nl_notes + notes + [_nonlinear.describe(deltas)]
    out_cols = [OutputColumn("stretch", "stretch", "", 4)]
    for name in names:
        c = columns[name]
        unit = angle_unit if c.quantity == "angle" else c.unit
        decimals = (6 if radians else 4) if c.quantity == "angle" else c.decimals
        if name == _nonlinear.NAME:
            out_cols += _nonlinear.columns(deltas, unit, decimals)
        else:
            out_cols.append(OutputColumn(c.name, c.name, unit, decimals))
    heights = [n for n in names if columns[n].quantity == "length"]
    angles = [n for n in names if columns[n].quantity == "angle"]
    if with_nonlinear:
        i = angles.index(_nonlinear.NAME)
        angles[i:i + 1] = [_nonlinear.value_key(d) for d in (None, *deltas)]
    what = (f"opening angle theta [{angle_unit}]" if angles else "") + (" and " if angles and heights else "") + \
        ("ridge height zeta(rho) [um]" if heights else "")
    title = f"{what} by model; {describe_scene(scene)}"
    parameters = {"at": ([d * 1e6 for d in deltas], "um")} if with_nonlinear else {}
    report = Report("theta", scene, out_cols, rows, title=title, notes=notes, reasons=reasons, stretch_per_row=True,
                    parameters=parameters, cell_text=texts)
    emit(report, fmt)
    if plot is not None:
        from ..plotting import plot_theta

        series = {n: [r[n] for r in rows] for n in angles}
        height_series = {n: [r[n] for r in rows] for n in heights}
        errors = {n: [r[n + "_error"] for r in rows] for n in angles if n + "_error" in rows[0]}
        plot_theta(plot, lams, series, unit=angle_unit, scene=scene, heights=height_series,
                   markers=_markers(scene) if angles else None, errors=errors)


def _model_table(names, explicit, scenes, display, label, step, nonlinear_values):
    """:func:`model_table` of the models besides ``nonlinear``; with nonlinear values in the table, the rule
    "all cells n/a is an error" counts them too."""
    try:
        return model_table(names, explicit, scenes, display, point_label=label, progress=step)
    except ValueError:
        if explicit or not any(v is not None for row in nonlinear_values for v in row.values()):
            raise
    values, reasons, failures = [], [], {}
    for s in scenes:  # every other model is n/a: report each cell's reason, as model_table does
        row, why = {}, {}
        for name in names:
            try:
                row[name] = display(name, s)
            except ValueError as exc:
                row[name], why[name] = None, " ".join(str(exc).split())
                failures.setdefault(name, ([], why[name]))[0].append(label(s))
        values.append(row)
        reasons.append(why)
    return values, reasons, [f"{n} n/a at stretch {', '.join(w)}: {t}" for n, (w, t) in failures.items()]


def _markers(scene) -> dict:
    """The stretches to mark on theta(lambda): the Biot point and where the apparent tension Upsilon -> 0."""
    from .. import nonlinear_approx as na
    from ..incremental import BIOT_STRETCH

    return {"Biot point": BIOT_STRETCH,
            r"$\Upsilon \to 0$, end of the approx.": na.zero_tension_stretch(scene)}


def _progress(slow, scenes, quiet):
    """A bar over the slow cells (FEM solves, Numba heights) when stderr is a terminal; yields the callback."""
    if not slow:
        return contextlib.nullcontext()
    from ._progress import model_cells

    return model_cells("theta", slow, len(scenes), quiet, compiles=any(n != "fem" for n in slow))
