"""``softridge tables build``: the shipped table is what the build's solves give (reproducible from the CSV).

Reference: ``benchmarks/fast_nonlinear_build/solves*.csv`` (every FEM solve of the build's three stages and of the
later held-out draws that made ``softridge/data/fast_nonlinear.npz``), the refinement-3 solves of its nodes and
held-out scenes (``benchmarks/fast_nonlinear_build_r3/*.csv``) and the shipped npz itself.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from cli_helpers import run

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "benchmarks" / "fast_nonlinear_build"
BUILD_R3 = ROOT / "benchmarks" / "fast_nonlinear_build_r3"
STAGES = ("solves.csv", "solves_2.csv", "solves_3.csv")
SHIPPED = ROOT / "softridge" / "data" / "fast_nonlinear.npz"


def test_assemble_only_reproduces_the_shipped_table(tmp_path):
    """`tables build --assemble-only` on the build's solves (and the held-out scenes' refinement-3 solves next to
    them, ``DIR_r3``) gives the shipped arrays exactly, and the same stated error (to 1e-9 relative: the stated error is a reduction
    whose last bits follow the numpy version, 1e-14 between 2.x releases)."""
    from softridge._fast_nonlinear import build as B

    out = tmp_path / "build"
    out.mkdir()
    for path in BUILD.glob("solves*.csv"):
        shutil.copy(path, out / path.name)
    shutil.copytree(BUILD_R3, tmp_path / "build_r3")
    result = run("tables", "build", "--out", str(out), "--assemble-only")
    assert result.exit_code == 0, result.output
    with np.load(out / "fast_nonlinear.npz") as new, np.load(SHIPPED) as old:
        for key in ("q_nodes", "lam_nodes", "h_nodes", "u_nodes", "phi", "phi_err", "hn", "hn_err", "solved",
                    "filled", *(f"{d}_{k}" for d in B.DRAWS
                                for k in ("points", "phi", "hn", "phi_r3", "hn_r3"))):
            assert key in old.files and np.array_equal(new[key], old[key], equal_nan=True), key
        stated = [json.loads(str(z["provenance"]))["stated_error"] for z in (new, old)]
        assert _close(*stated)  # reductions over the held-out errors: equal to rounding (numpy's summation order)


def _close(a, b):
    """Nested dicts / lists of numbers and strings equal, the numbers to 1e-9 relative."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_close(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return isinstance(b, (list, tuple)) and len(a) == len(b) and all(_close(x, y) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return bool(np.isclose(a, b, rtol=1e-9, atol=0.0, equal_nan=True))
    return a == b


def test_unknown_action_and_bad_workers_are_one_line_errors(tmp_path):
    """A wrong action or worker count: exit 2, one line."""
    result = run("tables", "rebuild", "--out", str(tmp_path))
    assert result.exit_code == 2 and "unknown action" in result.output
    result = run("tables", "build", "--out", str(tmp_path), "--workers", "0")
    assert result.exit_code == 2 and "--workers" in result.output


def test_a_cut_short_second_stage_leaves_its_unfinished_planes_out(tmp_path):
    """The first rows of solves_2.csv only (the second held-out draw and part of the first added plane): the
    table keeps the stage-1 nodes, and the held-out rows it has."""
    from softridge._fast_nonlinear import build as B
    from softridge._fast_nonlinear import coords as C

    if not (BUILD / "solves_2.csv").exists():
        pytest.skip("no second stage in this build")
    shutil.copy(BUILD / "solves.csv", tmp_path / "solves.csv")
    lines = (BUILD / "solves_2.csv").read_text().splitlines(keepends=True)
    header = [ln for ln in lines if ln.startswith("#")]
    body = [ln for ln in lines if not ln.startswith("#")]
    (tmp_path / "solves_2.csv").write_text("".join(header + body[:1 + B.N_HELDOUT_2 + 5]))  # column line + rows
    summary = B.assemble(tmp_path)
    assert summary["added_stretch"] == [] and summary["added_H"] == []
    with np.load(tmp_path / "fast_nonlinear.npz") as t:
        assert list(t["lam_nodes"]) == sorted(B.LAM_ORDER) and list(t["h_nodes"]) == list(C.H_NODES)
        assert 0 < len(t["ho2_points"]) <= B.N_HELDOUT_2


def _cut(src: Path, dst: Path, keep) -> None:
    """Copy the sweep file ``src`` to ``dst`` with only the rows whose index satisfies ``keep``."""
    lines = src.read_text().splitlines(keepends=True)
    head = [ln for ln in lines if ln.startswith("#")]
    body = [ln for ln in lines if not ln.startswith("#")]
    dst.write_text("".join(head + body[:1] + [ln for ln in body[1:] if keep(int(ln.split(",", 1)[0]))]))


def test_a_third_stage_plane_enters_only_when_its_solves_up_to_q_split_are_done(tmp_path):
    """Stage 3 cut just before and just after the last q <= Q_SPLIT solve of its first plane (u = 0.75): the
    plane is absent, then present, no other plane enters, and its nodes above Q_SPLIT (not solved yet) are
    interpolated in the table without the plane (its value there, so q above Q_SPLIT is served as before) or,
    next to a node the FEM could not solve, filled (refused)."""
    from softridge._fast_nonlinear import build as B
    from softridge._fast_nonlinear import coords as C
    from softridge._fast_nonlinear.table import load

    if not (BUILD / "solves_3.csv").exists():
        pytest.skip("no third stage in this build")
    for name in STAGES[:2]:
        shutil.copy(BUILD / name, tmp_path / name)
    pts = B.stage3_points()
    axis, value = C.STAGE3_PLANES[0]
    plane = set(B._plane(axis, value, B._stage2_grid(), [q for q in C.Q_NODES if q <= B.Q_SPLIT]))
    last = max(i for i, (r, p) in enumerate(pts) if r == "train" and p in plane)
    tables = []
    for n, expect in ((last, []), (last + 1, [[axis, value]])):
        _cut(BUILD / "solves_3.csv", tmp_path / "solves_3.csv", lambda i: i < n)
        summary = B.assemble(tmp_path, target=tmp_path / f"t{n}.npz")
        assert summary["added_stage3"] == expect and summary["added_stage3_above_q_split"] == [], n
        load.cache_clear()
        tables.append(load(str(tmp_path / f"t{n}.npz")))
        assert sorted(tables[-1].data["u_nodes"]) == sorted(list(C.U_NODES) + [v for _, v in expect])
        assert len(tables[-1].data["lam_nodes"]) == len(C.LAM_NODES) + len(C.ADDED_LAM_NODES)
    before, after = tables
    d = after.data
    iu = list(d["u_nodes"]).index(value)
    above = np.nonzero(d["q_nodes"] > B.Q_SPLIT)[0]
    interp = {(n["q"], n["lam"], n["H/l_s"], n["u"]) for n in after.provenance["interpolated_nodes"]}
    assert interp and all(p[3] == value and p[0] > B.Q_SPLIT for p in interp)
    for iq in above:
        for il, lam in enumerate(d["lam_nodes"]):
            for ih, h in enumerate(d["h_nodes"]):
                p = (float(d["q_nodes"][iq]), float(lam), float(h), value)
                assert not d["solved"][iq, il, ih, iu] and (p in interp) != bool(d["filled"][iq, il, ih, iu]), p
                if p in interp:
                    assert np.allclose(after.values_at(*p), before.values_at(*p), rtol=1e-12, atol=0), p


def test_two_level_fem_error_takes_the_smaller_and_falls_back_on_nan():
    """E = min(estimate, K |next - value|) per quantity; the estimate where the next level is missing (NaN), the
    measured change where the estimate is (hand-computed values, K = 3 angles, 2 height)."""
    from softridge._fast_nonlinear import validate as V

    phi = np.array([[1.0, 2.0, 3.0]])
    est = np.array([[0.5, np.nan, 0.01]])
    nxt = np.array([[1.1, 2.2, np.nan]])
    pe, he = V.two_level_fem_error(phi, est, np.array([1.0, 1.0]), np.array([0.1, 0.01]), nxt,
                                   np.array([1.01, np.nan]), k_angle=3.0, k_height=2.0)
    assert np.allclose(pe, [[0.3, 0.6, 0.01]]) and np.allclose(he, [0.02, 0.01])


def test_node_fem_error_is_the_two_level_term_where_refinement_3_exists(tmp_path):
    """At the nodes with a refinement-3 solve in ``DIR_r3`` the table's FEM error is min(estimate, K |FEM(3) -
    FEM(2)|) (recomputed from the two CSV rows of stage-1 nodes), elsewhere the estimate."""
    from softridge._fast_nonlinear import build as B
    from softridge._fast_nonlinear import validate as V

    B.assemble(BUILD, target=tmp_path / "est.npz", node_next_level=False)
    B.assemble(BUILD, target=tmp_path / "two.npz")
    nxt = B._next_level(BUILD_R3)
    rows = B._read(BUILD, "solves.csv")[1]
    index = {p: k for k, (r, p) in enumerate(B.build_points()) if r == "train"}
    with np.load(tmp_path / "est.npz") as e, np.load(tmp_path / "two.npz") as t:
        est, two, solved = e["phi_err"], t["phi_err"], t["solved"]
        nodes = [t[k] for k in ("q_nodes", "lam_nodes", "h_nodes", "u_nodes")]
        n_next = json.loads(str(t["provenance"]))["node_next_level"]["solved"]
    assert 0 < n_next <= solved.sum()
    checked = 0
    for i in zip(*np.nonzero(solved)):
        p = tuple(float(nodes[a][i[a]]) for a in range(4))
        v3 = B._next_values(nxt, p)
        if v3 is None:
            assert np.array_equal(two[i], est[i], equal_nan=True), p
        elif index.get(p) in rows:
            v2 = B._values(rows[index[p]], p)
            pe, _ = V.two_level_fem_error(v2[0], v2[1], v2[2], v2[3], v3[0], v3[2])
            assert np.allclose(two[i], pe, rtol=1e-12, atol=0, equal_nan=True), p
            assert np.all(~(two[i] > est[i])), p
            checked += 1
    assert checked >= 100


def test_kink_draws_lie_inside_the_kink_zone():
    """The held-out scenes drawn for the kink zone's own bound are inside it, the uniform draws cover the domain."""
    from softridge._fast_nonlinear import build as B
    from softridge._fast_nonlinear import coords as C

    for pre, _, n, _, kink in B.LATER_DRAWS:
        pts = [p for _, p in B.later_points(pre)]
        assert len(pts) == n
        inside = [C.in_kink_zone(p[1], p[2]) for p in pts]
        assert all(inside) if kink else not all(inside)
