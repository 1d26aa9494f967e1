"""``softridge tables build``: the FEM table behind ``softridge.fast_nonlinear``, rebuilt from scratch.

``softridge tables build --out DIR [--workers N] [--resume] [--refinement R] [--max-time S] [--assemble-only]
[--target NPZ]`` runs every FEM solve of the table (training nodes and held-out scenes,
``softridge._fast_nonlinear.build``) on a local process pool into ``DIR/solves*.csv`` (each solve saved at once;
``--resume`` runs only the missing ones), then writes ``DIR/fast_nonlinear.npz`` or ``--target`` (e.g.
``softridge/data/fast_nonlinear.npz``, to ship it).  The refinement-3 solves in ``DIR_r3`` (next to DIR), where
present, give the FEM-error term of the nodes and held-out scenes.  Prints one line per finished solve on stderr
unless ``-q``, and a summary.
"""

import sys
import time
from pathlib import Path
from typing import Annotated, Optional

import typer

from ._support import QuietOpt, cli_errors, parse_positive_int

__all__ = ["tables_command", "VARIADIC", "SUMMARY"]

VARIADIC = ()
SUMMARY = "Build the FEM table of the fast nonlinear model (resumable; process pool)."


@cli_errors
def tables_command(
    action: Annotated[str, typer.Argument(metavar="build", help="What to do: 'build' (the only action).")],
    out: Annotated[Path, typer.Option("--out", help="Directory of the build (solves.csv, fast_nonlinear.npz).")],
    workers: Annotated[Optional[str], typer.Option("--workers", help="Worker processes (default: the cores).")] = None,
    resume: Annotated[bool, typer.Option("--resume", help="Keep the solves already in DIR/solves.csv.")] = False,
    refinement: Annotated[Optional[str], typer.Option("--refinement", help="FEM mesh level (default 2).")] = None,
    max_time: Annotated[Optional[str], typer.Option("--max-time", help="FEM time budget per solve, s (default 600: wall time, generous for a shared machine).")] = None,
    assemble_only: Annotated[bool, typer.Option("--assemble-only", help="No solves: write the table from "
                                                "DIR/solves*.csv (and DIR_r3) as they are.")] = False,
    target: Annotated[Optional[Path], typer.Option("--target", help="Where to write the table (default "
                                                   "DIR/fast_nonlinear.npz).")] = None,
    quiet: QuietOpt = False,
) -> None:
    """Build the FEM table of softridge.fast_nonlinear: every solve of DIR/solves.csv, then DIR/fast_nonlinear.npz."""
    if action != "build":
        raise ValueError(f"unknown action {action!r} (known: build)")
    n = parse_positive_int(workers, "--workers")
    options = {}
    if refinement is not None:
        options["refinement"] = parse_positive_int(refinement, "--refinement")
    if max_time is not None:
        try:
            options["max_time"] = float(max_time)
        except ValueError:
            raise ValueError(f"--max-time must be a number of seconds, got {max_time!r}") from None
        if not options["max_time"] > 0:
            raise ValueError(f"--max-time must be > 0, got {max_time!r}")
    from .._fast_nonlinear import build as B

    if assemble_only:
        summary = B.assemble(out, target=target)
    else:
        t0 = time.monotonic()

        def progress(done, failed, total):
            if not quiet:
                print(f"[{time.monotonic() - t0:7.0f} s] {done}/{total} solves done, {failed} failed",
                      file=sys.stderr, flush=True)

        summary = B.build(out, workers=n, resume=resume, options=options, progress=progress, target=target)
    if not quiet:
        typer.echo(" ".join(f"{k}={v}" for k, v in summary.items()))
