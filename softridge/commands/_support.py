"""What every ``softridge`` command shares: options, scene building, output, errors, variadic flags.

Imported by the command modules of :mod:`softridge.commands` (never the other way round, and never
``softridge.cli``).  Light at import (typer and the closed-form parts of the library only): heavy libraries
belong inside the command functions.

* Errors: :func:`cli_errors` turns a command's ValueError/OSError into ONE line ``error: ...`` on stderr, exit
  2; :class:`SoftridgeGroup` does the same for click's usage errors (a bad flag, a detached unit).
* :func:`variadic_command` -- the command class: ``--stretch 1 1.1 1.2`` (several values after one flag)
  and a plain coercion of string options (cold start).
* Scene flags as ``Annotated`` option types (``SceneFileOpt``, ``GammaLOpt``, ..., :data:`SCENE_OPTIONS`,
  their help showing the paper scene's values), given to a command by :func:`scene_options`, and :func:`build_scene`
  (PAPER_SCENE, then the TOML file, then the flags).  :func:`read_quantity` reads a flag's value: a bare
  number is SI, with a "did you mean ...?" for an angle outside (0, pi) rad (error) or a value outside its
  plausible SI range (warning; the lab unit is suggested where it makes the value plausible).
* :func:`parse_stretches` (lists and ``start:stop:n`` ranges), :func:`parse_lengths` (``--at 1um 10um``) and
  :func:`length_label` (``1um``, the key suffix of a column at that scale), :func:`parse_models`, :func:`model_option`,
  :func:`parse_tolerance` (``1%``, ``0.5deg``, ``0.1um``), :func:`parse_positive_int`, :func:`check_plot_path`
  (suffix and writability, before any computation).
* Output: :class:`Report` + :func:`emit` (aligned table, JSON or CSV) and :func:`json_text`, the one JSON
  schema of every command (README, "Machine-readable output"); :func:`model_table` (the n/a rule: a model
  without an answer is n/a with its reason, unless it was asked for explicitly with ``--model``, then it
  is an error).
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import io
import json as _json
import math
import re
import sys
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
    "ContactAngleOpt", "StretchOpt", "model_option", "FemRefinementOpt", "QuietOpt", "JsonOpt", "CsvOpt", "PlotOpt",
    "SCENE_OPTIONS", "scene_options", "build_scene", "scene_file_fields", "describe_scene", "parse_stretches", "parse_models",
    "parse_tolerance", "parse_positive_int", "OutputColumn", "Report", "emit", "json_text", "output_format", "jsonable",
    "scene_document", "model_table", "stretches_or_default", "model_names", "check_plot_path", "read_quantity",
    "warn", "usage_error_line", "check_thickness", "MIN_THICKNESS_OVER_LS", "DEFAULT_STRETCHES", "SCENE_UNITS",
    "PLOT_FORMATS", "precompute_slow", "one_stretch", "parse_lengths", "length_label",
]


class SoftridgeGroup(TyperGroup):
    """The top-level group: usage errors in one line, and the plain coercion of its options.

    click prints a usage block for a bad flag or value; here every :class:`click.ClickException` becomes ONE
    line ``error: ... (see 'softridge CMD --help')`` on stderr with click's exit code (2 for usage errors).
    """

    def parse_args(self, ctx, args):
        _use_plain_coercion(self.get_params(ctx))
        return super().parse_args(ctx, args)

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        from typer.core import Abort, _click  # typer's own click: the exceptions its parser raises

        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except _click.ClickException as exc:
            if not standalone_mode:
                raise
            if type(exc).__name__ == "NoArgsIsHelpError":  # `softridge` alone: the help, as click prints it
                exc.show()
            else:
                typer.echo(f"error: {usage_error_line(exc)}", err=True)
            sys.exit(exc.exit_code)
        except Abort:
            if not standalone_mode:
                raise
            typer.echo("Aborted!", err=True)
            sys.exit(1)
        if not standalone_mode:
            return rv
        sys.exit(rv if isinstance(rv, int) else 0)


_EXTRA_ARGS = re.compile(r"unexpected extra argument(?:s|\(s\))? \((.*)\)")


def usage_error_line(exc) -> str:
    """One line for a click error: its message, a hint for a detached unit, and where to find the help."""
    message = " ".join(exc.format_message().split())
    extra = _EXTRA_ARGS.search(message)
    if extra and any(c.isalpha() for c in extra.group(1)):
        message += " (write a value and its unit without a space, e.g. --mu 1kPa, or quote it: --mu '1 kPa')"
    ctx = getattr(exc, "ctx", None)
    if ctx is not None:
        message += f"; see '{ctx.command_path} --help'"
    return message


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
def _paper(value: float, scale: float, unit: str) -> str:
    return f"{value * scale:.4g}{unit}"


_P = PAPER_SCENE
SceneFileOpt = Annotated[Optional[Path], typer.Option(
    "--scene", metavar="FILE.toml", help="TOML file with scene fields (shear_modulus, thickness, gamma_s, gamma_l, "
                                         "drop_radius or volume, stretch, contact_angle, gamma_sl, shuttleworth; "
                                         "values with units).  "
                                         "Flags override it.  [default: the paper's scene]")]
GammaLOpt = Annotated[Optional[str], typer.Option(
    "--gamma-l", metavar="TENSION",
    help=f"Liquid surface tension gamma_l, e.g. 41mN/m.  [default: {_paper(_P.gamma_l, 1e3, 'mN/m')}]")]
GammaSOpt = Annotated[Optional[str], typer.Option(
    "--gamma-s", metavar="TENSION",
    help=f"Solid surface energy gamma_s, e.g. 24mN/m.  [default: {_paper(_P.gamma_s, 1e3, 'mN/m')}]")]
MuOpt = Annotated[Optional[str], typer.Option(
    "--mu", metavar="MODULUS", help=f"Shear modulus mu, e.g. 1kPa.  [default: {_paper(_P.shear_modulus, 1e-3, 'kPa')}]")]
ThicknessOpt = Annotated[Optional[str], typer.Option(
    "--thickness", metavar="LENGTH", help="Unstretched layer thickness H, e.g. 80um ('inf' for a half-space).  "
                                          f"[default: {_paper(_P.thickness, 1e6, 'um')}]")]
RadiusOpt = Annotated[Optional[str], typer.Option(
    "--radius", metavar="LENGTH", help="Contact-line radius rho in the prestretched state, e.g. 1.33mm.  "
                                       f"[default: {_paper(_P.drop_radius, 1e3, 'mm')}]")]
VolumeOpt = Annotated[Optional[str], typer.Option(
    "--volume", metavar="VOLUME", help="Drop volume (a spherical cap with the contact angle), e.g. 5uL; replaces "
                                       "--radius.")]
ContactAngleOpt = Annotated[Optional[str], typer.Option(
    "--contact-angle", metavar="ANGLE", help="Macroscopic contact angle alpha of the drop, e.g. 90deg.  "
                                             f"[default: {_paper(_P.contact_angle, 180 / math.pi, 'deg')}]")]
GammaSlOpt = Annotated[Optional[str], typer.Option(
    "--gamma-sl", metavar="TENSION", help="Solid-liquid surface energy under the drop, checked against Young's law.  "
                                          "[default: Young's gamma_s - gamma_l cos alpha]")]
ShuttleworthOpt = Annotated[Optional[str], typer.Option(
    "--shuttleworth", metavar="K1", help="Shuttleworth coefficient k1 >= 0 of gamma(J) = gamma0 (1 + k1 (J - 1)).  "
                                         "[default: 0]")]
StretchOpt = Annotated[Optional[List[str]], typer.Option(
    "--stretch", metavar="LAM... | START:STOP:N",
    help="Equibiaxial prestretch(es): a list '1 1.1 1.2' and/or ranges start:stop:n (n points, both ends).")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON (the schema of every command: see the README).")]
CsvOpt = Annotated[bool, typer.Option("--csv", help="Print CSV, with the scene and units in '#' comment lines.")]
FemRefinementOpt = Annotated[Optional[str], typer.Option(
    "--fem-refinement", metavar="N", help="Mesh level of the 'fem' model, 1-6.  [default: 2]")]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No progress display on stderr (it is shown only "
                                                               "when stderr is a terminal).")]
PlotOpt = Annotated[Optional[Path], typer.Option(
    "--plot", metavar="FILE.png", help="Also draw a figure into this file (.png, .pdf, .svg, ...).")]


def model_option(registry: dict, *, default_text: str | None = None):
    """The ``--model`` option type for a registry of models: its help lists the names, and the default ones."""
    names = ", ".join(registry)
    defaults = ", ".join(n for n, m in registry.items() if getattr(m, "default", True))
    return Annotated[Optional[List[str]], typer.Option(
        "--model", metavar="NAME...", help=f"Model(s) to include, names or comma lists: {names}.  "
                                           f"[default: {default_text or defaults}]")]



SCENE_OPTIONS = {"scene_file": SceneFileOpt, "gamma_l": GammaLOpt, "gamma_s": GammaSOpt, "mu": MuOpt,
                 "thickness": ThicknessOpt, "radius": RadiusOpt, "volume": VolumeOpt,
                 "contact_angle": ContactAngleOpt, "gamma_sl": GammaSlOpt, "shuttleworth": ShuttleworthOpt}


def scene_options(*, exclude: Sequence[str] = ()):
    """Decorator: give a command the scene flags (:data:`SCENE_OPTIONS` less ``exclude``) as options, after its
    own, and pass their values to it as one dict ``scene_flags`` (``build_scene(**scene_flags)``)."""
    names = [n for n in SCENE_OPTIONS if n not in exclude]

    def decorate(func):
        sig = inspect.signature(func)
        own = [p for p in sig.parameters.values() if p.name != "scene_flags"]
        extra = [inspect.Parameter(n, inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None,
                                   annotation=SCENE_OPTIONS[n]) for n in names]

        @functools.wraps(func)
        def wrapper(*args, **kwargs):
            flags = {n: kwargs.pop(n, None) for n in names}
            return func(*args, scene_flags=flags, **kwargs)

        wrapper.__signature__ = sig.replace(parameters=own + extra)
        return wrapper

    return decorate


# flag parameter -> (Scene field, kind of quantity, flag spelling)
_SCENE_FLAGS = {
    "gamma_l": ("gamma_l", "tension", "--gamma-l"),
    "gamma_s": ("gamma_s", "tension", "--gamma-s"),
    "mu": ("shear_modulus", "modulus", "--mu"),
    "thickness": ("thickness", "length", "--thickness"),
    "radius": ("drop_radius", "length", "--radius"),
    "contact_angle": ("contact_angle", "angle", "--contact-angle"),
    "gamma_sl": ("gamma_sl", "tension", "--gamma-sl"),
    "shuttleworth": ("shuttleworth", "dimensionless", "--shuttleworth"),
}


# bare numbers are SI; outside these ranges a bare number was probably meant in lab units
# kind -> (low, high, SI unit, the lab unit to suggest, its factor to SI)
_PLAUSIBLE_SI = {
    "tension": (1e-4, 1.0, "N/m", "mN/m", 1e-3),
    "modulus": (1.0, 1e10, "Pa", "kPa", 1e3),
    "length": (1e-9, 1.0, "m", "um", 1e-6),
    "volume": (1e-15, 1e-3, "m3", "uL", 1e-9),
}
_BARE_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$")


def warn(message: str) -> None:
    """One line ``warning: ...`` on stderr (the command goes on)."""
    typer.echo(f"warning: {' '.join(message.split())}", err=True)


def read_quantity(text: str, kind: str, flag: str) -> float:
    """``parse_quantity`` for a flag, with the checks a bare (SI) number needs.

    A bare angle outside (0, pi) rad is an error that suggests degrees (``91.2`` -> "did you mean
    91.2deg?"); a bare tension, modulus, length or volume outside its plausible SI range prints a warning
    that suggests the lab unit (``--gamma-s 24`` -> 24 N/m, "did you mean 24mN/m?").
    """
    value = parse_quantity(text, kind, flag)
    if not _BARE_NUMBER.match(str(text)):
        return value
    if kind == "angle" and not 0.0 < value < math.pi:
        raise ValueError(f"{flag} {text} is read as {value:g} rad (bare numbers are SI), outside (0, pi); "
                         f"did you mean {str(text).strip()}deg?")
    if kind in _PLAUSIBLE_SI and value > 0.0:
        low, high, si, lab, factor = _PLAUSIBLE_SI[kind]
        if not low <= value <= high:
            hint = f"; did you mean {str(text).strip()}{lab}?" if low <= value * factor <= high else ""
            warn(f"{flag} {text} is read as {value:g} {si} (bare numbers are SI), outside the usual "
                 f"{low:g}-{high:g} {si}{hint}")
    return value


def scene_file_fields(path: Path) -> set[str]:
    """The scene fields a TOML file sets (top level or under ``[scene]``)."""
    import tomllib

    data = tomllib.loads(Path(path).read_text())
    return set(data.get("scene", data))


def build_scene(scene_file: Path | str | None = None, *, gamma_l: str | None = None, gamma_s: str | None = None,
                mu: str | None = None, thickness: str | None = None, radius: str | None = None,
                volume: str | None = None, contact_angle: str | None = None,
                stretch: float | None = None, gamma_sl: str | None = None, shuttleworth: str | None = None) -> Scene:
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
                 contact_angle=contact_angle, gamma_sl=gamma_sl, shuttleworth=shuttleworth)
    for key, text in flags.items():
        if text is not None:
            field, kind, flag = _SCENE_FLAGS[key]
            values[field] = read_quantity(text, kind, flag)
    if stretch is not None:
        values["stretch"] = float(stretch)
    if volume is not None:
        if radius is not None:
            raise ValueError("give either --radius or --volume, not both")
        values["volume"] = read_quantity(volume, "volume", "--volume")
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


def parse_positive_int(text: str | None, flag: str) -> int | None:
    """An integer >= 1 from the option ``flag`` (a refinement level, a worker count); None stays None."""
    if text is None:
        return None
    try:
        n = int(str(text))
    except ValueError:
        raise ValueError(f"{flag} must be an integer >= 1, got {text!r}") from None
    if n < 1:
        raise ValueError(f"{flag} must be an integer >= 1, got {n}")
    return n


def parse_lengths(values: Sequence[str] | None, flag: str) -> list[float]:
    """Lengths (m) from the tokens of a repeatable option such as ``--at 1um --at 10um`` (or ``--at 1um,10um``):
    each with a unit (a bare number is SI, with the plausibility warning of :func:`read_quantity`), finite
    and > 0; duplicates dropped, order kept."""
    out: list[float] = []
    for token in values or []:
        for part in (q for q in re.split(r"[,\s]+", str(token)) if q):
            value = read_quantity(part, "length", flag)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{flag} must be a finite length > 0 (e.g. 1um), got {part!r}")
            if value not in out:
                out.append(value)
    return out


def length_label(value: float) -> str:
    """A length (m) as a short label in um: 1e-6 -> '1um', 5e-7 -> '0.5um', 1.5e-5 -> '15um'."""
    return f"{value * 1e6:.6g}um"


# H below this fraction of l_s: the quadrature of eq. (solution) cannot separate the two scales cheaply
MIN_THICKNESS_OVER_LS = 1e-3


def check_thickness(scene) -> None:
    """Refuse at once a layer much thinner than the elastocapillary length (H / l_s < 1e-3), naming H."""
    ls = scene.elastocapillary_length
    if not scene.half_space and scene.thickness < MIN_THICKNESS_OVER_LS * ls:
        raise ValueError(f"--thickness {scene.thickness * 1e6:.3g} um is {scene.thickness / ls:.2g} l_s (l_s = "
                         f"gamma_s/(2 mu) = {ls * 1e6:.3g} um): a layer thinner than {MIN_THICKNESS_OVER_LS:g} l_s "
                         f"is outside what the incremental quadrature resolves; use a thicker layer")


# formats matplotlib writes (no import needed to check a suffix)
PLOT_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp", "pgf")


def check_plot_path(plot: Path | None) -> None:
    """Refuse a ``--plot FILE`` that cannot be written, before any computation.

    The suffix must be a format matplotlib writes (:data:`PLOT_FORMATS`) and the file must be creatable in an
    existing directory (checked by creating and removing it, which also catches read-only places like /proc).
    """
    if plot is None:
        return
    path = Path(plot)
    suffix = path.suffix.lower().lstrip(".")
    if suffix not in PLOT_FORMATS:
        raise ValueError(f"--plot: {str(path)!r} needs a figure suffix ({', '.join('.' + f for f in PLOT_FORMATS[:4])}, "
                         f"...), got {('.' + suffix) if suffix else 'none'}")
    parent = path.resolve().parent
    if not parent.is_dir():
        raise ValueError(f"--plot: directory {parent} does not exist")
    existed = path.exists()
    try:
        with open(path, "ab"):
            pass
    except OSError as exc:
        raise ValueError(f"--plot: cannot write {str(path)!r} ({exc.strerror or exc})") from None
    if not existed:
        path.unlink()


# ---- output ----------------------------------------------------------------------------------------------
# units of the Scene fields in JSON/CSV (SI; "1" = dimensionless)
SCENE_UNITS = {"shear_modulus": "Pa", "thickness": "m", "gamma_s": "N/m", "gamma_l": "N/m", "drop_radius": "m",
               "stretch": "1", "contact_angle": "rad", "gamma_sl": "N/m", "shuttleworth": "1"}


@dataclass(frozen=True)
class OutputColumn:
    """One output column: ``key`` in the row dicts (and JSON/CSV), ``label`` for the table, ``unit`` shown
    in headers ('' for none), ``decimals`` for the table (JSON and CSV print full precision)."""

    key: str
    label: str
    unit: str = ""
    decimals: int = 4


class Report:
    """What a command prints, in every format (see :func:`emit`).

    ``rows`` are dicts keyed by column key (None = n/a); ``reasons[i]`` maps the keys of row i that are None to
    why.  ``parameters``: the command's inputs besides the scene, name -> (value, unit).  ``summary``:
    command-level results (units in ``summary_units``).  ``details``: raw diagnostics (JSON only).
    ``stretch_per_row``: the stretch varies per row (the scene's stretch is then not one value).
    ``unknown``: scene fields the command solves for (e.g. gamma_s in ``invert``) -> reason; they are null.
    ``cell_text[i]``: what the table prints instead of ``n/a`` for a None of row i (e.g. ``out of domain``;
    JSON and CSV give the reason as for every None).
    (A plain class, not a dataclass: the dataclass machinery costs ~1 ms of every cold start.)
    """

    def __init__(self, command: str, scene: Scene, columns: list, rows: list, *, title: str = "", notes=(),
                 reasons: list | None = None, parameters: dict | None = None, summary: dict | None = None,
                 summary_units: dict | None = None, details: dict | None = None, stretch_per_row: bool = False,
                 unknown: dict | None = None, cell_text: list | None = None):
        self.command, self.scene, self.columns, self.rows, self.title = command, scene, list(columns), list(rows), title
        self.notes, self.reasons, self.cell_text = list(notes), reasons, cell_text
        self.parameters, self.summary = dict(parameters or {}), dict(summary or {})
        self.summary_units, self.details = dict(summary_units or {}), dict(details or {})
        self.stretch_per_row, self.unknown = stretch_per_row, dict(unknown or {})


def jsonable(value):
    """``value`` with numpy scalars/arrays made plain Python and non-finite floats made None (JSON null)."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # numpy scalar or array
        return jsonable(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Path):
        return str(value)
    return value


def _unit(unit: str) -> str:
    return unit or "1"


def scene_document(scene: Scene, *, stretch_per_row: bool = False, unknown: dict | None = None) -> dict:
    """``{field: {"value": SI number or null, "unit": ..., ["reason": why null]}}`` of a Scene."""
    out = {}
    for f in dataclasses.fields(scene):
        value = getattr(scene, f.name)
        entry = {"value": value, "unit": SCENE_UNITS.get(f.name, "")}
        if f.name in (unknown or {}):
            entry = {"value": None, "unit": entry["unit"], "reason": unknown[f.name]}
        elif f.name == "stretch" and stretch_per_row:
            entry = {"value": None, "unit": "1", "reason": "varies per row: see results[].stretch"}
        elif not isinstance(value, (int, float)):  # a surface-law object (softridge.surface_law)
            entry = {"value": None, "unit": entry["unit"], "reason": f"surface law {value!r}"}
        elif isinstance(value, float) and math.isinf(value):
            entry = {"value": None, "unit": entry["unit"], "reason": "infinite (a half-space)" if f.name == "thickness"
                     else "infinite"}
        out[f.name] = entry
    return out


def _si_text(value, unit):
    """'value unit' for the CSV comment lines (no unit shown for a dimensionless value)."""
    unit = "" if unit == "1" else unit
    if value is None:
        return "n/a"
    return f"{value!r} {unit}".rstrip() if isinstance(value, float) else f"{value} {unit}".rstrip()


def _numeric(v) -> bool:
    """A number, or a non-empty list of numbers (a parameter with a unit)."""
    if isinstance(v, (list, tuple)):
        return bool(v) and all(_numeric(x) for x in v)
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def json_text(command: str, scene: Scene, results: list, units: dict, *, title: str = "", notes=(),
              parameters: dict | None = None, summary: dict | None = None, details: dict | None = None,
              stretch_per_row: bool = False, unknown: dict | None = None) -> str:
    """The JSON document every command prints (see :func:`emit`), as text (strict JSON: no NaN/inf)."""
    from .. import __version__

    doc = {
        "softridge": __version__,
        "command": command,
        "title": title,
        "scene": scene_document(scene, stretch_per_row=stretch_per_row, unknown=unknown),
        "parameters": {k: {"value": jsonable(v), "unit": _unit(u) if _numeric(v) else None}
                       for k, (v, u) in (parameters or {}).items()},
        "results": jsonable(results),
        "units": dict(units),
        "summary": jsonable(summary or {}),
        "notes": [" ".join(str(n).split()) for n in notes],
    }
    if details:
        doc["details"] = jsonable(details)
    return _json.dumps(doc, indent=2, allow_nan=False) + "\n"


def emit(report: Report, fmt: str = "table", *, file=None) -> str:
    """Print a :class:`Report` as an aligned table, JSON or CSV; returns the text.

    * table: ``# title`` line, header ``label [unit]``, right-aligned numbers, ``n/a``, then ``# note`` lines.
    * json: the schema of every command (README, "Machine-readable output"): ``softridge`` (version),
      ``command``, ``scene`` (``{field: {value, unit}}``, SI), ``parameters``, ``results`` (one dict per row;
      a null value has its reason in the row's ``reasons``), ``units`` (of every result and summary key),
      ``summary``, ``notes``, and ``details`` where a command has diagnostics.
    * csv: ``#`` comment lines with the version, command, scene, parameters, units and notes; then a header
      ``key`` or ``key_unit`` (units with '/' written as 'per'), an empty field for n/a, and a last column
      ``na_reason`` saying why.
    """
    from .. import __version__

    columns, rows = report.columns, report.rows
    reasons = report.reasons or [{} for _ in rows]
    if fmt == "json":
        results = []
        for r, why in zip(rows, reasons):
            row = {c.key: jsonable(r.get(c.key)) for c in columns}
            row_reasons = {k: why.get(k, "not finite") for k, v in row.items() if v is None}
            row["reasons"] = row_reasons
            results.append(row)
        units = {c.key: _unit(c.unit) for c in columns}
        units.update({k: _unit(u) for k, u in report.summary_units.items()})
        text = json_text(report.command, report.scene, results, units, title=report.title, notes=report.notes,
                         parameters=report.parameters, summary=report.summary, details=report.details,
                         stretch_per_row=report.stretch_per_row, unknown=report.unknown)
    elif fmt == "csv":
        import csv as _csv

        buf = io.StringIO()
        scene = scene_document(report.scene, stretch_per_row=report.stretch_per_row, unknown=report.unknown)
        buf.write(f"# softridge {__version__}, command: {report.command}\n")
        if report.title:
            buf.write(f"# {report.title}\n")
        buf.write("# scene (SI): " + ", ".join(
            f"{k} = {_si_text(e['value'], e['unit'])}" + (f" ({e['reason']})" if "reason" in e else "")
            for k, e in scene.items()) + "\n")
        if report.parameters:
            buf.write("# parameters: " + ", ".join(f"{k} = {_si_text(v, u)}" for k, (v, u) in
                                                   report.parameters.items()) + "\n")
        buf.write("# units: " + ", ".join(f"{c.key} = {_unit(c.unit)}" for c in columns) + "\n")
        for key, value in report.summary.items():
            if not isinstance(value, (list, dict)):
                buf.write(f"# summary: {key} = {_si_text(jsonable(value), report.summary_units.get(key, ''))}\n")
        for note in report.notes:
            buf.write(f"# note: {' '.join(str(note).split())}\n")
        writer = _csv.writer(buf, lineterminator="\n")
        writer.writerow([f"{c.key}_{c.unit.replace('/', 'per')}" if c.unit else c.key for c in columns]
                        + ["na_reason"])
        for r, why in zip(rows, reasons):
            cells = ["" if r.get(c.key) is None else repr(r[c.key]) if isinstance(r[c.key], float)
                     else r[c.key] for c in columns]
            na = "; ".join(f"{c.key}: {why.get(c.key, 'n/a')}" for c in columns if r.get(c.key) is None)
            writer.writerow(cells + [na])
        text = buf.getvalue()
    elif fmt == "table":
        headers = [f"{c.label} [{c.unit}]" if c.unit else c.label for c in columns]
        texts = report.cell_text or [{} for _ in rows]
        cells = [[(text.get(c.key, "n/a") if r.get(c.key) is None else f"{r[c.key]:.{c.decimals}f}"
                   if isinstance(r[c.key], float) else str(r[c.key])) for c in columns] for r, text in zip(rows, texts)]
        widths = [max([len(h)] + [len(row[i]) for row in cells]) for i, h in enumerate(headers)]
        lines = [f"# {report.title}"] if report.title else []
        lines.append("  ".join(h.rjust(w) for h, w in zip(headers, widths)))
        lines += ["  ".join(x.rjust(w) for x, w in zip(row, widths)) for row in cells]
        lines += [f"# {n}" for n in report.notes]
        text = "\n".join(lines) + "\n"
    else:
        raise ValueError(f"unknown output format {fmt!r} (table, json, csv)")
    typer.echo(text, nl=False, file=file)
    return text


def output_format(json: bool = False, csv: bool = False) -> str:
    """'table', 'json' or 'csv' from the two flags (both: ValueError)."""
    if json and csv:
        raise ValueError("give at most one of --json and --csv")
    return "json" if json else "csv" if csv else "table"


# ---- model tables ---------------------------------------------------------------------------------------
def model_table(names, explicit, points, compute, point_label=lambda p: f"{p:g}", progress=None):
    """Values of ``compute(name, point)`` for every model and point, with the n/a rule.

    Returns (rows, reasons, notes): ``rows[i][name]`` is the value or None, ``reasons[i][name]`` why it is
    None, and one note per model says where and why (the first reason).  A ValueError from a model asked
    for explicitly (``explicit``) propagates.  All cells None is an error.  ``progress(name, point)`` is
    called before each computation (for progress displays).
    """
    values, reasons, failures = [], [], {}
    for point in points:
        row, why = {}, {}
        for name in names:
            if progress is not None:
                progress(name, point)
            try:
                row[name] = compute(name, point)
            except ValueError as exc:
                if explicit:
                    raise
                row[name] = None
                why[name] = " ".join(str(exc).split())
                failures.setdefault(name, ([], why[name]))[0].append(point_label(point))
        values.append(row)
        reasons.append(why)
    notes = [f"{name} n/a at stretch {', '.join(where)}: {text}" for name, (where, text) in failures.items()]
    if names and all(v is None for row in values for v in row.values()):
        raise ValueError(next(iter(failures.values()))[1] if failures else "no model gave a value")
    return values, reasons, notes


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


def precompute_slow(calls, step, **kw):
    """Run ``calls`` (slow solves) ahead, on the process pool once one takes long (``softridge._sweep.parallel``);
    returns the values and the progress callback that skips them.  No calls: nothing imported."""
    if not calls:
        return {}, step
    from .._sweep.parallel import precompute, skipping

    solved = precompute(calls, progress=step, **kw)
    return solved, skipping(step, solved)


def one_stretch(text, refusal: str) -> float | None:
    """``--stretch`` of a command that takes ONE value (None stays None).  A list or a start:stop:n range is
    refused with ``refusal`` (what to run instead), quoting the text."""
    if text is None:
        return None
    if ":" in str(text) or len(str(text).replace(",", " ").split()) > 1:
        raise ValueError(refusal.format(text=text))
    value = parse_quantity(text, "dimensionless", "--stretch")
    if not math.isfinite(value):
        raise ValueError(f"--stretch must be finite, got {text!r}")
    return value
