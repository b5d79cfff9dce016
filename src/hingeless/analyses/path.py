"""The continuation along θ, written once: a request generator of full continuation steps.

:func:`continuation_steps` yields one :class:`~hingeless.analyses.requests.ContinuationStep`
per pitch, each from the last three solutions (between two solved anchors: from those, the
steps there asked at once), and returns a :class:`~hingeless.analyses.continuation.PathResult`
(where a step fails: the records before it, or before its round of steps asked at once,
``success`` False). The θ sweep of one case point after point is this generator on the
one-point engine (:func:`sequential_path`); the naming carries the roots along the same
generator from θ = 0 (:func:`hingeless.analyses.naming.label_roots_steps`), so its continuation
is the sweep's, on either engine.
"""

from __future__ import annotations

from ..errors import ConvergenceError
from ..model.equations import BladeEquations
from .continuation import PathResult
from .requests import ContinuationStep, Together, TrackingStep, solve

__all__ = ["continuation_steps", "sequential_path"]


def continuation_steps(equations: BladeEquations, thetas, history=(), anchors=(), *,
                       records: bool = True):
    """Full analyses along ``thetas``, each step continued from the last solutions, as a
    generator of :class:`~hingeless.analyses.requests.ContinuationStep` requests
    (:class:`~hingeless.analyses.requests.TrackingStep` without ``records``).

    Parameters
    ----------
    equations : BladeEquations
    thetas : sequence of float
        Pitch angles in the order to visit them [rad].
    history : sequence of Stability
        Up to three solved neighbours of the first pitch, oldest first.
    anchors : sequence of Stability, optional
        Points of the same path solved already (with equilibrium, tangent and static
        Jacobian: light analyses will do), ascending in θ: a step between two of them
        starts from the nearest one on either side (the cubic Hermite interpolation and
        the Jacobian interpolated linearly) instead of from the last steps, so the steps
        between anchors need none of each other and are asked at once
        (:class:`~hingeless.analyses.requests.Together`: one round for all of them).
    records : bool
        The steps' analyses with their root records (False: without, ``roots`` empty;
        the equilibria, eigenvalues and modes the same).

    Returns
    -------
    PathResult
        Its records the :class:`~hingeless.analyses.linear.Stability` of each pitch solved;
        a step whose answer raises a :class:`~hingeless.errors.ConvergenceError` (after the
        step halving of :func:`~hingeless.analyses.continuation.continue_equilibrium`) ends
        the path there (a round of steps asked at once: before that round).
    """
    out = []
    request = ContinuationStep if records else TrackingStep
    history = list(history)[-3:]
    thetas = list(thetas)
    k = 0
    while k < len(thetas):
        # The steps with anchors on either side start from those alone, so they are asked
        # at once, in one round (Together); the others from the last solutions, one by one.
        together = []
        while k + len(together) < len(thetas):
            theta = thetas[k + len(together)]
            below = [a for a in anchors if a.theta < theta]
            above = [a for a in anchors if a.theta > theta]
            if not (below and above):
                break
            together.append(request(equations, theta, (below[-1], above[0])))
        try:
            if together:
                made = list((yield Together(tuple(together))))
            else:
                made = [(yield request(equations, thetas[k], tuple(history)))]
        except ConvergenceError as error:
            return PathResult.failed(out, error)
        out += made
        history = (history + made)[-3:]
        k += len(made)
    return PathResult(out)


def sequential_path(equations: BladeEquations, thetas, history=()) -> PathResult:
    """:func:`continuation_steps` on the one-point engine: the sequential form of
    :func:`hingeless.analyses.segments.sweep` (``segments=1``)."""
    return solve(continuation_steps(equations, thetas, history))
