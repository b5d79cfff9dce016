"""The critical pitch with fewer and cheaper analyses, for θ_crit maps.

:func:`scan_critical_pitch` finds the same crossing as
:func:`hingeless.stability.critical_pitch` (the first root whose real part goes from ≤ 0 to
> 0 in the range, roots already unstable at the start carried and reported, not used), with
the same rules, but

* every analysis but the last is *eigenvalues only* (:func:`numpy.linalg.eigvals` of the
  state matrix of one jet linearization, no eigenvectors, no Root records);
* the scan skips grid points (up to ``max_stride - 1`` in a row) where every root is stable
  and stays so at twice its last rate over the stride; the Hermite predictor with the
  exact path tangent keeps Newton at about two iterations even on the longer steps;
* the bracket is refined by Brent's method on the tracked real part, and only the analysis
  at θ_crit is a full :func:`hingeless.stability.analyze` (labels, frequency).

θ_crit agrees with :func:`~hingeless.stability.critical_pitch` to the refinement tolerance
(both are Brent results to ``tolerance``), not bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .equations import BladeEquations
from .equilibrium import continuation_path
from .errors import ParameterError
from .stability import (
    UNSTABLE_TOLERANCE,
    CriticalPitch,
    analyze,
    continue_equilibrium,
    match_roots,
    path_tangent,
    state_matrix,
)

__all__ = ["scan_critical_pitch", "MAX_STRIDE"]

MAX_STRIDE = 3
"""Most grid steps of :func:`scan_critical_pitch` in one scan step."""


@dataclass(frozen=True)
class _Light:
    """An eigenvalues-only analysis: what continuation and root matching need."""

    theta: float
    equilibrium: object
    eigenvalues: np.ndarray
    static_jacobian: np.ndarray
    tangent: np.ndarray | None


def _upper(values):
    """One root per conjugate pair (Im ≥ 0), largest real part first, as eigen_analysis."""
    scale = np.maximum(np.abs(values), 1.0)
    values = values[values.imag >= -1e-10 * scale]
    return values[np.lexsort((values.imag, -values.real))]


def light_analysis(equations: BladeEquations, equilibrium) -> _Light:
    """Jet linearization, static Jacobian, path tangent and eigenvalues only."""
    q, theta, lam = equilibrium.coordinates, equilibrium.theta, equilibrium.inflow
    lin = equations.linearization(q, theta, lam, with_theta=True)
    jacobians, dtheta = equations.static_jacobians(lin, lam)
    values = np.linalg.eigvals(state_matrix(lin.mass[0], lin.damping[0], lin.stiffness[0]))
    return _Light(float(theta), equilibrium, _upper(values), jacobians[0],
                  path_tangent(jacobians[0], dtheta[0]))


def _step(equations, theta, history):
    return light_analysis(equations, continue_equilibrium(equations, theta, history))


def _stride(now, rates, width, max_stride, carried):
    """Fine cells to the next scan point: the most for which no root, moving at twice its
    last rate, can come within reach of Re s = 0 (roots unstable since the start, which
    never define θ_crit, aside)."""
    real = now.eigenvalues.real[~carried]
    rates = rates[~carried]
    for stride in range(max_stride, 1, -1):
        reach = real + 2.0 * stride * width * np.maximum(rates, 0.0)
        if np.all(reach < -UNSTABLE_TOLERANCE) and np.all(real < -UNSTABLE_TOLERANCE):
            return stride
    return 1


def scan_critical_pitch(equations: BladeEquations, start: float = 0.0, stop: float = 0.6, *,
                        step: float = 0.01, max_stride: int = MAX_STRIDE,
                        tolerance: float = 1e-8) -> CriticalPitch:
    """Critical pitch by an adaptive eigenvalues-only scan and Brent's refinement.

    The scan visits the points of :func:`hingeless.stability.critical_pitch`'s grid
    (``step``), skipping up to ``max_stride - 1`` of them wherever every root is stable and,
    moving at twice its last rate, stays so over the stride; near a crossing it steps every
    grid point, so it finds the same bracket.

    Parameters
    ----------
    equations : BladeEquations
    start, stop : float
        Pitch range [rad], start < stop.
    step : float
        Finest scan step [rad] (that of ``critical_pitch``).
    max_stride : int
        Most grid steps in one scan step.
    tolerance : float
        Absolute tolerance on θ_crit [rad].

    Returns
    -------
    CriticalPitch
        As :func:`hingeless.stability.critical_pitch`; ``evaluations`` counts the
        equilibrium + eigen-analyses (all eigenvalues only but the one at θ_crit and, when
        some root is unstable at the start, the one there).
    """
    if not (np.isfinite(start) and np.isfinite(stop) and stop > start):
        raise ParameterError(f"theta range must have start < stop, got {start:g}:{stop:g}")
    count = int(np.ceil((stop - start) / step)) + 1
    thetas = np.linspace(start, stop, count)
    width = (stop - start) / (count - 1)
    path = continuation_path([start])[0]
    recent = []
    for theta in path:
        recent = (recent + [_step(equations, theta, recent)])[-3:]
    evaluations = len(path)
    first = recent[-1]
    was_unstable = first.eigenvalues.real > UNSTABLE_TOLERANCE
    before = first
    rates = np.zeros(len(first.eigenvalues))
    bracket = None
    position = 0
    while position < count - 1:
        position = min(position + _stride(before, rates, width, max_stride, was_unstable), count - 1)
        theta = thetas[position]
        now = _step(equations, theta, recent)
        recent = (recent + [now])[-3:]
        evaluations += 1
        index = match_roots(before.eigenvalues, now.eigenvalues)
        crossing = [
            k for k, j in enumerate(index)
            if not was_unstable[k] and before.eigenvalues[k].real <= UNSTABLE_TOLERANCE
            and now.eigenvalues[j].real > UNSTABLE_TOLERANCE
        ]
        if crossing:
            k = max(crossing, key=lambda k: now.eigenvalues[index[k]].real)
            bracket = (before, now, before.eigenvalues[k], now.eigenvalues[index[k]])
            break
        carried = np.zeros(len(now.eigenvalues), dtype=bool)
        carried[index] = was_unstable
        was_unstable = carried
        rates = np.zeros(len(now.eigenvalues))
        rates[index] = (now.eigenvalues[index].real - before.eigenvalues.real) / (
            now.theta - before.theta)
        before = now

    def unstable_roots(full):
        return tuple(r for r in full.roots if r.real > UNSTABLE_TOLERANCE)

    if bracket is None:
        at_start = unstable_roots(analyze(equations, first.equilibrium)) \
            if np.any(first.eigenvalues.real > UNSTABLE_TOLERANCE) else ()
        return CriticalPitch(None, None, None, (float(start), float(stop)),
                             unstable_at_start=at_start, evaluations=evaluations)

    low, high, s_low, s_high = bracket
    cache = {low.theta: (low, int(np.argmin(np.abs(low.eigenvalues - s_low)))),
             high.theta: (high, int(np.argmin(np.abs(high.eigenvalues - s_high))))}

    def tracked_real(theta):
        nonlocal evaluations
        if theta in cache:
            res, j = cache[theta]
            return res.eigenvalues[j].real
        near = low if abs(theta - low.theta) <= abs(theta - high.theta) else high
        res = _step(equations, theta, [near])
        evaluations += 1
        fraction = (theta - low.theta) / (high.theta - low.theta)
        predicted = s_low + fraction * (s_high - s_low)
        j = int(np.argmin(np.abs(res.eigenvalues - predicted)))
        cache[theta] = (res, j)
        return res.eigenvalues[j].real

    if s_low.real >= 0.0:
        theta_crit = low.theta
    else:
        theta_crit = brentq(tracked_real, low.theta, high.theta, xtol=tolerance,
                            rtol=4 * np.finfo(float).eps, maxiter=100)
    tracked_real(theta_crit)
    light, _ = cache[theta_crit]
    at = analyze(equations, light.equilibrium)  # the one full analysis: labels, frequency
    s = light.eigenvalues[cache[theta_crit][1]]
    j = int(np.argmin(np.abs(at.eigenvalues - s)))
    root = at.roots[j]
    at_start = unstable_roots(analyze(equations, first.equilibrium)) \
        if np.any(first.eigenvalues.real > UNSTABLE_TOLERANCE) else ()
    return CriticalPitch(
        theta_crit=float(theta_crit), label=root.label, frequency=root.frequency,
        search_range=(float(start), float(stop)), unstable_at_start=at_start, stability=at,
        evaluations=evaluations,
    )
