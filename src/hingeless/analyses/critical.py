"""The critical (flutter) pitch of one case: a scan in θ and the refinement of the crossing.

:func:`search_critical_pitch` scans a pitch range by eigenvalues-only continuation steps,
follows the roots from step to step by optimal assignment (:func:`match_roots`), brackets the
first counted unstable root and refines its crossing with Newton's method on its margin with
the root's exact derivative along the path (:func:`_newton_steps`, safeguarded in the bracket;
:mod:`hingeless.analyses.slopes`) or, with ``refinement="brent"``, with Brent's method
(:func:`_brent_steps`, scipy's ``brentq`` step for step). The scan's rule, the one
point's and a θ_crit map point's, is :mod:`hingeless.analyses.scan`. The scan and the
refinement are one request generator (:func:`critical_steps`), then the naming of what is
reported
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
from .linear import Stability
from .naming import label_roots_steps
from .requests import EigenvaluesStep, EigenvalueSlopes, FullAnalysis, solve
from .scan import MAX_STRIDE, MapScan, ScanResult, _margin, _scan_steps, references_at
from .tracking import match_roots

__all__ = ["CriticalPitch", "CriticalOutcome", "search_critical_pitch", "critical_steps",
           "critical_result", "critical_result_steps", "check_critical", "check_scan_range",
           "MAX_SCAN_STEPS", "scan_grid", "landings_of", "REFINEMENTS"]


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
Newton's method on the margin with the root's exact derivative (the default), or Brent's
method on the margin alone. Both stop within the tolerance (1e-8 rad); Newton takes fewer
eigenvalues-only analyses (on the 40 × 40 map of ``seed-eq15`` over ``lambda_lag`` ×
``kappa`` 1.96 per crossing point against 4.02, and one request of the two ends' slopes),
the map search about 2 % less CPU time, and lands nearer the root (docs/theory.md §20.4)."""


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


def critical_steps(equations: BladeEquations, start: float, stop: float, *,
                   step: float = 0.01,
                   tolerance: float = 1e-8, band=None, min_growth: float = 0.0,
                   max_stride: int = MAX_STRIDE, map_scan: MapScan | None = None,
                   refinement: str = "newton"):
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
    by Newton's method on the crossing root's margin with its exact derivative (the
    default, ``"newton"``: :func:`~hingeless.rootfinding.newton_steps`,
    started at the root of the cubic Hermite interpolant of the margin through the
    bracket's ends, the derivatives
    :class:`~hingeless.analyses.requests.EigenvalueSlopes` requests of the root,
    docs/theory.md §20), or by Brent's method (``"brent"``); both to ``tolerance`` (with
    rtol 4 eps), the root followed from the bracket by the same matching.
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
    # The scan's first point at θ = 0 was solved from the undeformed blade, as the naming's
    # first step would solve it again: the naming's analysis at θ = 0 is made there.
    zero = first if float(first.theta) == 0.0 else None
    full = {}
    for result in reported + [res for _, res, _ in excluded]:
        # The full analysis at the result's equilibrium, roots named, and the index of
        # each of the result's eigenvalues among its roots.
        key = id(result)
        if key in full:
            continue
        analysis = yield FullAnalysis(equations, result.equilibrium)
        # Each result was continued along θ from the undeformed blade: its analysis is the
        # last step of the naming's continuation (and at the scan's first point, its θ = 0
        # analysis too).
        at = yield from label_roots_steps(equations, analysis, on_path=True,
                                          anchors=anchors,
                                          zero=analysis if result is zero else zero)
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
                          refinement: str = "newton") -> CriticalPitch:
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
    stays so (:func:`~hingeless.analyses.scan.scan_crossing`); near Re s = 0 it visits every
    grid point. Full
    analyses (eigenvectors, root records, names) are made only where a result is reported:
    at θ_crit, at the start when a counted root is unstable there, and where an excluded
    root is first seen. If a counted root is unstable at
    ``start``, the blade is unstable there: ``theta_crit`` is ``start`` and
    ``unstable_at_start`` lists those roots. Otherwise the first step with a counted
    unstable root defines the bracket, in which that root's margin
    min(Re s − min_growth, ω − low, high − ω) (just Re s − min_growth without a band;
    equilibrium re-solved from the bracketing solutions) is refined to ``tolerance`` by
    Newton's method with the root's exact derivative along the path, safeguarded in the
    bracket (``refinement="newton"``, the default, docs/theory.md §20), or by Brent's
    method (``"brent"``).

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
        ``"newton"`` (default) or ``"brent"`` (:data:`REFINEMENTS`); θ_crit does not depend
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

