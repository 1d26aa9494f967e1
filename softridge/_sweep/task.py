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

__all__ = ["evaluate_point", "evaluate_chunk", "worker_init", "reason_of"]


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


def evaluate_chunk(base, points, models) -> list[dict]:
    """Rows of :func:`evaluate_point` for ``points`` = [(index, fields), ...], in order."""
    return [evaluate_point(base, index, fields, models) for index, fields in points]


def worker_init(models, numba_threads: int | None = None, environ: dict | None = None) -> None:
    """Initializer of a pool worker: take the parent's environment as it is now (a forkserver keeps the one it
    started with), leave Ctrl-C to the parent (which ends the workers), give Numba's parallel kernels a fair
    share of the cores (unless NUMBA_NUM_THREADS is set), import the models' code."""
    if environ is not None:
        os.environ.clear()
        os.environ.update(environ)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if numba_threads is not None:
        os.environ.setdefault("NUMBA_NUM_THREADS", str(int(numba_threads)))
    for spec in models:
        try:
            spec.entry._resolve("function")
        except Exception:  # noqa: BLE001 - reported per point by evaluate_point
            pass
