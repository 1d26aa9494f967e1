"""Hard cases of the incremental profile (eq. solution): the error estimate bounds the error, far points
cost what near ones cost, absurd scenes are refused at once, inputs are typed strictly, and the Numba
cache works from a read-only install.

References (each test names its own): the independent mpmath table tests/data/profile_reference.json;
tighter runs of the same code on the same points (tests/hard_scenes.py: the estimate of the default run
must cover its difference to the tighter run); the half-space far-field series (Hankel-transform
asymptotics of J2(u)/(u + C)) against the quadrature; continuity in lam, r' and alpha.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from softridge import PAPER_SCENE, Scene
from softridge.incremental import g_inf, profile, ridge_height
from softridge.material import BIOT_STRETCH

sys.path.insert(0, str(Path(__file__).parent))
from hard_scenes import bound_ratio, scene_from_unit  # noqa: E402

RHO = PAPER_SCENE.drop_radius
REF = json.loads((Path(__file__).parent / "data" / "profile_reference.json").read_text())
# the scene of the issue: a soft half-space where the previous estimate was exceeded 36 times
SOFT_HALF_SPACE = Scene(shear_modulus=21.0, thickness=math.inf, gamma_s=3.6e-3, gamma_l=48e-3, drop_radius=0.17e-3,
                        stretch=2.5, contact_angle=math.radians(102))
STIFF_HALF_SPACE = Scene(shear_modulus=576e3, thickness=math.inf, gamma_s=10.5e-3, gamma_l=48e-3, drop_radius=0.74e-3,
                         stretch=1.25, contact_angle=math.radians(17))
# stiff scenes (C = rho g_inf / l_s from 6e5 to 2.5e8, the largest of the physical domain), where subtracting 1/u
# in closed form would cancel ~log10(C / log C) digits (the whole kernel is on the real axis for C >= 1)
LARGE_C = {
    "C=6e5-half-space": Scene(shear_modulus=4.1e5, thickness=math.inf, gamma_s=2.4e-3, gamma_l=5e-3,
                              drop_radius=1.5e-3, stretch=1.4, contact_angle=math.radians(40)),
    "C=8e5-layer": Scene(shear_modulus=1e6, thickness=2e-4, gamma_s=5e-3, gamma_l=20e-3, drop_radius=2e-3,
                         stretch=1.1, contact_angle=math.radians(120)),
    "C=2.5e8-max": Scene(shear_modulus=1e6, thickness=math.inf, gamma_s=1e-3, gamma_l=1e-3, drop_radius=1e-2,
                         stretch=5.0, contact_angle=math.radians(90)),
}


# ---- the estimate is a bound -----------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(REF["cases"]))
def test_estimate_covers_the_mpmath_table(name):
    """Reference: tests/data/profile_reference.json (mpmath, independent method): at every point the
    deviation is within the estimate plus the reference's own error, with no other slack."""
    case = REF["cases"][name]
    scene = Scene(**case["scene"])
    x = np.array([float(p["x"]) for p in case["points"]])
    zref = np.array([p["zeta"] for p in case["points"]])
    eref = np.array([p["ref_error"] for p in case["points"]])
    res = profile(scene, x * scene.drop_radius)
    assert np.all(np.abs(res.zeta - zref) <= res.error + eref)


@pytest.mark.parametrize("scene", [PAPER_SCENE, PAPER_SCENE.replace(stretch=1.5), SOFT_HALF_SPACE],
                         ids=["paper", "paper-lam1.5", "soft-half-space"])
def test_estimate_bounds_the_error_on_the_issue_scenes(scene):
    """Reference: a run at rtol 1e-11 on 1001 points of [0, 3 rho] plus r'/rho = 1.028 (where the
    previous estimate was exceeded 2.9 times on the paper scene)."""
    xs = np.append(np.linspace(0.0, 3.0, 1001), [1.028, 1.025, 0.694])
    ratio, x, _ = bound_ratio(scene, xs=xs)
    assert ratio <= 1.0, (ratio, x)


def _check_random_scene(u):
    """The default rtol must be reached on every physical scene (no RuntimeError); only a layer thinner
    than the documented limit is refused."""
    scene = scene_from_unit(u)
    cc = 2 * scene.shear_modulus * g_inf(scene.stretch) * scene.drop_radius / scene.gamma_s
    try:
        ratio, x, _ = bound_ratio(scene)
    except ValueError as exc:  # the documented refusal of a too thin layer
        assert str(exc).startswith("thickness: the prestretched thickness"), exc
        return
    assert ratio <= 1.0, (scene, cc, ratio, x)


@settings(max_examples=20, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.floats(0.0, 1.0), min_size=8, max_size=8))
def test_estimate_bounds_the_error_on_random_scenes(u):
    """Reference: a run at rtol 1e-11 (or 1e-10) of the same scene (tests/hard_scenes.py), 59 points
    each, on random physical scenes (fixed seed)."""
    _check_random_scene(u)


@settings(max_examples=20, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.floats(0.0, 1.0), min_size=8, max_size=8))
def test_smallest_documented_rtol_is_reached_on_random_scenes(u):
    """Reference: the estimate itself (profile's rtol contract, [1e-12, 1e-2] on the physical domain)."""
    scene = scene_from_unit(u)
    res = profile(scene, np.linspace(0.0, 3.0, 31) * scene.drop_radius, rtol=1e-12)
    assert res.max_error <= 1e-12 * max(abs(res.height), float(np.max(np.abs(res.zeta))))


@pytest.mark.slow
@settings(max_examples=300, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.floats(0.0, 1.0), min_size=8, max_size=8))
def test_estimate_bounds_the_error_on_many_random_scenes(u):
    """As above on 300 scenes (run with -m slow)."""
    _check_random_scene(u)


# a strongly stretched layer: g dips far below g_inf, and k = 1/(u + G) has poles near the real axis, where a
# first real-axis panel of length 1/(2 eta) = 29 errs 20 times its Gauss bound (12 times the estimate at
# r' = rho, and the same in a tighter run: only the tip evaluation's own nodes tell)
STRETCHED_LAYER = Scene(shear_modulus=164.34, thickness=3.2343e-05, gamma_s=1.1194e-3, gamma_l=20.7e-3,
                        drop_radius=9.0858e-05, stretch=4.5418, contact_angle=2.5757)
# the same on a stiff one (C = 1.5e6, lam = 4): poles of k at Im u ~ pi / ((1 + lam^3) eta) = 2.4 (zeros of
# the numerator of g) make a first panel of length 1/(2 eta) = 25 err 5e-12 of the height, 4 times the
# estimate at rtol 1e-11
STRETCHED_STIFF = Scene(shear_modulus=244688.27, thickness=8.53785e-4, gamma_s=6.928006e-3, gamma_l=35.05e-3,
                        drop_radius=2.6735169e-3, stretch=4.0135038, contact_angle=2.6256)


@pytest.mark.parametrize("rtol", [1e-9, 1e-11])
@pytest.mark.parametrize("scene", [STRETCHED_LAYER, STRETCHED_STIFF], ids=["lam4.5-soft", "lam4-stiff"])
def test_profile_at_the_tip_matches_the_tip_evaluation(scene, rtol):
    """Reference: the tip evaluation (``height``: the finest real-axis panels and tail rules, no relaxed
    U0), against zeta(rho) of the profile's bulk nodes, on the strongly stretched layers above."""
    res = profile(scene, scene.drop_radius * np.array([0.5, 1.0, 1.5]), rtol=rtol)
    assert abs(res.zeta[1] - res.height) <= res.error[1] + res.height_error


@pytest.mark.parametrize("name", sorted(LARGE_C))
def test_estimate_bounds_the_error_at_large_c(name):
    """Reference: a run at rtol 1e-11 of the same scene on 59 points (tests/hard_scenes.py); the default
    rtol and the smallest documented rtol 1e-12 are both reached."""
    scene = LARGE_C[name]
    ratio, x, _ = bound_ratio(scene)
    assert ratio <= 1.0, (ratio, x)
    res = profile(scene, np.linspace(0.0, 3.0, 31) * scene.drop_radius, rtol=1e-12)
    assert res.max_error <= 1e-12 * abs(res.height)


# ---- hard scenes answer within their estimate ------------------------------------------------------
@pytest.mark.parametrize("scene", [
    PAPER_SCENE.replace(stretch=BIOT_STRETCH + 1e-9),
    PAPER_SCENE.replace(stretch=1 - 1e-14), PAPER_SCENE.replace(stretch=1 + 1e-14),
    PAPER_SCENE.replace(thickness=0.1 * PAPER_SCENE.elastocapillary_length),
    PAPER_SCENE.replace(gamma_l=1e-12),
    STIFF_HALF_SPACE, PAPER_SCENE.replace(shear_modulus=10.0),
    PAPER_SCENE.replace(contact_angle=1e-6), PAPER_SCENE.replace(contact_angle=math.pi - 1e-6),
], ids=["biot+1e-9", "lam=1-1e-14", "lam=1+1e-14", "H=0.1ls", "gamma_l=1e-12", "stiff", "soft", "alpha~0",
        "alpha~pi"])
def test_hard_scenes_answer_within_rtol(scene):
    """Reference: the rtol contract (finite zeta, every estimate <= rtol max|zeta|) at the axis, the tip
    and r' = rho (1 +- 1e-12), where zeta = height + slope (r' - rho) within the estimates (the curvature
    term ~ d^2 log d is below 1e-30 m)."""
    d = 1e-12 * scene.drop_radius
    r = scene.drop_radius * np.array([0.0, 0.5, 1 - 1e-12, 1.0, 1 + 1e-12, 2.0])
    res = profile(scene, r)
    scale = max(np.abs(res.zeta).max(), abs(res.height))
    assert np.all(np.isfinite(res.zeta)) and np.all(res.error <= 1e-9 * scale)
    tol = res.height_error + res.slope_error * d + 1e-30
    assert abs(res.zeta[2] - (res.height - res.slope_inner * d)) <= res.error[2] + tol
    assert abs(res.zeta[4] - (res.height + res.slope_outer * d)) <= res.error[4] + tol


def test_lam_one_within_1e14_is_continuous():
    """Reference: continuity of eq. (solution) in lam at lam = 1 (a removable 0/0 of the appendix g)."""
    r = np.array([0.0, 0.7, 1.0, 2.0]) * RHO
    z = [profile(PAPER_SCENE.replace(stretch=lam), r) for lam in (1 - 1e-14, 1.0, 1 + 1e-14)]
    for a in (z[0], z[2]):
        assert np.all(np.abs(a.zeta - z[1].zeta) <= a.error + z[1].error)


# ---- far points ------------------------------------------------------------------------------------
def test_far_points_cost_what_near_points_cost():
    """Reference: |zeta| <= its estimate <= rtol max|zeta| beyond the layer's decay length (the finite
    layer's zeta decays exponentially), and r' = 1e10 m returns within a second like a near point."""
    profile(PAPER_SCENE, [RHO])
    t = time.perf_counter()
    res = profile(PAPER_SCENE, [1e10, 1.0, 100 * PAPER_SCENE.thickness + RHO])
    assert time.perf_counter() - t < 1.0
    assert np.all(np.abs(res.zeta) <= res.error) and np.all(res.error <= 1e-9 * res.height)


def test_half_space_far_field_series_matches_the_quadrature():
    """Reference: the quadrature itself at 3.5 <= r'/rho <= 60 (a tighter run), against the far-field
    series used beyond; and zeta ~ gamma_l sin(alpha) rho / (8 gamma_s C (r'/rho)^3) at r' = 1e10 m."""
    from softridge._hankel import problem as P

    for gs in (30e-3, 1.0):
        scene = PAPER_SCENE.replace(thickness=math.inf, gamma_s=gs)
        prob = P.Problem(scene, True)
        x = np.array([3.5, 5.0, 10.0, 30.0, 60.0])
        z, e, _ = P._compute(prob, x, 1, 1e-17, 1e-17)
        za, ea = P.half_space_far(prob.cc, x)
        assert np.all(np.abs(z - za) <= ea + e)
        far = profile(scene, [1e10])
        lead = scene.gamma_l * scene.drop_radius / (8 * scene.gamma_s * prob.cc * (1e10 / scene.drop_radius) ** 3)
        assert far.zeta[0] == pytest.approx(lead, rel=1e-12)


# ---- refusals --------------------------------------------------------------------------------------
@pytest.mark.parametrize("changes", [dict(thickness=1e-15), dict(thickness=1e-20), dict(thickness=1e-300),
                                     dict(stretch=1e4)])
def test_too_thin_layers_are_refused_at_once(changes):
    """Reference: the documented limit h/l_s >= 7.1e-10 lam^4 of the quadrature (profile's docstring)."""
    scene = PAPER_SCENE.replace(**changes)
    t = time.perf_counter()
    with pytest.raises(ValueError, match=r"^thickness: the prestretched thickness H/stretch\^2 = .* m is .* l_s, "
                                         r"below .* l_s, the thinnest the incremental quadrature serves"):
        profile(scene, [RHO])
    with pytest.raises(ValueError, match="^thickness: "):
        ridge_height(scene)
    assert time.perf_counter() - t < 1.0


def test_absurd_stretch_is_refused_by_the_scene():
    with pytest.raises(ValueError, match=r"^stretch must be <= 1e\+06"):
        PAPER_SCENE.replace(stretch=1e7)


@pytest.mark.parametrize("rtol", [1e-13, 1e-15])
def test_rtol_below_the_documented_range_is_refused(rtol):
    with pytest.raises(ValueError, match=r"^rtol must be in \[1e-12"):
        profile(PAPER_SCENE, [RHO], rtol=rtol)


def test_paper_scene_reaches_the_documented_smallest_rtol():
    """Reference: the estimate itself (the rtol contract at the bottom of the documented range)."""
    res = profile(PAPER_SCENE, np.linspace(0, 3, 50) * RHO, rtol=1e-12)
    assert res.max_error <= 1e-12 * res.height


# ---- strict input types ----------------------------------------------------------------------------
@pytest.mark.parametrize("call,msg", [
    (lambda: profile(PAPER_SCENE, True), "^r must be a real number"),
    (lambda: profile(PAPER_SCENE, "0.001"), "^r must be a real number"),
    (lambda: profile(PAPER_SCENE, [RHO], half_space="no"), "^half_space must be True or False"),
    (lambda: ridge_height(PAPER_SCENE, half_space=1), "^half_space must be True or False"),
    (lambda: g_inf(0.5), r"^lam must be > 0\.666"),
    (lambda: g_inf(-1.0), r"^lam must be > 0\.666"),
    (lambda: g_inf(math.nan), r"^lam must be > 0\.666"),
    (lambda: g_inf(True), "^lam must be a real number"),
    (lambda: g_inf("1"), "^lam must be a real number"),
])
def test_loose_inputs_are_refused(call, msg):
    with pytest.raises(ValueError, match=msg):
        call()


def test_kernel_refuses_strings_and_bools():
    from softridge.kernels import g

    for bad in ("1", True, [1.0, "2"]):
        with pytest.raises(ValueError, match="^x must be a real number"):
            g(bad, 1.0)
    with pytest.raises(ValueError, match="^lam must be a real number"):
        g(1.0, "1")


# ---- Numba cache from a read-only install ----------------------------------------------------------
_CACHE_RUN = r"""
import os, sys, tempfile
root = sys.argv[1]
if os.geteuid() == 0:  # root writes through chmod -w: make the copy look read-only to the package
    real_access, real_tmp = os.access, tempfile.TemporaryFile
    def access(path, mode, *a, **k):
        if str(path).startswith(root) and mode & os.W_OK:
            return False
        return real_access(path, mode, *a, **k)
    def tmpfile(*a, dir=None, **k):
        if dir is not None and str(dir).startswith(root):
            raise PermissionError(13, "read-only", dir)
        return real_tmp(*a, dir=dir, **k)
    os.access, tempfile.TemporaryFile = access, tmpfile
from softridge import kernels
assert kernels.__file__.startswith(root), kernels.__file__
kernels.g(1.5, 1.2)
print(sum(kernels.g_array.stats.cache_hits.values()), sum(kernels.g_array.stats.cache_misses.values()))
"""


def test_numba_cache_is_usable_from_a_read_only_install(tmp_path):
    """Reference: Numba's own cache statistics; the package copy is chmod -w (and, when run as root,
    also reported unwritable to the process): the second process loads what the first one wrote to
    $XDG_CACHE_HOME/softridge/numba, and nothing is written into the package."""
    src = Path(__file__).parent.parent / "softridge"
    pkg_root = tmp_path / "install"
    shutil.copytree(src, pkg_root / "softridge", ignore=shutil.ignore_patterns("__pycache__"))
    for p in sorted(pkg_root.rglob("*"), reverse=True) + [pkg_root]:
        p.chmod(0o555 if p.is_dir() else 0o444)
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PYTHONPATH=str(pkg_root), XDG_CACHE_HOME=str(tmp_path / "cache"))
    try:
        runs = [subprocess.run([sys.executable, "-c", _CACHE_RUN, str(pkg_root)], env=env, capture_output=True,
                               text=True, check=True, cwd=tmp_path).stdout.split() for _ in range(2)]
    finally:
        for p in [pkg_root] + sorted(pkg_root.rglob("*")):
            p.chmod(0o755 if p.is_dir() else 0o644)
    assert runs[0] == ["0", "1"] and runs[1] == ["1", "0"], runs  # compiled once, then loaded
    assert list((tmp_path / "cache" / "softridge" / "numba").rglob("*.nbi"))
    assert not list(pkg_root.rglob("*.nbi"))
