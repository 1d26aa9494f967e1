"""The inverse problem (softridge.inverse): gamma_s from a measured opening angle.

References: the closed forms solved by hand in the docstrings below (Neumann: gamma_s = gamma_l/(2 sin((pi-theta)/2));
linear: gamma_s = gamma_l/(pi - theta)), the forward models (round trips), and the bracketed root find
(method="root") as an independent route to every closed form.
"""

import math

import pytest

from softridge import PAPER_SCENE
from softridge import inverse as inv
from softridge import nonlinear_approx as na

MODELS = ["approx", "linear", "neumann"]
FORWARD = {"approx": na.opening_angle, "linear": na.linear_angle, "neumann": na.neumann_angle}


@pytest.fixture
def registry():
    """Restore the registries after a test that registers models."""
    saved = dict(inv.ANGLE_MODELS), dict(inv.HEIGHT_MODELS)
    yield
    inv.ANGLE_MODELS.clear(), inv.ANGLE_MODELS.update(saved[0])
    inv.HEIGHT_MODELS.clear(), inv.HEIGHT_MODELS.update(saved[1])


@pytest.mark.parametrize("model", MODELS)
def test_round_trip_over_a_grid(model):
    """theta = model(gamma_s) -> surface_energy_from_angle(theta) == gamma_s, closed form and root find alike."""
    n = 0
    for gamma_s in (21e-3, 30e-3, 60e-3, 0.3):
        for gamma_l in (1e-3, 20e-3, 41e-3, 58e-3):
            for lam in (0.8, 1.0, 1.2, 2.0):
                for alpha in (math.pi / 2, 1.0):
                    scene = PAPER_SCENE.replace(gamma_s=gamma_s, gamma_l=gamma_l, stretch=lam, contact_angle=alpha)
                    try:
                        theta = FORWARD[model](scene)
                    except ValueError:
                        continue  # e.g. approx below the zero-tension stretch
                    for method in ("auto", "root"):
                        got = inv.surface_energy_from_angle(theta, gamma_l, lam, alpha, model=model, method=method)
                        assert got == pytest.approx(gamma_s, rel=1e-9), (method, gamma_s, gamma_l, lam, alpha)
                    n += 1
    assert n > 60


def test_xu_unstretched():
    """Xu et al. 2017 (paper): theta = 91.2 deg, gamma_l = 41 mN/m, lam = 1.  Neumann:
    gamma_s = 41/(2 sin(44.4 deg)) = 29.30 mN/m (the paper says 29); linear:
    41/(88.8 deg in rad) = 26.45 mN/m; approx = linear at lam = 1."""
    theta = math.radians(91.2)
    neumann = inv.surface_energy_from_angle(theta, 41e-3, model="neumann")
    linear = inv.surface_energy_from_angle(theta, 41e-3, model="linear")
    approx = inv.surface_energy_from_angle(theta, 41e-3, model="approx")
    assert neumann == pytest.approx(41e-3 / (2 * math.sin(math.radians(44.4))), rel=1e-12)
    assert linear == pytest.approx(41e-3 / math.radians(88.8), rel=1e-12)
    assert neumann * 1e3 == pytest.approx(29.3, abs=0.05)
    assert linear * 1e3 == pytest.approx(26.5, abs=0.05)
    assert approx == pytest.approx(linear, rel=1e-15)


def test_approx_closed_form_with_stretch():
    """approx: theta = pi - c/(gamma_s + c R(lam)) => gamma_s = c/(pi - theta) - c R(lam), R from the paper's
    polynomials; at lam = 1.2 a smaller gamma_s gives the same angle (the Eshelby force opens the ridge)."""
    theta, gl, lam = math.radians(91.2), 41e-3, 1.2
    ratio = (lam**9 + lam**6 - lam**3 - 1) / (lam**9 + lam**6 + 3 * lam**3 - 1)
    got = inv.surface_energy_from_angle(theta, gl, lam, model="approx")
    assert got == pytest.approx(gl / (math.pi - theta) - gl * ratio, rel=1e-12)
    assert got < inv.surface_energy_from_angle(theta, gl, 1.0, model="approx")


@pytest.mark.parametrize("method", ["auto", "root"])
def test_unattainable_angles(method):
    """approx at lam = 1.5 cannot go below pi - 1/R(1.5) = 105.69 deg (gamma_s -> 0): the error names the model
    and the range; theta outside (0, 180) deg and gamma_l <= 0 are errors for every model."""
    with pytest.raises(ValueError, match=r"approx.*10 deg.*105\.6"):
        inv.surface_energy_from_angle(math.radians(10), 41e-3, 1.5, model="approx", method=method)
    for model in MODELS:
        for bad in (math.pi, 3.5, 0.0, -0.1, float("nan")):
            with pytest.raises(ValueError, match="theta must be in"):
                inv.surface_energy_from_angle(bad, 41e-3, model=model, method=method)
        with pytest.raises(ValueError, match="gamma_l"):
            inv.surface_energy_from_angle(1.5, 0.0, model=model, method=method)
    with pytest.raises(ValueError, match="stretch"):
        inv.surface_energy_from_angle(1.5, 41e-3, 0.6)
    with pytest.raises(ValueError, match="unknown model 'nope'"):
        inv.surface_energy_from_angle(1.5, 41e-3, model="nope")


def test_neumann_root_find_near_its_domain_edge():
    """Neumann exists only for gamma_s >= gamma_l/2, where theta -> 0: the root find must locate the edge and
    still find theta = 0.5 deg (closed form gamma_l/(2 sin((pi - theta)/2)))."""
    theta = math.radians(0.5)
    ref = 41e-3 / (2 * math.sin((math.pi - theta) / 2))
    got = inv.surface_energy_from_angle(theta, 41e-3, model="neumann", method="root")
    assert got == pytest.approx(ref, rel=1e-12)


def test_registered_model_uses_the_scene(registry):
    """A model without a closed form (a toy whose angle depends on mu and H, like the FEM's):
    theta = pi - gamma_l/(gamma_s + mu H) => gamma_s = gamma_l/(pi - theta) - mu H; the root find uses the scene."""

    def toy(scene):
        return math.pi - scene.gamma_l / (scene.gamma_s + scene.shear_modulus * scene.thickness)

    inv.register_angle_model("toy", toy, uses_scene=True)
    scene = PAPER_SCENE.replace(shear_modulus=100.0, thickness=50e-6)  # mu H = 5 mN/m
    got = inv.surface_energy_from_angle(1.7, 41e-3, model="toy", scene=scene)
    assert got == pytest.approx(41e-3 / (math.pi - 1.7) - 5e-3, rel=1e-12)
    with pytest.raises(ValueError, match="already registered"):
        inv.register_angle_model("toy", toy)
    with pytest.raises(ValueError, match="no closed-form inverse"):
        inv.surface_energy_from_angle(1.7, 41e-3, model="toy", method="closed")
    # lazy registration by "module:function": nothing imported until used
    inv.register_angle_model("lazy_linear", "softridge.nonlinear_approx:linear_angle")
    assert inv.surface_energy_from_angle(1.7, 41e-3, model="lazy_linear") == pytest.approx(41e-3 / (math.pi - 1.7))


def test_height_inversion_registry(registry):
    """An unknown height model is an error naming the known ones; a registered toy height a gamma_l/(mu + gamma_s/rho)
    (decreasing in gamma_s) inverts to gamma_s = rho (a gamma_l/h - mu)."""
    with pytest.raises(ValueError, match="unknown height model 'nope'.*incremental"):
        inv.surface_energy_from_height(10e-6, 41e-3, model="nope")

    def toy(scene):
        return 0.25 * scene.gamma_l / (scene.shear_modulus + scene.gamma_s / scene.drop_radius)

    inv.register_height_model("toy", toy)
    s = PAPER_SCENE
    h = toy(s.replace(gamma_l=41e-3, gamma_s=24e-3))
    assert inv.surface_energy_from_height(h, 41e-3, model="toy") == pytest.approx(24e-3, rel=1e-10)
    assert inv.surface_energy_from_height(h, 41e-3, model="toy") == pytest.approx(
        s.drop_radius * (0.25 * 41e-3 / h - s.shear_modulus), rel=1e-10)
    with pytest.raises(ValueError, match="no gamma_s reproduces height"):  # above the gamma_s -> 0 limit
        inv.surface_energy_from_height(2 * 0.25 * 41e-3 / s.shear_modulus, 41e-3, model="toy")


def test_options_are_forwarded_to_the_model(registry):
    """Keyword ``options`` reach the model function in both inversions and in AngleModel.__call__.  Toy angle
    theta = pi - gamma_l/(gamma_s + k) => gamma_s = gamma_l/(pi - theta) - k; toy height
    a gamma_l/(mu + gamma_s/rho) with a = ``scale`` => gamma_s = rho (a gamma_l/h - mu)."""

    def toy_angle(scene, *, k=0.0):
        return math.pi - scene.gamma_l / (scene.gamma_s + k)

    def toy_height(scene, *, scale=0.25):
        return scale * scene.gamma_l / (scene.shear_modulus + scene.gamma_s / scene.drop_radius)

    m = inv.register_angle_model("toy_k", toy_angle, uses_scene=True)
    s = PAPER_SCENE.replace(gamma_l=41e-3, gamma_s=30e-3)
    assert m(s, k=5e-3) == pytest.approx(math.pi - 41e-3 / 35e-3, rel=1e-15)
    assert m(s) == pytest.approx(math.pi - 41e-3 / 30e-3, rel=1e-15)
    got = inv.surface_energy_from_angle(1.7, 41e-3, model="toy_k", options={"k": 5e-3})
    assert got == pytest.approx(41e-3 / (math.pi - 1.7) - 5e-3, rel=1e-12)
    assert inv.surface_energy_from_angle(1.7, 41e-3, model="toy_k") == pytest.approx(41e-3 / (math.pi - 1.7),
                                                                                     rel=1e-12)
    with pytest.raises(TypeError):
        inv.surface_energy_from_angle(1.7, 41e-3, model="toy_k", options={"refinement": 1})
    inv.register_height_model("toy_scale", toy_height)
    h = 2e-6
    got = inv.surface_energy_from_height(h, 41e-3, model="toy_scale", options={"scale": 0.5})
    assert got == pytest.approx(PAPER_SCENE.drop_radius * (0.5 * 41e-3 / h - PAPER_SCENE.shear_modulus), rel=1e-10)


def test_fem_model_is_registered_lazily():
    """"fem" is registered by softridge.inverse itself as a lazy "module:function" string (opt-in, uses the
    scene); importing softridge.inverse imports neither the FEM nor scipy.sparse nor Numba.  Checked in a
    fresh process, where no other module can have re-registered the name."""
    import subprocess
    import sys

    code = ("import sys, softridge.inverse as inv; m = inv.get_angle_model('fem'); "
            "print(m.function, m.uses_scene, m.default, m.inverse, "
            "sorted(k for k in ('softridge.fem', 'scipy.sparse', 'numba') if k in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["softridge.fem:opening_angle", "True", "False", "None", "[]"]
