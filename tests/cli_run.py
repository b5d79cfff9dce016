"""The command line run in-process for the tests: the result, with no traceback and no
exception other than the exit's (a user's mistake is one line, never a traceback)."""

from typer.testing import CliRunner

from hingeless.interfaces.cli import app

runner = CliRunner()


def run(*args: str):
    """``hingeless ARGS`` in this process: typer's result."""
    result = runner.invoke(app, list(args))
    assert "Traceback" not in result.stdout + result.stderr, result.stderr
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        repr(result.exception))
    return result
