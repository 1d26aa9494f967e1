"""Helpers shared by the CLI tests: invoke the typer app in-process (typer.testing.CliRunner)."""

from typer.testing import CliRunner

from softridge.cli import app

runner = CliRunner()


def run(*args):
    """Invoke ``softridge ARGS...`` (arguments converted to str); returns the click Result."""
    return runner.invoke(app, [str(a) for a in args])


def ok(*args):
    """Invoke and require exit code 0; returns stdout."""
    result = run(*args)
    assert result.exit_code == 0, (result.output, result.exception)
    return result.stdout
