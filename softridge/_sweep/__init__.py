"""Sweeps of scene fields with any registered model, on this machine or a dask.distributed cluster.

``grid`` (the definition and its expansion), ``task`` (the function every executor runs), ``execute``
(inline, process pool, concurrent.futures, dask), ``store`` (the CSV/Parquet file, resume), ``run``
(:func:`sweep`).
"""

from .execute import SweepError, connect_dask
from .grid import Plan, make_plan, parse_values, parse_vary
from .run import SweepRun, Terminated, sweep
from .store import read_sweep

__all__ = ["sweep", "SweepRun", "SweepError", "Terminated", "read_sweep", "parse_vary", "parse_values",
           "make_plan", "Plan", "connect_dask"]
