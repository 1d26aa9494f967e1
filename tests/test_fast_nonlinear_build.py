"""``softridge tables build``: the shipped table is what the build's solves give (reproducible from the CSV).

Reference: ``benchmarks/fast_nonlinear_build/solves.csv`` (every FEM solve of the build that made
``softridge/data/fast_nonlinear.npz``) and the shipped npz itself.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from cli_helpers import run

ROOT = Path(__file__).resolve().parents[1]
SOLVES = ROOT / "benchmarks" / "fast_nonlinear_build" / "solves.csv"
SHIPPED = ROOT / "softridge" / "data" / "fast_nonlinear.npz"


def test_assemble_only_reproduces_the_shipped_table(tmp_path):
    """`tables build --assemble-only` on the build's solves gives the shipped arrays exactly."""
    shutil.copy(SOLVES, tmp_path / "solves.csv")
    result = run("tables", "build", "--out", str(tmp_path), "--assemble-only")
    assert result.exit_code == 0, result.output
    with np.load(tmp_path / "fast_nonlinear.npz") as new, np.load(SHIPPED) as old:
        for key in ("q_nodes", "lam_nodes", "h_nodes", "u_nodes", "phi", "phi_err", "hn", "hn_err", "solved",
                    "filled", "ho_points", "ho_phi", "ho_hn"):
            assert np.array_equal(new[key], old[key], equal_nan=True), key


def test_unknown_action_and_bad_workers_are_one_line_errors(tmp_path):
    """A wrong action or worker count: exit 2, one line."""
    result = run("tables", "rebuild", "--out", str(tmp_path))
    assert result.exit_code == 2 and "unknown action" in result.output
    result = run("tables", "build", "--out", str(tmp_path), "--workers", "0")
    assert result.exit_code == 2 and "--workers" in result.output
