"""Command-line commands of the time response and the seed-study report (``simulate``,
``report``); registered on :data:`hingeless.interfaces.cli.app`.

``hingeless simulate`` integrates the nonlinear equations from the equilibrium at one
``--theta`` plus the ``--disturb NAME=VALUE`` disturbances, for ``--duration`` revolutions;
``--json`` prints ``{"time", "tip_flap", "tip_lag", "tip_twist", "equilibrium": {"tip_flap",
"tip_lag", "tip_twist", "induced_inflow"}, "success", "message", "outside_validity",
"model"}``, with ``--set inflow_dynamics=quasi-static|dynamic`` also ``"induced_inflow"``
(λ(ψ) [ΩR]) and ``"inflow_dynamics"``; ``--output FILE.nc|FILE.csv`` and ``--plot FILE.png|.svg|.pdf``
write the response. A response that reaches the amplitude bound is a result (growth), not
an error; a failed integration prints what it computed and exits with status 1.

``hingeless report`` writes the seed study (figures, ``report.md``, ``numbers.json``) into
``--output DIR``, with progress on stderr.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from hingeless.interfaces.cli_options import (
    CaseOption,
    DEFAULT_CASE,
    JsonOption,
    ModelOption,
    parse_theta,
    SetOption,
    VacuumOption,
    _case,
)
from hingeless.interfaces.cli_output import (
    EXIT_INTERRUPT,
    StderrLine,
    _distinct,
    _err,
    _fixed,
    _g,
    _header,
    _out,
    _print_json,
    _reported_errors,
    _table,
    _theta_deg,
    _validity,
)
from hingeless.errors import ParameterError
from hingeless.model.parameters import AERODYNAMIC_MODELS
from hingeless.validation import (PLOT_SUFFIXES, check_output_directory, check_output_file,
                                  check_plot_file, check_suffix)

__all__ = ["parse_disturbances"]

EXIT_FAILED = 1
"""Exit status of ``simulate`` when the integration failed (its output is still printed)."""

OUTPUT_SUFFIXES = (".nc", ".csv")


def _allowed_names(equations) -> str:
    from hingeless.analyses.response import disturbance_names

    names = disturbance_names(equations)
    tips = [n for n in names if n.startswith("tip_")]
    coordinates = list(equations.coordinate_names)
    modal = f"{coordinates[0]}..{coordinates[-1]}" if len(coordinates) > 2 \
        else ", ".join(coordinates)
    text = ", ".join(tips) + f", or a modal amplitude {modal} (each with or without _velocity)"
    if "inflow" in names:
        text += ", or inflow [ΩR] (the inflow state)"
    return text


def parse_disturbances(items, equations) -> dict:
    """``NAME=VALUE`` strings of ``--disturb`` as a dict; a name given twice is an error.

    Raises
    ------
    ParameterError
        One line naming ``--disturb``, the bad item and the allowed names.
    """
    from hingeless.analyses.response import disturbance_names

    allowed = set(disturbance_names(equations))
    out: dict = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ParameterError(
                f"--disturb must be NAME=VALUE, got {item!r}; NAME is "
                f"{_allowed_names(equations)}")
        if name == "inflow" and name not in allowed:
            raise ParameterError(
                "--disturb inflow: the inflow is a state only with inflow_dynamics=dynamic "
                f"(this case has {equations.options.inflow_dynamics}); allowed: "
                f"{_allowed_names(equations)}")
        if name not in allowed:
            raise ParameterError(
                f"--disturb: unknown name {name!r} in {item!r}; allowed: "
                f"{_allowed_names(equations)}")
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise ParameterError(
                f"--disturb {name}: VALUE must be a finite number, got {text.strip()!r} "
                f"(tip deflections in R, tip twist in rad, velocities per unit ψ)")
        if name in out:
            raise ParameterError(
                f"--disturb {name} is given twice ({_g(out[name])} and {_g(value)}); give"
                " each name once")
        out[name] = value
    return out


def _interactive() -> bool:
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


class _RevolutionProgress(StderrLine):
    """``progress(done, total)`` of a simulation [rev], drawn as one line on stderr."""

    def __init__(self, enabled: bool, interval: float = 0.5):
        self.enabled = enabled
        self.interval = interval
        self.start = time.monotonic()
        self.last = -math.inf
        self.drawn = False

    def __call__(self, done: float, total: float) -> None:
        now = time.monotonic()
        if not self.enabled or (now - self.last < self.interval and done < total):
            return
        self.last = now
        elapsed = now - self.start
        left = elapsed * (total - done) / done if done > 0 else math.nan
        eta = f"{left:.0f} s left" if math.isfinite(left) else "--"
        self._draw(f"hingeless: integrating {done:.2f}/{_g(total)} rev  {elapsed:.0f} s  {eta}",
                   60)


#: The options of ``simulate`` named in the messages of
#: :func:`hingeless.analyses.response.check_run`, by its arguments.
RUN_OPTIONS = {"duration": "--duration", "samples_per_revolution": "--samples",
               "amplitude_bound": "--bound", "rtol": "--rtol"}


def _one_theta(theta: str | None) -> float:
    if theta is None:
        return 0.0
    values, is_range = parse_theta(theta)
    if is_range or len(values) != 1:
        raise ParameterError(f"--theta for simulate must be one VALUE [rad], got {theta!r}")
    return values[0]


def simulate(
    case: CaseOption = DEFAULT_CASE,
    settings: SetOption = None,
    model: ModelOption = None,
    theta: Annotated[str | None, typer.Option(
        "--theta", metavar="VALUE",
        help="Collective pitch [rad] of the equilibrium disturbed. Default 0.")] = None,
    vacuum: VacuumOption = False,
    disturb: Annotated[list[str] | None, typer.Option(
        "--disturb", metavar="NAME=VALUE",
        help="Initial disturbance (repeatable): tip_lag, tip_flap [R], tip_twist [rad] "
             "(first-mode shape of that direction), their *_velocity forms [per unit ψ], or "
             "a modal amplitude V1, W2, PHI1, ..., or (with inflow_dynamics=dynamic) inflow "
             "[ΩR]. Default tip_lag=0.001.")] = None,
    duration: Annotated[float, typer.Option(
        "--duration", metavar="REVS", help="Length of the run [revolutions].")] = 10.0,
    samples: Annotated[int, typer.Option(
        "--samples", metavar="N", help="Output samples per revolution (20 to 3600).")] = 36,
    linearized: Annotated[bool, typer.Option(
        "--linearized", help="Response of the equations linearized about the equilibrium "
                             "(for comparison).")] = False,
    bound: Annotated[float, typer.Option(
        "--bound", metavar="AMPLITUDE",
        help="Stop when a tip deviation |Δw|, |Δv| [R] or |Δφ| [rad] reaches this.")] = 0.1,
    rtol: Annotated[float, typer.Option(
        "--rtol", metavar="R",
        help="Relative tolerance of the integrator, from 100 x the machine epsilon "
             "(2.3e-14) to below 1.")] = 1e-6,
    output: Annotated[list[str] | None, typer.Option(
        "--output", metavar="FILE.nc|FILE.csv",
        help="Write the response: NetCDF (xarray, h5netcdf) or CSV (repeatable).")] = None,
    plot: Annotated[str | None, typer.Option(
        "--plot", metavar="FILE.png|.svg|.pdf", help="Plot the tip histories.")] = None,
    json_output: JsonOption = False,
) -> None:
    """Nonlinear time response from the equilibrium plus an initial disturbance.

    Integrates the full nonlinear modal equations (the residual of the equilibrium) with an
    implicit integrator; the inflow held at its equilibrium value, or responding with
    --set inflow_dynamics=quasi-static|dynamic. Time is ψ = Ωt in rad; tip w
    up, v toward the leading edge [R], φ nose up [rad]. A response that grows to --bound
    stops there and is reported as growth.
    """
    from hingeless.analyses.analysis import build_equations, equilibria
    from hingeless.analyses.response import (DEFAULT_DISTURBANCE, SimulationInterrupted,
                                              check_run, simulate_equations)

    failed = interrupted = False
    with _reported_errors():
        theta_value = _one_theta(theta)
        check_run(duration, samples, bound, rtol=rtol, names=RUN_OPTIONS)
        # Every output path is checked before anything is computed, as typed ("r.nc/" is
        # refused), then its suffix (a folder is named as such, as check_plot_file does),
        # then taken as a Path.
        outputs = [(check_output_file(p, "--output"), check_suffix(p, OUTPUT_SUFFIXES,
                                                                   "--output"))
                   for p in (output or [])]
        if plot is not None:
            plot = check_plot_file(plot)
        _distinct([(p, "--output") for p in (output or [])]
                  + ([(plot, "--plot")] if plot is not None else []))
        try:
            resolved = _case(case, settings, model, vacuum)
            equations = build_equations(resolved)
            disturbance = (parse_disturbances(disturb, equations) if disturb
                           else dict(DEFAULT_DISTURBANCE))
            state = equilibria(equations, [theta_value])[0]
            _validity([theta_value], [state])
            bar = _RevolutionProgress(_interactive() and not json_output)
            try:
                response = simulate_equations(
                    equations, state, disturbance, duration=duration,
                    samples_per_revolution=samples, linearized=linearized, rtol=rtol,
                    amplitude_bound=bound, case=resolved, progress=bar)
            except SimulationInterrupted as stop:  # keep what was computed
                response, interrupted = stop.response, True
            finally:
                bar.close()
        except KeyboardInterrupt:
            _err("hingeless: interrupted before the integration started; nothing written")
            raise
        for path, suffix in outputs:
            if suffix == ".nc":
                response.to_netcdf(path)
            else:
                response.to_csv(path)
        if plot is not None:
            from hingeless.plots import plot_time_history

            lines = plot_time_history(response)
            lines[0].figure.suptitle(f"{resolved.name}, θ = {_g(theta_value)} rad", fontsize=9)
            lines[0].figure.savefig(plot, dpi=120)
        failed = not response.success
        if json_output:
            _print_json(response.to_dict(), resolved)
        else:
            _print_response(resolved, response, outputs, plot)
        if interrupted:
            kept = [str(path) for path, _ in outputs] + ([str(plot)] if plot else [])
            _err(f"hingeless: interrupted at psi = {response.end:.6g} rad "
                 f"({response.end / (2 * math.pi):.4g} of {_g(duration)} rev): kept the "
                 f"{response.time.size} samples computed until then"
                 + (f" (wrote {', '.join(kept)})" if kept else ""))
    if interrupted:
        raise typer.Exit(EXIT_INTERRUPT)
    if failed:
        raise typer.Exit(EXIT_FAILED)


def _print_response(case, response, outputs, plot) -> None:
    eq = response.equilibrium
    _out(_header(case))
    _out()
    _out(f"{_theta_deg(eq.theta)}: equilibrium tip w = {eq.tip_flap:.6e}, "
         f"v = {eq.tip_lag:.6e} [R], φ = {eq.tip_twist:.6e} [rad]; inflow "
         f"{_fixed(eq.inflow, 6)} "
         + ("(held fixed)" if response.inflow_history is None
            else f"({response.inflow_dynamics})"))
    _out("disturbance: " + ", ".join(f"{k}={_g(v)}" for k, v in response.disturbance.items())
         + ("   (linearized equations)" if response.linearized else ""))
    _out()
    deviation = response.tip_deviation()
    keys = ("w", "v", "phi")
    if response.inflow_history is not None:
        deviation["inflow"] = response.inflow_history - eq.inflow
        keys = keys + ("inflow",)
    revolutions = response.revolutions
    rows = []
    edges = np.arange(0.0, math.ceil(revolutions[-1] - 1e-9) + 1.0)
    for start, stop in zip(edges[:-1], edges[1:]):
        pick = (revolutions >= start - 1e-9) & (revolutions <= stop + 1e-9)
        if not pick.any():
            continue
        rows.append([f"{_g(start)}-{_g(min(stop, revolutions[-1]))}"] + [
            f"{np.max(np.abs(deviation[k][pick])):.3e}" for k in keys])
    heads, align = ["revolutions", "|Δw| [R]", "|Δv| [R]", "|Δφ| [rad]"], "lrrr"
    if "inflow" in keys:
        heads, align = heads + ["|Δλ| [ΩR]"], align + "r"
    _out("largest deviation from the equilibrium in each revolution:")
    for line in _table(heads, rows, align, indent="  "):
        _out(line)
    _out()
    _out(response.message + ("" if response.success or response.interrupted
                             else " (FAILED)"))
    for path, _ in outputs:
        _out(f"wrote {path}")
    if plot is not None:
        _out(f"wrote {plot}")


def _file_times(folder: Path) -> dict:
    """{path: modification time [ns]} of the files in a folder (empty if it does not exist)."""
    if not folder.is_dir():
        return {}
    return {p: p.stat().st_mtime_ns for p in folder.rglob("*") if p.is_file()}


def report(
    output: Annotated[str, typer.Option(
        "--output", metavar="DIR", help="Folder to write (created).")] = "report",
    quick: Annotated[bool, typer.Option(
        "--quick", help="Small version for CI: N = 3, coarse grids, short responses "
                        "(numbers not converged).")] = False,
    aero: Annotated[list[str] | None, typer.Option(
        "--aero", metavar="MODEL",
        help="Aerodynamic model to include: greenberg, quasi-steady or steady (repeatable; "
             "default greenberg and quasi-steady).")] = None,
    formats: Annotated[str, typer.Option(
        "--format", metavar="EXT[,EXT]", help="Figure formats: png, svg, pdf.")] = "png,svg",
    workers: Annotated[int | None, typer.Option(
        "--workers", metavar="N", help="Worker processes; 1: in this process (default: one "
                                       "per CPU, at most 4).")
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress on stderr.")] = False,
    overwrite: Annotated[bool, typer.Option(
        "--overwrite", help="Write into an existing, non-empty --output folder (its report "
                            "files are replaced).")] = False,
) -> None:
    """The seed note's study as one report: figures, report.md and numbers.json.

    Fig. 2 (steady deflections), Figs. 3 and 4 (time responses and root loci), the
    verification against the seed's θ_crit = 0.195 rad and the six conclusions as measured
    statements, for Greenberg and quasi-steady aerodynamics. Progress goes to stderr.
    """
    from hingeless.studies.execution import check_workers
    from hingeless.studies.seed_report import build_report

    with _reported_errors():
        extensions = tuple(e.strip().lower().lstrip(".") for e in formats.split(",")
                           if e.strip())
        figures = tuple(suffix.lstrip(".") for suffix in PLOT_SUFFIXES)
        if not extensions:
            raise ParameterError("--format must list at least one of png, svg, pdf")
        for extension in extensions:  # named as typed (the library's names are its own)
            if extension not in figures:
                raise ParameterError(f"--format must list {', '.join(figures)} (comma-"
                                     f"separated), got {extension!r}")
        for model in aero or ():
            if model not in AERODYNAMIC_MODELS:
                raise ParameterError(f"--aero must be one of "
                                     f"{', '.join(AERODYNAMIC_MODELS)}, got {model!r}")
        check_workers(workers, "--workers")
        # The text as typed: "" is no folder (Path("") would be the current one).
        output = check_output_directory(output, "--output", overwrite=overwrite)
        started = time.perf_counter()
        before = _file_times(output)

        def progress(done, total, message):
            if not quiet:
                _err(f"hingeless: report [{time.perf_counter() - started:5.1f} s] "
                     f"{done}/{total} {message}")

        try:
            result = build_report(output, quick=quick, aero=aero or None, formats=extensions,
                                  workers=workers, progress=progress)
        except KeyboardInterrupt:
            written = [path for path, stamp in _file_times(output).items()
                       if before.get(path) != stamp]
            figures = [p for p in written if p.name not in ("report.md", "numbers.json")]
            _err(f"hingeless: report interrupted after {time.perf_counter() - started:.1f} s: "
                 + (f"wrote {len(figures)} figure files into {output} "
                    f"({', '.join(sorted(p.name for p in figures))}); " if figures else
                    f"no figure written into {output}; ")
                 + "report.md and numbers.json not written")
            raise
        used = getattr(result, "numbers", {}).get("workers")
        if workers is not None and used is not None and used < workers:
            _err(f"hingeless: --workers {workers} capped at {used}: the report has only "
                 f"{used} computing tasks")
        _out(f"wrote {result.markdown} ({len(result.figures)} figure files, "
             f"{result.elapsed:.1f} s)")
