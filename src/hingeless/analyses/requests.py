"""Requests between the algorithms and the engines that answer them.

The algorithms that need analyses at points of their own choosing (the naming of the roots,
:mod:`hingeless.analyses.naming`; the θ_crit scan and its refinement,
:mod:`hingeless.analyses.critical`) are written once, as generators: each yields a typed
request (:class:`ContinuationStep`, :class:`TrackingStep`, :class:`EigenvaluesStep`,
:class:`FullAnalysis`, :class:`LockNumberStep`, the roots' path derivatives
:class:`EigenvalueSlopes`, and the naming's mode tracking, :class:`BranchTracking`), or
several that need none of each other's answers at once (:class:`Together`), is sent its
answer, and returns its result. An *engine* answers the
requests of many generators at once (:class:`Engine`): the one-point engine
(:data:`ONE_POINT`) leaves each request to its own one-point answer
(:meth:`Request.solve`), the lockstep engine
(:class:`hingeless.analyses.lockstep.LockstepEngine`) makes the requests of one kind and
structure as one batch. :func:`run` drives the generators with an engine; the one-point
path is :func:`run` of one generator with :data:`ONE_POINT`, so the two paths share every
line of the algorithms.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Protocol

import numpy as np

from ..errors import ConvergenceError
from ..model.equations import BladeEquations
from .continuation import continue_equilibrium, light_step
from .equilibrium import Equilibrium, continuation_path, solve_equilibria, solve_equilibrium
from .linear import analyze, linear_analysis
from .slopes import stacked_slopes
from .tracking import track_branches, track_branches_stacked

__all__ = ["Request", "ContinuationStep", "TrackingStep", "EigenvaluesStep", "FullAnalysis",
           "EigenvalueSlopes", "LockNumberStep", "LockNumberAnswer", "BranchTracking", "Together",
           "Engine", "OnePointEngine", "ONE_POINT", "run", "solve", "drive"]


class Request:
    """An analysis an algorithm asks for; ``kind`` names it in an engine's counts."""

    kind: ClassVar[str] = ""
    equations: BladeEquations

    def solve(self):
        """The one-point answer (raises what its solver raises)."""
        raise NotImplementedError


@dataclass(frozen=True, eq=False)
class ContinuationStep(Request):
    """The continuation step to θ from ``history`` (up to three solved neighbours, oldest
    first) and its full analysis → :class:`~hingeless.analyses.linear.Stability`."""

    kind: ClassVar[str] = "step"
    equations: BladeEquations
    theta: float
    history: tuple = ()

    def solve(self):
        return analyze(self.equations,
                       continue_equilibrium(self.equations, self.theta, self.history))


@dataclass(frozen=True, eq=False)
class TrackingStep(ContinuationStep):
    """A :class:`ContinuationStep` whose answer has no root records: the
    :class:`~hingeless.analyses.linear.Stability` with its equilibrium, matrices,
    eigenvalues, modes, fractions, static Jacobian and tangent (what the mode tracker and
    the next step read), ``roots`` empty (the steps of the naming's continuation between
    θ = 0 and the point named, :func:`hingeless.analyses.naming.label_roots_steps`)."""

    kind: ClassVar[str] = "track"

    def solve(self):
        return analyze(self.equations,
                       continue_equilibrium(self.equations, self.theta, self.history),
                       records=False)


@dataclass(frozen=True, eq=False)
class EigenvaluesStep(Request):
    """The eigenvalues-only continuation step to θ from ``history``
    (:func:`~hingeless.analyses.continuation.light_step`) → a light
    :class:`~hingeless.analyses.linear.Stability`; with ``references`` (per nearby point
    its solutions at θ and at the pitches of ``history``) Newton starts from the
    prediction they correct (:func:`~hingeless.analyses.continuation.reference_start`)."""

    kind: ClassVar[str] = "light"
    equations: BladeEquations
    theta: float
    history: tuple = ()
    references: tuple = ()

    def solve(self):
        return light_step(self.equations, self.theta, self.history, self.references)


@dataclass(frozen=True, eq=False)
class FullAnalysis(Request):
    """The full analysis at a solved equilibrium →
    :class:`~hingeless.analyses.linear.Stability`."""

    kind: ClassVar[str] = "analyze"
    equations: BladeEquations
    equilibrium: Equilibrium

    def solve(self):
        return analyze(self.equations, self.equilibrium)


@dataclass(frozen=True, eq=False)
class EigenvalueSlopes(Request):
    """The exact derivatives ds/dθ along the equilibrium path of one root of each of the
    analyses ``analyses`` of the point ``equations`` (light or full, with their tangents),
    the root of value ``values[i]`` of ``analyses[i]``
    (:func:`~hingeless.analyses.slopes.eigenvalue_slopes`) → ndarray of complex, one per
    analysis [per rev per rad]; NaN for an analysis without a path tangent (a singular
    static Jacobian) and where :func:`~hingeless.analyses.slopes.stacked_slopes` gives it."""

    kind: ClassVar[str] = "slope"
    equations: BladeEquations
    analyses: tuple
    values: tuple

    def arguments(self):
        """(states z = (q, λ), pitches, tangents, values) of the analyses."""
        states = [np.append(a.equilibrium.coordinates, a.equilibrium.inflow)
                  for a in self.analyses]
        tangents = [np.full(len(z), np.nan) if a.tangent is None else np.asarray(a.tangent)
                    for a, z in zip(self.analyses, states)]
        return states, [a.theta for a in self.analyses], tangents, list(self.values)

    def solve(self):
        states, thetas, tangents, values = self.arguments()
        return stacked_slopes(self.equations, np.array(states), np.array(thetas),
                              np.array(tangents), np.array(values, dtype=complex)[:, None])[:, 0]

    @staticmethod
    def together(equations, requests) -> list:
        """The slopes of several requests of one structure from the stacked equations
        ``equations`` of their points, each point repeated once per analysis of its
        request (one batch of :func:`~hingeless.analyses.slopes.stacked_slopes`)."""
        parts = [r.arguments() for r in requests]
        joined = [np.array(sum((list(p[k]) for p in parts), [])) for k in range(4)]
        slopes = stacked_slopes(equations, joined[0], joined[1], joined[2],
                                joined[3].astype(complex)[:, None])[:, 0]
        out, start = [], 0
        for r in requests:
            out.append(slopes[start:start + len(r.analyses)])
            start += len(r.analyses)
        return out


@dataclass(frozen=True)
class LockNumberAnswer:
    """The answer to a :class:`LockNumberStep`: the equilibrium and its eigen-analysis."""

    equilibrium: Equilibrium
    eigenvalues: Any
    modes: Any
    fractions: Any
    static_jacobian: Any


@dataclass(frozen=True, eq=False)
class LockNumberStep(Request):
    """A step of the Lock-number continuation from vacuum (the naming): Newton at θ from the
    equilibrium ``guess`` with ``jacobian`` (None: exact), or if that fails the continuation
    in θ from 0, and the linear analysis there → :class:`LockNumberAnswer`."""

    kind: ClassVar[str] = "lock"
    equations: BladeEquations
    theta: float
    guess: Equilibrium
    jacobian: Any = None

    def solve(self):
        try:  # Newton from the last solution, with its Jacobian to start
            state = solve_equilibrium(self.equations, self.theta, self.guess,
                                      jacobian=self.jacobian)
        except ConvergenceError:
            state = solve_equilibria(self.equations, continuation_path([self.theta])[0])[-1]
        linear = linear_analysis(self.equations, state)
        return LockNumberAnswer(state, linear.eigenvalues, linear.modes, linear.fractions,
                                linear.static_jacobian)


@dataclass(frozen=True, eq=False)
class BranchTracking(Request):
    """The mode tracker along one continuation's steps, the branches of the point
    ``equations`` (weights its structural mass) →
    :class:`~hingeless.analyses.tracking.TrackedBranches`
    (:func:`~hingeless.analyses.tracking.track_branches`); the lockstep engine tracks
    many points' continuations at once (:meth:`together`)."""

    kind: ClassVar[str] = "tracking"
    equations: BladeEquations
    values: tuple
    vectors: tuple
    parameter: tuple
    first_order: Any = None

    def solve(self):
        return track_branches(list(self.values), list(self.vectors), self.parameter,
                              weights=self.equations.structural_mass,
                              first_order=self.first_order)

    @staticmethod
    def together(requests) -> list:
        """Per request its tracking, made with the others of its shape (steps, roots at
        every step, coordinates, the first step's order given or not) by
        :func:`~hingeless.analyses.tracking.track_branches_stacked`, which makes
        ``track_branches``' pairings with its order of operations; None where a request
        has no partner or another count of roots somewhere (tracked on its own)."""
        groups: dict = {}
        for k, r in enumerate(requests):
            counts = {len(v) for v in r.values}
            if len(counts) != 1 or (r.first_order is not None
                                    and len(r.first_order) not in counts):
                continue
            shape = (len(r.values), counts.pop(), np.shape(r.vectors[0])[0],
                     r.first_order is None)
            groups.setdefault(shape, []).append(k)
        out = [None] * len(requests)
        for (_, _, _, plain), members in groups.items():
            if len(members) < 2:
                continue
            mine = [requests[k] for k in members]
            # Each step's vectors laid out as the eigen-analysis gives them (columns
            # contiguous), as track_branches reads them.
            vectors = np.swapaxes(np.array([[np.asarray(v).T for v in r.vectors]
                                            for r in mine]), 2, 3)
            tracked = track_branches_stacked(
                np.array([list(r.values) for r in mine]), vectors,
                np.array([list(r.parameter) for r in mine], dtype=float),
                weights=np.array([r.equations.structural_mass for r in mine]),
                first_order=None if plain else np.array([r.first_order for r in mine]))
            for k, branches in zip(members, tracked or [None] * len(members)):
                out[k] = branches
        return out


@dataclass(frozen=True, eq=False)
class Together:
    """Requests of one generator that need none of each other's answers, asked in one
    round (their engine makes them with the other generators' requests of their kinds) →
    the tuple of their answers, in order. Where the answer of one of them raises, the first
    such exception in their order is thrown into the generator instead (the requests after
    it are not answered one at a time).

    A round of them can hold more requests than :func:`run` has generators under way (the
    naming's steps between a map scan's anchors: on the 100 × 100 θ_crit map of
    docs/sweeps.md up to 668 of 256 generators, 226 MiB at its peak, growing with the search
    range); :func:`run` gives the engine at most its window of one kind and structure at
    once (:func:`_bounded_answers`)."""

    requests: tuple


class Engine(Protocol):
    """What answers the requests of a round (one request per unfinished generator)."""

    def answer(self, requests: list) -> list:
        """Per request its answer, or None where the engine leaves it to the request's
        one-point answer (:meth:`Request.solve`)."""


class OnePointEngine:
    """The one-point engine: every request by its own one-point answer."""

    def answer(self, requests: list) -> list:
        return [None] * len(requests)


ONE_POINT = OnePointEngine()
"""The engine of the one-point path (it keeps no state)."""


def run(generators, engine: Engine = ONE_POINT, *, failures=(), window: int | None = None,
        stats: dict | None = None) -> list:
    """Run request generators to their ends with ``engine``.

    At each round the requests of the unfinished generators are given to
    ``engine.answer``; a request it leaves (None) is answered by its own
    :meth:`Request.solve`. An exception of that answer is thrown into the generator at its
    request: a generator may end there with a result (a continuation that stops,
    :func:`hingeless.analyses.path.continuation_steps`) or let it end the generator.

    Parameters
    ----------
    generators : sequence of generator
        Each yields :class:`Request` objects (or :class:`Together` of several) and returns
        its result.
    engine : Engine
    failures : tuple of exception types
        Exceptions that end a generator (returned in its place) rather than the call.
    window : int or None
        Most generators under way at once (None: all); the next starts as one ends. Also
        the most requests of one kind and structure given to ``engine.answer`` at once (at
        least :data:`MIN_BOUND`; None: no bound): a larger round (:class:`Together`) is
        given in parts (:func:`_bounded_answers`).
    stats : dict, optional
        Filled with counts: ``rounds``, and per request kind the answers made by the engine
        (``batched_KIND``) and one at a time (``single_KIND``).

    Returns
    -------
    list
        Each generator's result, or the exception (one of ``failures``) that ended it.
    """
    stats = {} if stats is None else stats
    limit = None if window is None else max(int(window), MIN_BOUND)
    results = [None] * len(generators)
    pending = {}
    waiting = list(range(len(generators)))[::-1]  # not started yet, the next one last

    def start():
        while waiting and len(pending) < (window or len(generators)):
            p = waiting.pop()
            try:
                pending[p] = next(generators[p])
            except StopIteration as done:
                results[p] = done.value

    def parts(asked):
        return asked.requests if type(asked) is Together else (asked,)

    start()
    while pending:
        live = sorted(pending)
        stats["rounds"] = stats.get("rounds", 0) + 1
        asked = [pending[p] for p in live]
        flat = [r for a in asked for r in parts(a)]
        answers = iter(_bounded_answers(engine, flat, limit))
        for p, request in zip(live, asked):
            mine = [next(answers) for _ in parts(request)]
            try:
                made, failure = [], None
                for one, answer in zip(parts(request), mine):
                    key = ("batched_" if answer is not None else "single_") + one.kind
                    stats[key] = stats.get(key, 0) + 1
                    if answer is None:  # by the single-point path
                        try:
                            answer = one.solve()
                        except Exception as exc:  # the generator's to handle (a
                            failure = exc  # continuation ends there) or to raise
                            break
                    made.append(answer)
                if failure is not None:
                    pending[p] = generators[p].throw(failure)
                    continue
                pending[p] = generators[p].send(tuple(made) if type(request) is Together
                                                else made[0])
            except StopIteration as done:
                results[p] = done.value
                del pending[p]
            except failures as exc:
                results[p] = exc
                generators[p].close()
                del pending[p]
        start()
    return results


MIN_BOUND = 4
"""The least bound of :func:`_bounded_answers`: a group of more requests is cut into parts of
more than half of it, so of at least 2 (a request alone in its kind goes to the one-point
path)."""


def _bounded_answers(engine, requests: list, limit: int | None) -> list:
    """``engine.answer(requests)``, with at most ``limit`` requests of one kind and
    structure (the engine's ``key_of`` of their equations, where it has one) in one call,
    so that a batch (one Newton, jet pass and eigen-analysis) never holds more: a group
    larger than ``limit`` is cut into nearly equal parts in its order (each of more than
    half of ``limit``, so, with ``limit`` at least :data:`MIN_BOUND`, none is left alone
    to the one-point path); every other group is given whole in the first call, in the
    round's order, as it was without the bound. ``limit`` None: all in one call.

    Bit for bit it is not the undivided batch: a stacked product's last bits depend on
    the rows beside it (on the 100 × 100 map the divided rounds' naming steps differ by
    ~2e-15 relative in their eigenvalues; the map's Dataset is identical,
    benchmarks/naming_rounds.py)."""
    if limit is None or len(requests) <= limit:
        return engine.answer(requests)
    key_of = getattr(engine, "key_of", None)
    groups: dict = {}
    for k, request in enumerate(requests):
        key = (type(request), None if key_of is None else key_of(request.equations))
        groups.setdefault(key, []).append(k)
    calls: list = []  # per call, the positions in ``requests`` it answers
    for members in groups.values():
        parts = -(-len(members) // limit)
        for j in range(parts):
            if j == len(calls):
                calls.append([])
            calls[j] += members[j * len(members) // parts:(j + 1) * len(members) // parts]
    if len(calls) == 1:
        return engine.answer(requests)
    out = [None] * len(requests)
    for positions in calls:
        positions.sort()  # the round's order within each call
        for k, answer in zip(positions, engine.answer([requests[k] for k in positions])):
            out[k] = answer
    return out


def solve(generator):
    """The result of one request generator on the one-point path."""
    return run([generator])[0]


def drive(steps, answer):
    """Run a coroutine to its end: each value it yields is answered with
    ``answer(value)``; returns its return value (the scan's and the refinement's plain
    loops)."""
    try:
        request = next(steps)
        while True:
            request = steps.send(answer(request))
    except StopIteration as stop:
        return stop.value
