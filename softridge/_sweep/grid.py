"""The definition of a sweep: which scene fields take which values, which models run, with which options.

A sweep is a base :class:`~softridge.scene.Scene`, a mapping ``{field: values}`` and a list of model names
from the registries of :mod:`softridge.inverse` (:data:`~softridge.inverse.ANGLE_MODELS`,
:data:`~softridge.inverse.HEIGHT_MODELS`), read at call time, so a model registered later is sweepable.
Several fields make a grid (the first field varies slowest) or, zipped, a list of points taken
side by side.  Every value is SI; strings are parsed with :func:`softridge.units.parse_quantity`.
"""

from __future__ import annotations

import builtins
import dataclasses
import itertools
import json
import math
import numbers
import re
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from ..inverse import ANGLE_MODELS, HEIGHT_MODELS, AngleModel, resolve_entry
from ..scene import FIELD_KINDS, Scene
from ..units import format_unit, parse_quantity

__all__ = ["ModelSpec", "ColumnsTask", "Plan", "make_plan", "parse_values", "parse_vary", "field_name",
           "resolve_models"]

# other spellings of the Scene fields (the CLI flags and the paper's symbols)
FIELD_ALIASES = {"mu": "shear_modulus", "h": "thickness", "radius": "drop_radius", "rho": "drop_radius",
                 "lam": "stretch", "lambda": "stretch", "alpha": "contact_angle"}

HEIGHT_ALIAS = "height"
"""Model name of the incremental ridge height (``HEIGHT_MODELS["incremental"]``), as in ``softridge theta``."""


def field_name(name: str) -> str:
    """The Scene field called ``name`` (dashes or underscores, or an alias such as ``mu``); ValueError if none."""
    key = str(name).strip().replace("-", "_")
    key = FIELD_ALIASES.get(key.lower(), key)
    if key not in FIELD_KINDS:
        raise ValueError(f"unknown field {str(name)!r} to vary (known: {', '.join(FIELD_KINDS)}; "
                         f"aliases: {', '.join(FIELD_ALIASES)})")
    return key


def _range(field: str, text: str) -> list[float]:
    kind = FIELD_KINDS[field]
    pieces = text.split(":")
    if len(pieces) != 3:
        raise ValueError(f"{field}: range {text!r} must be START:STOP:N")
    start = parse_quantity(pieces[0].strip(), kind, field)
    stop = parse_quantity(pieces[1].strip(), kind, field)
    try:
        n = int(pieces[2])
    except ValueError:
        raise ValueError(f"{field}: the point count N in {text!r} must be an integer") from None
    if n <= 0:
        raise ValueError(f"{field}: range {text!r} needs N >= 1 points, got N = {n}")
    if start == stop and n > 1:
        raise ValueError(f"{field}: range {text!r} has START = STOP with N = {n} > 1 (give one value)")
    if n == 1 and start != stop:
        raise ValueError(f"{field}: range {text!r} has N = 1 but START != STOP (give N >= 2 or one value)")
    return [start] if n == 1 else [start + (stop - start) * i / (n - 1) for i in range(n)]


def parse_values(field: str, spec: Any) -> list[float]:
    """The SI values of ``field`` from ``spec``.

    ``spec`` is a number, a string (``"1:1.5:11"`` START:STOP:N with both ends included, ``"10mN/m:50mN/m:5"``,
    a comma list ``"1,1.2,1.4"``, or one value with its unit) or a sequence of numbers / strings with units.
    """
    field = field_name(field)
    kind = FIELD_KINDS[field]
    if isinstance(spec, str):
        text = spec.strip()
        if ":" in text:
            return _range(field, text)
        parts = [p.strip() for p in text.split(",") if p.strip()]
        if not parts:
            raise ValueError(f"{field}: no values given")
        return [parse_quantity(p, kind, field) for p in parts]
    if isinstance(spec, numbers.Real) and not isinstance(spec, bool):
        return [float(spec)]
    try:
        items = list(spec)
    except TypeError:
        raise ValueError(f"{field}: values must be numbers, strings with units or a START:STOP:N range, "
                         f"got {spec!r}") from None
    if not items:
        raise ValueError(f"{field}: no values given")
    out = []
    for item in items:
        if isinstance(item, str) and ":" in item:
            out.extend(_range(field, item.strip()))
        else:
            out.append(parse_quantity(item, kind, field))
    return out


def parse_vary(text: str) -> tuple[str, list[float]]:
    """``"FIELD=SPEC"`` (the CLI's ``--vary``) -> (Scene field, SI values); see :func:`parse_values`."""
    name, sep, spec = str(text).partition("=")
    if not sep or not name.strip() or not spec.strip():
        raise ValueError(f"--vary: expected FIELD=START:STOP:N or FIELD=v1,v2,..., got {text!r}")
    field = field_name(name)
    return field, parse_values(field, spec)


@dataclass(frozen=True)
class ColumnsTask:
    """A task of a sweep that gives several named values per point (e.g. one FEM solve and the quantities read
    off it), passed in ``models`` instead of a registered model's name.

    Attributes
    ----------
    name : str
        The task's name (its options key and the ``<name>_error`` column).
    function : str
        ``"module:attribute"`` of ``function(scene, **options) -> {column: value}`` (SI floats; NaN or None:
        no value in that column), imported on first use (so by the worker processes).
    columns : tuple of (str, str)
        (column name, SI unit) of every value, in the order of the file.
    uses_scene : bool
        As for a registered model: True for an expensive task (one point per pool task).
    """

    name: str
    function: str
    columns: tuple
    uses_scene: bool = True

    def __call__(self, scene: Scene, **options) -> dict:
        return resolve_entry(self.function)(scene, **options)


@dataclass(frozen=True)
class ModelSpec:
    """One model of a sweep: its ``name`` (as asked), the registry ``entry``, the value ``column`` of the rows
    (``theta_<name>`` in rad or ``height``/``height_<name>`` in m) and the keyword ``options`` passed to it.
    A :class:`ColumnsTask` has kind "columns": its values go to ``entry.columns``, its reason to
    ``<name>_error``."""

    name: str
    kind: str
    entry: AngleModel
    column: str
    options: tuple = ()

    @property
    def error_column(self) -> str:
        return f"{self.column}_error"

    @property
    def unit(self) -> str:
        return "rad" if self.kind == "angle" else "m"

    @property
    def value_columns(self) -> list:
        """The columns of this model's values (one, except for a ColumnsTask)."""
        return [c for c, _ in self.entry.columns] if self.kind == "columns" else [self.column]

    @property
    def units(self) -> dict:
        return dict(self.entry.columns) if self.kind == "columns" else {self.column: self.unit}


def _known_models() -> list[str]:
    names = list(ANGLE_MODELS)
    for name in HEIGHT_MODELS:
        names.append(HEIGHT_ALIAS if name == "incremental" else f"{HEIGHT_ALIAS}-{name}")
    return names


def _resolve_one(name) -> ModelSpec:
    if isinstance(name, ColumnsTask):
        return ModelSpec(name.name, "columns", name, name.name)
    if name in ANGLE_MODELS:
        return ModelSpec(name, "angle", ANGLE_MODELS[name], f"theta_{name}")
    height = None
    if name == HEIGHT_ALIAS:
        height = "incremental"
    elif name.startswith(HEIGHT_ALIAS + "-") or name.startswith(HEIGHT_ALIAS + "_"):
        height = name[len(HEIGHT_ALIAS) + 1:]
    elif name in HEIGHT_MODELS:
        height = name
    if height is not None and height in HEIGHT_MODELS:
        column = HEIGHT_ALIAS if height == "incremental" else f"{HEIGHT_ALIAS}_{height}"
        return ModelSpec(name, "height", HEIGHT_MODELS[height], column)
    raise ValueError(f"unknown model {name!r} (known: {', '.join(_known_models())})")


def _jsonable_options(name: str, opts: Any) -> tuple:
    if not isinstance(opts, Mapping):
        raise ValueError(f"options for model {name!r} must be a mapping of keyword arguments, got {opts!r}")
    try:
        json.dumps(dict(opts), allow_nan=False)
    except (TypeError, ValueError):
        raise ValueError(f"options for model {name!r} must be numbers, strings or booleans, got {opts!r}") from None
    return tuple(sorted(opts.items()))


def resolve_models(models: str | Sequence[str], options: Mapping[str, Mapping] | None = None) -> list[ModelSpec]:
    """ModelSpecs for ``models`` (names or comma lists), with ``options[name]`` (keyword arguments) attached."""
    if isinstance(models, (str, ColumnsTask)):
        models = [models]
    names = list(dict.fromkeys(p for m in models
                               for p in ([m] if isinstance(m, ColumnsTask) else re.split(r"[,\s]+", str(m))) if p))
    if not names:
        raise ValueError(f"no model given (known: {', '.join(_known_models())})")
    specs = [_resolve_one(n) for n in names]
    names = [s.name for s in specs]
    columns = [c for s in specs for c in (*s.value_columns, s.error_column)]
    if len(set(columns)) != len(columns):
        raise ValueError(f"models {', '.join(names)} name the same model (or column) twice")
    options = dict(options or {})
    unknown = set(options) - set(names)
    if unknown:
        raise ValueError(f"options given for model(s) not in the sweep: {', '.join(sorted(unknown))}")
    return [dataclasses.replace(s, options=_jsonable_options(s.name, options[s.name])) if s.name in options else s
            for s in specs]


@dataclass(frozen=True)
class Plan:
    """An expanded sweep: ``points`` are ``(index, {field: value})`` in sweep order."""

    scene: Scene
    fields: tuple[str, ...]
    points: tuple[tuple[int, dict], ...]
    models: tuple[ModelSpec, ...]
    definition: dict

    @property
    def value_columns(self) -> list[str]:
        return [c for m in self.models for c in (*m.value_columns, m.error_column)]

    @property
    def columns(self) -> list[str]:
        """The columns of a row: index, the varied fields, per model its value and its error, seconds."""
        return ["index", *self.fields, *self.value_columns, "seconds"]

    def units(self) -> dict[str, str]:
        """column -> SI unit ('1' dimensionless, '' for text)."""
        out = {"index": ""}
        out.update({f: format_unit(FIELD_KINDS[f]) or "1" for f in self.fields})
        for m in self.models:
            out.update(m.units)
            out[m.error_column] = ""
        out["seconds"] = "s"
        return out


def _normal(definition: dict) -> dict:
    """The definition as it reads back from JSON (floats round-trip exactly, tuples become lists)."""
    return json.loads(json.dumps(definition))


def _jsonable(value):
    """A scene value for the JSON definition: a finite float as is, inf as "inf", an object (a surface law) by
    its repr."""
    if value is None or (isinstance(value, float) and math.isfinite(value)):
        return value
    return repr(value)


def make_plan(scene: Scene, vary: Mapping[str, Any], models, *, zip: bool = False,
              options: Mapping[str, Mapping] | None = None) -> Plan:
    """Validate and expand a sweep; ValueError (one line) for an unknown field or model, a bad range, ..."""
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a softridge Scene, got {type(scene).__name__}")
    if not isinstance(vary, Mapping) or not vary:
        raise ValueError("vary must be a non-empty mapping {field: values}")
    values: dict[str, list[float]] = {}
    for name, spec in vary.items():
        field = field_name(name)
        if field in values:
            raise ValueError(f"field {field!r} is varied twice")
        values[field] = parse_values(field, spec)
    specs = resolve_models(models, options)
    fields = tuple(values)
    if zip:
        lengths = {f: len(v) for f, v in values.items()}
        if len(set(lengths.values())) > 1:
            raise ValueError("zip needs the same number of values for every field, got "
                             + ", ".join(f"{f}: {n}" for f, n in lengths.items()))
        combos = list(builtins.zip(*values.values()))
    else:
        combos = list(itertools.product(*values.values()))
    points = tuple((i, dict(builtins.zip(fields, c))) for i, c in enumerate(combos))
    base = {f.name: getattr(scene, f.name) for f in dataclasses.fields(scene) if f.name not in values}
    definition = _normal({
        "scene": {k: _jsonable(v) for k, v in base.items()},
        "vary": [[f, v] for f, v in values.items()],  # a list: the order of the fields sets the points' order
        "zip": bool(zip),
        "models": [s.name for s in specs],
        "options": {s.name: dict(s.options) for s in specs if s.options},
        **({"tasks": {s.name: {"function": s.entry.function, "columns": [list(c) for c in s.entry.columns]}
                      for s in specs if s.kind == "columns"}} if any(s.kind == "columns" for s in specs) else {}),
    })
    return Plan(scene, fields, points, tuple(specs), definition)

