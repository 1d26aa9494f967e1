"""The ``softridge`` command line: the typer app, with one command per module of :mod:`softridge.commands`.

The app uses plain click help and errors (rich is imported only by progress displays on slow paths: cold
start).  Shared options, scene building and output live in :mod:`softridge.commands._support`.
"""

import importlib
import sys
from typing import Annotated

import typer

from .commands._support import SoftridgeGroup, variadic_command

__all__ = ["app", "main", "build_app", "COMMANDS"]  # noqa: F822 (app: module __getattr__)

COMMANDS = ("theta", "invert", "profile", "explain", "fem", "sweep", "tables")
"""The commands, one module each in :mod:`softridge.commands` (function ``<name>_command``)."""


def _version(value: bool) -> None:
    if value:
        from . import __version__

        typer.echo(f"softridge {__version__}")
        raise typer.Exit()


def _group(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="Print the version and exit.")] = False,
) -> None:
    """The elastocapillary ridge under a drop on a soft, possibly prestretched, elastomer."""


def build_app(names=COMMANDS) -> typer.Typer:
    """The typer app with the commands ``names`` attached (their modules imported now)."""
    application = typer.Typer(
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
    application.callback()(_group)
    for name in names:
        module = importlib.import_module(f"{__package__}.commands.{name}")
        application.command(name, cls=variadic_command(*module.VARIADIC), short_help=module.SUMMARY)(
            getattr(module, f"{name}_command"))
    return application


_APP = None


def __getattr__(name):  # ``app``: the whole command line, built on first use
    global _APP
    if name == "app":
        if _APP is None:
            _APP = build_app()
        return _APP
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def main() -> None:
    """Console-script entry point (``softridge``) and ``python -m softridge``.

    When the first word is a command, only that command's module is imported (cold start); otherwise (the
    group's help, completion, a mistyped command) the whole app is built.
    """
    words = [a for a in sys.argv[1:] if not a.startswith("-")]
    first = words[0] if words else None
    build_app((first,) if first in COMMANDS and sys.argv[1] == first else COMMANDS)()
