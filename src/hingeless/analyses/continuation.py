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

from ..model.equations import BladeEquations
from .equilibrium import Equilibrium, PathResult, solve_equilibria
from .linear import Stability, light_analysis

__all__ = ["PathResult", "continue_equilibrium", "predict_jacobian", "LIGHT_JACOBIAN_ORDER",
           "light_step"]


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
        out = 0.0
        for i, a in enumerate(points):
            weight = 1.0
            for j, b in enumerate(points):
                if j != i:
                    weight *= (theta - b.theta) / (a.theta - b.theta)
            out = out + weight * a.static_jacobian
        return out
    if len(history) > 1 and history[-1].theta != history[-2].theta:
        ratio = (theta - history[-1].theta) / (history[-1].theta - history[-2].theta)
        jacobian = jacobian + ratio * (jacobian - history[-2].static_jacobian)
    return jacobian


LIGHT_JACOBIAN_ORDER = 2
"""Order of the Jacobian extrapolation of the θ_crit scan's steps (:func:`light_step`):
its strides are long, where the linear one makes Newton slow."""


def light_step(equations: BladeEquations, theta: float, history) -> Stability:
    """One eigenvalues-only continuation step: the equilibrium at θ continued from
    ``history`` (:func:`continue_equilibrium`, the Jacobian extrapolated with
    :data:`LIGHT_JACOBIAN_ORDER`) and its light analysis
    (:func:`~hingeless.analyses.linear.light_analysis`)."""
    return light_analysis(equations, continue_equilibrium(
        equations, theta, history, jacobian_order=LIGHT_JACOBIAN_ORDER))
