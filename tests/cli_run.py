"""The command line run in-process for the tests: the result, with no traceback and no
exception other than the exit's (a user's mistake is one line, never a traceback)."""

import pytest
from typer.testing import CliRunner

from hingeless.interfaces.cli import app
from hingeless.studies import sweeps

runner = CliRunner()


def run(*args: str):
    """``hingeless ARGS`` in this process: typer's result."""
    result = runner.invoke(app, list(args))
    assert "Traceback" not in result.stdout + result.stderr, result.stderr
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        repr(result.exception))
    return result


def resume_refusal(command: list):
    """``hingeless COMMAND --resume`` refused as a different sweep: its one stderr line (exit
    status 2, nothing on stdout), from what follows "a different sweep "."""
    result = runner.invoke(app, list(command) + ["--resume"])
    assert result.exit_code == 2 and result.stdout == "", result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("hingeless: error: cannot resume: "), lines
    return lines[0].split(" a different sweep ", 1)[1]


def stop_after(count: int):
    """A sweep's ``progress`` callback that stops it (KeyboardInterrupt, as Ctrl-C) once
    ``count`` chunks are done."""
    def progress(done, total):
        if done >= count:
            raise KeyboardInterrupt
    return progress


def interrupted_sweep(tmp_path, case_text: str, args=()):
    """``hingeless sweep --case c.toml ARGS --chunk-size 1 --out s.nc`` (the case file
    ``case_text`` written) stopped after 3 chunks, exit status 130: a store to resume.
    Returns the case file's path and the command without ARGS."""
    case = tmp_path / "c.toml"
    case.write_text(case_text)
    command = ["sweep", "--case", str(case), "--chunk-size", "1", "--out",
               str(tmp_path / "s.nc")]
    run_sweep = sweeps.run_sweep_plain

    def stopped(*positional, **keywords):
        return run_sweep(*positional, **dict(keywords, progress=stop_after(3)))

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(sweeps, "run_sweep_plain", stopped)
        result = runner.invoke(app, command + list(args))
    assert result.exit_code == 130, result.stderr
    assert "interrupted: 3 of " in result.stderr
    return case, command
