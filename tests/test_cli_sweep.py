"""``softridge sweep`` from the command line, and the parallel solves that theta/invert use.

References: the rows are checked against :func:`softridge.sweep` (tests/test_sweep.py checks those against the
closed forms: eq. (opening angle), linear theory, Neumann triangle) and against the linear theory
theta = pi - gamma_l sin(alpha)/gamma_s written out here.
"""

from __future__ import annotations

import functools
import json
import math
import os
import socket
import time
from pathlib import Path

import pytest

from softridge import nonlinear_approx as na
from softridge._sweep import parallel, read_sweep, sweep
from softridge.inverse import ANGLE_MODELS, register_angle_model
from softridge.scene import PAPER_SCENE

from cli_helpers import run

TESTS = Path(__file__).resolve().parent


def _strip(rows):
    return sorted(({k: v for k, v in r.items() if k != "seconds"} for r in rows), key=lambda r: r["index"])


def test_sweep_to_file_equals_the_api(tmp_path):
    out = tmp_path / "r.csv"
    result = run("sweep", "--vary", "stretch=1:1.5:3", "--vary", "gamma_l=40mN/m,70mN/m",
                 "--model", "approx,linear,neumann", "--out", out, "--gamma-s", "30mN/m")
    assert result.exit_code == 0, result.output
    assert result.stdout == ""
    assert result.stderr.startswith("sweep: 6 points run (3 with a failed model)")  # no bar: not a terminal
    expected = sweep(PAPER_SCENE, {"stretch": [1.0, 1.25, 1.5], "gamma_l": [0.04, 0.07]}, "approx,linear,neumann")
    meta, rows = read_sweep(out)
    assert _strip(rows) == _strip(expected)
    assert meta["definition"]["vary"] == [["stretch", [1.0, 1.25, 1.5]], ["gamma_l", [0.04, 0.07]]]
    for r in rows:
        assert r["theta_linear"] == pytest.approx(math.pi - r["gamma_l"] / 0.03, rel=1e-15)


def test_sweep_to_stdout_zip_quiet_and_scene_flags():
    result = run("sweep", "--vary", "gamma_l=10mN/m:30mN/m:3", "mu=1kPa,2kPa,4kPa", "--zip", "--model", "linear",
                 "--stretch", "1.2", "--thickness", "50um", "-q")
    assert result.exit_code == 0, result.output
    assert result.stderr == ""
    lines = result.stdout.splitlines()
    assert lines[0] == "# softridge sweep" and lines[2].startswith("# definition: ")
    definition = json.loads(lines[2].partition(": ")[2])
    assert definition["scene"]["thickness"] == pytest.approx(50e-6, rel=1e-15)
    assert definition["scene"]["stretch"] == 1.2 and definition["zip"] is True
    assert lines[4] == "index,gamma_l,shear_modulus,theta_linear,theta_linear_error,seconds"
    values = [line.split(",") for line in lines[5:]]
    assert [float(v[1]) for v in values] == pytest.approx([0.01, 0.02, 0.03], rel=1e-15)
    assert [float(v[2]) for v in values] == [1e3, 2e3, 4e3]
    base = PAPER_SCENE.replace(stretch=1.2, thickness=50e-6)
    assert [float(v[3]) for v in values] == [na.linear_angle(base.replace(gamma_l=float(v[1]))) for v in values]


def test_surface_flags_reach_the_base_scene():
    result = run("sweep", "--vary", "stretch=1,1.2", "--model", "linear", "--shuttleworth", "0.5", "-q")
    assert result.exit_code == 0, result.output
    definition = json.loads(result.stdout.splitlines()[2].partition(": ")[2])
    assert "0.5" in str(definition["scene"]["shuttleworth"])


def test_resume_force_and_a_different_definition(tmp_path):
    out = tmp_path / "r.csv"
    args = ("sweep", "--vary", "stretch=1:1.5:4", "--model", "approx", "--out", out, "-q")
    assert run(*args).exit_code == 0
    again = run(*args)
    assert again.exit_code == 2 and "exists: resume to complete it, or force" in again.stderr
    other = run("sweep", "--vary", "stretch=1:1.5:5", "--model", "approx", "--out", out, "--resume")
    assert other.exit_code == 2
    assert other.stderr.strip().count("\n") == 0 and "holds a different sweep (its vary differ)" in other.stderr
    resumed = run(*args, "--resume")
    assert resumed.exit_code == 0 and len(read_sweep(out)[1]) == 4
    forced = run("sweep", "--vary", "stretch=1:1.5:5", "--model", "approx", "--out", out, "--force")
    assert forced.exit_code == 0 and len(read_sweep(out)[1]) == 5


@pytest.mark.parametrize("args, message", [
    (("--vary", "stiffness=1:2:3"), "error: unknown field 'stiffness' to vary"),
    (("--vary", "stretch=1:1.5:0"), "N >= 1 points, got N = 0"),
    (("--vary", "stretch=1.2:1.2:3"), "START = STOP with N = 3 > 1"),
    (("--vary", "stretch"), "--vary: expected FIELD=START:STOP:N"),
    (("--vary", "stretch=1:2:3", "--vary", "lam=1,2"), "field 'stretch' given twice"),
    ((), "give at least one --vary"),
    (("--vary", "stretch=1:2:3", "--model", "approx,nope"), "unknown model 'nope' (known: approx"),
    (("--vary", "stretch=1:2:3", "--workers", "0"), "--workers must be an integer >= 1, got 0"),
    (("--vary", "stretch=1:2:3", "--workers", "2", "--dask", "tcp://127.0.0.1:1"), "either --workers"),
    (("--vary", "stretch=1:2:3", "--fem-refinement", "1"), "applies to the model fem only"),
    (("--vary", "stretch=1:2:3", "--resume"), "--resume needs --out"),
    (("--vary", "stretch=1:2:3", "--out", "/nonexistent-dir/r.csv"), "does not exist"),
])
def test_bad_input_is_one_line_and_exit_2(args, message):
    result = run("sweep", *args)
    assert result.exit_code == 2, result.output
    assert message in result.stderr
    assert result.stderr.count("\n") == 1 and result.stdout == ""


def test_scene_file_errors_name_the_file_and_key(tmp_path):
    bad = tmp_path / "scene.toml"
    bad.write_text('thickness = "80mN/m"\n')
    result = run("sweep", "--scene", bad, "--vary", "stretch=1:2:3")
    assert result.exit_code == 2
    assert str(bad) in result.stderr and "thickness" in result.stderr and "unknown unit" in result.stderr
    assert result.stderr.count("\n") == 1


def test_unreachable_dask_scheduler_exit_2_within_seconds():
    pytest.importorskip("distributed")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    start = time.monotonic()
    result = run("sweep", "--vary", "stretch=1:2:3", "--dask", f"tcp://127.0.0.1:{port}")
    assert time.monotonic() - start < 10.0
    assert result.exit_code == 2
    assert f"error: cannot reach the dask scheduler at tcp://127.0.0.1:{port} within 5 s" in result.stderr
    assert result.stderr.count("\n") == 1


def test_sweep_on_a_dask_local_cluster_from_the_cli(tmp_path):
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "d.csv"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp://",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        result = run("sweep", "--vary", "stretch=1:1.5:6", "--model", "approx,neumann", "--dask",
                     cluster.scheduler_address, "--out", out)
    assert result.exit_code == 0, result.output
    assert "on dask" in result.stderr
    assert _strip(read_sweep(out)[1]) == _strip(sweep(PAPER_SCENE, {"stretch": "1:1.5:6"}, "approx,neumann"))


# ---- the parallel solves of theta / invert --------------------------------------------------------------
def _csv_rows(text):
    """The data rows of a command's CSV output (after the '#' comment lines and the header)."""
    lines = [line for line in text.splitlines() if line and not line.startswith("#")]
    return [line.split(",") for line in lines[1:]]


@pytest.fixture
def slow(monkeypatch, tmp_path):
    monkeypatch.syspath_prepend(str(TESTS))
    monkeypatch.setenv("SWEEP_TEST_DELAY", "0.2")
    monkeypatch.setenv("SWEEP_TEST_PIDS", str(tmp_path / "pids"))
    register_angle_model("slow", "sweep_models:slow_angle", uses_scene=True, default=False, replace=True)
    yield tmp_path / "pids"
    ANGLE_MODELS.pop("slow", None)


def test_precompute_runs_slow_calls_on_a_pool(slow, monkeypatch):
    """Once a call takes PARALLEL_AFTER s, the remaining ones run in worker processes; values and reasons are
    those of the calls made here."""
    monkeypatch.setattr(parallel, "PARALLEL_AFTER", 0.1)
    scenes = [PAPER_SCENE.replace(stretch=s) for s in (1.0, 1.1, 1.2, 0.7)]
    model = ANGLE_MODELS["slow"]
    solved = parallel.precompute({s: functools.partial(model, s) for s in scenes}, workers=2)
    for s in scenes[:3]:
        assert solved[s] == na.opening_angle(s)
    with pytest.raises(ValueError, match="Upsilon"):
        solved[scenes[3]]
    pids = {int(p) for p in slow.read_text().split()}
    assert os.getpid() in pids and len(pids - {os.getpid()}) >= 1


def test_precompute_stays_here_for_fast_calls(slow, monkeypatch):
    monkeypatch.setenv("SWEEP_TEST_DELAY", "0")
    scenes = [PAPER_SCENE.replace(stretch=s) for s in (1.0, 1.1, 1.2)]
    solved = parallel.precompute({s: functools.partial(ANGLE_MODELS["slow"], s) for s in scenes})
    assert [solved[s] for s in scenes] == [na.opening_angle(s) for s in scenes]
    assert {int(p) for p in slow.read_text().split()} == {os.getpid()}


def test_theta_and_invert_with_a_slow_model_use_the_pool(slow, monkeypatch):
    """theta and invert with a slow registered model (uses_scene) give the numbers of the in-process model."""
    monkeypatch.setattr(parallel, "PARALLEL_AFTER", 0.1)
    out = run("theta", "--model", "approx,slow", "--stretch", "1:1.5:4", "--csv")
    assert out.exit_code == 0, out.output
    rows = _csv_rows(out.stdout)
    assert len(rows) == 4
    assert [float(r[2]) for r in rows] == [float(r[1]) for r in rows]  # slow = approx, in deg
    assert len({int(p) for p in slow.read_text().split()} - {os.getpid()}) >= 1
    monkeypatch.setenv("SWEEP_TEST_DELAY", "0.01")  # a root find calls the model some 30 times
    slow.unlink()
    inv = run("invert", "--theta", "120deg", "--model", "approx,slow", "--stretch", "1.1:1.5:3", "--csv")
    assert inv.exit_code == 0, inv.output
    rows = _csv_rows(inv.stdout)
    assert len(rows) == 3
    for r in rows:
        assert float(r[2]) == pytest.approx(float(r[1]), rel=1e-9)  # root find vs closed form of approx
    assert len({int(p) for p in slow.read_text().split()} - {os.getpid()}) >= 1
