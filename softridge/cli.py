"""The ``softridge`` command line: the typer app, with one command per module of :mod:`softridge.commands`.

The app uses plain click help and errors (rich is imported only by progress displays on slow paths: cold
start).  Shared options, scene building and output live in :mod:`softridge.commands._support`.
"""

from typing import Annotated

import typer

from .commands import explain, fem, invert, profile, sweep, theta
from .commands._support import SoftridgeGroup, variadic_command

__all__ = ["app", "main"]

app = typer.Typer(
    name="softridge",
    cls=SoftridgeGroup,
    help="The elastocapillary ridge under a drop on a soft, possibly prestretched, elastomer: opening angle, "
         "profile, inversion and the full nonlinear FEM (Masurel et al.).",
    add_completion=True,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        from . import __version__

        typer.echo(f"softridge {__version__}")
        raise typer.Exit()


@app.callback()
def _group(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="Print the version and exit.")] = False,
) -> None:
    """The elastocapillary ridge under a drop on a soft, possibly prestretched, elastomer."""


for _name, _module, _command in (
    ("theta", theta, theta.theta_command),
    ("invert", invert, invert.invert_command),
    ("profile", profile, profile.profile_command),
    ("explain", explain, explain.explain_command),
    ("fem", fem, fem.fem_command),
    ("sweep", sweep, sweep.sweep_command),
):
    app.command(_name, cls=variadic_command(*_module.VARIADIC), short_help=_module.SUMMARY)(_command)


def main() -> None:
    """Console-script entry point (``softridge``) and ``python -m softridge``."""
    app()
