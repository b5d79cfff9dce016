"""The θ_crit map search: the points of a map chunk after their solved neighbours.

:func:`map_outcomes` runs the scans and refinements of
:func:`hingeless.analyses.critical.critical_steps` of a chunk's points with the map's scan
rule (:class:`~hingeless.analyses.scan.MapScan`): in passes (the points without seeds,
then those whose seeds are done, ...), each pass in lockstep, each point's scan landing on
the grid points where its seeds found their crossings
(:func:`~hingeless.analyses.critical.landings_of`). Then the other way round: a point whose
scan passed over a landing of a neighbour that ran after it, below its own crossing (or
anywhere, without one), is analysed there (:func:`_check_steps`, continued from its own
solved scan points), and searched again, landing there, if a root is unstable there (or
the check's continuation failed), until no point has a neighbour's landing left to look
at. So every two neighbours of the map have looked at each other's crossings.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from .critical import CriticalOutcome, critical_steps, landings_of, scan_grid
from .linear import UNSTABLE_TOLERANCE
from .requests import EigenvaluesStep, run
from .scan import MapScan, references_at

__all__ = ["map_outcomes"]


def map_outcomes(engine, seeds, start: float, stop: float, *, step: float, tolerance: float,
                 band, min_growth: float, map_stride: int, failures=(), window=None,
                 stats=None) -> list:
    """The outcomes of :func:`~hingeless.analyses.critical.critical_steps` of the points of
    ``engine`` by the map search (the ``seeds`` of
    :func:`hingeless.analyses.lockstep.critical_points`, which gives the parameters).

    Returns
    -------
    list
        Per point its :class:`~hingeless.analyses.critical.CriticalOutcome` (its
        ``evaluations`` those of every search and check it took), or the exception (one
        of ``failures``) that ended it.
    """
    single = engine.main.single
    P = len(single)
    if len(seeds) != P:
        raise ParameterError(f"seeds must give the seeds of each of the {P} points, got"
                             f" {len(seeds)} rows")
    seeds = [tuple(int(q) for q in seeds[p] if int(q) != p) for p in range(P)]
    if any(not 0 <= q < P for row in seeds for q in row):
        raise ParameterError("seeds must give, for each point, indices of the other points")
    if not (isinstance(map_stride, (int, np.integer)) and map_stride >= 1):
        raise ParameterError(f"map_stride must be an integer >= 1, got {map_stride!r}")
    options = dict(step=step, tolerance=tolerance, band=band, min_growth=min_growth)
    thetas = scan_grid(start, stop, step)
    common = dict(failures=failures, window=window, stats=stats)

    near = _either_way(seeds)
    known = {}  # each finished outcome's landings (landings_of), made once

    def solved_near(p):
        """The scan results of p's neighbours that have finished (by grid index)."""
        return tuple(outcomes[q].scan.solved for q in sorted(near[p])
                     if isinstance(outcomes[q], CriticalOutcome))

    def search(points, landings):
        return run([critical_steps(single[p], start, stop, **options,
                                   map_scan=MapScan(int(map_stride), landings[p],
                                                    solved_near(p)))
                    for p in points], engine, **common)

    outcomes: list = [None] * P
    remaining = list(range(P))
    while remaining:
        ready = [p for p in remaining if all(outcomes[q] is not None for q in seeds[p])]
        if not ready:
            raise ParameterError("seeds must not go round in a circle")
        landings = {}
        for p in ready:
            found = set()
            for q in seeds[p]:
                if isinstance(outcomes[q], CriticalOutcome):
                    found.update(_landings(outcomes[q], thetas, known))
            landings[p] = tuple(sorted(found))
        for p, outcome in zip(ready, search(ready, landings)):
            outcomes[p] = outcome
        done = set(ready)
        remaining = [p for p in remaining if p not in done]
    # The other way round: each point at the landings of the neighbours that ran after it,
    # until none is left: a point searched again may find a new crossing, whose landings
    # its neighbours then look at too. Every round checks grid points no earlier round
    # checked or solved (``checked``), so the rounds end.
    checked = [set() for _ in range(P)]
    while True:
        missed = _missed_landings(outcomes, seeds, thetas, checked, known)
        if not missed:
            return outcomes
        points = list(missed)
        checks = run([_check_steps(single[p], outcomes[p], missed[p][0], thetas,
                                   solved_near(p)) for p in points], engine, **common)
        for p in points:
            checked[p].update(missed[p][0])
        # Unstable there, or a check that failed (a continuation that did not converge):
        # the point is searched again, landing there.
        again = [p for p, unstable in zip(points, checks) if unstable is not False]
        if stats is not None:
            stats["map_checked"] = stats.get("map_checked", 0) + len(points)
            stats["map_searched_again"] = stats.get("map_searched_again", 0) + len(again)
        for p, outcome in zip(again, search(again, {p: missed[p][1] for p in again})):
            if isinstance(outcome, CriticalOutcome):
                outcome.evaluations += outcomes[p].evaluations  # every search counts
            outcomes[p] = outcome


def _either_way(seeds) -> list:
    """Per point the set of its neighbours either way of ``seeds``: its seeds and the
    points it seeds."""
    near = [set(row) for row in seeds]
    for p, row in enumerate(seeds):
        for q in row:
            near[q].add(p)
    return near


def _landings(outcome, thetas, known=None) -> tuple:
    """:func:`~hingeless.analyses.critical.landings_of` of a finished outcome, kept in
    ``known`` (by the outcome's identity: a point searched again has a new outcome; the
    entry holds its outcome, so no other object takes that identity while it is kept)."""
    if known is None:
        return landings_of(outcome, thetas)
    hit = known.get(id(outcome))
    if hit is None:
        hit = known[id(outcome)] = (outcome, landings_of(outcome, thetas))
    return hit[1]


def _missed_landings(outcomes, seeds, thetas, checked=None, known=None) -> dict:
    """Per point of the map search whose scan did not visit a landing of a neighbour
    (either way of ``seeds``) below its own bracket (anywhere without one), nor checked it
    already (``checked``: per point the grid indices of its earlier checks): (the grid
    indices it missed, every such landing of its neighbours); ``known``: the outcomes'
    landings made already (:func:`_landings`)."""
    near = _either_way(seeds)

    def grid_index(theta):
        return int(np.argmin(np.abs(thetas - theta)))

    missed = {}
    for p, outcome in enumerate(outcomes):
        if not isinstance(outcome, CriticalOutcome) or outcome.scan.at_start.size:
            continue
        scan = outcome.scan
        top = len(thetas) - 1 if scan.bracket is None else grid_index(scan.bracket[1].theta)
        wanted = set()
        for q in near[p]:
            if isinstance(outcomes[q], CriticalOutcome):
                wanted.update(k for k in _landings(outcomes[q], thetas, known) if k <= top)
        left = sorted(wanted - set(scan.solved) - (checked[p] if checked else set()))
        if left:
            missed[p] = (tuple(left), tuple(sorted(wanted)))
    return missed


def _check_steps(equations, outcome, indices, thetas, neighbours=()):
    """Light analyses of a searched point at the grid points ``indices`` (ascending), each
    continued from the point's solved scan points below it (up to three, nearest last;
    Newton started from the ``neighbours``' solutions where they have both,
    :func:`~hingeless.analyses.scan.references_at`); returns True at the first where
    a root is unstable (Re s > UNSTABLE_TOLERANCE: the point is then searched again),
    False if none is. Each counts in the outcome's ``evaluations``."""
    solved = dict(outcome.scan.solved)
    for k in indices:
        lower = sorted(j for j in solved if j < k)[-3:]
        below = [solved[j] for j in lower]
        result = yield EigenvaluesStep(equations, float(thetas[k]), tuple(below),
                                       references_at(neighbours, k, lower))
        outcome.evaluations += 1
        solved[k] = result
        if (np.asarray(result.eigenvalues).real > UNSTABLE_TOLERANCE).any():
            return True
    return False
