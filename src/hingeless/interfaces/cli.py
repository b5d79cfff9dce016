"""Command-line interface: ``hingeless frequencies|equilibrium|stability|flutter`` (and
``campbell``, ``simulate``, ``sweep``, ``report`` from their own modules).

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
usage errors found by the option parser also exit with 2; an interrupt exits with 130.
This module is the only part of hingeless that prints.
"""

from __future__ import annotations

import contextlib
import enum
import json
import math
import sys
from collections.abc import Iterator, Sequence
from typing import Annotated, Any

import numpy as np
import typer
from typer.core import TyperGroup

try:  # typer >= 0.23 carries its own copy of click
    from typer._click import exceptions as _parser_errors
except ImportError:  # pragma: no cover - older typer on click
    from click import exceptions as _parser_errors

from hingeless import __version__
from hingeless.analyses.analysis import build_equations, equilibria, resolve_case, stability_sweep
from hingeless import resources
from hingeless.errors import ConvergenceError, HingelessError, ParameterError
from hingeless.model.parameters import Case, apply_settings, load_case
from hingeless.model.summary import section_summary, section_summary_text
from hingeless.analyses.critical import search_critical_pitch
from hingeless.analyses.linear import MIXED_THRESHOLD, UNSTABLE_TOLERANCE
from hingeless.validation import (check_given_settings, check_vacuum, plausibility_warnings,
                                  validity_note, validity_problems)
from hingeless.interfaces.shape_options import (ModeShapeOption, PlotShapeOption,
                                                check_shape_options, write_shape)

__all__ = ["app", "main", "parse_theta", "parse_theta_range"]

DEFAULT_CASE = "seed-eq15"
DEFAULT_FLUTTER_RANGE = (0.0, 0.6)
MAX_THETA_COUNT = 10_000
EXIT_USAGE = 2
EXIT_INTERRUPT = 130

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


class StderrLine:
    """A status line redrawn in place on stderr (progress of long work); ``close`` ends it."""

    drawn = False

    def _draw(self, text: str, width: int) -> None:
        sys.stderr.write("\r" + text.ljust(width))
        sys.stderr.flush()
        self.drawn = True

    def close(self) -> None:
        """End the line, if one was drawn."""
        if self.drawn:
            sys.stderr.write("\n")
            sys.stderr.flush()
            self.drawn = False


class BladeModel(str, enum.Enum):
    """Values of ``--model``."""

    elastic = "elastic"
    rigid = "rigid"


# --------------------------------------------------------------------------- --theta

_THETA_FORMS = "VALUE or START:STOP:COUNT (COUNT an integer >= 1)"
_RANGE_FORMS = "START:STOP or START:STOP:COUNT with START < STOP (COUNT is ignored)"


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
        If the text is not one of the two forms; the message names ``--theta``.
    """
    parts = spec.split(":")
    if len(parts) == 1:
        return [_number(parts[0], "VALUE", spec, _THETA_FORMS)], False
    if len(parts) != 3:
        raise ParameterError(f"--theta must be {_THETA_FORMS}, in rad; got {spec!r}")
    start = _number(parts[0], "START", spec, _THETA_FORMS)
    stop = _number(parts[1], "STOP", spec, _THETA_FORMS)
    try:
        count = int(parts[2].strip())
    except ValueError:
        count = 0
    if not 1 <= count <= MAX_THETA_COUNT:
        raise ParameterError(
            f"--theta must be {_THETA_FORMS}, in rad; COUNT must be an integer from 1 to"
            f" {MAX_THETA_COUNT}, got {parts[2].strip()!r} (in {spec!r})"
        )
    return [float(t) for t in np.linspace(start, stop, count)], True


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


# --------------------------------------------------------------------------- helpers


@contextlib.contextmanager
def _reported_errors() -> Iterator[None]:
    """Turn a user's error into one stderr line and exit status 2; an interrupt into 130."""
    _WARNINGS.clear()  # a new command: no warnings yet
    try:
        yield
    except HingelessError as exc:
        message = " ".join(str(exc).split()) or type(exc).__name__
        _err(f"hingeless: error: {message}")
        raise typer.Exit(EXIT_USAGE) from None
    except KeyboardInterrupt:
        raise typer.Exit(EXIT_INTERRUPT) from None


def _err(text: str) -> None:
    typer.echo(_printable(text, sys.stderr), err=True)


def _out(text: str = "") -> None:
    typer.echo(_printable(text, sys.stdout))


_ASCII = str.maketrans({
    "Λ": "L", "κ": "kappa", "β": "beta", "γ": "gamma", "θ": "theta", "φ": "phi",
    "ω": "w", "≥": ">=", "≤": "<=", "…": "...", "—": "-", "−": "-",
    "–": "-", "·": " ", "²": "^2", "⁴": "^4", "Ω": "Omega",
})


def _printable(text: str, stream: Any) -> str:
    """``text``, spelled in ASCII if ``stream`` cannot encode it."""
    encoding = getattr(stream, "encoding", None) or "ascii"
    try:
        text.encode(encoding)
    except (UnicodeEncodeError, LookupError):
        ascii_text = text.replace("R̄", "Rbar").translate(_ASCII)
        return ascii_text.encode("ascii", "replace").decode("ascii")
    return text


def _progress(note: str, json_output: bool) -> None:
    """A short progress note on stderr, only for a person at a terminal."""
    if json_output:
        return
    try:
        interactive = sys.stderr.isatty()
    except (AttributeError, ValueError):
        interactive = False
    if interactive:
        _err(f"hingeless: {note}")


def _jsonable(value: Any) -> Any:
    """Plain JSON values: numpy scalars to Python, non-finite floats to null."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        return number if math.isfinite(number) else None
    return value


def _print_json(data: Any, case: Case | None = None) -> None:
    """Print ``data`` as JSON; with ``case``, add the model choices in force as ``"model"``;
    with plausibility warnings about the command's case, add them as ``"warnings"``."""
    if case is not None:
        data = {**data, "model": _model_record(case)}
    if _WARNINGS and isinstance(data, dict):
        data = {**data, "warnings": list(_WARNINGS)}
    typer.echo(json.dumps(_jsonable(data), indent=2, allow_nan=False))


def _model_record(case: Case) -> dict:
    """The case name and the modelling choices that decide its numbers (JSON ``"model"``)."""
    o = case.options
    record = {"case": case.name, "model": o.model, "modes": o.modes, "aero": o.aero,
              "coupling": case.blade.coupling, "coupling_model": o.resolved_coupling_model,
              "torsion": o.torsion, "inflow": o.inflow,
              "inflow_dynamics": o.inflow_dynamics}
    damping = {d: getattr(case.blade, f"damping_{d}") for d in ("lag", "flap", "torsion")}
    if any(value > 0.0 for value in damping.values()):
        record["structural_damping"] = damping
    if case.rotor is not None:
        record["reference"] = case.rotor.to_dict()
    sections = section_summary(case.blade, case.rotor)
    if sections is not None:  # a uniform blade clamped at the axis gains nothing
        record["sections"] = sections
    return record


def _fixed(value: float, digits: int) -> str:
    """Fixed-point text without a negative zero."""
    return f"{round(float(value), digits) + 0.0:.{digits}f}"


def _g(value: float) -> str:
    return f"{float(value) + 0.0:g}"


def _table(headers: Sequence[str], rows: Sequence[Sequence[str]], align: str,
           indent: str = "") -> list:
    """Lines of a plain-text table; ``align`` has one ``l`` or ``r`` per column."""
    headers = [_printable(h, sys.stdout) for h in headers]
    widths = [len(h) for h in headers]
    for row in rows:
        widths = [max(w, len(cell)) for w, cell in zip(widths, row)]

    def line(cells):
        text = [c.ljust(w) if a == "l" else c.rjust(w)
                for c, w, a in zip(cells, widths, align)]
        return (indent + "  ".join(text)).rstrip()

    rule = ["-" * w if h else "" for h, w in zip(headers, widths)]
    return [line(headers), line(rule)] + [line(r) for r in rows]


def _header(case: Case) -> str:
    """One line: the case name and its key parameters."""
    b, o = case.blade, case.options
    parts = [
        f"Λ1={_g(b.lambda_flap)}", f"Λ2={_g(b.lambda_lag)}", f"κ={_g(b.kappa)}",
        f"β_pc={_g(b.precone)}", f"R̄={_g(b.coupling)}", f"γ={_g(b.lock_number)}",
        f"N={o.modes}", f"aero={o.aero}", f"model={o.model}",
        f"coupling_model={o.resolved_coupling_model}",
    ]
    if o.torsion != "elastic":
        parts.append(f"torsion={o.torsion}")
    if o.inflow != "momentum":
        parts.append(f"inflow={o.inflow}")
    if o.inflow_dynamics != "frozen":
        parts.append(f"inflow_dynamics={o.inflow_dynamics}")
    if o.model == "rigid":
        for key, value in (("ω_β", b.flap_frequency), ("ω_ζ", b.lag_frequency)):
            if value is not None:
                parts.append(f"{key}={_g(value)}")
    for direction in ("lag", "flap", "torsion"):  # structural damping ratios, when set
        value = getattr(b, f"damping_{direction}")
        if value > 0.0:
            parts.append(f"ζ_{direction}={_g(value)}")
    if b.lock_number == 0.0:
        parts.append("(in vacuo)")
    line = f"case {case.name}: " + "  ".join(parts)
    if case.rotor is not None:
        r = case.rotor
        line += (f"\nreference: R={_g(r.radius)} m  Ω={_g(r.rotor_speed)} rad/s "
                 f"({_g(r.rpm)} rpm, 1/rev = {_g(r.rotor_speed / (2 * math.pi))} Hz)  "
                 f"m={_g(r.mass)} kg/m  mΩ²R⁴={_g(r.reference_stiffness)} N m²  "
                 f"ρ={_g(r.air_density)} kg/m³  blades={r.blades}")
    sections = section_summary_text(section_summary(b, case.rotor))
    if sections is not None:
        line += "\n" + sections
    return line


def _case(case: str, settings: Sequence[str] | None, model: BladeModel | None,
          vacuum: bool) -> Case:
    """The case of the common options: --case, then --set, then --model, then --vacuum.

    A --set given twice, a --set lock_number > 0 with --vacuum, and a --set parameter the
    rigid blade ignores (kappa; lambda_flap or lambda_lag beside its frequency) are errors."""
    seen = set()
    for item in settings or ():
        key = item.partition("=")[0].strip()
        if key in seen:
            raise ParameterError(f"--set {key} is given twice; give each parameter once")
        seen.add(key)
    resolved = apply_settings(load_case(case), list(settings or ()))
    if model is not None:
        resolved = resolved.replace(model=model.value)
    if vacuum:
        check_vacuum(resolved, seen, cli=True)
    check_given_settings(resolved, seen, cli=True)
    resolved = resolve_case(resolved, vacuum=vacuum)
    _large_table_note(resolved)
    _WARNINGS[:] = plausibility_warnings(resolved)
    for warning in _WARNINGS:
        _err(f"hingeless: warning: {warning}")
    return resolved


#: The plausibility warnings of the command's case (:func:`_case`), for its JSON.
_WARNINGS: list = []


LARGE_PASS = 100e6
"""A case whose jet pass of one point is estimated above this [bytes] gets a note on stderr
(at a terminal): a 2000-station table with N = 6 is 190 MB, about 0.2 s per linearization."""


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


def _theta_deg(theta: float) -> str:
    return f"θ = {_g(round(theta, 10))} rad ({math.degrees(theta):.2f} deg)"


def _solve(case: Case, thetas: Sequence[float], json_output: bool, with_stability: bool):
    """Equilibria (one continuation for the whole list) and, if asked, their stability:
    (the pitches solved, their results, None), or, where the continuation fails part-way,
    (the pitches it reached, their results, the ConvergenceError), which the command
    prints before it reports the error: no result is lost."""
    if len(thetas) > 1:
        _progress(f"solving {len(thetas)} pitch angles ...", json_output)
    try:
        if with_stability:
            return list(thetas), stability_sweep(case, thetas), None
        return list(thetas), equilibria(build_equations(case), thetas), None
    except ConvergenceError as error:
        kept = [(t, r) for t, r in zip(thetas, error.reached) if r is not None] \
            if len(error.reached) == len(thetas) else []
        if not kept:
            raise
        return [t for t, _ in kept], [r for _, r in kept], error


def _check_shape(name, path, case, thetas) -> None:
    """--mode-shape/--plot-shape checked before anything is computed (one pitch only)."""
    check_shape_options(name, path, case)
    if name is not None and len(thetas) != 1:
        raise ParameterError("--mode-shape draws one root: give one --theta VALUE, not a "
                             "range")


def _draw_shape(name, path, results, case, json_output: bool) -> None:
    """The figure of --mode-shape, after the results are printed (an unknown name is then
    an error that loses nothing)."""
    if name is None or not results:
        return
    from hingeless.analyses.mode_shapes import mode_shape

    write_shape(mode_shape(results[0], name.strip(), case=case), path)
    if not json_output:
        _out(f"wrote {path}")


def _stopped(error) -> dict:
    """The JSON record of a sweep that stopped part-way (empty if it did not)."""
    if error is None:
        return {}
    return {"stopped": {"theta": error.theta, "message": " ".join(str(error).split())}}


def _validity(thetas: Sequence[float], states) -> list[bool]:
    """Flags of the equilibria outside the model's range of validity; one warning line on
    stderr if there are any (also with --json: stdout stays the JSON)."""
    note = validity_note(thetas, states)
    if note is not None:
        _err(f"hingeless: warning: {note}")
    return [bool(validity_problems(s.tip_flap, s.tip_lag, s.tip_twist)) for s in states]


def _root_rows(roots, *, frequency_first: bool) -> tuple[list, bool]:
    rows, any_mixed = [], False
    for index, root in enumerate(roots, 1):
        mark = "*" if root.mixed else ""
        any_mixed |= root.mixed
        state = "unstable" if root.real > UNSTABLE_TOLERANCE else ""
        real, imag = _fixed(root.real, 6), _fixed(root.imag, 6)
        damping = _fixed(root.damping_ratio, 6)
        name = (root.name or root.label) + mark
        shares = "/".join(f"{100 * root.fractions.get(d, 0.0):.0f}"
                          for d in ("lag", "flap", "torsion"))
        if frequency_first:
            rows.append([str(index), name, imag, real, damping, shares, state])
        else:
            rows.append([str(index), name, real, imag, damping, shares, state])
    return rows, any_mixed


def _root_tables(titles, root_lists, *, frequency_first: bool) -> None:
    """One aligned table of roots per pitch, under its title, and the note on mixed roots."""
    values = (["frequency [/rev]", "real [/rev]"] if frequency_first
              else ["real [/rev]", "frequency [/rev]"])
    any_mixed = False
    for title, roots in zip(titles, root_lists):
        rows, mixed = _root_rows(roots, frequency_first=frequency_first)
        any_mixed |= mixed
        _out()
        _out(title)
        for line in _table(["#", "name", *values, "damping_ratio",
                            "fractions lag/flap/torsion [%]", ""], rows, "rlrrrrl",
                           indent="  "):
            _out(line)
    if any_mixed:
        _out()
        _out(_mixed_note())


def _mixed_note() -> str:
    return (f"* mixed: no direction holds {MIXED_THRESHOLD:.0%} of the root's kinetic energy"
            " (each root is named by the in-vacuo mode it continues from; its energy shares"
            " are beside it)")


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


def parse_band(spec: str) -> tuple[float, float]:
    """Parse ``--band LOW:HIGH`` (frequencies [per rev], 0 <= LOW < HIGH)."""
    parts = spec.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        low, high = float(parts[0]), float(parts[1])
    except ValueError:
        raise ParameterError(f"--band must be LOW:HIGH frequencies [per rev], got"
                             f" {spec!r}") from None
    if not (math.isfinite(low) and low >= 0.0 and high > low and not math.isnan(high)):
        raise ParameterError(f"--band must have 0 <= LOW < HIGH [per rev], got {spec!r}")
    return low, high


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


def _root_text(root) -> str:
    name = root.name or root.label
    return f"{name} at {root.frequency:.4g}/rev"


def _shares(root) -> str:
    return ", ".join(f"{d} {100 * root.fractions[d]:.0f} %" for d in ("lag", "flap", "torsion")
                     if root.fractions.get(d, 0.0) >= 0.005)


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


# --------------------------------------------------------------------------- commands


@app.command()
def frequencies(
    case: CaseOption = DEFAULT_CASE,
    settings: SetOption = None,
    model: ModelOption = None,
    theta: ThetaOption = None,
    vacuum: VacuumOption = False,
    mode_shape: ModeShapeOption = None,
    plot_shape: PlotShapeOption = None,
    json_output: JsonOption = False,
) -> None:
    """Rotating natural frequencies of the blade, in ascending order [per rev].

    Use --vacuum for the frequencies without aerodynamics.
    """
    with _reported_errors():
        thetas, is_range = parse_theta(theta) if theta is not None else ([0.0], False)
        resolved = _case(case, settings, model, vacuum)
        multiple = is_range or len(thetas) > 1
        _check_shape(mode_shape, plot_shape, resolved, thetas)
        thetas, results, stopped = _solve(resolved, thetas, json_output, with_stability=True)
        outside = _validity(thetas, [result.equilibrium for result in results])
        ordered = [result.by_frequency() for result in results]
        if json_output:
            records = [[root.to_dict() for root in roots] for roots in ordered]
            if multiple:
                _print_json({"theta": thetas, "roots": records, "outside_validity": outside,
                             **_stopped(stopped)}, resolved)
            else:
                _print_json({"theta": thetas[0], "roots": records[0],
                             "outside_validity": outside[0]}, resolved)
        else:
            _out(_header(resolved))
            _root_tables([_theta_deg(t) for t in thetas], ordered, frequency_first=True)
        _draw_shape(mode_shape, plot_shape, results, resolved, json_output)
        if stopped is not None:
            raise stopped


@app.command()
def equilibrium(
    case: CaseOption = DEFAULT_CASE,
    settings: SetOption = None,
    model: ModelOption = None,
    theta: ThetaOption = None,
    vacuum: VacuumOption = False,
    json_output: JsonOption = False,
) -> None:
    """Nonlinear steady equilibrium: tip deflections, inflow and Newton convergence.

    tip_flap is up and tip_lag toward the leading edge [R]; tip_twist is the elastic
    twist, nose up [rad]; the induced inflow is positive down [ΩR].
    """
    with _reported_errors():
        thetas, _ = parse_theta(theta) if theta is not None else ([0.0], False)
        resolved = _case(case, settings, model, vacuum)
        thetas, states, stopped = _solve(resolved, thetas, json_output, with_stability=False)
        outside = _validity(thetas, states)
        if json_output:
            _print_json({
                "theta": thetas,
                "tip_flap": [state.tip_flap for state in states],
                "tip_lag": [state.tip_lag for state in states],
                "tip_twist": [state.tip_twist for state in states],
                "induced_inflow": [state.inflow for state in states],
                "residual": [state.residual for state in states],
                "iterations": [state.iterations for state in states],
                "outside_validity": outside,
                **_stopped(stopped),
            }, resolved)
        else:
            rows = [[
                _g(round(state.theta, 10)), f"{math.degrees(state.theta):.2f}",
                f"{state.tip_flap + 0.0:.6e}", f"{state.tip_lag + 0.0:.6e}",
                f"{state.tip_twist + 0.0:.6e}", _fixed(state.inflow, 6),
                f"{state.residual:.1e}", str(state.iterations),
            ] for state in states]
            _out(_header(resolved))
            _out()
            for line in _table(["θ [rad]", "θ [deg]", "tip_flap [R]", "tip_lag [R]",
                                "tip_twist [rad]", "induced_inflow [ΩR]", "residual",
                                "iterations"], rows, "rrrrrrrr"):
                _out(line)
        if stopped is not None:
            raise stopped


@app.command()
def stability(
    case: CaseOption = DEFAULT_CASE,
    settings: SetOption = None,
    model: ModelOption = None,
    theta: ThetaOption = None,
    vacuum: VacuumOption = False,
    mode_shape: ModeShapeOption = None,
    plot_shape: PlotShapeOption = None,
    json_output: JsonOption = False,
) -> None:
    """Eigenvalues s = real + i·frequency of the motion linearized about the equilibrium.

    Least damped first; a positive real part is unstable [per rev]; damping ratio =
    -real/|s|.
    """
    with _reported_errors():
        thetas, _ = parse_theta(theta) if theta is not None else ([0.0], False)
        resolved = _case(case, settings, model, vacuum)
        _check_shape(mode_shape, plot_shape, resolved, thetas)
        thetas, results, stopped = _solve(resolved, thetas, json_output, with_stability=True)
        outside = _validity(thetas, [result.equilibrium for result in results])
        if json_output:
            _print_json({
                "theta": thetas,
                "roots": [[root.to_dict() for root in result.roots] for result in results],
                "outside_validity": outside,
                **_stopped(stopped),
            }, resolved)
        else:
            _out(_header(resolved))
            titles = [f"{_theta_deg(t)}: {'stable' if r.stable else 'UNSTABLE'}"
                      for t, r in zip(thetas, results)]
            _root_tables(titles, [result.roots for result in results], frequency_first=False)
        _draw_shape(mode_shape, plot_shape, results, resolved, json_output)
        if stopped is not None:
            raise stopped


@app.command()
def flutter(
    case: CaseOption = DEFAULT_CASE,
    settings: SetOption = None,
    model: ModelOption = None,
    theta: FlutterThetaOption = None,
    band: BandOption = None,
    min_growth: MinGrowthOption = None,
    vacuum: VacuumOption = False,
    json_output: JsonOption = False,
) -> None:
    """Critical (flutter) collective pitch: the lowest θ at which a root is unstable.

    Searches --theta START:STOP (default 0 to 0.6 rad). A blade with a root already
    unstable at START is unstable there: theta_crit is START. Every root counts unless
    --band or --min-growth leaves it out; the roots left out are listed as excluded.
    """
    with _reported_errors():
        start, stop = (parse_theta_range(theta) if theta is not None
                       else DEFAULT_FLUTTER_RANGE)
        filters = _filters(band, min_growth)
        resolved = _case(case, settings, model, vacuum)
        _progress(f"searching θ = {_g(start)} to {_g(stop)} rad for the critical pitch ...",
                  json_output)
        result = search_critical_pitch(build_equations(resolved), start, stop, **filters)
        if json_output:
            _print_json(result.to_dict(), resolved)
            return
        _out(_header(resolved))
        if result.unstable_at_start:
            count = len(result.unstable_at_start)
            _out(f"unstable at the start of the range: theta_crit = {_g(start)} rad, "
                 f"{count} root{'s' if count > 1 else ''} already unstable at θ = "
                 f"{_g(start)} rad:")
            for root in result.unstable_at_start:
                _out(f"  {_root_text(root)}, real part {root.real:+.3g}/rev ({_shares(root)})")
        elif result.theta_crit is None and result.excluded:
            count = len(result.excluded)
            _out(f"no instability among the counted roots in {_g(start)} to {_g(stop)} rad, "
                 f"but {count} unstable root{'s were' if count > 1 else ' was'} excluded by "
                 "the filters (listed below)")
        elif result.theta_crit is None:
            _out(f"no instability in {_g(start)} to {_g(stop)} rad")
        else:
            roots = result.stability.roots if result.stability is not None else ()
            root = next((r for r in roots if r.frequency == result.frequency), None)
            shares = f" ({_shares(root)})" if root is not None else ""
            excluded = ""
            if result.excluded:
                count = len(result.excluded)
                excluded = (f"; {count} unstable root{'s' if count > 1 else ''} excluded by the"
                            " filters (listed below)")
            _out(f"theta_crit = {result.theta_crit:.5f} rad "
                 f"({math.degrees(result.theta_crit):.2f} deg), unstable mode: "
                 f"{result.name or result.label} at {result.frequency:.4g}/rev{shares}"
                 f"{excluded}")
        if result.band is not None or result.min_growth > 0.0:
            parts = []
            if result.band is not None:
                parts.append(f"frequencies {_g(result.band[0])} to {_g(result.band[1])}/rev")
            if result.min_growth > 0.0:
                parts.append(f"real parts above {_g(result.min_growth)}/rev")
            _out(f"counted: roots with {' and '.join(parts)}")
        if result.excluded:
            count = len(result.excluded)
            _out(f"excluded by the filters: {count} unstable root{'s' if count > 1 else ''}:")
            for at, root in result.excluded:
                _out(f"  {_root_text(root)}, real part {root.real:+.3g}/rev at θ = {_g(at)} rad")


# Commands defined in their own modules register themselves on ``app`` when imported.
from hingeless.interfaces import cli_campbell as _cli_campbell  # noqa: E402,F401
from hingeless.interfaces import cli_response as _cli_response  # noqa: E402,F401
from hingeless.interfaces import cli_sweep as _cli_sweep  # noqa: E402,F401


def main(argv: Sequence[str] | None = None) -> None:
    """Run the command line (the ``hingeless`` console script)."""
    try:
        app(args=None if argv is None else list(argv), prog_name="hingeless")
    except KeyboardInterrupt:
        sys.exit(EXIT_INTERRUPT)


if __name__ == "__main__":
    # Run the imported module's app: ``python -m hingeless.interfaces.cli`` executes this file as
    # __main__, a second copy on which the command modules did not register.
    from hingeless.interfaces.cli import main as _main

    _main()
