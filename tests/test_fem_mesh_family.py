"""Mesh families of the FEM (``softridge.fem.mesh.level_options``, ``FemOptions.mesh``)."""

import math

import numpy as np
import pytest

from softridge.fem import solve
from softridge.fem.mesh import build_mesh, level_options
from softridge.fem.post import height
from softridge.scene import PAPER_SCENE


def _mesh(scene, level, family="narrow"):
    h = scene.prestretched_thickness
    rho = scene.drop_radius
    return build_mesh(rho, h, rho + 40 * h, refinement=level, h_min=1e-4 * scene.elastocapillary_length,
                      **level_options(family, level))


def _ndofs(m):
    return 2 * m.n_nodes + m.n_vertices


@pytest.mark.parametrize("lam, level, ndofs", [(0.75, 2, 12191), (1.0, 1, 3832), (1.0, 2, 12713), (1.0, 3, 44526),
                                               (2.0, 2, 17123), (2.0, 3, 61569)])
def test_narrow_levels_are_unchanged(lam, level, ndofs):
    """The narrow family builds the meshes the fast table was made with.  Reference: the unknowns of
    the default solves on the paper's scene in benchmarks/README.md ("The nested default FEM solve",
    measured on main 7174470)."""
    assert level_options("narrow", level) == {}
    assert _ndofs(_mesh(PAPER_SCENE.replace(stretch=lam), level)) == ndofs


def test_wide_family_keeps_the_coarse_levels_and_thins_the_fine_ones():
    """'wide': levels 0-2 are the narrow meshes node for node (the nested solve's continuation and the
    error estimate's parent of level 3 are the narrow ones); from level 3 on, the columns of the blocks
    are at most 1.5 h wide, so fewer unknowns.  Reference: the narrow meshes; the level-3 counts on the
    paper's scene (27603, 26893, 25918 at lam 0.75, 1, 2, against 42695, 44526, 61569) are those of
    benchmarks/README.md ("Mesh sized for the target"); the narrow ones are the meshes of the fast table."""
    for lam, wide3 in ((0.75, 27603), (1.0, 26893), (2.0, 25918)):
        scene = PAPER_SCENE.replace(stretch=lam)
        for level in (0, 1, 2):
            a, b = _mesh(scene, level), _mesh(scene, level, "wide")
            assert np.array_equal(a.nodes, b.nodes) and np.array_equal(a.triangles, b.triangles)
        h = scene.prestretched_thickness
        m = _mesh(scene, 3, "wide")
        xv = np.sort(m.nodes[: m.n_vertices][m.nodes[: m.n_vertices, 1] == 0.0, 0])  # base vertices
        far = xv[(xv > m.drop_radius + 3 * h) & (xv < m.length - 3 * h)]
        assert 1.4 * h < np.diff(far).max() <= 1.5 * h * (1 + 1e-12)
        assert _ndofs(m) == wide3 < _ndofs(_mesh(scene, 3))


def test_wide_mesh_changes_values_within_the_discretisation_error():
    """A refinement-3 solve on the wide family agrees with the narrow one within the narrow one's own error
    estimate, and its estimate comes from the narrow level 2 (lam = 1.2, gamma_l/2gamma_s = 0.5;
    reference: the narrow refinement-3 and refinement-2 solves)."""
    scene = PAPER_SCENE.replace(stretch=1.2, gamma_l=2 * PAPER_SCENE.gamma_s * 0.5)
    d, w = solve(scene, refinement=3, mesh="narrow"), solve(scene, refinement=3, mesh="wide")
    assert w.ndofs < d.ndofs
    assert abs(w.height - d.height) <= d.error["height"]
    assert abs(w.angle_at(1e-6) - d.angle_at(1e-6)) <= d.error["theta_1um"]
    assert abs(w.theta - d.theta) <= d.error["theta"]
    pm, pu = d._parent
    assert w.error["height"] == pytest.approx(abs(w.height - height(pm, pu)), rel=1e-9)


def test_unknown_mesh_family_is_refused():
    with pytest.raises(ValueError, match="mesh must be one of"):
        solve(PAPER_SCENE, mesh="fine")
    with pytest.raises(ValueError, match="mesh must be one of"):
        level_options("fine", 2)
