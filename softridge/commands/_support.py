"""What every ``softridge`` command shares: options, scene building, output, errors, variadic flags.

Imported by the command modules of :mod:`softridge.commands` (never the other way round, and never
``softridge.cli``).  Light at import (typer and the closed-form parts of the library only): heavy libraries
belong inside the command functions.

* :func:`cli_errors` -- a command's ValueError/OSError becomes ONE line ``error: ...`` on stderr, exit 2.
* :func:`variadic_command` -- the command class: ``--stretch 1 1.1 1.2`` (several values after one flag)
  and a plain coercion of string options (cold start).  :class:`SoftridgeGroup` is the group's class.
* Scene flags as ``Annotated`` option types (``SceneFileOpt``, ``GammaLOpt``, ... with the parameter names
  of :data:`SCENE_FLAG_NAMES`) and :func:`build_scene` (PAPER_SCENE, then the TOML file, then the flags).
* :func:`parse_stretches` (lists and ``start:stop:n`` ranges), :func:`parse_models`,
  :func:`parse_tolerance` (``1%``, ``0.5deg``, ``0.1um``).
* :class:`OutputColumn`, :func:`emit` (aligned table, JSON or CSV), :func:`output_format`,
  :func:`model_table` (the n/a rule: a model without an answer prints n/a with a note, unless it was asked
  for explicitly with ``--model``, then it is an error).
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
from typing import Annotated, List, Optional, Sequence

import typer
from typer.core import TyperCommand, TyperGroup

from ..scene import PAPER_SCENE, Scene
from ..units import parse_quantity

__all__ = [
    "SoftridgeGroup", "cli_errors", "variadic_command", "expand_variadic",
    "SceneFileOpt", "GammaLOpt", "GammaSOpt", "MuOpt", "ThicknessOpt", "RadiusOpt", "VolumeOpt",
    "ContactAngleOpt", "StretchOpt", "ModelOpt", "FemRefinementOpt", "JsonOpt", "CsvOpt", "PlotOpt", "SCENE_FLAG_NAMES",
    "build_scene", "scene_file_fields", "describe_scene", "parse_stretches", "parse_models", "parse_tolerance",
    "parse_refinement", "OutputColumn", "emit", "output_format", "finite_or_str", "model_table", "scene_meta",
    "stretches_or_default", "model_names", "check_plot_path", "DEFAULT_STRETCHES",
]


class SoftridgeGroup(TyperGroup):
    """The top-level group: the plain coercion of its own options (see :func:`variadic_command`)."""

    def parse_args(self, ctx, args):
        _use_plain_coercion(self.get_params(ctx))
        return super().parse_args(ctx, args)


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

    Declare those options as lists (``Optional[List[str]]``); attach the command with
    ``app.command(name, cls=variadic_command("--stretch"))``.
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
FemRefinementOpt = Annotated[Optional[str], typer.Option(
    "--fem-refinement", metavar="N", help="Mesh level of the 'fem' model (default: the FEM's).")]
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


def scene_file_fields(path: Path) -> set[str]:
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


def parse_tolerance(text: str) -> tuple[str, float]:
    """``--tolerance``: '1%' -> ("relative", 0.01); '0.5deg' -> ("angle", rad); '0.1um' -> ("length", m).

    ValueError (naming the flag) for anything else, a bare number or a value <= 0.
    """
    s = str(text).strip()
    if s.endswith("%"):
        try:
            value = float(s[:-1]) / 100.0
        except ValueError:
            raise ValueError(f"--tolerance: cannot read {text!r} (examples: 1%, 0.5deg, 0.1um)") from None
        kind = "relative"
    else:
        value = None
        for kind in ("angle", "length"):
            try:
                value = parse_quantity(s, kind, "--tolerance")
                break
            except ValueError:
                continue
        if value is None or not any(c.isalpha() for c in s):
            raise ValueError(f"--tolerance: {text!r} needs a unit: % (relative), an angle (0.5deg) or a "
                             f"length (0.1um)")
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"--tolerance must be > 0, got {text!r}")
    return kind, value


def parse_refinement(text: str | None, flag: str = "--fem-refinement") -> int | None:
    """An FEM refinement level from ``flag``: None stays None, else an integer >= 1."""
    if text is None:
        return None
    try:
        n = int(str(text))
    except ValueError:
        raise ValueError(f"{flag} must be an integer >= 1, got {text!r}") from None
    if n < 1:
        raise ValueError(f"{flag} must be an integer >= 1, got {n}")
    return n


def finite_or_str(value: float):
    """JSON has no inf: write it as the string 'inf'."""
    return value if not isinstance(value, float) or math.isfinite(value) else str(value)


def check_plot_path(plot: Path | None) -> None:
    """ValueError if the directory of ``--plot FILE`` does not exist (checked before any computation)."""
    if plot is not None and not Path(plot).resolve().parent.is_dir():
        raise ValueError(f"--plot: directory {Path(plot).resolve().parent} does not exist")


# ---- output ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class OutputColumn:
    """One output column: ``key`` in the row dicts (and JSON/CSV), ``label`` for the table, ``unit`` shown
    in headers ('' for none), ``decimals`` for the table (JSON and CSV print full precision)."""

    key: str
    label: str
    unit: str = ""
    decimals: int = 4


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
               "rows": [{c.key: finite_or_str(r.get(c.key)) for c in columns} for r in rows],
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



# ---- model tables ---------------------------------------------------------------------------------------
def model_table(names, explicit, points, compute, point_label=lambda p: f"{p:g}"):
    """Rows of ``compute(name, point)`` for every model and point, with the n/a rule; returns (rows, notes).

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


def scene_meta(scene: Scene) -> dict:
    """``{"scene": {field: SI value}}`` without the stretch (JSON metadata of the per-stretch tables)."""
    fields = dataclasses.asdict(scene)
    fields.pop("stretch")
    return {"scene": {k: finite_or_str(v) for k, v in fields.items()}}


def stretches_or_default(stretch, scene_file, scene, default):
    """The --stretch values; without them the scene file's stretch if it sets one, else ``default``."""
    if not stretch and scene_file is not None and "stretch" in scene_file_fields(scene_file):
        default = (repr(scene.stretch),)
    return parse_stretches(stretch, default)


def model_names(model, registry):
    """(names, explicit): the --model names, or the registry's default ones when none was given."""
    names = parse_models(model, list(registry))
    if names:
        return names, True
    return [n for n, entry in registry.items() if entry.default], False
