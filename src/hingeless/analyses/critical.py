"""The critical (flutter) pitch of one case: a scan in θ and the refinement of the crossing.

:func:`search_critical_pitch` scans a pitch range by eigenvalues-only continuation steps,
follows the roots from step to step by optimal assignment (:func:`match_roots`), brackets the
first counted unstable root and refines its crossing with Brent's method (:func:`_brent_steps`,
scipy's ``brentq`` step for step) or, with ``refinement="newton"``, with Newton's method on
its margin with the root's exact derivative along the path (:func:`_newton_steps`,
safeguarded in the bracket; :mod:`hingeless.analyses.slopes`). The scan and the refinement
are one
request generator (:func:`critical_steps`), then the naming of what is reported
(:func:`critical_result_steps`): the one-point engine drives them for one case, the lockstep
engine for many (:func:`hingeless.analyses.lockstep.critical_points`).
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError
from ..model.equations import BladeEquations
from ..rootfinding import brent_steps as _brent_steps
from ..rootfinding import newton_steps as _newton_steps
from .equilibrium import continuation_path
from .linear import UNSTABLE_TOLERANCE, Stability
from .naming import label_roots_steps
from .requests import EigenvaluesStep, EigenvalueSlopes, FullAnalysis, drive, solve
from .tracking import match_roots, predict_roots

__all__ = ["CriticalPitch", "ScanResult", "CriticalOutcome", "search_critical_pitch",
           "critical_steps", "critical_result", "critical_result_steps", "scan_crossing",
           "check_critical", "check_scan_range", "MAX_STRIDE", "MAX_SCAN_STEPS", "MAP_STRIDE",
           "MapScan", "scan_grid", "landings_of", "references_at", "REFINEMENTS"]


@dataclass(frozen=True)
class CriticalPitch:
    """The lowest collective pitch at which a counted root is unstable.

    A root is *counted* when its frequency is in ``band`` and its real part is above
    ``min_growth`` (and above :data:`UNSTABLE_TOLERANCE`); by default every root is
    counted. A blade with a counted root already unstable at the start of the range is
    unstable there: ``theta_crit`` is the start and ``unstable_at_start`` lists the roots.

    Attributes
    ----------
    theta_crit : float or None
        Critical (flutter) pitch [rad]: the start of the range when a counted root is
        unstable there, else the first crossing of Re s = ``min_growth`` by a counted root;
        None when no counted root is unstable anywhere in the range.
    label : str or None
        Direction of the unstable root (at the start: the least stable counted one).
    frequency : float or None
        Its frequency at ``theta_crit`` [per rev].
    search_range : tuple of float
        (start, stop) of the pitch range searched [rad].
    unstable_at_start : tuple of Root
        Counted roots already unstable at the start of the range (``theta_crit`` is then
        the start).
    stability : Stability or None
        The analysis at ``theta_crit``.
    evaluations : int
        Equilibrium + eigen-analyses performed.
    band : tuple of float or None
        (low, high) frequency band of the counted roots [per rev]; None: all.
    min_growth : float
        Real parts up to this are not counted as unstable [per rev].
    excluded : tuple of (float, Root)
        Roots unstable (Re s > :data:`UNSTABLE_TOLERANCE`) that the filters excluded, each
        with the first pitch of the scan at which it was seen so [rad], up to
        ``theta_crit`` (or the end of the range).
    name : str or None
        The unstable root's name (its in-vacuo mode, e.g. ``"torsion 1"``).
    """

    theta_crit: float | None
    label: str | None
    frequency: float | None
    search_range: tuple
    unstable_at_start: tuple = ()
    stability: Stability | None = field(default=None, repr=False)
    evaluations: int = 0
    band: tuple | None = None
    min_growth: float = 0.0
    excluded: tuple = ()
    name: str | None = None

    @property
    def at_start(self) -> bool:
        """True when the blade is already unstable at the start of the range."""
        return bool(self.unstable_at_start)

    def to_dict(self) -> dict:
        """JSON-ready record (the ``flutter --json`` contract)."""
        out = {"theta_crit": self.theta_crit, "label": self.label, "frequency": self.frequency,
               "name": self.name}
        if self.theta_crit is None:
            out["range"] = list(self.search_range)
        if self.unstable_at_start:
            out["unstable_at_start"] = [_root_record(r) for r in self.unstable_at_start]
        out["filters"] = {"band": None if self.band is None else list(self.band),
                          "min_growth": self.min_growth}
        out["excluded"] = [dict(_root_record(r), theta=theta) for theta, r in self.excluded]
        return out


def _root_record(root) -> dict:
    record = {"label": root.label, "frequency": root.frequency, "real": root.real}
    for key in ("name", "dominant"):
        if getattr(root, key, None) is not None:
            record[key] = getattr(root, key)
    return record


def _check_filters(band, min_growth):
    if band is not None:
        try:
            low, high = (float(v) for v in band)
        except (TypeError, ValueError):
            raise ParameterError(f"band must be (low, high) frequencies [per rev], got"
                                 f" {band!r}") from None
        if not (low >= 0.0 and high > low and not np.isnan(high)):
            raise ParameterError(f"band must have 0 <= low < high [per rev], got"
                                 f" {low:g}:{high:g}")
        band = (low, high)
    try:
        min_growth = float(min_growth)
    except (TypeError, ValueError):
        raise ParameterError(f"min_growth must be a number >= 0 [per rev], got"
                             f" {min_growth!r}") from None
    if not (np.isfinite(min_growth) and min_growth >= 0.0):
        raise ParameterError(f"min_growth must be a number >= 0 [per rev], got {min_growth!r}")
    return band, min_growth


def _margin(values, band, min_growth):
    """min(Re s − min_growth, ω − low, high − ω): positive exactly for the counted unstable
    roots (with the band, also continuous in θ, for the refinement)."""
    values = np.asarray(values)
    margin = values.real - min_growth
    if band is not None:
        omega = np.abs(values.imag)
        margin = np.minimum(margin, np.minimum(omega - band[0], band[1] - omega))
    return margin


def _margin_slope(value, slope, band, min_growth):
    """d/dθ of :func:`_margin` of one root of value s and slope ds/dθ: the derivative of
    its smallest term (the active one; at a kink, either side's)."""
    terms, rates = [value.real - min_growth], [slope.real]
    if band is not None:
        omega = abs(value.imag)
        rate = slope.imag if value.imag >= 0.0 else -slope.imag  # d|ω|/dθ
        terms += [omega - band[0], band[1] - omega]
        rates += [rate, -rate]
    return float(rates[int(np.argmin(terms))])


REFINEMENTS = ("brent", "newton")
"""The refinements of the crossing in a bracket (:func:`critical_steps`' ``refinement``):
Brent's method on the margin (the default), or Newton's method on the margin with the root's
exact derivative. Newton takes fewer eigenvalues-only analyses (on the 12 × 12 map of
``seed-eq15`` over ``lambda_lag`` × ``kappa`` 2.32 per crossing point against 4.39, and one
request of the two ends' slopes) but a slope request arrives nearly alone in its lockstep
round, where its two jet passes cost ~9 eigs, so the map search costs 3 % more (20.9–22.0
against 20.2–21.1 eigs per point, 2026-12-24; docs/theory.md §20.4)."""


MAX_STRIDE = 5
"""Most grid steps of :func:`search_critical_pitch`'s scan in one step (:func:`scan_crossing`)."""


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
    """The scan rule of a point of a θ_crit map (:func:`critical_steps` with ``map_scan``).

    It differs from the one-point scan's in three ways. The stride (:func:`_map_stride`)
    takes each root's curvature into account besides its rate, so it can be longer
    (``max_stride``, default :data:`MAP_STRIDE`, and at most :data:`MAP_GROWTH` times the
    last step); a stride whose end finds a root newly unstable goes back and visits each
    grid point it skipped, as the one-point scan does (the bound proved wrong there, so no
    stride inside it is trusted); and it never strides over a *landing*: a grid point
    where a solved neighbour of the map found its crossing (the two ends of the
    neighbour's bracket, :func:`landings_of`), so that a root that turns unstable there at
    the neighbour is looked at there.

    Its continuation steps start where they can from the neighbours' solutions
    (``neighbours``): at a grid point that a neighbour solved, as well as every grid point
    of the step's history, Newton starts from the point's own prediction plus the
    neighbour's own prediction error there (its solution less its prediction from the same
    grid points, :func:`~hingeless.analyses.continuation.reference_start`), which over a
    long stride is far closer than the prediction alone. The solution is the same (to
    Newton's tolerance), and so is the scan.

    With the neighbours' first steps (``starts``) a point takes no first step of its own:
    its roots' rates at the start are theirs (:func:`_neighbour_rates`); and with
    ``neighbours`` its stride may be up to :data:`MAP_REACH` times ``max_stride`` onto a
    grid point a neighbour solved along with the step's history, by the same bound,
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
    starts : tuple
        The solved neighbours' first steps (their :attr:`ScanResult.start_rates`).
    """

    max_stride: int = MAP_STRIDE
    landings: tuple = ()
    neighbours: tuple = field(default=(), compare=False, repr=False)
    starts: tuple = field(default=(), compare=False, repr=False)


def _map_stride(thetas, position, values, rates, bends, max_stride):
    """Grid steps to the next point of a map point's scan: the most (up to
    ``max_stride``) for which every root stays stable up to the new point when it moves at
    twice its last rate and bends at twice its last curvature,
    Re s + 2 max(ρ, 0) Δθ + max(κ, 0) Δθ² < −:data:`UNSTABLE_TOLERANCE` (ρ its rate over
    the last step, κ the change of the rate over the last two steps per unit θ, 0 while
    unknown; ``bends`` None: no curvature term); one where any root is unstable, near
    Re s = 0 or without a known rate."""
    values = np.asarray(values)
    if max_stride <= 1 or not values.size or not np.isfinite(rates).all():
        return 1
    real = values.real
    if real.max() >= -UNSTABLE_TOLERANCE:
        return 1
    rising = 2.0 * np.maximum(rates, 0.0)
    bending = None if bends is None else np.where(np.isfinite(bends),
                                                  np.maximum(bends, 0.0), 0.0)
    # The longest first; a shorter stride is safe wherever a longer one is (the rates and
    # curvatures taken are >= 0), so the first safe one is the answer.
    for stride in range(min(max_stride, len(thetas) - 1 - position), 1, -1):
        distance = thetas[position + stride] - thetas[position]
        bound = real + distance * rising
        if bending is not None:
            bound = bound + distance * distance * bending
        if bound.max() < -UNSTABLE_TOLERANCE:
            return stride
    return 1


MAP_PASSED = 2
"""Most grid points a neighbour solved that a map point's referenced stride
(:func:`_referenced_stride`) passes over: where the neighbour's scan slowed down (its roots
nearer Re s = 0 or turning up), the point's does too, to at most three of the neighbour's
strides (on the 12 × 12 map of ``seed-eq15`` 1 gives 8.56 analyses per point, 2 gives
8.19; the same crossings)."""


def _referenced_stride(thetas, position, values, rates, bends, reach, stride, neighbours,
                       history):
    """The stride of a map point's scan (:func:`_scan_steps`) to the farthest grid point,
    up to ``reach`` grid steps, that the stride bound of :func:`_map_stride` allows and the
    ``neighbours`` solved along with every grid point of ``history`` (so that the step's
    Newton starts from their references, :func:`references_at`); ``stride`` (the scan's
    own) where there is none farther."""
    longest = _map_stride(thetas, position, values, rates, bends, reach)
    for candidate in range(longest, stride, -1):
        end = position + candidate
        for solved in neighbours:
            inside = sum(1 for k in solved if position < k < end)
            if inside <= MAP_PASSED and references_at((solved,), end, history):
                return candidate
    return stride


def _neighbour_rates(values, starts):
    """The rates d(Re s)/dθ at the start of a map point's scan from its solved neighbours'
    first steps (``starts``: per neighbour (its roots at the start, each one's rate over
    its first step, that step [rad]), :attr:`ScanResult.start_rates`): per root of
    ``values`` (the point's at the start) the largest rate of the neighbours' roots paired
    with it there (:func:`match_roots`). Returns (rates, the shortest of those steps), or
    (NaN rates, None) unless every root has one."""
    values = np.asarray(values)
    rates = np.full(values.shape, -np.inf)
    shortest = None
    for start, rate, step in starts:
        start = np.asarray(start)
        if start.shape != values.shape:
            continue
        mine = match_roots(start, values)  # values[mine[i]] is the neighbour's root i
        rates[mine] = np.maximum(rates[mine], rate)
        shortest = step if shortest is None else min(shortest, step)
    if not np.isfinite(rates).all():
        return np.full(values.shape, np.nan), None
    return rates, shortest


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
    start_rates : tuple or None
        The map scan's first step: (the roots at the start, each one's rate
        d(Re s)/dθ over the step [per rev per rad], the step [rad]), for the points that
        start after it (:attr:`MapScan.starts`); None before a step is taken.
    """

    first: object
    at_start: np.ndarray
    bracket: tuple | None = None
    excluded: list = field(default_factory=list)
    evaluations: int = 0
    visited: list = field(default_factory=list)
    solved: dict = field(default_factory=dict)
    start_rates: tuple | None = None


@dataclass
class CriticalOutcome:
    """What :func:`critical_steps` returns: the scan, the light analyses made, the refined
    crossing ((θ_crit [rad], the light analysis there, the crossing root's index), or None
    without one), and the refinement's root derivatives asked for."""

    scan: ScanResult
    evaluations: int
    crossing: tuple | None = None
    slopes: int = 0
    """The root derivatives the refinement asked for (the bracket's two ends in one
    :class:`~hingeless.analyses.requests.EigenvalueSlopes` request)."""


def scan_crossing(thetas, evaluate, *, band=None, min_growth=0.0, max_stride=1,
                  map_scan=None):
    """Scan the pitch steps for the first counted unstable root (the matching and
    bracketing of :func:`search_critical_pitch`, on any eigenvalue source).

    Parameters
    ----------
    thetas : sequence of float
        The scan's pitch steps (grid), ascending [rad].
    evaluate : callable
        ``evaluate(theta, index)`` → an object with ``eigenvalues`` and ``theta`` (index
        is the grid position).
    band, min_growth
        As :func:`search_critical_pitch`.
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
    level = min_growth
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
    landings = np.array(sorted(set(map_scan.landings)) if map_scan else [], dtype=int)
    # The grid indices of the last three steps asked for, as critical_steps keeps them
    # (None: a step of the continuation to the start, off the grid), for the references.
    history = [] if map_scan is None else \
        ([None] * (len(continuation_path([float(thetas[0])])[0]) - 1) + [0])[-3:]
    reach = 0 if map_scan is None or map_scan.max_stride <= 1 or not map_scan.starts \
        else MAP_REACH * map_scan.max_stride
    if reach:
        # The first step's rates from the neighbours' first steps: the scan then strides
        # from θ = 0 at once where they allow (else its first step is one grid step).
        rates, previous_step = _neighbour_rates(values, map_scan.starts)
    while position < len(thetas) - 1:
        if position < careful_until:
            # every grid point the stride that went back skipped: its bound proved wrong
            stride = 1
        elif map_scan is not None:
            stride = _map_stride(thetas, position, before_values, rates, bends,
                                 map_scan.max_stride)
            stride = min(stride, MAP_GROWTH * accepted)
            if reach > 1:
                stride = _referenced_stride(thetas, position, before_values, rates, bends,
                                            reach, stride, map_scan.neighbours, history)
            ahead = landings[landings > position]
            if ahead.size:
                stride = min(stride, int(ahead[0]) - position)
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
        inside = counted(current)
        hit = np.flatnonzero(inside)
        unstable_excluded = (current.real > UNSTABLE_TOLERANCE) & ~inside
        was = np.zeros(len(current), dtype=bool)
        was[index] = flagged  # each root's flag follows it to its continuation
        new_excluded = np.flatnonzero(unstable_excluded & ~was)
        if stride > 1 and (hit.size or new_excluded.size):
            # A root turned unstable somewhere in the skipped grid points: go back and
            # visit them one by one, so that the crossing and the excluded roots are
            # found at their first unstable grid point, as by the scan of every point.
            careful_until, seen, position = position, (position, now), start_position
            continue
        for j in new_excluded:
            excluded.append((float(now.theta), now, int(j)))
        if hit.size:
            j = int(max(hit, key=lambda j: _margin(current[j], band, level)))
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
        if map_scan is not None and before is first and result.start_rates is None:
            result.start_rates = (values, new_rates[index], float(theta - before.theta))
        rates = new_rates
        previous_values, previous_step = successor, theta - before.theta
        accepted = position - start_position
        before, before_values = now, current
    result.evaluations = evaluations
    return result


def critical_steps(equations: BladeEquations, start: float, stop: float, *,
                   step: float = 0.01,
                   tolerance: float = 1e-8, band=None, min_growth: float = 0.0,
                   max_stride: int = MAX_STRIDE, map_scan: MapScan | None = None,
                   refinement: str = "brent"):
    """The eigenvalues-only part of :func:`search_critical_pitch` (the scan and the
    refinement of the crossing) as a generator, so that many points can be driven in
    lockstep.

    It yields each continuation step it needs as an
    :class:`~hingeless.analyses.requests.EigenvaluesStep` (history: up to three solved
    neighbours, oldest first, as
    :func:`~hingeless.analyses.continuation.continue_equilibrium` takes them) and must be sent
    that step's light analysis; it returns the outcome that :func:`critical_result` turns into
    a :class:`CriticalPitch`. Arguments are those of :func:`search_critical_pitch`, checked
    already; ``map_scan`` (a :class:`MapScan`): the scan rule of a map point instead of
    the one-point scan's (:func:`hingeless.analyses.lockstep.critical_points` with
    ``seeds``).

    The crossing in the scan's bracket is refined (``refinement``, :data:`REFINEMENTS`)
    by Brent's method (the default), or by Newton's method on the crossing root's margin
    with its exact derivative (``"newton"``: :func:`~hingeless.rootfinding.newton_steps`,
    started at the root of the cubic Hermite interpolant of the margin through the
    bracket's ends, the derivatives
    :class:`~hingeless.analyses.requests.EigenvalueSlopes` requests of the root,
    docs/theory.md §20); both to ``tolerance`` (with rtol 4 eps), the root followed from
    the bracket by the same matching.
    """
    if refinement not in REFINEMENTS:  # before the scan (the generator's first step)
        raise ParameterError(f"refinement must be one of {', '.join(REFINEMENTS)}, got "
                             f"{refinement!r}")
    thetas = scan_grid(start, stop, step)
    recent = []
    neighbours = () if map_scan is None else map_scan.neighbours
    indices = []  # the grid index of each of recent (None: off the grid)
    scan_steps = _scan_steps(thetas, band=band, min_growth=min_growth,
                             max_stride=int(max_stride), map_scan=map_scan)
    try:
        theta, index = next(scan_steps)
        while True:
            if index == 0:
                # Reach the start of the range by continuation from the undeformed blade.
                path = continuation_path([start])[0]
                for point in path:
                    recent = (recent + [(yield EigenvaluesStep(equations, point,
                                                               tuple(recent)))])[-3:]
                indices = ([None] * (len(path) - 1) + [0])[-3:]
            else:
                recent = (recent + [(yield EigenvaluesStep(
                    equations, theta, tuple(recent),
                    references_at(neighbours, index, indices)))])[-3:]
                indices = (indices + [index])[-3:]
            theta, index = scan_steps.send(recent[-1])
    except StopIteration as stop_scan:
        scan = stop_scan.value
    outcome = CriticalOutcome(scan, scan.evaluations)
    if scan.at_start.size or scan.bracket is None:
        return outcome
    low, high, s_low, s_high = scan.bracket
    # The bracket ends are solved already: the refinement's first two values come from here.
    cache = {low.theta: (low, int(np.argmin(np.abs(low.eigenvalues - s_low)))),
             high.theta: (high, int(np.argmin(np.abs(high.eigenvalues - s_high))))}

    def margin_at(theta):
        res, j = cache[theta]
        return float(_margin(res.eigenvalues[j], band, min_growth))

    def tracked(theta):
        """Make sure ``cache`` holds θ (the crossing root followed from the bracket)."""
        if theta in cache:
            return
        # Newton's start: the cubic Hermite interpolation between the nearest solved
        # points on either side (the bracket's ends at first, then the refinement's own
        # iterates).
        solved = [r for r, _ in cache.values()]
        below = max((r for r in solved if r.theta < theta), key=lambda r: r.theta)
        above = min((r for r in solved if r.theta > theta), key=lambda r: r.theta)
        res = yield EigenvaluesStep(equations, theta, (below, above))
        outcome.evaluations += 1
        fraction = (theta - low.theta) / (high.theta - low.theta)
        predicted = s_low + fraction * (s_high - s_low)
        cache[theta] = (res, int(np.argmin(np.abs(res.eigenvalues - predicted))))

    def slopes_at(thetas):
        """The margin's derivatives at the pitches ``thetas`` (in ``cache``) along the
        path: one request."""
        found = [cache[theta] for theta in thetas]
        values = tuple(complex(res.eigenvalues[j]) for res, j in found)
        slopes = yield EigenvalueSlopes(equations, tuple(res for res, _ in found), values)
        outcome.slopes += len(values)
        return tuple(_margin_slope(v, complex(d), band, min_growth)
                     for v, d in zip(values, slopes))

    if margin_at(low.theta) >= 0.0:
        # A neutral root (|Re s| below the tolerance) that turns unstable at once.
        theta_crit = low.theta
    elif refinement == "brent":
        brent = _brent_steps(low.theta, high.theta, tolerance, 4 * np.finfo(float).eps, 100)
        try:
            x = next(brent)
            while True:
                yield from tracked(x)
                x = brent.send(margin_at(x))
        except StopIteration as done:
            theta_crit = done.value
    else:
        newton = _newton_steps(low.theta, high.theta, margin_at(low.theta),
                               margin_at(high.theta), tolerance, 4 * np.finfo(float).eps, 100)
        try:
            need, x = next(newton)
            while True:
                if need == "value":
                    yield from tracked(x)
                    answer = margin_at(x)
                elif need == "slopes":  # the bracket's ends together
                    answer = yield from slopes_at(x)
                else:
                    answer = (yield from slopes_at((x,)))[0]
                need, x = newton.send(answer)
        except StopIteration as done:
            theta_crit = done.value
    yield from tracked(theta_crit)
    outcome.crossing = (float(theta_crit),) + cache[theta_crit]
    return outcome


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
                 if all(k in solved for k in wanted))


def scan_grid(start: float, stop: float, step: float = 0.01) -> np.ndarray:
    """The scan's grid of :func:`critical_steps`: equal steps of at most ``step`` from
    ``start`` to ``stop`` [rad]."""
    count = int(np.ceil((stop - start) / step)) + 1
    return np.linspace(start, stop, count)


def landings_of(outcome, thetas) -> tuple:
    """The grid indices (of the scan grid ``thetas``) a map point's scan must visit after a
    neighbour's :func:`critical_steps` ended with ``outcome`` (:class:`MapScan`): the ends
    of its bracket, and the grid points where an excluded root was first seen unstable and
    the one before."""
    scan = outcome.scan
    found = [] if scan.bracket is None else [scan.bracket[0].theta, scan.bracket[1].theta]
    for theta, _, _ in scan.excluded:
        found.append(theta)
        found.append(theta - (thetas[1] - thetas[0]) if len(thetas) > 1 else theta)
    index = {int(np.argmin(np.abs(thetas - theta))) for theta in found}
    return tuple(sorted(k for k in index if k > 0))


def critical_result(equations: BladeEquations, outcome, start: float, stop: float, *,
                    band=None, min_growth: float = 0.0) -> CriticalPitch:
    """The :class:`CriticalPitch` of a finished :func:`critical_steps`: full analyses
    (eigenvectors, root records, names by :func:`label_roots`) only where a result is
    reported (at θ_crit, at the start when a counted root is unstable there, where an
    excluded root is first seen)."""
    return solve(critical_result_steps(equations, outcome, start, stop, band=band,
                                       min_growth=min_growth))


def critical_result_steps(equations: BladeEquations, outcome, start: float, stop: float, *,
                          band=None, min_growth: float = 0.0):
    """:func:`critical_result` as a generator of analysis requests
    (:mod:`hingeless.analyses.requests`)."""
    scan, evaluations = outcome.scan, outcome.evaluations
    first = scan.first
    if scan.at_start.size:
        limit, reported = float(first.theta), [first]
    elif outcome.crossing is None:
        limit, reported = None, []
    else:
        limit, reported = float(outcome.crossing[0]), [outcome.crossing[1]]
    excluded = [(theta, res, j) for theta, res, j in scan.excluded
                if limit is None or theta <= limit]
    # The naming's continuation from θ = 0 goes along the scan's: its steps start from the
    # scan's solved points (the map scan's) and the crossing on either side.
    anchors = list(scan.solved.values())
    if outcome.crossing is not None:
        anchors.append(outcome.crossing[1])
    anchors.sort(key=lambda r: r.theta)
    full = {}
    for result in reported + [res for _, res, _ in excluded]:
        # The full analysis at the result's equilibrium, roots named, and the index of
        # each of the result's eigenvalues among its roots.
        key = id(result)
        if key in full:
            continue
        analysis = yield FullAnalysis(equations, result.equilibrium)
        # Each result was continued along θ from the undeformed blade: its analysis is the
        # last step of the naming's continuation.
        at = yield from label_roots_steps(equations, analysis, on_path=True,
                                          anchors=anchors)
        full[key] = (at, match_roots(np.asarray(result.eigenvalues), at.eigenvalues))

    def root_of(result, j):
        at, index = full[id(result)]
        return at.roots[int(index[j])]

    excluded_roots = tuple((theta, root_of(res, j)) for theta, res, j in excluded)
    common = dict(search_range=(float(start), float(stop)), band=band,
                  min_growth=min_growth, excluded=excluded_roots)
    if scan.at_start.size:
        at, _ = full[id(first)]
        roots = tuple(root_of(first, k) for k in scan.at_start)  # least stable first
        worst = roots[0]
        return CriticalPitch(
            theta_crit=float(first.theta), label=worst.label, frequency=worst.frequency,
            unstable_at_start=roots, stability=at, evaluations=evaluations,
            name=worst.name, **common)
    if outcome.crossing is None:
        return CriticalPitch(None, None, None, evaluations=evaluations, **common)
    theta_crit, res, j = outcome.crossing
    at, _ = full[id(res)]  # the one full analysis of the refinement: names, frequency
    root = root_of(res, j)
    return CriticalPitch(
        theta_crit=float(theta_crit), label=root.label, frequency=root.frequency,
        stability=at, evaluations=evaluations, name=root.name, **common,
    )


#: Most scan grid steps of a critical-pitch search: 100 rad at the default 0.01 rad (as
#: many as a --theta list may hold; a wider range overflowed or ran out of memory).
MAX_SCAN_STEPS = 10_000


def check_scan_range(start, stop, step: float = 0.01) -> None:
    """Raise a one-line ParameterError unless ``start < stop`` are finite and the range
    holds at most :data:`MAX_SCAN_STEPS` scan steps of ``step`` [rad]."""
    if not (np.isfinite(start) and np.isfinite(stop) and stop > start):
        raise ParameterError(f"theta range must have start < stop, got {start:g}:{stop:g}")
    if not (isinstance(step, numbers.Real) and np.isfinite(step) and step > 0):
        raise ParameterError(f"step must be a finite number > 0 [rad], got {step!r}")
    steps = (float(stop) - float(start)) / float(step)
    if not steps <= MAX_SCAN_STEPS:
        raise ParameterError(
            f"theta range {start:g}:{stop:g} rad is too wide: {steps:.3g} scan steps of "
            f"{step:g} rad, at most {MAX_SCAN_STEPS} (a range of at most "
            f"{MAX_SCAN_STEPS * step:g} rad)")


def check_critical(start, stop, band, min_growth, max_stride, step: float = 0.01):
    """Check :func:`search_critical_pitch`'s arguments; returns (band, min_growth) normalized."""
    check_scan_range(start, stop, step)
    band, min_growth = _check_filters(band, min_growth)
    if not (isinstance(max_stride, (int, np.integer)) and max_stride >= 1):
        raise ParameterError(f"max_stride must be an integer >= 1, got {max_stride!r}")
    return band, min_growth


def search_critical_pitch(equations: BladeEquations, start: float = 0.0, stop: float = 0.6,
                          *, step: float = 0.01, tolerance: float = 1e-8, band=None,
                          min_growth: float = 0.0,
                          max_stride: int = MAX_STRIDE,
                          refinement: str = "brent") -> CriticalPitch:
    """Critical (flutter) pitch: the first θ in [start, stop] where a counted root is
    unstable.

    By default every root counts. ``band`` and ``min_growth`` let a user leave out roots
    they do not trust (e.g. the highest roots of an N-mode truncation): a root counts only
    while its frequency is in ``band`` and its real part exceeds ``min_growth``. Roots the
    filters leave out are still reported (``excluded``).

    The range is scanned with continuation over a grid of steps of at most ``step``; roots
    are followed from step to step by optimal assignment in the complex plane on their
    values extrapolated linearly from the last two steps. The scan's analyses are
    eigenvalues only (:func:`numpy.linalg.eigvals`), and it skips up to ``max_stride - 1``
    grid points in a row where every root is stable and, moving at twice its last rate,
    stays so (:func:`scan_crossing`); near Re s = 0 it visits every grid point. Full
    analyses (eigenvectors, root records, names) are made only where a result is reported:
    at θ_crit, at the start when a counted root is unstable there, and where an excluded
    root is first seen. If a counted root is unstable at
    ``start``, the blade is unstable there: ``theta_crit`` is ``start`` and
    ``unstable_at_start`` lists those roots. Otherwise the first step with a counted
    unstable root defines the bracket, in which that root's margin
    min(Re s − min_growth, ω − low, high − ω) (just Re s − min_growth without a band;
    equilibrium re-solved from the bracketing solutions) is refined to ``tolerance`` by
    Brent's method (``refinement="brent"``) or by Newton's method with the root's exact
    derivative along the path, safeguarded in the bracket (``"newton"``, docs/theory.md
    §20).

    Parameters
    ----------
    equations : BladeEquations
    start, stop : float
        Pitch range [rad], start < stop.
    step : float
        Largest scan step [rad].
    tolerance : float
        Absolute tolerance on θ_crit [rad].
    band : (float, float), optional
        (low, high): count only roots with frequencies in this band [per rev]; default
        all.
    min_growth : float
        Count a root as unstable only when Re s > ``min_growth`` [per rev]; default 0
        (Re s above :data:`UNSTABLE_TOLERANCE`).
    max_stride : int
        Most grid steps in one scan step (1: every grid point); θ_crit does not depend on
        it beyond the tolerance.
    refinement : str
        ``"brent"`` (default) or ``"newton"`` (:data:`REFINEMENTS`); θ_crit does not depend
        on it beyond the tolerance.

    Returns
    -------
    CriticalPitch

    Notes
    -----
    The scan and the refinement are :func:`critical_steps` driven by the one-point engine
    (:func:`hingeless.analyses.requests.solve`);
    :func:`hingeless.analyses.lockstep.critical_points` drives many points'
    :func:`critical_steps` together with the lockstep engine instead. The case-level
    function is :func:`hingeless.analyses.analysis.critical_pitch`.
    """
    band, min_growth = check_critical(start, stop, band, min_growth, max_stride, step)
    steps = critical_steps(equations, start, stop, step=step, tolerance=tolerance, band=band,
                           min_growth=min_growth, max_stride=max_stride,
                           refinement=refinement)
    outcome = solve(steps)
    return critical_result(equations, outcome, start, stop, band=band, min_growth=min_growth)

