"""Progress on stderr for the slow paths of the command line (rich, imported only when something is shown).

Shown only when stderr is a terminal and ``-q/--quiet`` was not given (:func:`enabled`):

* :func:`numba_status` -- a spinner around the first call into the Numba quadrature, saying that the
  kernels are being compiled when their on-disk cache looks empty (first run only, cached afterwards).
* :class:`FemProgress` -- the FEM load continuation as ``fem.solve(..., progress=...)`` reports it
  (step, estimated steps, load fraction): a bar over the load fraction 0..1 (a total that does not move),
  steps done, elapsed time and an ETA from a smoothed rate of load fraction per second.
* :class:`Steps` -- a bar over the N computations of a command that runs several solves (e.g. one FEM
  solve per stretch), with elapsed time and ETA; :func:`model_cells` -- such a bar over the slow cells
  (model x point) of a table.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from pathlib import Path

__all__ = ["enabled", "numba_cache_is_cold", "numba_status", "FemProgress", "Steps", "model_cells"]


def enabled(quiet: bool = False, stream=None) -> bool:
    """True when progress should be drawn: not quiet and the stream (stderr) is a terminal."""
    stream = sys.stderr if stream is None else stream
    return not quiet and bool(getattr(stream, "isatty", lambda: False)())


def _console(stream=None):
    from rich.console import Console

    return Console(file=sys.stderr if stream is None else stream, stderr=stream is None)


def numba_cache_is_cold() -> bool:
    """True if no Numba cache index (``*.nbi``) of softridge exists yet: the next kernel call compiles."""
    roots = [Path(__file__).resolve().parents[1]]
    if os.environ.get("NUMBA_CACHE_DIR"):
        roots.append(Path(os.environ["NUMBA_CACHE_DIR"]))
    return not any(next(root.rglob("*.nbi"), None) for root in roots if root.is_dir())


@contextlib.contextmanager
def numba_status(what: str, show: bool, stream=None):
    """A spinner 'what' while the body runs; names the Numba compilation when its cache is cold."""
    if not show:
        yield
        return
    text = what
    if numba_cache_is_cold():
        text += " (first run: compiling the Numba kernels, ~20 s; cached for later runs)"
    with _console(stream).status(text, spinner="dots"):
        yield


def _clock(seconds: float | None) -> str:
    if seconds is None or seconds != seconds or seconds == float("inf"):
        return "--:--"
    seconds = int(round(seconds))
    return f"{seconds // 60:d}:{seconds % 60:02d}" if seconds < 3600 else f"{seconds // 3600:d}h{seconds // 60 % 60:02d}"


class FemProgress:
    """Progress of one FEM load continuation; pass the instance as ``progress=`` to ``softridge.fem.solve``.

    The bar measures the load fraction t in [0, 1] (the continuation's real progress; its step count is
    only an estimate that changes as steps grow or shrink).  ETA = (1 - t) / rate, the rate of t per
    second smoothed over the steps (exponential average, weight 1/2), so one slow step does not swing it.
    A load fraction below the last one is a new attempt (the solver retries a stalled continuation on
    another mesh): the display says "attempt 2" and the rate starts afresh.  Use as a context manager.
    """

    def __init__(self, label: str = "FEM", show: bool = True, stream=None, clock=time.perf_counter):
        self.label, self.show, self.stream, self.clock = label, show, stream, clock
        self.start = None
        self.steps = 0
        self.attempt = 1
        self.fraction = 0.0
        self.rate = None
        self._last = None
        self._progress = None
        self._task = None

    def __enter__(self):
        self.start = self.clock()
        self._last = (self.start, 0.0)
        if self.show:
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            self._progress = Progress(TextColumn("{task.description}"), BarColumn(),
                                      TextColumn("{task.fields[status]}"), TextColumn("elapsed"),
                                      TimeElapsedColumn(), TextColumn("ETA {task.fields[eta]}"),
                                      console=_console(self.stream), transient=True)
            self._progress.__enter__()
            self._task = self._progress.add_task(self.label, total=1.0, status=self.status(), eta=_clock(None))
        return self

    def __exit__(self, *exc):
        if self._progress is not None:
            self._progress.__exit__(*exc)
        return False

    def eta(self) -> float | None:
        """Seconds left, or None before the first step."""
        if not self.rate or self.rate <= 0.0:
            return None
        return max(0.0, (1.0 - self.fraction) / self.rate)

    def status(self) -> str:
        """'[attempt n, ]step k, load t'."""
        attempt = f"attempt {self.attempt}, " if self.attempt > 1 else ""
        return f"{attempt}step {self.steps}, load {self.fraction:.3f}"

    def info(self) -> str:
        """The status with the elapsed time and the ETA (m:ss)."""
        elapsed = 0.0 if self.start is None else self.clock() - self.start
        return f"{self.status()}, elapsed {_clock(elapsed)}, ETA {_clock(self.eta())}"

    def __call__(self, step: int, n_steps: int, load_fraction: float) -> None:
        now = self.clock()
        t = float(load_fraction)
        if t < self.fraction:  # a new attempt of the continuation
            self.attempt += 1
            self.rate = None
            self._last = (now, 0.0)
        last_time, last_t = self._last
        if now > last_time and t > last_t:
            rate = (t - last_t) / (now - last_time)
            self.rate = rate if self.rate is None else 0.5 * self.rate + 0.5 * rate
        self._last = (now, t)
        self.steps, self.fraction = int(step), t
        if self._progress is not None:
            self._progress.update(self._task, completed=t, status=self.status(), eta=_clock(self.eta()))


class Steps:
    """A bar over ``total`` computations of one command (several solves); call :meth:`step` before each."""

    def __init__(self, label: str, total: int, show: bool = True, stream=None):
        self.label, self.total, self.show, self.stream = label, int(total), show, stream
        self.done = -1
        self._progress = None
        self._task = None

    def __enter__(self):
        if self.show:
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, \
                TimeRemainingColumn

            self._progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                      TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
                                      console=_console(self.stream), transient=True)
            self._progress.__enter__()
            self._task = self._progress.add_task(self.label, total=self.total)
        return self

    def __exit__(self, *exc):
        if self._progress is not None:
            self._progress.__exit__(*exc)
        return False

    def step(self, name, point=None) -> None:
        """Mark the previous computation done and describe the next one."""
        self.done += 1
        if self._progress is not None:
            where = "" if point is None else f" at stretch {getattr(point, 'stretch', point):g}"
            self._progress.update(self._task, completed=self.done, description=f"{self.label}: {name}{where}")


@contextlib.contextmanager
def model_cells(label: str, slow, n_points: int, quiet: bool, *, compiles: bool = True, names=None):
    """A :class:`Steps` bar over the cells of the ``slow`` models at ``n_points`` points; yields the callback
    ``(name, point)`` that steps it (None when nothing is slow or progress is off).  ``compiles``: say that the
    first run compiles the Numba kernels when their cache is cold; ``names``: display names of the models."""
    if not slow or not enabled(quiet):
        yield None
        return
    if compiles and numba_cache_is_cold():
        label += " (first run compiles the Numba kernels, ~20 s)"
    with Steps(label, len(slow) * n_points) as bar:
        yield lambda name, point: bar.step((names or {}).get(name, name), point) if name in slow else None
