"""Eshelby force (EDI), tip balances and the global vertical balance of the FEM (softridge.fem.eshelby/balance).

Coarse meshes (refinement 1-2, small loads): a few seconds each.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from softridge.scene import PAPER_SCENE

from softridge import fem
from softridge.fem.assembly import Assembler
from softridge.fem.balance import tip_balances, tip_bulk_force
from softridge.fem.eshelby import eshelby_force, result_eshelby_force, weight
from softridge.fem.mesh import build_mesh


def _scene(lam, ratio):
    return PAPER_SCENE.replace(stretch=lam, gamma_l=2 * ratio * PAPER_SCENE.gamma_s)


@pytest.fixture(scope="module")
def solved():
    """lam = 1.5, gamma_l/2gamma_s = 0.2, refinement 2 (axisymmetric, sliding tip)."""
    return fem.solve(_scene(1.5, 0.2), refinement=2)


@pytest.mark.parametrize("lam", [0.8, 1.0, 1.5])
def test_eshelby_force_vanishes_in_the_base_state(lam):
    """Reference: the prestretched base state (u = 0, P = mu/lam^4) is homogeneous, so f^E = 0 exactly.
    The domain term alone is NOT zero for lam != 1 (Sigma_zz = W_0 on the face, W_0 = mu/2 (2 lam^2 +
    lam^-4 - 3)): the hoop and loaded-face terms must cancel it."""
    s = PAPER_SCENE.replace(stretch=lam)
    h = s.prestretched_thickness
    m = build_mesh(s.drop_radius, h, s.drop_radius + 8 * h, refinement=1, h_min=1e-3 * s.elastocapillary_length)
    u = np.zeros((m.n_nodes, 2))
    p = np.full(m.n_vertices, s.shear_modulus / lam**4)
    e = eshelby_force(m, u, p, s.shear_modulus, lam, [h / 20, h / 4, 0.8 * h])
    scale = s.shear_modulus * h  # N/m
    assert np.all(np.abs(e.values) < 1e-12 * scale)
    if lam != 1.0:
        w0 = 0.5 * s.shear_modulus * (2 * lam**2 + lam**-4 - 3)
        assert np.all(np.abs(e.bulk[:, 1]) > 0.1 * w0 * h / 20)


def test_domain_integral_is_the_energy_derivative(solved):
    """Reference: the bulk part of the EDI is -(1/2 pi rho) dE_bulk/d eps for the relabelling
    X' -> X' + eps q e_k at fixed current positions (u -> u - eps q e_k), computed by central finite
    differences of the core's energy (Assembler.energy, gamma_s = 0, no load) on perturbed meshes.  This
    checks Sigma = L I - A^T P' and the hoop term Sigma_tt q / r' independently of their algebra."""
    r = solved
    s, mesh = r.scene, r.mesh
    R = 0.25 * mesh.thickness
    e = eshelby_force(mesh, r.u, r.p, s.shear_modulus, s.stretch, [R], inner_fraction=0.5)
    q = weight(mesh, R, 0.5)
    x = np.concatenate([r.u.ravel(), r.p])
    eps = 1e-4 * R
    for k in (0, 1):
        vals = []
        for sgn in (1.0, -1.0):
            shift = np.zeros_like(mesh.nodes)
            shift[:, k] = sgn * eps * q
            m2 = dataclasses.replace(mesh, nodes=mesh.nodes + shift)
            asm = Assembler(m2, s.shear_modulus, s.stretch, 0.0, s.contact_angle)
            x2 = x.copy()
            x2[: 2 * mesh.n_nodes] -= shift.ravel()
            vals.append(asm.energy(x2, 0.0))
        dE = (vals[0] - vals[1]) / (2 * eps)
        edi = (e.bulk[0, k] + e.hoop[0, k]) * 2 * math.pi * mesh.drop_radius
        assert abs(-dE - edi) < 1e-5 * abs(edi) + 1e-9 * s.gamma_l * 2 * math.pi * mesh.drop_radius


def test_eshelby_path_independence(solved):
    """Reference: f^E is path independent in the continuum (div Sigma = 0 with the hoop term; loaded-face
    term).  Over domains from l_s/10 to 0.8 h the spread must stay below 0.3 % of gamma_l (r) and 0.5 %
    (z) on this coarse mesh (measured: 1e-7 and 2.7e-3 of gamma_l at refinement 2, 8e-9 and 5e-4 at 3)."""
    s = solved.scene
    e = result_eshelby_force(solved, radii=np.geomspace(s.elastocapillary_length / 10, 0.8 * s.prestretched_thickness, 5))
    assert e.spread[0] < 3e-3 * s.gamma_l
    assert e.spread[1] < 5e-3 * s.gamma_l


def test_tip_bulk_force_closes_the_tip_node_equilibrium(solved):
    """Reference: the core's converged residual at the tip node, vertical: bulk + surface internal force =
    applied load on the node (ring force 2 pi rho gamma_l sin(alpha) plus the Laplace pressure's consistent
    share, from the core's load vector), to the Newton tolerance (1e-9 of 2 pi rho gamma_s)."""
    r, s = solved, solved.scene
    fb = tip_bulk_force(r.mesh, r.u, r.p, s.shear_modulus, s.stretch)
    asm = Assembler(r.mesh, s.shear_modulus, s.stretch, s.gamma_s, s.contact_angle)
    ring = s.gamma_l * asm.f_unit[2 * r.mesh.tip + 1]
    assert abs(fb[1] + r.tip_surface_force[1] - ring) < 1e-8 * 2 * math.pi * r.mesh.drop_radius * s.gamma_s


def test_bctl_residuals(solved):
    """BCTL1 without f^E is the discrete tip equilibrium up to the O(h_min) curvature part of the discrete
    surface force: below 1e-3 gamma_l.  BCTL2 = -gamma_l cos(alpha) + kink force - f^E_r by definition
    (sliding tip: the kink force is withheld from the material)."""
    b = tip_balances(solved)
    gl = solved.scene.gamma_l
    assert abs(b["bctl1"]["residual_without_eshelby"]) < 1e-3 * gl
    k = b["bctl2"]
    assert k["residual"] == pytest.approx(k["ring"] + k["kink_force"] - k["eshelby_r"], abs=1e-15)
    assert b["global_z"]["residual_rel"] < 1e-10


def test_small_drop_tip_imbalance_is_the_ring_force_on_the_prestretched_contact_line():
    """A small drop (rho = 20 um on H = 80 um, lam = 1, gamma_l/2gamma_s = 0.2, refinement 1): the contact line
    moves inward by ~5 %, and BCTL1's residual is the load model's gamma_l (1 - rho'/r_c) (the ring force is a
    dead load 2 pi rho' gamma_l, the surface forces act on 2 pi r_c; softridge.fem.balance docstring), the
    tip's own discrete imbalance (``residual_applied``) below 1e-3 gamma_l, as on the paper's scene.
    Reference: the tip node's discrete vertical equilibrium (Newton's third law at a converged state)."""
    s = PAPER_SCENE.replace(drop_radius=20e-6, gamma_l=2 * 0.2 * PAPER_SCENE.gamma_s)
    b = tip_balances(fem.solve(s, refinement=1))["bctl1"]
    stretch = b["contact_line_stretch"]
    assert stretch < 0.96
    assert b["residual_rel"] == pytest.approx(1.0 - 1.0 / stretch, abs=2e-3)
    assert abs(b["residual_applied"]) < 1e-3 * s.gamma_l


def test_tip_equilibrium_with_the_ring_force_as_applied(solved):
    """Paper's scene (the ``solved`` fixture): the contact line moves by 1e-4, and ``residual_applied`` is,
    like ``residual_without_eshelby``, below 1e-3 gamma_l."""
    b = tip_balances(solved)["bctl1"]
    assert abs(b["contact_line_stretch"] - 1.0) < 1e-3
    assert abs(b["residual_applied"]) < 1e-3 * solved.scene.gamma_l


def test_global_vertical_balance_without_laplace_pressure():
    """Reference: Newton's third law; without the Laplace pressure the base must carry the whole ring force
    2 pi rho gamma_l sin(alpha) (with it the applied total is zero and the check is weak)."""
    s = _scene(1.0, 0.1)
    r = fem.solve(s, refinement=1, laplace_pressure=False)
    b = tip_balances(r)
    ring = 2 * math.pi * s.drop_radius * s.gamma_l
    assert b["global_z"]["applied_z"] == pytest.approx(ring, rel=1e-12)
    assert b["global_z"]["reaction_z"] == pytest.approx(-ring, rel=1e-8)
