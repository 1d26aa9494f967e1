"""Regression tests of the command line a new user tried: each test pins one defect that was found.

References: the CLI's own contract (README "Command line" and "Machine-readable output": one-line errors with
exit code 2, the JSON schema checked by cli_helpers.check_schema, CSV with '#' header lines and an
n/a-reason column); the linear-theory angle pi - gamma_l sin(alpha)/gamma_s and the Neumann limit
gamma_l/(2 gamma_s) = 1 (paper, below eq. (solution)); the elastocapillary length l_s = gamma_s/(2 mu);
matplotlib's Figure API to read back what a figure shows.
"""

import json
import math
import time

import numpy as np
import pytest

import softridge
from softridge import PAPER_SCENE

from cli_helpers import check_schema, ok, read_csv, run


def one_line_error(result):
    """The single stderr line of a refused command (exit code 2, nothing on stdout)."""
    assert result.exit_code == 2, (result.exit_code, result.output)
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    return lines[0]


# ---- 1. explain --json serialises every value ---------------------------------------------------------------
@pytest.mark.parametrize("args", [("--tolerance", "1%"), ("--tolerance", "1%", "--quantity", "height")])
def test_explain_json_with_tolerance(args):
    """`explain --tolerance 1% --json` crashed on a numpy bool ('fits'); it must print valid JSON."""
    doc = check_schema(ok("explain", *args, "--json"), "explain")
    fits = [m["fits"] for a in doc["results"] for m in a["models"]]
    assert all(f in (True, False, None) for f in fits) and any(f is not None for f in fits)


# ---- 2. invert --height flags gamma_s outside the theory ----------------------------------------------------
def test_invert_height_on_a_thin_layer_is_refused():
    """12.3 um on a 1 um layer needs gamma_s = 0.38 mN/m, for which pi - gamma_l sin(alpha)/gamma_s < 0 (-7110 deg
    was printed): no angle, so no answer (one line, exit 2)."""
    line = one_line_error(run("invert", "--height", "12.3um", "--thickness", "1um"))
    assert ">= pi" in line and "incremental" in line


def test_invert_height_beyond_neumann_is_flagged():
    """At lam = 1.5 the height 12.3 um needs gamma_s = 16.7 mN/m, gamma_l/(2 gamma_s) = 1.44 > 1: a note says so."""
    doc = check_schema(ok("invert", "--height", "12.3um", "--stretch", "1", "1.5", "--json"), "invert")
    r1, r15 = doc["results"]
    assert r15["gamma_l_over_2gamma_s"] == pytest.approx(48.0 / (2 * r15["incremental"]), rel=1e-12)
    assert r15["gamma_l_over_2gamma_s"] > 1.0 > r1["gamma_l_over_2gamma_s"]
    assert any("stretch 1.5" in n and "Neumann" in n for n in doc["notes"])
    assert not any("stretch 1:" in n or n.startswith("incremental at stretch 1:") for n in doc["notes"])


# ---- 3. a layer far thinner than l_s is refused at once, naming H ------------------------------------------
def test_profile_on_a_1nm_layer_is_refused_quickly():
    """`profile --thickness 1nm` worked 54-104 s and then blamed gamma_s; H << l_s is refused at once, naming H."""
    t0 = time.perf_counter()
    line = one_line_error(run("profile", "--thickness", "1nm", "--points", 3))
    assert time.perf_counter() - t0 < 5.0
    assert "--thickness" in line and "l_s" in line
    line = one_line_error(run("theta", "--model", "height", "--stretch", "1", "--thickness", "1nm"))
    assert "--thickness" in line and time.perf_counter() - t0 < 10.0


# ---- 4. bare numbers are SI: say so -------------------------------------------------------------------------
def test_bare_angle_suggests_degrees():
    """`invert --theta 91.2` was read as 91.2 rad with a puzzling message; it must suggest 91.2deg."""
    line = one_line_error(run("invert", "--theta", "91.2", "--gamma-l", "41mN/m"))
    assert "91.2 rad" in line and "did you mean 91.2deg?" in line


@pytest.mark.parametrize("flag, value, suggestion", [("--gamma-s", "24", "24mN/m"), ("--thickness", "80", "80um"),
                                                      ("--mu", "0.5", "0.5kPa"), ("--mu", "1e12", None)])
def test_implausible_bare_number_warns(flag, value, suggestion):
    """`--gamma-s 24` is 24 N/m (theta = 179.9 deg) without a word; outside the plausible SI range it warns
    (and suggests the lab unit where that makes the value plausible)."""
    result = run("theta", "--stretch", "1", flag, value)
    assert result.exit_code == 0, result.output
    assert result.stderr.startswith("warning: ") and "bare numbers are SI" in result.stderr
    assert (f"did you mean {suggestion}?" in result.stderr) if suggestion else ("did you mean" not in result.stderr)
    assert len(result.stderr.splitlines()) == 1
    assert run("theta", "--stretch", "1", "--gamma-s", "0.024").stderr == ""  # plausible: silent


# ---- 5. the command list shows whole sentences ---------------------------------------------------------------
def test_group_help_shows_whole_summaries():
    """`softridge --help` cut the summaries at the first 'eq.'; each command's summary must appear in full."""
    from softridge.commands import explain, fem, invert, profile, theta

    text = " ".join(ok("--help").split())
    for module in (theta, invert, profile, explain, fem):
        assert module.SUMMARY.endswith(".") and " ".join(module.SUMMARY.split()) in text


# ---- 6. the figure path is checked before computing -----------------------------------------------------------
@pytest.mark.parametrize("target", ["x.txt", "/proc/x.png", "/nonexistent_dir/x.png"])
def test_bad_plot_path_refused_before_output(tmp_path, monkeypatch, target):
    """`theta --plot x.txt` and `--plot /proc/x.png` printed the whole table, then failed."""
    monkeypatch.chdir(tmp_path)
    one_line_error(run("theta", "--plot", target))
    assert not (tmp_path / "x.txt").exists()


# ---- 7. fem --plot shows theta(delta) and the Eshelby force ---------------------------------------------------
def _captured_figures(monkeypatch):
    """Figures passed to softridge.plotting.save_figure (returned list), not written."""
    import softridge.plotting as plotting

    figures = []

    def keep(fig, path, dpi=150):
        figures.append(fig)
        return path

    monkeypatch.setattr(plotting, "save_figure", keep)
    return figures


def test_fem_plot_has_theta_of_delta_and_eshelby_panels(monkeypatch, tmp_path):
    """The README promised theta(delta) and the Eshelby force in `fem --plot`; the figure had neither."""
    figures = _captured_figures(monkeypatch)
    ok("fem", "--refinement", 1, "--gamma-l", "6mN/m", "--stretch", "1.2", "-q", "--plot", tmp_path / "f.png")
    (fig,) = figures
    labels = [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes]
    assert any("delta" in x and "theta" in y for x, y in labels)
    assert any("f^E_z" in y for _, y in labels)
    (ax_delta,) = [ax for ax in fig.axes if "delta" in ax.get_xlabel()]
    assert len(ax_delta.lines[0].get_xdata()) > 10  # a curve, not a point


# ---- 8. profile takes one stretch and says so ----------------------------------------------------------------
def test_profile_stretch_range_is_explained():
    """`profile --stretch 1:1.5:3` said "unknown unit ':1.5:3'"."""
    line = one_line_error(run("profile", "--stretch", "1:1.5:3"))
    assert "one stretch" in line and "unknown unit" not in line


# ---- 9. click's own errors are one line too -------------------------------------------------------------------
@pytest.mark.parametrize("args, word", [(("theta", "--mu", "1", "kPa"), "without a space"),
                                        (("fem", "--refinement", "9"), "--refinement"),
                                        (("theta", "--bogus"), "--bogus"), (("thet",), "theta")])
def test_usage_errors_are_one_line(args, word):
    """`theta --mu 1 kPa` and `fem --refinement 9` printed a 4-line usage block."""
    assert word in one_line_error(run(*args))


def test_no_arguments_print_the_help():
    """`softridge` alone still prints the whole help (on stderr, exit 2, as click does), not an error line."""
    result = run()
    assert result.exit_code == 2 and "Commands:" in result.stderr and "error:" not in result.stderr


# ---- 10. CSV keeps the n/a reasons and the scene; heights are labelled and drawn -------------------------------
def test_csv_has_scene_units_and_na_reasons():
    """CSV dropped the n/a reasons (empty Neumann cells for gamma_l > 2 gamma_s) and carried no scene."""
    rows, comments = read_csv(ok("theta", "--stretch", "1", "1.2", "--gamma-l", "70mN/m", "--csv"))
    assert [r["neumann_deg"] for r in rows] == ["", ""]
    assert all("neumann" in r["na_reason"] and "Neumann" in r["na_reason"] for r in rows)
    text = "\n".join(comments)
    assert f"softridge {softridge.__version__}" in text and "gamma_l = 0.07 N/m" in text
    assert "approx = deg" in text and "thickness = 8e-05 m" in text


def test_theta_height_column_is_titled_and_drawn(monkeypatch, tmp_path):
    """`theta --model height` printed um under "opening angle theta [deg]", and --plot dropped the height."""
    text = ok("theta", "--model", "linear,height", "--stretch", "1", "1.5")
    assert "ridge height" in text.splitlines()[0]
    figures = _captured_figures(monkeypatch)
    ok("theta", "--model", "linear,height", "--stretch", "1", "1.5", "--plot", tmp_path / "t.png")
    (fig,) = figures
    (ax_h,) = [ax for ax in fig.axes if "height" in ax.get_ylabel()]
    np.testing.assert_allclose(ax_h.lines[0].get_ydata(), [r["height"] for r in json.loads(
        ok("theta", "--model", "height", "--stretch", "1", "1.5", "--json"))["results"]], rtol=1e-12)


def test_theta_plot_marks_biot_point_and_zero_tension(monkeypatch, tmp_path):
    """theta(lambda) marks the Biot point and the stretch where Upsilon -> 0 (where the approximation ends)."""
    from softridge import nonlinear_approx as na
    from softridge.incremental import BIOT_STRETCH

    figures = _captured_figures(monkeypatch)
    ok("theta", "--stretch", "0.67:1.2:12", "--plot", tmp_path / "t.png")
    (fig,) = figures
    xs = sorted(float(line.get_xdata()[0]) for line in fig.axes[0].lines if len(set(line.get_xdata())) == 1)
    assert xs == pytest.approx(sorted([BIOT_STRETCH, na.zero_tension_stretch(PAPER_SCENE)]), rel=1e-12)
    names = fig.axes[0].get_legend_handles_labels()[1]
    assert {"Neumann", "linear theory", "Masurel et al. approx."} <= set(names)


# ---- 11. --version and completion ------------------------------------------------------------------------------
def test_version_and_completion():
    """No `--version`, no shell completion."""
    assert ok("--version").strip() == f"softridge {softridge.__version__}"
    assert "--install-completion" in ok("--help")


# ---- 12. progress on slow paths --------------------------------------------------------------------------------
def test_progress_only_on_a_terminal_and_not_quiet():
    from softridge.commands import _progress

    class Tty:
        def isatty(self):
            return True

    assert _progress.enabled(False, Tty()) and not _progress.enabled(True, Tty())
    assert not _progress.enabled(False, open(__file__))  # a file is not a terminal


def test_fem_progress_has_a_fixed_total_and_a_steady_eta():
    """fem's progress total wobbled (1/~8, 2/~6, 3/~5) and showed no elapsed time or ETA.  The bar measures
    the load fraction (total 1, whatever the step estimate); at a steady rate of load the ETA is exact."""
    from softridge.commands import _progress

    now = [0.0]
    bar = _progress.FemProgress(show=False, clock=lambda: now[0])
    with bar:
        etas = []
        for step, (n_estimate, t) in enumerate([(8, 0.1), (6, 0.2), (5, 0.3), (9, 0.4), (7, 0.5)], start=1):
            now[0] += 2.0  # 0.1 of the load every 2 s
            bar(step, n_estimate, t)
            etas.append(bar.eta())
    assert etas == pytest.approx([18.0, 16.0, 14.0, 12.0, 10.0], rel=1e-12)
    assert "step 5" in bar.info() and "elapsed 0:10" in bar.info() and "ETA 0:10" in bar.info()
    now[0] += 1.0  # a retried continuation (load fraction back near 0) is a new attempt, its rate fresh
    bar(1, 8, 0.05)
    assert bar.attempt == 2 and "attempt 2" in bar.info() and bar.eta() is None
    now[0] += 1.0
    bar(2, 8, 0.25)
    assert bar.eta() == pytest.approx(0.75 / 0.2, rel=1e-12)


def test_slow_commands_show_progress_on_a_terminal(monkeypatch):
    """`theta --model fem` ran several FEM solves without progress; on a terminal a bar names each solve."""
    import io

    from rich.console import Console

    from softridge.commands import _progress
    from softridge.inverse import ANGLE_MODELS

    buf = io.StringIO()
    monkeypatch.setattr(_progress, "enabled", lambda quiet=False, stream=None: not quiet)
    monkeypatch.setattr(_progress, "_console", lambda stream=None: Console(file=buf, force_terminal=True, width=120))
    cls = type(ANGLE_MODELS["fem"])
    monkeypatch.setitem(ANGLE_MODELS, "fem", cls("fem", lambda s, **o: math.pi - s.gamma_l / s.gamma_s,
                                                 uses_scene=True, default=False))
    ok("theta", "--model", "fem", "--stretch", "1", "1.2")
    assert "theta: fem at stretch 1.2" in buf.getvalue()
    buf.truncate(0)
    ok("theta", "--model", "fem", "--stretch", "1", "-q")
    assert buf.getvalue() == ""


def test_numba_first_compile_is_announced(monkeypatch):
    """The first `profile` compiled for ~17 s with no message."""
    import io

    from rich.console import Console

    from softridge.commands import _progress

    buf = io.StringIO()
    monkeypatch.setattr(_progress, "_console", lambda stream=None: Console(file=buf, force_terminal=True, width=120))
    monkeypatch.setattr(_progress, "numba_cache_is_cold", lambda: True)
    with _progress.numba_status("profile", True):
        time.sleep(0.3)
    assert "compiling the Numba kernels" in buf.getvalue()


def test_explain_does_not_call_the_plane_fem_seconds():
    """explain listed the plane FEM (304 s measured) as '~s'."""
    from softridge.effects import assess

    (plane,) = [m for m in assess(PAPER_SCENE, "theta").models if m.name == "fem-plane"]
    assert "min" in plane.cost


# ---- 13. one JSON schema for every command ---------------------------------------------------------------------
@pytest.mark.parametrize("command, args", [
    ("theta", ("--stretch", "1", "1.2", "--gamma-l", "70mN/m")),
    ("theta", ("--model", "approx,height", "--stretch", "1", "--thickness", "inf")),
    ("invert", ("--theta", "91.2deg", "--gamma-l", "41mN/m", "--stretch", "1", "1.5")),
    ("invert", ("--height", "12.3um",)),
    ("profile", ("--points", 5)),
    ("explain", ()),
    ("fem", ("--refinement", 1, "--gamma-l", "6mN/m", "--delta", "1um", "0.5um")),
])
def test_every_command_json_follows_the_schema(command, args):
    """JSON differed per command (bare SI scene, angle_unit vs unit vs units, metre-string keys, 0/1 flags)."""
    doc = check_schema(ok(command, *args, "--json"), command)
    if command == "fem":
        (row,) = doc["results"]
        assert {"theta_1um", "theta_0.5um"} <= set(row) and isinstance(row["tip_tie"], bool)
        assert "theta_profile_deg" not in json.dumps(doc)
    if command == "invert":
        assert doc["scene"]["gamma_s"]["value"] is None  # the unknown


def test_profile_tip_panel_hides_no_data(monkeypatch, tmp_path):
    """The true-aspect-ratio view of the tip is a panel of its own, not an inset over the profile."""
    figures = _captured_figures(monkeypatch)
    ok("profile", "--points", 5, "--window", 2, "--plot", tmp_path / "p.png")
    (fig,) = figures
    fig.canvas.draw()
    boxes = [ax.get_window_extent() for ax in fig.axes]
    assert len(boxes) == 2 and not boxes[0].overlaps(boxes[1])
    assert "µm" in fig.axes[0].get_legend().get_texts()[0].get_text()


def test_help_defaults_are_the_real_ones():
    """Help shows real defaults: the FEM refinement the solver uses, the paper scene's values."""
    from softridge import fem
    from softridge.commands import fem as fem_command

    assert fem_command.DEFAULT_REFINEMENT == fem.DEFAULT_REFINEMENT
    assert fem_command.TIP_MODELS == fem.TIP_MODELS  # listed without importing the FEM (cold start)
    text = " ".join(ok("fem", "--help").split())
    assert f"[default: {fem.DEFAULT_REFINEMENT}]" in text and "axi|plane" in text and "sliding|material" in text
    text = " ".join(ok("theta", "--help").split())
    assert "[default: 48mN/m]" in text and "approx, linear, neumann, fem, height" in text
