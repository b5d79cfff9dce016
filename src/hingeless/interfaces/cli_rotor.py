"""Command-line command of ground resonance (``rotor``); registered on
:data:`hingeless.interfaces.cli.app`.

``hingeless rotor --case FILE --rpm START:STOP:COUNT [--theta RAD] [--hub-air on|off] [--json]
[--plot FILE [--max-frequency F]]``:
the rotor of a rotor case file (``[support]`` with rigid lag blades, ``[rotor]`` and
``[blade]``, or with a hingeless blade's case; :mod:`hingeless.model.rotor`) on its
support, at each rpm its roots in the fixed frame,
least damped first, and the unstable bands. ``--json`` prints ``{"rpm", "roots", "bands",
"method"}``; ``--plot FILE.png|.svg|.pdf`` draws the Coleman diagram, to ``--max-frequency``
[per rev of the nominal speed] (default 2 per rev of the top speed). See
:mod:`hingeless.analyses.rotor_sweep`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from hingeless.errors import ParameterError
from hingeless.interfaces.cli_options import JsonOption, check_max_frequency, parse_count_range
from hingeless.interfaces.cli_output import _fixed, _out, _print_json, _reported_errors, _table
from hingeless.validation import check_plot_file

__all__ = ["rotor_command", "parse_rpm"]

MAX_RPM_COUNT = 2000

#: The default top of the Coleman diagram of ``--plot``, per rev of the sweep's highest
#: speed [-]: the fixed-frame frequencies of ground resonance, the regressing and advancing
#: lag ((1 ∓ ν)Ω with ν < 1), the support's modes and the first flap modes, lie below
#: 2 per rev; a hingeless blade's higher modes (to ~25 per rev with three torsion modes)
#: would hide them.
DEFAULT_PLOT_PER_REV = 2.0
_FORMS = "VALUE or START:STOP:COUNT [rpm], START < STOP, COUNT >= 2"


def _rpm_number(text: str, what: str, spec: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value <= 0.0:
        raise ParameterError(f"--rpm must be {_FORMS}; {what} {text.strip()!r} is not a "
                             f"number > 0 (in {spec!r})")
    return value


def parse_rpm(spec: str) -> list[float]:
    """Parse ``--rpm VALUE`` or ``--rpm START:STOP:COUNT`` (rotor speeds [rpm]).

    Raises
    ------
    hingeless.errors.ParameterError
        If the text is neither form, a speed is not > 0, START >= STOP, or COUNT is not an
        integer from 2 to :data:`MAX_RPM_COUNT`.
    """
    return parse_count_range(
        spec, "rpm", lambda text, what: _rpm_number(text, what, spec), forms=_FORMS,
        max_count=MAX_RPM_COUNT, min_count=2, increasing=True, one="speed")[0]


def rotor_command(
    case: Annotated[str, typer.Option(
        "--case", metavar="FILE",
        help="A rotor case file: TOML with [support] and the blade: [rotor] and [blade] "
             "(rigid lag blades), or a hingeless blade's case.")],
    rpm: Annotated[str | None, typer.Option(
        "--rpm", metavar="START:STOP:COUNT|VALUE",
        help="Rotor speeds [rpm], COUNT evenly spaced from START to STOP inclusive; default "
             "the case's rpm.")] = None,
    plot: Annotated[str | None, typer.Option(
        "--plot", metavar="FILE.png|.svg|.pdf",
        help="Draw the Coleman diagram: frequency and real part against rpm, the unstable "
             "bands shaded.")] = None,
    max_frequency: Annotated[float | None, typer.Option(
        "--max-frequency", metavar="F",
        help="Plot the branches with a frequency below F [per rev of the nominal speed, the "
             "case's rpm] and end the frequency axis there; default 2 per rev of the highest "
             "--rpm (a branch that grows is drawn whatever its frequency; the text and the "
             "JSON have every root).")] = None,
    json_output: JsonOption = False,
    theta: Annotated[float | None, typer.Option(
        "--theta", metavar="RAD",
        help="Collective pitch of a hingeless rotor's blades [rad]; default the case's "
             "theta (0).")] = None,
    hub_air: Annotated[str | None, typer.Option(
        "--hub-air", metavar="on|off",
        help="Whether a hingeless rotor's air loads see the hub's velocity (the rotor's "
             "aerodynamic damping of the hub's motion); default the case's hub_air (on).")
    ] = None,
    grid: Annotated[list[str] | None, typer.Option(
        "--grid", metavar="NAME=START:STOP:COUNT|NAME=V1,V2,...",
        help="A stability map: an axis over the support's or the blade's parameters, e.g. "
             "support_damping=0:40000:9 or blade_lag_damping=0:20000:9 (repeatable); at "
             "each point the largest real part over the --rpm range. --plot then draws the "
             "boundary map.")] = None,
    out: Annotated[str | None, typer.Option(
        "--out", metavar="FILE.nc", help="With --grid: write the map as NetCDF.")] = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", metavar="N",
        help="With --grid: run on N local processes; 1: in this process (default: one per "
             "CPU, at most one per grid point).")] = None,
) -> None:
    """Ground resonance: the rotor on its support, roots in the fixed frame against rpm.

    Identical blades on an isotropic support (N >= 3) are solved in multiblade
    coordinates, the others by Floquet analysis over one revolution. Rigid lag blades in
    vacuo; hingeless blades with their own loads (in air unless in vacuo). Real parts in
    1/s, frequencies in Hz and per rev (a nondimensional case: speeds Ω/Ω₀, per rev of Ω₀).
    With --grid: a stability map, at each grid point the largest real part over the --rpm
    range.
    """
    from hingeless.analyses.rotor_sweep import rotor_sweep  # scipy: only when it runs
    from hingeless.model.rotor import (ElasticBlade, check_blade_theta, check_rotor_speeds,
                                       load_rotor_case)

    with _reported_errors():
        check_max_frequency(max_frequency)
        if max_frequency is not None and (plot is None or grid):
            raise ParameterError("--max-frequency is the top of the Coleman diagram's "
                                 "frequency axis: give --plot (without --grid)")
        if plot is not None:
            plot = check_plot_file(plot)  # writable before anything is computed
        rotor = load_rotor_case(case)
        if theta is not None:
            if not isinstance(rotor.blade, ElasticBlade):
                raise ParameterError("--theta is the collective pitch of a hingeless rotor's "
                                     "blades; the rigid lag blade of this case has none")
            theta = check_blade_theta(theta, "--theta")
            if any(text.partition("=")[0].strip() == "blade_theta" for text in grid or ()):
                raise ParameterError("--grid blade_theta gives each point its pitch; give it "
                                     "or --theta, not both")
            rotor = rotor.replace(blade_theta=theta)
        if hub_air is not None:
            if hub_air not in ("on", "off"):
                raise ParameterError(f"--hub-air must be on or off, got {hub_air!r}")
            if not isinstance(rotor.blade, ElasticBlade):
                raise ParameterError("--hub-air is for a hingeless rotor's blades in air; the "
                                     "rigid lag blade of this case is in vacuo")
            rotor = rotor.replace(blade_hub_air=(hub_air == "on"))
        speeds = parse_rpm(rpm) if rpm is not None else None
        if speeds is not None:
            check_rotor_speeds(rotor, speeds, "--rpm")
        if grid:  # a stability map (hingeless.interfaces.cli_rotor_map)
            from hingeless.interfaces.cli_rotor_map import run_rotor_map

            run_rotor_map(rotor, speeds, grid, out=out, workers=workers, plot=plot,
                          json_output=json_output)
            return
        if out is not None or workers is not None:
            raise ParameterError("--out and --workers are for a stability map: give --grid")
        speeds = speeds if speeds is not None else [rotor.rpm]
        sweep = rotor_sweep(rotor, speeds)
        if plot is not None:
            _draw(sweep, plot, max_frequency)
        if json_output:
            _print_json(sweep.to_dict())
        else:
            _print_text(sweep, plot)


def _plot_top(sweep, max_frequency: float | None) -> float:
    """The top of the Coleman diagram's frequency axis as :func:`~hingeless.plots.rotor.
    plot_coleman` takes it, per rev of the sweep's highest speed [-]: ``--max-frequency``
    (per rev of the nominal speed, the case's rpm) converted, or
    :data:`DEFAULT_PLOT_PER_REV`."""
    if max_frequency is None:
        return DEFAULT_PLOT_PER_REV
    return max_frequency * sweep.case.rpm / float(max(sweep.rpm))


def _draw(sweep, path: Path, max_frequency: float | None) -> None:
    from matplotlib.figure import Figure

    from hingeless.plots.rotor import plot_coleman

    figure = Figure(figsize=(10.0, 7.0), layout="constrained")
    top, bottom = figure.subplots(2, 1, sharex=True)
    plot_coleman(sweep, top, bottom, max_frequency=_plot_top(sweep, max_frequency))
    figure.savefig(path, dpi=130)


def _print_text(sweep, plot) -> None:
    from hingeless.interfaces.cli_rotor_map import blade_loads, on_support
    from hingeless.model.rotor import NONDIMENSIONAL_ROTOR_SPEED

    rotor = sweep.case
    _out(f"{on_support(rotor)}; method {sweep.method}; {blade_loads(rotor)}")
    nondimensional = rotor.nondimensional
    if nondimensional:
        _out("nondimensional case: speeds are Ω/Ω₀, real parts per rev of Ω₀")
    scale = 1.0 / NONDIMENSIONAL_ROTOR_SPEED if nondimensional else 1.0
    speed, real = ("speed", "real [per rev]") if nondimensional else ("rpm", "real [1/s]")
    unit = "per rev" if nondimensional else "1/s"
    for point in sweep.points:
        _out()
        _out(f"{speed} {_fixed(point.rpm, 2)}")
        rows = [[root.name, f"{root.real * scale:+.6f}"]
                + ([] if nondimensional else [_fixed(root.frequency_hz, 5)])
                + [_fixed(root.frequency, 5), f"{root.damping_ratio:+.6f}"]
                for root in point.roots]
        head = ["name", real] + ([] if nondimensional else ["frequency [Hz]"]) + [
            "frequency [per rev]", "damping ratio"]
        for line in _table(head, rows, "l" + "r" * (len(head) - 1), indent="  "):
            _out(line)
    _out()
    if not sweep.bands:
        _out("no unstable band over the speeds")
    else:
        _out("unstable bands")
        rows = [[_fixed(b.start_rpm, 4), _fixed(b.stop_rpm, 4), b.name,
                 f"{b.peak_real * scale:.6f}", _fixed(b.peak_rpm, 3)] for b in sweep.bands]
        for line in _table([f"start [{speed}]", f"stop [{speed}]", "name",
                            f"peak real [{unit}]", f"peak [{speed}]"], rows, "rrlrr",
                           indent="  "):
            _out(line)
    slow = sweep.slow_growth
    if slow is not None:
        at = f"{speed} {_fixed(slow.rpm, 2)}"
        _out(f"note: {slow.name} grows at {slow.real * scale:+.3g} {unit} at {at},"
             f" below the growth threshold τ = {slow.threshold * scale:.3g} {unit}"
             " (the elastic blade's model floor, docs/theory.md §18.6): counted neutral, not"
             " stable")
    if plot is not None:
        _out(f"wrote {plot}")
