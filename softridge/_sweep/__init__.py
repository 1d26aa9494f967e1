"""Sweeps of scene fields with any registered model, on this machine or a dask.distributed cluster.

``grid`` (the definition and its expansion), ``task`` (the function every executor runs), ``execute``
(inline, process pool, concurrent.futures, dask), ``store`` (the CSV/Parquet file, resume), ``run``
(:func:`sweep`), ``errors``.  Importing this package is light (the modules above load when a sweep runs).
"""

from .errors import SweepError, Terminated
from .run import SweepRun, read_sweep, sweep

__all__ = ["sweep", "read_sweep", "SweepRun", "SweepError", "Terminated"]
