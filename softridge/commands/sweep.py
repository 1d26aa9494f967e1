"""``softridge sweep``: registered models over a grid (or zipped lists) of scene fields, each point saved at once.

``--vary FIELD=START:STOP:N`` or ``FIELD=v1,v2,...`` (units as in the other commands; several make a grid,
``--zip`` pairs them), ``--model`` names from :data:`softridge.inverse.ANGLE_MODELS` and ``height`` (the
incremental ridge height); the rows go to ``--out`` (CSV, or Parquet for ``.parquet``) as the points finish,
or to stdout as CSV without ``--out``.  Runs on a local process pool (``--workers N``, default the cores) or
on a dask.distributed scheduler (``--dask ADDRESS``); see :func:`softridge.sweep`.  One progress bar on
stderr when it is a terminal (rich, imported only then; ``-q`` silences it and the closing summary line).
"""

import sys
import time
from pathlib import Path
from typing import Annotated, List, Optional

import typer

from ..inverse import ANGLE_MODELS
from ._support import (
    FemRefinementOpt, QuietOpt, build_scene, cli_errors, model_option, parse_positive_int, read_quantity,
    scene_options,
)

__all__ = ["sweep_command", "VARIADIC", "SUMMARY"]

VARIADIC = ("--vary", "--model")
SUMMARY = "Any registered models over a grid of scene fields, each point saved at once (pool or dask)."

ModelOpt = model_option({**ANGLE_MODELS, "height": None},
                        default_text=", ".join(n for n, m in ANGLE_MODELS.items() if m.default))

VaryOpt = Annotated[Optional[List[str]], typer.Option(
    "--vary", metavar="FIELD=START:STOP:N | FIELD=V1,V2,...",
    help="A scene field and its values (units allowed, e.g. gamma_l=10mN/m:50mN/m:5); several make a grid.")]


def _scene(scene_file=None, **flags):
    """build_scene, with the scene file named in its errors."""
    try:
        return build_scene(scene_file, **flags)
    except ValueError as exc:
        if scene_file is not None and str(scene_file) not in str(exc) and not str(exc).startswith("--"):
            raise ValueError(f"scene file {scene_file}: {exc}") from None
        raise


def _vary(tokens) -> dict:
    from .._sweep.grid import parse_vary

    if not tokens:
        raise ValueError("give at least one --vary FIELD=START:STOP:N (or FIELD=v1,v2,...)")
    vary: dict = {}
    for token in tokens:
        field, values = parse_vary(token)
        if field in vary:
            raise ValueError(f"--vary: field {field!r} given twice")
        vary[field] = values
    return vary


class _Bar:
    """One rich progress bar on stderr: done / failed / left, elapsed, ETA."""

    def __init__(self):
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

        self.progress = Progress(
            TextColumn("sweep"), BarColumn(),
            TextColumn("{task.completed:.0f}/{task.total:.0f} done, {task.fields[failed]} failed, "
                       "{task.fields[left]} left"),
            TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
            console=Console(stderr=True), transient=False)
        self.task = None

    def __call__(self, done, failed, total):
        if self.task is None:
            self.progress.start()
            self.task = self.progress.add_task("sweep", total=total, completed=done, failed=failed,
                                               left=total - done)
        else:
            self.progress.update(self.task, completed=done, failed=failed, left=total - done)

    def stop(self):
        self.progress.stop()


@scene_options()
@cli_errors
def sweep_command(
    scene_flags: dict,
    vary: VaryOpt = None,
    model: ModelOpt = None,
    out: Annotated[Optional[Path], typer.Option(
        "--out", metavar="FILE.csv", help="Output file (CSV; Parquet if it ends in .parquet): each point is "
                                          "appended as it finishes. Default: CSV on stdout.")] = None,
    zip_: Annotated[bool, typer.Option("--zip", help="Pair the --vary lists side by side instead of a grid.")] = False,
    workers: Annotated[Optional[str], typer.Option(
        "--workers", metavar="N", help="Local worker processes (default: the cores).")] = None,
    dask: Annotated[Optional[str], typer.Option(
        "--dask", metavar="ADDRESS", help="Run on this dask.distributed scheduler, e.g. tcp://host:8786 "
                                          "(pip install 'softridge[dask]').")] = None,
    resume: Annotated[bool, typer.Option("--resume", help="Keep the points already in --out, run the rest.")] = False,
    force: Annotated[bool, typer.Option("--force", help="Overwrite --out even if it holds another sweep.")] = False,
    quiet: QuietOpt = False,
    fem_refinement: FemRefinementOpt = None,
    stretch: Annotated[Optional[str], typer.Option(
        "--stretch", metavar="LAM", help="Prestretch of the base scene (when it is not varied).")] = None,
):
    """Sweep scene fields with any registered model; rows (SI units, a reason where a model has no value) are
    saved point by point, so an interrupted sweep continues with --resume.

    Example: softridge sweep --vary stretch=1:1.5:11 --vary gamma_l=10mN/m:50mN/m:5 --model approx,neumann
    --out results.csv
    """
    from .._sweep import SweepError, Terminated, sweep
    from . import _progress

    lam = None if stretch is None else read_quantity(stretch, "dimensionless", "--stretch")
    scene = _scene(**scene_flags, stretch=lam)
    fields = _vary(vary)
    names = [p for m in (model or []) for p in m.replace(",", " ").split()] or \
        [n for n, m in ANGLE_MODELS.items() if m.default]
    refinement = parse_positive_int(fem_refinement, "--fem-refinement")
    options = {"fem": {"refinement": refinement}} if refinement is not None else None
    if options and "fem" not in names:
        raise ValueError("--fem-refinement applies to the model fem only (add --model fem)")
    n_workers = parse_positive_int(workers, "--workers")
    if dask is not None and n_workers is not None:
        raise ValueError("give either --workers (local pool) or --dask (a scheduler), not both")
    if out is None and resume:
        raise ValueError("--resume needs --out")
    executor = dask if dask is not None else None

    bar = _Bar() if _progress.enabled(quiet) else None
    run = sweep(scene, fields, names, executor=executor, workers=n_workers, zip=zip_, out=out, resume=resume,
                force=force, options=options, progress=bar)
    if out is None:
        from .._sweep.store import csv_header, csv_line

        sys.stdout.write(csv_header(run.plan))
        sys.stdout.flush()
    start = time.perf_counter()
    done = failed = 0
    try:
        for row in run:
            done += 1
            failed += any(row.get(m.error_column) is not None for m in run.plan.models)
            if out is None:
                sys.stdout.write(csv_line(run.plan.columns, row))
                sys.stdout.flush()
    except KeyboardInterrupt as exc:
        run.close()
        if bar is not None:
            bar.stop()
        saved = len(run.previous) + done
        where = f" in {out} (--resume continues)" if out is not None else ""
        typer.echo(f"sweep interrupted: {saved} of {run.total} points saved{where}", err=True)
        raise typer.Exit(code=143 if isinstance(exc, Terminated) else 130) from None
    except SweepError as exc:
        if bar is not None:
            bar.stop()
        typer.echo(f"error: {' '.join(str(exc).split())}", err=True)
        raise typer.Exit(code=2) from None
    if bar is not None:
        bar.stop()
    if not quiet:
        kept = f", {len(run.previous)} kept from {out}" if run.previous else ""
        target = f" -> {out}" if out is not None else ""
        typer.echo(f"sweep: {done} points run ({failed} with a failed model){kept} in "
                   f"{time.perf_counter() - start:.3g} s on {run.executor}{target}", err=True)
