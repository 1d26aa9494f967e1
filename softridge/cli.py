"""The ``softridge`` command line (typer): ``softridge theta``, ``softridge invert``, and the shared plumbing.

Shared plumbing for other command modules (``softridge/cli_profile.py``, ``softridge/cli_fem.py``)
------------------------------------------------------------------------------------------------
Import what you need with ``from softridge.cli import app, ...`` and register commands with
``@app.command(cls=variadic_command("--stretch"))`` (or plain ``@app.command()``); then add one line
``from . import cli_xxx  # noqa: E402,F401`` at the registration spot at the END of this file.

* ``app`` -- the typer app (plain click help/errors, no rich: cold start).
* ``cli_errors`` -- decorator for a command: any ValueError/OSError becomes ONE line ``error: ...`` on stderr
  and exit code 2, also under ``typer.testing.CliRunner``.  Put it under ``@app.command(...)``.
* Scene flags, as ``Annotated`` option types to put in a command's signature with exactly these parameter
  names: ``scene_file: SceneFileOpt = None, gamma_l: GammaLOpt = None, gamma_s: GammaSOpt = None,
  mu: MuOpt = None, thickness: ThicknessOpt = None, radius: RadiusOpt = None, volume: VolumeOpt = None,
  contact_angle: ContactAngleOpt = None``; then ``scene = build_scene(scene_file, gamma_l=..., ...)``
  (defaults: ``softridge.PAPER_SCENE``, overridden by the TOML file, overridden by the flags).
  ``SCENE_FLAG_NAMES`` lists those parameter names, so ``build_scene(**{k: locals()[k] for k in ...})``.
* ``StretchOpt`` + ``parse_stretches(values, default)`` -- ``--stretch 1 1.1 1.2`` or ``--stretch 1:1.5:11``
  (start:stop:n, inclusive), mixed freely.  Variadic flags need the command class
  ``variadic_command("--stretch", ...)``, which rewrites ``--stretch a b c`` into repeated options.
* ``OutputColumn`` + ``emit(columns, rows, fmt, title=..., notes=..., meta=...)`` -- an aligned table
  (default), ``"json"`` or ``"csv"``; ``output_format(json, csv)`` turns the two flags into ``fmt``.
* ``THETA_COLUMNS`` + ``register_theta_column(name, compute, ...)`` -- the model columns of
  ``softridge theta``: ``compute(scene) -> value`` in SI (rad for angles).  Issue 3 adds the incremental
  height (``quantity="length", unit="um", scale=1e6``), issue 4 ``"fem"`` (``default=False``: slow).
  A default column must not import numba/scipy.sparse/the FEM at import time (cold start of
  ``softridge theta``, checked by tests/test_cli.py); import inside ``compute``.
* ``softridge.inverse.register_angle_model`` -- the models of ``softridge invert`` (same registry as the
  API ``surface_energy_from_angle``).

Missing values: in the default (all-models) table a model that has no answer at some point prints
``n/a`` (JSON null, CSV empty field) with a note saying why; a model asked for explicitly with
``--model`` makes that an error (exit 2).  If no model gives any value at all, that is an error too.
"""

from __future__ import annotations

import dataclasses
import functools
import io
import json as _json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Callable, List, Optional, Sequence

import typer
from typer.core import TyperCommand, TyperGroup

from . import nonlinear_approx as na
from .inverse import ANGLE_MODELS, surface_energy_from_angle
from .scene import PAPER_SCENE, Scene
from .units import parse_quantity

__all__ = [
    "app", "main", "cli_errors", "variadic_command", "expand_variadic",
    "SceneFileOpt", "GammaLOpt", "GammaSOpt", "MuOpt", "ThicknessOpt", "RadiusOpt", "VolumeOpt",
    "ContactAngleOpt", "StretchOpt", "ModelOpt", "JsonOpt", "CsvOpt", "PlotOpt", "SCENE_FLAG_NAMES",
    "build_scene", "describe_scene", "parse_stretches", "parse_models", "OutputColumn", "emit",
    "output_format", "ThetaColumn", "THETA_COLUMNS", "register_theta_column", "DEFAULT_STRETCHES",
]


class _SoftridgeGroup(TyperGroup):
    """The top-level group, with the plain coercion of its own options (see variadic_command)."""

    def parse_args(self, ctx, args):
        _use_plain_coercion(self.get_params(ctx))
        return super().parse_args(ctx, args)


app = typer.Typer(
    name="softridge",
    cls=_SoftridgeGroup,
    help="The elastocapillary ridge under a drop on a soft, possibly prestretched, elastomer.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # plain click help and errors: rich is never imported (cold start)
    context_settings={"help_option_names": ["-h", "--help"]},
)


# ---- errors ---------------------------------------------------------------------------------------------
def cli_errors(func):
    """Decorator for a command: ValueError/OSError -> one line ``error: <message>`` on stderr, exit code 2."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        try:
            return func(*args, **kwargs)
        except (ValueError, OSError) as exc:
            message = " ".join(str(exc).split()) or type(exc).__name__
            typer.echo(f"error: {message}", err=True)
            raise typer.Exit(code=2) from None

    return wrapper


# ---- variadic options (--stretch 1 1.1 1.2) -----------------------------------------------------------
_NUMBER_TOKEN = re.compile(r"^[-+]?(\d|\.\d)")


def expand_variadic(args: Sequence[str], flags: Sequence[str]) -> list[str]:
    """Rewrite ``--flag a b c`` into ``--flag a --flag b --flag c`` for each of ``flags``.

    A token continues the list if it does not look like an option (it does not start with ``-``, or it
    starts like a number, e.g. ``-0.5``).  ``--flag=a b`` works too; ``--`` ends the rewriting.
    """
    flags = set(flags)
    out: list[str] = []
    current = None  # the variadic flag whose values we are reading
    need_value = False
    tokens = list(args)
    for i, tok in enumerate(tokens):
        if tok == "--":
            out.extend(tokens[i:])
            break
        if tok in flags:
            current, need_value = tok, True
            out.append(tok)
            continue
        head = tok.split("=", 1)[0]
        if tok.startswith("--") and "=" in tok and head in flags:
            current, need_value = head, False
            out.append(tok)
            continue
        is_value = not tok.startswith("-") or bool(_NUMBER_TOKEN.match(tok))
        if current is not None and is_value:
            out.extend([tok] if need_value else [current, tok])
            need_value = False
            continue
        current, need_value = None, False
        out.append(tok)
    return out


# Recent typer versions coerce every parameter value through a pydantic TypeAdapter, and importing pydantic
# plus building the adapters costs ~0.1 s, a quarter of the cold start of `softridge theta`.  Our options are
# plain strings (we parse units ourselves), so the command class below gives str / Path / List[str] options
# a trivial coercion.  It relies on typer's private `_runtime_param` hook: if that changes, nothing breaks,
# the speed-up just disappears (typer's own coercion is used).
try:
    from typer._coercion import RuntimeParam as _RuntimeParam

    @dataclass(frozen=True)
    class _PlainRuntimeParam(_RuntimeParam):
        def _coerce_value(self, value, param, ctx):
            if self.annotation is bool:
                if isinstance(value, str):
                    return value.strip().lower() in ("1", "true", "yes", "on", "y", "t")
                return bool(value)
            if self.annotation is Path:
                return value if isinstance(value, Path) else Path(value)
            if isinstance(value, (list, tuple)):
                return [str(v) for v in value]
            return str(value)
except Exception:  # pragma: no cover - other typer versions
    _PlainRuntimeParam = None

_PLAIN_ANNOTATIONS = (str, Path, List[str], bool)


def _use_plain_coercion(params) -> None:
    if _PlainRuntimeParam is None:
        return
    for p in params:
        desc = getattr(p, "type_descriptor", None)
        if getattr(p, "_runtime_param", 0) is None and desc is not None and desc.annotation in _PLAIN_ANNOTATIONS \
                and desc.file_annotation is None:
            p._runtime_param = _PlainRuntimeParam(parameter_info=desc.parameter_info, annotation=desc.annotation)


def variadic_command(*flags: str) -> type[TyperCommand]:
    """A TyperCommand class whose options ``flags`` accept several values after one flag (see expand_variadic).

    Declare those options as lists (``Optional[List[str]]``); use ``@app.command(cls=variadic_command("--stretch"))``.
    It also gives str/Path/List[str] options a plain coercion that skips typer's pydantic machinery (cold
    start); ``variadic_command()`` with no flags is worth using for that alone.
    """

    class SoftridgeCommand(TyperCommand):
        variadic_flags = tuple(flags)

        def parse_args(self, ctx, args):
            _use_plain_coercion(self.get_params(ctx))
            return super().parse_args(ctx, expand_variadic(args, self.variadic_flags))

    return SoftridgeCommand


# ---- shared options --------------------------------------------------------------------------------------
SceneFileOpt = Annotated[Optional[Path], typer.Option(
    "--scene", metavar="FILE.toml", help="TOML file with scene fields (shear_modulus, thickness, gamma_s, gamma_l, drop_radius or "
                    "volume, stretch, contact_angle; values with units). Flags override it.")]
GammaLOpt = Annotated[Optional[str], typer.Option("--gamma-l", metavar="TENSION", help="Liquid surface tension, e.g. 41mN/m.")]
GammaSOpt = Annotated[Optional[str], typer.Option("--gamma-s", metavar="TENSION", help="Solid surface energy, e.g. 24mN/m.")]
MuOpt = Annotated[Optional[str], typer.Option("--mu", metavar="MODULUS", help="Shear modulus, e.g. 1kPa.")]
ThicknessOpt = Annotated[Optional[str], typer.Option(
    "--thickness", metavar="LENGTH", help="Unstretched layer thickness H, e.g. 80um ('inf' for a half-space).")]
RadiusOpt = Annotated[Optional[str], typer.Option(
    "--radius", metavar="LENGTH", help="Contact-line radius rho in the prestretched state, e.g. 1.33mm.")]
VolumeOpt = Annotated[Optional[str], typer.Option(
    "--volume", metavar="VOLUME", help="Drop volume (spherical cap with the contact angle), e.g. 5uL; replaces --radius.")]
ContactAngleOpt = Annotated[Optional[str], typer.Option(
    "--contact-angle", metavar="ANGLE", help="Macroscopic contact angle alpha of the drop, e.g. 90deg.")]
StretchOpt = Annotated[Optional[List[str]], typer.Option(
    "--stretch", metavar="LAM... | START:STOP:N", help="Equibiaxial prestretch(es): a list '1 1.1 1.2' and/or ranges start:stop:n (inclusive).")]
ModelOpt = Annotated[Optional[List[str]], typer.Option(
    "--model", metavar="NAME...", help="Model(s) to include (names or comma lists); default: all default models.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON.")]
CsvOpt = Annotated[bool, typer.Option("--csv", help="Print CSV.")]
PlotOpt = Annotated[Optional[Path], typer.Option("--plot", metavar="FILE.png", help="Also draw a figure into this PNG file.")]

SCENE_FLAG_NAMES = ("scene_file", "gamma_l", "gamma_s", "mu", "thickness", "radius", "volume", "contact_angle")

# flag parameter -> (Scene field, kind of quantity, flag spelling)
_SCENE_FLAGS = {
    "gamma_l": ("gamma_l", "tension", "--gamma-l"),
    "gamma_s": ("gamma_s", "tension", "--gamma-s"),
    "mu": ("shear_modulus", "modulus", "--mu"),
    "thickness": ("thickness", "length", "--thickness"),
    "radius": ("drop_radius", "length", "--radius"),
    "contact_angle": ("contact_angle", "angle", "--contact-angle"),
}


def _scene_file_fields(path: Path) -> set[str]:
    import tomllib

    data = tomllib.loads(Path(path).read_text())
    return set(data.get("scene", data))


def build_scene(scene_file: Path | str | None = None, *, gamma_l: str | None = None, gamma_s: str | None = None,
                mu: str | None = None, thickness: str | None = None, radius: str | None = None,
                volume: str | None = None, contact_angle: str | None = None,
                stretch: float | None = None) -> Scene:
    """The Scene from the common flags: PAPER_SCENE, then the TOML ``scene_file``, then the flags.

    Flag values are strings with units (bare numbers are SI); errors name the flag.  ``--volume``
    replaces the radius (a spherical cap with the final contact angle); otherwise rho is kept when only
    the contact angle changes.  ``stretch`` (a float) overrides the stretch.
    """
    base = PAPER_SCENE
    if scene_file is not None:
        base = Scene.from_toml(scene_file, base=PAPER_SCENE)
    values: dict[str, float] = {}
    flags = dict(gamma_l=gamma_l, gamma_s=gamma_s, mu=mu, thickness=thickness, radius=radius,
                 contact_angle=contact_angle)
    for key, text in flags.items():
        if text is not None:
            field, kind, flag = _SCENE_FLAGS[key]
            values[field] = parse_quantity(text, kind, flag)
    if stretch is not None:
        values["stretch"] = float(stretch)
    if volume is not None:
        if radius is not None:
            raise ValueError("give either --radius or --volume, not both")
        values["volume"] = parse_quantity(volume, "volume", "--volume")
    try:
        return Scene.from_mapping(values, base=base)
    except ValueError as exc:  # name the flag the bad field came from
        given = {field: flag for key, (field, _, flag) in _SCENE_FLAGS.items() if flags[key] is not None}
        if volume is not None:
            given["drop_radius"] = given["volume"] = "--volume"
        field = str(exc).split(" ", 1)[0]
        if field in given:
            raise ValueError(f"{given[field]}: {exc}") from None
        raise


def describe_scene(scene: Scene, *, stretch: bool = False) -> str:
    """One line with the scene's parameters in lab units (for table titles)."""
    h = "inf" if scene.half_space else f"{scene.thickness * 1e6:.4g} um"
    text = (f"mu={scene.shear_modulus:.4g} Pa, H={h}, gamma_s={scene.gamma_s * 1e3:.4g} mN/m, "
            f"gamma_l={scene.gamma_l * 1e3:.4g} mN/m, rho={scene.drop_radius * 1e3:.4g} mm, "
            f"alpha={math.degrees(scene.contact_angle):.4g} deg")
    return text + (f", stretch={scene.stretch:.6g}" if stretch else "")


DEFAULT_STRETCHES = ("1:1.5:6",)


def parse_stretches(values: Sequence[str] | None, default: Sequence[str] = DEFAULT_STRETCHES) -> list[float]:
    """Stretches from CLI tokens: numbers and ``start:stop:n`` ranges (n points, both ends included).

    Validity against the Biot point is left to :class:`Scene` (one message for every path).
    """
    tokens = list(values) if values else list(default)
    out: list[float] = []
    for token in tokens:
        for part in (p for p in str(token).replace(",", " ").split() if p):
            if ":" in part:
                pieces = part.split(":")
                if len(pieces) != 3:
                    raise ValueError(f"--stretch: range {part!r} must be start:stop:n")
                start = parse_quantity(pieces[0], "dimensionless", "--stretch")
                stop = parse_quantity(pieces[1], "dimensionless", "--stretch")
                try:
                    n = int(pieces[2])
                except ValueError:
                    raise ValueError(f"--stretch: the point count in {part!r} must be an integer >= 1") from None
                if n < 1 or (n == 1 and start != stop):
                    raise ValueError(f"--stretch: range {part!r} needs n >= 2 points (n = 1 only if start == stop)")
                out.extend([start] if n == 1 else [start + (stop - start) * i / (n - 1) for i in range(n)])
            else:
                out.append(parse_quantity(part, "dimensionless", "--stretch"))
    for lam in out:
        if not math.isfinite(lam):
            raise ValueError(f"--stretch must be finite, got {lam!r}")
    return out


def parse_models(values: Sequence[str] | None, known: Sequence[str]) -> list[str]:
    """Model names from ``--model`` tokens (repeated or comma/space separated); ValueError for an unknown one."""
    names = [p for v in (values or []) for p in re.split(r"[,\s]+", v) if p]
    for name in names:
        if name not in known:
            raise ValueError(f"--model: unknown model {name!r} (known: {', '.join(known)})")
    return list(dict.fromkeys(names))


# ---- output ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class OutputColumn:
    """One output column: ``key`` in the row dicts (and JSON/CSV), ``label`` for the table, ``unit`` shown
    in headers ('' for none), ``decimals`` for the table (JSON and CSV print full precision)."""

    key: str
    label: str
    unit: str = ""
    decimals: int = 4


def _jsonable(value):
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def output_format(json: bool = False, csv: bool = False) -> str:
    """'table', 'json' or 'csv' from the two flags (both: ValueError)."""
    if json and csv:
        raise ValueError("give at most one of --json and --csv")
    return "json" if json else "csv" if csv else "table"


def emit(columns: Sequence[OutputColumn], rows: Sequence[dict], fmt: str = "table", *, title: str = "",
         notes: Sequence[str] = (), meta: dict | None = None, file=None) -> str:
    """Print rows (dicts keyed by column key; None = n/a) as an aligned table, JSON or CSV; returns the text.

    * table: ``# title`` line, header ``label [unit]``, right-aligned numbers, ``n/a``, then ``# note`` lines.
    * json: ``{**meta, "title", "columns": [{key, label, unit}], "rows": [...], "notes": [...]}``.
    * csv: header ``key`` or ``key_unit`` (units with '/' written as 'per'), empty field for n/a, no notes.
    """
    if fmt == "json":
        doc = {**(meta or {}), "title": title,
               "columns": [{"key": c.key, "label": c.label, "unit": c.unit} for c in columns],
               "rows": [{c.key: _jsonable(r.get(c.key)) for c in columns} for r in rows],
               "notes": list(notes)}
        text = _json.dumps(doc, indent=2) + "\n"
    elif fmt == "csv":
        import csv as _csv

        buf = io.StringIO()
        writer = _csv.writer(buf, lineterminator="\n")
        writer.writerow([f"{c.key}_{c.unit.replace('/', 'per')}" if c.unit else c.key for c in columns])
        for r in rows:
            writer.writerow(["" if r.get(c.key) is None else repr(r[c.key]) if isinstance(r[c.key], float)
                             else r[c.key] for c in columns])
        text = buf.getvalue()
    elif fmt == "table":
        headers = [f"{c.label} [{c.unit}]" if c.unit else c.label for c in columns]
        cells = [[("n/a" if r.get(c.key) is None else f"{r[c.key]:.{c.decimals}f}"
                   if isinstance(r[c.key], float) else str(r[c.key])) for c in columns] for r in rows]
        widths = [max([len(h)] + [len(row[i]) for row in cells]) for i, h in enumerate(headers)]
        lines = [f"# {title}"] if title else []
        lines.append("  ".join(h.rjust(w) for h, w in zip(headers, widths)))
        lines += ["  ".join(x.rjust(w) for x, w in zip(row, widths)) for row in cells]
        lines += [f"# {n}" for n in notes]
        text = "\n".join(lines) + "\n"
    else:
        raise ValueError(f"unknown output format {fmt!r} (table, json, csv)")
    typer.echo(text, nl=False, file=file)
    return text


# ---- the model columns of `softridge theta` ------------------------------------------------------------
@dataclass(frozen=True)
class ThetaColumn:
    """A model column of ``softridge theta``.

    ``compute(scene) -> value`` in SI (rad for angles, m for lengths), raising ValueError where the model
    has no answer.  Angle columns print in deg (or rad with ``--radians``); others print ``value * scale``
    in ``unit``.  ``default``: included when ``--model`` is not given.
    """

    name: str
    compute: Callable[[Scene], float]
    label: str = ""
    quantity: str = "angle"
    unit: str = ""
    scale: float = 1.0
    decimals: int = 4
    default: bool = True
    description: str = ""


THETA_COLUMNS: dict[str, ThetaColumn] = {}


def register_theta_column(name: str, compute: Callable[[Scene], float], **options) -> ThetaColumn:
    """Add (or replace) a model column of ``softridge theta``; options are the ThetaColumn fields."""
    THETA_COLUMNS[name] = ThetaColumn(name, compute, **options)
    return THETA_COLUMNS[name]


register_theta_column("approx", na.opening_angle, label="approx",
                      description="Peach-Koehler estimate, eq. (opening angle)")
register_theta_column("linear", na.linear_angle, label="linear", description="linear theory")
register_theta_column("neumann", na.neumann_angle, label="neumann", description="Neumann triangle")


def _model_table(names, explicit, points, compute, point_label=lambda p: f"{p:g}"):
    """Rows of ``compute(name, point)`` with the n/a rule of this module; returns (rows, notes).

    A ValueError from a model asked for explicitly propagates; otherwise the cell is None and one note per
    model says where and why (the first reason).  All cells None is an error.
    """
    values, failures = [], {}
    for point in points:
        row = {}
        for name in names:
            try:
                row[name] = compute(name, point)
            except ValueError as exc:
                if explicit:
                    raise
                row[name] = None
                failures.setdefault(name, ([], " ".join(str(exc).split())))[0].append(point_label(point))
        values.append(row)
    notes = [f"{name} n/a at stretch {', '.join(where)}: {why}" for name, (where, why) in failures.items()]
    if names and all(v is None for row in values for v in row.values()):
        raise ValueError(next(iter(failures.values()))[1] if failures else "no model gave a value")
    return values, notes


def _scene_meta(scene: Scene) -> dict:
    fields = dataclasses.asdict(scene)
    fields.pop("stretch")
    return {"scene": {k: _jsonable(v) for k, v in fields.items()}}


def _stretches(stretch, scene_file, scene, default):
    """The --stretch values; without them the scene file's stretch if it sets one, else ``default``."""
    if not stretch and scene_file is not None and "stretch" in _scene_file_fields(scene_file):
        default = (repr(scene.stretch),)
    return parse_stretches(stretch, default)


def _model_names(model, registry):
    """(names, explicit): the --model names, or the registry's default ones when none was given."""
    names = parse_models(model, list(registry))
    if names:
        return names, True
    return [n for n, entry in registry.items() if entry.default], False


# ---- commands -------------------------------------------------------------------------------------------
@app.command(cls=variadic_command("--stretch", "--model"))
@cli_errors
def theta(
    stretch: StretchOpt = None,
    model: ModelOpt = None,
    radians: Annotated[bool, typer.Option("--radians", help="Print angles in radians (default degrees).")] = False,
    json: JsonOpt = False,
    csv: CsvOpt = False,
    plot: PlotOpt = None,
    scene_file: SceneFileOpt = None,
    gamma_l: GammaLOpt = None,
    gamma_s: GammaSOpt = None,
    mu: MuOpt = None,
    thickness: ThicknessOpt = None,
    radius: RadiusOpt = None,
    volume: VolumeOpt = None,
    contact_angle: ContactAngleOpt = None,
):
    """Opening angle theta(stretch) of the ridge by every model, side by side.

    Without --stretch: the scene file's stretch if it sets one, else 1:1.5:6.  Models: approx (eq. opening
    angle, Peach-Koehler), linear, neumann (n/a where gamma_l > 2 gamma_s unless asked for with --model).
    """
    fmt = output_format(json, csv)
    if plot is not None and not plot.resolve().parent.is_dir():
        raise ValueError(f"--plot: directory {plot.resolve().parent} does not exist")
    scene = build_scene(scene_file, gamma_l=gamma_l, gamma_s=gamma_s, mu=mu, thickness=thickness,
                        radius=radius, volume=volume, contact_angle=contact_angle)
    lams = _stretches(stretch, scene_file, scene, DEFAULT_STRETCHES)
    names, explicit = _model_names(model, THETA_COLUMNS)
    scenes = [scene.replace(stretch=lam) for lam in lams]  # Scene validates each stretch (Biot)
    angle_unit = "rad" if radians else "deg"
    cols = [THETA_COLUMNS[n] for n in names]

    def display(name, s):
        col = THETA_COLUMNS[name]
        value = float(col.compute(s))
        if col.quantity == "angle":
            return value if radians else math.degrees(value)
        return value * col.scale

    values, notes = _model_table(names, explicit, scenes, display, point_label=lambda s: f"{s.stretch:g}")
    rows = [{"stretch": lam, **v} for lam, v in zip(lams, values)]
    out_cols = [OutputColumn("stretch", "stretch", "", 4)]
    for c in cols:
        unit = angle_unit if c.quantity == "angle" else c.unit
        decimals = (6 if radians else 4) if c.quantity == "angle" else c.decimals
        out_cols.append(OutputColumn(c.name, c.label or c.name, unit, decimals))
    title = f"opening angle theta [{angle_unit}] by model; {describe_scene(scene)}"
    meta = {**_scene_meta(scene), "angle_unit": angle_unit}
    emit(out_cols, rows, fmt, title=title, notes=notes, meta=meta)
    if plot is not None:
        from .plotting import plot_theta

        series = {c.name: [r[c.name] for r in rows] for c in cols if c.quantity == "angle"}
        plot_theta(plot, lams, series, unit=angle_unit, title=describe_scene(scene))


@app.command(cls=variadic_command("--stretch", "--model"))
@cli_errors
def invert(
    theta: Annotated[Optional[str], typer.Option("--theta", metavar="ANGLE", help="Measured opening angle, e.g. 91.2deg (bare number: rad).")] = None,
    height: Annotated[Optional[str], typer.Option(
        "--height", metavar="LENGTH", help="Instead of --theta: measured ridge height zeta(rho), e.g. 3.2um "
                                           "(incremental profile, eq. solution; uses mu, H, rho).")] = None,
    stretch: StretchOpt = None,
    model: ModelOpt = None,
    json: JsonOpt = False,
    csv: CsvOpt = False,
    scene_file: SceneFileOpt = None,
    gamma_l: GammaLOpt = None,
    mu: MuOpt = None,
    thickness: ThicknessOpt = None,
    radius: RadiusOpt = None,
    volume: VolumeOpt = None,
    contact_angle: ContactAngleOpt = None,
):
    """The solid surface energy gamma_s [mN/m] that each model needs to give the measured angle --theta.

    Without --stretch: the scene file's stretch if it sets one, else 1.  mu, H and rho matter only for
    models that use them (not approx, linear, neumann).
    """
    fmt = output_format(json, csv)
    if (theta is None) == (height is None):
        raise ValueError("give exactly one of --theta (opening angle) and --height (ridge height)")
    if height is not None:  # softridge/cli_profile.py: gamma_s from the incremental ridge height
        from .cli_profile import invert_height

        if model:
            raise ValueError("--model applies to --theta only (--height uses the incremental profile)")
        scene = build_scene(scene_file, gamma_l=gamma_l, mu=mu, thickness=thickness, radius=radius, volume=volume,
                            contact_angle=contact_angle)
        default = ("1",)
        if not stretch and scene_file is not None and "stretch" in _scene_file_fields(scene_file):
            default = (repr(scene.stretch),)
        invert_height(height, scene, parse_stretches(stretch, default), fmt)
        return
    theta_rad = parse_quantity(theta, "angle", "--theta")
    if not (math.isfinite(theta_rad) and 0.0 < theta_rad < math.pi):
        raise ValueError(f"--theta must be in (0, 180) deg, got {theta!r}")
    scene = build_scene(scene_file, gamma_l=gamma_l, mu=mu, thickness=thickness, radius=radius, volume=volume,
                        contact_angle=contact_angle)
    if not scene.gamma_l > 0.0:
        raise ValueError("--gamma-l must be > 0 to infer gamma_s from an angle")
    lams = _stretches(stretch, scene_file, scene, ("1",))
    names, explicit = _model_names(model, ANGLE_MODELS)
    for lam in lams:
        scene.replace(stretch=lam)  # validate every stretch first (Biot)

    def compute(name, lam):
        gs = surface_energy_from_angle(theta_rad, scene.gamma_l, lam, scene.contact_angle, model=name,
                                       scene=scene)
        return gs * 1e3

    values, notes = _model_table(names, explicit, lams, compute)
    rows = [{"stretch": lam, **v} for lam, v in zip(lams, values)]
    out_cols = [OutputColumn("stretch", "stretch", "", 4)] + [OutputColumn(n, n, "mN/m", 3) for n in names]
    title = (f"gamma_s [mN/m] reproducing theta = {math.degrees(theta_rad):.6g} deg; "
             f"gamma_l={scene.gamma_l * 1e3:.4g} mN/m, alpha={math.degrees(scene.contact_angle):.4g} deg")
    meta = {**_scene_meta(scene), "theta_deg": math.degrees(theta_rad), "unit": "mN/m"}
    meta["scene"].pop("gamma_s")
    emit(out_cols, rows, fmt, title=title, notes=notes, meta=meta)


def main() -> None:
    """Console-script entry point (``softridge``) and ``python -m softridge``."""
    app()


# ---- registration spot: other command modules ------------------------------------------------------------
# Add one line per module below, e.g. ``from . import cli_profile  # noqa: E402,F401``.  These modules are
# imported by every `softridge` invocation: keep numba/scipy.sparse/FEM/matplotlib imports inside commands.
from . import cli_profile  # noqa: E402,F401  registers softridge profile
from . import cli_explain  # noqa: E402,F401  registers softridge explain
from . import cli_fem  # noqa: E402,F401  registers softridge fem and the fem model of theta/invert
