"""Independent slow solves of a command (``theta --model fem`` over several stretches, ``invert --model fem``)
on the sweep's local process pool.

:func:`precompute` takes ``{key: call}`` (``call()`` -> float, picklable: a ``functools.partial`` of a
module-level function or of a registered model) and runs the calls here, in order, until one takes at least
:data:`PARALLEL_AFTER` seconds; if two or more calls remain then, they run on a process pool of the cores
(:func:`softridge._sweep.execute.pool_map`, one call per task).  Cheap models therefore never start a pool.
"""

from __future__ import annotations

import functools
import time
from typing import Any, Callable, Hashable, Mapping

from .errors import SweepError
from .task import reason_of

__all__ = ["precompute", "skipping", "Precomputed", "PARALLEL_AFTER"]

PARALLEL_AFTER = 1.0
"""Seconds the first call must take before the others go to a process pool (its start and the workers'
imports cost a few tenths of a second; a FEM solve takes seconds)."""


class Precomputed(Mapping):
    """key -> value of the calls given to :func:`precompute`; a call that raised gives ValueError(reason)."""

    def __init__(self, results: dict):
        self._results = results

    def __getitem__(self, key):
        value, reason = self._results[key]
        if reason is not None:
            raise ValueError(reason)
        return value

    def __iter__(self):
        return iter(self._results)

    def __len__(self):
        return len(self._results)


def _call(call) -> tuple[Any, str | None]:
    try:
        return float(call()), None
    except Exception as exc:  # noqa: BLE001 - reported by Precomputed as a ValueError
        return None, reason_of(exc)


def _call_chunk(items, angle_models=()) -> list:
    if angle_models:  # a worker knows only the models its imports register
        from ..inverse import ANGLE_MODELS

        for entry in angle_models:
            if ANGLE_MODELS.get(entry.name) != entry:
                ANGLE_MODELS[entry.name] = entry
    return [(key, _call(call)) for key, call in items]


def precompute(calls: Mapping[Hashable, Callable[[], float]], *, workers: int | None = None,
               angle_models=(), progress=None) -> Precomputed:
    """The values of ``calls`` (see the module docstring); ``workers`` defaults to the cores.

    ``angle_models``: registry entries (:class:`softridge.inverse.AngleModel`) that calls look up by name
    (``surface_energy_from_angle(..., model=name)``), registered in the workers too.  ``progress(*key)``
    (keys are tuples then) is called before each call made here and as each result of the pool arrives.
    """
    items = list(calls.items())
    results: dict = {}
    for i, (key, call) in enumerate(items):
        if progress is not None:
            progress(*key)
        start = time.perf_counter()
        results[key] = _call(call)
        rest = items[i + 1:]
        if len(rest) >= 2 and time.perf_counter() - start >= PARALLEL_AFTER:
            from .execute import cpu_count, pool_map

            n = max(1, min(workers or cpu_count(), len(rest)))
            if n > 1:
                task = functools.partial(_call_chunk, angle_models=tuple(angle_models))
                try:
                    for key, value in pool_map(task, [[item] for item in rest], workers=n):
                        if progress is not None:
                            progress(*key)
                        results[key] = value
                except SweepError as exc:
                    raise ValueError(f"parallel solves failed: {exc}") from None
                break
    return Precomputed(results)


def skipping(progress, solved: Precomputed):
    """A ``progress(name, point)`` callback that leaves out the cells already in ``solved`` (None stays None)."""
    if progress is None:
        return None
    return lambda name, point: None if (name, point) in solved else progress(name, point)
