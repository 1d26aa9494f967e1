"""The typer CLI (softridge.cli, softridge.commands): outputs agree with the API; input syntax, errors, cold imports.

References: the API functions (softridge.nonlinear_approx, softridge.inverse), numpy.linspace for ranges, the
Xu et al. closed forms (see tests/test_inverse.py), the PNG file signature.
"""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from softridge import PAPER_SCENE
from softridge import nonlinear_approx as na
from softridge.commands._support import expand_variadic, parse_stretches
from softridge.inverse import surface_energy_from_angle

from cli_helpers import check_schema, ok, read_csv, run



def keys(doc):
    """The value keys of the first result row of a JSON document (without 'reasons')."""
    return [k for k in doc["results"][0] if k != "reasons"]


def api_row(scene, lam):
    s = scene.replace(stretch=lam)
    out = {"linear": math.degrees(na.linear_angle(s)), "approx": math.degrees(na.opening_angle(s))}
    try:
        out["neumann"] = math.degrees(na.neumann_angle(s))
    except ValueError:
        out["neumann"] = None
    return out


def parse_table(text):
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    header = lines[0].split()
    rows = [ln.split() for ln in lines[1:]]
    return header, rows


def test_table_default_scene_agrees_with_api():
    """Default: PAPER_SCENE, stretches 1:1.5:6, columns nonlinear (tip, +-, at 1 um, +-), then approx/linear/neumann,
    in degrees (header says deg).  References: softridge.fast_nonlinear.predict and the closed forms."""
    from softridge.fast_nonlinear import OutOfDomain, predict

    text = ok("theta")
    assert "[deg]" in text.splitlines()[1]
    header, rows = parse_table(text)
    assert header[0] == "stretch" and len(rows) == 6
    assert " ".join(header[1:]) == ("nonlinear [deg] +- [deg] nonlinear@1um [deg] +- [deg] approx [deg] linear [deg] "
                                    "neumann [deg]")
    names = ["approx", "linear", "neumann"]
    for row, lam in zip(rows, np.linspace(1, 1.5, 6)):
        assert float(row[0]) == pytest.approx(lam, abs=1e-4)
        ref = api_row(PAPER_SCENE, lam)
        for name, cell in zip(names, row[-3:]):
            assert float(cell) == pytest.approx(ref[name], abs=1e-4)
        try:
            p = predict(PAPER_SCENE.replace(stretch=lam))
        except OutOfDomain:  # outside the table: the cells say so
            assert " ".join(row[1:-3]) == "out of domain - out of domain -"
            continue
        shown = [math.degrees(v) for v in (p.theta, p.error["theta"], p.angle_at(1e-6), p.angle_error(1e-6))]
        assert [float(c) for c in row[1:5]] == pytest.approx(shown, abs=1e-4)


def test_json_and_csv_agree_with_api_and_with_each_other():
    args = ["theta", "--stretch", "0.95", "1", "1.37", "--gamma-l", "41mN/m", "--gamma-s", "24mN/m"]
    scene = PAPER_SCENE.replace(gamma_l=41e-3, gamma_s=24e-3)
    doc = check_schema(ok(*args, "--json"), "theta")
    assert doc["units"]["approx"] == "deg" and doc["scene"]["gamma_l"]["value"] == pytest.approx(41e-3)
    assert keys(doc) == ["stretch", "nonlinear", "nonlinear_error", "nonlinear_1um", "nonlinear_1um_error", "approx",
                         "linear", "neumann"]
    rows, _ = read_csv(ok(*args, "--csv"))
    assert len(rows) == len(doc["results"]) == 3
    for jrow, crow, lam in zip(doc["results"], rows, (0.95, 1.0, 1.37)):
        ref = api_row(scene, lam)
        assert jrow["stretch"] == float(crow["stretch"]) == lam
        for name in ("approx", "linear", "neumann"):
            assert jrow[name] == pytest.approx(ref[name], rel=1e-14)
            assert float(crow[f"{name}_deg"]) == jrow[name]
        for name in ("nonlinear", "nonlinear_error", "nonlinear_1um", "nonlinear_1um_error"):
            assert (crow[f"{name}_deg"] == "") if jrow[name] is None else (float(crow[f"{name}_deg"]) == jrow[name])


def test_radians_and_model_subset():
    doc = check_schema(ok("theta", "--stretch", "1.2", "--radians", "--model", "linear,approx", "--json"), "theta")
    assert doc["units"]["approx"] == doc["units"]["linear"] == "rad"
    assert keys(doc) == ["stretch", "linear", "approx"]
    s = PAPER_SCENE.replace(stretch=1.2)
    assert doc["results"][0]["approx"] == pytest.approx(na.opening_angle(s), rel=1e-15)
    text = ok("theta", "--stretch", "1.2", "--radians", "--model", "neumann")
    assert "neumann [rad]" in text and "approx" not in text.splitlines()[1]


def test_stretch_syntax():
    """Lists and start:stop:n ranges (inclusive, numpy.linspace), mixed, after one flag or several."""
    doc = json.loads(ok("theta", "--stretch", "1:1.5:11", "--json"))
    assert [r["stretch"] for r in doc["results"]] == pytest.approx(np.linspace(1, 1.5, 11), abs=1e-15)
    doc = json.loads(ok("theta", "--stretch", "1", "1.1", "--json", "--stretch", "1.2:1.3:2", "0.9"))
    assert [r["stretch"] for r in doc["results"]] == pytest.approx([1, 1.1, 1.2, 1.3, 0.9])
    assert parse_stretches(["2:2:1"]) == [2.0]
    assert expand_variadic(["--stretch", "1", "2", "--json", "--model", "a", "b"], ["--stretch", "--model"]) == \
        ["--stretch", "1", "--stretch", "2", "--json", "--model", "a", "--model", "b"]
    assert expand_variadic(["--stretch=1", "2", "-0.5", "--", "3"], ["--stretch"]) == \
        ["--stretch=1", "--stretch", "2", "--stretch", "-0.5", "--", "3"]


def test_units_and_volume_flags():
    """--mu 1kPa --thickness 80um --radius 1.33mm --contact-angle 60deg reach the scene; --volume replaces --radius."""
    doc = json.loads(ok("theta", "--stretch", "1", "--json", "--mu", "2kPa", "--thickness", "inf",
                        "--radius", "1.33mm", "--contact-angle", "60deg", "--gamma-l", "0.041"))
    sc = {k: v["value"] for k, v in doc["scene"].items()}
    assert sc["shear_modulus"] == 2000.0 and sc["thickness"] is None and sc["gamma_l"] == 0.041
    assert "half-space" in doc["scene"]["thickness"]["reason"]
    assert sc["drop_radius"] == pytest.approx(1.33e-3) and sc["contact_angle"] == pytest.approx(math.pi / 3)
    # alpha = 60 deg: Young's gamma_SL = gamma_s - gamma_l cos(alpha) under the drop (nonlinear_approx.linear_angle)
    assert doc["results"][0]["linear"] == pytest.approx(
        180 - math.degrees(2 * 0.041 * math.sin(math.pi / 3) / (2 * 0.03 - 0.041 * math.cos(math.pi / 3))))
    doc = json.loads(ok("theta", "--stretch", "1", "--json", "--volume", "5uL"))
    assert doc["scene"]["drop_radius"]["value"] == pytest.approx(PAPER_SCENE.drop_radius, rel=1e-12)


def test_scene_toml(tmp_path):
    """--scene FILE.toml sets the scene (and the default stretch); flags override it."""
    f = tmp_path / "s.toml"
    f.write_text('[scene]\nshear_modulus = "3kPa"\nthickness = "40um"\ngamma_s = "24mN/m"\n'
                 'gamma_l = "41mN/m"\ndrop_radius = "1mm"\nstretch = 1.25\n')
    doc = json.loads(ok("theta", "--scene", f, "--json"))
    assert doc["scene"]["gamma_s"]["value"] == pytest.approx(24e-3) and doc["scene"]["shear_modulus"]["value"] == 3000.0
    assert [r["stretch"] for r in doc["results"]] == [1.25]
    scene = PAPER_SCENE.replace(shear_modulus=3e3, thickness=40e-6, gamma_s=24e-3, gamma_l=41e-3, drop_radius=1e-3)
    assert doc["results"][0]["approx"] == pytest.approx(api_row(scene, 1.25)["approx"], rel=1e-14)
    doc = json.loads(ok("theta", "--scene", f, "--gamma-s", "30mN/m", "--stretch", "1", "--json"))
    assert doc["scene"]["gamma_s"]["value"] == pytest.approx(30e-3)
    assert doc["scene"]["gamma_l"]["value"] == pytest.approx(41e-3)


def test_neumann_na_in_default_table():
    """gamma_l > 2 gamma_s: the default table prints n/a (JSON null) for Neumann with a note; --model neumann fails."""
    text = ok("theta", "--stretch", "1", "--gamma-l", "70mN/m")
    assert "n/a" in text and "no Neumann triangle" in text
    doc = json.loads(ok("theta", "--stretch", "1", "--gamma-l", "70mN/m", "--json"))
    assert doc["results"][0]["neumann"] is None and doc["notes"]
    # approx below the zero-tension stretch: n/a by default (explicit --model approx is an error, see BAD_INPUTS)
    doc = json.loads(ok("theta", "--stretch", "0.8", "1", "--json"))
    assert doc["results"][0]["approx"] is None and doc["results"][1]["approx"] is not None
    assert any("approx n/a at stretch 0.8" in n for n in doc["notes"])


def test_invert_agrees_with_api_and_xu_numbers():
    """softridge invert --theta 91.2deg --gamma-l 41mN/m: Neumann 29.300, linear/approx 26.454 mN/m (closed forms)."""
    text = ok("invert", "--theta", "91.2deg", "--gamma-l", "41mN/m")
    header, rows = parse_table(text)
    assert header == ["stretch", "approx", "[mN/m]", "linear", "[mN/m]", "neumann", "[mN/m]"]
    values = dict(zip(["approx", "linear", "neumann"], map(float, rows[0][1:])))
    assert values["neumann"] == pytest.approx(41 / (2 * math.sin(math.radians(44.4))), abs=1e-3)
    assert values["linear"] == pytest.approx(41 / math.radians(88.8), abs=1e-3) == values["approx"]
    doc = json.loads(ok("invert", "--theta", "1.6", "--gamma-l", "41mN/m", "--stretch", "1", "1.2", "--json"))
    for row in doc["results"]:
        for model in ("approx", "linear", "neumann"):
            ref = surface_energy_from_angle(1.6, 41e-3, row["stretch"], model=model) * 1e3
            assert row[model] == pytest.approx(ref, rel=1e-14)
    # the approx model cannot reach 91.2 deg at lam = 1.5: n/a in the default listing
    doc = json.loads(ok("invert", "--theta", "91.2deg", "--gamma-l", "41mN/m", "--stretch", "1.5", "--json"))
    assert doc["results"][0]["approx"] is None and "attainable" in doc["notes"][0]


BAD_INPUTS = [
    ("theta", "--stretch", "0.6"),                          # below the Biot point
    ("theta", "--stretch", "0"),
    ("theta", "--mu", "-1kPa"),                             # negative modulus
    ("theta", "--mu", "0"),
    ("theta", "--thickness", "-80um"),                      # negative length
    ("theta", "--radius", "0mm"),
    ("theta", "--gamma-l", "41kPa"),                        # wrong unit for the quantity
    ("theta", "--thickness", "80parsec"),                   # unknown unit
    ("theta", "--mu", "soft"),                              # not a number
    ("theta", "--stretch", "1:2"),                          # bad range
    ("theta", "--stretch", "1:2:x"),
    ("theta", "--contact-angle", "180deg"),
    ("theta", "--radius", "1mm", "--volume", "5uL"),
    ("theta", "--json", "--csv"),
    ("theta", "--model", "neumann", "--gamma-l", "70mN/m"),  # explicit Neumann without a triangle
    ("theta", "--model", "approx", "--stretch", "0.8"),     # explicit approx below the zero-tension stretch
    ("theta", "--model", "fancy"),                          # unknown model
    ("theta", "--fem-refinement", "2"),                     # refinement without the fem model
    ("theta", "--model", "fem", "--fem-refinement", "0"),   # refinement < 1
    ("theta", "--model", "fem", "--fem-refinement", "fine"),
    ("theta", "--scene", "/nonexistent/scene.toml"),        # missing scene file
    ("invert", "--theta", "10deg", "--gamma-l", "41mN/m", "--stretch", "3", "--model", "approx"),  # unattainable
    ("invert", "--theta", "190deg"),
    ("invert", "--theta", "91.2deg", "--gamma-l", "0"),
    ("invert", "--theta", "91.2km"),
    ("invert", "--theta", "91.2deg", "--fem-refinement", "1"),  # refinement without the fem model
]


@pytest.mark.parametrize("args", BAD_INPUTS, ids=[" ".join(a[1:]) for a in BAD_INPUTS])
def test_bad_input_one_line_exit_2(args):
    result = run(*args)
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert "Traceback" not in result.output


def test_bad_toml_and_unknown_option(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("gamma_s = [1, \n")
    result = run("theta", "--scene", f)
    assert result.exit_code == 2 and len(result.stderr.splitlines()) == 1 and "TOML" in result.stderr
    result = run("theta", "--bogus")
    assert result.exit_code == 2 and "No such option" in result.stderr and "Traceback" not in result.output


def test_plot_writes_png(tmp_path):
    out = tmp_path / "theta.png"
    ok("theta", "--stretch", "1:1.5:6", "--plot", out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 5000


def test_cold_theta_imports_nothing_heavy():
    """A fresh `softridge theta` imports neither numba, scipy (sparse or optimize), matplotlib, the FEM, rich
    (progress displays import it on slow paths only) nor the standalone click (typer brings its own)."""
    code = ("import sys\nfrom softridge.cli import app\n"
            "try:\n    app(['theta', '--stretch', '1', '1.2'])\nexcept SystemExit as e:\n    assert e.code in (0, None)\n"
            "heavy = [m for m in ('numba', 'scipy', 'scipy.sparse', 'matplotlib', 'softridge.fem', 'softridge.kernels',"
            " 'rich', 'click')"
            " if m in sys.modules]\nprint('HEAVY', heavy)\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().splitlines()[-1] == "HEAVY []"


def test_python_dash_m():
    proc = subprocess.run([sys.executable, "-m", "softridge", "theta", "--stretch", "1", "--csv"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    rows, _ = read_csv(proc.stdout)
    assert float(rows[0]["linear_deg"]) == pytest.approx(math.degrees(na.linear_angle(PAPER_SCENE)), rel=1e-15)


def test_theta_columns_follow_the_inverse_registries(monkeypatch):
    """A model registered in softridge.inverse is a column of `softridge theta` (opt-in if not default)."""
    from softridge import inverse

    monkeypatch.setitem(inverse.ANGLE_MODELS, "right", inverse.AngleModel("right", lambda s: math.pi / 2,
                                                                          default=False))
    doc = json.loads(ok("theta", "--model", "right,linear", "--stretch", "1", "--json"))
    assert doc["results"][0]["right"] == 90.0
    assert doc["results"][0]["linear"] == pytest.approx(math.degrees(na.linear_angle(PAPER_SCENE)), rel=1e-15)
    assert "right" not in keys(json.loads(ok("theta", "--stretch", "1", "--json")))


def test_support_module_imports_no_command():
    """softridge.commands._support (shared by every command) imports neither softridge.cli nor a command."""
    import ast
    from pathlib import Path

    import softridge.commands._support as support

    tree = ast.parse(Path(support.__file__).read_text())
    targets = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = "." * node.level + (node.module or "")
            targets += [base] if node.module else [base + a.name for a in node.names]
    assert "..scene" in targets  # the walk sees the relative imports
    commands = ("theta", "invert", "profile", "explain", "fem")
    bad = [t for t in targets if "cli" in t.split(".") or t.lstrip(".") in commands or "commands" in t]
    assert not bad
