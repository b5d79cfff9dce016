"""The report's computations as independent tasks (module-level functions, so that a
process pool can run them; each returns results only) and :func:`report_tasks`, every task of a
report keyed by what it computes."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .settings import (
    AERO_NAMES, FIG3, FIG4, INFLOW_OPTIONS, INFLOW_RIGID, INFLOW_RIGID_THETAS,
    INFLOW_VARIANTS, ReportSettings, SOFT_INPLANE, TORSION_VARIANTS, VARIANTS,
    VERIFICATION_AERO
)
from .text import settings_text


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
    from ...errors import ConvergenceError
    from ...analyses.stability import carry_names, sweep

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
    from ...analyses.analysis import resolve_case

    resolved = resolve_case(case, **settings)
    return {"case": case, "settings": dict(settings), "coupling": resolved.blade.coupling,
            "coupling_model": resolved.options.resolved_coupling_model,
            "torsion": resolved.options.torsion, "aero": resolved.options.aero}


def _task_sweep(case: str, settings: dict, thetas: Sequence[float]):
    from ...analyses.analysis import build_equations
    from ...analyses.equilibrium import continuation_path

    equations = build_equations(case, **settings)
    path, indices = continuation_path(sorted(thetas))
    solved = _robust_sweep(equations, path)
    out = _Sweep(solved[i] for i in indices if i < len(solved))
    if solved.stop is not None:
        out.stop = {**solved.stop, **_where(case, settings)}
    return out


def _task_equilibria(case: str, settings: dict, thetas: Sequence[float]):
    from ...analyses.analysis import build_equations, equilibria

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
    from ...analyses.analysis import build_equations
    from ...analyses.equilibrium import continuation_path
    from ...errors import ConvergenceError
    from ...analyses.critical import search_critical_pitch as critical_pitch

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
    from ...analyses.analysis import build_equations, equilibria, resolve_case
    from ...analyses.response import simulate_equations
    from ...analyses.stability import analyze

    resolved = resolve_case(case, **settings)
    equations = build_equations(resolved)
    state = equilibria(equations, [theta])[0]
    response = simulate_equations(equations, state, disturbance, duration=duration,
                                  rtol=rtol, case=resolved)
    return response, _light(analyze(equations, state))


def _task_rigid_inflow(thetas: Sequence[float]):
    """Collective flap root of the rigid blade (:data:`INFLOW_RIGID`) under each inflow
    option, with the equilibrium inflow and the closed form of the quasi-static damping."""
    from ...analyses.analysis import build_equations, equilibria
    from ...analyses.stability import analyze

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
    from ...analyses.analysis import stability

    roots = stability(case, 0.0, vacuum=True, **settings).by_frequency()
    return next((r.frequency for r in roots if r.label == "torsion"), None)


TASK_COST = {_task_simulate: 100.0, _task_sweep: 3.0, _task_critical: 2.0}


def report_tasks(s: ReportSettings) -> dict:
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
                        f"{settings_text(torsion)} ({name})")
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
                    f"θ_crit with {settings_text(torsion)}, R̄ = {coupling:g} ({name})")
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
