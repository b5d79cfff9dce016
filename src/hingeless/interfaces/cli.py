"""Command-line interface: ``hingeless frequencies|equilibrium|stability|flutter|campbell|
simulate|report|sweep|rotor``; this module assembles the one :data:`app` from the command
modules.

Every command takes the same options: ``--case NAME|FILE`` (a built-in case or a TOML case
file), ``--set key=value`` (repeatable; any Blade or Options field), ``--model
elastic|rigid``, ``--theta VALUE|START:STOP:COUNT``, ``--vacuum`` (Lock number 0) and
``--json`` (machine-readable output on stdout, and nothing else there).

Output is plain text by default: a header line naming the case and its key parameters,
then an aligned table. Angles are in rad, frequencies and real parts per rev, tip
deflections divided by R (``tip_flap`` up, ``tip_lag`` toward the leading edge, ``tip_twist``
nose up); every output names a quantity the same way (README "Outputs").

A bad input (any :class:`hingeless.errors.HingelessError`, or a malformed ``--theta``)
prints one line ``hingeless: error: <message>`` on stderr and exits with status 2;
usage errors found by the option parser also exit with 2; an interrupt exits with 130, and
SIGTERM (a batch system's or ``kill``'s) stops the command as Ctrl-C does, with 143.
The command line is the only part of hingeless that prints.

The modules, each importing only those below it:

* :mod:`hingeless.interfaces.cli_output`: printing, tables, JSON, the one-line errors;
* :mod:`hingeless.interfaces.cli_options`: the shared options, their parsers, the case;
* :mod:`hingeless.interfaces.shape_options`: ``--mode-shape``/``--plot-shape``;
* the commands: :mod:`~hingeless.interfaces.cli_stability` (``frequencies``,
  ``equilibrium``, ``stability``, ``flutter``), :mod:`~hingeless.interfaces.cli_campbell`,
  :mod:`~hingeless.interfaces.cli_response` (``simulate``, ``report``),
  :mod:`~hingeless.interfaces.cli_sweep`, :mod:`~hingeless.interfaces.cli_rotor` (``rotor``,
  ground resonance: a rotor case's own options), :mod:`~hingeless.interfaces.cli_convert`
  (``convert``);
* this module: the :data:`app` with the commands in their order, and :func:`main`.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Sequence
from typing import Annotated

import typer
from typer.core import TyperGroup

try:  # typer >= 0.23 carries its own copy of click
    from typer._click import exceptions as _parser_errors
except ImportError:  # pragma: no cover - older typer on click
    from click import exceptions as _parser_errors

from hingeless._version import __version__
from hingeless.blas_threads import limit_blas_threads
from hingeless.heap import keep_freed_memory
from hingeless.interfaces import (cli_campbell, cli_convert, cli_response, cli_rotor,
                                  cli_stability, cli_sweep)
from hingeless.interfaces.cli_options import parse_theta, parse_theta_range
from hingeless.interfaces.cli_output import EXIT_INTERRUPT, EXIT_TERMINATED, EXIT_USAGE, _err

__all__ = ["app", "main", "parse_theta", "parse_theta_range"]


class _OneLineErrors(TyperGroup):
    """The command group, with the option parser's errors (an unknown option, a bad
    ``--model``, a missing value) printed as the one line ``hingeless: error: ...`` on
    stderr with exit status 2, like every other user error."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True,
             **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            value = super().main(args, prog_name, complete_var, standalone_mode=False,
                                 **extra)
        except _parser_errors.NoArgsIsHelpError as exc:
            exc.show()
            sys.exit(exc.exit_code)
        except _parser_errors.ClickException as exc:
            message = " ".join(exc.format_message().split()).replace("Value error, ", "")
            context = getattr(exc, "ctx", None)
            if isinstance(exc, _parser_errors.UsageError) and context is not None:
                message += f" (see '{context.command_path} --help')"
            _err(f"hingeless: error: {message}")
            usage = isinstance(exc, _parser_errors.UsageError)
            sys.exit(EXIT_USAGE if usage else exc.exit_code)
        except typer.Abort:
            sys.exit(EXIT_INTERRUPT)
        sys.exit(value if isinstance(value, int) and not isinstance(value, bool) else 0)


app = typer.Typer(
    name="hingeless",
    cls=_OneLineErrors,
    help="Vibration and aeroelastic stability of an elastic hingeless rotor blade in hover.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"hingeless {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[bool, typer.Option(
        "--version", callback=_version, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """Vibration and aeroelastic stability of an elastic hingeless rotor blade in hover.

    Angles are in rad, frequencies and real parts per rev, deflections divided by R.
    """
    # Every command computes with BLAS on one thread unless the environment says otherwise
    # (hingeless.blas_threads: many small products, a thread pool only costs), and the
    # allocator keeps the memory numpy frees for the next arrays (hingeless.heap).
    limit_blas_threads(1)
    keep_freed_memory()


# The commands, in the order of ``hingeless --help``.
app.command()(cli_stability.frequencies)
app.command()(cli_stability.equilibrium)
app.command()(cli_stability.stability)
app.command()(cli_stability.flutter)
app.command("campbell")(cli_campbell.campbell_command)
app.command()(cli_response.simulate)
app.command()(cli_response.report)
app.command("sweep")(cli_sweep.sweep_command)
app.command("rotor")(cli_rotor.rotor_command)
app.add_typer(cli_convert.convert_app, name="convert")


def main(argv: Sequence[str] | None = None) -> None:
    """Run the command line (the ``hingeless`` console script).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name; default: ``sys.argv[1:]``.
    """
    terminated = []
    previous = _stop_on_sigterm(terminated)
    try:
        app(args=None if argv is None else list(argv), prog_name="hingeless")
    except KeyboardInterrupt:
        sys.exit(EXIT_TERMINATED if terminated else EXIT_INTERRUPT)
    except SystemExit as exc:
        if terminated and exc.code == EXIT_INTERRUPT:  # said and kept as after Ctrl-C
            sys.exit(EXIT_TERMINATED)
        raise
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _stop_on_sigterm(terminated: list):
    """Make SIGTERM stop the command as Ctrl-C does (a KeyboardInterrupt: a sweep says
    which chunks it kept and ends its workers, ``simulate`` writes its samples), noting it
    in ``terminated`` for the exit status; a second SIGTERM ends the process at once. Left
    alone where the caller handles or ignores SIGTERM, or off the main thread.

    Returns
    -------
    The handler to restore afterwards, or None if none was set.
    """
    if threading.current_thread() is not threading.main_thread() \
            or signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        return None

    def stop(signum, frame):
        terminated.append(signum)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        raise KeyboardInterrupt

    return signal.signal(signal.SIGTERM, stop)


if __name__ == "__main__":
    main()
