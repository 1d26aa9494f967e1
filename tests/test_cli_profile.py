"""``softridge profile`` and the ``height`` column of ``softridge theta`` (softridge/commands/profile.py, theta.py).

References: the API ``softridge.incremental.profile`` / ``ridge_height`` (the CLI must print what the API
returns, in the units its headers state); ``numpy.linspace`` for the point grid; the linear-theory angle
pi - gamma_l sin(alpha)/gamma_s (closed form, paper below eq. (solution)); two exact properties of
eq. (solution) that hold whatever the quadrature: zeta is proportional to gamma_l, and zeta is unchanged
when every length (H, rho, r') and gamma_s are scaled by the same factor (substitute s -> s/k in the
integral); the PNG file signature.
"""

import json
import math

import numpy as np
import pytest

from softridge import PAPER_SCENE
from softridge.incremental import profile, ridge_height

from cli_helpers import check_schema, ok, run
from cli_helpers import read_csv as read_cli_csv

RHO = PAPER_SCENE.drop_radius


def read_csv(text):
    """Numeric columns of the CLI's CSV as arrays (the '#' header lines and the n/a-reason column skipped)."""
    rows, _ = read_cli_csv(text)
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "na_reason"}


def test_csv_units_and_values_agree_with_api():
    """CSV header names the units (um); r' = linspace over --range in rho; zeta/error = API x 1e6."""
    data = read_csv(ok("profile", "--points", 7, "--range", "0:3", "--csv"))
    assert set(data) == {"r_um", "r_over_rho", "zeta_um", "error_um"}
    r = np.linspace(0.0, 3.0 * RHO, 7)
    np.testing.assert_allclose(data["r_um"], r * 1e6, rtol=1e-15)
    np.testing.assert_allclose(data["r_over_rho"], np.linspace(0, 3, 7), rtol=1e-15, atol=1e-15)
    api = profile(PAPER_SCENE, r, rtol=1e-9)
    np.testing.assert_allclose(data["zeta_um"], api.zeta * 1e6, rtol=1e-13, atol=1e-20)
    np.testing.assert_allclose(data["error_um"], api.error * 1e6, rtol=1e-13)
    assert data["zeta_um"][2] > 1.0  # r' = rho: the ridge, ~12 um


def test_json_summary_agrees_with_api_and_linear_angle():
    """JSON: units, summary (height = ridge_height, theta = pi - gamma_l/gamma_s), rows equal to the CSV's."""
    args = ("profile", "--points", 5, "--range", "0.5:1.5", "--stretch", "1.5")
    doc = check_schema(ok(*args, "--json"), "profile")
    scene = PAPER_SCENE.replace(stretch=1.5)
    assert {k: doc["units"][k] for k in ("r", "zeta", "error")} == {"r": "um", "zeta": "um", "error": "um"}
    assert doc["scene"]["stretch"]["value"] == 1.5
    s = doc["summary"]
    assert doc["units"]["height"] == "um" and doc["units"]["theta"] == "deg"
    assert s["height"] == pytest.approx(ridge_height(scene) * 1e6, rel=1e-9)
    assert s["theta"] == pytest.approx(math.degrees(math.pi - 48e-3 / 30e-3), abs=1e-6)
    assert s["slope_inner"] - s["slope_outer"] == pytest.approx(48e-3 / 30e-3, rel=1e-8)
    assert any("tangential" in item for item in s["neglected"])
    data = read_csv(ok(*args, "--csv"))
    np.testing.assert_array_equal([row["zeta"] for row in doc["results"]], data["zeta_um"])
    np.testing.assert_array_equal([row["r"] for row in doc["results"]], data["r_um"])


def test_default_table_has_summary_and_short_table():
    """Default output: height/slopes/theta/neglected lines, then a short table including the tip row."""
    text = ok("profile")
    height_line = next(ln for ln in text.splitlines() if ln.startswith("ridge height"))
    assert float(height_line.split()[-4]) == pytest.approx(ridge_height(PAPER_SCENE) * 1e6, abs=2e-6)
    assert "2000 on r'" in text and text.count("neglected:") >= 2 and "theta" in text
    table = [ln.split() for ln in text.splitlines() if ln and ln[0] in " 0123456789" and not ln.startswith("#")]
    rows = [t for t in table if len(t) == 4 and t[0][0].isdigit()]
    assert 10 <= len(rows) <= 14
    assert any(abs(float(t[1]) - 1.0) < 1e-3 for t in rows)  # the point nearest the tip


def test_range_with_length_units():
    """--range with units: the interval in metres, not in units of rho."""
    data = read_csv(ok("profile", "--points", 3, "--range", "1.3mm:1400um", "--csv"))
    np.testing.assert_allclose(data["r_um"], [1300.0, 1350.0, 1400.0], rtol=1e-14)


def test_exact_properties_linearity_and_scale_invariance():
    """zeta is proportional to gamma_l; scaling H, rho and gamma_s by k leaves zeta(r'/rho) unchanged."""
    base = read_csv(ok("profile", "--points", 4, "--range", "0.5:2", "--csv"))["zeta_um"]
    half = read_csv(ok("profile", "--points", 4, "--range", "0.5:2", "--csv", "--gamma-l", "24mN/m"))["zeta_um"]
    np.testing.assert_allclose(half, 0.5 * base, rtol=1e-8)
    k = 2.5
    scaled = read_csv(ok("profile", "--points", 4, "--range", "0.5:2", "--csv", "--thickness", f"{80 * k}um",
                         "--radius", f"{RHO * k}", "--gamma-s", f"{30 * k}mN/m"))["zeta_um"]
    np.testing.assert_allclose(scaled, base, rtol=1e-8, atol=1e-9 * np.max(np.abs(base)))


def test_half_space_flag_equals_infinite_thickness():
    a = read_csv(ok("profile", "--points", 3, "--csv", "--half-space"))["zeta_um"]
    b = read_csv(ok("profile", "--points", 3, "--csv", "--thickness", "inf"))["zeta_um"]
    c = read_csv(ok("profile", "--points", 3, "--csv"))["zeta_um"]
    np.testing.assert_allclose(a, b, rtol=1e-12)
    assert abs(a[1] - c[1]) > 1e-3 * abs(c[1])  # the 80 um layer is not a half-space


def test_scene_file(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('[scene]\nshear_modulus = "2kPa"\nthickness = "40um"\ngamma_s = "20mN/m"\ngamma_l = "10mN/m"\n'
                 'drop_radius = "1mm"\nstretch = 1.2\n')
    doc = json.loads(ok("profile", "--scene", f, "--points", 3, "--json"))
    from softridge import Scene

    scene = Scene(2e3, 40e-6, 20e-3, 10e-3, 1e-3, stretch=1.2)
    assert doc["scene"]["stretch"]["value"] == 1.2
    assert doc["summary"]["height"] == pytest.approx(ridge_height(scene) * 1e6, rel=1e-9)


def test_plot_writes_png(tmp_path):
    out = tmp_path / "profile.png"
    ok("profile", "--points", 50, "--plot", out, "--window", 10)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 20000


@pytest.mark.parametrize("args", [
    ("--points", "-5"), ("--points", "1"), ("--points", "many"),
    ("--range", "3:1"), ("--range", "-1:2"), ("--range", "0:x"), ("--range", "1mm:3"), ("--range", "0:3:5"),
    ("--range", "1kPa:2kPa"), ("--radius", "5kPa"), ("--gamma-s", "30mm"),
    ("--stretch", "0.6"), ("--stretch", "0.66614"), ("--rtol", "1"), ("--rtol", "0"), ("--rtol", "1e-13"), ("--json", "--csv"),
    ("--gamma-l", "0"), ("--window", "-1", "--plot", "x.png"), ("--plot", "/nonexistent_dir/x.png"),
])
def test_bad_input_is_one_line_and_exit_2(args):
    result = run("profile", "--points", 3, *args)
    assert result.exit_code == 2, (args, result.output)
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), (args, result.stderr)


def test_rtol_range_is_the_api_range():
    """The CLI serves exactly incremental.profile's rtol range [RTOL_MIN, RTOL_MAX]: its lower end works and
    agrees with the API at that rtol; below it is refused (the test above)."""
    from softridge.incremental import RTOL_MIN

    data = read_csv(ok("profile", "--points", 3, "--range", "0:3", "--rtol", f"{RTOL_MIN:g}", "--csv"))
    api = profile(PAPER_SCENE, np.linspace(0.0, 3.0 * RHO, 3), rtol=RTOL_MIN)
    np.testing.assert_allclose(data["zeta_um"], api.zeta * 1e6, rtol=1e-13, atol=1e-20)


def test_theta_height_column_is_opt_in_and_agrees_with_api():
    """`theta --model height` prints ridge_height in um; the default theta table has no height column."""
    assert "height" not in ok("theta", "--stretch", "1", "--csv").splitlines()[0]
    data = read_csv(ok("theta", "--model", "linear,height", "--stretch", "1", "1.5", "--csv"))
    np.testing.assert_allclose(data["height_um"],
                               [ridge_height(PAPER_SCENE.replace(stretch=s)) * 1e6 for s in (1.0, 1.5)], rtol=1e-12)


def test_invert_height_round_trip():
    """invert --height ridge_height(scene) recovers the scene's gamma_s (30 mN/m) at each stretch."""
    heights = {lam: float(ridge_height(PAPER_SCENE.replace(stretch=lam))) for lam in (1.0, 1.5)}
    for lam, d in heights.items():
        data = read_csv(ok("invert", "--height", f"{d * 1e6!r}um", "--stretch", lam, "--csv"))
        assert data["incremental_mNperm"][0] == pytest.approx(30.0, rel=1e-6)
        assert data["theta_linear_deg"][0] == pytest.approx(math.degrees(math.pi - 48 / 30), rel=1e-6)
    # 100 um needs gamma_s below what the quadrature resolves (the height grows only like log(1/gamma_s))
    for args in (("--height", "3um", "--theta", "90deg"), ("--height", "100um"), ("--height", "-3um"),
                 ("--height", "3kPa"), ("--height", "3um", "--model", "linear")):
        result = run("invert", *args)
        assert result.exit_code == 2 and len(result.stderr.splitlines()) == 1, (args, result.stderr)
