"""Running the tasks of a sweep: in this process, on a local process pool, on any concurrent.futures
executor, or on a dask.distributed cluster.  Each runner yields rows as chunks of points finish.

The pool this module starts itself uses the ``forkserver`` start method where there is one (``spawn``
elsewhere): workers never inherit the parent's threads (a progress bar, a dask client, Numba's thread
pool).  Its workers ignore SIGINT; on an interruption the parent terminates them.  When a worker dies
(killed, out of memory) the pool is started again and the unfinished points run again, up to
:data:`MAX_POOL_RESTARTS` times; then :class:`SweepError`.
"""

from __future__ import annotations

import functools
import multiprocessing
import os
from concurrent.futures import Executor, as_completed
from concurrent.futures.process import BrokenProcessPool, ProcessPoolExecutor

from .errors import SweepError
from .task import evaluate_chunk, reason_of, worker_init

__all__ = ["SweepError", "run_inline", "pool_map", "run_pool", "run_executor", "run_dask", "connect_dask",
           "is_dask_client", "cpu_count", "chunk", "MAX_POOL_RESTARTS"]

MAX_POOL_RESTARTS = 3
DASK_TIMEOUT = 5.0


def cpu_count() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def chunk(points, size: int) -> list[list]:
    """``points`` cut into lists of ``size`` (the last may be shorter)."""
    size = max(1, int(size))
    return [list(points[i:i + size]) for i in range(0, len(points), size)]


def run_inline(base, points, models):
    """Evaluate the points one after another in this process."""
    for index, fields in points:
        yield from evaluate_chunk(base, [(index, fields)], models)


def _collect(executor, task, chunks, on_broken):
    """Submit ``task(chunk)`` for every chunk, yield the items of its result (a list) as chunks finish;
    ``on_broken(exc, executor)`` returns a new executor (or raises) when the executor breaks, and the chunks
    not yet finished are submitted to it again.
    Futures still queued when the caller stops are cancelled."""
    pending = dict(enumerate(chunks))
    futures = {}
    try:
        while pending:
            futures = {executor.submit(task, pts): cid for cid, pts in pending.items()}
            try:
                for future in as_completed(futures):
                    try:
                        rows = future.result()
                    except BrokenProcessPool:
                        raise
                    except Exception as exc:  # noqa: BLE001 - e.g. a model function the workers cannot import
                        raise SweepError(f"a task failed in the executor: {reason_of(exc)}") from None
                    del pending[futures[future]]
                    yield from rows
            except BrokenProcessPool as exc:
                executor = on_broken(exc, executor)
    finally:
        for f in futures:
            f.cancel()


def _context():
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")


def _new_pool(workers: int, models) -> ProcessPoolExecutor:
    ctx = _context()
    if ctx.get_start_method() == "forkserver":
        ctx.set_forkserver_preload(["softridge._sweep.task", "softridge.inverse"])
    threads = max(1, cpu_count() // workers)
    return ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=worker_init,
                               initargs=(models, threads, dict(os.environ)))


def _terminate(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now: cancel what is queued, end the workers (a FEM solve may take minutes)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(timeout=5)


def pool_map(task, chunks, *, workers: int, models=()):
    """``task(chunk)`` for every chunk on a local process pool of ``workers`` processes, started and ended here
    (restarted when a worker dies, see the module docstring); yields the items of each result as it finishes.
    ``models``: ModelSpecs whose code the workers import at start."""
    pool = _new_pool(workers, models)
    restarts = 0

    def restart(exc, broken):
        nonlocal pool, restarts
        _terminate(broken)
        restarts += 1
        if restarts > MAX_POOL_RESTARTS:
            raise SweepError(f"the worker processes died {restarts} times ({reason_of(exc)})") from None
        pool = _new_pool(workers, models)
        return pool

    finished = False
    try:
        yield from _collect(pool, task, chunks, restart)
        finished = True
    finally:
        if finished:
            pool.shutdown(wait=True)
        else:
            _terminate(pool)


def run_pool(base, points, models, *, workers: int, chunksize: int):
    """Evaluate on a local process pool of ``workers`` processes, ``chunksize`` points per task."""
    task = functools.partial(evaluate_chunk, base, models=models)
    yield from pool_map(task, chunk(points, chunksize), workers=workers, models=models)


def run_executor(executor: Executor, base, points, models, *, chunksize: int):
    """Evaluate on a concurrent.futures executor the caller owns (it is not shut down here)."""

    def broken(exc, _):
        raise SweepError(f"the executor broke ({reason_of(exc)})") from None

    task = functools.partial(evaluate_chunk, base, models=models)
    yield from _collect(executor, task, chunk(points, chunksize), broken)


# ---- dask.distributed ----------------------------------------------------------------------------------
def is_dask_client(obj) -> bool:
    """True for a dask.distributed Client (checked without importing dask)."""
    return type(obj).__module__.split(".")[0] == "distributed" and hasattr(obj, "submit") and hasattr(obj, "nthreads")


def connect_dask(address: str, timeout: float | None = None):
    """A dask.distributed Client of the scheduler at ``address``; ValueError within ``timeout`` s (default
    :data:`DASK_TIMEOUT`) if it cannot be reached."""
    timeout = DASK_TIMEOUT if timeout is None else float(timeout)
    try:
        import distributed
    except ImportError:
        raise ValueError("running on dask needs dask.distributed: pip install 'softridge[dask]'") from None
    try:
        return distributed.Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ValueError(f"cannot reach the dask scheduler at {address} within {timeout:g} s "
                         f"({reason_of(exc)})") from None


def dask_workers(client) -> int:
    """Worker threads of the cluster (at least 1)."""
    try:
        return max(1, sum(client.nthreads().values()))
    except Exception:  # noqa: BLE001 - only used to size chunks
        return 1


def run_dask(client, base, points, models, *, chunksize: int):
    """Evaluate on a dask.distributed cluster; a point that keeps killing its worker (dask's KilledWorker)
    becomes rows with that reason, any other failure of the cluster raises SweepError."""
    import distributed

    chunks = chunk(points, chunksize)
    # scatter the shared inputs once instead of pickling them into every task
    base_f, models_f = client.scatter([base, list(models)], broadcast=True, hash=False)
    futures = {client.submit(evaluate_chunk, base_f, pts, models_f, pure=False): pts for pts in chunks}
    try:
        for future in distributed.as_completed(futures, loop=client.loop):
            try:
                rows = future.result()
            except distributed.KilledWorker as exc:
                rows = [_failed_row(index, fields, models, f"worker died on this point ({reason_of(exc)})")
                        for index, fields in futures[future]]
            except Exception as exc:  # noqa: BLE001
                raise SweepError(f"dask task failed: {reason_of(exc)}") from None
            yield from rows
    finally:
        left = [f for f in futures if not f.done()]
        if left:
            client.cancel(left)


def _failed_row(index, fields, models, reason):
    row = {"index": index, **fields}
    for spec in models:
        row.update(dict.fromkeys(spec.value_columns))
        row[spec.error_column] = reason
    row["seconds"] = None
    return row
