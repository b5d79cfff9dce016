"""The θ scan of the critical pitch: the first counted unstable root on a pitch grid.

:func:`scan_crossing` (and its generator, :func:`_scan_steps`) steps along the grid by
eigenvalues-only results, follows the roots from step to step by optimal assignment
(:func:`~hingeless.analyses.tracking.match_roots`) and brackets the first counted unstable
root; it strides over grid points where a bound on every root's real part allows: the
one-point scan's rule (:func:`_stride`, :data:`MAX_STRIDE`) or a θ_crit map point's
(:class:`MapScan`: :func:`_map_stride`, the neighbours' references, landings and first
steps). :func:`hingeless.analyses.critical.critical_steps` drives it and refines the
crossing.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from dataclasses import dataclass, field

import numpy as np

from .equilibrium import continuation_path
from .linear import UNSTABLE_TOLERANCE
from .requests import drive
from .tracking import match_roots, predict_roots

__all__ = ["ScanResult", "scan_crossing", "MapScan", "references_at", "MAX_STRIDE",
           "MAP_STRIDE", "MAP_GROWTH", "MAP_REACH", "MAP_PASSED"]


def _margin(values, band, min_growth):
    """min(Re s − min_growth, ω − low, high − ω): positive exactly for the counted unstable
    roots (with the band, also continuous in θ, for the refinement)."""
    values = np.asarray(values)
    margin = values.real - min_growth
    if band is not None:
        omega = np.abs(values.imag)
        margin = np.minimum(margin, np.minimum(omega - band[0], band[1] - omega))
    return margin


MAX_STRIDE = 5
"""Most grid steps of :func:`~hingeless.analyses.critical.search_critical_pitch`'s scan in
one step (:func:`scan_crossing`)."""


def _stride(thetas, position, values, rates, max_stride):
    """Grid steps to the next scan point: the most (up to ``max_stride``) for which every
    root is stable now and, moving at twice its last rate, stays so up to the new point;
    one where any root is unstable, near Re s = 0 or without a known rate (the map's rule,
    :func:`_map_stride`, without the curvature)."""
    return _map_stride(thetas, position, values, rates, None, max_stride)


MAP_STRIDE = 15
"""Most grid steps in one step of a map point's scan (:class:`MapScan`): on the 12 × 12 and
40 × 40 maps of ``seed-eq15`` over ``lambda_lag`` × ``kappa`` strides of 10, 15 and 20 give
the crossings of the one-point scan; 20 makes the batched Newton fail more often (25
single-point steps on the 40 × 40 map against 12) for 6 % fewer analyses."""

MAP_GROWTH = 10
"""Most times the last step's grid steps that a map point's scan takes next (the
equilibrium's predictor extrapolates from the last steps: 0.01 → 0.21 rad from θ = 0 and
0.01 leaves Newton a residual of 0.3–0.5, which it does not reduce)."""

MAP_REACH = 2
"""Most times ``max_stride`` grid steps in one step of a map point's scan to a grid point
its solved neighbours visited along with every grid point of the step's history (its
Newton then starts from their references, :func:`references_at`, so neither
``max_stride`` nor :data:`MAP_GROWTH`, which are there for the predictor alone, caps it;
the stride bound of :func:`_map_stride` does)."""


@dataclass(frozen=True)
class MapScan:
    """The scan rule of a point of a θ_crit map
    (:func:`~hingeless.analyses.critical.critical_steps` with ``map_scan``).

    It differs from the one-point scan's in three ways. The stride (:func:`_map_stride`)
    takes each root's curvature into account besides its rate, so it can be longer
    (``max_stride``, default :data:`MAP_STRIDE`, and at most :data:`MAP_GROWTH` times the
    last step); a stride whose end finds a root newly unstable goes back and visits each
    grid point it skipped, as the one-point scan does (the bound proved wrong there, so no
    stride inside it is trusted); and it never strides over a *landing*: a grid point
    where a solved neighbour of the map found its crossing (the two ends of the
    neighbour's bracket, :func:`~hingeless.analyses.critical.landings_of`), so that a root
    that turns unstable there at the neighbour is looked at there.

    Its continuation steps start where they can from the neighbours' solutions
    (``neighbours``): at a grid point that a neighbour solved, as well as every grid point
    of the step's history, Newton starts from the point's own prediction plus the
    neighbour's own prediction error there (its solution less its prediction from the same
    grid points, :func:`~hingeless.analyses.continuation.reference_start`), which over a
    long stride is far closer than the prediction alone. The solution is the same (to
    Newton's tolerance), and so is the scan.

    With ``neighbours`` its stride may be up to :data:`MAP_REACH` times ``max_stride``
    onto a grid point a neighbour solved along with the step's history, by the same bound,
    passing over at most :data:`MAP_PASSED` of that neighbour's solved grid points
    (:func:`_referenced_stride`). ``max_stride`` 1 visits every grid point all the same.

    Attributes
    ----------
    max_stride : int
        Most grid steps in one scan step from the point's own data (:data:`MAP_REACH`
        times that onto a neighbour's solved grid point).
    landings : tuple of int
        Grid indices the scan must visit (its neighbours' brackets).
    neighbours : tuple of dict
        The solved neighbours' scan results by grid index (their
        :attr:`ScanResult.solved`).
    """

    max_stride: int = MAP_STRIDE
    landings: tuple = ()
    neighbours: tuple = field(default=(), compare=False, repr=False)


def _map_stride(thetas, position, values, rates, bends, max_stride):
    """Grid steps to the next point of a map point's scan: the most (up to
    ``max_stride``) for which every root stays stable up to the new point when it moves at
    twice its last rate and bends at twice its last curvature,
    Re s + 2 max(ρ, 0) Δθ + max(κ, 0) Δθ² < −:data:`UNSTABLE_TOLERANCE` (ρ its rate over
    the last step, κ the change of the rate over the last two steps per unit θ, 0 while
    unknown; ``bends`` None: no curvature term); one where any root is unstable, near
    Re s = 0 or without a known rate (:func:`_map_strides` of one cap)."""
    return _map_strides(thetas, position, values, rates, bends, (max_stride,))[0]


def _map_strides(thetas, position, values, rates, bends, caps) -> tuple:
    """:func:`_map_stride` for each of the caps ``caps`` (most grid steps), the bound made
    once for all of them: first at each cap's longest stride (to the end of the grid at
    most); where that is not safe for every cap, at every stride from 2 to the longest
    cap at once (one array), each cap's answer then the longest safe stride up to it. A
    stride's bound is the same elementwise arithmetic as one stride's alone and each cap
    gets the first safe stride from its longest down, so the strides are those of a loop
    over the strides tried longest first, bit for bit."""
    values = np.asarray(values)
    if not values.size or not np.isfinite(rates).all():
        return (1,) * len(caps)
    real = values.real
    if real.max() >= -UNSTABLE_TOLERANCE:
        return (1,) * len(caps)
    left = len(thetas) - 1 - position
    tops = [min(cap, left) for cap in caps]
    tried = sorted({top for top in tops if top >= 2})
    if not tried:
        return (1,) * len(caps)
    rising = 2.0 * np.maximum(rates, 0.0)
    bending = None if bends is None else np.where(np.isfinite(bends),
                                                  np.maximum(bends, 0.0), 0.0)

    def safe_at(stride):
        """Whether every root's bound holds at the stride ``stride`` (grid steps)."""
        distance = thetas[position + stride] - thetas[position]
        bound = real + distance * rising
        if bending is not None:
            bound = bound + distance * distance * bending
        return bound.max() < -UNSTABLE_TOLERANCE

    if all(safe_at(top) for top in tried):  # the longest of each cap (the common case)
        return tuple(top if top >= 2 else 1 for top in tops)
    # Every stride at once (entry k: the stride k + 2), each row the arithmetic of safe_at.
    distance = thetas[position + 2:position + tried[-1] + 1] - thetas[position]
    bound = real + distance[:, None] * rising
    if bending is not None:
        bound = bound + (distance * distance)[:, None] * bending
    every = bound.max(axis=1) < -UNSTABLE_TOLERANCE
    out = []
    for top in tops:
        taken = np.flatnonzero(every[:top - 1]) if top >= 2 else ()
        out.append(int(taken[-1]) + 2 if len(taken) else 1)
    return tuple(out)


MAP_PASSED = 2
"""Most grid points a neighbour solved that a map point's referenced stride
(:func:`_referenced_stride`) passes over: where the neighbour's scan slowed down (its roots
nearer Re s = 0 or turning up), the point's does too, to at most three of the neighbour's
strides (on the 12 × 12 map of ``seed-eq15`` 1 gives 8.56 analyses per point, 2 gives
8.19; the same crossings)."""


def _referenced_stride(position, longest, stride, neighbours, keys, history):
    """The stride of a map point's scan (:func:`_scan_steps`) to the farthest grid point,
    up to ``longest`` grid steps (the longest the stride bound of :func:`_map_stride`
    allows within the reach), that the ``neighbours`` solved along with every grid point
    of ``history`` (so that the step's Newton starts from their references,
    :func:`references_at`), passing over at most :data:`MAP_PASSED` of that neighbour's
    solved grid points (``keys``: each neighbour's solved grid indices, ascending);
    ``stride`` (the scan's own) where there is none farther."""
    for candidate in range(longest, stride, -1):
        end = position + candidate
        for solved, indices in zip(neighbours, keys):
            if end not in solved:
                continue
            inside = bisect_left(indices, end) - bisect_right(indices, position)
            if inside <= MAP_PASSED and references_at((solved,), end, history):
                return candidate
    return stride


@dataclass
class ScanResult:
    """What the θ scan of :func:`scan_crossing` found.

    Attributes
    ----------
    first : object
        The result at the start of the range (an object with ``theta`` and
        ``eigenvalues``).
    at_start : ndarray of int
        Indices of its counted unstable roots.
    bracket : tuple or None
        (low, high, s_low, s_high): the results at the bracketing steps and the crossing
        root's values there; None when no counted root turned unstable.
    excluded : list of (float, object, int)
        (θ [rad], result, index) of each root the filters excluded while unstable, where it
        was first seen so.
    evaluations : int
        Results asked for.
    visited : list of float
        The pitch steps evaluated, in order [rad].
    solved : dict
        The map scan's (:class:`MapScan`) results by grid index (for the checks of
        :mod:`hingeless.analyses.critical_map`); empty for the one-point scan.
    """

    first: object
    at_start: np.ndarray
    bracket: tuple | None = None
    excluded: list = field(default_factory=list)
    evaluations: int = 0
    visited: list = field(default_factory=list)
    solved: dict = field(default_factory=dict)


def scan_crossing(thetas, evaluate, *, band=None, min_growth=0.0, max_stride=1,
                  map_scan=None):
    """Scan the pitch steps for the first counted unstable root (the matching and
    bracketing of :func:`~hingeless.analyses.critical.search_critical_pitch`, on any
    eigenvalue source).

    Parameters
    ----------
    thetas : sequence of float
        The scan's pitch steps (grid), ascending [rad].
    evaluate : callable
        ``evaluate(theta, index)`` → an object with ``eigenvalues`` and ``theta`` (index
        is the grid position).
    band, min_growth
        As :func:`~hingeless.analyses.critical.search_critical_pitch`.
    max_stride : int
        Most grid steps in one scan step. With more than 1 the scan skips grid points (up
        to ``max_stride - 1`` in a row) only where every root is stable (Re s below
        −:data:`UNSTABLE_TOLERANCE`) and, moving at twice its rate over the last step,
        stays so up to the next point; anywhere else (a root unstable, near Re s = 0, or
        new since the last step) it visits every grid point. A stride whose end finds a
        root newly unstable (counted or excluded) goes back and visits the grid points it
        skipped one by one, so each is found at its first unstable grid point, as by the
        scan of every grid point. 1: every grid point.
    map_scan : MapScan, optional
        The scan rule of a map point instead (``max_stride`` is then its own).

    Returns
    -------
    ScanResult
    """
    return drive(_scan_steps(thetas, band=band, min_growth=min_growth,
                             max_stride=max_stride, map_scan=map_scan),
                 lambda request: evaluate(*request))


def _scan_steps(thetas, *, band, min_growth, max_stride, map_scan=None):
    """:func:`scan_crossing` as a generator: yields ``(theta, index)``, is sent the result
    there, returns the :class:`ScanResult` (so that many scans can run in lockstep)."""
    threshold = max(min_growth, UNSTABLE_TOLERANCE)
    thetas = np.asarray(thetas, dtype=float)

    def counted(values):
        values = np.asarray(values)
        inside = values.real > threshold
        if band is not None:
            omega = np.abs(values.imag)
            inside &= (omega >= band[0]) & (omega <= band[1])
        return inside

    first = yield float(thetas[0]), 0
    evaluations = 1
    values = np.asarray(first.eigenvalues)
    at_start = np.flatnonzero(counted(values))
    excluded = []
    flagged = (values.real > UNSTABLE_TOLERANCE) & ~counted(values)
    excluded += [(float(first.theta), first, int(k)) for k in np.flatnonzero(flagged)]
    visited = [float(thetas[0])]
    result = ScanResult(first, at_start, None, excluded, evaluations, visited)
    if map_scan is not None:
        result.solved[0] = first
    if at_start.size:
        return result
    before, before_values = first, values
    previous_values = np.full(values.shape, np.nan + 0j)  # each root one step earlier
    previous_step = None
    rates = np.full(values.shape, np.nan)  # d(Re s)/dθ over the last step; NaN: unknown
    bends = np.full(values.shape, np.nan)  # the change of the rate per unit θ (map scan)
    position = 0
    careful_until = 0  # revisit every grid point up to here (after a stride saw a change)
    accepted = 1  # the map scan: grid steps of the last step taken
    seen = None  # (position, result) of the stride's end, to reuse on the way back
    landings = sorted(set(map_scan.landings)) if map_scan else []
    # The grid indices of the last three steps asked for, as critical_steps keeps them
    # (None: a step of the continuation to the start, off the grid), for the references.
    history = [] if map_scan is None else \
        ([None] * (len(continuation_path([float(thetas[0])])[0]) - 1) + [0])[-3:]
    reach = 0 if map_scan is None or map_scan.max_stride <= 1 or not map_scan.neighbours \
        else MAP_REACH * map_scan.max_stride
    # The neighbours' solved grid indices, ascending (they are done: their scans are fixed).
    keys = [sorted(solved) for solved in map_scan.neighbours] if reach > 1 else []
    while position < len(thetas) - 1:
        if position < careful_until:
            # every grid point the stride that went back skipped: its bound proved wrong
            stride = 1
        elif map_scan is not None:
            # The stride bound of the scan's own cap and of the reach, made once.
            own, longest = _map_strides(thetas, position, before_values, rates, bends,
                                        (map_scan.max_stride, reach))
            stride = min(own, MAP_GROWTH * accepted)
            if reach > 1:
                stride = _referenced_stride(position, longest, stride, map_scan.neighbours,
                                            keys, history)
            ahead = bisect_right(landings, position)
            if ahead < len(landings):
                stride = min(stride, landings[ahead] - position)
        else:
            stride = _stride(thetas, position, before_values, rates, max_stride)
        start_position, position = position, position + stride
        theta = thetas[position]
        if seen is not None and seen[0] == position:
            now, seen = seen[1], None
        else:
            now = yield float(theta), position
            evaluations += 1
            visited.append(float(theta))
            history = (history + [position])[-3:]
            if map_scan is not None:
                result.solved[position] = now
        current = np.asarray(now.eigenvalues)
        ratio = 0.0 if previous_step is None else (theta - before.theta) / previous_step
        index = match_roots(predict_roots(before_values, previous_values, ratio), current)
        unstable_excluded = current.real > UNSTABLE_TOLERANCE
        if unstable_excluded.any():
            inside = counted(current)
            hit = np.flatnonzero(inside)
            unstable_excluded &= ~inside
            was = np.zeros(len(current), dtype=bool)
            was[index] = flagged  # each root's flag follows it to its continuation
            new_excluded = np.flatnonzero(unstable_excluded & ~was)
        else:  # every root stable (the counted ones are among the unstable): none
            hit = new_excluded = _NONE
        if stride > 1 and (hit.size or new_excluded.size):
            # A root turned unstable somewhere in the skipped grid points: go back and
            # visit them one by one, so that the crossing and the excluded roots are
            # found at their first unstable grid point, as by the scan of every point.
            careful_until, seen, position = position, (position, now), start_position
            continue
        for j in new_excluded:
            excluded.append((float(now.theta), now, int(j)))
        if hit.size:
            j = int(max(hit, key=lambda j: _margin(current[j], band, min_growth)))
            # The crossing root's value one step before: the root it continues.
            sources = np.flatnonzero(index == j)
            if sources.size == 1:
                s_low = before_values[sources[0]]
            else:  # a new (real) root, or a duplicate continuation: the nearest
                s_low = before_values[int(np.argmin(np.abs(before_values - current[j])))]
            result.bracket = (before, now, s_low, current[j])
            break
        flagged = unstable_excluded
        successor = np.full(current.shape, np.nan + 0j)
        successor[index] = before_values
        new_rates = (current.real - successor.real) / (theta - before.theta)
        if map_scan is not None and previous_step is not None:
            earlier = np.full(current.shape, np.nan)
            earlier[index] = rates  # each root's rate one step earlier
            bends = (new_rates - earlier) / (0.5 * (theta - before.theta + previous_step))
        rates = new_rates
        previous_values, previous_step = successor, theta - before.theta
        accepted = position - start_position
        before, before_values = now, current
    result.evaluations = evaluations
    return result


_NONE = np.zeros(0, dtype=np.intp)
"""No root (the scan's empty index arrays)."""


def references_at(neighbours, index: int, history) -> tuple:
    """The references of a map point's continuation step to the grid index ``index`` from
    its solutions at the grid indices ``history`` (oldest first; None: off the grid)
    (:func:`~hingeless.analyses.continuation.reference_start`): of each neighbour (its
    solved scan results by grid index) that solved all of them, its solutions at
    ``index`` and at ``history``."""
    wanted = (index, *history)
    if None in wanted:
        return ()
    return tuple(tuple(solved[k] for k in wanted) for solved in neighbours
                 if solved.keys() >= set(wanted))
