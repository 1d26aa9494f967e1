"""Helpers shared by the CLI tests: invoke the typer app in-process, read its CSV, check its JSON schema.

The schema checked by :func:`check_schema` is the one the README documents ("Machine-readable output").
"""

import csv
import io
import json
import math

from typer.testing import CliRunner

import softridge
from softridge.cli import app

runner = CliRunner()

SCENE_FIELDS = {"shear_modulus": "Pa", "thickness": "m", "gamma_s": "N/m", "gamma_l": "N/m", "drop_radius": "m",
                "stretch": "1", "contact_angle": "rad", "gamma_sl": "N/m", "shuttleworth": "1"}


def run(*args):
    """Invoke ``softridge ARGS...`` (arguments converted to str); returns the click Result."""
    return runner.invoke(app, [str(a) for a in args])


def ok(*args):
    """Invoke and require exit code 0; returns stdout."""
    result = run(*args)
    assert result.exit_code == 0, (result.output, result.exception)
    return result.stdout


def read_csv(text):
    """(rows as dicts, the '#' comment lines) of a CSV printed by the CLI."""
    comments = [ln for ln in text.splitlines() if ln.startswith("#")]
    body = "\n".join(ln for ln in text.splitlines() if not ln.startswith("#"))
    return list(csv.DictReader(io.StringIO(body))), comments


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def check_schema(text, command):
    """Parse ``--json`` output strictly and check it against the documented schema; returns the document.

    Top level: softridge (version), command, title, scene, parameters, results, units, summary, notes
    (details optional).  scene: every Scene field as {value: number or null, unit}; a null has a reason.
    parameters: {name: {value, unit}}.  results: a list of dicts; in commands with per-row reasons
    (theta, invert, profile) every null value has its reason in the row's ``reasons``.  units: strings;
    every numeric key of a result row (except the explain assessments, whose units are per quantity)
    has one.  Numbers are finite numbers (strict JSON: no NaN/Infinity, no strings for numbers).
    """
    def no_constants(name):
        raise AssertionError(f"non-finite JSON constant {name}")

    doc = json.loads(text, parse_constant=no_constants)
    required = {"softridge", "command", "title", "scene", "parameters", "results", "units", "summary", "notes"}
    assert required <= set(doc) <= required | {"details"}, set(doc) ^ required
    assert doc["softridge"] == softridge.__version__ and doc["command"] == command
    assert isinstance(doc["title"], str)
    assert set(doc["scene"]) == set(SCENE_FIELDS)
    for name, entry in doc["scene"].items():
        assert entry["unit"] == SCENE_FIELDS[name]
        assert _is_number(entry["value"]) or (entry["value"] is None and entry["reason"]), (name, entry)
    for name, entry in doc["parameters"].items():
        assert set(entry) == {"value", "unit"}, (name, entry)
    assert isinstance(doc["results"], list) and doc["results"]
    assert all(isinstance(u, str) for u in doc["units"].values())
    assert isinstance(doc["summary"], dict)
    assert isinstance(doc["notes"], list) and all(isinstance(n, str) for n in doc["notes"])
    for row in doc["results"]:
        assert isinstance(row, dict)
        if command in ("theta", "invert", "profile"):
            reasons = row["reasons"]
            for key, value in row.items():
                if key == "reasons":
                    continue
                assert value is None or _is_number(value) or isinstance(value, (bool, str)), (key, value)
                assert key in doc["units"], key
                if value is None:
                    assert reasons.get(key), (key, row)
        elif command == "fem":
            for key, value in row.items():
                assert key in doc["units"] and (value is None or _is_number(value) or isinstance(value, bool))
        elif command == "explain":
            assert row["unit"] == doc["units"][row["quantity"]]
    for key in doc["summary"]:
        value = doc["summary"][key]
        if _is_number(value):
            assert key in doc["units"], key
    return doc
