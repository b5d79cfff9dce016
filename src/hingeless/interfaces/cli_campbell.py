"""Command-line command of the Campbell diagram (``campbell``); registered on
:data:`hingeless.interfaces.cli.app`.

``hingeless campbell`` takes ``--case``, ``--set``, ``--model`` and ``--json`` as every
command, ``--speed START:STOP:COUNT`` (fractions of the case's nominal rotor speed), and
in vacuo by default; ``--theta VALUE`` (or ``--aero``, at θ = 0) includes the aerodynamic
loads at that pitch. ``--plot FILE.png|.svg|.pdf`` draws the diagram with the 1P–6P lines;
``--csv FILE`` and ``--out FILE.nc`` write every root (CSV, NetCDF); ``--mode-shape NAME
--plot-shape FILE`` (at ``--shape-speed S``) draws one branch's mode shape.
See :mod:`hingeless.analyses.campbell_diagram`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from hingeless.analyses.campbell_diagram import DEFAULT_SPEEDS, MAX_SPEED, PER_REV, campbell
from hingeless.interfaces.cli_options import (
    CaseOption,
    check_max_frequency,
    DEFAULT_CASE,
    JsonOption,
    ModelOption,
    parse_count_range,
    parse_theta,
    SetOption,
    _case,
)
from hingeless.interfaces.cli_output import (
    _distinct,
    _fixed,
    _g,
    _header,
    _out,
    _print_json,
    _progress,
    _reported_errors,
    _table,
)
from hingeless.errors import ParameterError
from hingeless.analyses.tracking import LOW_CONFIDENCE
from hingeless.validation import check_netcdf_file, check_output_file, check_plot_file
from hingeless.interfaces.shape_options import (ModeShapeOption, PlotShapeOption,
                                                check_shape_options, write_shape)

__all__ = ["campbell_command", "parse_speed"]

MAX_SPEED_COUNT = 1000
_SPEED_FORMS = "VALUE or START:STOP:COUNT (ratios of the nominal rotor speed, COUNT >= 1)"


def _speed_number(text: str, what: str, spec: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or not 0.0 <= value <= MAX_SPEED:
        raise ParameterError(
            f"--speed must be {_SPEED_FORMS}; {what} {text.strip()!r} is not a number from 0"
            f" to {MAX_SPEED:g} (in {spec!r})")
    return value


def parse_speed(spec: str) -> list[float]:
    """Parse ``--speed VALUE`` or ``--speed START:STOP:COUNT`` (speed ratios Ω/Ω₀).

    Raises
    ------
    hingeless.errors.ParameterError
        If the text is not one of the two forms, a ratio is outside 0 to
        :data:`~hingeless.analyses.campbell_diagram.MAX_SPEED`, START ≥ STOP with COUNT > 1,
        or COUNT 1 with STOP ≠ START (STOP would be ignored).
    """
    return parse_count_range(
        spec, "speed", lambda text, what: _speed_number(text, what, spec),
        forms=_SPEED_FORMS, max_count=MAX_SPEED_COUNT, increasing=True, one="speed")[0]


def _one_theta(theta: str) -> float:
    values, is_range = parse_theta(theta)
    if is_range or len(values) != 1:
        raise ParameterError(
            f"--theta for campbell must be one VALUE [rad] (the pitch of the aerodynamic"
            f" loads), got {theta!r}")
    return values[0]


def campbell_command(
    case: CaseOption = DEFAULT_CASE,
    settings: SetOption = None,
    model: ModelOption = None,
    speed: Annotated[str | None, typer.Option(
        "--speed", metavar="START:STOP:COUNT|VALUE",
        help="Rotor speeds as ratios of the case's nominal speed, COUNT evenly spaced from "
             "START to STOP inclusive. Default 0:1.2:25.")] = None,
    theta: Annotated[str | None, typer.Option(
        "--theta", metavar="VALUE",
        help="Include the aerodynamic loads, at this collective pitch [rad]. Without it "
             "(and without --aero) the blade is in vacuo.")] = None,
    aero: Annotated[bool, typer.Option(
        "--aero", help="Include the aerodynamic loads (at --theta, default 0).")] = False,
    max_frequency: Annotated[float | None, typer.Option(
        "--max-frequency", metavar="F",
        help="Table and plot the branches with a frequency below F [per rev of the nominal "
             "speed], and every branch with an unstable root whatever its frequency; "
             "default 6 x the top speed (the JSON has every root).")] = None,
    plot: Annotated[str | None, typer.Option(
        "--plot", metavar="FILE.png|.svg|.pdf",
        help="Draw the Campbell diagram with the 1P-6P lines (and the damping, with air).")
    ] = None,
    csv: Annotated[str | None, typer.Option(
        "--csv", metavar="FILE",
        help="Write every root as CSV: one row per speed and branch (speed, rpm, name, "
             "label, frequency, frequency_hz, real, damping_ratio, dominant, mixed, "
             "confidence, fractions_lag/_flap/_torsion).")] = None,
    out: Annotated[str | None, typer.Option(
        "--out", metavar="FILE.nc",
        help="Write the result as a NetCDF file (xarray Dataset: dims speed, mode, "
             "direction).")] = None,
    mode_shape: ModeShapeOption = None,
    plot_shape: PlotShapeOption = None,
    shape_speed: Annotated[float | None, typer.Option(
        "--shape-speed", metavar="S",
        help="The speed ratio of --mode-shape, one of --speed; default the nominal speed 1 "
             "(or the speed nearest it).")] = None,
    json_output: JsonOption = False,
) -> None:
    """Campbell diagram: frequencies (and damping) against the rotor speed.

    The speed Ω = s Ω0 scales the nondimensional stiffnesses by 1/s^2; every frequency is
    per rev of the nominal speed Ω0 (and in Hz for a dimensional case). Branches are
    named at the nominal speed as frequencies/stability name the roots there, and tracked
    from it up and down the speeds (modal assurance criterion); a value marked ? was
    reached by a step of low tracking confidence. s = 0 is the nonrotating blade.
    """
    with _reported_errors():
        speeds = parse_speed(speed) if speed is not None else list(
            np.linspace(*DEFAULT_SPEEDS))
        pitch = _one_theta(theta) if theta is not None else 0.0
        with_air = aero or theta is not None
        check_max_frequency(max_frequency)
        outputs = [(path, option) for path, option in
                   ((plot, "--plot"), (csv, "--csv"), (out, "--out"),
                    (plot_shape, "--plot-shape")) if path is not None]
        _distinct(outputs)
        # Writable before anything is computed, each once (--plot-shape's pairing with
        # --mode-shape and the root's name by check_shape_options).
        checkers = {"--plot": check_plot_file, "--out": check_netcdf_file,
                    "--plot-shape": check_plot_file}
        checked = {option: checkers.get(option, check_output_file)(path, option)
                   for path, option in outputs}
        plot, csv, out, plot_shape = (checked.get(option) for option in (
            "--plot", "--csv", "--out", "--plot-shape"))  # the texts as typed, now checked
        if not with_air and any(item.partition("=")[0].strip() == "lock_number"
                                for item in settings or ()):
            raise ParameterError(
                "--set lock_number has no effect in vacuo: campbell has the aerodynamic loads"
                " only with --aero or --theta")
        resolved = _case(case, settings, model, False)
        check_shape_options(mode_shape, plot_shape, resolved, file_checked=True)
        at = _shape_speed(shape_speed, speeds, mode_shape)
        _progress(f"solving {len(speeds)} rotor speeds ...", json_output)
        result = campbell(resolved, speeds, theta=pitch, aero=with_air)
        written = _write(result, csv, out)
        if plot is not None:
            _draw(result, plot, max_frequency)
            written.append(plot)
        if json_output:
            _print_json(result.to_dict(), result.case)
        else:
            _print_text(result, max_frequency, written)
        if mode_shape is not None:  # after the results: an unknown branch loses nothing
            from hingeless.analyses.mode_shapes import mode_shape as shape_of

            write_shape(shape_of(result, mode_shape.strip(), speed=at), plot_shape)
            if not json_output:
                _out(f"wrote {plot_shape}")


def _shape_speed(value, speeds, name) -> float | None:
    """The speed of --mode-shape: --shape-speed, one of the speeds; by default the nominal
    speed (or the speed nearest it)."""
    if value is None:
        return None
    if name is None:
        raise ParameterError("--shape-speed needs --mode-shape and --plot-shape")
    for s in speeds if math.isfinite(value) else ():  # inf was within 1e-9 x inf of any
        if abs(s - value) <= 1e-9 * max(1.0, abs(value)):
            return float(s)
    shown = ", ".join(_g(s) for s in speeds[:8]) + (", ..." if len(speeds) > 8 else "")
    raise ParameterError(f"--shape-speed must be one of the --speed values ({shown}), got "
                         f"{value:g}")


def _write(result, csv: Path | None, out: Path | None) -> list:
    """Write the CSV and NetCDF files (each atomically: never a half-written file)."""
    from hingeless.studies.store import atomic_write, write_netcdf

    written = []
    if csv is not None:
        atomic_write(csv, result.to_csv)
        written.append(csv)
    if out is not None:
        write_netcdf(result.to_dataset(), out)
        written.append(out)
    return written


def _draw(result, path: Path, max_frequency) -> None:
    from matplotlib.figure import Figure

    from hingeless.plots import plot_campbell, plot_campbell_damping

    if result.aero:
        figure = Figure(figsize=(8.4, 7.6), layout="constrained")
        top, bottom = figure.subplots(2, 1, sharex=True, height_ratios=(2.2, 1.0))
        plot_campbell(result, top, max_frequency=max_frequency)
        top.set_xlabel("")
        plot_campbell_damping(result, bottom, max_frequency=max_frequency)
    else:
        figure = Figure(figsize=(8.4, 5.4), layout="constrained")
        plot_campbell(result, figure.subplots(), max_frequency=max_frequency)
    figure.savefig(path, dpi=130)


def _print_text(result, max_frequency, written) -> None:
    from hingeless.plots.campbell import _campbell_branches, _campbell_default_max

    top = _campbell_default_max(result, 6) if max_frequency is None else max_frequency
    shown = _campbell_branches(result, top)
    _out(_header(result.case))
    where = (f"in air at θ = {_g(result.theta)} rad" if result.aero else "in vacuo")
    _out(f"Campbell diagram {where}: frequencies per rev of the nominal rotor speed"
         + (f" ({_g(result.rpm)} rpm)" if result.rpm is not None else ""))
    hidden = result.branches - len(shown)
    rpm = result.speed_rpm
    low = result.low_confidence
    any_low = False

    def table(values, digits):
        nonlocal any_low
        headers = ["Ω/Ω0"] + (["rpm"] if rpm is not None else []) + [
            result.names[j] for j in shown]
        rows = []
        for step, s in enumerate(result.speed):
            row = [_fixed(s, 4)] + ([_fixed(rpm[step], 1)] if rpm is not None else [])
            for j in shown:
                value = values[step, j]
                if np.isnan(value):
                    row.append("-")
                    continue
                mark = "?" if low[step, j] else ""
                any_low |= bool(low[step, j])
                row.append(_fixed(value, digits) + mark)
            rows.append(row)
        for line in _table(headers, rows, "r" * len(headers), indent="  "):
            _out(line)

    _out()
    _out("frequency [per rev of Ω0]")
    table(np.where(np.isnan(result.real), np.nan, result.frequency), 4)
    if result.frequency_hz is not None:
        _out()
        _out(f"frequency [Hz] (1/rev of Ω0 = {_g(result.rotor_speed / (2 * math.pi))} Hz)")
        table(np.where(np.isnan(result.real), np.nan, result.frequency_hz), 3)
    if result.aero:
        _out()
        _out("damping ratio")
        table(result.damping_ratio, 4)
    _out()
    _crossings(result, [result.names[j] for j in shown])
    real = [result.names[j] for j in range(result.branches) if j not in shown
            and not np.any(result.frequency[:, j] > 0)]  # e.g. the inflow root
    hidden -= len(real)
    if hidden:
        _out(f"{hidden} branch{'es' if hidden > 1 else ''} above {_g(top)}/rev not shown "
             "(--max-frequency; --json has every root)")
    if real:
        _out(f"not shown, without an oscillating root: {', '.join(real)} (--json has every "
             "root)")
    if any_low:
        _out(f"? reached by a tracking step of confidence below {LOW_CONFIDENCE:g}: refine "
             "--speed there")
    for path in written:
        _out(f"wrote {path}")


def _crossings(result, shown) -> None:
    """The table of the shown branches' crossings with 1P–6P (interpolated speeds)."""
    records = [c for c in result.crossings() if c["name"] in shown]
    if not records:
        _out(f"no shown branch crosses 1P to {PER_REV}P over the speeds")
        _out()
        return
    dimensional = result.rpm is not None
    headers = ["name", "dominant", "line", "Ω/Ω0"] + (["rpm"] if dimensional else []) + [
        "frequency [per rev of Ω0]"] + (["[Hz]"] if dimensional else [])
    rows = []
    for c in records:
        rows.append([c["name"], c["dominant"], f"{c['per_rev']}P",
                     _fixed(c["speed"], 4) + ("?" if c["low_confidence"] else "")]
                    + ([_fixed(c["rpm"], 1)] if dimensional else [])
                    + [_fixed(c["frequency"], 4)]
                    + ([_fixed(c["frequency_hz"], 2)] if dimensional else []))
    _out(f"crossings with 1P to {PER_REV}P (speed interpolated linearly between the speeds "
         "computed)")
    for line in _table(headers, rows, "lll" + "r" * (len(headers) - 3), indent="  "):
        _out(line)
    _out()
