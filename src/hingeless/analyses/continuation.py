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

from dataclasses import dataclass, field

from ..errors import ConvergenceError
from ..model.equations import BladeEquations
from .equilibrium import Equilibrium, solve_equilibria
from .linear import Stability, light_analysis

__all__ = ["PathResult", "continue_equilibrium", "predict_jacobian", "LIGHT_JACOBIAN_ORDER",
           "light_step"]


@dataclass(frozen=True)
class PathResult:
    """A continuation along θ: its records, whether it reached the end, and where it
    stopped (as :class:`scipy.integrate.OdeResult` reports an integration).

    Attributes
    ----------
    records : list
        The results solved, in the order of the path (all of them when ``success``).
    success : bool
        True when every step of the path was solved.
    message : str
        Empty on success; else the failed step's message.
    stopped_at : float or None
        The pitch of the step that failed [rad] (None on success).
    failure : ConvergenceError or None
        The failed step's error, as its solver raised it.
    """

    records: list
    success: bool = True
    message: str = ""
    stopped_at: float | None = None
    failure: ConvergenceError | None = field(default=None, repr=False)

    @classmethod
    def failed(cls, records, failure: ConvergenceError) -> "PathResult":
        """The path that solved ``records`` and stopped at ``failure``."""
        return cls(list(records), False, str(failure), failure.theta, failure)

    def error(self, reached=None) -> ConvergenceError:
        """The user's :class:`~hingeless.errors.ConvergenceError` of a failed path: the
        failed step's message, pitch, residual and iterations, ``reached`` the records
        (or ``reached``, e.g. the records placed at the pitches asked for)."""
        failure = self.failure
        error = ConvergenceError(self.message, theta=failure.theta, residual=failure.residual,
                                 iterations=failure.iterations)
        error.reached = list(self.records if reached is None else reached)
        return error

    def unwrap(self) -> list:
        """The records; raises :meth:`error` when the path failed."""
        if not self.success:
            raise self.error() from self.failure
        return self.records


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
