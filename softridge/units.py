"""Parse the quantities a physicist types (``41mN/m``, ``80um``, ``1kPa``, ``90deg``, ``5uL``) into SI.

A bare number is taken as SI (N/m, m, Pa, rad, m^3).  A unit that does not belong to the expected
kind of quantity (``--thickness 41mN/m``) is an error, not a silent conversion.
"""

from __future__ import annotations

import math
import re

__all__ = ["UNITS", "parse_quantity", "format_unit"]

# kind -> {unit spelling: factor to SI}
UNITS: dict[str, dict[str, float]] = {
    "tension": {"N/m": 1.0, "mN/m": 1e-3, "uN/m": 1e-6, "dyn/cm": 1e-3, "J/m2": 1.0, "mJ/m2": 1e-3},
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "nm": 1e-9},
    "modulus": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9},
    "angle": {"rad": 1.0, "deg": math.pi / 180.0, "°": math.pi / 180.0},
    "volume": {"m3": 1.0, "L": 1e-3, "mL": 1e-6, "uL": 1e-9, "nL": 1e-12, "mm3": 1e-9},
    "dimensionless": {"": 1.0},
}
_SI_NAME = {"tension": "N/m", "length": "m", "modulus": "Pa", "angle": "rad", "volume": "m3",
            "dimensionless": ""}
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?inf)\s*(.*?)\s*$")


def _normalise(unit: str) -> str:
    return unit.replace("µ", "u").replace("μ", "u").replace("^", "").replace("³", "3").replace("²", "2")


def parse_quantity(text: str | float, kind: str, name: str = "value") -> float:
    """Convert ``text`` (number with optional unit) to SI for a quantity of the given ``kind``.

    Parameters
    ----------
    text : str or float
        For example ``"41mN/m"``, ``"80 um"``, ``"1.33mm"``, ``"1kPa"``, ``"90deg"``, ``"5uL"``, ``"inf"``.
    kind : {"tension", "length", "modulus", "angle", "volume", "dimensionless"}
    name : str
        The name used in error messages (a CLI flag or a field).

    Raises
    ------
    ValueError
        One line naming ``name``, the text and the accepted units.
    """
    if isinstance(text, bool):  # a TOML ``true`` is not a quantity
        raise ValueError(f"{name}: expected a number, got {text!r}")
    if isinstance(text, (int, float)):
        return float(text)
    units = UNITS[kind]
    match = _NUMBER.match(str(text))
    if match is None:
        raise ValueError(f"{name}: cannot read {text!r} as a number with a unit "
                         f"(accepted units: {', '.join(u for u in units if u) or 'none'})")
    number, unit = match.group(1), _normalise(match.group(2))
    if unit == "":  # a bare number is SI (module docstring)
        return float(number)
    if unit not in units:
        accepted = ", ".join(u for u in units if u) or "none (a pure number)"
        raise ValueError(f"{name}: unknown unit {match.group(2)!r} in {text!r} (accepted: {accepted})")
    return float(number) * units[unit]


def format_unit(kind: str) -> str:
    """The SI unit name of a kind of quantity, for headers and messages."""
    return _SI_NAME[kind]
