"""Parsing of quantities with units (softridge.units).

Reference factors are the SI definitions of each unit, written out here independently of the table in
softridge.units (1 dyn/cm = 1 mN/m = 1 mJ/m^2, 1 uL = 1 mm^3 = 1e-9 m^3, 1 deg = pi/180 rad, ...).
"""

from __future__ import annotations

import math
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from softridge.units import UNITS, format_unit, parse_quantity

SI_FACTOR = {
    "tension": {"N/m": 1.0, "mN/m": 1e-3, "uN/m": 1e-6, "dyn/cm": 1e-3, "J/m2": 1.0, "mJ/m2": 1e-3},
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "nm": 1e-9},
    "modulus": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9},
    "angle": {"rad": 1.0, "deg": math.pi / 180, "°": math.pi / 180},
    "volume": {"m3": 1.0, "L": 1e-3, "mL": 1e-6, "uL": 1e-9, "nL": 1e-12, "mm3": 1e-9},
    "dimensionless": {"": 1.0},
}


def test_every_unit_in_the_table_has_an_independent_reference():
    assert {k: set(v) for k, v in UNITS.items()} == {k: set(v) for k, v in SI_FACTOR.items()}


@pytest.mark.parametrize("kind,unit", [(k, u) for k, units in SI_FACTOR.items() for u in units])
def test_every_unit_parses(kind, unit):
    for number in ("2.5", "3", "1e-2", ".5", "+4.25"):
        for sep in ("", " "):
            if unit == "" and sep:
                continue
            value = parse_quantity(f"{number}{sep}{unit}", kind, "p")
            assert value == pytest.approx(float(number) * SI_FACTOR[kind][unit], rel=1e-15)


@pytest.mark.parametrize("text,kind,expected", [
    ("41mN/m", "tension", 0.041),
    ("21 mN/m", "tension", 0.021),
    ("41 dyn/cm", "tension", 0.041),
    ("80um", "length", 80e-6),
    ("80µm", "length", 80e-6),      # micro sign U+00B5
    ("80μm", "length", 80e-6),      # Greek mu U+03BC
    ("1.33mm", "length", 1.33e-3),
    ("1kPa", "modulus", 1000.0),
    ("90deg", "angle", math.pi / 2),
    ("90°", "angle", math.pi / 2),
    ("1.5rad", "angle", 1.5),
    ("5uL", "volume", 5e-9),
    ("5µL", "volume", 5e-9),
    ("5 mm^3", "volume", 5e-9),
    ("5mm³", "volume", 5e-9),
    ("0.041", "tension", 0.041),     # bare numbers are SI
    ("8e-5", "length", 8e-5),
    ("1000", "modulus", 1000.0),
    ("1.2", "dimensionless", 1.2),
    ("inf", "length", math.inf),
    ("  2mm  ", "length", 2e-3),
])
def test_examples(text, kind, expected):
    assert parse_quantity(text, kind, "p") == pytest.approx(expected, rel=1e-15)


def test_numbers_pass_through_as_si():
    assert parse_quantity(0.041, "tension", "gamma_l") == 0.041
    assert parse_quantity(3, "length", "thickness") == 3.0
    assert isinstance(parse_quantity(3, "length", "thickness"), float)


@pytest.mark.parametrize("text,kind", [
    ("41mN/m", "length"), ("80um", "tension"), ("1kPa", "angle"), ("90deg", "modulus"),
    ("5uL", "length"), ("1.33mm", "volume"), ("1mm", "dimensionless"), ("2kpa", "modulus"),
    ("5 uL uL", "volume"), ("1e", "length"),
])
def test_wrong_unit_for_kind(text, kind):
    with pytest.raises(ValueError, match=r"^thickness: unknown unit") as info:
        parse_quantity(text, kind, "thickness")
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("text", ["", "abc", "mm", "nan", "1..2mm", "--1mm", "one mm", None, [1.0], True, False])
def test_garbage(text):
    with pytest.raises(ValueError, match=r"^gamma_s: ") as info:
        parse_quantity(text, "tension", "gamma_s")
    assert "\n" not in str(info.value)


@settings(max_examples=300, deadline=None)
@given(text=st.text(max_size=12), kind=st.sampled_from(sorted(UNITS)))
def test_any_text_gives_a_float_or_a_named_value_error(text, kind):
    try:
        value = parse_quantity(text, kind, "the_param")
    except ValueError as exc:
        assert str(exc).startswith("the_param: ")
    else:
        assert isinstance(value, float)


@settings(max_examples=100, deadline=None)
@given(x=st.floats(allow_nan=False, allow_infinity=False), kind=st.sampled_from(sorted(SI_FACTOR)))
def test_round_trip_of_repr_with_each_unit(x, kind):
    for unit, factor in SI_FACTOR[kind].items():
        assert parse_quantity(f"{x!r}{unit}", kind, "p") == pytest.approx(x * factor, rel=1e-15, abs=1e-300)


def test_format_unit():
    assert [format_unit(k) for k in ("tension", "length", "modulus", "angle", "volume")] == \
        ["N/m", "m", "Pa", "rad", "m3"]
    assert re.fullmatch("", format_unit("dimensionless"))
