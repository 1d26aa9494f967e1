"""A sweep task with several named columns (``softridge._sweep.grid.ColumnsTask``), and the native thread pools
of the pool workers.

Reference values: the task function called directly on the same scenes (tests/sweep_models.py).
"""

from __future__ import annotations

import math
import os

import pytest

from softridge import sweep
from softridge._sweep import read_sweep
from softridge._sweep.grid import ColumnsTask
from softridge.scene import PAPER_SCENE

import sweep_models

TASK = ColumnsTask("two", "sweep_models:two_columns", (("angle", "rad"), ("scaled", "N/m"), ("blas_threads", "1")))
GL = [0.012, 0.03, 0.048]  # q = 0.2, 0.5, 0.8


def test_columns_task_rows_inline_and_csv(tmp_path):
    """Each column holds the function's value; NaN becomes an empty cell (None), the error column stays empty;
    the CSV header carries the columns and their units; resume keeps the rows."""
    out = tmp_path / "c.csv"
    rows = sorted(sweep(PAPER_SCENE, {"gamma_l": GL}, [TASK], executor="inline", out=out,
                        options={"two": {"scale": 2.0}}), key=lambda r: r["index"])
    for r, gl in zip(rows, GL):
        direct = sweep_models.two_columns(PAPER_SCENE.replace(gamma_l=gl), scale=2.0)
        assert r["angle"] == direct["angle"]
        assert r["two_error"] is None
        if math.isnan(direct["scaled"]):
            assert r["scaled"] is None
        else:
            assert r["scaled"] == direct["scaled"]
    meta, back = read_sweep(out)
    assert meta["definition"]["tasks"]["two"]["columns"][0] == ["angle", "rad"]
    assert sorted(back, key=lambda r: r["index"]) == rows
    text = out.read_text()
    assert "scaled [N/m]" in text
    again = sweep(PAPER_SCENE, {"gamma_l": GL}, [TASK], executor="inline", out=out, resume=True,
                  options={"two": {"scale": 2.0}})
    assert list(again) == [] and len(again.previous) == 3


def test_columns_task_failure_is_a_row_with_its_reason():
    """A scene the task refuses gives empty columns and the reason in <name>_error."""
    rows = list(sweep(PAPER_SCENE, {"stretch": [0.5, 1.0]}, [TASK], executor="inline"))
    bad = next(r for r in rows if r["stretch"] == 0.5)
    assert bad["angle"] is None and "stretch" in bad["two_error"]
    good = next(r for r in rows if r["stretch"] == 1.0)
    assert good["angle"] is not None and good["two_error"] is None


def test_pool_workers_use_their_share_of_the_cores():
    """Two pool workers on this machine: each worker's OpenBLAS pools are sized to cores // 2 (at least 1),
    and the rows equal the inline ones."""
    from softridge._sweep.execute import cpu_count

    pool = sorted(sweep(PAPER_SCENE, {"gamma_l": GL}, [TASK], executor="pool", workers=2),
                  key=lambda r: r["index"])
    inline = sorted(sweep(PAPER_SCENE, {"gamma_l": GL}, [TASK], executor="inline"), key=lambda r: r["index"])
    assert [r["angle"] for r in pool] == [r["angle"] for r in inline]
    expected = int(os.environ.get("OPENBLAS_NUM_THREADS", max(1, cpu_count() // 2)))  # an explicit setting wins
    assert all(r["blas_threads"] == expected for r in pool)


def test_columns_clash_is_refused():
    """Two tasks with the same column name are refused (one line)."""
    other = ColumnsTask("other", "sweep_models:two_columns", (("angle", "rad"),))
    with pytest.raises(ValueError, match="twice"):
        sweep(PAPER_SCENE, {"gamma_l": GL}, [TASK, other], executor="inline")
