"""Every script in examples/ is a regression test (as in scikit-fem): import it, run its ``main`` (coarse where
it solves the FEM), and check the numbers it prints against independent references."""

import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest

from softridge import PAPER_SCENE

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
REF = json.loads((Path(__file__).parent / "data" / "profile_reference.json").read_text())


def _load(name):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_example_is_tested():
    """Each examples/*.py has a test below (named test_<example>)."""
    tested = {name[len("test_"):] for name in globals() if name.startswith("test_")}
    assert {p.stem for p in EXAMPLES.glob("*.py")} <= tested


def test_theta_vs_stretch(capsys):
    """References: the paper's formulas transcribed here by hand (alpha = 90 deg): linear pi - gamma_l/gamma_s;
    Neumann pi - 2 asin(gamma_l / 2 gamma_s); eq. (apparentsurfacetension) Upsilon = gamma_s + gamma_l
    (lam^9 + lam^6 - lam^3 - 1)/(lam^9 + lam^6 + 3 lam^3 - 1) and eq. (opening angle) pi - gamma_l/Upsilon;
    the height against the independent mpmath table tests/data/profile_reference.json (x = r'/rho = 1)."""
    rows = _load("theta_vs_stretch").main(stretches=(1.0, 1.5))
    gl, gs = PAPER_SCENE.gamma_l, PAPER_SCENE.gamma_s
    for lam, row in rows.items():
        k = lam**3
        upsilon = gs + gl * (k**3 + k**2 - k - 1) / (k**3 + k**2 + 3 * k - 1)
        assert row["linear"] == pytest.approx(math.pi - gl / gs, rel=1e-14)
        assert row["neumann"] == pytest.approx(math.pi - 2 * math.asin(gl / (2 * gs)), rel=1e-14)
        assert row["approx"] == pytest.approx(math.pi - gl / upsilon, rel=1e-13)
    for lam, case in ((1.0, "paper_lam1"), (1.5, "paper_lam1.5")):
        tip = next(p for p in REF["cases"][case]["points"] if p["x"] == "1")
        assert rows[lam]["height"] == pytest.approx(tip["zeta"], rel=1e-9)
    assert "Neumann" in capsys.readouterr().out


def test_profile_with_error():
    """Reference: the independent mpmath table tests/data/profile_reference.json (case paper_lam1.5, every
    tabulated radius): each value within its own stated error (plus the table's), and within rtol of the peak."""
    case = REF["cases"]["paper_lam1.5"]
    x = np.array([float(p["x"]) for p in case["points"]])
    ref = np.array([p["zeta"] for p in case["points"]])
    result = _load("profile_with_error").main(stretch=1.5, r_over_rho=x, rtol=1e-9)
    dev = np.abs(result.zeta - ref)
    assert np.all(dev <= result.error + np.array([p["ref_error"] for p in case["points"]]))
    assert np.max(dev) <= 1e-9 * np.max(np.abs(ref))


def test_fem_solve():
    """References: Neumann's law at the tip (the converged FEM's tip angle is Neumann's to 0.07 deg, as
    Pandey et al., PRX 2020 report); at small load (gamma_l/2gamma_s = 0.001) the incremental ridge height of
    eq. (solution) within 0.2 % (the bound of tests/test_fem_core.py's small-load test); on the coarse mesh."""
    import softridge

    example = _load("fem_solve")
    res = example.main(stretch=1.2, refinement=1)
    scene = PAPER_SCENE.replace(stretch=1.2)
    assert abs(res.theta - softridge.neumann_angle(scene)) <= math.radians(0.1)
    angles = [res.angle_at(d) for d in (1e-7, 1e-6, 1e-5)]
    assert angles == sorted(angles)  # the face opens away from the tip (log-singular curvature)
    small = PAPER_SCENE.replace(gamma_l=2 * PAPER_SCENE.gamma_s * 1e-3)
    res = example.main(stretch=1.2, refinement=1, scene=small)
    assert res.height == pytest.approx(softridge.ridge_height(small.replace(stretch=1.2)), rel=2e-3)


def test_invert_angle():
    """References: the closed-form inverses by hand (alpha = 90 deg): Neumann gamma_s = gamma_l / (2 sin((pi -
    theta)/2)), linear gamma_s = gamma_l / (pi - theta); at lam = 1 the paper's approximate formula is the
    linear one (Upsilon = gamma_s).  Xu et al.'s 91.2 deg with 41 mN/m."""
    out = _load("invert_angle").main(theta_deg=91.2, gamma_l=41e-3)
    gap = math.pi - math.radians(91.2)
    assert out["neumann"] == pytest.approx(41e-3 / (2 * math.sin(gap / 2)), rel=1e-12)
    assert out["linear"] == pytest.approx(41e-3 / gap, rel=1e-12)
    assert out["approx"] == pytest.approx(out["linear"], rel=1e-9)


# The converged FEM on the paper's scene (gamma_l/2gamma_s = 0.8), refinement 4, from benchmarks/README.md ("Every
# model vs the finest FEM (refinement 4)", softridge.fem.solve; 1 um: FemResult.angle_at, chords at Euclidean
# distance 1 um from the deformed tip), with the change from refinement 3 as that reference's own error.
_FEM_REF4 = {  # lam: (tip deg, change 3->4; theta(1 um) deg, change; height m, change)
    1.0: (73.7593, 0.0193, 84.39474, 5.91e-5, 13.275243e-6, 6.3e-11),
    1.5: (73.69451, 0.0130, 82.74324, 1.98e-4, 11.418163e-6, 1.08e-10),
}


def test_nonlinear_theta():
    """References: the converged FEM above (every value within the model's stated error plus the reference's own
    error); the FEM's inversion of Xu et al.'s 91.2 deg at 1 um (gamma_l = 41 mN/m, lam = 1): 26.927 mN/m with a
    check solve at 91.2063 deg, i.e. 26.925 +- 0.003 mN/m after the slope 4.2 deg per mN/m of its grid
    (benchmarks/README.md, fem_accuracy_vs_time.py --invert, refinement 2)."""
    predictions, gamma_s = _load("nonlinear_theta").main(stretches=(1.0, 1.5), deltas=(1e-6,))
    for lam, (tip, e_tip, th1, e_th1, h, e_h) in _FEM_REF4.items():
        assert lam in predictions, f"the fast model must serve the paper's scene at lam = {lam}"
        p = predictions[lam]
        assert abs(math.degrees(p.theta) - tip) <= math.degrees(p.error["theta"]) + e_tip
        assert abs(math.degrees(p.angle_at(1e-6)) - th1) <= math.degrees(p.angle_error(1e-6)) + e_th1
        assert abs(p.height - h) <= p.error["height"] + e_h
    from softridge.commands.invert import nonlinear_gamma_s_error

    err = nonlinear_gamma_s_error(math.radians(91.2), gamma_s, PAPER_SCENE.replace(gamma_l=41e-3), 1e-6) * 1e-3
    assert abs(gamma_s - 26.925e-3) <= err + 0.003e-3
