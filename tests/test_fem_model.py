"""The FEM as an angle model (softridge.fem.opening_angle, convergence_summary) and a FEM inversion.

Reference for the inversion: the forward FEM itself (round trip gamma_s -> theta -> gamma_s on one mesh).
"""

from __future__ import annotations

import math

import pytest

from softridge import PAPER_SCENE
from softridge import fem
from softridge import inverse as inv
from softridge.fem import model as fem_model

SCENE = PAPER_SCENE.replace(gamma_l=2 * 0.2 * PAPER_SCENE.gamma_s)  # lam = 1, gamma_l/2gamma_s = 0.2


def test_opening_angle_is_the_solve_tip_angle_and_is_cached():
    """opening_angle == solve(...).theta on the same mesh, and a second call does not solve again."""
    fem_model._cached_theta.cache_clear()
    th = fem.opening_angle(SCENE, refinement=1)
    assert th == fem.solve(SCENE, refinement=1, error_estimate=False).theta
    assert fem.opening_angle(SCENE, refinement=1) == th
    info = fem_model._cached_theta.cache_info()
    assert (info.hits, info.misses) == (1, 1)


def test_opening_angle_errors_are_one_line_value_errors(monkeypatch):
    """Infinite thickness and a non-converged solve raise ValueError with one line (convergence_summary)."""
    with pytest.raises(ValueError, match="thickness must be finite"):
        fem.opening_angle(SCENE.replace(thickness=math.inf))
    hist = [{"load_fraction": 0.25, "residuals": [1.0, 0.1], "reason": "converged"},
            {"load_fraction": 0.5, "residuals": [1.0, 0.5, 0.4], "reason": "back-tracking failed"}]

    def failing(scene, **options):
        raise fem.FemConvergenceError("load continuation failed\nat 0.5", hist)

    monkeypatch.setattr(fem_model, "solve", failing)
    fem_model._cached_theta.cache_clear()
    with pytest.raises(ValueError) as info:
        fem.opening_angle(SCENE.replace(stretch=1.1), refinement=1)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith("FEM did not converge: load continuation failed at 0.5; 2 Newton attempts")
    assert "last converged load fraction 0.25" in msg and "residuals [1.00e+00, 5.00e-01, 4.00e-01]" in msg
    fem_model._cached_theta.cache_clear()


@pytest.fixture
def fem_registered():
    """The "fem" entry as softridge.inverse registers it (another module imported earlier in the session may
    have replaced it); the registry is restored afterwards."""
    saved = dict(inv.ANGLE_MODELS)
    inv.register_angle_model("fem", "softridge.fem:opening_angle", uses_scene=True, default=False, replace=True)
    yield
    inv.ANGLE_MODELS.clear(), inv.ANGLE_MODELS.update(saved)


def test_fem_inversion_round_trip(fem_registered):
    """surface_energy_from_angle(model="fem", options={"refinement": 1}) recovers the gamma_s that produced
    the FEM angle on the same mesh (to 1e-6 relative; the root find's own tolerance is 1e-14)."""
    gamma_s = 30e-3
    scene = SCENE.replace(gamma_s=gamma_s)
    theta = fem.opening_angle(scene, refinement=1)
    got = inv.surface_energy_from_angle(theta, scene.gamma_l, scene.stretch, scene.contact_angle, model="fem",
                                        scene=scene, options={"refinement": 1})
    assert got == pytest.approx(gamma_s, rel=1e-6)


def test_linear_solver_option_and_its_fallback():
    """linear_solver="pardiso" uses pypardiso when it imports and otherwise falls back to SuperLU with a note;
    the answer is the same either way (the Newton systems are solved to round-off); an unknown name is refused."""
    from softridge.fem.solver import pardiso_available

    with pytest.raises(ValueError, match="linear_solver"):
        fem.solve(SCENE, refinement=1, linear_solver="mumps")
    a = fem.solve(SCENE, refinement=1, error_estimate=False)
    b = fem.solve(SCENE, refinement=1, error_estimate=False, linear_solver="pardiso")
    assert any("pypardiso is not importable" in n for n in b.notes) != pardiso_available()
    assert b.theta == pytest.approx(a.theta, abs=1e-9) and b.height == pytest.approx(a.height, rel=1e-8)
