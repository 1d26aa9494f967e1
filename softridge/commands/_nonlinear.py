"""The fast nonlinear model (:mod:`softridge.fast_nonlinear`) as columns of a CLI table.

One :func:`softridge.fast_nonlinear.predict` per scene gives every column: the tip angle ``nonlinear``, the angle
seen at each observation distance delta (``nonlinear_1um``: :meth:`Prediction.angle_at`, the chords to the
surface points at distance delta from the deformed tip, as ``FemResult.angle_at``), each followed by its
stated error (``nonlinear_error``, ``nonlinear_1um_error``: ``Prediction.error["theta"]`` and
``Prediction.angle_error(delta)``).  Outside the model's domain (``OutOfDomain``) a cell is None with the
model's message as its reason, the table prints ``out of domain`` there, and one note per distinct message
names the parameter, its range and the FEM command that covers the scene instead.  Never a NaN: a non-finite
value is None with a reason.  The model is imported when a table asks for it (it imports neither numba,
scipy nor the FEM).
"""

from __future__ import annotations

import math
import re

from ._support import OutputColumn, length_label

__all__ = ["NAME", "OUT_OF_DOMAIN", "value_key", "error_key", "columns", "evaluate", "describe", "short"]

NAME = "nonlinear"
OUT_OF_DOMAIN = "out of domain"
"""What a table cell says where the scene (or delta) lies outside the fast model's domain."""
_FEM_ADVICE = re.compile(r";?\s*use the FEM \(softridge\.fem\.solve\) there\.?$")  # the CLI names the command



def fem_hint(scene, at: str = "") -> str:
    """What to run where the fast model has no answer: the FEM command (which needs a finite layer)."""
    if not math.isfinite(scene.thickness):
        return "the FEM needs a finite layer: run softridge fem with --thickness (seconds per solve)"
    return f"run: softridge fem --stretch {scene.stretch:g}{at} (same scene flags; seconds per solve)"

def short(message: str) -> str:
    """A refusal without the library's advice to use softridge.fem.solve (the CLI names the command instead)."""
    return _FEM_ADVICE.sub("", " ".join(str(message).split()))


_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")  # refusals that differ only in numbers: one note


def value_key(delta: float | None) -> str:
    """Result key of the tip angle (``delta=None``) or of the angle at ``delta`` (m): ``nonlinear_1um``."""
    return NAME if delta is None else f"{NAME}_{length_label(delta)}"


def error_key(delta: float | None) -> str:
    return value_key(delta) + "_error"


def columns(deltas, unit: str, decimals: int) -> list[OutputColumn]:
    """The output columns: tip angle, its error, then the angle at each delta and its error."""
    out = []
    for delta in (None, *deltas):
        label = NAME if delta is None else f"{NAME}@{length_label(delta)}"
        out += [OutputColumn(value_key(delta), label, unit, decimals), OutputColumn(error_key(delta), "+-", unit,
                                                                                   decimals)]
    return out


def _finite(value, what):
    value = float(value)
    if not math.isfinite(value):
        raise ArithmeticError(f"the fast nonlinear model returned {value!r} for the {what}")
    return value


def evaluate(scenes, deltas, *, radians: bool = False, point_label=lambda s: f"{s.stretch:g}"):
    """(values, reasons, cell_text, notes) of the nonlinear columns for each scene.

    ``values[i]``: {key: angle in deg (rad with ``radians``) or None}; ``reasons[i]``: why a None is None;
    ``cell_text[i]``: ``out of domain`` (value) and ``-`` (its error) where the model refused; ``notes``: one
    line per distinct refusal (where, the model's message, and the ``softridge fem`` command to run instead).
    """
    from ..fast_nonlinear import OutOfDomain, predict

    convert = float if radians else math.degrees
    values, reasons, texts = [], [], []
    refused: dict[str, list] = {}  # message (numbers masked) -> [first message, scenes]
    others: dict[str, list] = {}

    def refuse(row, why, text, delta, exc, out_of_domain):
        message = " ".join(str(exc).split()) or type(exc).__name__
        for key in (value_key(delta), error_key(delta)):
            row[key] = None
            why[key] = message
        if out_of_domain:
            text[value_key(delta)], text[error_key(delta)] = OUT_OF_DOMAIN, "-"
        group = (refused if out_of_domain else others).setdefault(_NUMBER.sub("#", message), [message])
        if scene not in group[1:]:
            group.append(scene)

    for scene in scenes:
        row, why, text = {}, {}, {}
        try:
            pred = predict(scene)
        except OutOfDomain as exc:
            for delta in (None, *deltas):
                refuse(row, why, text, delta, exc, True)
            pred = None
        except (ValueError, ArithmeticError, OSError) as exc:  # OSError: the shipped table cannot be read
            for delta in (None, *deltas):
                refuse(row, why, text, delta, exc, False)
            pred = None
        if pred is not None:
            for delta in (None, *deltas):
                try:
                    if delta is None:
                        v, e = _finite(pred.theta, "tip angle"), _finite(pred.error["theta"], "tip angle's error")
                    else:
                        v = _finite(pred.angle_at(delta), f"angle at {length_label(delta)}")
                        e = _finite(pred.angle_error(delta), f"error of the angle at {length_label(delta)}")
                except OutOfDomain as exc:
                    refuse(row, why, text, delta, exc, True)
                    continue
                except (ValueError, ArithmeticError) as exc:
                    refuse(row, why, text, delta, exc, False)
                    continue
                row[value_key(delta)], row[error_key(delta)] = convert(v), convert(e)
        values.append(row)
        reasons.append(why)
        texts.append(text)
    at = (" --delta " + " ".join(length_label(d) for d in deltas)) if deltas else ""
    notes = []
    for message, *where in refused.values():
        notes.append(f"{NAME} {OUT_OF_DOMAIN} at stretch {', '.join(point_label(s) for s in where)}: {short(message)}; "
                     + fem_hint(where[0], at))
    for message, *where in others.values():
        notes.append(f"{NAME} n/a at stretch {', '.join(point_label(s) for s in where)}: {message}")
    return values, reasons, texts, notes


def describe(deltas) -> str:
    """One note saying what the nonlinear columns are."""
    at = ", ".join(length_label(d) for d in deltas)
    seen = f" and the angle seen at {at} from it" if deltas else ""
    return (f"{NAME}: the fast model of the full nonlinear problem (softridge.fast_nonlinear), the tip angle{seen}, "
            f"+- its stated error (from held-out FEM solves); approx, linear, neumann: tip angles of the closed forms")
