"""Continuation in θ of one case: the step from solved neighbours and the sequential path.

A step continues the equilibrium to a new θ from up to three solved neighbours (the cubic
Hermite predictor and the extrapolated static Jacobian, :func:`continue_equilibrium`) and
analyses it there, fully (:func:`hingeless.analyses.linear.analyze`) or eigenvalues only
(:func:`light_step`). A path of steps (:mod:`hingeless.analyses.path`) returns a
:class:`PathResult`, which says where the path stopped instead of raising: callers at the
edge (:func:`hingeless.analyses.segments.sweep`, the case-level functions of
:mod:`hingeless.analyses.analysis`) raise the user's :class:`~hingeless.errors.ConvergenceError`
from it (:meth:`PathResult.error`).
"""

from __future__ import annotations

import numpy as np

from ..errors import ConvergenceError
from ..model.equations import BladeEquations
from .equilibrium import (Equilibrium, PathResult, hermite_extrapolation,
                          lagrange_extrapolation, predict, solve_equilibria,
                          solve_equilibrium)
from .linear import Stability, light_analysis

__all__ = ["PathResult", "continue_equilibrium", "predict_jacobian", "LIGHT_JACOBIAN_ORDER",
           "light_step", "reference_start", "reference_errors", "start_kind", "common_starts",
           "states_of"]


def continue_equilibrium(equations: BladeEquations, theta: float, history, *,
                         jacobian_order: int = 1) -> Equilibrium:
    """Equilibrium at θ continued from up to three solved neighbours, oldest first.

    The neighbours are any objects with ``theta``, ``equilibrium`` and ``static_jacobian``
    (and optionally ``tangent``; a :class:`Stability`, for example). The start is the
    cubic Hermite extrapolation through the last two solutions and their exact tangents
    (Lagrange through the solutions where tangents are missing) and their static Jacobian
    extrapolated in θ (:func:`predict_jacobian`, linearly by default; see ``_newton``).
    """
    return solve_equilibria(
        equations, [theta], history=[st.equilibrium for st in history],
        jacobian=predict_jacobian(theta, history, jacobian_order),
        tangents=[getattr(st, "tangent", None) for st in history],
    )[0]


def predict_jacobian(theta: float, history, order: int = 1):
    """The static Jacobian at θ extrapolated from the neighbours' (oldest first): Lagrange
    through the last ``order + 1`` of them with distinct pitches (order 1: linear through
    the last two; order 2: quadratic through the last three, where there are three),
    the last one's alone with one; None with none."""
    if not history:
        return None
    jacobian = history[-1].static_jacobian
    if order >= 2 and len(history) >= 3 and len({st.theta for st in history[-3:]}) == 3:
        points = history[-3:]
        return lagrange_extrapolation(theta, [st.theta for st in points],
                                      [st.static_jacobian for st in points])
    if len(history) > 1 and history[-1].theta != history[-2].theta:
        ratio = (theta - history[-1].theta) / (history[-1].theta - history[-2].theta)
        jacobian = jacobian + ratio * (jacobian - history[-2].static_jacobian)
    return jacobian


LIGHT_JACOBIAN_ORDER = 2
"""Order of the Jacobian extrapolation of the θ_crit scan's steps (:func:`light_step`):
its strides are long, where the linear one makes Newton slow."""


def reference_start(theta: float, history, references, known=None, prediction=None):
    """Newton's start at θ from ``history`` corrected by nearby points' (a θ_crit map's
    solved neighbours): (z, static Jacobian).

    The start of :func:`continue_equilibrium` (the cubic Hermite predictor of
    :func:`~hingeless.analyses.equilibrium.predict` and the Jacobian extrapolated with
    :data:`LIGHT_JACOBIAN_ORDER`) misses the solution by an error that a nearby point's
    path, extrapolated from the same pitches, misses its own by nearly as much: the
    error changes with the points' parameters as smoothly as the paths do. So each
    reference's error, its solution at θ less its own prediction there, is added to this
    point's prediction, averaged over the references:

        z(θ) ≈ P[z](θ) + mean_r (z_r(θ) − P[z_r](θ)),

    and likewise the static Jacobian. The predictors being linear in the data, this is
    the neighbour's solution plus the two paths' difference extrapolated. On the 12 × 12
    map of ``seed-eq15`` over ``lambda_lag`` × ``kappa``, over strides of 6 to 15 grid
    steps, it misses by 4e-5 to 1e-4 (medians, with one to four references) where the
    prediction alone misses by 2.5e-3 to 3.6e-2, and the Jacobian by 1e-5 to 4e-4 of its
    largest entry against 4e-3 to 9e-3.

    A reference whose error is larger than this point's own predicted step (the
    prediction less the last solution, in the 2-norm) is not a correction but another
    path: a neighbour whose continuation reached another equilibrium, or one past a fold
    that this point has not reached. Then there is no reference start (None) and Newton
    starts from the prediction alone, as without references. (On that 12 × 12 map the
    largest reference error is 0.57 of the step.)

    Parameters
    ----------
    theta : float
        Target pitch [rad].
    history : sequence
        This point's solved neighbours along θ, oldest first (objects with ``theta``,
        ``equilibrium``, ``static_jacobian`` and ``tangent``: a light
        :class:`~hingeless.analyses.linear.Stability`).
    references : sequence of tuples
        Per nearby point its solution at θ, then its solutions at the pitches of
        ``history``, in the same order.
    known : dict, optional
        Each reference's error (of z, its 2-norm, of the Jacobian) by θ and the reference's
        results, kept for the next point that refers to the same (a map point's
        neighbour is the reference of up to four points, often along the same grid
        points): the same numbers, made once. The dict holds the results it is keyed by.
    prediction : tuple, optional
        (z, static Jacobian) predicted from ``history`` at θ, made already (the lockstep
        engine's, for many points at once, with this function's arithmetic); default
        made here.

    Returns
    -------
    tuple or None
        (z, static Jacobian), or None where a reference's error exceeds the step.
    """
    if prediction is None:
        prediction = (_prediction(theta, history),
                      predict_jacobian(theta, history, LIGHT_JACOBIAN_ORDER))
    z, jacobian = prediction
    step = np.linalg.norm(z - _state(history[-1]))
    z_error, jacobian_error = 0.0, 0.0
    for reference in references:
        error, size, jacobian_miss = _reference_error(theta, reference, known)
        if not size <= step:
            return None
        z_error = z_error + error
        jacobian_error = jacobian_error + jacobian_miss
    count = len(references)
    return z + z_error / count, jacobian + jacobian_error / count


def _reference_error(theta, reference, known):
    """(z_r(θ) − P[z_r](θ), its 2-norm, J_r(θ) − P[J_r](θ)) of one reference of
    :func:`reference_start`, from ``known`` where it is there (the results compared by
    identity), else made and kept there."""
    made = known_reference_error(theta, reference, known)
    if made is not None:
        return made
    at, *along = reference
    error = _state(at) - _prediction(theta, along)
    made = (error, np.linalg.norm(error),
            at.static_jacobian - predict_jacobian(theta, along, LIGHT_JACOBIAN_ORDER))
    remember_reference_error(theta, reference, known, made)
    return made


def known_reference_error(theta, reference, known):
    """The error of the reference ``reference`` at θ that ``known`` holds
    (:func:`reference_start`).

    Parameters
    ----------
    theta : float
        The step's pitch [rad].
    reference : tuple
        A nearby point's solved results at θ and along the step's history.
    known : dict or None
        The errors kept (:func:`remember_reference_error`).

    Returns
    -------
    tuple or None
        (error, its 2-norm, Jacobian error), kept for these very result objects; None
        where none is kept.
    """
    hit = None if known is None else known.get(_reference_key(theta, reference))
    if hit is not None and all(a is b for a, b in zip(hit[0], reference)):
        return hit[1]
    return None


def remember_reference_error(theta, reference, known, made) -> None:
    """Keep the error of the reference ``reference`` at θ for :func:`reference_start`
    (made with :func:`_reference_error`'s arithmetic; the lockstep engine makes a round's
    at once, :func:`reference_errors`).

    Parameters
    ----------
    theta, reference
        As :func:`known_reference_error` takes them.
    known : dict or None
        Where to keep it (None: nowhere).
    made : tuple
        (error, its 2-norm, Jacobian error).
    """
    if known is not None:
        known[_reference_key(theta, reference)] = (tuple(reference), made)


def _reference_key(theta, reference) -> tuple:
    """The key of a reference's error at θ in ``known``: θ and its results' identities
    (kept with the results themselves, so that a reused id cannot match)."""
    return (theta,) + tuple(id(result) for result in reference)


def _state(result) -> np.ndarray:
    """z = (q, λ) of a solved result (``np.append(coordinates, inflow)``'s array)."""
    equilibrium = result.equilibrium
    coordinates = equilibrium.coordinates
    z = np.empty(coordinates.shape[-1] + 1)
    z[:-1] = coordinates
    z[-1] = equilibrium.inflow
    return z


def _prediction(theta, history) -> np.ndarray:
    """:func:`~hingeless.analyses.equilibrium.predict` at θ from solved results."""
    return predict(theta, [r.theta for r in history], [_state(r) for r in history],
                   [getattr(r, "tangent", None) for r in history])


def light_step(equations: BladeEquations, theta: float, history,
               references=()) -> Stability:
    """One eigenvalues-only continuation step: the equilibrium at θ continued from
    ``history`` (:func:`continue_equilibrium`, the Jacobian extrapolated with
    :data:`LIGHT_JACOBIAN_ORDER`) and its light analysis
    (:func:`~hingeless.analyses.linear.light_analysis`). With ``references`` (solutions
    of nearby points, :func:`reference_start`) Newton starts from the prediction they
    correct, and only if it does not converge from there by the continuation from
    ``history`` (also where :func:`reference_start` refuses them)."""
    start = reference_start(theta, history, references) if references and history else None
    if start is not None:
        z, jacobian = start
        try:
            return light_analysis(equations, solve_equilibrium(
                equations, theta, coordinates=z[:-1], inflow=z[-1], jacobian=jacobian))
        except ConvergenceError:
            pass
    return light_analysis(equations, continue_equilibrium(
        equations, theta, history, jacobian_order=LIGHT_JACOBIAN_ORDER))


def states_of(equilibria) -> np.ndarray:
    """The states z = (q, λ) of equilibria as rows: each row what
    ``np.append(e.coordinates, e.inflow)`` makes, without its per-row calls.

    Parameters
    ----------
    equilibria : sequence of Equilibrium
        P solved equilibria of one size n (at least one).

    Returns
    -------
    ndarray, shape (P, n + 1)
        Generalized coordinates q [-] and the inflow λ [ΩR] of each.
    """
    out = np.empty((len(equilibria), equilibria[0].coordinates.shape[-1] + 1))
    out[:, :-1] = [e.coordinates for e in equilibria]
    out[:, -1] = [e.inflow for e in equilibria]
    return out


class _Along:
    """A reference of a step at θ as :func:`common_starts` reads a request: its path
    (``history``, the results after its solution at θ)."""

    def __init__(self, theta, reference):
        self.theta, self.reference, self.history = theta, reference, reference[1:]


def start_kind(history, jacobian_order) -> int | None:
    """Which common start of :meth:`hingeless.analyses.lockstep.LockstepPath._starts` (and
    :func:`reference_errors`) a step from ``history`` takes.

    Parameters
    ----------
    history : sequence
        The step's solved neighbours, oldest first (objects with ``theta`` [rad] and,
        where known, ``tangent``).
    jacobian_order : int
        The order of the static Jacobian's extrapolation in θ (:func:`predict_jacobian`).

    Returns
    -------
    int or None
        3: three solved steps at three pitches, the last two with tangents, and
        ``jacobian_order`` 2; 2: two at two pitches, both with tangents; 1: one with its
        tangent; None: none of these (the step's start is made on its own).
    """
    count = len(history)
    if not 1 <= count <= 3 or (count == 3 and jacobian_order != 2):
        return None
    if any(getattr(step, "tangent", None) is None for step in history[-2:]):
        return None
    return count if len({step.theta for step in history}) == count else None


def common_starts(kind, requests) -> tuple:
    """The Newton starts of the requests of one common kind of :func:`start_kind`, each row
    the arithmetic of :func:`~hingeless.analyses.equilibrium.predict` and
    :func:`~hingeless.analyses.continuation.predict_jacobian` for its own request: kind 3
    the cubic Hermite step through the last two and the quadratic Jacobian through the
    three; kind 2 the cubic Hermite step and the Jacobian linear in θ,
    J₁ + (θ − θ₁)/(θ₁ − θ₀) (J₁ − J₀); kind 1 the Taylor step z₀ + (θ − θ₀) z₀' and the
    Jacobian J₀.

    Parameters
    ----------
    kind : int
        1, 2 or 3 (:func:`start_kind` of every request's ``history``).
    requests : sequence
        P continuation steps (objects with ``theta`` [rad] and ``history``: solved results
        with ``theta``, ``equilibrium``, ``tangent`` and ``static_jacobian``).

    Returns
    -------
    z : ndarray, shape (P, n + 1)
        The predicted states (q, λ).
    jacobians : ndarray, shape (P, n + 1, n + 1)
        The extrapolated static Jacobians.
    """
    theta = np.array([r.theta for r in requests], dtype=float)
    last = kind - 1
    if kind == 1:
        pitch = np.array([r.history[0].theta for r in requests], dtype=float)
        state = states_of([r.history[0].equilibrium for r in requests])
        tangent = np.stack([r.history[0].tangent for r in requests])
        z = state + (theta - pitch)[:, None] * tangent
        return z, np.stack([r.history[0].static_jacobian for r in requests])
    pitches = np.array([[step.theta for step in r.history] for r in requests])
    z = hermite_extrapolation(
        theta, pitches[:, last - 1], pitches[:, last],
        states_of([r.history[last - 1].equilibrium for r in requests]),
        np.stack([r.history[last - 1].tangent for r in requests]),
        states_of([r.history[last].equilibrium for r in requests]),
        np.stack([r.history[last].tangent for r in requests]))
    jacobians = [np.stack([r.history[i].static_jacobian for r in requests])
                 for i in range(kind)]
    if kind == 3:
        return z, lagrange_extrapolation(theta, list(pitches.T), jacobians)
    ratio = (theta - pitches[:, 1]) / (pitches[:, 1] - pitches[:, 0])
    return z, jacobians[1] + ratio[:, None, None] * (jacobians[1] - jacobians[0])


def reference_errors(requests, known) -> None:
    """Keep in ``known`` the errors of the references of ``requests`` (continuation steps
    at their θ) that :func:`reference_start` will ask it for and it lacks, made at once
    where their paths are of one common kind (:func:`start_kind` of
    :data:`LIGHT_JACOBIAN_ORDER`: :func:`common_starts` is then ``_reference_error``'s
    prediction row by row, bit for bit; each norm :func:`numpy.linalg.norm` of its own
    row); the others are left to ``_reference_error``.

    Parameters
    ----------
    requests : sequence
        Objects with ``theta`` [rad] and ``references`` (as :func:`reference_start` takes
        them; none: nothing to make).
    known : dict
        The errors kept (:func:`reference_start`'s ``known``).
    """
    kinds, seen = {}, set()
    for request in requests:
        for reference in getattr(request, "references", ()):
            key = _reference_key(request.theta, reference)
            if key in seen or known_reference_error(request.theta, reference,
                                                    known) is not None:
                continue
            seen.add(key)
            kind = start_kind(reference[1:], LIGHT_JACOBIAN_ORDER)
            if kind is not None:
                kinds.setdefault(kind, []).append(_Along(request.theta, reference))
    for kind, mine in kinds.items():
        if len(mine) < 2:
            continue
        z, jacobian = common_starts(kind, mine)
        error = states_of([a.reference[0].equilibrium for a in mine]) - z
        misses = np.stack([a.reference[0].static_jacobian for a in mine]) - jacobian
        for g, along in enumerate(mine):
            row = error[g].copy()  # an array of its own, as _reference_error's
            remember_reference_error(along.theta, along.reference, known,
                                     (row, np.linalg.norm(row), misses[g]))
