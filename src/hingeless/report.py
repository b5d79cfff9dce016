"""The seed note's study as one reproducible report: figures and a Markdown file of numbers.

:func:`build_report` computes, for each aerodynamic model asked for,

* Fig. 2: the steady tip deflections and inflow against θ (``seed-fig2``);
* Figs. 3 and 4: the nonlinear time response to a tip disturbance (``seed-fig2`` at
  θ = 0.21, ``seed-fig4`` at θ = 0.2), the root loci that explain it, and the decay rate
  and frequency fitted from the simulated lag history beside the eigenvalue;
* the verification: θ_crit of ``seed-eq15`` beside the seed's 0.195 rad;
* each of the seed's six conclusions as a measured statement, with a figure and a verdict
  computed from the numbers (agrees, partly, disagrees) and the reason when it disagrees;
* where Greenberg's and the quasi-steady model differ.

and writes ``report.md``, ``numbers.json`` (every number in the report) and the figures
(PNG and SVG) into one folder. Every number is computed when the report is built; nothing is
copied from elsewhere. The computations are independent tasks run on a process pool (the
workers return results; only the caller draws and writes). The module never prints:
progress goes to an optional ``progress(done, total, message)`` callback.

``quick=True`` runs the same report with N = 3 modes, coarse grids and short simulations
(for CI; its numbers are not converged and the report says so).
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import datetime
import json
import math
import multiprocessing
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from .errors import ParameterError
from .parameters import AERODYNAMIC_MODELS

__all__ = ["SEED_THETA_CRIT", "Report", "ReportSettings", "build_report"]

SEED_THETA_CRIT = 0.195
"""The seed note's flutter pitch for its Eq. 15 blade (its §VII) [rad]."""

FIG3 = ("seed-fig2", 0.21)
FIG4 = ("seed-fig4", 0.2)
LOW_FREQUENCY = 4.0  # branches drawn and compared: frequency at θ = 0 at most this [/rev]
SOFT_INPLANE = 0.024  # Λ2 of the seed's soft in-plane blade (Table 2)
AERO_NAMES = {"greenberg": "Greenberg", "quasi-steady": "quasi-steady"}
AERO_STYLE = {"greenberg": {"linestyle": "-"}, "quasi-steady": {"linestyle": "--"}}


# --------------------------------------------------------------------------- settings


@dataclass(frozen=True)
class ReportSettings:
    """What the report computes; :meth:`full` and :meth:`quick` are the two presets.

    Attributes
    ----------
    quick : bool
        The CI preset (numbers not converged).
    modes : int
        Galerkin modes N of every analysis except the convergence study [-].
    theta_step, theta_stop : float
        Pitch grid of the sweeps, 0 to ``theta_stop`` [rad].
    duration : float
        Length of the time responses [revolutions].
    rtol : float
        Relative tolerance of the time integration [-].
    disturbance : dict
        Initial disturbance of the time responses (see :mod:`hingeless.response`).
    convergence_modes : tuple of int
        N of the convergence study.
    kappas : tuple of float
        Torsional stiffnesses κ of the torsional-flexibility study (plus rigid torsion).
    precones : tuple of float
        Precone angles of the precone study [rad].
    drags : tuple of float
        Profile drag coefficients of the drag study [-].
    search : tuple of float
        Pitch range of the critical-pitch searches [rad].
    aero : tuple of str
        Aerodynamic models, each drawn and tabulated.
    formats : tuple of str
        Figure file formats.
    """

    quick: bool = False
    modes: int = 6
    theta_step: float = 0.01
    theta_stop: float = 0.5
    duration: float = 8.0
    rtol: float = 3e-5
    disturbance: dict = field(default_factory=lambda: {"tip_lag": 1e-3})
    convergence_modes: tuple = tuple(range(1, 11))
    kappas: tuple = (0.001, 0.0018, 0.0058)
    precones: tuple = (0.0, 0.025, 0.05, 0.075, 0.1)
    drags: tuple = (0.0, 0.005, 0.01, 0.02)
    search: tuple = (0.0, 0.6)
    aero: tuple = AERODYNAMIC_MODELS
    formats: tuple = ("png", "svg")

    @classmethod
    def full(cls, **changes) -> "ReportSettings":
        """The full study (about a minute on two cores)."""
        return cls(**changes)

    @classmethod
    def quick_preset(cls, **changes) -> "ReportSettings":
        """The CI study: N = 3, coarse grids, three-revolution responses."""
        values = dict(quick=True, modes=3, theta_step=0.05, duration=3.0, rtol=1e-4,
                      convergence_modes=(1, 2, 3, 4), kappas=(0.001, 0.0058),
                      precones=(0.0, 0.05, 0.1), drags=(0.0, 0.01, 0.02))
        values.update(changes)
        return cls(**values)

    @property
    def thetas(self) -> list:
        """The sweep grid [rad]."""
        count = int(round(self.theta_stop / self.theta_step))
        return [round(k * self.theta_step, 10) for k in range(count + 1)]


@dataclass(frozen=True)
class Report:
    """A written report.

    Attributes
    ----------
    directory : Path
        The folder written.
    markdown : Path
        ``report.md``.
    numbers_file : Path
        ``numbers.json``: every number of the report.
    figures : tuple of Path
        The figure files.
    numbers : dict
        The same numbers as a dictionary.
    elapsed : float
        Wall time of the build [s].
    settings : ReportSettings
    """

    directory: Path
    markdown: Path
    numbers_file: Path
    figures: tuple
    numbers: dict = field(repr=False)
    elapsed: float = 0.0
    settings: ReportSettings | None = field(default=None, repr=False)


# --------------------------------------------------------------------------- tasks
# Module-level functions, so that a process pool can run them; each returns results only.


def _light(stability):
    """A Stability without its matrices (what the figures and tables need, cheap to send)."""
    return dataclasses.replace(stability, mass=None, damping=None, stiffness=None,
                               modes=None, static_jacobian=None)


def _task_sweep(case: str, settings: dict, thetas: Sequence[float]):
    from .analysis import stability_sweep

    return [_light(st) for st in stability_sweep(case, list(thetas), **settings)]


def _task_equilibria(case: str, settings: dict, thetas: Sequence[float]):
    from .analysis import build_equations, equilibria

    return equilibria(build_equations(case, **settings), list(thetas))


def _task_critical(case: str, settings: dict, start: float, stop: float):
    from .analysis import critical_pitch

    result = critical_pitch(case, start, stop, **settings)
    return dataclasses.replace(result, stability=None)


def _task_simulate(case: str, settings: dict, theta: float, disturbance: dict,
                   duration: float, rtol: float):
    from .analysis import build_equations, equilibria, resolve_case
    from .response import simulate_equations
    from .stability import analyze

    resolved = resolve_case(case, **settings)
    equations = build_equations(resolved)
    state = equilibria(equations, [theta])[0]
    response = simulate_equations(equations, state, disturbance, duration=duration,
                                  rtol=rtol, case=resolved)
    return response, _light(analyze(equations, state))


def _task_torsion_frequency(case: str, settings: dict):
    from .analysis import stability

    roots = stability(case, 0.0, vacuum=True, **settings).by_frequency()
    return next((r.frequency for r in roots if r.label == "torsion"), None)


def _pool(workers: int) -> cf.Executor:
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    return cf.ProcessPoolExecutor(max_workers=workers,
                                  mp_context=multiprocessing.get_context(method))


def _run(tasks: dict, pool, progress: Callable | None, offset: int = 0,
         total: int | None = None) -> dict:
    """Run ``{key: (function, args, note)}`` on ``pool`` (None: here), the expensive first."""
    order = sorted(tasks, key=lambda k: -_COST.get(tasks[k][0], 1.0))
    total = len(order) if total is None else total
    results: dict = {}

    def report(key, done):
        if progress is not None:
            progress(offset + done, total, tasks[key][2])

    if pool is None:
        for done, key in enumerate(order, 1):
            function, args, _ = tasks[key]
            results[key] = function(*args)
            report(key, done)
        return results
    futures = {pool.submit(tasks[key][0], *tasks[key][1]): key for key in order}
    for done, future in enumerate(cf.as_completed(futures), 1):
        key = futures[future]
        results[key] = future.result()
        report(key, done)
    return results


_COST = {_task_simulate: 100.0, _task_sweep: 3.0, _task_critical: 2.0}



# --------------------------------------------------------------------------- helpers


def _f(value, digits: int = 4) -> str:
    """A number in the report, with a fixed count of significant digits; ``—`` for None."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "—"
    value = float(value)
    if abs(value) < 1e-12:  # zero to rounding
        return "0"
    magnitude = math.floor(math.log10(abs(value)))
    decimals = max(digits - 1 - magnitude, 0)
    if abs(value) < 1e-3 or abs(value) >= 1e5:
        return f"{value:.{digits - 1}e}"
    return f"{value:.{decimals}f}"


def _theta_crit_text(result) -> str:
    if result.theta_crit is None:
        return f"none up to {_f(result.search_range[1], 2)}"
    return f"{result.theta_crit:.4f}"


def _critical_record(result) -> dict:
    return {"theta_crit": result.theta_crit, "label": result.label,
            "frequency": result.frequency,
            "unstable_at_start": [{"label": r.label, "frequency": r.frequency,
                                   "real": r.real} for r in result.unstable_at_start]}


def _branches(results):
    from .plots import track_branches

    return track_branches(results, LOW_FREQUENCY)


def _first(branches, direction):
    return next((b for b in branches if b.direction == direction), None)


def _index(thetas, theta) -> int:
    return int(np.argmin(np.abs(np.asarray(thetas) - theta)))


def _relative(a, b) -> float:
    return float(abs(a - b) / abs(b)) if b else float("inf")


def _settings_text(settings: dict) -> str:
    return ", ".join(f"{k} = {v}" for k, v in settings.items()) or "as defined"


def _fit_history(response, stability):
    """Dominant oscillation of the tip-lag history beside the nearest eigenvalue."""
    from .response import fit_damped_sinusoids

    time_axis = response.time
    lag = response.tip_deviation()["v"]
    if response.reached_bound or not response.success:
        time_axis, lag = time_axis[:-1], lag[:-1]
    fit = fit_damped_sinusoids(time_axis, lag, threshold=1e-6)
    dominant = fit.dominant(0.3)
    values = np.asarray(stability.eigenvalues)
    nearest = complex(values[int(np.argmin(np.abs(values - dominant)))])
    return {
        "fitted_real": dominant.real, "fitted_frequency": dominant.imag,
        "eigen_real": nearest.real, "eigen_frequency": nearest.imag,
        "real_difference": _relative(dominant.real, nearest.real),
        "frequency_difference": _relative(dominant.imag, nearest.imag),
        "fit_residual": fit.residual,
    }


class _Figures:
    """Creates, saves and lists the figures."""

    def __init__(self, directory: Path, formats: Sequence[str]):
        self.directory = directory / "figures"
        self.directory.mkdir(parents=True, exist_ok=True)
        self.formats = tuple(formats)
        self.files: list[Path] = []

    @staticmethod
    def new(rows=1, cols=1, size=(6.4, 4.4), sharex=True):
        from matplotlib.figure import Figure

        figure = Figure(figsize=size, layout="constrained")
        axes = figure.subplots(rows, cols, sharex=sharex, squeeze=False)
        return figure, axes

    def save(self, figure, name: str, title: str | None = None) -> str:
        if title:
            figure.suptitle(title, fontsize="medium")
        for extension in self.formats:
            path = self.directory / f"{name}.{extension}"
            figure.savefig(path, dpi=110)
            self.files.append(path)
        first = self.formats[0] if self.formats else "png"
        return f"figures/{name}.{first}"


# --------------------------------------------------------------------------- the report


def build_report(directory="report", *, quick: bool = False,
                 aero: Sequence[str] | None = None, formats: Sequence[str] = ("png", "svg"),
                 workers: int | None = None, progress: Callable | None = None,
                 settings: ReportSettings | None = None) -> Report:
    """Compute the seed's study and write the report folder.

    Parameters
    ----------
    directory : path
        Output folder (created; existing files of the same names are replaced).
    quick : bool
        The CI preset (:meth:`ReportSettings.quick_preset`).
    aero : sequence of {'greenberg', 'quasi-steady'}, optional
        Aerodynamic models; default both.
    formats : sequence of str
        Figure formats, e.g. ``("png", "svg")``.
    workers : int, optional
        Worker processes; default the number of CPUs (at most 4). 1 runs in this process.
    progress : callable, optional
        Called as ``progress(done, total, message)`` after each task and figure.
    settings : ReportSettings, optional
        Overrides ``quick``, ``aero`` and ``formats``.

    Returns
    -------
    Report
    """
    started = time.perf_counter()
    if settings is None:
        models = tuple(aero) if aero else AERODYNAMIC_MODELS
        for model in models:
            if model not in AERODYNAMIC_MODELS:
                allowed = ", ".join(repr(m) for m in AERODYNAMIC_MODELS)
                raise ParameterError(f"aero must be one of {allowed}, got {model!r}")
        for extension in formats:
            if extension not in ("png", "svg", "pdf"):
                raise ParameterError(f"figure format must be one of 'png', 'svg', 'pdf', "
                                     f"got {extension!r}")
        preset = ReportSettings.quick_preset if quick else ReportSettings.full
        settings = preset(aero=tuple(dict.fromkeys(models)), formats=tuple(formats))
    if workers is None:
        workers = max(1, min(os.cpu_count() or 1, 4))
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)

    tasks = _tasks(settings)
    renders = _SECTIONS if len(settings.aero) > 1 else _SECTIONS[:-1]
    total = len(tasks) + len(renders)
    if workers > 1:
        # Import the drawing modules before the workers fork, so that each need not.
        import matplotlib.backends.backend_agg  # noqa: F401
        import matplotlib.backends.backend_svg  # noqa: F401
        import matplotlib.figure  # noqa: F401
    pool = _pool(workers) if workers > 1 else None
    try:
        results = _run(tasks, pool, progress, total=total)
        jobs = {}
        for index, (function, prefixes, note) in enumerate(renders):
            subset = {k: v for k, v in results.items() if k[:2] in prefixes or k[:1] in prefixes}
            jobs[index] = (_render, (function.__name__, settings, subset, str(directory)),
                           f"drew {note}")
        drawn = _run(jobs, pool, progress, offset=len(tasks), total=total)
    finally:
        if pool is not None:
            pool.shutdown()
    numbers: dict[str, Any] = {}
    sections, files = [], []
    for index in range(len(renders)):
        lines, part, written = drawn[index]
        sections.append(lines)
        numbers.update(part)
        files.extend(Path(f) for f in written)
    elapsed = time.perf_counter() - started
    numbers["runtime_seconds"] = elapsed
    numbers["workers"] = workers
    text = _document(settings, sections, elapsed, workers)
    markdown = directory / "report.md"
    markdown.write_text(text, encoding="utf-8")
    numbers_file = directory / "numbers.json"
    numbers_file.write_text(json.dumps(_plain(numbers), indent=2, allow_nan=False),
                            encoding="utf-8")
    return Report(directory=directory, markdown=markdown, numbers_file=numbers_file,
                  figures=tuple(files), numbers=numbers, elapsed=elapsed,
                  settings=settings)


def _plain(value):
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value


def _tasks(s: ReportSettings) -> dict:
    """Every computation of the report, keyed."""
    n = {"modes": s.modes}
    thetas = tuple(s.thetas)
    start, stop = s.search
    tasks: dict = {}
    for a in s.aero:
        name = AERO_NAMES[a]
        base = {**n, "aero": a}
        for fig, (case, theta) in (("fig3", FIG3), ("fig4", FIG4)):
            tasks[("simulate", fig, a)] = (
                _task_simulate, (case, base, theta, dict(s.disturbance), s.duration, s.rtol),
                f"time response of {case} at θ = {theta} ({name})")
            tasks[("sweep", fig, a)] = (_task_sweep, (case, base, thetas),
                                        f"θ sweep of {case} ({name})")
        for coupling in (1.0, 0.0):
            settings = {**base, "coupling": coupling}
            tasks[("sweep", "eq15", a, coupling)] = (
                _task_sweep, ("seed-eq15", settings, thetas),
                f"θ sweep of seed-eq15, R̄ = {coupling:g} ({name})")
            tasks[("critical", "eq15", a, coupling)] = (
                _task_critical, ("seed-eq15", settings, start, stop),
                f"θ_crit of seed-eq15, R̄ = {coupling:g} ({name})")
            for modes in s.convergence_modes:
                tasks[("critical", "modes", a, coupling, modes)] = (
                    _task_critical, ("seed-eq15", {**settings, "modes": modes}, start, stop),
                    f"θ_crit with N = {modes}, R̄ = {coupling:g} ({name})")
            torsions = [{"kappa": k} for k in s.kappas] + [{"torsion": "rigid"}]
            for k, torsion in enumerate(torsions):
                tasks[("critical", "kappa", a, coupling, k)] = (
                    _task_critical, ("seed-eq15", {**settings, **torsion}, start, stop),
                    f"θ_crit with {_settings_text(torsion)}, R̄ = {coupling:g} ({name})")
            for drag in s.drags:
                tasks[("critical", "drag", a, coupling, drag)] = (
                    _task_critical, ("seed-eq15", {**settings, "drag_coefficient": drag},
                                     start, stop),
                    f"θ_crit with cd0 = {drag:g}, R̄ = {coupling:g} ({name})")
        for precone in s.precones:
            tasks[("critical", "precone", a, precone)] = (
                _task_critical, ("seed-eq15", {**base, "precone": precone}, start, stop),
                f"θ_crit with β_pc = {precone:g} ({name})")
        tasks[("equilibria", "precone", a)] = (
            _task_equilibria, ("seed-eq15", base, (0.0, 0.2, 0.25)),
            f"equilibria of seed-eq15 ({name})")
        for precone in s.precones:
            tasks[("equilibria", "precone", a, precone)] = (
                _task_equilibria, ("seed-eq15", {**base, "precone": precone}, (0.0, 0.2)),
                f"equilibria with β_pc = {precone:g} ({name})")
        for lag_stiffness in (SOFT_INPLANE, 0.1):
            torsions = [{"kappa": k} for k in s.kappas] + [{"torsion": "rigid"}]
            for k, torsion in enumerate(torsions):
                tasks[("sweep", "torsion", a, lag_stiffness, k)] = (
                    _task_sweep, ("seed-eq15", {**base, "lambda_lag": lag_stiffness,
                                                **torsion}, thetas),
                    f"θ sweep with Λ2 = {lag_stiffness:g}, {_settings_text(torsion)} ({name})")
        tasks[("sweep", "noprecone", a)] = (
            _task_sweep, (FIG3[0], {**base, "precone": 0.0},
                          tuple(t for t in thetas if t <= 0.1 + 1e-12)),
            f"low-pitch sweep of {FIG3[0]} without precone ({name})")
        tasks[("sweep", "nodrag", a)] = (
            _task_sweep, ("seed-eq15", {**base, "drag_coefficient": 0.0}, (0.0,)),
            f"θ = 0 without drag ({name})")
    for k, kappa in enumerate(s.kappas):
        tasks[("frequency", k)] = (_task_torsion_frequency, ("seed-eq15", {**n, "kappa": kappa}),
                                   f"in-vacuo torsion frequency, κ = {kappa:g}")
    return tasks


# --------------------------------------------------------------------------- sections


def _render(name: str, settings: ReportSettings, results: dict, directory: str):
    """Draw and save one section's figures; return (Markdown lines, numbers, files)."""
    figures = _Figures(Path(directory), settings.formats)
    numbers: dict = {}
    lines = globals()[name](settings, results, figures, numbers)
    return lines, numbers, [str(f) for f in figures.files]


def _table(headers, rows) -> list:
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines


def _section_fig2(s, r, figures, numbers) -> list:
    from .plots import plot_equilibrium

    figure, axes = figures.new()
    table_thetas = [t for t in (0.0, 0.1, 0.2, 0.3, 0.4, 0.5) if t <= s.theta_stop + 1e-12]
    rows, record = [], {}
    for a in s.aero:
        sweep = r[("sweep", "fig3", a)]
        plot_equilibrium(sweep, ax=axes[0, 0], label=AERO_NAMES[a], **AERO_STYLE[a])
        record[a] = []
        for theta in table_thetas:
            eq = sweep[_index(s.thetas, theta)].equilibrium
            record[a].append({"theta": eq.theta, "w": eq.tip_flap, "v": eq.tip_lag,
                              "phi": eq.tip_twist, "inflow": eq.inflow})
            rows.append([AERO_NAMES[a], _f(eq.theta, 2), _f(eq.tip_flap), _f(eq.tip_lag),
                         _f(eq.tip_twist), _f(eq.inflow)])
    link = figures.save(figure, "fig2_equilibrium",
                        "Fig. 2: steady tip deflections and inflow, seed-fig2")
    numbers["fig2"] = record
    lines = [
        "## Fig. 2: steady tip deflections and inflow against θ (`seed-fig2`)",
        "",
        "Λ1 = 0.0105, Λ2 = 0.1, κ = 0.0018, β_pc = 0.05. Tip flap w (up) and lag v (toward the "
        "leading edge) in R, elastic twist φ (nose up) in rad, inflow λ (down) in ΩR; "
        "Newton equilibria by continuation in θ.",
        "",
        f"![Fig. 2]({link})",
        "",
        *_table(["aero", "θ [rad]", "tip w [R]", "tip v [R]", "tip φ [rad]", "λ [ΩR]"], rows),
        "",
    ]
    first = record[s.aero[0]]
    sweep = r[("sweep", "fig3", s.aero[0])]
    w = np.array([st.equilibrium.tip_flap for st in sweep])
    crossing = np.flatnonzero(np.diff(np.sign(w)) != 0)
    text = (f"{AERO_NAMES[s.aero[0]]}: at θ = 0 the precone alone deflects the tip by "
            f"w = {_f(first[0]['w'])} R ({'down' if first[0]['w'] < 0 else 'up'}: the "
            "centrifugal force has a component normal to the preconed blade, toward the "
            "plane of rotation).")
    if crossing.size:
        k = int(crossing[0])
        theta0 = s.thetas[k] - w[k] * (s.thetas[k + 1] - s.thetas[k]) / (w[k + 1] - w[k])
        text += (f" The lift raises it back through the preconed line (w = 0) near "
                 f"θ = {_f(theta0, 3)} rad.")
    last = first[-1]
    text += (f" At θ = {_f(last['theta'], 2)} rad: w = {_f(last['w'])} R, v = "
             f"{_f(last['v'])} R ({'aft' if last['v'] < 0 else 'forward'}, the induced and "
             f"profile drag), φ = {_f(last['phi'])} rad "
             f"({'nose down' if last['phi'] < 0 else 'nose up'}), λ = {_f(last['inflow'])}.")
    lines += [text, ""]
    return lines


def _section_vibration(s, r, figures, numbers, key, where, title) -> list:
    from .plots import plot_root_locus, plot_time_history

    case, theta = where
    figure, axes = figures.new(3, 1, size=(6.4, 6.6))
    locus_figure, locus_axes = figures.new(size=(6.4, 4.8))
    rows, record = [], {}
    lines = [f"## {title}: vibration of `{case}` at θ = {theta} rad", ""]
    for a in s.aero:
        response, stability = r[("simulate", key, a)]
        plot_time_history(response, axes=list(axes[:, 0]), label=AERO_NAMES[a],
                          **AERO_STYLE[a])
        lines_drawn = plot_root_locus(r[("sweep", key, a)], ax=locus_axes[0, 0],
                                      label=AERO_NAMES[a], **AERO_STYLE[a])
        fit = _fit_history(response, stability)
        low = [v for v in stability.eigenvalues if 0 < v.imag <= LOW_FREQUENCY]
        locus_axes[0, 0].plot([v.real for v in low], [v.imag for v in low], "kx",
                              markersize=6, label=f"roots at θ = {theta}"
                              if a == s.aero[0] else None)
        locus_axes[0, 0].plot([fit["fitted_real"]], [fit["fitted_frequency"]], "*",
                              color="crimson", markersize=9, fillstyle="none",
                              label="fitted from the simulated lag history"
                              if a == s.aero[0] else None)
        deviation = response.tip_deviation()
        least = stability.least_stable
        record[a] = {
            **fit, "success": response.success, "message": response.message,
            "steps": response.steps, "end_revolutions": response.end / (2 * math.pi),
            "max_deviation": {k: float(np.max(np.abs(v))) for k, v in deviation.items()},
            "final_deviation": {k: float(np.max(np.abs(v[-int(len(v) / s.duration):])))
                                for k, v in deviation.items()},
            "least_stable": {"real": least.real, "frequency": least.frequency,
                             "label": least.label},
            "stable": stability.stable,
        }
        rows.append([AERO_NAMES[a], _f(fit["fitted_real"]), _f(fit["eigen_real"]),
                     f"{100 * fit['real_difference']:.2g} %", _f(fit["fitted_frequency"]),
                     _f(fit["eigen_frequency"]), f"{100 * fit['frequency_difference']:.2g} %"])
        del lines_drawn
    locus_axes[0, 0].legend(fontsize="x-small")
    locus_axes[0, 0].set_title("")
    history_link = figures.save(figure, f"{key}_time_history",
                                f"{title}: tip response of {case} at θ = {theta} rad "
                                f"to {_disturbance_text(s.disturbance)}")
    locus_link = figures.save(locus_figure, f"{key}_root_locus",
                              f"{title}: root loci of {case}, θ = 0 (○) to {s.theta_stop} rad "
                              "(△)")
    numbers[key] = record
    first = record[s.aero[0]]
    lines += [
        f"Released from the Newton equilibrium with {_disturbance_text(s.disturbance)}; the "
        f"full nonlinear equations integrated for {_f(s.duration, 3)} revolutions (Radau, "
        f"rtol = {s.rtol:g}, inflow held at its equilibrium value).",
        "",
        f"![{title} time history]({history_link})",
        "",
        f"![{title} root locus]({locus_link})",
        "",
        "The dominant oscillation of the tip-lag history, fitted by the matrix-pencil "
        "method (σ real part, ω frequency, per rev), beside the nearest eigenvalue of the "
        "linearization:",
        "",
        *_table(["aero", "fitted σ", "eigenvalue σ", "difference", "fitted ω", "eigenvalue ω",
                 "difference"], rows),
        "",
        f"The lag history is dominated by the root at ω = {_f(first['eigen_frequency'])}/rev, "
        f"σ = {_f(first['eigen_real'])}/rev ({AERO_NAMES[s.aero[0]]}); its tip-lag deviation "
        f"falls from {_f(first['max_deviation']['v'])} R to "
        f"{_f(first['final_deviation']['v'])} R in the last revolution. The least stable "
        f"root at this pitch is {first['least_stable']['label']} at "
        f"{_f(first['least_stable']['frequency'])}/rev with σ = "
        f"{_f(first['least_stable']['real'])}/rev: the blade is "
        f"{'stable' if first['stable'] else 'unstable'} here.",
        "",
    ]
    return lines


def _section_vibration_fig3(s, r, figures, numbers) -> list:
    return _section_vibration(s, r, figures, numbers, "fig3", FIG3, "Fig. 3")


def _section_vibration_fig4(s, r, figures, numbers) -> list:
    return _section_vibration(s, r, figures, numbers, "fig4", FIG4, "Fig. 4")


def _disturbance_text(disturbance: dict) -> str:
    return ", ".join(f"{k} = {v:g}" for k, v in disturbance.items())


def _section_verification(s, r, figures, numbers) -> list:
    rows, record = [], {}
    for a in s.aero:
        for coupling in (1.0, 0.0):
            result = r[("critical", "eq15", a, coupling)]
            record[f"{a}, R={coupling:g}"] = _critical_record(result)
            difference = ("—" if result.theta_crit is None else
                          f"{100 * (result.theta_crit - SEED_THETA_CRIT) / SEED_THETA_CRIT:+.1f} %")
            rows.append([AERO_NAMES[a], f"{coupling:g}", _theta_crit_text(result),
                         result.label or "—", _f(result.frequency), difference,
                         len(result.unstable_at_start)])
    numbers["verification"] = record
    lines = [
        "## Verification: θ_crit of `seed-eq15` beside the seed's 0.195 rad",
        "",
        "Λ1 = 0.0105, Λ2 = 0.1, κ = 0.001, β_pc = 0 (the seed's Eq. 15), searched in "
        f"θ = {s.search[0]:g} to {s.search[1]:g} rad. The seed reports flutter at "
        f"{SEED_THETA_CRIT} rad with Greenberg's aerodynamics and R̄ = 1.",
        "",
        *_table(["aero", "R̄", "θ_crit [rad]", "unstable mode", "frequency [/rev]",
                 "vs 0.195", "roots unstable at θ = 0"], rows),
        "",
    ]
    greenberg = record.get("greenberg, R=1")
    quasi = record.get("quasi-steady, R=1")
    statements = []
    if greenberg is not None:
        if greenberg["theta_crit"] is None:
            statements.append(
                "**Disagrees.** With Greenberg's aerodynamics and R̄ = 1, the seed's stated "
                f"model, our blade has no instability up to {s.search[1]:g} rad.")
        else:
            statements.append(
                f"With Greenberg's aerodynamics and R̄ = 1 we find θ_crit = "
                f"{greenberg['theta_crit']:.4f} rad "
                f"({100 * _relative(greenberg['theta_crit'], SEED_THETA_CRIT):.1f} % from the "
                "seed).")
    if quasi is not None and quasi["theta_crit"] is not None and quasi["unstable_at_start"]:
        worst = max(quasi["unstable_at_start"], key=lambda x: x["real"])
        count = len(quasi["unstable_at_start"])
        statements.append(
            f"The quasi-steady model, R̄ = 1, is unstable from the start of the range "
            f"(θ_crit = {quasi['theta_crit']:g} rad): {count} weak high-frequency "
            f"root{'s are' if count > 1 else ' is'} already unstable at θ = "
            f"{quasi['theta_crit']:g} (largest σ = {_f(worst['real'])}/rev at "
            f"{_f(worst['frequency'])}/rev); the model has no aerodynamic torsion damping. "
            "Greenberg's pitch damping (the non-circulatory moment about the quarter chord) "
            "removes this; the seed's Eq. 8 moment is not Greenberg's (docs/theory.md §13, "
            "item 13), so its torsion damping is not ours. (`hingeless flutter --band` "
            "leaves such roots out, and reports them as excluded.)")
    elif quasi is not None and quasi["theta_crit"] is not None:
        statements.append(
            f"The quasi-steady model, R̄ = 1, goes unstable at {quasi['theta_crit']:.4f} rad "
            f"in a {quasi['label']}-labelled root at {_f(quasi['frequency'])}/rev: the "
            "flap–torsion instability near the torsion frequency that the seed's "
            "introduction describes. Greenberg's pitch damping (the non-circulatory moment "
            "about the quarter chord) removes it; the seed's Eq. 8 moment is not Greenberg's "
            "(docs/theory.md §13, item 13), so its torsion damping is not ours.")
    if quasi is not None and quasi["unstable_at_start"] and quasi["theta_crit"] is None:
        worst = max(quasi["unstable_at_start"], key=lambda x: x["real"])
        statements.append(
            f"The quasi-steady model also has {len(quasi['unstable_at_start'])} weak "
            f"high-frequency root{'s' if len(quasi['unstable_at_start']) > 1 else ''} "
            f"already unstable at θ = 0 (largest σ = "
            f"{_f(worst['real'])}/rev at {_f(worst['frequency'])}/rev): it has no aerodynamic "
            "torsion damping; they are not counted as θ_crit.")
    statements.append(
        "We do not tune anything to 0.195 rad; docs/validation.md §3 discusses the gap "
        "(the seed's garbled inflow factor, torsion moment and precone load, and the "
        "sensitivity of the quasi-steady number to the torsion model).")
    if s.quick:
        statements.append(f"(Quick report: N = {s.modes}; the numbers are not converged.)")
    return lines + [" ".join(statements), ""]


def _section_conclusion4(s, r, figures, numbers) -> list:
    from .plots import plot_frequency_damping

    figure, axes = figures.new(2, 1, size=(6.4, 6.4))
    rows, record = [], {}
    for a in s.aero:
        sweep = r[("sweep", "eq15", a, 1.0)]
        plot_frequency_damping(sweep, axes=list(axes[:, 0]), label=AERO_NAMES[a],
                               **AERO_STYLE[a])
        branches = _branches(sweep)
        flap, lag = _first(branches, "flap"), _first(branches, "lag")
        nodrag = _branches(r[("sweep", "nodrag", a)])
        lag_nodrag = _first(nodrag, "lag")
        low = [k for k, t in enumerate(s.thetas) if t <= 0.1 + 1e-12]
        lag_max_low = {}
        for key in ("fig3", "fig4"):
            other = _first(_branches(r[("sweep", key, a)]), "lag")
            lag_max_low[key] = float(np.max(other.real[low])) if other is not None else None
        lag_max_low["eq15"] = float(np.max(lag.real[low]))
        plain = _first(_branches(r[("sweep", "noprecone", a)]), "lag")
        lag_max_low["fig3 without precone"] = float(np.max(plain.real))
        lag_max_low["fig3 flap share at 0"] = float(
            _first(_branches(r[("sweep", "fig3", a)]), "lag").fractions[0, 1])
        flap_s, lag_s = flap.eigenvalues[0], lag.eigenvalues[0]
        flap_zeta = -flap_s.real / abs(flap_s)
        lag_zeta = -lag_s.real / abs(lag_s)
        record[a] = {
            "flap_real": flap_s.real, "flap_frequency": flap_s.imag, "flap_damping_ratio":
            flap_zeta, "lag_real": lag_s.real, "lag_frequency": lag_s.imag,
            "lag_damping_ratio": lag_zeta, "ratio": flap_zeta / lag_zeta,
            "lag_real_without_drag": lag_nodrag.eigenvalues[0].real if lag_nodrag else None,
            "lag_max_real_to_0.1": lag_max_low,
        }
        rows.append([AERO_NAMES[a], _f(flap_s.real), _f(flap_zeta), _f(lag_s.real),
                     _f(lag_zeta), _f(record[a]["lag_real_without_drag"])])
    link = figures.save(figure, "c4_frequency_damping",
                        "Frequency and real part of the branches, seed-eq15 (R̄ = 1)")
    numbers["conclusion4"] = record
    first = record[s.aero[0]]
    heavily = first["ratio"] > 10 and first["lag_real"] < 0
    by_drag = (first["lag_real_without_drag"] is not None
               and abs(first["lag_real_without_drag"]) < 0.5 * abs(first["lag_real"]))
    unstable_low = {k: v for k, v in first["lag_max_real_to_0.1"].items()
                    if k in _CASE_NAMES and v is not None and v > 0}
    verdict = ("Agrees" if heavily and by_drag and not unstable_low else
               "Partly agrees" if heavily else "Disagrees")
    text = (f"**{verdict}.** At θ = 0 ({AERO_NAMES[s.aero[0]]}) the flap mode has damping "
            f"ratio {_f(first['flap_damping_ratio'], 3)} and the lag mode "
            f"{_f(first['lag_damping_ratio'], 3)}, {_f(first['ratio'], 3)} times less. "
            f"Without profile drag the lag real part at θ = 0 is "
            f"{_f(first['lag_real_without_drag'])}/rev instead of {_f(first['lag_real'])}/rev: "
            + ("the lag damping is the drag's." if by_drag else
               "the lag damping is not mainly the drag's."))
    if unstable_low:
        cases = ", ".join(f"`{_CASE_NAMES[k]}` (largest σ = {_f(v)}/rev)"
                          for k, v in unstable_low.items())
        text += (f" But the lag mode is not always stable at low pitch: it is unstable "
                 f"somewhere in θ ≤ 0.1 rad for {cases}.")
        if "fig3" in unstable_low:
            plain = first["lag_max_real_to_0.1"]["fig3 without precone"]
            share = first["lag_max_real_to_0.1"]["fig3 flap share at 0"]
            text += (f" That blade is preconed (β_pc = 0.05): its lag branch holds "
                     f"{100 * share:.0f} % flap kinetic energy already at θ = 0, and without "
                     f"the precone its largest lag σ for θ ≤ 0.1 is {_f(plain)}/rev"
                     + (" — the precone is the cause (see conclusion 3)." if plain <= 0 else
                        "."))
    return [
        "## Conclusion 4: flap heavily, lag lightly damped at low pitch",
        "",
        "> For low-pitch angles, the flap mode is highly damped because of external forces, "
        "such as aerodynamic forces. Meanwhile, the lead-lag damping is very small, but it is "
        "always stable because of small aerodynamic drag forces associated with a lead-lag "
        "velocity. (seed)",
        "",
        f"![frequency and damping]({link})",
        "",
        *_table(["aero", "flap σ [/rev]", "flap ζ", "lag σ [/rev]", "lag ζ",
                 "lag σ without drag [/rev]"], rows),
        "",
        text,
        "",
    ]


_CASE_NAMES = {"fig3": FIG3[0], "fig4": FIG4[0], "eq15": "seed-eq15"}


def _section_conclusion5(s, r, figures, numbers) -> list:
    figure, axes = figures.new(2, 1, size=(6.4, 5.6))
    record, rows = {}, []
    marks = [t for t in (0.0, 0.1, 0.2, 0.3, 0.4) if t <= s.theta_stop + 1e-12]
    for a in s.aero:
        for coupling, color in ((1.0, "C0"), (0.0, "C3")):
            sweep = r[("sweep", "eq15", a, coupling)]
            lag = _first(_branches(sweep), "lag")
            flap_share = lag.fractions[:, 1] + lag.fractions[:, 2]
            label = f"{AERO_NAMES[a]}, R̄ = {coupling:g}"
            axes[0, 0].plot(lag.theta, flap_share, color=color, label=label, **AERO_STYLE[a])
            axes[1, 0].plot(lag.theta, lag.real, color=color, label=label, **AERO_STYLE[a])
            crit = r[("critical", "eq15", a, coupling)]
            picks = [_index(s.thetas, t) for t in marks]
            record[f"{a}, R={coupling:g}"] = {
                "theta": [s.thetas[k] for k in picks],
                "lag_branch_other_share": [float(flap_share[k]) for k in picks],
                "lag_branch_real": [float(lag.real[k]) for k in picks],
                "theta_crit": crit.theta_crit, "label": crit.label,
            }
            rows.append([label] + [f"{100 * flap_share[k]:.1f} %" for k in picks]
                        + [_theta_crit_text(crit)])
    axes[0, 0].set_ylabel("flap + torsion share of the\nlag branch's kinetic energy")
    axes[1, 0].set_ylabel("lag branch σ [/rev]")
    axes[1, 0].axhline(0.0, color="0.4", linewidth=0.8)
    axes[1, 0].set_xlabel("collective pitch θ [rad]")
    axes[0, 0].legend(fontsize="x-small")
    link = figures.save(figure, "c5_coupling", "Coupling of the lag branch with pitch, seed-eq15")
    numbers["conclusion5"] = record
    first_full = record.get(f"{s.aero[0]}, R=1")
    first_none = record.get(f"{s.aero[0]}, R=0")
    grows = all(np.diff(first_full["lag_branch_other_share"]) > 0)
    lag_unstable_full = first_full["theta_crit"] is not None and first_full["label"] == "lag"
    lag_unstable_none = first_none["theta_crit"] is not None
    verdict = "Agrees" if grows and lag_unstable_full else "Partly agrees" if grows else \
        "Disagrees"
    text = (f"**{verdict}.** The flap–lag coupling grows with pitch: the share of flap and "
            f"torsion in the lag branch's kinetic energy rises from "
            f"{100 * first_full['lag_branch_other_share'][0]:.1f} % at θ = 0 to "
            f"{100 * first_full['lag_branch_other_share'][-1]:.1f} % at θ = {marks[-1]} rad "
            f"(R̄ = 1, {AERO_NAMES[s.aero[0]]}).")
    if not lag_unstable_full:
        text += (f" With full structural coupling (R̄ = 1) that coupling *damps* the lag "
                 f"branch (σ from {_f(first_full['lag_branch_real'][0])} to "
                 f"{_f(first_full['lag_branch_real'][-1])}/rev): the lag mode borrows the "
                 "flap mode's aerodynamic damping.")
    if lag_unstable_none:
        text += (f" Without structural coupling (R̄ = 0) the coupling is aerodynamic only, "
                 f"stays small, and the lag mode goes unstable at θ = "
                 f"{first_none['theta_crit']:.4f} rad: pitch does cause the instability there.")
    return [
        "## Conclusion 5: coupling and instability grow with pitch",
        "",
        "> By increasing the blade pitch angle, the coupling between the flap and lead-lag "
        "increases; this event may cause instability. (seed)",
        "",
        f"![coupling]({link})",
        "",
        *_table(["model"] + [f"θ = {t}" for t in marks] + ["θ_crit [rad]"], rows),
        "",
        "(flap + torsion share of the kinetic energy of the branch that is the lag mode at "
        "θ = 0)",
        "",
        text,
        "",
    ]


def _section_conclusion1(s, r, figures, numbers) -> list:
    from .plots import plot_critical_pitch

    labels = [f"κ = {k:g}" for k in s.kappas] + ["rigid torsion"]
    figure, axes = figures.new(2, 2, size=(8.8, 6.0))
    record, rows = {"damping": {}, "theta_crit": {}}, []
    at = 0.3 if s.theta_stop >= 0.3 else s.theta_stop
    index = _index(s.thetas, at)
    positive = np.asarray(s.thetas) > 0
    for a in s.aero:
        for column, lag_stiffness in enumerate((SOFT_INPLANE, 0.1)):
            entry, curves = {}, {}
            for k, label in enumerate(labels):
                sweep = r[("sweep", "torsion", a, lag_stiffness, k)]
                branches = _branches(sweep)
                lag, flap = _first(branches, "lag"), _first(branches, "flap")
                style = {**AERO_STYLE[a], "color": f"C{k}"}
                tag = f"{label} ({AERO_NAMES[a]})"
                axes[0, column].plot(lag.theta, lag.real, label=tag, **style)
                axes[1, column].plot(flap.theta, flap.real, label=tag, **style)
                curves[label] = (lag.real, flap.real)
                entry[label] = {"lag_real": float(lag.real[index]),
                                "flap_real": float(flap.real[index]),
                                "lag_frequency": float(lag.frequency[0]),
                                "flap_frequency": float(flap.frequency[0])}
                rows.append([AERO_NAMES[a], f"{lag_stiffness:g}", label,
                             _f(entry[label]["lag_real"]), _f(entry[label]["flap_real"])])
            # Over the grid (θ > 0): is the most flexible blade's lag damping above, and its
            # flap damping below, the torsionally rigid blade's?
            lag_flex, flap_flex = curves[labels[0]]
            lag_rigid, flap_rigid = curves["rigid torsion"]
            entry["lag_damping_increased_fraction"] = float(
                np.mean(lag_flex[positive] < lag_rigid[positive]))
            entry["flap_damping_reduced_fraction"] = float(
                np.mean(flap_flex[positive] > flap_rigid[positive]))
            record["damping"][f"{a}, lambda_lag={lag_stiffness:g}"] = entry
            axes[0, column].set_title(f"Λ2 = {lag_stiffness:g} "
                                      f"(lag {entry[labels[0]]['lag_frequency']:.2f}/rev), "
                                      f"R̄ = 1", fontsize="small")
    for column in range(2):
        axes[0, column].set_ylabel("lag branch σ [/rev]")
        axes[1, column].set_ylabel("flap branch σ [/rev]")
        axes[1, column].set_xlabel("collective pitch θ [rad]")
    axes[0, 0].legend(fontsize="xx-small")
    link = figures.save(figure, "c1_torsion_damping",
                        "Torsional flexibility: lag and flap damping, seed-eq15")
    # θ_crit against the torsion frequency
    frequencies = [r[("frequency", k)] for k in range(len(s.kappas))]
    crit_figure, crit_axes = figures.new()
    crit_rows = []
    for a in s.aero:
        for coupling in (1.0, 0.0):
            values = {}
            for k, label in enumerate(labels):
                result = r[("critical", "kappa", a, coupling, k)]
                record["theta_crit"].setdefault(f"{a}, R={coupling:g}", {})[label] = \
                    _critical_record(result)
                if k < len(frequencies) and frequencies[k] is not None:
                    values[frequencies[k]] = result.theta_crit
            plot_critical_pitch(values, ax=crit_axes[0, 0], xlabel="first torsion frequency "
                                "in vacuo [/rev]", label=f"{AERO_NAMES[a]}, R̄ = {coupling:g}",
                                none_value=s.search[1], **AERO_STYLE[a])
            crit_rows.append([AERO_NAMES[a], f"{coupling:g}"] + [
                _theta_crit_text(r[("critical", "kappa", a, coupling, k)])
                for k in range(len(labels))])
    crit_link = figures.save(crit_figure, "c1_theta_crit_torsion",
                             "Critical pitch against the torsion frequency, seed-eq15")
    record["torsion_frequencies"] = dict(zip(labels, frequencies))
    numbers["conclusion1"] = record

    def judged(entry):
        return (entry["lag_damping_increased_fraction"] > 0.5,
                entry["flap_damping_reduced_fraction"] > 0.5)

    def described(entry, blade):
        lag_up, flap_down = judged(entry)
        flexible, rigid = entry[labels[0]], entry["rigid torsion"]
        return (f"{blade}: with κ = {s.kappas[0]:g} against rigid torsion, the lag damping is "
                f"higher at {100 * entry['lag_damping_increased_fraction']:.0f} % of the "
                f"pitch angles θ > 0 (σ = {_f(flexible['lag_real'])} against "
                f"{_f(rigid['lag_real'])}/rev at θ = {at}) and the flap damping lower at "
                f"{100 * entry['flap_damping_reduced_fraction']:.0f} % "
                f"(σ = {_f(flexible['flap_real'])} against {_f(rigid['flap_real'])}/rev)")

    soft = record["damping"][f"{s.aero[0]}, lambda_lag={SOFT_INPLANE:g}"]
    stiff = record["damping"][f"{s.aero[0]}, lambda_lag=0.1"]
    lag_up, flap_down = judged(soft)
    verdict = "Agrees" if lag_up and flap_down else "Partly agrees" if lag_up or flap_down \
        else "Disagrees"
    text = (f"**{verdict}** ({AERO_NAMES[s.aero[0]]}, R̄ = 1). "
            + described(soft, f"Soft in-plane blade (Λ2 = {SOFT_INPLANE})") + "; "
            + described(stiff, "the seed's blade (Λ2 = 0.1)") + ".")
    if lag_up:
        text += (" Torsional flexibility adds lag damping through the pitch–lag coupling "
                 "that bending–torsion coupling creates (a lag deflection twists the blade).")
    # Direction of θ_crit with torsion stiffness (flexible → rigid), per series
    trends = []
    for a in s.aero:
        for coupling in (1.0, 0.0):
            series = record["theta_crit"][f"{a}, R={coupling:g}"]
            found = [series[label]["theta_crit"] for label in labels]
            high = [s.search[1] + 1.0 if v is None else v for v in found]
            if all(v is None for v in found):
                trend = "no instability for any torsion stiffness"
            elif all(np.diff(high) >= 0):
                trend = "stiffer torsion raises θ_crit (stabilizes)"
            elif all(np.diff(high) <= 0):
                trend = "stiffer torsion lowers θ_crit (destabilizes)"
            else:
                trend = "θ_crit is not monotonic in the torsion stiffness"
            trends.append(f"{AERO_NAMES[a]}, R̄ = {coupling:g}: {trend} ("
                          + ", ".join(f"{_theta_crit_text_value(v, s)} with {label}"
                                      for v, label in zip(found, labels)) + ")")
    crit_text = ("The seed's conclusion 1 (\"for low values of rotating speed, the stability "
                 "will occur by increasing a torsion frequency\") is garbled; we read it as a "
                 "statement on how θ_crit depends on the torsion frequency. Measured: "
                 + "; ".join(trends) + ". So the direction depends on which mode goes "
                 "unstable, and no single statement about the torsion frequency holds.")
    return [
        "## Conclusion 1 and the Results: torsional flexibility",
        "",
        "> The soft in-plane lead-lag mode damping is generally increased by torsional "
        "flexibility, while the flap mode damping is reduced. (seed, Results) — For low values "
        "of rotating speed, the stability will occur by increasing a torsion frequency. "
        "However, for higher torsion, frequency will make the system stable. (seed, "
        "conclusion 1)",
        "",
        f"![torsion damping]({link})",
        "",
        *_table(["aero", "Λ2", "torsion", f"lag σ at θ = {at}", f"flap σ at θ = {at}"], rows),
        "",
        text,
        "",
        f"![θ_crit against torsion frequency]({crit_link})",
        "",
        *_table(["aero", "R̄"] + labels, crit_rows),
        "",
        "In-vacuo first torsion frequency: " + ", ".join(
            f"{label}: {_f(f)}/rev" for label, f in zip(labels, frequencies)) + ".",
        "",
        crit_text,
        "",
    ]


def _theta_crit_text_value(value, s) -> str:
    return f"none ≤ {s.search[1]:g}" if value is None else f"{value:.4f}"


def _section_conclusion2(s, r, figures, numbers) -> list:
    from .plots import plot_convergence

    figure, axes = figures.new()
    record, rows = {}, []
    statements = []
    for a in s.aero:
        for coupling in (1.0, 0.0):
            values = {m: r[("critical", "modes", a, coupling, m)].theta_crit
                      for m in s.convergence_modes}
            key = f"{a}, R={coupling:g}"
            record[key] = values
            rows.append([AERO_NAMES[a], f"{coupling:g}"] + [
                _theta_crit_text_value(values[m], s) for m in s.convergence_modes])
            if any(v is not None for v in values.values()):
                plot_convergence(values, ax=axes[0, 0], label=f"{AERO_NAMES[a]}, R̄ = "
                                 f"{coupling:g}", **AERO_STYLE[a])
            last = values[s.convergence_modes[-1]]
            if last is None:
                statements.append(f"{AERO_NAMES[a]}, R̄ = {coupling:g}: no instability for "
                                  f"any N" if all(v is None for v in values.values()) else
                                  f"{AERO_NAMES[a]}, R̄ = {coupling:g}: the instability "
                                  "depends on N")
                continue
            # θ_crit = 0 (unstable from the start of the range): the error is absolute.
            errors = {m: (None if v is None else abs(v - last) / last if last else
                          abs(v - last)) for m, v in values.items()}
            needed = next((m for m in s.convergence_modes
                           if all(errors[k] is not None and errors[k] <= 0.005
                                  for k in s.convergence_modes if k >= m)), None)
            record[key + " needed"] = needed
            record[key + " error N=1"] = errors[s.convergence_modes[0]]
            statements.append(
                f"{AERO_NAMES[a]}, R̄ = {coupling:g}: within 0.5 % of N = "
                f"{s.convergence_modes[-1]} from N = {needed}; N = 1 is off by "
                f"{_f(100 * errors[s.convergence_modes[0]], 2) if errors[s.convergence_modes[0]] is not None else '—'} %")
    axes[0, 0].axhline(SEED_THETA_CRIT, color="0.3", linewidth=0.8, linestyle=":",
                       label="seed: 0.195 rad")
    axes[0, 0].legend(fontsize="x-small")
    link = figures.save(figure, "c2_convergence", "Critical pitch against the number of modes, "
                        "seed-eq15")
    numbers["conclusion2"] = record
    needs = [v for k, v in record.items() if k.endswith("needed") and v is not None]
    six = all(n <= 6 for n in needs) if needs else False
    verdict = ("Agrees" if six else "Disagrees") if needs else "Not measurable"
    return [
        "## Conclusion 2: the number of modes",
        "",
        "> The order of accuracy is a function of the number of mode shapes … selection of "
        "six mode shapes seems to be enough, but for less mode shapes, it may obtain "
        "incorrect results. (seed)",
        "",
        f"![θ_crit against N]({link})",
        "",
        *_table(["aero", "R̄"] + [f"N = {m}" for m in s.convergence_modes], rows),
        "",
        f"**{verdict}.** " + "; ".join(statements) + ".",
        "",
    ]


def _section_conclusion3(s, r, figures, numbers) -> list:
    from .plots import plot_critical_pitch

    figure, axes = figures.new(2, 1, size=(6.4, 6.0))
    record, rows = {}, []
    for a in s.aero:
        values = {p: r[("critical", "precone", a, p)].theta_crit for p in s.precones}
        plot_critical_pitch(values, ax=axes[0, 0], xlabel="precone β_pc [rad]",
                            label=AERO_NAMES[a], none_value=s.search[1], **AERO_STYLE[a])
        tips = {p: r[("equilibria", "precone", a, p)] for p in s.precones}
        axes[1, 0].plot(s.precones, [tips[p][1].tip_flap for p in s.precones], marker="o",
                        label=f"tip w at θ = 0.2 ({AERO_NAMES[a]})", **AERO_STYLE[a])
        base = r[("equilibria", "precone", a)]
        record[a] = {
            "theta_crit": values,
            "labels": {p: r[("critical", "precone", a, p)].label for p in s.precones},
            "frequencies": {p: r[("critical", "precone", a, p)].frequency for p in s.precones},
            "tip_flap_theta_0.2": {p: tips[p][1].tip_flap for p in s.precones},
            "dw_dprecone": (tips[s.precones[-1]][1].tip_flap - tips[s.precones[0]][1].tip_flap)
            / (s.precones[-1] - s.precones[0]),
            "dw_dtheta": (base[2].tip_flap - base[1].tip_flap) / 0.05,
        }
        rows.append([AERO_NAMES[a]] + [_theta_crit_text(r[("critical", "precone", a, p)])
                                        for p in s.precones])
    axes[1, 0].set_xlabel("precone β_pc [rad]")
    axes[1, 0].set_ylabel("tip flap w [R]")
    axes[1, 0].legend(fontsize="x-small")
    link = figures.save(figure, "c3_precone", "Precone: critical pitch and tip deflection, "
                        "seed-eq15")
    numbers["conclusion3"] = record
    first = record[s.aero[0]]
    found = {p: v for p, v in first["theta_crit"].items() if v is not None}
    base_crit = first["theta_crit"][s.precones[0]]
    strongest = max(s.precones)
    lowered = (first["theta_crit"][strongest] is not None
               and (base_crit is None or first["theta_crit"][strongest] < base_crit))
    large = abs(first["dw_dprecone"]) > abs(first["dw_dtheta"])
    verdict = "Agrees" if lowered and large else "Partly agrees" if lowered or large else \
        "Disagrees"
    text = (f"**{verdict}.** ({AERO_NAMES[s.aero[0]]}, R̄ = 1) ")
    if lowered:
        reference = (f"none up to {s.search[1]:g} rad" if base_crit is None
                     else f"{base_crit:.4f} rad")
        text += (f"θ_crit falls from {reference} at β_pc = {s.precones[0]:g} to "
                 f"{first['theta_crit'][strongest]:.4f} rad at β_pc = {strongest:g} "
                 f"({first['labels'][strongest]} root at {_f(first['frequencies'][strongest])}"
                 "/rev)" + (": a few hundredths of a radian of precone do what no collective "
                            "pitch in the range does. " if base_crit is None else
                            f": {strongest:g} rad of precone lower θ_crit by "
                            f"{base_crit - first['theta_crit'][strongest]:.4f} rad. "))
    elif found:
        text += "Precone does not lower the critical pitch in the range studied. "
    text += (f"At θ = 0.2 rad the tip flap deflection changes by "
             f"{_f(first['dw_dprecone'])} R per rad of precone against "
             f"{_f(first['dw_dtheta'])} R per rad of collective: "
             + ("precone moves the tip more." if large else "collective moves the tip more."))
    return [
        "## Conclusion 3: precone against collective pitch",
        "",
        "> Increasing the Pricon angle is more effective than raising the collective pitching "
        "angle in instability appearances. Involving a small amount of the Pricon angle may "
        "cause large displacements in a rotating blade. (seed)",
        "",
        f"![precone]({link})",
        "",
        *_table(["aero"] + [f"β_pc = {p:g}" for p in s.precones], rows),
        "",
        "(θ_crit [rad] of seed-eq15 with the precone changed)",
        "",
        text,
        "",
    ]


def _section_conclusion6(s, r, figures, numbers) -> list:
    from .plots import plot_critical_pitch

    figure, axes = figures.new()
    record, rows = {}, []
    statements = []
    for a in s.aero:
        for coupling in (1.0, 0.0):
            results = {d: r[("critical", "drag", a, coupling, d)] for d in s.drags}
            values = {d: res.theta_crit for d, res in results.items()}
            key = f"{a}, R={coupling:g}"
            record[key] = {"theta_crit": values,
                           "labels": {d: res.label for d, res in results.items()}}
            rows.append([AERO_NAMES[a], f"{coupling:g}"] + [_theta_crit_text(results[d])
                                                            for d in s.drags])
            if any(v is not None for v in values.values()):
                plot_critical_pitch(values, ax=axes[0, 0], xlabel="profile drag "
                                    "coefficient cd0", label=f"{AERO_NAMES[a]}, R̄ = "
                                    f"{coupling:g}", none_value=s.search[1], **AERO_STYLE[a])
            found = [values[d] for d in s.drags]
            if any(v is not None for v in found):
                # "No instability in the range" ranks above every θ_crit found.
                high = [s.search[1] + 1.0 if v is None else v for v in found]
                rising = bool(all(np.diff(high) >= 0) and high[-1] > high[0])
                record[key]["rising"] = rising
                label = ", ".join(results[d].label or "none" for d in s.drags)
                statements.append(
                    f"{AERO_NAMES[a]}, R̄ = {coupling:g} (unstable mode: {label}): θ_crit "
                    f"{'rises' if rising else 'does not rise steadily'} from "
                    f"{_theta_crit_text_value(found[0], s)} to "
                    f"{_theta_crit_text_value(found[-1], s)} rad as cd0 goes from "
                    f"{s.drags[0]:g} to {s.drags[-1]:g}")
    link = figures.save(figure, "c6_drag", "Critical pitch against profile drag, seed-eq15")
    numbers["conclusion6"] = record
    rising = [v["rising"] for v in record.values() if "rising" in v]
    verdict = ("Agrees" if all(rising) else "Partly agrees" if any(rising) else "Disagrees") \
        if rising else "Not measurable"
    reason = ""
    if rising and not all(rising):
        reason = (" Profile drag damps lag motion (a lag force −(γ/6)(cd0/a)·2U_T·v̇, "
                  "docs/theory.md §7.4); where θ_crit does not rise, the unstable mode is not "
                  "a lag mode, or the drag's steady lag deflection changes the coupling.")
    elif rising and all(rising):
        reason = (" Profile drag adds the lag damping force −(γ/6)(cd0/a)·2U_T·v̇ "
                  "(docs/theory.md §7.4), the seed's mechanism; every instability found here "
                  "is delayed by it.")
    if any(v["theta_crit"].get(s.drags[0]) == s.search[0] for v in record.values()):
        reason += (f" A θ_crit of exactly {s.search[0]:g} means a root that is neutral at "
                   f"θ = {s.search[0]:g} without drag and unstable as soon as θ grows.")
    return [
        "## Conclusion 6: drag stabilizing",
        "",
        "> The increasing of drag forces will cause the stability of the rotating blade "
        "because of the increase in the drag forces in the damping matrices. (seed)",
        "",
        f"![drag]({link})",
        "",
        *_table(["aero", "R̄"] + [f"cd0 = {d:g}" for d in s.drags], rows),
        "",
        f"**{verdict}.** " + "; ".join(statements) + "." + reason,
        "",
    ]


def _section_models(s, r, figures, numbers) -> list:
    g, q = "greenberg", "quasi-steady"
    record = {}
    sweep_g, sweep_q = r[("sweep", "fig3", g)], r[("sweep", "fig3", q)]
    diffs = {k: max(abs(getattr(a.equilibrium, attr) - getattr(b.equilibrium, attr))
                    for a, b in zip(sweep_g, sweep_q))
             for k, attr in (("w", "tip_flap"), ("v", "tip_lag"), ("phi", "tip_twist"),
                             ("inflow", "inflow"))}
    sizes = {k: max(abs(getattr(a.equilibrium, attr)) for a in sweep_g)
             for k, attr in (("w", "tip_flap"), ("v", "tip_lag"), ("phi", "tip_twist"),
                             ("inflow", "inflow"))}
    record["max_equilibrium_difference"] = diffs
    record["largest_equilibrium_value"] = sizes
    share = {k: diffs[k] / sizes[k] for k in diffs}
    branches_g = _branches(r[("sweep", "eq15", g, 1.0)])
    branches_q = _branches(r[("sweep", "eq15", q, 1.0)])
    branch_rows = []
    at = _index(s.thetas, 0.2)
    for bg, bq in zip(branches_g, branches_q):
        branch_rows.append([bg.name, _f(bg.real[at]), _f(bq.real[at]),
                            _f(bg.frequency[at]), _f(bq.frequency[at])])
    record["branches_at_0.2"] = [{"name": bg.name, "greenberg": [bg.real[at], bg.frequency[at]],
                                  "quasi_steady": [bq.real[at], bq.frequency[at]]}
                                 for bg, bq in zip(branches_g, branches_q)]
    crit = {key: (r[("critical", "eq15", g, c)].theta_crit,
                  r[("critical", "eq15", q, c)].theta_crit) for key, c in
            (("R=1", 1.0), ("R=0", 0.0))}
    record["theta_crit"] = crit
    histories = {}
    for key in ("fig3", "fig4"):
        rg, rq = r[("simulate", key, g)][0], r[("simulate", key, q)][0]
        count = min(rg.time.size, rq.time.size)
        histories[key] = {k: float(np.max(np.abs(rg.tip()[k][:count] - rq.tip()[k][:count])))
                          for k in ("w", "v", "phi")}
    record["max_history_difference"] = histories
    numbers["models"] = record
    # The branch where the two models differ most in σ
    worst = max(record["branches_at_0.2"],
                key=lambda b: abs(b["greenberg"][0] - b["quasi_steady"][0]))
    return [
        "## Greenberg against quasi-steady: where the difference matters",
        "",
        "Every figure above draws both models (Greenberg solid, quasi-steady dashed).",
        "",
        f"* **Steady deflections** (`seed-fig2`, θ = 0 to {s.theta_stop}): the largest "
        f"differences are {_f(diffs['w'])} R in tip w, {_f(diffs['v'])} R in tip v, "
        f"{_f(diffs['phi'])} rad in tip φ and {_f(diffs['inflow'])} in λ, i.e. "
        f"{100 * share['w']:.1f} %, {100 * share['v']:.1f} %, {100 * share['phi']:.0f} % and "
        f"{100 * share['inflow']:.1f} % of their largest values. The twist differs most: "
        "Greenberg's pitching moment has a steady part, U_T times the rotation of the section "
        "about its deflected span axis (docs/theory.md §7.4), that the quasi-steady model "
        "lacks.",
        f"* **Damping at θ = {s.thetas[at]}** (`seed-eq15`, R̄ = 1), σ [/rev]:",
        "",
        *_table(["branch (at θ = 0)", "σ Greenberg", "σ quasi-steady", "ω Greenberg",
                 "ω quasi-steady"], branch_rows),
        "",
        f"  The largest difference is on the {worst['name']} branch ({_f(worst['greenberg'][0])} "
        f"against {_f(worst['quasi_steady'][0])}/rev): quasi-steady theory has no pitch "
        "damping, so branches with torsion in them lose most of their damping.",
        f"* **Critical pitch** (`seed-eq15`): R̄ = 1: "
        f"{_theta_crit_text_value(crit['R=1'][0], s)} (Greenberg) against "
        f"{_theta_crit_text_value(crit['R=1'][1], s)} (quasi-steady); R̄ = 0: "
        f"{_theta_crit_text_value(crit['R=0'][0], s)} against "
        f"{_theta_crit_text_value(crit['R=0'][1], s)} rad. This is where the model choice "
        "matters most: it decides whether the seed's blade flutters at all.",
        f"* **Time responses**: the tip histories of Figs. 3 and 4 differ by at most "
        f"{_f(histories['fig3']['phi'])} / {_f(histories['fig4']['phi'])} rad in φ and "
        f"{_f(histories['fig3']['v'])} / {_f(histories['fig4']['v'])} R in v.",
        "",
    ]


def _document(s: ReportSettings, sections: list, elapsed: float, workers: int) -> str:
    from . import __version__

    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    head = [
        "# The seed note's study, reproduced by hingeless",
        "",
        f"hingeless {__version__}, {stamp}; built in {elapsed:.1f} s with {workers} worker "
        f"process{'es' if workers > 1 else ''}"
        + (" — **quick version** (for CI): N = 3 modes, coarse grids, short time responses; "
           "its numbers are not converged." if s.quick else "."),
        "",
        f"Settings: N = {s.modes} modes, θ grid 0 to {s.theta_stop} rad in steps of "
        f"{s.theta_step}, time responses of {_f(s.duration, 3)} revolutions at rtol = "
        f"{s.rtol:g}, critical pitch searched in {s.search[0]:g}–{s.search[1]:g} rad; "
        f"aerodynamic models: {', '.join(AERO_NAMES[a] for a in s.aero)}. Conventions "
        "(docs/theory.md §1): nondimensional, lengths by R, time ψ = Ωt, frequencies and "
        "real parts σ of the eigenvalues s = σ + iω per rev, σ > 0 unstable; damping ratio "
        "ζ = −σ/|s|. Branches are named at θ = 0 by the in-vacuo mode they continue from "
        "(the roots followed from Lock number 0 to the blade's). Every number below is computed by this build (numbers.json holds "
        "them all).",
        "",
        "Verdicts: *agrees* when every measured part of the seed's statement holds, *partly "
        "agrees* when some part does, *disagrees* when none does; the reason follows each.",
        "",
    ]
    body = [line for section in sections for line in section]
    return "\n".join(head + body) + "\n"


# Each section: its function, the result keys it reads (by their first one or two parts),
# and a note for the progress callback. The comparison of the models comes last.
_SECTIONS = [
    (_section_fig2, {("sweep", "fig3")}, "Fig. 2"),
    (_section_vibration_fig3, {("simulate", "fig3"), ("sweep", "fig3")}, "Fig. 3"),
    (_section_vibration_fig4, {("simulate", "fig4"), ("sweep", "fig4")}, "Fig. 4"),
    (_section_verification, {("critical", "eq15")}, "the verification"),
    (_section_conclusion4, {("sweep", "eq15"), ("sweep", "nodrag"), ("sweep", "fig3"),
                            ("sweep", "fig4"), ("sweep", "noprecone")}, "conclusion 4"),
    (_section_conclusion5, {("sweep", "eq15"), ("critical", "eq15")}, "conclusion 5"),
    (_section_conclusion1, {("sweep", "torsion"), ("frequency",), ("critical", "kappa")},
     "conclusion 1"),
    (_section_conclusion2, {("critical", "modes")}, "conclusion 2"),
    (_section_conclusion3, {("critical", "precone"), ("equilibria", "precone")},
     "conclusion 3"),
    (_section_conclusion6, {("critical", "drag")}, "conclusion 6"),
    (_section_models, {("sweep", "fig3"), ("sweep", "eq15"), ("critical", "eq15"),
                       ("simulate",)}, "Greenberg against quasi-steady"),
]
