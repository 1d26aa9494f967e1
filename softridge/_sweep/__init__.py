"""Sweeps of scene fields with any registered model, on this machine or a dask.distributed cluster.

``grid`` (the definition and its expansion), ``task`` (the function every executor runs), ``execute``
(inline, process pool, concurrent.futures, dask), ``store`` (the CSV/Parquet file, resume), ``run``
(:func:`sweep`), ``errors``.  Importing this package is light (the modules above load when a sweep runs).
"""

from .errors import SweepError, Terminated

__all__ = ["sweep", "read_sweep", "SweepRun", "SweepError", "Terminated"]


def sweep(scene, vary, models, **options):
    """Run ``models`` over the grid ``vary`` of scene fields; the rows as the points finish.

    Parameters and behaviour: :func:`softridge._sweep.run.sweep` (imported on the first call, so that
    ``import softridge`` stays light).
    """
    from .run import sweep as run_sweep

    return run_sweep(scene, vary, models, **options)


def __getattr__(name):  # SweepRun and read_sweep load with the run module
    if name in ("SweepRun", "read_sweep"):
        from . import run

        return getattr(run, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
