"""The fast nonlinear model in the CLI: `theta`'s default columns, `--at`, out-of-domain cells, `invert --model
nonlinear`, `explain`'s recommendation.

References: softridge.fast_nonlinear.predict / opening_angle themselves (the CLI must print what the API says,
converted to deg); the model's own DOMAIN and OutOfDomain messages (a scene outside is built from DOMAIN); a
central finite difference of the model for the gamma_s interval of invert; the model ladder of
softridge.effects for the recommendation.
"""

import json
import math

import pytest

from softridge import PAPER_SCENE
from softridge import fast_nonlinear as fn
from softridge import nonlinear_approx as na
from softridge.commands._nonlinear import short
from softridge.effects import MODEL_LADDER
from softridge.inverse import surface_energy_from_angle, surface_energy_from_height

from cli_helpers import check_schema, ok, read_csv, run

S = PAPER_SCENE


def _clamp(lam):
    lo, hi = fn.DOMAIN["stretch"]
    return min(max(lam, lo), hi)


def _inside(lam=1.0):
    """The paper's scene inside the fast model's domain: gamma_l/2gamma_s = 0.8 (or 0.02 below the domain's top),
    lam clamped to the domain's stretch range."""
    q = min(0.8, fn.DOMAIN["gamma_l/2gamma_s"][1] - 0.02)
    return S.replace(gamma_l=2 * q * S.gamma_s, stretch=_clamp(lam))


IN = _inside()
IN_FLAGS = ["--gamma-l", f"{IN.gamma_l * 1e3!r}mN/m"]
LAMS = sorted({_clamp(1.0), _clamp(1.5)})


def _outside_stretch():
    """A stretch just beyond the fast model's stretch range (its upper end; the lower one may be below Biot)."""
    lo, hi = fn.DOMAIN["stretch"]
    return hi + 0.25


def _one_error_line(result):
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert result.exit_code == 2, result.output
    assert len(lines) == 1 and lines[0].startswith("error:") and "Traceback" not in result.output, result.output
    return lines[0]


def test_theta_json_default_nonlinear_fields_agree_with_predict():
    """Default JSON: nonlinear (tip), nonlinear_error, nonlinear_1um, nonlinear_1um_error in deg, = predict."""
    doc = check_schema(ok("theta", "--stretch", *LAMS, *IN_FLAGS, "--json"), "theta")
    assert doc["parameters"]["at"] == {"value": [1.0], "unit": "um"}
    for key in ("nonlinear", "nonlinear_error", "nonlinear_1um", "nonlinear_1um_error"):
        assert doc["units"][key] == "deg"
    for row in doc["results"]:
        p = fn.predict(IN.replace(stretch=row["stretch"]))
        assert row["nonlinear"] == pytest.approx(math.degrees(p.theta), rel=1e-14)
        assert row["nonlinear_error"] == pytest.approx(math.degrees(p.error["theta"]), rel=1e-14)
        assert row["nonlinear_1um"] == pytest.approx(math.degrees(p.angle_at(1e-6)), rel=1e-14)
        assert row["nonlinear_1um_error"] == pytest.approx(math.degrees(p.angle_error(1e-6)), rel=1e-14)
        assert row["nonlinear_error"] > 0 and row["nonlinear_1um_error"] > 0
        assert row["linear"] == pytest.approx(math.degrees(na.linear_angle(IN)), rel=1e-14)  # kept beside it


def test_theta_at_units_and_lists():
    """--at takes lengths with units, several (repeated, after one flag, comma lists), bare numbers in m."""
    lam = _clamp(1.2)
    doc = json.loads(ok("theta", "--stretch", lam, *IN_FLAGS, "--at", "0.5um", "3um", "--at", "2e-6", "--at", "3um",
                        "--json"))
    row = doc["results"][0]
    assert doc["parameters"]["at"]["value"] == pytest.approx([0.5, 3.0, 2.0])
    p = fn.predict(IN.replace(stretch=lam))
    for key, d in (("nonlinear_0.5um", 5e-7), ("nonlinear_3um", 3e-6), ("nonlinear_2um", 2e-6)):
        assert row[key] == pytest.approx(math.degrees(p.angle_at(d)), rel=1e-14)
        assert row[key + "_error"] == pytest.approx(math.degrees(p.angle_error(d)), rel=1e-14)
    assert "nonlinear_1um" not in row  # --at replaces the default
    text = ok("theta", "--stretch", IN.stretch, *IN_FLAGS, "--at", "1um,2um", "--radians")
    assert "nonlinear@1um [rad]" in text and "nonlinear@2um [rad]" in text
    rows, comments = read_csv(ok("theta", "--stretch", IN.stretch, *IN_FLAGS, "--csv"))
    assert float(rows[0]["nonlinear_1um_deg"]) == pytest.approx(math.degrees(fn.predict(IN).angle_at(1e-6)), rel=1e-14)
    assert any("at = [1.0] um" in c for c in comments)


@pytest.mark.parametrize("args, word", [
    (["--at", "0um"], "--at"),
    (["--at", "-1um"], "--at"),
    (["--at", "1kg"], "--at"),
    (["--at", "1um", "--model", "linear"], "--model nonlinear"),
])
def test_theta_at_bad_input(args, word):
    assert word in _one_error_line(run("theta", "--stretch", "1", *args))


def test_theta_out_of_domain_cells_and_one_note():
    """A stretch outside the domain: 'out of domain' cells (JSON null with the model's message as the reason, CSV
    empty with na_reason), the closed forms still there, one note naming the parameter and pointing to the FEM."""
    lam = _outside_stretch()
    with pytest.raises(fn.OutOfDomain) as info:
        fn.predict(IN.replace(stretch=lam))
    message = " ".join(str(info.value).split())
    assert "stretch" in message
    text = ok("theta", "--stretch", IN.stretch, f"{lam:g}", *IN_FLAGS)
    table_rows = [ln for ln in text.splitlines() if ln and not ln.startswith("#")][1:]
    assert "out of domain" not in table_rows[0] and table_rows[1].count("out of domain") == 2
    notes = [ln for ln in text.splitlines() if ln.startswith("# nonlinear out of domain")]
    assert len(notes) == 1 and short(message) in notes[0] and "softridge fem --stretch" in notes[0]
    assert "nan" not in text.lower()
    doc = check_schema(ok("theta", "--stretch", IN.stretch, f"{lam:g}", *IN_FLAGS, "--json"), "theta")
    bad = doc["results"][1]
    for key in ("nonlinear", "nonlinear_error", "nonlinear_1um", "nonlinear_1um_error"):
        assert bad[key] is None and bad["reasons"][key] == message
    assert bad["linear"] == pytest.approx(math.degrees(na.linear_angle(IN)), rel=1e-14)
    assert doc["results"][0]["nonlinear"] is not None
    rows, _ = read_csv(ok("theta", "--stretch", f"{lam:g}", *IN_FLAGS, "--csv"))
    assert rows[0]["nonlinear_deg"] == "" and message in rows[0]["na_reason"]


def test_theta_delta_outside_the_table_is_its_own_cell():
    """An observation distance the table does not cover (1 mm >> l_s) is out of domain for that column only."""
    p = fn.predict(IN)
    with pytest.raises(fn.OutOfDomain):
        p.angle_at(1e-3)
    doc = json.loads(ok("theta", "--stretch", IN.stretch, *IN_FLAGS, "--at", "1um", "--at", "1mm", "--json"))
    row = doc["results"][0]
    assert row["nonlinear_1um"] is not None and row["nonlinear"] is not None
    assert row["nonlinear_1000um"] is None and row["reasons"]["nonlinear_1000um"]
    assert any(n.startswith("nonlinear out of domain") for n in doc["notes"])


def test_theta_only_nonlinear_outside_is_one_line_error():
    line = _one_error_line(run("theta", "--stretch", f"{_outside_stretch():g}", *IN_FLAGS, "--model", "nonlinear"))
    assert "stretch" in line and "softridge fem" in line


def test_theta_half_space_hint_asks_for_a_layer():
    """A half-space is outside the table and the FEM solves finite layers only (softridge.fem.solve refuses an
    infinite thickness): the note and the one-line error ask for --thickness instead of a FEM command that fails."""
    text = ok("theta", "--stretch", IN.stretch, *IN_FLAGS, "--thickness", "inf")
    note = next(ln for ln in text.splitlines() if ln.startswith("# nonlinear out of domain"))
    assert "--thickness" in note and "softridge fem --stretch" not in note
    line = _one_error_line(run("theta", *IN_FLAGS, "--thickness", "inf", "--model", "nonlinear"))
    assert "half-space" in line and "--thickness" in line


def test_theta_never_prints_nan(monkeypatch):
    """A non-finite number from the model is a None with a reason, never 'nan' in a table or NaN in JSON."""
    import softridge.fast_nonlinear as module

    class Bad:
        theta, height, error = math.nan, 1e-5, {"theta": 1e-3, "height": 1e-8}

        def angle_at(self, d):
            return 1.5

        def angle_error(self, d):
            return math.inf

    monkeypatch.setattr(module, "predict", lambda scene: Bad())
    text = ok("theta", "--stretch", "1")
    body = "\n".join(ln for ln in text.splitlines() if not ln.startswith("#")).lower()
    assert "nan" not in body and "inf" not in body and "n/a" in body
    assert any("returned nan" in ln for ln in text.splitlines() if ln.startswith("# nonlinear n/a"))
    doc = check_schema(ok("theta", "--stretch", "1", "--json"), "theta")
    row = doc["results"][0]
    assert row["nonlinear"] is None and "nan" in row["reasons"]["nonlinear"]
    assert row["nonlinear_1um"] is None and row["linear"] is not None


@pytest.mark.parametrize("lam", LAMS)
@pytest.mark.parametrize("at", [None, "1um"])
def test_invert_nonlinear_round_trip(lam, at):
    """gamma_s from the model's own angle (tip, or at 1 um) is the scene's gamma_s, CLI and API alike; the +-
    column is the stated angle error divided by the model's d theta / d gamma_s (central difference)."""
    delta = None if at is None else 1e-6
    scene = IN.replace(stretch=lam)
    theta = fn.opening_angle(scene, delta=delta)
    opts = None if delta is None else {"delta": delta}
    assert surface_energy_from_angle(theta, IN.gamma_l, lam, model="nonlinear", scene=IN, options=opts) == \
        pytest.approx(S.gamma_s, rel=1e-9)
    args = ["invert", "--theta", f"{math.degrees(theta)!r}deg", "--stretch", lam, *IN_FLAGS, "--model", "nonlinear",
            "--json"]
    doc = check_schema(ok(*args, *(["--at", at] if at else [])), "invert")
    row = doc["results"][0]
    assert row["nonlinear"] == pytest.approx(S.gamma_s * 1e3, rel=1e-9)
    p = fn.predict(scene)
    err = p.error["theta"] if delta is None else p.angle_error(delta)
    h = 1e-4 * S.gamma_s
    slope = (fn.opening_angle(scene.replace(gamma_s=S.gamma_s + h), delta=delta)
             - fn.opening_angle(scene.replace(gamma_s=S.gamma_s - h), delta=delta)) / (2 * h)
    assert slope > 0
    assert row["nonlinear_error"] == pytest.approx(err / slope * 1e3, rel=0.3)
    if at:
        assert doc["parameters"]["at"] == {"value": 1.0, "unit": "um"}


@pytest.mark.parametrize("lam", LAMS)
def test_invert_height_nonlinear_round_trip(lam):
    """invert --height --model nonlinear: gamma_s from the model's own height (fast_nonlinear.predict, the
    reference) is the scene's gamma_s, CLI and API alike; the +- column is the stated height error divided by
    |d height / d gamma_s| (central difference of the model); a model without a height is refused in one line."""
    scene = IN.replace(stretch=lam)
    h = fn.ridge_height(scene)
    assert h == fn.predict(scene).height
    assert surface_energy_from_height(h, IN.gamma_l, lam, model="nonlinear", scene=IN) == \
        pytest.approx(S.gamma_s, rel=1e-9)
    doc = check_schema(ok("invert", "--height", f"{h * 1e6!r}um", "--stretch", lam, *IN_FLAGS, "--model", "nonlinear",
                          "--json"), "invert")
    row = doc["results"][0]
    assert row["nonlinear"] == pytest.approx(S.gamma_s * 1e3, rel=1e-9)
    dg = 1e-4 * S.gamma_s
    slope = (fn.ridge_height(scene.replace(gamma_s=S.gamma_s + dg))
             - fn.ridge_height(scene.replace(gamma_s=S.gamma_s - dg))) / (2 * dg)
    assert slope < 0
    assert row["nonlinear_error"] == pytest.approx(fn.predict(scene).error["height"] / -slope * 1e3, rel=0.3)
    line = _one_error_line(run("invert", "--height", "10um", "--model", "neumann"))
    assert "--height" in line and "incremental, nonlinear" in line


def test_invert_nonlinear_refusal_names_the_parameter():
    """An angle the model reaches only beyond its gamma_l/2gamma_s range (a very open ridge needs a small gamma_s):
    one line naming the model, the parameter and the FEM fallback; exit 2."""
    line = _one_error_line(run("invert", "--theta", "20deg", "--stretch", IN.stretch, "--model", "nonlinear"))
    assert "nonlinear" in line and "gamma_l/2gamma_s" in line and "--model fem" in line
    line = _one_error_line(run("invert", "--theta", "91.2deg", "--model", "nonlinear", "--stretch",
                               f"{_outside_stretch():g}"))
    assert "stretch" in line and "--model fem" in line
    for args, word in ((["--at", "1um"], "--model nonlinear"), (["--at", "0um", "--model", "nonlinear"], "--at"),
                       (["--height", "10um", "--at", "1um"], "--at")):
        assert word in _one_error_line(run("invert", *([] if "--height" in args else ["--theta", "91.2deg"]), *args))


def test_explain_recommends_the_cheapest_fitting_model():
    """explain --json: the fast model's stated error is the one predict states; the recommended model is the first
    of the ladder whose error fits; below the fast model's error only the FEM is left."""
    p = fn.predict(IN)
    flags = [*IN_FLAGS, "--stretch", IN.stretch]
    for tol, q in (("2deg", "theta"), ("0.5deg", "theta"), ("1%", "height"), ("5%", "height")):
        doc = check_schema(ok("explain", *flags, "--quantity", q, "--tolerance", tol, "--json"), "explain")
        (a,) = doc["results"]
        models = {m["name"]: m for m in a["models"]}
        assert [m["name"] for m in a["models"]] == list(MODEL_LADDER[q])
        stated = math.degrees(p.error["theta"]) if q == "theta" else p.error["height"] * 1e6
        assert models["nonlinear"]["error"] == pytest.approx(stated, rel=1e-9)
        fitting = [m["name"] for m in a["models"] if m["fits"] and m["available"]]
        if fitting:
            assert a["recommended_model"] == fitting[0]
        else:  # nothing fits (a tolerance below every stated error): the FEM
            assert a["recommended_model"].startswith("fem")
        nl = {e["name"]: e for e in a["effects"]}["nonlinearity"]
        assert nl["basis"].startswith("computed: fast nonlinear")
    tiny = f"{0.5 * math.degrees(p.error['theta'])!r}deg"
    (a,) = json.loads(ok("explain", *flags, "--quantity", "theta", "--tolerance", tiny, "--json"))["results"]
    assert a["recommended_model"] == "fem-axi"
    text = ok("explain", *IN_FLAGS, "--quantity", "theta", "--stretch", f"{_outside_stretch():g}", "--tolerance",
              "1deg")
    assert "fast nonlinear model does not cover this scene" in text and "--fem" in text
