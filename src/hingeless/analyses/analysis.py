"""The pipeline for users: case → equations → equilibrium → stability → critical pitch.

Functions here take a :class:`hingeless.model.parameters.Case` (or a built-in case name) and
return result objects; they never print.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from ..errors import ParameterError
from ..model.equations import BladeEquations
from .equilibrium import Equilibrium, PathResult, continuation_path, equilibrium_path
from ..model.parameters import Case, load_case
from .critical import CriticalPitch, search_critical_pitch
from .linear import Stability, analyze
from .rigid_frequencies import rotating_frequencies
from .convergence import resolve_modes
from .naming import carry_names, label_roots
from .segments import sweep_path
from ..validation import (check_given_settings, check_model_settings, check_segments,
                          check_theta, check_theta_range, check_thetas, check_vacuum)

__all__ = [
    "resolve_case",
    "build_equations",
    "equivalent_rigid_frequencies",
    "equilibrium_at",
    "equilibria",
    "stability_at",
    "stability_sweep",
    "frequencies",
    "critical_pitch",
]


def resolve_case(case: Case | str | None = None, *, vacuum: bool = False, **settings) -> Case:
    """A Case from a Case, a built-in name or a case-file path, with settings applied.

    Parameters
    ----------
    case : Case or str, optional
        Default ``"seed-eq15"``.
    vacuum : bool
        Remove the aerodynamics (Lock number 0).
    **settings
        Any Blade or Options field.

    Returns
    -------
    Case
        The case, validated, with the settings applied (and the Lock number 0 with
        ``vacuum``); ``modes = "auto"`` replaced by the N it chooses
        (:func:`hingeless.analyses.convergence.resolve_modes`).

    Raises
    ------
    hingeless.errors.ParameterError
        For a bad setting, ``flap_frequency``/``lag_frequency`` (parameters of the
        rigid blade) with ``model="elastic"``, a setting the rigid blade ignores
        (:func:`hingeless.validation.check_given_settings`), or ``vacuum`` with a
        ``lock_number`` > 0, or a ``vacuum`` that is not a bool.
    """
    if case is None:
        case = "seed-eq15"
    if not isinstance(vacuum, (bool, np.bool_)):
        raise ParameterError(f"vacuum must be True or False, got {vacuum!r}")
    if not isinstance(case, Case):
        case = load_case(case)
    given = tuple(settings)
    resolved = case.replace(**settings) if settings else case
    if vacuum:
        check_vacuum(resolved, given)
        resolved = resolved.replace(lock_number=0.0)
    check_model_settings(resolved)
    check_given_settings(resolved, given)
    return resolve_modes(resolved)


@functools.lru_cache(maxsize=256)
def equivalent_rigid_frequencies(blade, modes: int = 6) -> tuple[float, float]:
    """First rotating flap and lag frequencies of the elastic blade in vacuo at θ = 0.

    Used as the default ``flap_frequency`` and ``lag_frequency`` of the rigid-blade model.

    Parameters
    ----------
    blade : Blade
    modes : int
        Galerkin modes [-].

    Returns
    -------
    (flap, lag) : tuple of float
        [per rev]

    Notes
    -----
    The batch of one of
    :func:`~hingeless.analyses.rigid_frequencies.rotating_frequencies` (a θ_crit map's
    ``flap_frequency`` and ``lag_frequency`` of many blades at once): one rule, the blade
    without Lock number and precone, torsion rigid.
    """
    return rotating_frequencies([blade], modes)[0]


@functools.lru_cache(maxsize=256)
def _equations(case: Case) -> BladeEquations:
    rigid = None
    if case.options.model == "rigid" and (
        case.blade.flap_frequency is None or case.blade.lag_frequency is None
    ):
        rigid = equivalent_rigid_frequencies(case.blade, case.options.modes)
    return BladeEquations(case.blade, case.options, rigid_frequencies=rigid)


def build_equations(case: Case | str | None = None, **settings) -> BladeEquations:
    """The :class:`BladeEquations` of a case (cached per case).

    A case at rest (``rpm = 0``) has none: its one analysis is
    :func:`hingeless.analyses.at_rest.frequencies_at_rest`; the error says so."""
    resolved = resolve_case(case, **settings)
    refuse_at_rest(resolved)
    return _equations(resolved)


def refuse_at_rest(case: Case) -> None:
    """Raise the one-line error of a per-rev analysis asked of a case at rest (rpm = 0)."""
    if case.at_rest:
        raise ParameterError(
            f"case {case.name!r} is at rest (rpm = 0): its one analysis is its natural "
            "frequencies in Hz (hingeless frequencies); equilibria, stability, flutter, "
            "sweeps, the Campbell diagram and the time response are per rev of a turning "
            "rotor and need its speed (no rotation, no airflow in hover): give --set rpm=...")


def equilibrium_at(case: Case | str | None = None, theta: float = 0.0,
                   **settings) -> Equilibrium:
    """Steady equilibrium at pitch ``theta`` [rad], by continuation from θ = 0.

    Parameters
    ----------
    case : Case or str, optional
        A case, a built-in case's name or a case file's path (default ``"seed-eq15"``).
    theta : float
        Collective pitch θ [rad].
    **settings
        Any Blade or Options field, applied to the case first (``vacuum=True`` for the
        blade in vacuo).

    Returns
    -------
    Equilibrium
        The converged state: modal coordinates, tip deflections, inflow λ, Newton residual
        and iterations.

    Raises
    ------
    hingeless.errors.ParameterError
        If ``theta`` is not a finite number, or for a bad setting.
    """
    theta = check_theta(theta)
    eqs = build_equations(case, **settings)
    return equilibria(eqs, [theta])[0]


def equilibria(equations: BladeEquations, thetas) -> list[Equilibrium]:
    """Equilibria at each pitch of ``thetas`` [rad], continued from θ = 0 in steps ≤ 0.05."""
    return _along_path(equilibrium_path, equations, check_thetas(thetas))


def _along_path(solver, equations, thetas):
    """``solver(equations, path)`` (a :class:`PathResult`) on one continuation path through
    the sorted ``thetas``, returned in the order of ``thetas``. Where the path fails, raises
    its ConvergenceError, ``reached`` the results at the ``thetas`` it reached (None at the
    others)."""
    thetas = np.atleast_1d(np.asarray(thetas, dtype=float))
    order = np.argsort(thetas, kind="stable")
    path, indices = continuation_path(thetas[order])
    result = solver(equations, path)
    along = result.records  # in the order of ``path``
    out = [None] * len(thetas)
    for position, index in zip(order, indices):
        if index < len(along):
            out[position] = along[index]
    if not result.success:
        raise result.error(out) from result.failure
    return out


def stability_at(case: Case | str | None = None, theta: float = 0.0,
                 **settings) -> Stability:
    """Linear stability about the equilibrium at pitch ``theta`` [rad], every root named
    by the in-vacuo mode it continues from (:func:`hingeless.analyses.naming.label_roots`).

    Parameters
    ----------
    case : Case or str, optional
        A case, a built-in case's name or a case file's path (default ``"seed-eq15"``).
    theta : float
        Collective pitch θ [rad].
    **settings
        Any Blade or Options field, applied to the case first (``vacuum=True`` for the
        blade in vacuo).

    Returns
    -------
    Stability
        The equilibrium, the roots least damped first (real part and frequency [per rev],
        damping ratio, name, kinetic-energy fractions) and the matrices M, C, K.

    Raises
    ------
    hingeless.errors.ParameterError
        If ``theta`` is not a finite number, or for a bad setting.
    hingeless.errors.ConvergenceError
        If the equilibrium is not reached.
    """
    theta = check_theta(theta)
    eqs = build_equations(case, **settings)
    return label_roots(eqs, analyze(eqs, equilibria(eqs, [theta])[0]))


def stability_sweep(case: Case | str | None = None, thetas=(0.0,), *,
                    segments: int | None = None, **settings) -> list[Stability]:
    """Stability at each pitch of ``thetas`` [rad], with continuation from θ = 0; roots
    named as by :func:`stability_at` (:func:`hingeless.analyses.naming.label_roots`: named from
    vacuum at θ = 0 and carried along the continuation path by the mode tracker).

    Parameters
    ----------
    case : Case or str, optional
        A case, a built-in case's name or a case file's path (default ``"seed-eq15"``).
    thetas : sequence of float
        Collective pitches θ [rad], solved in one continuation from θ = 0.
    segments : int, optional
        Passed to :func:`hingeless.analyses.segments.sweep`: None cuts a long continuation
        path into segments of about six points carried in lockstep, 1 keeps point after
        point (an integer >= 1).
    **settings
        Any Blade or Options field, applied to the case first (``vacuum=True`` for the
        blade in vacuo).

    Returns
    -------
    list of Stability
        One analysis per pitch of ``thetas``, in their order.

    Raises
    ------
    hingeless.errors.ParameterError
        For a bad ``thetas``, ``segments`` or setting.
    hingeless.errors.ConvergenceError
        If the continuation stops part-way; its ``reached`` holds the analyses of the
        pitches reached (None at the others).
    """
    segments = check_segments(segments)
    eqs = build_equations(case, **settings)
    return _along_path(functools.partial(_named_sweep, segments=segments), eqs,
                       check_thetas(thetas))


def _named_sweep(equations, path, segments=None) -> PathResult:
    """:func:`hingeless.analyses.segments.sweep_path` along ``path`` (from θ = 0) with the
    roots named (where it fails, the records before)."""
    result = sweep_path(equations, path, segments=segments)
    if result.success or result.records:
        return dataclasses.replace(result, records=carry_names(equations, result.records))
    return result


def frequencies(case: Case | str | None = None, theta: float = 0.0, **settings) -> list:
    """Roots at pitch ``theta`` in ascending frequency (pass ``vacuum=True`` for in vacuo).

    Parameters
    ----------
    case : Case or str, optional
        A case, a built-in case's name or a case file's path (default ``"seed-eq15"``).
    theta : float
        Collective pitch θ [rad].
    **settings
        Any Blade or Options field, applied to the case first (``vacuum=True`` for the
        blade in vacuo).

    Returns
    -------
    list of Root
        The roots of :func:`stability_at`, in ascending frequency [per rev].
    """
    return stability_at(case, theta, **settings).by_frequency()


def critical_pitch(case: Case | str | None = None, start: float = 0.0, stop: float = 0.6,
                   *, band=None, min_growth: float = 0.0, **settings) -> CriticalPitch:
    """Critical (flutter) pitch of a case in [start, stop] [rad].

    Parameters
    ----------
    case : Case or str, optional
        A case, a built-in case's name or a case file's path (default ``"seed-eq15"``).
    start, stop : float
        The search range of θ [rad].
    band : (float, float), optional
        Count only roots whose frequency is in this band [per rev] (default: all roots).
    min_growth : float
        Count a root as unstable only when its real part exceeds this [per rev] (default 0:
        any Re s > 1e-9).
    **settings
        Any Blade or Options field, applied to the case first (``vacuum=True`` for the
        blade in vacuo).

    Returns
    -------
    CriticalPitch
        θ_crit (None if no counted root is unstable in the range), the unstable root's name,
        label and frequency, the roots unstable at the start of the range, and the unstable
        roots the filters excluded (see
        :func:`hingeless.analyses.critical.search_critical_pitch`).

    Raises
    ------
    hingeless.errors.ParameterError
        For a bad range, filter or setting.
    hingeless.errors.ConvergenceError
        If an equilibrium of the search is not reached.
    """
    start, stop = check_theta_range(start, stop)
    return search_critical_pitch(build_equations(case, **settings), start, stop, band=band,
                                 min_growth=min_growth)


# The names of earlier versions, kept in this module only: at the top of the package they
# would hide the modules hingeless.analyses.equilibrium and hingeless.analyses.stability.
equilibrium = equilibrium_at
stability = stability_at
