"""The commands of one blade at given pitches: ``frequencies``, ``equilibrium``,
``stability`` and ``flutter`` (registered on :data:`hingeless.interfaces.cli.app`).

Each runs the case-level functions of :mod:`hingeless.analyses.analysis`
(:func:`~hingeless.analyses.analysis.stability_sweep`,
:func:`~hingeless.analyses.analysis.equilibria`,
:func:`~hingeless.analyses.analysis.critical_pitch`) on the case of the common options
and prints the result as text or JSON. A θ range that stops part-way prints what it
reached, then reports the error.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

from hingeless.analyses.analysis import (build_equations, critical_pitch, equilibria,
                                         stability_sweep)
from hingeless.analyses.at_rest import frequencies_at_rest
from hingeless.analyses.linear import MIXED_THRESHOLD, UNSTABLE_TOLERANCE
from hingeless.errors import ConvergenceError, ParameterError
from hingeless.model.parameters import Case
from hingeless.interfaces.cli_options import (
    DEFAULT_CASE,
    DEFAULT_FLUTTER_RANGE,
    BandOption,
    CaseOption,
    FlutterThetaOption,
    JsonOption,
    MinGrowthOption,
    ModelOption,
    SetOption,
    ThetaOption,
    VacuumOption,
    _case,
    _filters,
    parse_theta,
    parse_theta_range,
)
from hingeless.interfaces.cli_output import (
    _fixed,
    _g,
    _header,
    _out,
    _print_json,
    _progress,
    _reported_errors,
    _table,
    _theta_deg,
    _validity,
)
from hingeless.interfaces.shape_options import (ModeShapeOption, PlotShapeOption,
                                                check_shape_options, write_shape)

__all__ = ["frequencies", "equilibrium", "stability", "flutter"]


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


def _stabilities(case, thetas, mode_shape, plot_shape, json_output: bool):
    """The stability at every pitch of a turning blade (``frequencies``, ``stability``):
    --mode-shape checked first, then :func:`_solve`'s (pitches, results, error) and the
    validity flag of each equilibrium."""
    _check_shape(mode_shape, plot_shape, case, thetas)
    thetas, results, stopped = _solve(case, thetas, json_output, with_stability=True)
    return thetas, results, stopped, _validity(thetas, [result.equilibrium for result in results])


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
        _out(f"wrote {Path(path)}")


def _stopped(error) -> dict:
    """The JSON record of a sweep that stopped part-way (empty if it did not)."""
    if error is None:
        return {}
    return {"stopped": {"theta": error.theta, "message": " ".join(str(error).split())}}


def _root_rows(roots, *, frequency_first: bool) -> tuple[list, bool]:
    rows, any_mixed = [], False
    for index, root in enumerate(roots, 1):
        mark = "*" if root.mixed else ""
        any_mixed |= root.mixed
        state = "unstable" if root.real > UNSTABLE_TOLERANCE else ""
        real, imag = _fixed(root.real, 6), _fixed(root.imag, 6)
        damping = _fixed(root.damping_ratio, 6)
        name = (root.name or root.label) + mark
        shares = _share_column(root)
        if frequency_first:
            rows.append([str(index), name, imag, real, damping, shares, state])
        else:
            rows.append([str(index), name, real, imag, damping, shares, state])
    return rows, any_mixed


def _share_column(root) -> str:
    """The root's kinetic-energy shares, lag/flap/torsion in per cent, as one column."""
    return "/".join(f"{100 * root.fractions.get(d, 0.0):.0f}" for d in ("lag", "flap", "torsion"))


def _root_tables(titles, root_lists, *, frequency_first: bool) -> None:
    """One aligned table of roots per pitch, under its title, and the note on mixed roots."""
    values = (["frequency [/rev]", "real [/rev]"] if frequency_first
              else ["real [/rev]", "frequency [/rev]"])
    tables = [_root_rows(roots, frequency_first=frequency_first) for roots in root_lists]
    _titled_tables(titles, [rows for rows, _ in tables],
                   ["#", "name", *values, "damping_ratio", "fractions lag/flap/torsion [%]", ""],
                   "rlrrrrl", any(mixed for _, mixed in tables))


def _titled_tables(titles, tables, headers, align: str, any_mixed: bool) -> None:
    """Each table of rows under its title (a pitch), aligned, then the note on mixed roots
    if any root is mixed."""
    for title, rows in zip(titles, tables):
        _out()
        _out(title)
        for line in _table(headers, rows, align, indent="  "):
            _out(line)
    if any_mixed:
        _out()
        _out(_mixed_note())


def _mixed_note() -> str:
    return (f"* mixed: no direction holds {MIXED_THRESHOLD:.0%} of the root's kinetic energy"
            " (each root is named by the in-vacuo mode it continues from; its energy shares"
            " are beside it)")


def _root_text(root) -> str:
    name = root.name or root.label
    return f"{name} at {root.frequency:.4g}/rev"


def _shares(root) -> str:
    return ", ".join(f"{d} {100 * root.fractions[d]:.0f} %" for d in ("lag", "flap", "torsion")
                     if root.fractions.get(d, 0.0) >= 0.005)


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

    Use --vacuum for the frequencies without aerodynamics. A case at rest (rpm = 0)
    gives its natural frequencies in Hz and rad/s.
    """
    with _reported_errors():
        thetas, is_range = parse_theta(theta) if theta is not None else ([0.0], False)
        resolved = _case(case, settings, model, vacuum, at_rest=True)
        multiple = is_range or len(thetas) > 1
        if resolved.at_rest:
            if mode_shape is not None or plot_shape is not None:
                raise ParameterError("--mode-shape and --plot-shape draw a root of the "
                                     "turning blade; this case is at rest (rpm = 0)")
            _frequencies_at_rest(resolved, thetas, multiple, json_output)
            return
        thetas, results, stopped, outside = _stabilities(resolved, thetas, mode_shape,
                                                         plot_shape, json_output)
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


def _frequencies_at_rest(case: Case, thetas, multiple: bool, json_output: bool) -> None:
    """The natural frequencies of a case at rest, in Hz and rad/s (no per-rev output)."""
    results = [frequencies_at_rest(case, t) for t in thetas]
    if json_output:
        records = [[root.to_dict() for root in result.roots] for result in results]
        if multiple:
            _print_json({"at_rest": True, "theta": list(thetas), "roots": records}, case)
        else:
            _print_json({"at_rest": True, "theta": thetas[0], "roots": records[0]}, case)
        return
    _out(_header(case))
    tables = [[[str(index), root.name + ("*" if root.mixed else ""),
                _fixed(root.frequency_hz, 6), _fixed(root.angular_frequency, 5),
                _share_column(root)] for index, root in enumerate(result.roots, 1)]
              for result in results]
    _titled_tables([f"{_theta_deg(t)}, at rest (rpm 0), in vacuo" for t in thetas], tables,
                   ["#", "name", "frequency [Hz]", "frequency [rad/s]",
                    "fractions lag/flap/torsion [%]"], "rlrrr",
                   any(root.mixed for result in results for root in result.roots))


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
        thetas, results, stopped, outside = _stabilities(resolved, thetas, mode_shape,
                                                         plot_shape, json_output)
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
        result = critical_pitch(resolved, start, stop, **filters)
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
