"""The unit of work of a sweep: evaluate every requested model at a few points (one task per chunk).

This is the function the executors run (in this process, in a process pool worker or on a
dask.distributed worker); it imports nothing heavy itself: a model's module (the FEM, the Numba kernels)
is imported by the model on its first call, so a worker process loads it, and its Numba cache, once.
A model that fails at a point gives no value and a one-line reason there; the other models and the
other points go on.
"""

from __future__ import annotations

import math
import os
import signal
import time

__all__ = ["evaluate_point", "evaluate_chunk", "worker_init", "reason_of", "limit_native_threads", "THREAD_VARIABLES"]


def reason_of(exc: BaseException) -> str:
    """One line saying why a model gave no value: the message of a ValueError, else ``Type: message``."""
    message = " ".join(str(exc).split())
    if isinstance(exc, ValueError):
        return message or type(exc).__name__
    return f"{type(exc).__name__}: {message}" if message else type(exc).__name__


def evaluate_point(base, index: int, fields: dict, models) -> dict:
    """The row of one point: ``index``, the varied ``fields``, per model its SI value (or None) and the reason
    it has none (or None), and ``seconds`` (wall time of the point).

    ``base.replace(**fields)`` is the scene; a refused scene (a stretch below the Biot point, ...) gives the
    same reason to every model.  Any Exception of a model (ValueError where it has no answer, a FEM that did
    not converge, ...) is caught; KeyboardInterrupt and SystemExit are not.
    """
    start = time.perf_counter()
    row = {"index": index, **fields}
    try:
        scene = base.replace(**fields)
        refused = None
    except ValueError as exc:
        scene, refused = None, f"scene refused: {reason_of(exc)}"
    for spec in models:
        if spec.kind == "columns":
            row.update(_columns_values(spec, scene, refused))
            continue
        value, reason = None, refused
        if scene is not None:
            try:
                value = float(spec.entry(scene, **dict(spec.options))) if spec.options else float(spec.entry(scene))
                if not math.isfinite(value):
                    value, reason = None, f"model returned {value!r}"
            except Exception as exc:  # noqa: BLE001 - one failed model must not stop the sweep
                value, reason = None, reason_of(exc)
        row[spec.column] = value
        row[spec.error_column] = reason
    row["seconds"] = time.perf_counter() - start
    return row


def _columns_values(spec, scene, refused) -> dict:
    """The values of a ColumnsTask at one point (None where it has none) and its ``<name>_error``."""
    names = spec.value_columns
    out = dict.fromkeys(names)
    out[spec.error_column] = refused
    if scene is None:
        return out
    try:
        values = spec.entry(scene, **dict(spec.options))
        for name in names:
            v = values.get(name)
            out[name] = None if v is None or not math.isfinite(float(v)) else float(v)
    except Exception as exc:  # noqa: BLE001 - one failed point must not stop the sweep
        out = dict.fromkeys(names)
        out[spec.error_column] = reason_of(exc)
    return out


def evaluate_chunk(base, points, models) -> list[dict]:
    """Rows of :func:`evaluate_point` for ``points`` = [(index, fields), ...], in order."""
    return [evaluate_point(base, index, fields, models) for index, fields in points]


THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
                    "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS", "NUMBA_NUM_THREADS")
"""The environment variables that size the native thread pools (BLAS/LAPACK, OpenMP, Numba) of a worker."""

_OPENBLAS_SETTERS = ("openblas_set_num_threads", "openblas_set_num_threads64_", "scipy_openblas_set_num_threads",
                     "scipy_openblas_set_num_threads64_")


def limit_native_threads(n: int) -> list[str]:
    """Size this process's native thread pools to ``n`` threads: the environment variables of
    :data:`THREAD_VARIABLES` (unless already set: the user's choice wins) for libraries loaded later, and the
    OpenBLAS copies already loaded (numpy's, scipy's; found in /proc/self/maps) through their
    ``*_set_num_threads``.  Returns the libraries set now."""
    n = max(1, int(n))
    for name in THREAD_VARIABLES:
        os.environ.setdefault(name, str(n))
    done = []
    try:
        with open("/proc/self/maps") as fh:
            libs = {line.split()[-1] for line in fh if "openblas" in line.lower() and ".so" in line}
    except OSError:
        return done
    import ctypes

    wanted = int(os.environ.get("OPENBLAS_NUM_THREADS", n))
    for lib in sorted(libs):
        try:
            handle = ctypes.CDLL(lib)
        except OSError:
            continue
        for sym in _OPENBLAS_SETTERS:
            setter = getattr(handle, sym, None)
            if setter is not None:
                setter(ctypes.c_int(wanted))
                done.append(lib)
                break
    return done


def worker_init(models, numba_threads: int | None = None, environ: dict | None = None) -> None:
    """Initializer of a pool worker: take the parent's environment as it is now (a forkserver keeps the one it
    started with), leave Ctrl-C to the parent (which ends the workers), give the native thread pools (BLAS,
    OpenMP, Numba) a fair share of the cores (``numba_threads``, unless the environment sets them: several
    workers each with a pool of all the cores oversubscribe them, benchmarks/sweep_threads.py), import the
    models' code."""
    if environ is not None:
        os.environ.clear()
        os.environ.update(environ)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if numba_threads is not None:
        limit_native_threads(numba_threads)
    for spec in models:
        try:
            spec.entry._resolve("function")
        except Exception:  # noqa: BLE001 - reported per point by evaluate_point
            pass
    if numba_threads is not None:
        limit_native_threads(numba_threads)  # the libraries the models' imports loaded
