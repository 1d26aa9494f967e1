"""``softridge fem`` and the "fem" model of ``softridge theta`` / ``softridge invert`` (coarse meshes)."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from softridge.cli import app
from softridge.scene import PAPER_SCENE

from cli_helpers import check_schema

from softridge import fem

runner = CliRunner()
GL = "6mN/m"  # gamma_l/2gamma_s = 0.1: cheap, converges on refinement 1


@pytest.fixture(scope="module")
def api_result():
    """Reference: the API on the same scene and options."""
    return fem.solve(PAPER_SCENE.replace(gamma_l=6e-3, stretch=1.2), refinement=1)


def test_fem_json_matches_the_api(api_result):
    """The CLI reports the API's numbers (tip theta, theta at 1 um, height) in deg / um."""
    res = runner.invoke(app, ["fem", "--refinement", "1", "--gamma-l", GL, "--stretch", "1.2", "--json",
                              "--delta", "1um", "3um"])
    assert res.exit_code == 0, res.output
    doc = check_schema(res.stdout, "fem")
    (r,) = doc["results"]
    assert doc["units"]["theta_tip"] == doc["units"]["theta_3um"] == "deg" and doc["units"]["height"] == "um"
    assert r["theta_tip"] == pytest.approx(math.degrees(api_result.theta), abs=1e-9)
    assert r["theta_1um"] == pytest.approx(math.degrees(api_result.angle_at(1e-6)), abs=1e-9)
    assert r["theta_3um"] == pytest.approx(math.degrees(api_result.angle_at(3e-6)), abs=1e-9)
    assert r["height"] == pytest.approx(api_result.height * 1e6, rel=1e-12)
    assert doc["details"]["balances"]["global_z"]["residual_rel"] < 1e-10
    assert r["tip_tie"] in (True, False)
    assert res.stderr == ""  # no progress display when stderr is not a terminal


def test_fem_table_and_plot(tmp_path):
    """Table output and a PNG figure are written."""
    png = tmp_path / "fem.png"
    res = runner.invoke(app, ["fem", "--refinement", "1", "--gamma-l", GL, "--quiet", "--plot", str(png)])
    assert res.exit_code == 0, res.output
    assert "theta at the tip" in res.stdout and "BCTL2 residual" in res.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert res.stderr == ""


def test_fem_not_converged_is_one_line_exit_2(monkeypatch):
    """A FemConvergenceError becomes one stderr line with the residual summary and exit code 2."""
    history = [{"load_fraction": 0.5, "residuals": [1e-2, 1e-6, 1e-11], "reason": "converged"},
               {"load_fraction": 0.75, "residuals": [3e-2, 5e-1], "reason": "back-tracking failed"}]

    def boom(scene, **kw):
        raise fem.FemConvergenceError("load continuation failed at gamma_l fraction 0.75", history)

    monkeypatch.setattr(fem, "solve", boom)
    res = runner.invoke(app, ["fem", "--refinement", "1", "--gamma-l", GL])
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: FEM did not converge")
    assert "last converged load fraction 0.5" in lines[0] and "5.00e-01" in lines[0]


@pytest.mark.parametrize("args", [["--geometry", "cone"], ["--tip", "glued"], ["--delta", "-1um"],
                                  ["--thickness", "inf"], ["--refinement", "0"]])
def test_fem_bad_input_exit_2(args):
    res = runner.invoke(app, ["fem", "--gamma-l", GL, *args])
    assert res.exit_code == 2


def _stand_in(monkeypatch, law, seen=None):
    """Replace the registered "fem" angle model by ``law(scene)`` (a cheap stand-in for the solve), recording
    the keyword options each call receives in ``seen``."""
    from softridge.inverse import ANGLE_MODELS

    def function(scene, **options):
        if seen is not None:
            seen.append(options)
        return law(scene)

    cls = type(ANGLE_MODELS["fem"])
    monkeypatch.setitem(ANGLE_MODELS, "fem", cls("fem", function, uses_scene=True, default=False))


def test_theta_model_fem(api_result):
    """``theta --model fem --fem-refinement 1`` gives the API's tip angle at refinement 1."""
    res = runner.invoke(app, ["theta", "--model", "fem", "--fem-refinement", "1", "--gamma-l", GL,
                              "--stretch", "1.2", "--json"])
    assert res.exit_code == 0, res.output
    row = json.loads(res.stdout)["results"][0]
    assert row["fem"] == pytest.approx(math.degrees(api_result.theta), abs=1e-9)


@pytest.mark.parametrize("command", [["theta"], ["invert", "--theta", "150deg"]])
def test_fem_refinement_reaches_the_model(monkeypatch, command):
    """``--fem-refinement N`` reaches the fem model as the option refinement=N; without it no option is passed."""
    seen = []
    _stand_in(monkeypatch, lambda s: math.pi - s.gamma_l / s.gamma_s, seen)
    for args, expected in ((["--fem-refinement", "3"], {"refinement": 3}), ([], {})):
        res = runner.invoke(app, [*command, "--model", "fem", "--gamma-l", "41mN/m", "--stretch", "1", *args])
        assert res.exit_code == 0, res.output
        assert seen and all(o == expected for o in seen), seen
        seen.clear()


def test_invert_model_fem_plumbing(monkeypatch):
    """``invert --model fem`` goes through the registered model and the scene's mu, H, rho.  The solve is
    replaced by a cheap stand-in with the linear law theta = pi - gamma_l/gamma_s (a real FEM root find
    costs ~20 solves), so the reference is the closed-form inverse gamma_l / (pi - theta)."""
    _stand_in(monkeypatch, lambda s: math.pi - s.gamma_l / s.gamma_s)
    res = runner.invoke(app, ["invert", "--model", "fem", "--theta", "150deg", "--gamma-l", "41mN/m", "--json"])
    assert res.exit_code == 0, res.output
    gs = json.loads(res.stdout)["results"][0]["fem"]
    assert gs == pytest.approx(41.0 / math.radians(30.0), rel=1e-9)
