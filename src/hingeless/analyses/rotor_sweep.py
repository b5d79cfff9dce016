"""The rotor on its support over a range of rotor speeds: the fixed-frame Coleman diagram
and the unstable bands (ground resonance).

:func:`rotor_sweep` solves the roots at each rpm (:func:`~hingeless.analyses.
ground_resonance.rotor_stability`, multiblade or Floquet) and finds each band where the
real part of a tracked branch exceeds a threshold τ (:data:`GROWTH_THRESHOLD` times Ω, a round-off
floor of the method) by Brent's method between the speeds that bracket its edges; the
peak growth rate by a bounded scalar maximization inside the band. The roots are tracked
across the speeds (:mod:`hingeless.analyses.tracking`), each branch named once, and the
bands found per branch: its real part between two speeds is that of the root there that
continues it. Where the growth rises
as the square root of the distance to the edge (an undamped coalescence), the edge found
is within (τ / c)² of the true one, far below the tolerances of the tests. A band
narrower than the spacing of the speeds can be missed; a band open at the sweep's end has
that speed as its edge.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, NamedTuple

import numpy as np
import scipy.optimize

from hingeless.analyses.ground_resonance import (FloquetModes, floquet_modes, floquet_root,
                                                 rotor_stability)
from hingeless.analyses.rotor_roots import (RotorRoot, RotorStability, fixed_frame_weights,
                                            rotating_weights)
from hingeless.analyses.tracking import TrackedBranches, assign, track_branches
from hingeless.errors import ConvergenceError
from hingeless.model.rotor import NONDIMENSIONAL_ROTOR_SPEED, ElasticBlade, RotorCase

__all__ = ["UnstableBand", "SlowGrowth", "RotorSweep", "rotor_sweep", "largest_branch_at",
           "GROWTH_THRESHOLD", "ELASTIC_GROWTH_THRESHOLD", "growth_threshold_ratio",
           "growth_threshold", "grows_slowly", "slow_growth_of"]

#: τ / Ω, the growth rate below which a root counts as neutral, by method [-].
GROWTH_THRESHOLD = {"multiblade": 1e-10, "floquet": 1e-8}
#: τ / Ω for the elastic blade: its model's floor. At a deflected equilibrium in vacuo
#: (a sectioned blade with its centre of mass off the axis, pretwist and precone) the
#: moderate-deflection ordering leaves the blade's K unsymmetric by ~3e-7 of its size, and
#: an undamped blade's real parts reach ~1e-8 Ω (docs/theory.md §18.6).
ELASTIC_GROWTH_THRESHOLD = 1e-6


@dataclasses.dataclass(frozen=True)
class UnstableBand:
    """A range of rotor speed in which a root grows.

    Attributes
    ----------
    start_rpm, stop_rpm : float
        Its edges [rpm].
    name : str
        The growing root's name at the peak.
    peak_real : float
        The largest growth rate in the band [1/s].
    peak_rpm : float
        Where [rpm].
    """

    start_rpm: float
    stop_rpm: float
    name: str
    peak_real: float
    peak_rpm: float

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class SlowGrowth:
    """The fastest-growing root that counts as neutral only because of the elastic blade's
    model floor: its real part is above the method's round-off floor
    (:data:`GROWTH_THRESHOLD`) but not above τ (:data:`ELASTIC_GROWTH_THRESHOLD` times Ω,
    docs/theory.md §18.6). Reported so that the threshold never hides it.

    Attributes
    ----------
    rpm : float
        Where [rpm].
    name : str
        The root's name.
    real : float
        Its growth rate, the real part [1/s].
    threshold : float
        τ there [1/s].
    """

    rpm: float
    name: str
    real: float
    threshold: float

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class RotorSweep:
    """The roots of the rotor at each speed of a sweep and its unstable bands.

    Attributes
    ----------
    case : RotorCase
    points : tuple of RotorStability
        One per rpm, in the order asked.
    bands : tuple of UnstableBand
    method : str
    branches : TrackedBranches or None
        The tracked branches: ``index[s, b]`` is branch b's root in ``points[s].roots``
        (−1 where it has none), ``confidence[s, b]`` its step's confidence [-].
    names : tuple of str
        Each branch's name.
    slow_growth : SlowGrowth or None
        The fastest root that grows but more slowly than τ (counted neutral,
        :func:`slow_growth_of`); None if there is none.
    tracking : tuple or None
        What the tracker saw, for :func:`largest_branch_at`: each speed's step, the tracked
        branches over the steps' roots, and each named branch's column among them (not
        compared, not printed).
    """

    case: RotorCase
    points: tuple
    bands: tuple
    method: str
    branches: TrackedBranches | None = None
    names: tuple = ()
    slow_growth: SlowGrowth | None = None
    tracking: tuple | None = dataclasses.field(default=None, compare=False, repr=False)

    @property
    def rpm(self) -> np.ndarray:
        """The rotor speeds [rpm]."""
        return np.array([p.rpm for p in self.points])

    def to_dict(self) -> dict[str, Any]:
        """The sweep as the JSON of ``hingeless rotor``: ``rpm``, ``roots`` (a list per
        rpm), ``bands``, ``method``, and ``slow_growth`` (:class:`SlowGrowth`) where a root
        grows more slowly than τ."""
        if self.case.nondimensional:
            return self._nondimensional_dict()
        out = {"rpm": [float(r) for r in self.rpm],
               "roots": [[root.to_dict() for root in p.roots] for p in self.points],
               "bands": [band.to_dict() for band in self.bands],
               "method": self.method}
        if self.slow_growth is not None:
            out["slow_growth"] = self.slow_growth.to_dict()
        return out

    def _nondimensional_dict(self) -> dict[str, Any]:
        """A nondimensional case's JSON: ``rpm`` the speed ratios Ω/Ω₀, ``real`` and
        ``peak_real`` per rev of Ω₀ [-], ``frequency_hz`` null, and ``"units":
        "nondimensional"`` (docs/theory.md §18.6)."""
        nominal = NONDIMENSIONAL_ROTOR_SPEED

        def root(r: RotorRoot) -> dict[str, Any]:
            out = r.to_dict()
            out.update(real=r.real / nominal, frequency_hz=None)
            return out

        bands = []
        for band in self.bands:
            out = band.to_dict()
            out["peak_real"] = band.peak_real / nominal
            bands.append(out)
        out = {"rpm": [float(r) for r in self.rpm],
               "roots": [[root(r) for r in p.roots] for p in self.points],
               "bands": bands, "method": self.method, "units": "nondimensional"}
        if self.slow_growth is not None:
            slow = out["slow_growth"] = self.slow_growth.to_dict()
            slow.update(real=slow["real"] / nominal, threshold=slow["threshold"] / nominal)
        return out


def _method(case: RotorCase, method: str | None) -> str:
    return method or ("multiblade" if case.time_invariant else "floquet")


def rotor_sweep(case: RotorCase, rpms, *, method: str | None = None) -> RotorSweep:
    """The Coleman diagram and the unstable bands of a rotor over its speeds.

    The roots are tracked from speed to speed (:func:`~hingeless.analyses.tracking.
    track_branches`: MAC of the mode vectors, predicted eigenvalues, a confidence per
    step; :func:`_steps` says which vectors), each branch is named once, where its shape
    is purest (:func:`_branch_names`), and the name is carried along it; the bands are
    found branch by branch.

    Parameters
    ----------
    case : RotorCase
    rpms : sequence of float
        Rotor speeds [rpm], > 0, increasing.
    method : str, optional
        ``"multiblade"`` or ``"floquet"``; default as :func:`rotor_stability` chooses.

    Returns
    -------
    RotorSweep
        Its points' roots carry the branch's name and the step's ``confidence``.
    """
    chosen = _method(case, method)
    rpms = [float(r) for r in rpms]
    if not rpms:
        return RotorSweep(case=case, points=(), bands=(), method=chosen)
    steps = [_step(case, r, chosen) for r in rpms]
    tracked = track_branches([st.values for st in steps], [st.vectors for st in steps],
                             parameter=np.array(rpms), weights=steps[0].weights)
    roots = _branch_roots(case, steps, tracked)  # branch -> {step: RotorRoot}
    names = _branch_names(roots)
    points, index = [], np.full((len(rpms), len(roots)), -1, dtype=int)
    for s, rpm in enumerate(rpms):
        here = [(b, dataclasses.replace(by_step[s], name=names[b],
                                        confidence=float(tracked.confidence[s, by_step.key])))
                for b, by_step in enumerate(roots) if s in by_step]
        order = sorted(range(len(here)), key=lambda k: _key(here[k][1]))
        for position, k in enumerate(order):
            index[s, here[k][0]] = position
        points.append(RotorStability(rpm=rpm, roots=tuple(here[k][1] for k in order),
                                     method=chosen))
    branches = TrackedBranches(index=index, confidence=np.array(
        [[points[s].roots[j].confidence if j >= 0 else 0.0 for j in row]
         for s, row in enumerate(index)]).reshape(index.shape))
    bands = [band for b, by_step in enumerate(roots)
             for band in _branch_bands(case, chosen, steps, tracked, by_step, names[b])]
    return RotorSweep(case=case, points=tuple(points),
                      bands=tuple(sorted(bands, key=lambda x: (x.start_rpm, x.name))),
                      method=chosen, branches=branches, names=tuple(names),
                      slow_growth=slow_growth_of(case, points),
                      tracking=(tuple(steps), tracked, tuple(r.key for r in roots)))


def _key(root: RotorRoot):
    """Least damped first (as :func:`rotor_stability` orders its roots)."""
    return (-root.real, root.frequency_hz, root.name)


class _Step(NamedTuple):
    """What the tracker sees of one speed: ``values`` and ``vectors`` (its columns) and
    the coordinates' ``weights``; ``point`` (multiblade) or ``modes`` (Floquet)."""

    rpm: float
    values: np.ndarray
    vectors: np.ndarray
    weights: np.ndarray
    point: RotorStability | None
    modes: FloquetModes | None

    def real(self, j: int) -> float:
        """The real part of the tracked root j [1/s]."""
        if self.modes is None:
            return self.point.roots[j].real
        return float(self.modes.principal[j].real)


def _step(case: RotorCase, rpm: float, method: str) -> _Step:
    """One speed for the tracker.

    Multiblade: the roots (ω >= 0) by λ / Ω [per rev] and their fixed-frame shapes.
    Floquet: every characteristic multiplier μ (both of a conjugate pair) with the
    displacement part of its monodromy eigenvector in the blades' own coordinates, which,
    unlike the fixed-frame shape, does not depend on the harmonic chosen for the frequency;
    the harmonic is then chosen once per branch (:func:`_branch_roots`)."""
    if method == "multiblade":
        point = rotor_stability(case, rpm, method=method)
        omega = rpm * math.pi / 30.0
        return _Step(rpm, np.array([root.eigenvalue / omega for root in point.roots]),
                     np.column_stack([root.shape for root in point.roots]),
                     fixed_frame_weights(case, rpm), point, None)
    modes = floquet_modes(case, rpm)
    n = modes.vectors.shape[0] // 2
    return _Step(rpm, modes.multipliers, modes.vectors[:n], rotating_weights(case, rpm),
                 None, modes)


class _ByStep(dict):
    """A branch's roots by step, with the tracked branch's column (``key``)."""

    def __init__(self, key: int):
        super().__init__()
        self.key = key


def _branch_roots(case: RotorCase, steps, tracked: TrackedBranches) -> list[_ByStep]:
    """Each tracked branch's roots, in the fixed frame, by step.

    Multiblade: the roots as solved. Floquet: the frequency of a multiplier is
    arg μ / T + m Ω; along a branch arg μ is unwrapped (continuous in the rotor speed) and
    the one alias (the integer added to the unwrapped arg μ / 2π) is the dominant
    harmonic at the branch's least damped speed (largest |μ|: where it matters, and inside
    any band, so the same whatever the sweep's range), so the frequency is continuous
    along the branch and the fixed-frame shape is that of the same harmonic. Of a conjugate
    pair of multipliers the one with ω >= 0 is kept, a real multiplier always.
    """
    out = []
    for b in range(tracked.branches):
        at = [s for s in range(len(steps)) if tracked.index[s, b] >= 0]
        by_step = _ByStep(b)
        if steps[0].modes is None:
            for s in at:
                by_step[s] = steps[s].point.roots[tracked.index[s, b]]
            out.append(by_step)
            continue
        j = [int(tracked.index[s, b]) for s in at]
        mu = np.array([steps[s].modes.multipliers[k] for s, k in zip(at, j)])
        angle = np.angle(mu)
        turns = np.unwrap(angle) / (2 * math.pi)  # continuous arg μ / 2π [per rev]
        energy = [steps[s].modes.energy[k] for s, k in zip(at, j)]
        harmonics = steps[at[0]].modes.harmonics
        lowest, highest = int(harmonics.min()), int(harmonics.max())

        def columns(offset):
            """Each step's spectrum column of the harmonic continuing ``offset``."""
            m = np.rint(turns + offset - angle / (2 * math.pi)).astype(int)
            return np.where((m >= lowest) & (m <= highest), m % len(harmonics), -1)

        least = int(np.argmax([abs(m) for m in mu]))  # the least damped step
        dominant = int(np.argmax(energy[least]))
        offset = round(angle[least] / (2 * math.pi) + harmonics[dominant] - turns[least])
        kept = (mu.imag == 0.0) | (turns + offset >= 0.0)  # else its conjugate's
        for (s, k), column, keep in zip(zip(at, j), columns(offset), kept):
            if not keep:
                continue
            if column < 0:
                column = int(np.argmax(steps[s].modes.energy[k]))
            by_step[s] = floquet_root(case, steps[s].modes, k, column)
        if by_step:
            out.append(by_step)
    return out


def _purity(root: RotorRoot) -> float:
    """The largest energy fraction of a root's shape: 1 for a pure one [-]."""
    return max(root.fractions.values(), default=0.0)


def _branch_names(roots) -> list[str]:
    """Each branch's one name: that of its root at the speed where the root's shape is
    purest (the largest share of kinetic energy in one coordinate group; the first such
    speed on a tie). Far from a coalescence the name is unambiguous, and the purest point
    is the one farthest from it, so the name does not depend on where the sweep starts."""
    names = []
    for by_step in roots:
        purest = max(sorted(by_step), key=lambda s: _purity(by_step[s]))
        names.append(by_step[purest].name)
    return names


def growth_threshold_ratio(case: RotorCase, method: str) -> float:
    """τ / Ω for ``case`` by ``method``: :data:`GROWTH_THRESHOLD`, or for an elastic
    (hingeless) blade its model's floor :data:`ELASTIC_GROWTH_THRESHOLD` if larger [-]."""
    ratio = GROWTH_THRESHOLD[method]
    if isinstance(case.blade, ElasticBlade):
        ratio = max(ratio, ELASTIC_GROWTH_THRESHOLD)
    return ratio


def growth_threshold(case: RotorCase, method: str, rpm: float) -> float:
    """τ at ``rpm`` [1/s]: a root whose real part does not exceed it counts as neutral
    (:func:`growth_threshold_ratio` times Ω)."""
    return growth_threshold_ratio(case, method) * rpm * math.pi / 30.0


def grows_slowly(case: RotorCase, method: str, real: float, rpm: float) -> bool:
    """Whether a real part ``real`` [1/s] at ``rpm`` is above the method's round-off floor
    (:data:`GROWTH_THRESHOLD` times Ω) but not above τ (:func:`growth_threshold`): a
    growth that only the elastic blade's threshold counts as neutral."""
    floor = GROWTH_THRESHOLD[method] * rpm * math.pi / 30.0
    return bool(floor < real <= growth_threshold(case, method, rpm))


def slow_growth_of(case: RotorCase, points) -> SlowGrowth | None:
    """The root of ``points`` (:class:`RotorStability` at each speed) with the largest
    real part among those above the method's round-off floor (:data:`GROWTH_THRESHOLD`
    times Ω) but not above τ (:func:`growth_threshold`): a root the elastic blade's
    threshold counts as neutral; None if there is none (always for rigid blades, whose τ
    is the round-off floor)."""
    found = None
    for point in points:
        rpm = point.rpm
        for root in point.roots:
            if (grows_slowly(case, point.method, root.real, rpm)
                    and (found is None or root.real > found.real)):
                found = SlowGrowth(rpm=float(rpm), name=root.name, real=float(root.real),
                                   threshold=float(growth_threshold(case, point.method, rpm)))
    return found


def _continuation(steps, tracked: TrackedBranches, key: int):
    """What a root at a speed between the sweep's is paired with on branch ``key``
    (:func:`~hingeless.analyses.tracking.assign`): a function of the speed [rpm] giving the
    branch's mode vector at the sweep speed nearest it that has one, and its value there
    predicted by linear interpolation between the bracketing ones. The branch's samples
    are gathered once, here, for every call (a band's Brent search makes dozens)."""
    at = [s for s in range(len(steps)) if tracked.index[s, key] >= 0]
    rpms = np.array([steps[s].rpm for s in at])
    values = np.array([steps[s].values[tracked.index[s, key]] for s in at])

    def continuing(rpm: float):
        if len(at) > 1:
            k = int(np.clip(np.searchsorted(rpms, rpm), 1, len(at) - 1))
            t = (rpm - rpms[k - 1]) / (rpms[k] - rpms[k - 1])
            predicted = (1 - t) * values[k - 1] + t * values[k]
            near = k if abs(rpms[k] - rpm) < abs(rpms[k - 1] - rpm) else k - 1
        else:
            predicted, near = values[0], 0
        return steps[at[near]].vectors[:, tracked.index[at[near], key]], predicted

    return continuing


def largest_branch_at(sweep: RotorSweep, rpm: float) -> tuple[int, float]:
    """The named branch whose root has the largest real part at a speed between the
    sweep's, and that real part.

    The roots at ``rpm`` are paired with every tracked branch at once, as one more step of
    the sweep would pair them (:func:`~hingeless.analyses.tracking.assign`: the MAC with
    each branch's vector at the nearest sweep speed that has it, and its eigenvalue
    interpolated between the bracketing ones); of the named branches, the one paired with
    the root of the largest real part is returned (a tie, as a double root's, goes to the
    first name in alphabetical order).

    Parameters
    ----------
    sweep : RotorSweep
        A sweep of :func:`rotor_sweep` (with its ``tracking``).
    rpm : float
        The speed [rpm], within the sweep's range.

    Returns
    -------
    branch : int
        Its index in ``sweep.names``.
    real : float
        Its root's real part at ``rpm`` [1/s].

    Raises
    ------
    hingeless.errors.ConvergenceError
        If no named branch is paired with a root at ``rpm``, which no sweep reaches: the
        pairing is a complete assignment of min(branches, roots) >= 1 pairs; by multiblade
        every tracked branch is named (and a real system has a root with ω >= 0); by
        Floquet the count of multipliers never changes, so every branch is paired, and of
        a conjugate pair at least one is named. The guard gives a map point's one-line
        message (:func:`~hingeless.studies.rotor_map.rotor_map` records it as failed)
        rather than ``max`` of an empty sequence.
    """
    steps, tracked, keys = sweep.tracking
    step = _step(sweep.case, float(rpm), sweep.method)
    columns = [c for c in range(tracked.branches) if np.any(tracked.index[:, c] >= 0)]
    pairs = [_continuation(steps, tracked, c)(float(rpm)) for c in columns]
    found = assign(np.column_stack([vector for vector, _ in pairs]), step.values,
                   step.vectors, predicted=np.array([value for _, value in pairs]),
                   weights=step.weights)
    root_of = dict(zip(columns, (int(j) for j in found.index)))
    named = sorted((sweep.names[b], b, step.real(root_of[key])) for b, key in enumerate(keys)
                   if root_of.get(key, -1) >= 0)
    if not named:  # not reached: see Raises
        raise ConvergenceError(f"the roots at {float(rpm):g} rpm pair with none of the "
                               "sweep's named branches; the peak there cannot be named")
    _, branch, real = max(named, key=lambda item: item[2])  # the first name of a tie
    return branch, float(real)


def _real_between(case: RotorCase, method: str, steps, tracked: TrackedBranches, key: int):
    """The real part [1/s] of branch ``key``'s root at any speed between the sweep's: the
    roots there paired (:func:`~hingeless.analyses.tracking.assign`) with the branch's
    vector at the nearest sweep speed that has it, its value predicted by linear
    interpolation between the bracketing ones (:func:`_continuation`)."""
    continuing = _continuation(steps, tracked, key)

    def real(rpm: float) -> float:
        step = _step(case, rpm, method)
        vector, predicted = continuing(rpm)
        found = assign(vector[:, None], step.values, step.vectors,
                       predicted=np.array([predicted]), weights=step.weights)
        return step.real(int(found.index[0]))

    return real


def _branch_bands(case: RotorCase, method: str, steps, tracked: TrackedBranches,
                  by_step, name: str) -> list[UnstableBand]:
    """The unstable bands of one branch: where its real part exceeds τ."""
    key = by_step.key
    at = sorted(by_step)
    rpms = [steps[s].rpm for s in at]
    values = [by_step[s].real - growth_threshold(case, method, r) for s, r in zip(at, rpms)]
    if not any(v > 0 for v in values):
        return []
    real = _real_between(case, method, steps, tracked, key)

    def excess(rpm: float) -> float:
        return real(rpm) - growth_threshold(case, method, rpm)

    bands = []
    start = rpms[0] if values[0] > 0 else None
    for j in range(1, len(rpms)):
        if values[j - 1] <= 0 < values[j]:
            start = _edge(excess, rpms[j - 1], rpms[j])
        elif values[j - 1] > 0 >= values[j]:
            bands.append(_band(real, name, start, _edge(excess, rpms[j - 1], rpms[j])))
            start = None
    if start is not None:
        bands.append(_band(real, name, start, rpms[-1]))
    return bands


def _edge(excess, low: float, high: float) -> float:
    return float(scipy.optimize.brentq(excess, low, high, xtol=1e-11, rtol=1e-15,
                                       maxiter=200))


def _band(real, name: str, start: float, stop: float) -> UnstableBand:
    if stop > start:
        found = scipy.optimize.minimize_scalar(lambda rpm: -real(rpm), bounds=(start, stop),
                                               method="bounded",
                                               options={"xatol": 1e-6 * stop})
        peak_rpm = float(found.x)
    else:
        peak_rpm = start
    return UnstableBand(start_rpm=float(start), stop_rpm=float(stop), name=name,
                        peak_real=float(real(peak_rpm)), peak_rpm=peak_rpm)
