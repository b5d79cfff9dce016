"""One case's θ sweep: point after point, or its path cut into segments carried in lockstep.

:func:`sweep` (``hingeless.stability.sweep``) continues one case along a sequence of pitch
angles. A θ sweep is a sequence of continuation steps, each from the solutions before it, so
one case cannot be batched across its points as a grid is; cut into segments
(:func:`segment_path`), the segments are the points of one lockstep stack
(:class:`hingeless.analyses.lockstep.LockstepPath`), each continued along its own θ, and each
seam checked to continue the branch of the segment before it. The paths return a
:class:`~hingeless.analyses.continuation.PathResult`; :func:`sweep` raises from it.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConvergenceError
from ..model.equations import BladeEquations
from ..validation import check_segments
from .continuation import PathResult, continue_equilibrium
from .path import sequential_path
from .linear import Stability, analyze
from .lockstep import LockstepPath
from .requests import ContinuationStep

__all__ = ["sweep", "sweep_path", "segment_sweep", "segment_path", "segment_count",
           "SEGMENT_POINTS", "MAX_SEGMENTS", "SAME_BRANCH"]


def sweep(equations: BladeEquations, thetas, *, start: Stability | None = None,
          history=None, segments: int | None = None) -> list:
    """Equilibrium and stability along a sequence of pitch angles, by continuation.

    Each Newton solve starts from a polynomial extrapolation of the last solutions and the
    exact static Jacobian of the last linearization, so a point costs about one
    linearization, one eigen-analysis and a few residual evaluations. A long sweep is cut
    into segments carried in lockstep, each segment checked to continue the one before it
    (:func:`segment_path`): the same records to Newton's tolerance, at a fraction of the
    cost.

    Parameters
    ----------
    equations : BladeEquations
    thetas : sequence of float
        Pitch angles in the order to visit them [rad].
    start : Stability, optional
        A solved neighbour to continue from.
    history : list of Stability, optional
        Up to three solved neighbours, oldest first (instead of ``start``).
    segments : int, optional
        Segments to cut the sweep into (1: point after point); by default about one per
        six points (:func:`segment_count`).

    Returns
    -------
    list of Stability

    Raises
    ------
    ConvergenceError
        Where a step fails (after the step halving of
        :func:`~hingeless.analyses.continuation.continue_equilibrium`); its ``reached``
        holds the records solved before it, in the order of ``thetas``
        (:func:`sweep_path` returns them instead of raising).
    """
    return sweep_path(equations, thetas, start=start, history=history,
                      segments=segments).unwrap()


def sweep_path(equations: BladeEquations, thetas, *, start: Stability | None = None,
               history=None, segments: int | None = None) -> PathResult:
    """:func:`sweep` as a :class:`~hingeless.analyses.continuation.PathResult`: the records,
    and where a step fails, ``success`` False, the failure's message and pitch (no
    exception)."""
    if history is None:
        history = [] if start is None else [start]
    history = list(history)[-3:]
    thetas = np.atleast_1d(np.asarray(thetas, dtype=float))
    segments = check_segments(segments)
    if segments is None:
        segments = segment_count(equations, len(thetas))
    if segments > 1:
        return segment_path(equations, thetas, history, segments)
    return sequential_path(equations, thetas, history)


SEGMENT_POINTS = 6
"""Points per segment (about) of a one-case θ sweep cut into segments (:func:`segment_sweep`)."""

MAX_SEGMENTS = 16
"""Most segments of one θ sweep carried in lockstep."""

SAME_BRANCH = 1e-7
"""Largest difference, relative to max(1, |z|), between a segment's first equilibrium and
the continuation from the previous segment's end for the two to be one branch [-]."""


def segment_count(equations: BladeEquations, points: int) -> int:
    """Segments :func:`segment_sweep` cuts a θ sweep of ``points`` pitches into (1: the
    sweep is sequential): about :data:`SEGMENT_POINTS` each, at most :data:`MAX_SEGMENTS`."""
    return int(min(MAX_SEGMENTS, max(1, points // SEGMENT_POINTS)))


def segment_sweep(equations: BladeEquations, thetas, history=(), segments: int = 2) -> list:
    """:func:`sweep` of one case, its θ path cut into ``segments`` segments carried in
    lockstep: the records of :func:`segment_path`, or its
    :class:`~hingeless.errors.ConvergenceError` (``PathResult.unwrap``)."""
    return segment_path(equations, thetas, history, segments).unwrap()


def segment_path(equations: BladeEquations, thetas, history=(),
                 segments: int = 2) -> PathResult:
    """:func:`sweep` of one case, its θ path cut into ``segments`` consecutive segments
    carried in lockstep.

    A θ sweep is a sequence of continuation steps, each from the solutions before it, so
    one case cannot be batched across its points as a grid is. Cut into segments, it can:
    the first segment continues from ``history`` (or the undeformed blade), every other
    one from the undeformed blade at its first pitch, as a sweep that started there would,
    and the segments step together, each step one batched Newton, one jet pass and one
    stacked eigen-analysis for all of them (:meth:`LockstepPath._steps`).

    The sweep must stay the continuation of one branch. After the batch, each segment's
    first equilibrium is compared with the continuation step from the end of the segment
    before it (one single-point Newton from the Hermite predictor, the step the sequential
    sweep makes there); where they differ by more than :data:`SAME_BRANCH` (another branch,
    or a point the batch could not solve), the segment is recomputed by the sequential
    continuation from that end. A step that fails there ends the path where the sequential
    sweep ends. So the records are the sequential sweep's to Newton's tolerance (equilibria
    solved from other starts: measured ≤ 1e-12 on the eigenvalues).

    Parameters
    ----------
    equations : BladeEquations
    thetas : sequence of float
        Pitch angles in the order to visit them [rad].
    history : sequence of Stability
        Up to three solved neighbours of the first pitch, oldest first.
    segments : int
        Number of segments (≥ 2).

    Returns
    -------
    PathResult
        Its records the :class:`~hingeless.analyses.linear.Stability` of each pitch, as the
        sequential path (:func:`~hingeless.analyses.path.sequential_path`) returns
        them; where that path fails, the records before the failure.
    """
    thetas = [float(t) for t in thetas]
    bounds = np.linspace(0, len(thetas), segments + 1).round().astype(int)
    parts = [thetas[a:b] for a, b in zip(bounds[:-1], bounds[1:]) if b > a]
    count = len(parts)
    path = LockstepPath([equations] * count)
    records = [[] for _ in range(count)]
    broken = [False] * count
    first = list(history)[-3:]
    for j in range(max(len(part) for part in parts)):
        active = [k for k in range(count) if not broken[k] and j < len(parts[k])]
        histories = [records[k][-3:] if j else (first if k == 0 else []) for k in active]
        pitches = [parts[k][j] for k in active]
        starts = [path._start(k, t, h) for k, t, h in zip(active, pitches, histories)]
        made = path._steps(active, pitches, starts, ContinuationStep)
        for k, theta, h, record in zip(active, pitches, histories, made):
            if record is None:  # the batched Newton failed: the single-point step
                if k:  # its segment is redone from the one before (below)
                    broken[k] = True
                    continue
                try:
                    record = analyze(equations, continue_equilibrium(equations, theta, h))
                except ConvergenceError as error:  # where the sequential sweep fails
                    return PathResult.failed(records[0], error)
            records[k].append(record)
    # The continuation steps across the seams, batched: segment k's first pitch from the
    # end of segment k - 1.
    seams = [k for k in range(1, count) if not broken[k]]
    z, _, _, ok = path.solve(seams, [parts[k][0] for k in seams],
                             [path._start(k, parts[k][0], records[k - 1][-3:]) for k in seams])
    for k, zk, good in zip(seams, z, ok):
        broken[k] = not (good and _same_branch(zk, records[k][0].equilibrium))
    redone = [False] * count
    for k in range(1, count):
        end = records[k - 1][-3:]
        before = [r for part in records[:k] for r in part]
        if redone[k - 1] and not broken[k]:  # its seam moved: the step again, alone
            try:
                check = continue_equilibrium(equations, parts[k][0], end)
            except ConvergenceError as error:  # where the sequential sweep fails
                return PathResult.failed(before, error)
            broken[k] = not _same_branch(np.append(check.coordinates, check.inflow),
                                         records[k][0].equilibrium)
        if broken[k]:
            redo = sequential_path(equations, parts[k], end)
            if not redo.success:  # where the sequential sweep fails
                return PathResult.failed(before + redo.records, redo.failure)
            records[k] = redo.records
            redone[k] = True
    return PathResult([record for part in records for record in part])


def _same_branch(z, equilibrium) -> bool:
    """True when the state z = (q, λ) and the equilibrium agree to :data:`SAME_BRANCH`."""
    other = np.append(equilibrium.coordinates, equilibrium.inflow)
    return bool(np.max(np.abs(z - other)) <= SAME_BRANCH * max(1.0, np.max(np.abs(z))))
