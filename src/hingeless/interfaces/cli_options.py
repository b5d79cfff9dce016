"""The options every command shares, their parsers and the case they describe.

``--case NAME|FILE``, ``--set key=value`` (repeatable), ``--model elastic|rigid``,
``--theta VALUE|START:STOP:COUNT`` (or the search range ``START:STOP`` of ``flutter`` and
``sweep --critical``), ``--band``/``--min-growth`` (the critical pitch's filters),
``--vacuum`` and ``--json`` are declared here once, as :data:`typing.Annotated` types
the command modules use in their signatures; :func:`_case` turns ``--case``, ``--set``,
``--model`` and ``--vacuum`` into the :class:`hingeless.model.parameters.Case` of a
command. A malformed value is a
:class:`hingeless.errors.ParameterError` that names the option.

The names with a leading underscore are shared by the command modules
(``hingeless.interfaces.cli_*``) and are not part of the package's API.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from typing import Annotated

import numpy as np
import typer

from hingeless import resources
from hingeless.analyses.analysis import build_equations, refuse_at_rest, resolve_case
from hingeless.errors import HingelessError, ParameterError
from hingeless.model.parameters import Case, apply_settings, load_case
from hingeless.analyses.plausibility import plausibility_warnings
from hingeless.validation import check_given_settings, check_vacuum
from hingeless.interfaces.cli_output import _WARNINGS, _progress, _say_later

__all__ = ["BladeModel", "parse_theta", "parse_theta_range", "parse_band",
           "check_max_frequency"]

DEFAULT_CASE = "seed-eq15"
DEFAULT_FLUTTER_RANGE = (0.0, 0.6)
MAX_THETA_COUNT = 10_000


class BladeModel(str, enum.Enum):
    """Values of ``--model``."""

    elastic = "elastic"
    rigid = "rigid"


# --------------------------------------------------------------------------- --theta

_THETA_FORMS = "VALUE or START:STOP:COUNT (COUNT an integer >= 1)"
_RANGE_FORMS = "START:STOP or START:STOP:COUNT with START < STOP (COUNT is ignored)"


def parse_count_range(spec: str, option: str, number, *, forms: str, max_count: int,
                      min_count: int = 1, increasing: bool = False, unit: str = "",
                      one: str = "value") -> tuple[list[float], bool]:
    """Parse ``--OPTION VALUE`` or ``--OPTION START:STOP:COUNT``, written once for the
    options that take such a list (``--theta``, ``campbell --speed``, ``rotor --rpm``).

    Parameters
    ----------
    spec : str
        The option's text.
    option : str
        The option's name without the dashes, for the messages.
    number : callable
        ``number(text, what)`` → float: one number checked (``what`` is ``"VALUE"``,
        ``"START"`` or ``"STOP"``), raising ParameterError with the option's own rule.
    forms : str
        The allowed forms, as the messages state them.
    max_count, min_count : int
        The allowed COUNT.
    increasing : bool
        Require START < STOP when COUNT > 1.
    unit : str
        Appended to ``forms`` in the messages (e.g. ``", in rad"``).
    one : str
        What one value is, in the COUNT 1 message (``"pitch"``, ``"speed"``).

    Returns
    -------
    values : list of float
        One value, or COUNT evenly spaced values from START to STOP inclusive (as
        :func:`numpy.linspace`).
    is_range : bool
        True for the START:STOP:COUNT form.

    Raises
    ------
    hingeless.errors.ParameterError
        If the text is neither form, a number breaks ``number``'s rule, COUNT is outside
        ``min_count`` to ``max_count``, COUNT is 1 with STOP ≠ START (STOP would be ignored),
        or ``increasing`` and START ≥ STOP.
    """
    must = f"--{option} must be {forms}{unit}"
    parts = spec.split(":")
    if len(parts) == 1:
        return [number(parts[0], "VALUE")], False
    if len(parts) != 3:
        raise ParameterError(f"{must}; got {spec!r}")
    start, stop = number(parts[0], "START"), number(parts[1], "STOP")
    try:
        count = int(parts[2].strip())
    except ValueError:
        count = 0
    if not min_count <= count <= max_count:
        raise ParameterError(f"{must}; COUNT must be an integer from {min_count} to"
                             f" {max_count}, got {parts[2].strip()!r} (in {spec!r})")
    if count == 1 and stop != start:
        raise ParameterError(
            f"--{option} START:STOP:1 is START alone and would ignore STOP {stop:g}: give"
            f" --{option} VALUE for one {one}, or COUNT >= 2 (in {spec!r})")
    if increasing and count > 1 and not start < stop:
        raise ParameterError(f"{must}; START {start:g} must be below STOP {stop:g}"
                             f" (in {spec!r})")
    return [float(v) for v in np.linspace(start, stop, count)], True


def _number(text: str, what: str, spec: str, forms: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        where = f" (in {spec!r})" if text != spec else ""
        raise ParameterError(
            f"--theta must be {forms}, in rad; {what} {text.strip()!r} is not a finite"
            f" number{where}"
        )
    return value


def parse_theta(spec: str) -> tuple[list[float], bool]:
    """Parse ``--theta VALUE`` or ``--theta START:STOP:COUNT``.

    Parameters
    ----------
    spec : str
        The option's text [rad].

    Returns
    -------
    thetas : list of float
        The pitch angles: one value, or COUNT evenly spaced values from START to STOP
        inclusive (as :func:`numpy.linspace`) [rad].
    is_range : bool
        True for the START:STOP:COUNT form.

    Raises
    ------
    hingeless.errors.ParameterError
        If the text is not one of the two forms, or COUNT is 1 with STOP ≠ START (STOP
        would be ignored); the message names ``--theta``.
    """
    return parse_count_range(
        spec, "theta", lambda text, what: _number(text, what, spec, _THETA_FORMS),
        forms=_THETA_FORMS, max_count=MAX_THETA_COUNT, unit=", in rad", one="pitch")


def parse_theta_range(spec: str, command: str = "flutter") -> tuple[float, float]:
    """Parse the ``flutter`` search range ``START:STOP`` or ``START:STOP:COUNT`` [rad].

    ``command`` names the command in the message (``"sweep --critical"`` takes the same
    range).

    Raises
    ------
    hingeless.errors.ParameterError
        If the text is not of that form or START >= STOP.
    """
    parts = spec.split(":")
    if len(parts) not in (2, 3):
        raise ParameterError(
            f"--theta for {command} is the search range: it must be {_RANGE_FORMS}, in rad;"
            f" got {spec!r}"
        )
    start = _number(parts[0], "START", spec, _RANGE_FORMS)
    stop = _number(parts[1], "STOP", spec, _RANGE_FORMS)
    if not start < stop:
        raise ParameterError(
            f"--theta for {command} is the search range: it must be {_RANGE_FORMS}, in rad;"
            f" got START {start:g} >= STOP {stop:g} (in {spec!r})"
        )
    return start, stop


# --------------------------------------------------------------------------- options

CaseOption = Annotated[str, typer.Option(
    "--case", metavar="NAME|FILE",
    help="Built-in case (seed-eq15, seed-fig2, seed-fig4) or a TOML case file.")]
SetOption = Annotated[list[str] | None, typer.Option(
    "--set", metavar="KEY=VALUE",
    help="Change one parameter or option of the case, e.g. kappa=0.0018, modes=8, "
         "aero=quasi-steady (repeatable).")]
ModelOption = Annotated[BladeModel | None, typer.Option(
    "--model", case_sensitive=False,
    help="Elastic blade, or the spring-restrained rigid flap-lag blade.")]
ThetaOption = Annotated[str | None, typer.Option(
    "--theta", metavar="VALUE|START:STOP:COUNT",
    help="Collective pitch [rad]: one value, or COUNT evenly spaced values from START to "
         "STOP inclusive. Default 0.")]
FlutterThetaOption = Annotated[str | None, typer.Option(
    "--theta", metavar="START:STOP[:COUNT]",
    help="Pitch range to search [rad] (COUNT is ignored). Default 0:0.6.")]
BandOption = Annotated[str | None, typer.Option(
    "--band", metavar="LOW:HIGH",
    help="Count only roots with frequencies in LOW..HIGH [per rev] for the critical pitch "
         "(default: all roots; the roots left out are reported as excluded).")]
MinGrowthOption = Annotated[float | None, typer.Option(
    "--min-growth", metavar="RATE",
    help="Count a root as unstable only when Re s > RATE [per rev] (default 0: any "
         "Re s > 1e-9; the roots left out are reported as excluded).")]
VacuumOption = Annotated[bool, typer.Option(
    "--vacuum", help="No aerodynamic loads (Lock number 0).")]
JsonOption = Annotated[bool, typer.Option(
    "--json", help="Print the result as JSON on stdout (and nothing else there).")]


def _two_numbers(parts: Sequence[str]) -> tuple[float, float] | None:
    """The two texts as floats, or None if either is not a number."""
    try:
        return float(parts[0]), float(parts[1])
    except ValueError:
        return None


def parse_band(spec: str) -> tuple[float, float]:
    """Parse ``--band LOW:HIGH`` (frequencies [per rev], 0 <= LOW < HIGH).

    Parameters
    ----------
    spec : str
        The option's text [per rev].

    Returns
    -------
    low, high : float
        The band's limits [per rev].

    Raises
    ------
    hingeless.errors.ParameterError
        If the text is not two numbers LOW:HIGH with 0 <= LOW < HIGH.
    """
    parts = spec.split(":")
    numbers = _two_numbers(parts) if len(parts) == 2 else None
    if numbers is None:
        raise ParameterError(f"--band must be LOW:HIGH frequencies [per rev], got"
                             f" {spec!r}")
    low, high = numbers
    if not (math.isfinite(low) and low >= 0.0 and high > low and not math.isnan(high)):
        raise ParameterError(f"--band must have 0 <= LOW < HIGH [per rev], got {spec!r}")
    return low, high


def check_max_frequency(value: float | None) -> float | None:
    """``--max-frequency F`` of ``campbell`` and ``rotor``: None (the command's default) or
    a finite number > 0 [per rev of the nominal rotor speed].

    Raises
    ------
    hingeless.errors.ParameterError
        Naming the option, if F is not a finite number > 0.
    """
    if value is not None and not (math.isfinite(value) and value > 0):
        raise ParameterError(f"--max-frequency must be a finite number > 0, got {value:g}")
    return value


def _filters(band: str | None, min_growth: float | None) -> dict:
    """The critical-pitch filters of ``--band`` and ``--min-growth`` as keyword arguments."""
    out = {}
    if band is not None:
        out["band"] = parse_band(band)
    if min_growth is not None:
        if not (math.isfinite(min_growth) and min_growth >= 0.0):
            raise ParameterError(f"--min-growth must be a number >= 0 [per rev], got"
                                 f" {min_growth!r}")
        out["min_growth"] = float(min_growth)
    return out


def _case(case: str, settings: Sequence[str] | None, model: BladeModel | None,
          vacuum: bool, at_rest: bool = False) -> Case:
    """The case of the common options: --case, then --set, then --model, then --vacuum.

    A case at rest (rpm = 0) is an error unless ``at_rest`` (the command's own analysis
    takes it: ``frequencies``).

    A --set given twice, a --set lock_number > 0 with --vacuum, and a --set parameter the
    rigid blade ignores (kappa; lambda_flap or lambda_lag beside its frequency) are errors."""
    seen = set()
    for item in settings or ():
        key = item.partition("=")[0].strip()
        if key in seen:
            raise ParameterError(f"--set {key} is given twice; give each parameter once")
        if key == "sections":  # a table, not one value (apply_settings would say "got str")
            raise ParameterError('--set sections: a section table is given in a case file '
                                 '(--case FILE.toml with sections = "FILE.csv" or a '
                                 '[sections] table), not with --set')
        seen.add(key)
    resolved = apply_settings(load_case(case), list(settings or ()))
    if model is not None:
        resolved = resolved.replace(model=model.value)
    if vacuum:
        check_vacuum(resolved, seen, cli=True)
    check_given_settings(resolved, seen, cli=True)
    resolved = resolve_case(resolved, vacuum=vacuum)
    if not at_rest:
        refuse_at_rest(resolved)
    _large_table_note(resolved)
    # The plausibility checks are per rev of a turning rotor: none at rest (rpm = 0).
    _WARNINGS[:] = plausibility_warnings(resolved)
    for warning in _WARNINGS:  # once the command's other options are checked
        _say_later(f"hingeless: warning: {warning}")
    return resolved


LARGE_PASS = 100e6
"""A case whose jet pass of one point is estimated above this [bytes] gets a note on stderr
(at a terminal): a 2000-station table with N = 6 is 219 MB, about 0.2 s per linearization."""


def _large_table_note(case: Case) -> None:
    """At a terminal, a note on stderr of what a large section table needs per point."""
    sections = getattr(case.blade, "sections", None)
    if sections is None or len(sections.r) < 100:
        return
    try:
        equations = build_equations(case)
    except HingelessError:
        return  # the command reports it
    per_point = equations.jet_bytes(1)
    if per_point < LARGE_PASS:
        return
    available = resources.available_memory()
    free = "" if available is None else f", {resources.describe_bytes(available)} available"
    _progress(f"note: {len(sections.r)} stations, {equations.basis.x.size} quadrature nodes, "
              f"N = {equations.nb}: about {resources.describe_bytes(per_point)} of memory per "
              f"operating point in a linearization{free}", False)
