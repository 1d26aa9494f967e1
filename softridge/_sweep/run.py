"""``sweep``: evaluate registered models over a grid (or a zipped list) of scenes, streaming rows to a file."""

from __future__ import annotations

import math
from typing import Any, Callable, Iterator, Mapping, Sequence

from ..scene import Scene
from .errors import SweepError, Terminated

__all__ = ["sweep", "read_sweep", "SweepRun", "INLINE_POINTS", "MAX_CHUNK"]

INLINE_POINTS = 20000
"""Without an executor, a sweep of closed-form models (none with ``uses_scene``) up to this many points runs
in this process: below it a plain loop beats starting a pool (benchmarks/sweep_overhead.py)."""

MAX_CHUNK = 5000
"""Most points in one task of a closed-form sweep (expensive models run one point per task)."""


def _failed(row: dict, plan) -> bool:
    return any(row.get(m.error_column) is not None for m in plan.models)


class SweepRun:
    """The iterator that :func:`sweep` returns: rows (dicts) as points finish; also a context manager.

    Attributes
    ----------
    plan : Plan
        The expanded sweep (``plan.points``, ``plan.columns``, ``plan.definition``).
    total : int
        Points in the sweep.
    previous : list of dict
        Rows already in the output file (``resume``); they are not yielded again.
    executor : str
        How the points run: "inline", "pool", "executor" or "dask".
    """

    def __init__(self, plan, store, todo, runner, kind, previous, progress, owned_client=None):
        self.plan, self.total, self.previous, self.executor = plan, len(plan.points), previous, kind
        self._store, self._todo, self._runner, self._progress = store, todo, runner, progress
        self._client = owned_client
        self._gen = self._rows()

    def __iter__(self) -> Iterator[dict]:
        return self

    def __next__(self) -> dict:
        return next(self._gen)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def close(self) -> None:
        """Stop: end the workers, close the file (whole rows only), disconnect a client opened here."""
        self._gen.close()
        self._release()

    def _release(self):
        if self._store is not None:
            self._store.close()
        if self._client is not None:
            client, self._client = self._client, None
            client.close()

    def _rows(self):
        done = len(self.previous)
        failed = sum(_failed(r, self.plan) for r in self.previous)
        old = _install_sigterm()
        rows = self._runner()
        saved = done
        try:
            if self._progress is not None:
                self._progress(done, failed, self.total)
            for row in rows:
                if self._store is not None:
                    self._store.append(row)
                    saved += 1
                done += 1
                failed += _failed(row, self.plan)
                if self._progress is not None:
                    self._progress(done, failed, self.total)
                yield row
        except SweepError as exc:
            where = (f"; {saved} of {self.total} points are saved in {self._store.path}, resume to run the rest"
                     if self._store is not None else "")
            raise SweepError(f"{exc}{where}") from None
        finally:
            rows.close()
            self._release()
            _restore_sigterm(old)


def _raise_terminated(signum, frame):
    raise Terminated(f"signal {signum}")


def _install_sigterm():
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return None
    if signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        return None
    signal.signal(signal.SIGTERM, _raise_terminated)
    return signal.SIG_DFL


def _restore_sigterm(old):
    import signal
    import threading

    if old is not None and threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, old)


def sweep(scene: Scene, vary: Mapping[str, Any], models: str | Sequence[str], *, executor=None,
          workers: int | None = None, zip: bool = False, out=None, resume: bool = False, force: bool = False,
          progress: Callable[[int, int, int], None] | None = None, options: Mapping[str, Mapping] | None = None,
          chunksize: int | None = None) -> SweepRun:
    """Evaluate registered models at every point of a sweep of scene fields; rows as the points finish.

    Parameters
    ----------
    scene : Scene
        The base scene; each point is ``scene.replace(**fields)``.
    vary : mapping
        ``{field: values}``: a Scene field (or alias: mu, H, radius, rho, lam, alpha) to a list of values (SI
        numbers or strings with units), a ``"START:STOP:N"`` range (both ends included, units allowed) or a
        comma list.  Several fields make a grid, the first one varying slowest.
    models : str or sequence of str
        Names in :data:`softridge.inverse.ANGLE_MODELS` (column ``theta_<name>``, rad) or height models
        (``"height"`` = the incremental ridge height, column ``height``, m; ``"height-<name>"`` for others).
        Looked up at call time: a model registered later is sweepable.
    executor : None, "inline", "pool", concurrent.futures.Executor, dask.distributed.Client or str
        None: a sweep of closed-form models (no ``uses_scene``) of at most :data:`INLINE_POINTS` points runs in
        this process ("inline"), any other on a local process pool ("pool") of ``workers`` processes (default:
        the cores), which this call starts and ends.  An Executor or Client is used as given and left open;
        any other string is the address of a dask.distributed scheduler (connected here, within 5 s, closed at
        the end).  Every executor runs the same task, :func:`softridge._sweep.task.evaluate_chunk`.
    zip : bool
        Pair the fields' values side by side (same lengths) instead of a grid.
    out : str or Path, optional
        CSV file (Parquet if the name ends in ``.parquet``; needs pyarrow) that receives each row at once,
        under a commented header with the scene, the sweep definition and the package version.
    resume : bool
        Keep the rows already in ``out`` (same definition required) and run only the missing points; a point
        that failed stays failed.  Without ``resume`` an existing ``out`` is refused.
    force : bool
        Overwrite an existing ``out`` (whatever sweep it holds).
    progress : callable, optional
        ``progress(done, failed, total)``, called once at the start and after each row (counts include rows
        kept by ``resume``; ``failed`` counts points where some model gave no value).
    options : mapping, optional
        ``{model name: {keyword: value}}`` passed to that model's function, e.g. ``{"fem": {"refinement": 1}}``;
        part of the definition.
    chunksize : int, optional
        Points per task (default: 1 for models with ``uses_scene``, else a quarter of a worker's share, at
        most :data:`MAX_CHUNK`).

    Returns
    -------
    SweepRun
        Iterator of row dicts: ``index`` (position in the sweep), the varied fields, per model the value (SI,
        None when it has none) and ``<column>_error`` (None, or one line: a ValueError of the model, a FEM that
        did not converge, a refused scene), ``seconds`` (wall time of the point).  Rows come in the order
        points finish.  Ctrl-C or SIGTERM (main thread) ends the workers and leaves whole rows in ``out``.

    Raises
    ------
    ValueError
        One line: unknown field or model, a bad range (N <= 0, START = STOP with N > 1), an unreachable
        scheduler, an existing ``out`` of a different sweep without ``force``, Parquet without pyarrow.
    SweepError
        (While iterating) the executor itself failed repeatedly; the finished rows are in ``out``.
    """
    from concurrent.futures import Executor

    from .execute import (connect_dask, cpu_count, dask_workers, is_dask_client, run_dask, run_executor, run_inline,
                          run_pool)
    from .grid import make_plan
    from .store import open_store

    plan = make_plan(scene, vary, models, zip=zip, options=options)
    if resume and out is None:
        raise ValueError("resume needs an output file (out)")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if chunksize is not None and (isinstance(chunksize, bool) or not isinstance(chunksize, int) or chunksize < 1):
        raise ValueError(f"chunksize must be an integer >= 1, got {chunksize!r}")
    owned = None
    if isinstance(executor, str) and executor not in ("inline", "pool"):
        owned = executor = connect_dask(executor)
    elif not (executor is None or executor in ("inline", "pool") or is_dask_client(executor)
              or isinstance(executor, Executor)):
        raise ValueError(f"executor must be None, 'inline', 'pool', a concurrent.futures Executor, a dask.distributed "
                         f"Client or a scheduler address, got {type(executor).__name__}")
    try:
        store = None if out is None else open_store(out, plan, resume=resume, force=force)
    except BaseException:
        if owned is not None:
            owned.close()
        raise
    previous = [] if store is None else list(store.rows)
    done = {r["index"] for r in previous}
    todo = [p for p in plan.points if p[0] not in done]
    expensive = any(m.entry.uses_scene for m in plan.models)

    def size(n_workers):
        if chunksize is not None:
            return chunksize
        if expensive:
            return 1
        return max(1, min(MAX_CHUNK, math.ceil(len(todo) / (4 * n_workers))))

    if executor == "inline" or (executor is None and not expensive and len(todo) <= INLINE_POINTS) or not todo:
        kind, runner = "inline", lambda: run_inline(scene, todo, plan.models)
    elif executor is None or executor == "pool":
        n = workers or cpu_count()
        n = max(1, min(n, len(todo)))
        kind, runner = "pool", lambda: run_pool(scene, todo, plan.models, workers=n, chunksize=size(n))
    elif is_dask_client(executor):
        n = dask_workers(executor)
        kind, runner = "dask", lambda: run_dask(executor, scene, todo, plan.models, chunksize=size(n))
    else:
        n = getattr(executor, "_max_workers", None) or cpu_count()
        kind, runner = "executor", lambda: run_executor(executor, scene, todo, plan.models, chunksize=size(n))
    return SweepRun(plan, store, todo, runner, kind, previous, progress, owned)


def read_sweep(path) -> tuple[dict, list[dict]]:
    """(meta, rows) of a sweep's output file (CSV or Parquet): ``meta["definition"]`` is the sweep definition,
    ``meta["version"]`` the softridge version that wrote it; the rows as :func:`sweep` yielded them (SI, None
    where a model gave no value), in the order they finished."""
    from .store import read_sweep as read

    return read(path)
