"""The plane-strain local model (softridge.fem.geometry.PLANE_STRAIN, ``solve(..., geometry="plane")``)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import IntegrationWarning, quad

from softridge.scene import PAPER_SCENE

from softridge import fem
from softridge.fem.assembly import Assembler
from softridge.fem.geometry import PLANE_STRAIN
from softridge.fem.mesh import build_mesh
from softridge.kernels import g

surface_energy_terms_plane = PLANE_STRAIN.surface_energy_terms


def _scene(lam, ratio):
    return PAPER_SCENE.replace(stretch=lam, gamma_l=2 * ratio * PAPER_SCENE.gamma_s)


def _plane_asm(s, tip="sliding", refinement=1, backend="numba", tip_tie=False):
    h = s.prestretched_thickness
    m = build_mesh(8 * h, h, 16 * h, refinement=refinement, h_min=1e-3 * s.elastocapillary_length)
    return Assembler(m, s.shear_modulus, s.stretch, s.gamma_s, s.contact_angle, geometry="plane",
                     drop_radius=s.drop_radius, tip=tip, tip_tie=tip_tie, backend=backend)


def test_surface_energy_plane_is_length_and_its_derivatives():
    """Reference: the length of a straight P2 edge (closed form) and central finite differences of E."""
    rng = np.random.default_rng(1)
    X = np.array([[[0.0, 0.0], [2.0, 1.0], [1.0, 0.5]]])
    E, gr, K = surface_energy_terms_plane(X, np.zeros_like(X), 0.03)
    assert E[0] == pytest.approx(0.03 * math.sqrt(5.0), rel=1e-14)
    U = 0.1 * rng.standard_normal(X.shape)
    E, gr, K = surface_energy_terms_plane(X, U, 0.03)
    eps = 1e-6
    for i in range(6):
        d = np.zeros(6)
        d[i] = eps
        Ep = surface_energy_terms_plane(X, U + d.reshape(1, 3, 2), 0.03)
        Em = surface_energy_terms_plane(X, U - d.reshape(1, 3, 2), 0.03)
        assert (Ep[0][0] - Em[0][0]) / (2 * eps) == pytest.approx(gr.reshape(-1)[i], rel=1e-7, abs=1e-12)
        assert (Ep[1] - Em[1]).reshape(-1) / (2 * eps) == pytest.approx(K[0, :, i], rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("lam", [0.8, 1.0, 1.5])
def test_plane_base_state_is_an_exact_equilibrium(lam):
    """Reference: u = 0, P = mu/lam^4 is the prestretched equilibrium without the drop (plane strain with
    F_yy = lam: T_zz = mu lam^-4 - P = 0 on the free surface)."""
    s = PAPER_SCENE.replace(stretch=lam)
    asm = _plane_asm(s)
    R, _, _ = asm.evaluate(asm.base_state(), 0.0, tangent=False)
    scale = s.shear_modulus * s.prestretched_thickness
    assert np.max(np.abs(R[: asm.n_u][~asm.fixed[: asm.n_u]])) < 1e-12 * scale
    assert np.max(np.abs(R[asm.n_u:])) == 0.0


def _perturbed_state(asm, s, rng):
    x = asm.base_state()
    x[asm.free[asm.free < asm.n_u]] += 1e-3 * s.prestretched_thickness * rng.standard_normal(
        np.count_nonzero(asm.free < asm.n_u))
    x[asm.n_u:] *= 1 + 0.3 * rng.standard_normal(len(x) - asm.n_u)
    return x


@pytest.mark.parametrize("backend", ["numba", "numpy"])
@pytest.mark.parametrize("tip, tie", [("sliding", False), ("sliding", True), ("material", False)])
def test_plane_tangent_matches_finite_differences(tip, tie, backend):
    """Reference: central finite differences of the plane residual at a perturbed state (displacements
    and pressures); the error must fall like eps^2 (consistent tangent), both bulk backends, both tip
    models and the tied sliding tip."""
    s = _scene(1.3, 0.3)
    asm = _plane_asm(s, tip=tip, tip_tie=tie, backend=backend)
    rng = np.random.default_rng(0)
    x = _perturbed_state(asm, s, rng)
    R, K, _ = asm.evaluate(x, s.gamma_l)
    v = np.zeros(asm.ndof)
    v[asm.free] = rng.standard_normal(asm.nfree)
    v[: asm.n_u] *= 1e-3 * s.prestretched_thickness
    v[asm.n_u:] *= 1e-3 * s.shear_modulus
    Kv = K @ v[asm.free]
    errs = []
    for eps in (1e-4, 1e-5):
        Rp, _, _ = asm.evaluate(x + eps * v, s.gamma_l, tangent=False)
        Rm, _, _ = asm.evaluate(x - eps * v, s.gamma_l, tangent=False)
        fd = (Rp - Rm)[asm.free] / (2 * eps)
        errs.append(np.linalg.norm(Kv - fd) / np.linalg.norm(fd))
    assert errs[1] < 2e-8  # measured 1.7e-9 .. 5.8e-9
    assert errs[1] < 0.03 * errs[0]  # second order (measured ratio 0.01)


@pytest.mark.parametrize("tip", ["sliding", "material"])
def test_plane_numpy_and_numba_backends_agree(tip):
    """The compiled plane bulk loop reproduces the vectorised numpy reference: residual and tangent to
    1e-12 relative at a perturbed state (a hoop row left in either would differ by ~1e-3)."""
    s = _scene(1.3, 0.3)
    asm = {b: _plane_asm(s, tip=tip, backend=b) for b in ("numpy", "numba")}
    x = _perturbed_state(asm["numpy"], s, np.random.default_rng(3))
    (r1, k1, _), (r2, k2, _) = (asm[b].evaluate(x, s.gamma_l) for b in ("numpy", "numba"))
    assert np.max(np.abs(r1 - r2)) <= 1e-12 * np.max(np.abs(r1))
    assert abs(k1 - k2).max() <= 1e-12 * abs(k1).max()


def _linear_plane_profile(s, x):
    """Incremental plane-strain profile under a line force F = gamma_l sin(alpha) (no Laplace pressure):
    zeta(x) = (F/pi) Int_0^inf cos(k x) dk / (k (2 mu g(h k, lam) + gamma_s k)), the plane counterpart of
    eq. (solution) (same kernel g; half-space check: zeta^(k) = F / (2 mu k) at lam = 1, gamma_s = 0)."""
    F = s.gamma_l * math.sin(s.contact_angle)
    h = s.prestretched_thickness

    def f(k):
        return 1.0 / (k * (2 * s.shear_modulus * float(g(h * k, s.stretch)) + s.gamma_s * k))

    out = []
    for xi in np.atleast_1d(x):
        if xi == 0.0:
            k0 = 1.0 / s.elastocapillary_length
            val = quad(f, 0, k0, limit=400, epsabs=0, epsrel=1e-10)[0] + quad(f, k0, np.inf, limit=400, epsabs=0,
                                                                             epsrel=1e-10)[0]
        else:  # QAWF; its "extrapolation table" warning is harmless here (agreement with the FEM: 1e-5..3e-4)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", IntegrationWarning)
                val = quad(f, 0, np.inf, weight="cos", wvar=abs(xi), limlst=200, epsabs=1e-30)[0]
        out.append(F * val / math.pi)
    return np.array(out)


@pytest.mark.parametrize("lam", [1.0, 1.5])
def test_plane_profile_matches_the_incremental_solution_at_small_load(lam):
    """Reference: the plane-strain incremental solution with the appendix kernel g (softridge.kernels.g)
    integrated by scipy quad (QAWF for x != 0), at gamma_l/2gamma_s = 0.002 without the Laplace pressure:
    within 0.1 % of the peak at the tip, at +-l_s and at +-h/2 (measured: 1e-5..3e-4 at refinement 2)."""
    s = _scene(lam, 0.002)
    r = fem.solve(s, refinement=2, geometry="plane", laplace_pressure=False)
    x = r.r - s.drop_radius
    ls, h = s.elastocapillary_length, s.prestretched_thickness
    picks = [int(np.argmin(np.abs(x - t))) for t in (0.0, ls, -ls, h / 2, -h / 2)]
    zf = r.zeta[picks] - r.zeta[-1]
    zl = _linear_plane_profile(s, x[picks]) - _linear_plane_profile(s, [x[-1]])[0]
    assert np.max(np.abs(zf - zl)) < 1e-3 * zl[0]


def test_plane_vs_axisymmetric_on_the_paper_scene():
    """Measured difference of the plane local model from the axisymmetric one (paper's scene geometry,
    gamma_l/2gamma_s = 0.2, coarse mesh).  Bound: the first curvature correction is O(h/rho) (= 0.06 here)
    for the height; the tip angle is local and must agree to 0.05 deg.  Measured at refinement 2: d theta =
    -0.002 deg, d height = +0.16 % (lam = 1), +0.11 % (lam = 1.5)."""
    s = _scene(1.0, 0.2)
    ra = fem.solve(s, refinement=1)
    rp = fem.solve(s, refinement=1, geometry="plane")
    for res in (ra, rp):  # both report the free surface in r' with the tip at r' = rho
        i_tip = int(np.flatnonzero(res.mesh.top_nodes == res.mesh.tip)[0])
        assert res.r[i_tip] == pytest.approx(s.drop_radius, rel=1e-12)
    assert rp.r[0] == pytest.approx(s.drop_radius - 40 * s.prestretched_thickness, rel=1e-12)
    dth = math.degrees(rp.theta - ra.theta)
    dh = rp.height / ra.height - 1.0
    print(f"plane - axi: theta {dth:+.4f} deg, height {100 * dh:+.3f} %, theta(1um) "
          f"{math.degrees(rp.angle_at(1e-6) - ra.angle_at(1e-6)):+.4f} deg")
    assert abs(dth) < 0.05
    assert abs(dh) < s.prestretched_thickness / s.drop_radius
