"""The ``softridge`` command line: the typer app, with one command per module of :mod:`softridge.commands`.

The app uses plain click help and errors (rich is never imported: cold start).  Shared options, scene
building and output live in :mod:`softridge.commands._support`.
"""

from __future__ import annotations

import typer

from .commands import explain, fem, invert, profile, sweep, theta
from .commands._support import SoftridgeGroup, variadic_command

__all__ = ["app", "main"]

app = typer.Typer(
    name="softridge",
    cls=SoftridgeGroup,
    help="The elastocapillary ridge under a drop on a soft, possibly prestretched, elastomer.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)

for _name, _module, _command in (
    ("theta", theta, theta.theta_command),
    ("invert", invert, invert.invert_command),
    ("profile", profile, profile.profile_command),
    ("explain", explain, explain.explain_command),
    ("fem", fem, fem.fem_command),
    ("sweep", sweep, sweep.sweep_command),
):
    app.command(_name, cls=variadic_command(*_module.VARIADIC))(_command)


def main() -> None:
    """Console-script entry point (``softridge``) and ``python -m softridge``."""
    app()
