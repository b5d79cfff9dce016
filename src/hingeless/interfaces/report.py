"""The seed note's study as one reproducible report: figures and a Markdown file of numbers.

:func:`build_report` computes, for each aerodynamic model asked for,

* Fig. 2: the steady tip deflections and inflow against θ (``seed-fig2``);
* Figs. 3 and 4: the nonlinear time response to a tip disturbance (``seed-fig2`` at
  θ = 0.21, ``seed-fig4`` at θ = 0.2), the root loci that explain it, and the decay rate
  and frequency fitted from the simulated lag history beside the eigenvalue;
* the verification: θ_crit of ``seed-eq15`` beside the seed's 0.195 rad;
* each of the seed's six conclusions as a measured statement, with a figure and a verdict
  computed from the numbers (holds, holds partly, does not hold) and the reason;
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
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from ..errors import ParameterError
from ..validation import capped_workers
from ..model.parameters import AERODYNAMIC_MODELS

__all__ = ["SEED_THETA_CRIT", "Report", "ReportSettings", "build_report"]

SEED_THETA_CRIT = 0.195
"""The seed note's flutter pitch for its Eq. 15 blade (its §VII) [rad]."""

FIG3 = ("seed-fig2", 0.21)
FIG4 = ("seed-fig4", 0.2)
TIP_NAMES = {"w": "tip_flap", "v": "tip_lag", "phi": "tip_twist"}
"""The output names (README "Outputs") of the keys of ``tip()`` and ``tip_deviation()``."""
LOW_FREQUENCY = 4.0  # branches drawn and compared: frequency at θ = 0 at most this [/rev]
SOFT_INPLANE = 0.024  # Λ2 of the seed's soft in-plane blade (Table 2)
AERO_NAMES = {"greenberg": "Greenberg", "quasi-steady": "quasi-steady", "steady": "steady"}
AERO_STYLE = {"greenberg": {"linestyle": "-"}, "quasi-steady": {"linestyle": "--"},
              "steady": {"linestyle": ":"}}
#: Aerodynamic models the report compares by default (the steady strip theory, which lacks
#: the pitch damping, can be added with ``aero=``).
REPORT_AERO = ("greenberg", "quasi-steady")
#: The verification also runs these (the steady strip theory shows what the pitch damping does).
VERIFICATION_AERO = ("greenberg", "quasi-steady", "steady")
#: Structural-coupling settings of the verification: R̄ and the coupling model (the elastic
#: blade's default is the seed's principal-axes model, "axes"; both coincide at R̄ = 1).
VARIANTS = {
    "R=1": {"coupling": 1.0},
    "R=1 compliance": {"coupling": 1.0, "coupling_model": "compliance"},
    "R=0": {"coupling": 0.0},
    "R=0 compliance": {"coupling": 0.0, "coupling_model": "compliance"},
    "R=1 rigid torsion": {"coupling": 1.0, "torsion": "rigid"},
    "R=0 rigid torsion": {"coupling": 0.0, "torsion": "rigid"},
}
VARIANT_NAMES = {
    "R=1": "R̄ = 1 (axes = compliance)", "R=1 compliance": "R̄ = 1, compliance",
    "R=0": "R̄ = 0, axes", "R=0 compliance": "R̄ = 0, compliance",
    "R=1 rigid torsion": "R̄ = 1, rigid torsion", "R=0 rigid torsion": "R̄ = 0, rigid torsion",
}
#: Structural couplings of the torsional-flexibility study on the soft in-plane blade.
TORSION_VARIANTS = ("R=1", "R=0", "R=0 compliance")
#: Structural couplings and inflow options of the responding-inflow section (the frozen
#: θ_crit are the verification's).
INFLOW_VARIANTS = ("R=1", "R=0", "R=0 compliance")
INFLOW_OPTIONS = ("frozen", "quasi-static", "dynamic")
#: Pitches of the rigid-blade collective flap damping against its closed form [rad].
INFLOW_RIGID_THETAS = (0.0, 0.1, 0.2, 0.3)
#: The rigid blade of that closed form: steady strip theory, no precone, no drag, the lag
#: mode far above the flap mode (3/rev against 1.15/rev) so that the flap root is nearly pure
#: (docs/theory.md §8.4).
INFLOW_RIGID = {"model": "rigid", "aero": "steady", "precone": 0.0, "drag_coefficient": 0.0,
                "flap_frequency": 1.15, "lag_frequency": 3.0}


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
        Initial disturbance of the time responses (see :mod:`hingeless.analyses.response`).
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
    aero: tuple = REPORT_AERO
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


class _Sweep(list):
    """The Stability records a θ sweep reached, in order; ``stop`` (None when every θ was
    reached) describes where and why the equilibrium could not be continued."""

    stop: dict | None = None


def _fold_diagnosis(first: list, last: list, failed_theta: float) -> dict:
    """Why a continuation stopped, from its first and its last two converged points.

    A static divergence (a fold of the equilibrium: no equilibrium beyond it) when the
    smallest singular value of the static Jacobian has fallen to below half its value at the
    start and its extrapolation reaches zero by about the θ where Newton failed; near a fold
    it goes as √(θ_fold − θ), so its square is extrapolated linearly from the last two points.
    """
    record = {
        "failed_theta": float(failed_theta), "last_theta": last[-1]["theta"],
        "smin_first": first[0]["smin"], "smin_last": last[-1]["smin"],
        "tip_flap_first": first[0]["w"], "tip_flap_last": last[-1]["w"],
        "tip_twist_first": first[0]["phi"], "tip_twist_last": last[-1]["phi"],
        "null_vector_shares": last[-1]["shares"], "fold_theta": None, "divergence": False,
        "dw_dtheta_first": None, "dw_dtheta_last": None,
    }
    if len(first) < 2 or len(last) < 2:
        return record

    def slope(pair):
        return (pair[1]["w"] - pair[0]["w"]) / (pair[1]["theta"] - pair[0]["theta"])

    record["dw_dtheta_first"], record["dw_dtheta_last"] = slope(first), slope(last)
    (t1, s1), (t2, s2) = ((p["theta"], p["smin"] ** 2) for p in last)
    if s2 < s1:
        fold = t2 + s2 * (t2 - t1) / (s1 - s2)
        record["fold_theta"] = float(fold)
        reach = 2.0 * max(failed_theta - t2, 0.0) + (t2 - t1)
        record["divergence"] = bool(last[-1]["smin"] < 0.5 * first[0]["smin"]
                                    and fold - t2 <= reach)
    return record


def _point_record(equations, result) -> dict:
    """What the diagnosis of a stopped sweep needs of one converged point."""
    _, singular, right = np.linalg.svd(result.static_jacobian)
    null = np.abs(right[-1, :equations.size]) ** 2
    total = float(null.sum())
    shares = {d: (float(null[equations.directions == d].sum()) / total if total else 0.0)
              for d in ("flap", "lag", "torsion")}
    eq = result.equilibrium
    return {"theta": float(eq.theta), "smin": float(singular[-1]), "w": float(eq.tip_flap),
            "phi": float(eq.tip_twist), "shares": shares}


def _robust_sweep(equations, thetas) -> "_Sweep":
    """:func:`hingeless.analyses.stability.sweep` along the ascending ``thetas``, keeping
    what it reached when an equilibrium solve fails (the error's ``reached``: the sweep
    stops where the point-after-point continuation does); ``stop`` then says where and why.
    The roots are named as everywhere else (:func:`hingeless.analyses.stability.carry_names`:
    by the in-vacuo mode they continue from)."""
    from ..errors import ConvergenceError
    from ..analyses.stability import carry_names, sweep

    out = _Sweep()
    try:
        reached = sweep(equations, thetas)
    except ConvergenceError as error:
        reached = list(error.reached)
        target = float(thetas[len(reached)])
        failed = float(error.theta) if error.theta is not None else target
        first = [_point_record(equations, r) for r in reached[:2]]
        last = [_point_record(equations, r) for r in reached[-2:]]
        out.stop = {"message": " ".join(str(error).split()), "target": target,
                    **(_fold_diagnosis(first, last, failed) if last else
                       {"failed_theta": failed, "last_theta": None, "divergence": False})}
    if reached and reached[0].theta == 0.0:
        reached = carry_names(equations, reached)
    out.extend(_light(result) for result in reached)
    return out


def _where(case: str, settings: dict) -> dict:
    """The case and its settings in force, for the words of a stop note."""
    from ..analyses.analysis import resolve_case

    resolved = resolve_case(case, **settings)
    return {"case": case, "settings": dict(settings), "coupling": resolved.blade.coupling,
            "coupling_model": resolved.options.resolved_coupling_model,
            "torsion": resolved.options.torsion, "aero": resolved.options.aero}


def _task_sweep(case: str, settings: dict, thetas: Sequence[float]):
    from ..analyses.analysis import build_equations
    from ..analyses.equilibrium import continuation_path

    equations = build_equations(case, **settings)
    path, indices = continuation_path(sorted(thetas))
    solved = _robust_sweep(equations, path)
    out = _Sweep(solved[i] for i in indices if i < len(solved))
    if solved.stop is not None:
        out.stop = {**solved.stop, **_where(case, settings)}
    return out


def _task_equilibria(case: str, settings: dict, thetas: Sequence[float]):
    from ..analyses.analysis import build_equations, equilibria

    return equilibria(build_equations(case, **settings), list(thetas))


@dataclass(frozen=True)
class _Critical:
    """A :class:`hingeless.analyses.stability.CriticalPitch` without its Stability, and ``stop``:
    None, or where and why the equilibrium ended inside the search range (the search then
    covers the range up to there)."""

    theta_crit: float | None
    label: str | None
    frequency: float | None
    search_range: tuple
    unstable_at_start: tuple = ()
    evaluations: int = 0
    stop: dict | None = None


def _critical(result, stop=None) -> _Critical:
    return _Critical(result.theta_crit, result.label, result.frequency,
                     tuple(result.search_range), tuple(result.unstable_at_start),
                     result.evaluations, stop)


def _task_critical(case: str, settings: dict, start: float, stop: float):
    from ..analyses.analysis import build_equations
    from ..analyses.equilibrium import continuation_path
    from ..errors import ConvergenceError
    from ..analyses.critical import search_critical_pitch as critical_pitch

    equations = build_equations(case, **settings)
    try:
        return _critical(critical_pitch(equations, start, stop))
    except ConvergenceError as error:
        failure = error
    # Where does the equilibrium end? Continue along the search's own scan grid.
    count = int(np.ceil((stop - start) / 0.01)) + 1
    path = continuation_path([start])[0][:-1] + [float(t) for t in np.linspace(start, stop,
                                                                                  count)]
    reached = _robust_sweep(equations, path)
    note = reached.stop
    if note is None:  # every scan point solved: the failure was in the refinement
        note = {"message": " ".join(str(failure).split()), "divergence": False,
                "failed_theta": failure.theta, "last_theta": None}
    note = {**note, **_where(case, settings)}
    top = [st.theta for st in reached if st.theta > start]
    for _ in range(3):
        if not top:
            break
        try:
            result = critical_pitch(equations, start, top[-1])
        except ConvergenceError:
            top = top[:-1]
            continue
        return _critical(result, note)
    return _Critical(None, None, None, (float(start), float(start)), (), 0, note)


def _task_simulate(case: str, settings: dict, theta: float, disturbance: dict,
                   duration: float, rtol: float):
    from ..analyses.analysis import build_equations, equilibria, resolve_case
    from ..analyses.response import simulate_equations
    from ..analyses.stability import analyze

    resolved = resolve_case(case, **settings)
    equations = build_equations(resolved)
    state = equilibria(equations, [theta])[0]
    response = simulate_equations(equations, state, disturbance, duration=duration,
                                  rtol=rtol, case=resolved)
    return response, _light(analyze(equations, state))


def _task_rigid_inflow(thetas: Sequence[float]):
    """Collective flap root of the rigid blade (:data:`INFLOW_RIGID`) under each inflow
    option, with the equilibrium inflow and the closed form of the quasi-static damping."""
    from ..analyses.analysis import build_equations, equilibria
    from ..analyses.stability import analyze

    out = {}
    for option in INFLOW_OPTIONS:
        equations = build_equations("seed-eq15", **INFLOW_RIGID, inflow_dynamics=option)
        rows = []
        for state in equilibria(equations, list(thetas)):
            result = analyze(equations, state)
            flap = next(r for r in result.roots if r.label == "flap")
            inflow = next((r for r in result.roots if r.label == "inflow"), None)
            rows.append({"theta": state.theta, "inflow": state.inflow,
                         "flap": [flap.real, flap.imag],
                         "inflow_root": None if inflow is None else [inflow.real,
                                                                     inflow.imag]})
        out[option] = rows
    blade = build_equations("seed-eq15", **INFLOW_RIGID).blade
    out["lock_number"] = blade.lock_number
    out["solidity_lift_slope"] = blade.solidity * blade.lift_slope
    return out


def _task_torsion_frequency(case: str, settings: dict):
    from ..analyses.analysis import stability

    roots = stability(case, 0.0, vacuum=True, **settings).by_frequency()
    return next((r.frequency for r in roots if r.label == "torsion"), None)


def _ignore_interrupts() -> None:
    """Worker initializer: Ctrl-C is the parent's to handle (it stops the workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _pool(workers: int) -> cf.Executor:
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    return cf.ProcessPoolExecutor(max_workers=workers,
                                  mp_context=multiprocessing.get_context(method),
                                  initializer=_ignore_interrupts)


def _stop(pool) -> None:
    """Shut the pool down at once: cancel the queued tasks and end the running ones
    (instead of waiting for them, which took 10–16 s after a Ctrl-C)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())  # before shutdown
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join(timeout=1.0)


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
        stop = getattr(result, "stop", None)
        if stop is not None:
            return (f"none up to {_f(result.search_range[1], 3)} (no equilibrium beyond)"
                    if stop.get("divergence") else
                    f"none up to {_f(result.search_range[1], 3)} (Newton failed beyond)")
        return f"none up to {_f(result.search_range[1], 2)}"
    return f"{result.theta_crit:.4f}"


_QUIET = ("modes", "aero", "coupling", "coupling_model", "torsion")


def _where_text(stop: dict) -> str:
    """`case`, aerodynamics, R̄ and the coupling model of a stop note, in words."""
    extra = ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                      for k, v in stop.get("settings", {}).items() if k not in _QUIET)
    return (f"`{stop.get('case', '?')}`, {AERO_NAMES.get(stop.get('aero'), stop.get('aero'))}, "
            f"R̄ = {stop.get('coupling', float('nan')):g}, {stop.get('coupling_model')} "
            "coupling model" + (", rigid torsion" if stop.get("torsion") == "rigid" else "")
            + (f", {extra}" if extra else ""))


def _stop_text(stop: dict) -> str:
    """Where and why a θ sweep (or a critical-pitch scan) stopped, in words."""
    where = _where_text(stop)
    last = stop.get("last_theta")
    failed = stop.get("failed_theta")
    if last is None:
        return (f"{where}: no equilibrium was found at all (the Newton solve failed at "
                f"θ = {_f(failed, 3)} rad: {stop.get('message', '')}).")
    if stop.get("divergence"):
        shares = stop["null_vector_shares"]
        bending = shares["flap"] + shares["lag"]
        kind = ("bending–torsion" if bending >= 0.05 and shares["torsion"] >= 0.05 else
                "torsion" if shares["torsion"] >= 0.05 else "bending")
        phi0, phi1 = stop["tip_twist_first"], stop["tip_twist_last"]
        turn = ("" if phi1 <= 0 else
                f"; the tip twist has turned nose-up ({_f(phi1, 3)} rad)" if phi0 <= 0 else
                f"; the tip twist is nose-up ({_f(phi1, 3)} rad)")
        slope = ""
        if stop.get("dw_dtheta_first") is not None:
            slope = (f" and the tip flap runs away (dw/dθ = {_f(stop['dw_dtheta_last'], 3)} "
                     f"R/rad at the end against {_f(stop['dw_dtheta_first'], 3)} at the "
                     f"start; w = {_f(stop['tip_flap_last'], 3)} R)")
        return (f"{where}: **no equilibrium beyond θ ≈ {_f(stop['fold_theta'], 3)} rad** — "
                f"static {kind} divergence (a fold of the equilibrium); the sweep keeps its "
                f"points up to θ = {_f(last, 3)}. The smallest singular value "
                f"of the static Jacobian falls from {_f(stop['smin_first'], 3)} at the start to "
                f"{_f(stop['smin_last'], 3)} at θ = {_f(last, 3)} and extrapolates to zero at "
                f"θ ≈ {_f(stop['fold_theta'], 3)}; its null vector is "
                f"{100 * shares['flap']:.0f} % flap, {100 * shares['lag']:.0f} % lag and "
                f"{100 * shares['torsion']:.0f} % torsion (coordinate amplitudes){turn}{slope}. "
                f"Newton fails at θ = {_f(failed, 4)}.")
    reason = ""
    if stop.get("fold_theta") is not None:
        reason = (f" (the static Jacobian's smallest singular value is "
                  f"{_f(stop['smin_last'], 3)} there against {_f(stop['smin_first'], 3)} at "
                  "the start: no divergence established)")
    return (f"{where}: the sweep stops at θ = {_f(last, 3)} rad — the Newton solve failed at "
            f"θ = {_f(failed, 4)}{reason}.")


def _stops(results: dict) -> list:
    """Every distinct stop note of the results, as (text, record)."""
    seen, out = set(), []
    for value in results.values():
        stop = getattr(value, "stop", None)
        if stop is None:
            continue
        text = _stop_text(stop)
        if text not in seen:
            seen.add(text)
            out.append((text, stop))
    return out


def _section_limits(s, results) -> tuple:
    """Where the equilibrium ends (built in the caller's process from every result)."""
    stops = _stops(results)
    lines = ["## Where the equilibrium ends", ""]
    if not stops:
        lines += [f"Every θ sweep and critical-pitch scan of this report found an equilibrium "
                  f"at every pitch up to its end ({s.theta_stop} / {s.search[1]:g} rad).", ""]
    else:
        lines += ["Some sweeps cannot be continued to the end of their range; each keeps what "
                  "it computed up to there, and the sections that use it say so. A divergence "
                  "is established when the smallest singular value of the static Jacobian "
                  "(in the coordinates and the inflow) has fallen below half its value at the "
                  "start and extrapolates to zero by the pitch where Newton failed; otherwise "
                  "the note says only that the Newton solve failed.", ""]
        lines += [f"* {text}" for text, _ in stops] + [""]
    return lines, {"equilibrium_limits": [{"text": text, **stop} for text, stop in stops]}


def _sweep_note(sweep) -> str:
    stop = getattr(sweep, "stop", None)
    return "" if stop is None else " " + _stop_text(stop)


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
    from ..analyses.response import fit_damped_sinusoids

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
        models = tuple(aero) if aero else REPORT_AERO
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
    if directory.exists() and not directory.is_dir():
        raise ParameterError(f"cannot write the report into {directory}: it exists and is "
                             "not a folder")
    directory.mkdir(parents=True, exist_ok=True)

    tasks = _tasks(settings)
    renders = _SECTIONS if len(settings.aero) > 1 else _SECTIONS[:-1]
    total = len(tasks) + len(renders)
    workers = capped_workers(workers, len(tasks))  # never more processes than tasks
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
    except BaseException:  # Ctrl-C or an error: do not wait for the other tasks
        if pool is not None:
            _stop(pool)
            pool = None
        raise
    finally:
        if pool is not None:
            pool.shutdown()
    numbers: dict[str, Any] = {}
    limits, limit_numbers = _section_limits(settings, results)
    numbers.update(limit_numbers)
    sections, files = [limits], []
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
        tasks[("sweep", "eq15", a, "R=0 compliance")] = (
            _task_sweep, ("seed-eq15", {**base, **VARIANTS["R=0 compliance"]}, thetas),
            f"θ sweep of seed-eq15, R̄ = 0, compliance model ({name})")
        for lag_stiffness, variants in ((SOFT_INPLANE, TORSION_VARIANTS), (0.1, ("R=1",))):
            torsions = [{"kappa": k} for k in s.kappas] + [{"torsion": "rigid"}]
            for variant in variants:
                for k, torsion in enumerate(torsions):
                    tasks[("sweep", "torsion", a, lag_stiffness, variant, k)] = (
                        _task_sweep, ("seed-eq15", {**base, "lambda_lag": lag_stiffness,
                                                    **VARIANTS[variant], **torsion}, thetas),
                        f"θ sweep with Λ2 = {lag_stiffness:g}, {variant}, "
                        f"{_settings_text(torsion)} ({name})")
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
        tasks[("sweep", "noprecone", a)] = (
            _task_sweep, (FIG3[0], {**base, "precone": 0.0},
                          tuple(t for t in thetas if t <= 0.1 + 1e-12)),
            f"low-pitch sweep of {FIG3[0]} without precone ({name})")
        tasks[("sweep", "nodrag", a)] = (
            _task_sweep, ("seed-eq15", {**base, "drag_coefficient": 0.0}, (0.0,)),
            f"θ = 0 without drag ({name})")
    for a in dict.fromkeys(tuple(s.aero) + VERIFICATION_AERO):
        for variant, changes in VARIANTS.items():
            key = ("critical", "eq15", a, {"R=1": 1.0, "R=0": 0.0}.get(variant, variant))
            if key not in tasks:
                tasks[key] = (_task_critical, ("seed-eq15", {**n, "aero": a, **changes},
                                               start, stop),
                              f"θ_crit of seed-eq15, {variant} ({AERO_NAMES[a]})")
    for a in s.aero:
        for variant in INFLOW_VARIANTS:
            for option in INFLOW_OPTIONS[1:]:
                tasks[("critical", "inflow", a, variant, option)] = (
                    _task_critical, ("seed-eq15", {**n, "aero": a, **VARIANTS[variant],
                                                   "inflow_dynamics": option}, start, stop),
                    f"θ_crit of seed-eq15, {variant}, {option} inflow ({AERO_NAMES[a]})")
    tasks[("inflow", "rigid")] = (_task_rigid_inflow, (INFLOW_RIGID_THETAS,),
                                  "rigid-blade collective flap damping, three inflow options")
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
            eq = sweep[_index([st.theta for st in sweep], theta)].equilibrium
            record[a].append({"theta": eq.theta, "tip_flap": eq.tip_flap,
                              "tip_lag": eq.tip_lag, "tip_twist": eq.tip_twist,
                              "induced_inflow": eq.inflow})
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
            f"w = {_f(first[0]['tip_flap'])} R "
            f"({'down' if first[0]['tip_flap'] < 0 else 'up'}: the "
            "centrifugal force has a component normal to the preconed blade, toward the "
            "plane of rotation).")
    if crossing.size:
        k = int(crossing[0])
        theta0 = s.thetas[k] - w[k] * (s.thetas[k + 1] - s.thetas[k]) / (w[k + 1] - w[k])
        text += (f" The lift raises it back through the preconed line (w = 0) near "
                 f"θ = {_f(theta0, 3)} rad.")
    last = first[-1]
    text += (f" At θ = {_f(last['theta'], 2)} rad: w = {_f(last['tip_flap'])} R, v = "
             f"{_f(last['tip_lag'])} R ({'aft' if last['tip_lag'] < 0 else 'forward'}, the "
             f"induced and profile drag), φ = {_f(last['tip_twist'])} rad "
             f"({'nose down' if last['tip_twist'] < 0 else 'nose up'}), "
             f"λ = {_f(last['induced_inflow'])}.")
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
            "max_deviation": {TIP_NAMES[k]: float(np.max(np.abs(v)))
                              for k, v in deviation.items()},
            "final_deviation": {TIP_NAMES[k]: float(np.max(np.abs(v[-int(len(v) / s.duration):])))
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
        f"falls from {_f(first['max_deviation']['tip_lag'])} R to "
        f"{_f(first['final_deviation']['tip_lag'])} R in the last revolution. The least stable "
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


def _variant_key(variant: str):
    return {"R=1": 1.0, "R=0": 0.0}.get(variant, variant)


def _section_verification(s, r, figures, numbers) -> list:
    rows, record = [], {}
    models = tuple(dict.fromkeys(tuple(s.aero) + VERIFICATION_AERO))
    for a in models:
        for variant in VARIANTS:
            result = r[("critical", "eq15", a, _variant_key(variant))]
            record[f"{a}, {variant}"] = {**_critical_record(result), "stop": result.stop,
                                         "search_stop": result.search_range[1]}
            difference = ("—" if result.theta_crit is None else
                          f"{100 * (result.theta_crit - SEED_THETA_CRIT) / SEED_THETA_CRIT:+.1f} %")
            rows.append([AERO_NAMES[a], VARIANT_NAMES[variant], _theta_crit_text(result),
                         result.label or "—", _f(result.frequency), difference,
                         len(result.unstable_at_start)])
    numbers["verification"] = record
    lines = [
        "## Verification: θ_crit of `seed-eq15` beside the seed's 0.195 rad",
        "",
        "Λ1 = 0.0105, Λ2 = 0.1, κ = 0.001, β_pc = 0 (the seed's Eq. 15), searched in "
        f"θ = {s.search[0]:g} to {s.search[1]:g} rad with N = {s.modes}. The seed reports "
        f"flutter at {SEED_THETA_CRIT} rad with Greenberg's aerodynamics and R̄ = 1 (its "
        "Table 2). Structural coupling: *axes* is the seed's approximate coupling parameter "
        "(bending principal axes at R̄θ + φ, the elastic blade's default), *compliance* the "
        "series hub/blade compliance; the two coincide at R̄ = 1. *Steady* is strip theory "
        "without the pitch-rate lift and the quarter-chord pitch damping; quasi-steady has "
        "them (thin-airfoil theory with C(k) = 1).",
        "",
        *_table(["aero", "structural coupling", "θ_crit [rad]", "unstable mode",
                 "frequency [/rev]", "vs 0.195", "roots unstable at θ = 0"], rows),
        "",
    ]

    def get(a, variant):
        return record.get(f"{a}, {variant}")

    def crit(entry):
        return _theta_crit_text_value(entry["theta_crit"], s)

    def mode(entry):
        return (f"{entry['label']} root at {_f(entry['frequency'])}/rev"
                if entry["theta_crit"] is not None else "")

    statements = []
    seed = get("greenberg", "R=1")
    same = get("greenberg", "R=1 compliance")
    coincide = all(_same(get(a, "R=1")["theta_crit"], get(a, "R=1 compliance")["theta_crit"])
                   for a in models)
    if seed["theta_crit"] is None:
        unstable = seed["unstable_at_start"]
        statements.append(
            f"**The seed's model does not reproduce 0.195 rad.** With Greenberg's "
            f"aerodynamics and R̄ = 1 (the seed's Table 2) no root crosses into instability "
            f"up to {_f(seed['search_stop'], 3)} rad"
            + (" and none is unstable at θ = 0" if not unstable else
               f" ({len(unstable)} root(s) already unstable at θ = 0)")
            + f"; the compliance model gives the same ({crit(same)})"
            + (", as it must at R̄ = 1" if coincide else "") + ".")
    else:
        statements.append(
            f"With Greenberg's aerodynamics and R̄ = 1 (the seed's model) θ_crit = "
            f"{seed['theta_crit']:.4f} rad ({mode(seed)}), "
            f"{100 * _relative(seed['theta_crit'], SEED_THETA_CRIT):.1f} % from the seed.")
    rigid = get("greenberg", "R=1 rigid torsion")
    statements.append(f"With rigid torsion (Greenberg, R̄ = 1): {crit(rigid)} rad"
                      + (f" ({mode(rigid)})" if rigid["theta_crit"] is not None else "") + ".")
    quasi = get("quasi-steady", "R=1")
    steady = get("steady", "R=1")
    text = (f"Quasi-steady, R̄ = 1: {crit(quasi)} rad"
            + (f" ({mode(quasi)})" if quasi["theta_crit"] is not None else "") + ".")
    if steady is not None:
        text += (f" Steady strip theory, R̄ = 1: {crit(steady)} rad"
                 + (f" ({mode(steady)})" if steady["theta_crit"] is not None else ""))
        if steady["unstable_at_start"]:
            freqs = [x["frequency"] for x in steady["unstable_at_start"]]
            text += (f", with {len(freqs)} root(s) at {_f(min(freqs), 3)}–{_f(max(freqs), 3)}"
                     f"/rev (largest σ = "
                     f"{_f(max(x['real'] for x in steady['unstable_at_start']))}/rev) "
                     "unstable already at θ = 0")
        text += "."
        if steady["theta_crit"] is not None and quasi["theta_crit"] is None:
            what = ("instability from the start of the range" if steady["unstable_at_start"]
                    else "crossing")
            text += (" The two differ only by the pitch-rate lift and the quarter-chord pitch "
                     f"damping, so the steady model's {what} is an artefact of the missing "
                     "pitch damping, not the seed's instability.")
    statements.append(text)
    found = []
    for variant in ("R=0", "R=0 compliance", "R=0 rigid torsion"):
        parts = []
        for a in models:
            entry = get(a, variant)
            parts.append(f"{AERO_NAMES[a]} {crit(entry)}"
                         + (f" ({mode(entry)})" if entry["theta_crit"] is not None else ""))
        statements.append(f"{VARIANT_NAMES[variant]}: " + "; ".join(parts) + ".")
    stops = [(key, v["stop"]) for key, v in record.items() if v["stop"] is not None]
    for key, stop in stops:
        statements.append(f"({key}: " + _stop_text(stop) + ")")
    for key, entry in record.items():
        if entry["theta_crit"] is not None:
            found.append((abs(entry["theta_crit"] - SEED_THETA_CRIT), key, entry))
    numbers["verification_nearest"] = None
    if found:
        distance, key, entry = min(found, key=lambda x: x[0])
        numbers["verification_nearest"] = {"key": key, "theta_crit": entry["theta_crit"],
                                           "relative": distance / SEED_THETA_CRIT}
        a, variant = key.split(", ", 1)
        if distance / SEED_THETA_CRIT > 0.02:
            statements.append(
                f"**Nothing computed here reproduces 0.195 rad**: the nearest θ_crit is "
                f"{entry['theta_crit']:.4f} rad ({AERO_NAMES[a]}, {VARIANT_NAMES[variant]}, "
                f"{mode(entry)}), {100 * distance / SEED_THETA_CRIT:.1f} % away, and it is not "
                "the seed's model.")
        else:
            statements.append(
                f"The nearest θ_crit is {entry['theta_crit']:.4f} rad ({AERO_NAMES[a]}, "
                f"{VARIANT_NAMES[variant]}), within {100 * distance / SEED_THETA_CRIT:.1f} % "
                "of 0.195.")
    damped = [get(a, v) for a in ("greenberg", "quasi-steady") if get(a, "R=1") is not None
              for v in ("R=1", "R=1 compliance", "R=1 rigid torsion")]
    if damped and all(e["theta_crit"] is None for e in damped):
        statements.append(
            "What is left of the gap: with pitch damping (Greenberg or quasi-steady) and the "
            "seed's R̄ = 1 the blade does not flutter in the range, with elastic or rigid "
            "torsion; the instabilities found need R̄ < 1 or the steady model's missing pitch "
            "damping, and none of them is at 0.195 rad.")
    statements.append(
        "We do not tune anything to 0.195 rad; docs/validation.md discusses what in the seed's "
        "equations cannot be reconstructed (its garbled inflow factor, torsion moment and "
        "precone load).")
    if s.quick:
        statements.append(f"(Quick report: N = {s.modes}; the numbers are not converged.)")
    return lines + ["\n\n".join(statements), ""]


def _same(a, b) -> bool:
    return (a is None and b is None) or (a is not None and b is not None
                                         and abs(a - b) <= 1e-6)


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
    verdict = ("Holds" if heavily and by_drag and not unstable_low else
               "Holds partly" if heavily else "Does not hold")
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
        for coupling, color in ((1.0, "C0"), (0.0, "C3"), ("R=0 compliance", "C2")):
            sweep = r[("sweep", "eq15", a, coupling)]
            name = coupling if isinstance(coupling, str) else f"R={coupling:g}"
            lag = _first(_branches(sweep), "lag")
            flap_share = lag.fractions[:, 1] + lag.fractions[:, 2]
            label = f"{AERO_NAMES[a]}, {VARIANT_NAMES[name]}"
            axes[0, 0].plot(lag.theta, flap_share, color=color, label=label, **AERO_STYLE[a])
            axes[1, 0].plot(lag.theta, lag.real, color=color, label=label, **AERO_STYLE[a])
            crit = r[("critical", "eq15", a, coupling)]
            picks = [_index(lag.theta, t) for t in marks]
            record[f"{a}, {name}"] = {
                "stop": sweep.stop,
                "theta": [float(lag.theta[k]) for k in picks],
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
    first_compliance = record.get(f"{s.aero[0]}, R=0 compliance")
    grows = all(np.diff(first_full["lag_branch_other_share"]) > 0)
    lag_unstable_full = first_full["theta_crit"] is not None and first_full["label"] == "lag"
    verdict = "Holds" if grows and lag_unstable_full else "Holds partly" if grows else \
        "Does not hold"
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
    for entry, words in ((first_none, "With R̄ = 0 in the axes model (the collective does "
                          "not turn the bending axes, the elastic twist still does)"),
                         (first_compliance, "With R̄ = 0 in the compliance model (no "
                          "structural flap–lag coupling)")):
        if entry["theta_crit"] is not None:
            text += (f" {words} the lag branch's flap + torsion share is "
                     f"{100 * entry['lag_branch_other_share'][-1]:.1f} % at θ = "
                     f"{_f(entry['theta'][-1], 2)} and a {entry['label']} root goes unstable "
                     f"at θ = {entry['theta_crit']:.4f} rad: pitch does cause an instability "
                     "there.")
        else:
            text += f" {words} no root crosses in the search range."
    notes = [_sweep_note(r[("sweep", "eq15", a, c)]).strip() for a in s.aero
             for c in (1.0, 0.0, "R=0 compliance")]
    text += "".join(f" {n}" for n in dict.fromkeys(notes) if n)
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
    record = {"theta_crit": {}}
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
                          + ", ".join(f"{_crit_short(v, s)} with {label}"
                                      for v, label in zip(found, labels)) + ")")
    crit_text = ("The seed's conclusion 1 (\"for low values of rotating speed, the stability "
                 "will occur by increasing a torsion frequency\") is garbled; we read it as a "
                 "statement on how θ_crit depends on the torsion frequency. Measured: "
                 + "; ".join(trends) + ".")
    kinds = {trend.split(": ", 1)[1].split(" (")[0] for trend in trends}
    verdict = ("Holds" if kinds == {"stiffer torsion raises θ_crit (stabilizes)"} else
               "Holds partly" if "stiffer torsion raises θ_crit (stabilizes)" in kinds else
               "Does not hold")
    crit_text = f"**{verdict}.** " + crit_text + (
        " The direction depends on the coupling and the aerodynamic model." if len(kinds) > 1
        else "")
    notes = "".join(_sweep_note(r[("critical", "kappa", a, c, k)]) for a in s.aero
                    for c in (1.0, 0.0) for k in range(len(labels)))
    return [
        "## Conclusion 1: the torsion frequency and the critical pitch",
        "",
        "> For low values of rotating speed, the stability will occur by increasing a torsion "
        "frequency. However, for higher torsion, frequency will make the system stable. (seed, "
        "conclusion 1)",
        "",
        f"![θ_crit against torsion frequency]({crit_link})",
        "",
        *_table(["aero", "R̄ (axes)"] + labels, crit_rows),
        "",
        "In-vacuo first torsion frequency: " + ", ".join(
            f"{label}: {_f(f)}/rev" for label, f in zip(labels, frequencies)) + ".",
        "",
        crit_text + notes,
        "",
    ]


def _torsion_compare(flexible, rigid, at: float) -> dict:
    """Lag and flap decay of the flexible against the torsionally rigid blade, over the θ > 0
    that both sweeps reached."""
    lag_f, flap_f = _first(_branches(flexible), "lag"), _first(_branches(flexible), "flap")
    lag_r, flap_r = _first(_branches(rigid), "lag"), _first(_branches(rigid), "flap")
    count = min(len(lag_f.theta), len(lag_r.theta))
    theta = np.asarray(lag_f.theta[:count])
    positive = theta > 0
    lag_up = lag_f.real[:count] < lag_r.real[:count]  # more lag damping (σ more negative)
    flap_down = flap_f.real[:count] > flap_r.real[:count]  # less flap damping
    k = _index(theta, at)
    beyond = None  # the θ from which the flap damping stays below the rigid blade's
    if flap_down[-1]:
        start = count - 1
        while start > 0 and flap_down[start - 1]:
            start -= 1
        beyond = float(theta[start])
    return {
        "lag_damping_increased_fraction": float(np.mean(lag_up[positive])),
        "flap_damping_reduced_fraction": float(np.mean(flap_down[positive])),
        "flap_reduced_from_theta": beyond, "theta_end": float(theta[-1]), "at": float(theta[k]),
        "lag_real": float(lag_f.real[k]), "lag_real_rigid": float(lag_r.real[k]),
        "flap_real": float(flap_f.real[k]), "flap_real_rigid": float(flap_r.real[k]),
        "lag_real_end": float(lag_f.real[count - 1]),
        "lag_real_rigid_end": float(lag_r.real[count - 1]),
        "flap_real_end": float(flap_f.real[count - 1]),
        "flap_real_rigid_end": float(flap_r.real[count - 1]),
        "lag_frequency": float(lag_f.frequency[0]), "flap_frequency": float(flap_f.frequency[0]),
    }


def _section_torsion(s, r, figures, numbers) -> list:
    """The seed's Results (Fig. 4): torsional flexibility raises the soft in-plane lag
    damping and lowers the flap damping."""
    labels = [f"κ = {k:g}" for k in s.kappas] + ["rigid torsion"]
    rigid = len(labels) - 1
    at = 0.3 if s.theta_stop >= 0.3 else s.theta_stop
    studies = [(SOFT_INPLANE, v) for v in TORSION_VARIANTS] + [(0.1, "R=1")]
    figure, axes = figures.new(2, len(TORSION_VARIANTS), size=(11.0, 6.0))
    record, rows, notes = {}, [], []
    for a in s.aero:
        for lag_stiffness, variant in studies:
            sweeps = [r[("sweep", "torsion", a, lag_stiffness, variant, k)]
                      for k in range(len(labels))]
            notes += [_sweep_note(sw).strip() for sw in sweeps if sw.stop is not None]
            entry = {}
            for k, label in enumerate(labels[:-1]):
                entry[label] = _torsion_compare(sweeps[k], sweeps[rigid], at)
                e = entry[label]
                rows.append([AERO_NAMES[a], f"{lag_stiffness:g}", VARIANT_NAMES[variant], label,
                             f"{100 * e['lag_damping_increased_fraction']:.0f} %",
                             f"{100 * e['flap_damping_reduced_fraction']:.0f} %",
                             f"{_f(e['lag_real'])} / {_f(e['lag_real_rigid'])}",
                             f"{_f(e['flap_real'])} / {_f(e['flap_real_rigid'])}",
                             f"{_f(e['lag_real_end'])} / {_f(e['lag_real_rigid_end'])}",
                             f"{_f(e['flap_real_end'])} / {_f(e['flap_real_rigid_end'])}"])
            record[f"{a}, lambda_lag={lag_stiffness:g}, {variant}"] = entry
            if lag_stiffness == SOFT_INPLANE:
                column = TORSION_VARIANTS.index(variant)
                for k, label in enumerate(labels):
                    lag = _first(_branches(sweeps[k]), "lag")
                    flap = _first(_branches(sweeps[k]), "flap")
                    style = {**AERO_STYLE[a], "color": f"C{k}"}
                    tag = f"{label} ({AERO_NAMES[a]})"
                    axes[0, column].plot(lag.theta, lag.real, label=tag, **style)
                    axes[1, column].plot(flap.theta, flap.real, label=tag, **style)
                axes[0, column].set_title(f"Λ2 = {SOFT_INPLANE:g}, {VARIANT_NAMES[variant]}",
                                          fontsize="small")
    for column in range(len(TORSION_VARIANTS)):
        axes[0, column].set_ylabel("lag branch σ [/rev]")
        axes[1, column].set_ylabel("flap branch σ [/rev]")
        axes[1, column].set_xlabel("collective pitch θ [rad]")
    axes[0, 0].legend(fontsize="xx-small")
    link = figures.save(figure, "c1_torsion_damping",
                        "Torsional flexibility: lag and flap decay, soft in-plane seed-eq15")
    numbers["torsion_damping"] = record

    def parts(entries):
        lag = [e["lag_damping_increased_fraction"] > 0.5 for e in entries]
        flap = [e["flap_damping_reduced_fraction"] > 0.5 for e in entries]
        return all(lag), any(lag), all(flap), any(flap)

    def verdict_of(entries):
        lag_all, lag_any, flap_all, flap_any = parts(entries)
        return ("Holds" if lag_all and flap_all else
                "Holds partly" if lag_any or flap_any else "Does not hold")

    def described(entry, label):
        e = entry[label]
        text = (f"{label}: lag damping higher than with rigid torsion at "
                f"{100 * e['lag_damping_increased_fraction']:.0f} % of the θ > 0 "
                f"(σ = {_f(e['lag_real'])} against {_f(e['lag_real_rigid'])}/rev at "
                f"θ = {_f(e['at'], 2)}, {_f(e['lag_real_end'])} against "
                f"{_f(e['lag_real_rigid_end'])} at θ = {_f(e['theta_end'], 2)}), flap damping "
                f"lower at {100 * e['flap_damping_reduced_fraction']:.0f} % (σ = "
                f"{_f(e['flap_real'])} against {_f(e['flap_real_rigid'])}/rev at "
                f"θ = {_f(e['at'], 2)}")
        if e["flap_reduced_from_theta"] is not None:
            text += f"; lower from θ = {_f(e['flap_reduced_from_theta'], 2)} on"
        return text + ")"

    first = s.aero[0]
    seed_keys = [f"{first}, lambda_lag={SOFT_INPLANE:g}, {v}" for v in ("R=1", "R=0")]
    seed_entries = [record[key][label] for key in seed_keys for label in labels[:-1]]
    verdict = verdict_of(seed_entries)
    verdicts = {"axes": verdict}
    text = [f"**{verdict}** (the seed's coupling model, axes, {AERO_NAMES[first]}, soft "
            f"in-plane blade Λ2 = {SOFT_INPLANE}, θ = 0 to {s.theta_stop} rad)."]
    for key, variant in zip(seed_keys, ("R=1", "R=0")):
        text.append(f"{VARIANT_NAMES[variant]}: "
                    + "; ".join(described(record[key], label) for label in labels[:-1]) + ".")
    lag_all, _, flap_all, flap_any = parts(seed_entries)
    if lag_all and not flap_all:
        starts = [e["flap_reduced_from_theta"] for e in seed_entries]
        text.append("The lag half holds at every pitch; the flap half only in part"
                    + (f": the flap damping is lower with torsional flexibility only from "
                       f"θ = {_f(min(x for x in starts if x is not None), 2)}–"
                       f"{_f(max(x for x in starts if x is not None), 2)} rad on, and higher "
                       "below." if all(x is not None for x in starts) else "."))
    compliance_key = f"{first}, lambda_lag={SOFT_INPLANE:g}, R=0 compliance"
    compliance = [record[compliance_key][label] for label in labels[:-1]]
    verdicts["compliance"] = verdict_of(compliance)
    text.append(f"Beside it, the compliance model at R̄ = 0 (where the elastic twist does not "
                f"turn the bending axes): **{verdicts['compliance'].lower()}** — "
                + "; ".join(described(record[compliance_key], label) for label in labels[:-1])
                + ".")
    if parts(seed_entries)[1] and not parts(compliance)[1]:
        text.append("So the added lag damping comes with the bending–torsion structural "
                    "coupling of the axes model (a lag bending moment twists the blade, the "
                    "seed's equivalent pitch–lag coupling), not with the torsional freedom "
                    "alone.")
    stiff = record[f"{first}, lambda_lag=0.1, R=1"]
    text.append(f"The seed's stiff in-plane blade (Λ2 = 0.1, R̄ = 1), for comparison: "
                + "; ".join(described(stiff, label) for label in labels[:-1]) + ".")
    numbers["torsion_damping_verdict"] = verdicts
    return [
        "## The Results' torsional-flexibility claim (Fig. 4): lag and flap damping",
        "",
        "> The soft in-plane lead-lag mode damping is generally increased by torsional "
        "flexibility, while the flap mode damping is reduced. As torsional flexibility "
        "increases, the increase in lead-lag damping would be due to the equivalent kinematic "
        "pitch-lag coupling produced by bending-torsion structural coupling. (seed, Results)",
        "",
        f"![torsion damping]({link})",
        "",
        *_table(["aero", "Λ2", "structural coupling", "torsion", "lag σ lower (θ > 0)",
                 "flap σ higher (θ > 0)", f"lag σ at {at}: flexible / rigid",
                 f"flap σ at {at}: flexible / rigid", "lag σ at the end", "flap σ at the end"],
               rows),
        "",
        "(σ in /rev; the rigid-torsion reference has the same structural coupling.)",
        "",
        " ".join(text) + ("" if not notes else " " + " ".join(dict.fromkeys(notes))),
        "",
    ]


def _theta_crit_text_value(value, s) -> str:
    """θ_crit in a table cell [rad]."""
    return f"none up to {s.search[1]:g}" if value is None else f"{value:.4f}"


def _crit_short(value, s) -> str:
    """θ_crit in a sentence, with its unit: ``0.2980 rad`` or ``no instability up to 0.6 rad``."""
    return f"no instability up to {s.search[1]:g} rad" if value is None else f"{value:.4f} rad"


def _crit_level(value, s) -> str:
    """θ_crit as a level that rises or falls: a value, or above the range searched."""
    return (f"above the range searched (no instability up to {s.search[1]:g} rad)"
            if value is None else f"{value:.4f} rad")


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
    verdict = ("Holds" if six else "Does not hold") if needs else "Not measurable"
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
    verdict = "Holds" if lowered and large else "Holds partly" if lowered or large else \
        "Does not hold"
    text = (f"**{verdict}.** ({AERO_NAMES[s.aero[0]]}, R̄ = 1) ")
    if lowered:
        reference = _crit_level(base_crit, s)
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
                label = ", ".join(f"{results[d].label or 'none'} at cd0 = {d:g}"
                                  for d in s.drags)
                statements.append(
                    f"{AERO_NAMES[a]}, R̄ = {coupling:g} (unstable mode: {label}): θ_crit "
                    f"{'rises' if rising else 'does not rise steadily'} from "
                    f"{_crit_level(found[0], s)} to "
                    f"{_crit_level(found[-1], s)} as cd0 goes from "
                    f"{s.drags[0]:g} to {s.drags[-1]:g}")
    link = figures.save(figure, "c6_drag", "Critical pitch against profile drag, seed-eq15")
    numbers["conclusion6"] = record
    rising = [v["rising"] for v in record.values() if "rising" in v]
    verdict = ("Holds" if all(rising) else "Holds partly" if any(rising) else "Does not hold") \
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
    steady = (("tip_flap", "tip_flap"), ("tip_lag", "tip_lag"), ("tip_twist", "tip_twist"),
              ("induced_inflow", "inflow"))
    diffs = {k: max(abs(getattr(a.equilibrium, attr) - getattr(b.equilibrium, attr))
                    for a, b in zip(sweep_g, sweep_q))
             for k, attr in steady}
    sizes = {k: max(abs(getattr(a.equilibrium, attr)) for a in sweep_g)
             for k, attr in steady}
    record["max_equilibrium_difference"] = diffs
    record["largest_equilibrium_value"] = sizes
    share_eq = {k: (diffs[k] / sizes[k] if sizes[k] else 0.0) for k in diffs}
    branches_g = _branches(r[("sweep", "eq15", g, 1.0)])
    branches_q = _branches(r[("sweep", "eq15", q, 1.0)])
    branch_rows = []
    at = _index(branches_g[0].theta, 0.2)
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
        histories[key] = {TIP_NAMES[k]: float(np.max(np.abs(rg.tip()[k][:count]
                                                            - rq.tip()[k][:count])))
                          for k in ("w", "v", "phi")}
    record["max_history_difference"] = histories
    numbers["models"] = record
    # Relative differences: branches over the whole sweep, θ_crit of every variant, histories
    for entry, bg, bq in zip(record["branches_at_0.2"], branches_g, branches_q):
        count = min(len(bg.real), len(bq.real))
        relative = np.abs(bg.real[:count] - bq.real[:count]) / np.abs(bg.real[:count])
        entry["relative_at_0.2"] = _relative(entry["quasi_steady"][0], entry["greenberg"][0])
        entry["largest_relative"] = float(np.max(relative))
        entry["largest_relative_theta"] = float(bg.theta[int(np.argmax(relative))])
    crit_relative = {}
    for variant in VARIANTS:
        cg = r[("critical", "eq15", g, _variant_key(variant))].theta_crit
        cq = r[("critical", "eq15", q, _variant_key(variant))].theta_crit
        crit_relative[variant] = {"greenberg": cg, "quasi_steady": cq,
                                  "relative": None if cg is None or cq is None
                                  else _relative(cq, cg)}
    record["theta_crit_variants"] = crit_relative
    history_size = {}
    for key in ("fig3", "fig4"):
        rg = r[("simulate", key, g)][0]
        history_size[key] = {TIP_NAMES[k]: float(np.max(np.abs(rg.tip_deviation()[k])))
                             for k in ("w", "v", "phi")}
    record["history_deviation_size"] = history_size
    numbers["models"] = record
    worst = max(record["branches_at_0.2"], key=lambda b: b["largest_relative"])
    crit_parts = []
    for variant, c in crit_relative.items():
        if c["relative"] is not None:
            crit_parts.append(f"{VARIANT_NAMES[variant]}: {c['greenberg']:.4f} against "
                              f"{c['quasi_steady']:.4f} rad ({100 * c['relative']:.1f} %)")
        elif c["greenberg"] is None and c["quasi_steady"] is None:
            crit_parts.append(f"{VARIANT_NAMES[variant]}: none in either")
        else:
            crit_parts.append(f"{VARIANT_NAMES[variant]}: "
                              f"{_theta_crit_text_value(c['greenberg'], s)} against "
                              f"{_theta_crit_text_value(c['quasi_steady'], s)}")
    found = [c["relative"] for c in crit_relative.values() if c["relative"] is not None]
    agree = all((c["greenberg"] is None) == (c["quasi_steady"] is None)
                for c in crit_relative.values())

    def share(k, key):
        size = history_size[key][k]
        return 100 * histories[key][k] / size if size else 0.0

    return [
        "## Greenberg against quasi-steady: where the difference matters",
        "",
        "Every figure above draws both models (Greenberg solid, quasi-steady dashed). "
        "Quasi-steady is Greenberg's C(k) = 1 loads without the rates of the section "
        "velocities (no apparent mass); both have the pitch-rate lift and the quarter-chord "
        "pitch damping.",
        "",
        f"* **Steady deflections** (`seed-fig2`, θ = 0 to {s.theta_stop}): the largest "
        f"differences are {_f(diffs['tip_flap'])} R in tip w, {_f(diffs['tip_lag'])} R in "
        f"tip v, {_f(diffs['tip_twist'])} rad in tip φ and {_f(diffs['induced_inflow'])} in "
        f"λ, i.e. {100 * share_eq['tip_flap']:.2g} %, {100 * share_eq['tip_lag']:.2g} %, "
        f"{100 * share_eq['tip_twist']:.2g} % and {100 * share_eq['induced_inflow']:.2g} % "
        "of their largest "
        "values" + (" — the same equilibria (the two differ only in rate terms, which vanish "
                    "in a steady state)." if max(share_eq.values()) < 1e-9 else "."),
        f"* **Damping at θ = {_f(float(branches_g[0].theta[at]), 2)}** (`seed-eq15`, R̄ = 1), "
        "σ [/rev], and the largest relative difference of σ along the sweep:",
        "",
        *_table(["branch (at θ = 0)", "σ Greenberg", "σ quasi-steady", "difference",
                 "ω Greenberg", "ω quasi-steady", "largest σ difference (at θ)"],
                [row[:3] + [f"{100 * e['relative_at_0.2']:.1f} %"] + row[3:]
                 + [f"{100 * e['largest_relative']:.1f} % ({_f(e['largest_relative_theta'], 2)})"]
                 for row, e in zip(branch_rows, record["branches_at_0.2"])]),
        "",
        f"  The largest relative difference is on the {worst['name']} branch: "
        f"{100 * worst['largest_relative']:.1f} % at θ = "
        f"{_f(worst['largest_relative_theta'], 2)}.",
        f"* **Critical pitch** (`seed-eq15`): " + "; ".join(crit_parts) + ". "
        + ("The two models find an instability in the same settings"
           + (f", with θ_crit within {100 * max(found):.1f} %." if found else ".")
           if agree else "The models disagree on whether some settings flutter."),
        f"* **Time responses**: the tip histories of Figs. 3 and 4 differ by at most "
        f"{_f(histories['fig3']['tip_twist'])} / {_f(histories['fig4']['tip_twist'])} rad "
        f"in φ ({share('tip_twist', 'fig3'):.2g} / {share('tip_twist', 'fig4'):.2g} % of the "
        f"Greenberg deviation) and {_f(histories['fig3']['tip_lag'])} / "
        f"{_f(histories['fig4']['tip_lag'])} R in v ({share('tip_lag', 'fig3'):.2g} / "
        f"{share('tip_lag', 'fig4'):.2g} %).",
        "",
    ]


def _section_inflow(s, r, figures, numbers) -> list:
    """θ_crit under the three inflow options and the rigid blade's collective flap damping
    against the closed form of docs/theory.md §8.4 (no figure)."""
    record: dict = {"theta_crit": {}, "rigid": {}}
    rows = []
    for a in s.aero:
        for variant in INFLOW_VARIANTS:
            entries = {"frozen": r[("critical", "eq15", a, _variant_key(variant))]}
            entries.update({o: r[("critical", "inflow", a, variant, o)]
                            for o in INFLOW_OPTIONS[1:]})
            record["theta_crit"][f"{a}, {variant}"] = {
                o: {"theta_crit": e.theta_crit, "label": e.label, "frequency": e.frequency}
                for o, e in entries.items()}
            rows.append([AERO_NAMES[a], VARIANT_NAMES[variant]]
                        + [_theta_crit_text(entries[o]) for o in INFLOW_OPTIONS])
    rigid = r[("inflow", "rigid")]
    gamma, sa = rigid["lock_number"], rigid["solidity_lift_slope"]
    rigid_rows, errors = [], []
    for frozen, quasi, dynamic in zip(*(rigid[o] for o in INFLOW_OPTIONS)):
        u = 16.0 * frozen["inflow"] / sa
        closed = (u + 1.0 / 9.0) / (u + 1.0)
        ratio = quasi["flap"][0] / frozen["flap"][0]
        errors.append(abs(ratio / closed - 1.0))
        record["rigid"][f"{frozen['theta']:g}"] = {
            "induced_inflow": frozen["inflow"], "frozen": frozen["flap"],
            "quasi_static": quasi["flap"],
            "dynamic": dynamic["flap"], "inflow_root": dynamic["inflow_root"],
            "ratio": ratio, "closed_form": closed}
        rigid_rows.append([_f(frozen["theta"], 2), _f(frozen["inflow"]), _f(frozen["flap"][0]),
                           _f(quasi["flap"][0]), _f(ratio), _f(closed),
                           _f(dynamic["flap"][0]), _f(dynamic["inflow_root"][0])])
    record["rigid_largest_relative_error"] = max(errors)
    between = all(min(f["flap"][0], q["flap"][0]) <= d["flap"][0] <= max(f["flap"][0],
                                                                         q["flap"][0])
                  for f, q, d in zip(*(rigid[o] for o in INFLOW_OPTIONS)))
    record["rigid_dynamic_between"] = between
    record["rigid_theta_0_exact"] = {"quasi_static": rigid["quasi-static"][0]["flap"][0],
                                     "closed_form": -gamma / 16.0 / 9.0}
    numbers["inflow_dynamics"] = record
    changed = [f"{AERO_NAMES[a]}, {VARIANT_NAMES[v]}" for a in s.aero for v in INFLOW_VARIANTS
               if len({(None if e["theta_crit"] is None else round(e["theta_crit"], 4))
                       for e in record["theta_crit"][f"{a}, {v}"].values()}) > 1]
    return [
        "## Inflow that responds: frozen, quasi-static and dynamic (docs/theory.md §8.4)",
        "",
        "The seed holds the induced inflow at its equilibrium value in the perturbation "
        "(`frozen`, the default). With `quasi-static` the momentum balance follows the thrust "
        "of the blade's motion at once; with `dynamic` the inflow is the Pitt–Peters state "
        "with the apparent mass 8/(3π). The isolated blade is the rotor's collective mode "
        "(all blades in phase). θ_crit [rad] of `seed-eq15` (the Fig. 4 case `seed-fig4` has "
        "its parameters):",
        "",
        *_table(["aero", "coupling"] + [f"`{o}`" for o in INFLOW_OPTIONS], rows),
        "",
        ("The option moves θ_crit in: " + "; ".join(changed) + "."
         if changed else "The option does not move θ_crit in these settings."),
        "",
        f"Collective flap damping of the rigid blade (steady strip theory, no precone, no drag, "
        f"γ = {_f(gamma, 3)}): σ [/rev] of the flap root, the quasi-static over the frozen one, "
        "and the closed form (u + 1/9)/(u + 1), u = 16λ₀/(σa), of the effective Lock number "
        "(docs/theory.md §8.4); the dynamic flap root and the inflow root beside them:",
        "",
        *_table(["θ [rad]", "λ₀", "σ frozen", "σ quasi-static", "ratio", "closed form",
                 "σ dynamic", "inflow root"], rigid_rows),
        "",
        f"The ratio matches the closed form within {100 * max(errors):.2g} % (exact at θ = 0: "
        f"σ = −γ/144 = {_f(-gamma / 144.0)}, computed {_f(rigid['quasi-static'][0]['flap'][0])}; "
        "at θ > 0 the coning and the flap–lag coupling change both roots alike). "
        + ("The dynamic flap damping lies between the two at every θ: the inflow root is "
           "real and slower than the flap mode, so the inflow follows the flap motion only "
           "in part." if between else "The dynamic flap damping is not between the two at "
           "every θ."),
        "",
    ]


def _document(s: ReportSettings, sections: list, elapsed: float, workers: int) -> str:
    from .. import __version__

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
        "Verdicts: *holds* when every measured part of the seed's statement holds, *holds "
        "partly* when some part does, *does not hold* when none does; the numbers follow "
        "each. Structural coupling: the elastic blade's default is the seed's approximate "
        "coupling parameter (*axes*: bending principal axes at R̄θ + φ); *compliance* is the "
        "series hub/blade compliance; they coincide at R̄ = 1.",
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
    (_section_torsion, {("sweep", "torsion")}, "the torsional-flexibility claim"),
    (_section_conclusion1, {("frequency",), ("critical", "kappa")}, "conclusion 1"),
    (_section_conclusion2, {("critical", "modes")}, "conclusion 2"),
    (_section_conclusion3, {("critical", "precone"), ("equilibria", "precone")},
     "conclusion 3"),
    (_section_conclusion6, {("critical", "drag")}, "conclusion 6"),
    (_section_inflow, {("critical", "inflow"), ("critical", "eq15"), ("inflow",)},
     "the inflow options"),
    (_section_models, {("sweep", "fig3"), ("sweep", "eq15"), ("critical", "eq15"),
                       ("simulate",)}, "Greenberg against quasi-steady"),
]
