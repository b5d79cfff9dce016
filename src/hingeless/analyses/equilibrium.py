"""Nonlinear steady equilibrium of the blade at a collective pitch.

The unknowns are the generalized coordinates q and the uniform inflow λ; the equations are
the static residual R(q, 0, 0; θ, λ) = 0 of :class:`hingeless.model.equations.BladeEquations`
and the momentum inflow balance. Newton's method with the exact (jet) Jacobian of
that residual, with continuation in θ: see ``docs/theory.md``, section "Equilibrium".
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.equations import BladeEquations
from ..errors import ConvergenceError, ParameterError

__all__ = ["Equilibrium", "PathResult", "solve_equilibrium", "solve_equilibria",
           "equilibrium_path", "continuation_path", "CONTINUATION_STEP"]

CONTINUATION_STEP = 0.05
"""Largest pitch step when an equilibrium is reached by continuation from θ = 0 [rad]."""

#: Most steps of a continuation path (500 rad at :data:`CONTINUATION_STEP`): a pitch far
#: beyond any blade's overflowed or ran out of memory building the path.
MAX_CONTINUATION_STEPS = 10_000

RESIDUAL_TOLERANCE = 1e-12
"""Converged when the largest residual is below this [generalized force, mΩ²R²]..."""
STEP_TOLERANCE = 1e-13
"""... or when the largest Newton step is below this [-]."""
MAX_ITERATIONS = 40


@dataclass(frozen=True)
class Equilibrium:
    """A converged steady equilibrium.

    Attributes
    ----------
    theta : float
        Collective pitch θ [rad].
    coordinates : ndarray, shape (n,)
        Generalized coordinates q (lag V_j, flap W_j, torsion Φ_j) [-].
    inflow : float
        Uniform induced inflow λ, positive down [ΩR].
    tip_flap, tip_lag : float
        Tip flap w (up) and lag v (toward the leading edge) deflections [R].
    tip_twist : float
        Tip elastic twist φ, nose up [rad].
    residual : float
        Largest absolute residual at the solution [mΩ²R²].
    iterations : int
        Newton iterations taken.
    coordinate_names : tuple of str
        Names of the coordinates.
    """

    theta: float
    coordinates: np.ndarray = field(repr=False)
    inflow: float
    tip_flap: float
    tip_lag: float
    tip_twist: float
    residual: float
    iterations: int
    coordinate_names: tuple = field(repr=False, default=())

    converged = True
    """Always True: a solve that does not converge raises :class:`ConvergenceError`."""

    def tip(self) -> dict:
        """Tip deflections ``{"w", "v", "phi"}`` [R, R, rad]."""
        return {"w": self.tip_flap, "v": self.tip_lag, "phi": self.tip_twist}

    def to_dict(self) -> dict:
        """Plain-Python summary (JSON-ready), with the output names of the package
        (``tip_flap``, ``tip_lag``, ``tip_twist``, ``induced_inflow``)."""
        return {
            "theta": self.theta,
            "tip_flap": self.tip_flap, "tip_lag": self.tip_lag, "tip_twist": self.tip_twist,
            "induced_inflow": self.inflow,
            "residual": self.residual,
            "iterations": self.iterations,
            "coordinates": dict(zip(self.coordinate_names, map(float, self.coordinates))),
        }


CHORD_RATE = 0.1
"""Slowest residual reduction per step for which Newton keeps a Jacobian that was not
evaluated at the current point (a chord step) [-]."""

CHORD_STEPS = 3
"""Most further chord steps Newton accepts, at the last step's rate, before it evaluates the
exact Jacobian: one exact evaluation costs several residuals, and converges in about two."""


def chord_too_slow(rate, norm):
    """True where a chord step's reduction ``rate`` (new over old residual norm) is too
    slow: above :data:`CHORD_RATE`, or such that more than :data:`CHORD_STEPS` further steps
    at that rate would be needed to bring ``norm`` below ``RESIDUAL_TOLERANCE``. Works on
    one point or on arrays of them."""
    reach = (RESIDUAL_TOLERANCE / np.maximum(norm, RESIDUAL_TOLERANCE)) ** (1.0 / CHORD_STEPS)
    return rate > np.minimum(CHORD_RATE, reach)


def _newton_step(jacobian, residual):
    """The Newton step −J⁻¹R, or None where J is exactly singular.

    ``numpy.linalg.solve`` is LAPACK's gesv, getrf then getrs: the step, bit for bit, that
    ``scipy.linalg.lu_solve(lu_factor(J), −R)`` gave, checked on every Newton step of the
    one-point analyses and on random matrices of 1 to 200 rows (for 100 rows and more, N ≥
    33, only with one BLAS thread, every command's: numpy's OpenBLAS splits such a getrf
    between its threads and rounds otherwise), on this project's machine: numpy and scipy
    ship their own OpenBLAS builds, whose kernels for another CPU may round otherwise, so
    the tests hold the step to a backward-stable solve's forward error, not to the bit
    (tests/test_equilibrium.py). Below :data:`FACTORED_ROWS` rows a chord step
    factorizes its Jacobian again, which costs less than scipy's ``lu_solve`` alone (N = 6),
    and the module needs no scipy.linalg, about 0.15 s of every command's start (issue 22,
    start-up); from there on :class:`_Steps` factorizes each Jacobian once.
    """
    try:
        return np.linalg.solve(jacobian, -residual)
    except np.linalg.LinAlgError:
        return None


FACTORED_ROWS = 40
"""Rows of the Jacobian (n + 1: N ≥ 13) from which the one-point Newton's steps with one
Jacobian solve with its LU factors, made once (LAPACK's getrf, then getrs a step: the
algorithm of ``numpy.linalg.solve``'s gesv, split), instead of gesv at every step. Measured
2026-12-24 (one BLAS thread, load 1.2–2.0): gesv 4.4 µs against getrs 6.5 µs at 19 rows,
38.5 against 8.3 µs at 100 (about 20 % of a residual there), 176 against 12 at 200."""


class _Steps:
    """Newton steps −J⁻¹R with one Jacobian J (:func:`_newton_step`; from
    :data:`FACTORED_ROWS` rows by J's LU factors, made at the first step; None where J is
    exactly singular)."""

    def __init__(self, jacobian):
        self.jacobian = jacobian
        self._factors = None

    def __call__(self, residual):
        if self.jacobian.shape[0] < FACTORED_ROWS:
            return _newton_step(self.jacobian, residual)
        from ..blas_threads import scipy_linalg

        lapack = scipy_linalg().lapack
        if self._factors is None:
            lu, pivots, info = lapack.dgetrf(self.jacobian)
            self._factors = (lu, pivots) if info == 0 else ()  # info > 0: U singular
        if not self._factors:
            return None
        step, info = lapack.dgetrs(*self._factors, -residual)
        return step if info == 0 else None


def _newton(equations: BladeEquations, theta: float, q0, lam0, max_iterations: int,
            jacobian=None):
    """Newton's method on z = (q, λ); returns (z, residual norm, iterations, ok, jacobian).

    The Jacobian is exact (one jet pass) where it is evaluated. A Jacobian from a nearby
    point may be passed in; it is kept while its steps converge fast enough
    (:func:`chord_too_slow`) and replaced by the exact Jacobian at the current point
    otherwise, so the converged solution is that of the same residual whatever the start.
    A Jacobian that is not finite ends the solve unconverged; an exactly singular one is
    treated as a step that does not reduce the residual (refreshed where it is stale).
    """
    n = equations.size
    z = np.concatenate([np.asarray(q0, dtype=float), [float(lam0)]])
    residual = equations.static_residual(z[:n], theta, z[n])
    norm = np.max(np.abs(residual))
    if not np.isfinite(norm):
        return z, norm, 0, False, None
    if norm < RESIDUAL_TOLERANCE:
        return z, norm, 0, True, jacobian
    def exact_at(point):
        return equations.static_jacobian(point[:n], theta, point[n])[1]

    current = jacobian is None  # is the Jacobian evaluated at the current z?
    if current:
        jacobian = exact_at(z)
    if not np.isfinite(jacobian).all():
        return z, norm, 0, False, None
    steps = _Steps(jacobian)
    for iteration in range(1, max_iterations + 1):
        step = steps(residual)
        scale = 1.0
        while True:
            if step is not None:
                trial = z + scale * step
                new_residual = equations.static_residual(trial[:n], theta, trial[n])
                new_norm = np.max(np.abs(new_residual))
                if np.isfinite(new_norm) and (new_norm <= 0.5 * norm
                                              or new_norm < RESIDUAL_TOLERANCE):
                    break
            if not current:  # stale Jacobian: refresh it here and retry the full step
                jacobian, current = exact_at(z), True
                steps = _Steps(jacobian)
                step, scale = steps(residual), 1.0
                continue
            scale *= 0.5  # backtracking on the exact Newton direction
            if step is None or scale < 1e-4:
                return z, norm, iteration, False, jacobian
        step_size = scale * np.max(np.abs(step))
        z, residual, rate, norm = trial, new_residual, new_norm / max(norm, 1e-300), new_norm
        if norm < RESIDUAL_TOLERANCE or step_size < STEP_TOLERANCE * max(1.0, np.max(np.abs(z))):
            return z, norm, iteration, True, jacobian
        current = False
        if chord_too_slow(rate, norm):  # slow: Newton proper from here
            jacobian, current = exact_at(z), True
            steps = _Steps(jacobian)
    return z, norm, max_iterations, False, jacobian


def _package(equations, theta, z, norm, iterations, names=None) -> Equilibrium:
    """The :class:`Equilibrium` of the solution z = (q, λ) at θ of ``equations`` (``names``:
    their coordinate names as a tuple, made already; default made here)."""
    n = equations.size
    q = z[:n].copy()
    q.setflags(write=False)
    w, v, phi = equations.tip(q)
    return Equilibrium(
        theta=float(theta), coordinates=q, inflow=float(z[n]), tip_flap=float(w),
        tip_lag=float(v), tip_twist=float(phi), residual=float(norm),
        iterations=int(iterations),
        coordinate_names=tuple(equations.coordinate_names) if names is None else names)


def solve_equilibrium(equations: BladeEquations, theta: float, guess: Equilibrium | None = None,
                      *, coordinates=None, inflow=None,
                      max_iterations: int = MAX_ITERATIONS, jacobian=None) -> Equilibrium:
    """Steady equilibrium at one collective pitch.

    Parameters
    ----------
    equations : BladeEquations
        The blade's equations.
    theta : float
        Collective pitch θ [rad].
    guess : Equilibrium, optional
        Starting point (for example the solution at a nearby pitch).
    coordinates, inflow : optional
        Explicit starting coordinates [-] and inflow [ΩR]; default the undeformed blade
        with the closed-form inflow at θ.
    max_iterations : int
        Newton iteration limit.
    jacobian : ndarray, optional
        Jacobian of the static problem at a nearby point, to start with (see ``_newton``).

    Returns
    -------
    Equilibrium

    Raises
    ------
    ConvergenceError
        If Newton's method does not converge; the message gives θ, the residual and the
        iterations.
    """
    if guess is not None:
        q0, lam0 = guess.coordinates, guess.inflow
    else:
        q0 = np.zeros(equations.size) if coordinates is None else coordinates
        lam0 = equations.initial_inflow(theta) if inflow is None else inflow
    return _solve(equations, theta, q0, lam0, max_iterations, jacobian)[0]


def _solve(equations, theta, q0, lam0, max_iterations=MAX_ITERATIONS, jacobian=None):
    """Newton solve; returns the Equilibrium and the last Jacobian, or raises."""
    z, norm, iterations, ok, jacobian = _newton(equations, theta, q0, lam0, max_iterations,
                                                jacobian)
    if not ok:
        raise ConvergenceError(
            f"equilibrium did not converge at theta = {theta:.6g} rad: largest residual "
            f"{norm:.3g} after {iterations} Newton iteration{'' if iterations == 1 else 's'}"
            " (try a smaller theta step or check the stiffness parameters)",
            theta=theta, residual=norm, iterations=iterations,
        )
    return _package(equations, theta, z, norm, iterations), jacobian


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



def solve_equilibria(equations: BladeEquations, thetas, *, start: Equilibrium | None = None,
                     history=None, jacobian=None, max_halvings: int = 8,
                     tangents=None) -> list[Equilibrium]:
    """Equilibria along a sequence of pitch angles, by continuation: the records of
    :func:`equilibrium_path` (same arguments), or its ConvergenceError.

    Raises
    ------
    ConvergenceError
        If a step fails even after halving (its ``reached``: the equilibria solved before,
        one per entry of ``thetas``).
    """
    return equilibrium_path(equations, thetas, start=start, history=history,
                            jacobian=jacobian, max_halvings=max_halvings,
                            tangents=tangents).unwrap()


def equilibrium_path(equations: BladeEquations, thetas, *, start: Equilibrium | None = None,
                     history=None, jacobian=None, max_halvings: int = 8,
                     tangents=None) -> PathResult:
    """Equilibria along a sequence of pitch angles, by continuation.

    Each solve starts from a polynomial extrapolation through up to three previous solutions
    and from the last Newton Jacobian; a step that fails is halved (up to ``max_halvings``
    times) before the sweep gives up.

    Parameters
    ----------
    equations : BladeEquations
    thetas : sequence of float
        Pitch angles in the order to visit them [rad].
    start : Equilibrium, optional
        A known solution to continue from.
    history : list of Equilibrium, optional
        Up to three known solutions to extrapolate from (instead of ``start``).
    jacobian : ndarray, optional
        Static Jacobian at the last known solution.
    max_halvings : int
        Step halvings allowed for one step.
    tangents : list of ndarray or None, optional
        Exact path tangents dz/dθ of the ``history`` solutions (None where unknown): with
        two, the start is their cubic Hermite extrapolation (see :func:`predict`).

    Returns
    -------
    PathResult
        Its records one Equilibrium per entry of ``thetas``; where a step fails even after
        halving, those solved before it (``success`` False).
    """
    thetas = [float(t) for t in np.atleast_1d(thetas)]
    results: list[Equilibrium] = []
    if history is None:
        history = [] if start is None else [start]
    history = list(history)[-3:]
    tangents = ([None] * len(history) if tangents is None else list(tangents))[-len(history):] \
        if history else []
    for theta in thetas:
        target = theta
        depth = 0
        while True:
            q0, lam0 = _extrapolate(equations, target, history, tangents)
            try:
                solution, jacobian = _solve(equations, target, q0, lam0, jacobian=jacobian)
            except ConvergenceError as error:
                if not history or depth >= max_halvings:
                    return PathResult.failed(results, error)
                depth += 1
                target = 0.5 * (history[-1].theta + target)
                continue
            history = (history + [solution])[-3:]
            tangents = (tangents + [None])[-3:]
            if target == theta:
                break
            target, depth = theta, 0
        results.append(solution)
    return PathResult(results)


def _extrapolate(equations, theta, history, tangents=()):
    """Starting (q, λ) at θ: :func:`predict` from the recent solutions."""
    if not history:
        return np.zeros(equations.size), equations.initial_inflow(theta)
    z = predict(theta, [e.theta for e in history],
                [np.append(e.coordinates, e.inflow) for e in history], tangents)
    return z[:-1], z[-1]


def predict(theta, thetas, states, tangents=()):
    """Continuation predictor at θ from solved states (oldest first).

    The cubic Hermite extrapolation through the last two states and their exact tangents
    dz/dθ when both are known; the first-order Taylor step from a single state with its
    tangent; otherwise the Lagrange extrapolation through the states (up to three). Works
    on one state (n + 1,) or a batch (P, n + 1) alike, with the same arithmetic.

    Parameters
    ----------
    theta : float
        Target pitch [rad].
    thetas : sequence of float
        Pitch of each state [rad].
    states : sequence of ndarray
        z = (q, λ) of each state.
    tangents : sequence of ndarray or None
        dz/dθ of each state (None where unknown), aligned with ``states``.
    """
    tangents = list(tangents) + [None] * (len(states) - len(tangents))
    if len(states) >= 2 and tangents[-1] is not None and tangents[-2] is not None \
            and thetas[-1] != thetas[-2]:
        return hermite_extrapolation(theta, thetas[-2], thetas[-1], states[-2], tangents[-2],
                                     states[-1], tangents[-1])
    if len(states) == 1 and tangents[-1] is not None:
        return states[-1] + (theta - thetas[-1]) * tangents[-1]
    points = [k for k, t in enumerate(thetas) if t != theta]
    if not points or len({thetas[k] for k in points}) < len(points):
        points = [len(states) - 1]
    return lagrange_extrapolation(theta, [thetas[k] for k in points],
                                  [states[k] for k in points])


def _per_point(coefficient, value):
    """``coefficient`` (a number, or one per point, shape (P,)) shaped to multiply ``value``
    (shape (P, ...)) point by point: a number as it is."""
    if not isinstance(coefficient, np.ndarray):
        return coefficient
    return coefficient.reshape(coefficient.shape + (1,) * (value.ndim - coefficient.ndim))


def hermite_extrapolation(theta, start, end, state_start, tangent_start, state_end,
                          tangent_end):
    """The cubic Hermite polynomial through two solved states and their tangents dz/dθ,
    evaluated at θ (the continuation predictor of :func:`predict`).

    With t = (θ − θ₀)/h, h = θ₁ − θ₀:
    z(θ) = (2t³ − 3t² + 1) z₀ + (t³ − 2t² + t) h z₀' + (−2t³ + 3t²) z₁ + (t³ − t²) h z₁'.
    One point (θ, θ₀, θ₁ numbers, states (n + 1,)), P points at one pitch (states
    (P, n + 1)), or P points each at its own pitches (θ, θ₀, θ₁ of shape (P,),
    :meth:`hingeless.analyses.lockstep.LockstepPath._starts`): each point's numbers go
    through the same operations in the same order, so a point's prediction is the same to
    the last bit alone or in a batch.

    Parameters
    ----------
    theta : float or ndarray, shape (P,)
        Target pitch [rad].
    start, end : float or ndarray, shape (P,)
        Pitches θ₀ and θ₁ of the two states, θ₀ ≠ θ₁ [rad].
    state_start, state_end : ndarray, shape (n + 1,) or (P, n + 1)
        z = (q, λ) at θ₀ and θ₁.
    tangent_start, tangent_end : ndarray, shape (n + 1,) or (P, n + 1)
        dz/dθ at θ₀ and θ₁ [1/rad].
    """
    width = end - start
    t = (theta - start) / width
    t2, t3 = t * t, t * t * t
    return (_per_point(2.0 * t3 - 3.0 * t2 + 1.0, state_start) * state_start
            + _per_point((t3 - 2.0 * t2 + t) * width, tangent_start) * tangent_start
            + _per_point(-2.0 * t3 + 3.0 * t2, state_end) * state_end
            + _per_point((t3 - t2) * width, tangent_end) * tangent_end)


def lagrange_extrapolation(theta, pitches, values):
    """The Lagrange polynomial through ``values`` at ``pitches``, evaluated at θ:
    Σᵢ Πⱼ≠ᵢ (θ − θⱼ)/(θᵢ − θⱼ) vᵢ (of the states in :func:`predict`, of the static
    Jacobians in :func:`hingeless.analyses.continuation.predict_jacobian`).

    One point (θ and each pitch numbers, values of any shape) or P points each at its own
    pitches (θ and each pitch of shape (P,), values (P, ...)), each point's numbers
    through the same operations in the same order: a point's value is the same to the
    last bit alone or in a batch.

    Parameters
    ----------
    theta : float or ndarray, shape (P,)
        Target pitch [rad].
    pitches : sequence of float or of ndarray, shape (P,)
        Distinct pitches of the values [rad].
    values : sequence of ndarray
        The values at ``pitches``, aligned with them.
    """
    out = 0.0
    for i, value in enumerate(values):
        weight = 1.0
        for j, pitch in enumerate(pitches):
            if j != i:
                weight = weight * ((theta - pitch) / (pitches[i] - pitch))
        out = out + _per_point(weight, value) * value
    return out


def continuation_path(targets, step: float = CONTINUATION_STEP):
    """Continuation path from θ = 0 through ``targets`` in the order given.

    Parameters
    ----------
    targets : sequence of float
        Pitch angles to reach [rad].
    step : float
        Largest step [rad].

    Returns
    -------
    path : list of float
        0 first, then evenly spaced steps of at most ``step`` to each target in turn [rad].
    indices : list of int
        Position of each target in ``path``.

    Raises
    ------
    hingeless.errors.ParameterError
        If a target is not finite or the path would take more than
        :data:`MAX_CONTINUATION_STEPS` steps.
    """
    path, indices = [0.0], []
    total = 0.0
    for target in (float(t) for t in targets):
        current = path[-1]
        steps = abs(target - current) / step
        total += steps
        if not (np.isfinite(target) and total <= MAX_CONTINUATION_STEPS):
            raise ParameterError(
                f"theta = {target:g} rad is too far for the continuation from theta = 0: more "
                f"than {MAX_CONTINUATION_STEPS} steps of {step:g} rad (at most "
                f"{MAX_CONTINUATION_STEPS * step:g} rad of pitch in all)")
        count = int(np.ceil(steps - 1e-9))
        if target != current:
            path.extend(float(t) for t in np.linspace(current, target, max(count, 1) + 1)[1:])
        indices.append(len(path) - 1)
    return path, indices
