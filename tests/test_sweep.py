"""Sweeps (softridge._sweep): expansion, rows against direct model calls, failures as rows, the output file,
resume after a real interruption, and the executors (process pool, concurrent.futures, dask.distributed).

References: the closed forms are the paper's eq. (opening angle) (``softridge.nonlinear_approx.opening_angle``),
the linear theory theta = pi - gamma_l sin(alpha)/gamma_s and the Neumann triangle
theta = pi - 2 arcsin(gamma_l/(2 gamma_s)), written out here.
"""

from __future__ import annotations

import math
import os
import signal
import socket
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from softridge import nonlinear_approx as na
import softridge
from softridge._sweep import SweepError, read_sweep, sweep
from softridge._sweep.grid import make_plan, parse_values, parse_vary
from softridge._sweep import execute as sweep_execute
from softridge.inverse import ANGLE_MODELS, register_angle_model
from softridge.scene import PAPER_SCENE

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent


def _linear(scene):
    return math.pi - scene.gamma_l * math.sin(scene.contact_angle) / scene.gamma_s


def _neumann(scene):
    return math.pi - 2.0 * math.asin(scene.gamma_l / (2.0 * scene.gamma_s))


def _strip(rows):
    """Rows sorted by index without the wall time (which differs from run to run)."""
    return sorted(({k: v for k, v in r.items() if k != "seconds"} for r in rows), key=lambda r: r["index"])


@pytest.fixture
def slow_model(monkeypatch):
    """The model of tests/sweep_models.py registered as "slow" (and removed again)."""
    monkeypatch.syspath_prepend(str(TESTS))
    monkeypatch.setenv("SWEEP_TEST_DELAY", "0")
    register_angle_model("slow", "sweep_models:slow_angle", uses_scene=True, replace=True)
    yield "slow"
    ANGLE_MODELS.pop("slow", None)


# ---- definition and expansion -------------------------------------------------------------------------
def test_values_ranges_lists_and_units():
    values = parse_values("stretch", "1:1.5:11")
    assert len(values) == 11 and values[0] == 1.0 and values[-1] == 1.5
    assert values == pytest.approx([1 + 0.05 * i for i in range(11)], rel=1e-15)
    assert parse_values("gamma_l", "10mN/m:50mN/m:5") == pytest.approx([0.01, 0.02, 0.03, 0.04, 0.05], rel=1e-15)
    assert parse_values("gamma_l", "10mN/m, 0.02,30 mN/m") == pytest.approx([0.01, 0.02, 0.03], rel=1e-15)
    assert parse_values("contact_angle", ["90deg", 1.0]) == pytest.approx([math.pi / 2, 1.0], rel=1e-15)
    assert parse_values("thickness", 80e-6) == [80e-6]
    assert parse_vary("mu=1kPa:3kPa:3") == ("shear_modulus", pytest.approx([1e3, 2e3, 3e3], rel=1e-15))
    assert parse_vary("gamma-l=41mN/m")[0] == "gamma_l"


@pytest.mark.parametrize("spec, message", [
    ({"stiffness": "1:2:3"}, "unknown field 'stiffness'"),
    ({"stretch": "1:1.5:0"}, "N >= 1"),
    ({"stretch": "1:1.5:-2"}, "N >= 1"),
    ({"stretch": "1.2:1.2:3"}, "START = STOP"),
    ({"stretch": "1:1.5:1"}, "N = 1 but START != STOP"),
    ({"stretch": "1:1.5:2.5"}, "must be an integer"),
    ({"stretch": "1:1.5"}, "START:STOP:N"),
    ({"gamma_l": "10um:20um:2"}, "unknown unit"),
    ({"stretch": []}, "no values"),
    ({}, "non-empty"),
])
def test_bad_vary_is_one_line_value_error(spec, message):
    with pytest.raises(ValueError, match=message) as info:
        sweep(PAPER_SCENE, spec, "approx")
    assert "\n" not in str(info.value)


def test_unknown_model_and_options():
    with pytest.raises(ValueError, match=r"unknown model 'nope' \(known: approx, linear, neumann.*height"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:3"}, "approx,nope")
    with pytest.raises(ValueError, match="not in the sweep: fem"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:3"}, "approx", options={"fem": {"refinement": 1}})
    with pytest.raises(ValueError, match="zip needs the same number"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:3", "gamma_l": "0.01,0.02"}, "approx", zip=True)


def test_grid_and_zip_expansion():
    plan = make_plan(PAPER_SCENE, {"stretch": "1:1.5:3", "gamma_l": [0.01, 0.02]}, ["linear"])
    assert [p[0] for p in plan.points] == list(range(6))
    assert [tuple(p[1].values()) for p in plan.points] == [
        (1.0, 0.01), (1.0, 0.02), (1.25, 0.01), (1.25, 0.02), (1.5, 0.01), (1.5, 0.02)]
    plan = make_plan(PAPER_SCENE, {"stretch": "1:1.5:3", "gamma_l": [0.01, 0.02, 0.03]}, ["linear"], zip=True)
    assert [tuple(p[1].values()) for p in plan.points] == [(1.0, 0.01), (1.25, 0.02), (1.5, 0.03)]
    assert plan.columns == ["index", "stretch", "gamma_l", "theta_linear", "theta_linear_error", "seconds"]
    # the definition keeps the order of the fields (it fixes which point has which index)
    swapped = make_plan(PAPER_SCENE, {"gamma_l": [0.01, 0.02, 0.03], "stretch": "1:1.5:3"}, ["linear"], zip=True)
    assert swapped.definition != plan.definition


# ---- rows ---------------------------------------------------------------------------------------------
def test_rows_equal_direct_model_calls():
    """Every row of a grid equals the closed forms evaluated directly at that scene."""
    rows = list(sweep(PAPER_SCENE, {"stretch": "1:1.5:6", "gamma_l": "10mN/m:50mN/m:5"}, "approx,linear,neumann"))
    assert sorted(r["index"] for r in rows) == list(range(30))
    for r in rows:
        scene = PAPER_SCENE.replace(stretch=r["stretch"], gamma_l=r["gamma_l"])
        assert r["theta_approx"] == na.opening_angle(scene)
        assert abs(r["theta_linear"] - _linear(scene)) <= 4e-16 * math.pi
        assert abs(r["theta_neumann"] - _neumann(scene)) <= 4e-16 * math.pi
        assert r["theta_approx_error"] is None and r["theta_neumann_error"] is None
        assert r["seconds"] >= 0.0


def test_failed_points_are_rows_with_their_reason():
    """Neumann has no angle for gamma_l > 2 gamma_s; a stretch below the Biot point is a refused scene."""
    rows = {r["index"]: r for r in sweep(PAPER_SCENE, {"stretch": [0.5, 1.2], "gamma_l": [0.03, 0.07]},
                                         ["neumann", "linear"])}
    assert len(rows) == 4
    for i in (0, 1):  # stretch 0.5: every model gets the scene's reason
        assert rows[i]["theta_neumann"] is None and rows[i]["theta_linear"] is None
        assert rows[i]["theta_linear_error"].startswith("scene refused: stretch must be > 0.666")
    assert rows[2]["theta_neumann"] == pytest.approx(_neumann(PAPER_SCENE.replace(stretch=1.2, gamma_l=0.03)),
                                                     rel=1e-15)
    assert rows[3]["theta_neumann"] is None and "gamma_l" in rows[3]["theta_neumann_error"]
    assert rows[3]["theta_linear"] == pytest.approx(_linear(PAPER_SCENE.replace(stretch=1.2, gamma_l=0.07)),
                                                    rel=1e-15)
    assert rows[3]["theta_linear_error"] is None


def test_model_registered_later_is_sweepable_and_its_exceptions_are_rows():
    def odd(scene):
        if scene.stretch > 1.3:
            raise RuntimeError("diverged\nbadly")
        return 2.0 * scene.stretch

    register_angle_model("odd_test_model", odd, description="test")
    try:
        rows = _strip(sweep(PAPER_SCENE, {"stretch": "1:1.5:3"}, "odd_test_model", executor="inline"))
    finally:
        ANGLE_MODELS.pop("odd_test_model")
    assert [r["theta_odd_test_model"] for r in rows] == [2.0, 2.5, None]
    assert rows[2]["theta_odd_test_model_error"] == "RuntimeError: diverged badly"


def test_progress_counts(tmp_path):
    seen = []
    list(sweep(PAPER_SCENE, {"gamma_l": [0.03, 0.07, 0.09]}, "neumann", progress=lambda *a: seen.append(a)))
    assert seen[0] == (0, 0, 3) and seen[-1] == (3, 2, 3) and len(seen) == 4


# ---- the output file ----------------------------------------------------------------------------------
def test_csv_round_trip_and_header(tmp_path):
    out = tmp_path / "r.csv"
    rows = list(sweep(PAPER_SCENE, {"stretch": "1:1.5:4", "gamma_l": [0.03, 0.07]}, "approx,neumann", out=out))
    text = out.read_text()
    assert text.startswith("# softridge sweep\n# version: 0.1.0\n# definition: {")
    assert '"scene": {"contact_angle": 1.5707963267948966' in text and '"vary": [["stretch", [1.0, ' in text
    meta, back = read_sweep(out)
    assert meta["version"] == "0.1.0" and meta["definition"]["models"] == ["approx", "neumann"]
    assert "stretch" not in meta["definition"]["scene"]  # the varied field is not part of the base scene
    assert back == rows  # exact: floats are written with repr
    assert len(text.splitlines()) == 5 + 8


def test_existing_file_refused_unless_resume_or_force(tmp_path):
    out = tmp_path / "r.csv"
    list(sweep(PAPER_SCENE, {"stretch": "1:1.5:4"}, "approx", out=out))
    with pytest.raises(ValueError, match="exists: resume to complete it, or force"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:4"}, "approx", out=out)
    with pytest.raises(ValueError, match=r"holds a different sweep \(its vary differ\); force"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:5"}, "approx", out=out, resume=True)
    with pytest.raises(ValueError, match=r"its models differ"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:4"}, "linear", out=out, resume=True)
    with pytest.raises(ValueError, match=r"its scene differ"):
        sweep(PAPER_SCENE.replace(gamma_s=0.02), {"stretch": "1:1.5:4"}, "approx", out=out, resume=True)
    assert len(read_sweep(out)[1]) == 4  # untouched by the refusals
    assert list(sweep(PAPER_SCENE, {"stretch": "1:1.5:4"}, "approx", out=out, resume=True)) == []
    rows = list(sweep(PAPER_SCENE, {"stretch": "1:1.5:5"}, "linear", out=out, force=True))
    assert read_sweep(out)[1] == rows and len(rows) == 5
    (tmp_path / "other.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not a softridge sweep file"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:4"}, "approx", out=tmp_path / "other.csv", resume=True)
    with pytest.raises(ValueError, match="does not exist"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:4"}, "approx", out=tmp_path / "no" / "r.csv")


def test_resume_drops_a_torn_last_line(tmp_path):
    """A row cut short (machine crash mid-write) is removed and that point computed again."""
    out = tmp_path / "r.csv"
    full = _strip(sweep(PAPER_SCENE, {"stretch": "1:1.5:6"}, "approx", out=out))
    lines = out.read_text().splitlines(keepends=True)
    out.write_text("".join(lines[:-3]) + lines[-3][:7])  # two rows lost, one torn
    assert len(read_sweep(out)[1]) == 3
    new = list(sweep(PAPER_SCENE, {"stretch": "1:1.5:6"}, "approx", out=out, resume=True))
    assert len(new) == 3
    assert _strip(read_sweep(out)[1]) == full


def test_parquet_without_pyarrow_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    with pytest.raises(ValueError, match=r"r.parquet: writing Parquet needs pyarrow \(pip install pyarrow\)"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:3"}, "approx", out=tmp_path / "r.parquet")
    assert not (tmp_path / "r.parquet").exists()


def test_parquet_round_trip_and_resume(tmp_path):
    pytest.importorskip("pyarrow")
    out = tmp_path / "r.parquet"
    rows = list(sweep(PAPER_SCENE, {"stretch": "1:1.5:4", "gamma_l": [0.03, 0.07]}, "approx,neumann", out=out))
    meta, back = read_sweep(out)
    assert meta["definition"]["models"] == ["approx", "neumann"] and back == rows
    with pytest.raises(ValueError, match="different sweep"):
        sweep(PAPER_SCENE, {"stretch": "1:1.5:5"}, "approx", out=out, resume=True)
    assert list(sweep(PAPER_SCENE, {"stretch": "1:1.5:4", "gamma_l": [0.03, 0.07]}, "approx,neumann", out=out,
                      resume=True)) == []


# ---- executors ----------------------------------------------------------------------------------------
def test_inline_choice_for_tiny_closed_form_sweeps(slow_model):
    assert sweep(PAPER_SCENE, {"stretch": "1:1.5:11"}, "approx,linear").executor == "inline"
    assert sweep(PAPER_SCENE, {"stretch": "1:1.5:11"}, "approx", executor="inline").executor == "inline"
    run = sweep(PAPER_SCENE, {"stretch": "1:1.5:3"}, ["approx", slow_model], workers=1)
    assert run.executor == "pool"
    run.close()


def test_user_executor_gives_the_same_rows_and_stays_open(slow_model):
    spec = {"stretch": "1:1.5:5", "gamma_l": [0.03, 0.07]}
    reference = _strip(sweep(PAPER_SCENE, spec, ["approx", "neumann", slow_model], executor="inline"))
    with ThreadPoolExecutor(2) as ex:
        run = sweep(PAPER_SCENE, spec, ["approx", "neumann", slow_model], executor=ex, chunksize=3)
        assert run.executor == "executor"
        assert _strip(run) == reference
        assert ex.submit(lambda: 7).result() == 7


def test_process_pool_gives_the_same_rows(slow_model, tmp_path):
    spec = {"stretch": "1:1.5:4", "gamma_l": [0.03, 0.07]}
    reference = _strip(sweep(PAPER_SCENE, spec, ["neumann", slow_model], executor="inline"))
    run = sweep(PAPER_SCENE, spec, ["neumann", slow_model], workers=2, out=tmp_path / "r.csv")
    assert run.executor == "pool"
    assert _strip(run) == reference == _strip(read_sweep(tmp_path / "r.csv")[1])


def test_dask_local_cluster_gives_the_same_rows(slow_model, tmp_path):
    distributed = pytest.importorskip("distributed")
    spec = {"stretch": "0.5:1.5:5", "gamma_l": [0.03, 0.07]}
    reference = _strip(sweep(PAPER_SCENE, spec, ["approx", "neumann", slow_model], executor="inline"))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp://",
                                  host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        run = sweep(PAPER_SCENE, spec, ["approx", "neumann", slow_model], executor=client, out=tmp_path / "d.csv")
        assert run.executor == "dask"
        assert _strip(run) == reference == _strip(read_sweep(tmp_path / "d.csv")[1])
        # by address: the same task, a client opened and closed by the sweep
        rows = sweep(PAPER_SCENE, spec, ["approx", "neumann"], executor=cluster.scheduler_address, chunksize=2)
        assert rows.executor == "dask"
        assert _strip(rows) == [{k: v for k, v in r.items() if not k.startswith("theta_slow")} for r in reference]
        assert client.submit(sum, [1, 2]).result() == 3


def _unused_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_unreachable_scheduler_is_a_value_error_within_seconds(monkeypatch, tmp_path):
    pytest.importorskip("distributed")
    monkeypatch.setattr(sweep_execute, "DASK_TIMEOUT", 1.5)
    address = f"tcp://127.0.0.1:{_unused_port()}"
    start = time.monotonic()
    with pytest.raises(ValueError, match=f"cannot reach the dask scheduler at {address} within 1.5 s") as info:
        sweep(PAPER_SCENE, {"stretch": "1:1.5:3"}, "approx", executor=address, out=tmp_path / "r.csv")
    assert time.monotonic() - start < 6.0
    assert "\n" not in str(info.value)
    assert not (tmp_path / "r.csv").exists()


# ---- interruptions (real subprocesses) ---------------------------------------------------------------
SCRIPT = """
import sys
from softridge.inverse import register_angle_model
from softridge._sweep import sweep
from softridge.scene import PAPER_SCENE
register_angle_model("slow", "sweep_models:slow_angle", uses_scene=True)
try:
    for row in sweep(PAPER_SCENE, {"stretch": "1:1.5:8", "gamma_l": "20mN/m:40mN/m:5"}, "slow,linear",
                     workers=2, out=sys.argv[1], resume=True):
        pass
except KeyboardInterrupt as exc:
    print(type(exc).__name__, file=sys.stderr)
    sys.exit(130)
"""
POINTS = 40


def _start(out: Path, pids: Path, delay: str) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(TESTS)]), "SWEEP_TEST_DELAY": delay,
           "SWEEP_TEST_PIDS": str(pids)}
    # the sweep's SIGINT handling is what is tested: a runner started in the background by a non-interactive
    # shell passes SIGINT on ignored, and Python then installs no KeyboardInterrupt handler
    return subprocess.Popen([sys.executable, "-c", SCRIPT, str(out)], env=env, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _data_rows(path: Path) -> int:
    try:
        text = path.read_text()
    except FileNotFoundError:
        return 0
    return sum(1 for line in text.splitlines() if line and line[0].isdigit())


def _wait_rows(path: Path, proc: subprocess.Popen, n: int, timeout: float = 30.0) -> None:
    end = time.monotonic() + timeout
    while _data_rows(path) < n:
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() < end, "the sweep wrote no rows"
        time.sleep(0.01)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is not alive
        return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_interrupted_sweep_resumes_to_the_same_rows(signum, tmp_path, slow_model):
    """SIGINT/SIGTERM after a few rows: whole rows only, workers ended; resume completes with no duplicate."""
    reference = _strip(sweep(PAPER_SCENE, {"stretch": "1:1.5:8", "gamma_l": "20mN/m:40mN/m:5"}, "slow,linear",
                             executor="inline"))
    out, pids = tmp_path / "r.csv", tmp_path / "pids"
    proc = _start(out, pids, "0.08")
    _wait_rows(out, proc, 4)
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=20)
    assert proc.returncode == 130, err
    text = out.read_text()
    assert text.endswith("\n")
    _, partial = read_sweep(out)
    assert 4 <= len(partial) < POINTS
    assert len({r["index"] for r in partial}) == len(partial)
    workers = {int(p) for p in pids.read_text().split()}
    end = time.monotonic() + 5
    while any(_alive(p) for p in workers) and time.monotonic() < end:
        time.sleep(0.05)
    assert not any(_alive(p) for p in workers), "worker processes outlived the interrupted sweep"

    proc = _start(out, pids, "0.01")
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    _, rows = read_sweep(out)
    assert len(rows) == POINTS
    assert _strip(rows) == reference
    assert _strip(rows[:len(partial)]) == _strip(partial)  # the first rows are kept as they were


def test_killed_worker_does_not_lose_or_duplicate_points(tmp_path, slow_model):
    """SIGKILL one pool worker mid-sweep: the pool is started again and every point is there exactly once."""
    reference = _strip(sweep(PAPER_SCENE, {"stretch": "1:1.5:8", "gamma_l": "20mN/m:40mN/m:5"}, "slow,linear",
                             executor="inline"))
    out, pids = tmp_path / "r.csv", tmp_path / "pids"
    proc = _start(out, pids, "0.05")
    _wait_rows(out, proc, 4)
    victim = int(pids.read_text().split()[-1])
    os.kill(victim, signal.SIGKILL)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    _, rows = read_sweep(out)
    assert len(rows) == POINTS and _strip(rows) == reference
    assert len({int(p) for p in pids.read_text().split()}) > 2  # a new worker took over


def test_repeatedly_broken_pool_raises_sweep_error(monkeypatch, tmp_path):
    monkeypatch.setattr(sweep_execute, "MAX_POOL_RESTARTS", 0)

    def fake_pool(workers, models):
        class Broken:
            _processes = {}

            def submit(self, *a, **k):
                from concurrent.futures import Future
                from concurrent.futures.process import BrokenProcessPool

                f = Future()
                f.set_exception(BrokenProcessPool("a child process terminated abruptly"))
                return f

            def shutdown(self, **k):
                pass

        return Broken()

    monkeypatch.setattr(sweep_execute, "_new_pool", fake_pool)
    register_angle_model("costly_test_model", na.linear_angle, uses_scene=True)
    try:
        run = sweep(PAPER_SCENE, {"stretch": "1:1.5:3"}, "costly_test_model", workers=2, out=tmp_path / "r.csv")
        with pytest.raises(SweepError, match=r"worker processes died 1 times \(BrokenProcessPool: a child process "
                                             r"terminated abruptly\); 0 of 3 points are saved in .*r.csv, resume "
                                             r"to run the rest"):
            list(run)
    finally:
        ANGLE_MODELS.pop("costly_test_model")


def test_scene_with_a_surface_law_object_has_a_json_definition(tmp_path):
    """A scene field that holds an object (a Shuttleworth surface law) enters the definition by its repr."""
    from softridge.surface_law import LinearShuttleworth

    scene = PAPER_SCENE.replace(shuttleworth=LinearShuttleworth(0.5))
    out = tmp_path / "r.csv"
    rows = list(sweep(scene, {"stretch": "1:1.5:3"}, "linear", out=out))
    meta, back = read_sweep(out)
    assert meta["definition"]["scene"]["shuttleworth"] == repr(LinearShuttleworth(0.5))
    assert back == rows and [r["theta_linear"] for r in rows] == [na.linear_angle(scene.replace(stretch=s))
                                                                  for s in (1.0, 1.25, 1.5)]
    with pytest.raises(ValueError, match="its scene differ"):
        sweep(scene.replace(shuttleworth=LinearShuttleworth(0.25)), {"stretch": "1:1.5:3"}, "linear", out=out,
              resume=True)
