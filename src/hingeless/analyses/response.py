"""Nonlinear time response of the blade about its equilibrium.

The equations of motion are the residual of :class:`hingeless.model.equations.BladeEquations`,
the same function the equilibrium and the linearization use,

.. math:: R(q, \\dot q, \\ddot q;\\ \\theta, \\lambda) = 0 .

R is exactly linear in the accelerations, :math:`R = R(q, \\dot q, 0) + M(q, \\dot q)\\,\\ddot q`,
and :math:`M` is obtained from one batched real evaluation of R (rows :math:`\\ddot q = e_k`
minus the row :math:`\\ddot q = 0`). The first-order system in the state
:math:`x = (q, \\dot q)` is

.. math:: \\dot x = \\big(\\dot q,\\; -M^{-1}R(q, \\dot q, 0)\\big),

integrated for the deviation :math:`y = x - x_{eq}` from the Newton equilibrium (so that the
relative tolerance applies to the motion, not to the steady deflection). The default
integrator (Radau IIA, :mod:`hingeless.analyses.integrator`) takes the implicit form
:math:`F(x, \\dot x) = (\\dot q - v,\\ R(q, v, \\dot v)) = 0` instead, with
:math:`\\partial F/\\partial\\dot x = \\mathrm{diag}(I, M)` and
:math:`\\partial F/\\partial x = [[0, -I], [\\partial R/\\partial q,\\,
\\partial R/\\partial\\dot q]]`, so that an evaluation is one plain residual pass (no M, no
solve); scipy's integrators take the explicit form with its exact Jacobian
:math:`[[0, I], [-M^{-1}\\partial R/\\partial q,\\, -M^{-1}\\partial R/\\partial\\dot q]]`.
Both Jacobians are the complex-step derivatives of the same residual at the current state
and its acceleration. The collective pitch θ is held at its equilibrium
value; the uniform inflow λ follows the option ``inflow_dynamics`` (docs/theory.md §8.4):

* ``"frozen"`` (default): λ held at its equilibrium value λ₀, as in the linearization;
* ``"dynamic"``: λ is one more state, with the Pitt–Peters equation
  :math:`m_a\\dot\\lambda = [C_T(q, \\dot q, \\ddot q, \\lambda) - C_{T0}]
  - [2\\lambda|\\lambda| - 2\\lambda_0|\\lambda_0|]`, C_T the strip-theory thrust of the same
  residual pass (:meth:`~hingeless.model.equations.BladeEquations.residual_and_thrust`) and
  C_T0 its value at the equilibrium; q̈ enters C_T linearly (Greenberg's apparent mass), so
  the system's mass matrix is block lower-triangular, [[M, 0], [−∂C_T/∂q̈, m_a]];
* ``"quasi-static"``: the same balance with m_a = 0, an index-1 algebraic equation: with
  the default Radau λ is an algebraic state of the implicit form; with scipy's integrators
  it is solved at every evaluation (chord Newton from the last λ). The samples stay (q, q̇),
  λ beside them (the default Radau's algebraic state; scipy's: the balance solved).

Time is the azimuth ψ = Ωt [rad]; one revolution is 2π. Deflections are divided by R, the
twist is in rad. See ``docs/response.md``.
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from ..model.equations import BladeEquations
from .equilibrium import Equilibrium
from ..errors import ParameterError
from ..rootfinding import brent_root
from .integrator import ImplicitRadau
from .linear import lowest_block_mode
from .state_space import (inflow_coupling, inflow_perturbation, quasi_static_matrices,
                          state_matrix)
from .motion import _InflowMotion, _Motion, jacobi_integral
from .response_result import TWO_PI, Response, SimulationInterrupted
from .signals import DampedSinusoids, fit_damped_sinusoids
from ..validation import check_disturbance, check_theta

__all__ = [
    "AMPLITUDE_BOUND",
    "DEFAULT_DISTURBANCE",
    "INFLOW_DISTURBANCE",
    "INTEGRATORS",
    "MIN_RTOL",
    "SAMPLES_PER_REVOLUTION",
    "TIP_DISTURBANCES",
    "DampedSinusoids",
    "Response",
    "SimulationInterrupted",
    "check_run",
    "disturbance_names",
    "disturbance_state",
    "fit_damped_sinusoids",
    "jacobi_integral",
    "simulate",
    "simulate_equations",
]

SAMPLES_PER_REVOLUTION = 36
"""Default output samples per revolution (every 10° of azimuth) [-]."""

MIN_SAMPLES_PER_REVOLUTION = 20
"""Fewest output samples per revolution allowed [-]."""

MAX_SAMPLES_PER_REVOLUTION = 3600
"""Most output samples per revolution allowed (one every 0.1° of azimuth) [-]."""

MAX_SAMPLES = 2_000_000
"""Most output samples of one run (duration times samples per revolution) [-]."""

MIN_RTOL = 2.3e-14
"""Smallest relative tolerance of a run, about 100 times the machine epsilon (103.6 eps: the floor
scipy's solvers put on theirs, 100 eps = 2.2204e-14, rounded up to a number a user can type, so
that no solver raises it again with a warning) [-]: below it the error
test asks for digits a double does not hold, and the step shrinks for nothing (an rtol of 1e-20
runs for minutes)."""

AMPLITUDE_BOUND = 0.1
"""Default bound on the tip deviation from the equilibrium: |Δw|, |Δv| [R] or |Δφ| [rad].

The moderate-deflection model (docs/theory.md, §1) is not meant beyond it; a growing
response stops there."""

DEFAULT_DISTURBANCE = {"tip_lag": 1e-3}
"""Disturbance used when none is given: the tip lagged forward by 0.001 R."""

INTEGRATORS = {"Radau": "ImplicitRadau", "scipy-Radau": "Radau", "BDF": "BDF",
               "LSODA": "LSODA"}
"""Stiffness-aware integrators by name (the name of the class, :func:`_integrator`). ``"Radau"`` (implicit Runge-Kutta, order 5,
L-stable), the default, is :class:`hingeless.analyses.integrator.ImplicitRadau` on the
implicit equations R(q, q̇, q̈) = 0 (no M⁻¹ per evaluation; a quasi-static λ is an
algebraic state of it); ``"scipy-Radau"`` is
``scipy.integrate.Radau`` on the explicit right-hand side, the same method (the reference
of the implicit one); BDF and LSODA are scipy's. Radau keeps lightly damped oscillations
with few steps, where BDF of order > 2 needs many more (measured in docs/response.md)."""

TIP_DISTURBANCES = {
    "tip_lag": ("lag", "displacement"),
    "tip_flap": ("flap", "displacement"),
    "tip_twist": ("torsion", "displacement"),
    "tip_lag_velocity": ("lag", "velocity"),
    "tip_flap_velocity": ("flap", "velocity"),
    "tip_twist_velocity": ("torsion", "velocity"),
}
"""Disturbances of the tip: direction and whether it is a displacement or a velocity.

A tip disturbance has the shape of the first mode of its direction alone (the lowest
eigenvector of that direction's block of M⁻¹K at the equilibrium), scaled so that the tip
value (w, v [R] or φ [rad]; velocities per unit ψ) equals the given number; the other
directions start at their equilibrium values."""

INFLOW_DISTURBANCE = "inflow"
"""Name of the disturbance of the inflow state (``inflow_dynamics = "dynamic"`` only): the
initial δλ [ΩR]."""

_VELOCITY_SUFFIX = "_velocity"

_PROBE_FRACTIONS = np.arange(1.0, 5.0)
"""Interior points of each step where the bound is checked: ψ_old + k h/4, k = 1..4."""



# --------------------------------------------------------------------------- disturbances


def disturbance_names(equations: BladeEquations) -> list[str]:
    """The disturbance names allowed for these equations.

    The tip disturbances of :data:`TIP_DISTURBANCES` (``tip_twist`` only with elastic
    torsion), then one modal amplitude per generalized coordinate (``V1``, ``W1``,
    ``PHI1``, ...; ``zeta``, ``beta`` for the rigid blade), each also with the suffix
    ``_velocity`` for its rate.
    """
    names = [name for name, (direction, _) in TIP_DISTURBANCES.items()
             if direction != "torsion" or equations.nt]
    names += list(equations.coordinate_names)
    names += [name + _VELOCITY_SUFFIX for name in equations.coordinate_names]
    if has_inflow_state(equations):
        names.append(INFLOW_DISTURBANCE)
    return names


def has_inflow_state(equations: BladeEquations) -> bool:
    """True when the time response carries the inflow λ as a state
    (``inflow_dynamics = "dynamic"``)."""
    return equations.options.inflow_dynamics == "dynamic"


def _allowed_text(equations: BladeEquations) -> str:
    tips = [n for n in disturbance_names(equations) if n.startswith("tip_")]
    coords = list(equations.coordinate_names)
    if len(coords) > 2:
        modal = f"{coords[0]}..{coords[-1]}"
    else:
        modal = ", ".join(coords)
    text = ", ".join(tips) + f", or a modal amplitude {modal} (each also with _velocity)"
    if has_inflow_state(equations):
        text += f", or {INFLOW_DISTURBANCE} [Omega R]"
    return text


def _direction_mode(equations, mass, stiffness, direction):
    """Lowest eigenvector of one direction's block of M⁻¹K, tip value 1."""
    index = np.flatnonzero(equations.directions == direction)
    vector = lowest_block_mode(mass, stiffness, index)[1]
    tip_shape = equations.basis.tip_twist if direction == "torsion" \
        else equations.basis.tip_bending
    return index, vector / float(vector @ tip_shape)


def disturbance_state(equations: BladeEquations, equilibrium: Equilibrium,
                      disturbance: Mapping[str, float], *, mass=None,
                      stiffness=None) -> np.ndarray:
    """Initial deviation y₀ = (Δq, Δq̇) from the equilibrium for a disturbance.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
        The state disturbed.
    disturbance : mapping of str to float
        Name → value; the contributions add. Names as in :func:`disturbance_names`:
        ``tip_lag``, ``tip_flap`` [R], ``tip_twist`` [rad] (first-mode shape of that
        direction, see :data:`TIP_DISTURBANCES`), their ``_velocity`` forms [R/rad, 1]
        per unit ψ, and modal amplitudes ``V1``, ``W2``, ``PHI1``... [-] and their rates.
    mass, stiffness : ndarray, optional
        M and K of the linearization at the equilibrium (computed when not given).

    Returns
    -------
    ndarray, shape (2n,), or (2n + 1,) with the inflow state
        (Δq, Δq̇), and Δλ last when ``inflow_dynamics = "dynamic"`` (the disturbance
        ``inflow`` [ΩR]).

    Raises
    ------
    ParameterError
        For an unknown name or a value that is not a finite number.
    """
    n = equations.size
    state = np.zeros(2 * n + (1 if has_inflow_state(equations) else 0))
    if not disturbance:
        return state
    allowed = disturbance_names(equations)
    modes = {}
    for name, value in disturbance.items():
        if name not in allowed:
            raise ParameterError(
                f"unknown disturbance {name!r}; allowed: {_allowed_text(equations)}"
            )
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating,
                                                             np.integer)) \
                or not math.isfinite(float(value)):
            raise ParameterError(
                f"disturbance {name} must be a finite number, got {value!r}"
            )
        value = float(value)
        if name == INFLOW_DISTURBANCE:
            state[2 * n] += value
        elif name in TIP_DISTURBANCES:
            direction, kind = TIP_DISTURBANCES[name]
            if direction not in modes:
                if mass is None or stiffness is None:
                    mass, _, stiffness = equations.linearize(
                        equilibrium.coordinates, equilibrium.theta, equilibrium.inflow)
                modes[direction] = _direction_mode(equations, mass, stiffness, direction)
            index, shape = modes[direction]
            offset = n if kind == "velocity" else 0
            state[offset + index] += value * shape
        else:
            velocity = name.endswith(_VELOCITY_SUFFIX)
            base = name[:-len(_VELOCITY_SUFFIX)] if velocity else name
            k = list(equations.coordinate_names).index(base)
            state[(n if velocity else 0) + k] += value
    return state




def _tip_deviation(equations, y):
    """max(|Δw|, |Δv|, |Δφ|) at the tip of deviation(s) y (rows or a single vector)."""
    n = equations.size
    w, v, phi = equations.tip(np.asarray(y)[..., :n])
    return np.maximum(np.maximum(np.abs(w), np.abs(v)), np.abs(phi))


# --------------------------------------------------------------------------- simulation


def check_run(duration, samples_per_revolution=SAMPLES_PER_REVOLUTION,
              amplitude_bound=AMPLITUDE_BOUND, method="Radau", rtol=1e-6, atol=None, *,
              names: Mapping[str, str] | None = None) -> None:
    """Check the settings of a run (:func:`simulate_equations`) before anything is computed.

    Parameters
    ----------
    duration, samples_per_revolution, amplitude_bound, method, rtol, atol
        As :func:`simulate_equations` takes them.
    names : mapping of str to str, optional
        What to call a setting in the messages (e.g. ``{"samples_per_revolution":
        "--samples"}`` for the command line); default its argument's name.

    Raises
    ------
    hingeless.errors.ParameterError
        Naming the setting and what is allowed: ``duration`` not a finite number > 0
        [rev]; ``samples_per_revolution`` not an integer from
        :data:`MIN_SAMPLES_PER_REVOLUTION` to :data:`MAX_SAMPLES_PER_REVOLUTION`; more than
        :data:`MAX_SAMPLES` samples in all; ``amplitude_bound`` not a finite number > 0;
        an unknown ``method``; ``rtol`` not from :data:`MIN_RTOL` to below 1; ``atol`` not
        a finite number > 0.
    """
    def name(key: str) -> str:
        return (names or {}).get(key, key)

    if isinstance(duration, bool) or not isinstance(duration, (int, float)) \
            or not math.isfinite(duration) or duration <= 0:
        raise ParameterError(f"{name('duration')} must be a finite number > 0 (revolutions), "
                             f"got {duration!r}")
    if isinstance(samples_per_revolution, bool) or not isinstance(samples_per_revolution, int) \
            or not MIN_SAMPLES_PER_REVOLUTION <= samples_per_revolution \
            <= MAX_SAMPLES_PER_REVOLUTION:
        raise ParameterError(
            f"{name('samples_per_revolution')} must be an integer from "
            f"{MIN_SAMPLES_PER_REVOLUTION} to {MAX_SAMPLES_PER_REVOLUTION}, got "
            f"{samples_per_revolution!r}")
    if duration * samples_per_revolution > MAX_SAMPLES:
        raise ParameterError(
            f"{name('duration')} x {name('samples_per_revolution')} must be at most "
            f"{MAX_SAMPLES:,} output samples, got {duration:g} x {samples_per_revolution} "
            "(fewer samples or a shorter run)")
    if not (isinstance(amplitude_bound, (int, float)) and amplitude_bound > 0
            and math.isfinite(amplitude_bound)):
        raise ParameterError(f"{name('amplitude_bound')} must be a finite number > 0 (R or "
                             f"rad), got {amplitude_bound!r}")
    if method not in INTEGRATORS:
        allowed = ", ".join(repr(m) for m in INTEGRATORS)
        raise ParameterError(f"{name('method')} must be one of {allowed}, got {method!r}")
    if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) \
            or not MIN_RTOL <= rtol < 1:
        raise ParameterError(f"{name('rtol')} must be a number from {MIN_RTOL!r} (about 100 "
                             f"times the machine epsilon) to below 1, got {rtol!r}")
    if atol is not None and (isinstance(atol, bool) or not isinstance(atol, (int, float))
                             or not math.isfinite(atol) or not atol > 0):
        raise ParameterError(f"{name('atol')} must be a finite number > 0, got {atol!r}")


def simulate_equations(equations: BladeEquations, equilibrium: Equilibrium,
                       disturbance: Mapping[str, float] | None = None, *,
                       duration: float = 10.0,
                       samples_per_revolution: int = SAMPLES_PER_REVOLUTION,
                       linearized: bool = False, method: str = "Radau",
                       rtol: float = 1e-6, atol: float | None = None,
                       amplitude_bound: float = AMPLITUDE_BOUND,
                       case=None, progress=None) -> Response:
    """Time response from an equilibrium plus a disturbance.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
        Newton equilibrium at the collective pitch and its inflow λ₀ (held fixed with
        ``inflow_dynamics = "frozen"``; the state's start with ``"dynamic"``; the
        reference of the balance with ``"quasi-static"``, see the module notes).
    disturbance : mapping of str to float, optional
        Initial disturbance, name → value (see :func:`disturbance_state`; ``inflow`` [ΩR]
        with ``"dynamic"``); default :data:`DEFAULT_DISTURBANCE`. An empty mapping starts at
        the equilibrium itself.
    duration : float
        Length of the run [revolutions].
    samples_per_revolution : int
        Output samples per revolution, at least 20 [-].
    linearized : bool
        Response of the equations linearized about the equilibrium (exact matrix
        exponential of the state matrix) instead of the nonlinear equations.
    method : {'Radau', 'BDF', 'LSODA'}
        scipy integrator of the nonlinear equations.
    rtol : float
        Relative tolerance of the integrator on the deviation from the equilibrium, from
        :data:`MIN_RTOL` to below 1 [-].
    atol : float, optional
        Absolute tolerance [-]; default ``rtol`` times the largest initial
        deviation (coordinates and rates), so that the tolerance follows the size of the
        motion.
    amplitude_bound : float
        The run stops when max(|Δw|, |Δv|, |Δφ|) at the tip reaches this [R, rad];
        the response is then marked ``reached_bound`` and keeps the samples so far.
    case : Case, optional
        Stored with the result.
    progress : callable, optional
        Called as ``progress(done, total)`` in revolutions [rev] as the integration
        advances (after every step of the nonlinear integrator, every sample of the
        linearized run) and once at the end with ``done == total``; the library never
        prints.

    Returns
    -------
    Response
        Sampled at ``samples_per_revolution`` per revolution from ψ = 0, plus the stop
        point when the run ends early.

    Raises
    ------
    SimulationInterrupted
        On KeyboardInterrupt during the integration; its ``response`` holds the samples
        computed until then.
    """
    check_run(duration, samples_per_revolution, amplitude_bound, method, rtol, atol)
    disturbance = check_disturbance(disturbance)
    if disturbance is None:
        disturbance = dict(DEFAULT_DISTURBANCE)
    mode = equations.options.inflow_dynamics
    # In vacuo the quasi-static inflow has nothing to balance (no thrust): it stays frozen.
    responding = mode == "dynamic" or (mode == "quasi-static" and equations.has_aero)
    motion = _InflowMotion(equations, equilibrium) if responding \
        else _Motion(equations, equilibrium)
    n = equations.size
    need_linear = linearized or any(name in TIP_DISTURBANCES for name in disturbance)
    matrices = (equations.linearize(equilibrium.coordinates, equilibrium.theta,
                                    equilibrium.inflow) if need_linear else None)
    y0 = disturbance_state(equations, equilibrium, disturbance,
                           mass=None if matrices is None else matrices[0],
                           stiffness=None if matrices is None else matrices[2])
    start = float(_tip_deviation(equations, y0))
    if start >= amplitude_bound:
        raise ParameterError(
            f"the disturbance puts the tip {start:.3g} (R or rad) from the equilibrium, at or "
            f"above the amplitude bound {amplitude_bound:g} (--bound) from the start: give a "
            "smaller disturbance or a larger bound")
    scale = float(np.max(np.abs(y0))) if np.any(y0) else 1e-3
    if atol is None:
        atol = rtol * scale
    if isinstance(motion, _InflowMotion):  # the quasi-static λ, well inside the motion's atol
        motion.inflow_tolerance = max(1e-3 * atol, 1e-15)
    end = TWO_PI * float(duration)
    count = int(round(duration * samples_per_revolution))
    grid = np.linspace(0.0, end, count + 1)

    if progress is not None:
        def advanced(psi, total=float(duration)):
            progress(min(psi / TWO_PI, total), total)
    else:
        advanced = None
    interrupted = False
    try:
        if linearized:
            if responding:
                a, inflow_row = _responding_state_matrix(equations, equilibrium)
            else:
                a, inflow_row = state_matrix(*matrices), None
            times, states, status, steps = _linear_run(equations, a, y0, grid,
                                                       amplitude_bound, advanced)
        else:
            times, states, status, steps = _nonlinear_run(motion, y0, grid, end,
                                                          amplitude_bound, method, rtol, atol,
                                                          advanced)
    except _Interrupted as stop:
        interrupted = True
        times, states, steps = stop.times, stop.states, stop.steps
        status = (False, False, f"interrupted at psi = {times[-1]:.6g} rad "
                  f"({times[-1] / TWO_PI:.4g} rev) after {steps} steps; samples up to there "
                  "are kept")
    evaluations, used = (0, "expm") if linearized else (motion.evaluations, method)
    if progress is not None and not interrupted:
        progress(float(duration), float(duration))
    success, reached, message = status
    states = np.asarray(states)
    algebraic = None
    if states.shape[1] > motion.base.size:  # the quasi-static λ − λ₀ of the implicit Radau
        algebraic, states = states[:, motion.base.size], states[:, :motion.base.size]
    full = motion.base + states
    coordinates, velocities = full[:, :n], full[:, n:2 * n]
    inflow_history = None
    if responding and linearized:
        inflow_history = float(equilibrium.inflow) + (
            states[:, 2 * n] if inflow_row is None else states @ inflow_row)
    elif responding:  # quasi-static: the implicit Radau's λ, or the balance solved
        inflow_history = motion.inflow_at(states) if algebraic is None \
            else motion.inflow + algebraic
    w, v, phi = equations.tip(coordinates)
    arrays = [np.asarray(a, dtype=float) for a in (times, coordinates, velocities, w, v, phi)]
    if inflow_history is not None:
        arrays.append(np.asarray(inflow_history, dtype=float))
    for a in arrays:
        a.setflags(write=False)
    response = Response(
        time=arrays[0], coordinates=arrays[1], velocities=arrays[2], tip_flap=arrays[3],
        tip_lag=arrays[4], tip_twist=arrays[5], equilibrium=equilibrium,
        disturbance=disturbance, success=bool(success), message=message,
        reached_bound=bool(reached), amplitude_bound=float(amplitude_bound),
        linearized=bool(linearized), method=used, rtol=float(rtol), atol=float(atol),
        evaluations=int(evaluations), steps=int(steps), duration=float(duration),
        coordinate_names=tuple(equations.coordinate_names), case=case,
        inflow_history=arrays[6] if inflow_history is not None else None,
        inflow_dynamics=mode, interrupted=interrupted,
    )
    if interrupted:
        raise SimulationInterrupted(response)
    return response


_TIP_NAMES = ("flap deviation", "lag deviation", "twist deviation")


def _bound_message(time, bound, equations=None, y=None):
    """The stop at the bound, naming the tip deviation that reached it (when y is given):
    the bound applies to |Δw|, |Δv| [R] and |Δφ| [rad] alike, and a twist or flap transient
    can reach it before any growth."""
    which = "deviation"
    if y is not None:
        w, v, phi = equations.tip(np.asarray(y)[:equations.size])
        which = _TIP_NAMES[int(np.argmax(np.abs([w, v, phi])))]
    return (f"stopped at psi = {time:.6g} rad ({time / TWO_PI:.4g} rev): the tip {which} "
            f"reached the amplitude bound {bound:g} (growing response)")


def _step_bound(tips, polynomial):
    """An upper bound of the tip deviation over one step of the implicit Radau: the
    collocation polynomial is y_old + Σ_k b_k x^k with x in [0, 1] and the tip linear in
    the coordinates (``tips``, n × 3: w, v, φ of each coordinate), so
    |tip(y(x))| ≤ |tip(y_old)| + Σ_k |tip(b_k)| for each of w, v, φ."""
    n = tips.shape[0]
    rows = np.concatenate([polynomial.y_old[None, :n], polynomial.coefficients[:, :n]])
    return float(np.abs(rows @ tips).sum(axis=0).max())


class _Interrupted(Exception):
    """A run stopped by KeyboardInterrupt, with the samples and steps it had."""

    def __init__(self, times, states, steps):
        super().__init__("interrupted")
        count = min(len(times), len(states))  # an interrupt between the two appends
        self.times, self.states, self.steps = times[:count], states[:count], steps


def _nonlinear_run(motion, y0, grid, end, bound, method, rtol, atol, advanced=None):
    """Step the integrator, sampling on ``grid`` from its dense output; stop at the bound."""
    equations = motion.equations
    times, states = [0.0], [y0.copy()]
    steps = 0
    if _tip_deviation(equations, y0) >= bound:
        return times, states, (True, True, _bound_message(0.0, bound)), steps
    kwargs = {"rtol": rtol, "atol": atol}
    implicit = method == "Radau"  # ImplicitRadau on the motion's implicit form
    if method in ("scipy-Radau", "BDF"):
        kwargs["jac"] = motion.jacobian
    try:
        if implicit:
            solver = ImplicitRadau(motion, 0.0, motion.implicit_start(y0), end, **kwargs)
        else:
            solver = _integrator(method)(motion.rhs, 0.0, y0, end, **kwargs)
    except (np.linalg.LinAlgError, FloatingPointError, ValueError) as exc:
        return times, states, (False, False, f"integration failed at psi = 0: {exc}"), steps
    # The samples are the integrator's states: quasi-static, the implicit Radau's carry the
    # algebraic λ − λ₀ last (simulate_equations splits it off), scipy's do not have it.
    states[0] = solver.y.copy()
    tips = np.column_stack(equations.tip(np.eye(equations.size)))  # the tip map, n × 3
    try:
        next_sample = 1
        while solver.status == "running":
            try:
                message = solver.step()
            except (np.linalg.LinAlgError, FloatingPointError, ValueError) as exc:
                text = (f"integration failed at psi = {times[-1]:.6g} rad: the equations could "
                        f"not be evaluated ({exc}); samples up to there are kept")
                return times, states, (False, False, text), steps
            steps += 1
            if advanced is not None:
                advanced(solver.t)
            if solver.status == "failed":
                text = (f"integration failed at psi = {solver.t:.6g} rad ({message}); samples "
                        "up to there are kept")
                return times, states, (False, False, text), steps
            t_old, t_new = solver.t_old, solver.t
            dense = polynomial = solver.dense_output()
            last = np.searchsorted(grid, t_new, side="right")
            sample_times = grid[next_sample:last]
            # Unless the tip cannot reach the bound in this step (the implicit Radau's bound
            # of its polynomial), look for a crossing at the samples in the step and a few
            # interior points (np.linspace(t_old, t_new, 5)[1:], formed as linspace forms it).
            if not implicit or _step_bound(tips, polynomial) >= bound * (1.0 - 1e-9):
                probe = t_old + _PROBE_FRACTIONS * ((t_new - t_old) / 4.0)
                probe[-1] = t_new
                if sample_times.size:
                    probe = np.union1d(sample_times, probe)
                probe_states = np.atleast_2d(dense(probe).T)
                over = np.flatnonzero(_tip_deviation(equations, probe_states) >= bound)
                if over.size:
                    t_hit = probe[over[0]]
                    t_before = probe[over[0] - 1] if over[0] > 0 else t_old
                    crossing = brent_root(
                        lambda t: _tip_deviation(equations, dense(t)) - bound, t_before,
                        t_hit, xtol=1e-12 * max(1.0, t_hit)) \
                        if _tip_deviation(equations, dense(t_before)) < bound else t_before
                    keep = sample_times[sample_times < crossing]
                    for t in keep:
                        times.append(float(t))
                        states.append(dense(t))
                    times.append(float(crossing))
                    states.append(dense(crossing))
                    return times, states, (True, True, _bound_message(
                        crossing, bound, equations, states[-1])), steps
            for t in sample_times:
                times.append(float(t))
                states.append(dense(t))
            next_sample = last
    except KeyboardInterrupt:
        raise _Interrupted(times, states, steps) from None
    if next_sample < grid.size:  # the end point, if rounding left it out
        times.append(float(grid[-1]))
        states.append(solver.y.copy())
    text = (f"integrated to psi = {grid[-1]:.6g} rad ({grid[-1] / TWO_PI:.4g} rev) with "
            f"{steps} steps")
    return times, states, (True, False, text), steps


def _responding_state_matrix(equations, equilibrium):
    """State matrix of the linearized equations with the inflow responding, and (for
    quasi-static, whose state is (δq, δq̇)) the row δλ = ℓ·y; None for dynamic (δλ is the
    last state). The matrices of the eigen-analysis (docs/theory.md §8.4)."""
    q, theta, lam = equilibrium.coordinates, equilibrium.theta, equilibrium.inflow
    lin, thrust = equations.thrust_linearization(q, theta, lam)
    if equations.options.inflow_dynamics == "dynamic":  # in vacuo the inflow state uncoupled
        return state_matrix(*inflow_perturbation(equations, lin, thrust, lam)), None
    matrices = (lin.mass[0], lin.damping[0], lin.stiffness[0])
    coupling = inflow_coupling(equations, lin, thrust, lam)  # in air (quasi-static)
    n = equations.size
    a = state_matrix(*quasi_static_matrices(*matrices, coupling))
    row = (np.concatenate([coupling.coordinates, coupling.rates])
           + coupling.accelerations @ a[n:]) / coupling.stiffness
    return a, row


def _integrator(method: str):
    """The integrator class of :data:`INTEGRATORS` (scipy.integrate is imported here, when a
    response is computed, not with the package: it costs 0.15 s of start-up). scipy.linalg
    first, through :func:`hingeless.blas_threads.scipy_linalg`: scipy.integrate would load
    scipy's BLAS itself, past the limit in force, and its Radau and BDF factorize with it."""
    if method == "Radau":
        return ImplicitRadau
    from hingeless.blas_threads import scipy_linalg

    scipy_linalg()
    import scipy.integrate

    return getattr(scipy.integrate, INTEGRATORS[method])


def _linear_run(equations, a, y0, grid, bound, advanced=None):
    """Exact response of the linearized equations: y(ψ) = exp(Aψ) y₀ on the grid, A the
    first-order state matrix."""
    from hingeless.blas_threads import scipy_linalg

    expm = scipy_linalg().expm
    spacing = grid[1] - grid[0]
    propagator = expm(a * spacing)
    times, states = [0.0], [y0.copy()]
    if _tip_deviation(equations, y0) >= bound:
        return times, states, (True, True, _bound_message(0.0, bound)), 0
    try:
        y = y0.copy()
        for k in range(1, grid.size):
            y_next = propagator @ y
            if _tip_deviation(equations, y_next) >= bound:
                start = grid[k - 1]
                def excess(tau, y=y):
                    return _tip_deviation(equations, expm(a * tau) @ y) - bound
                tau = brent_root(excess, 0.0, spacing, xtol=1e-12)
                times.append(float(start + tau))
                states.append(expm(a * tau) @ y)
                message = _bound_message(start + tau, bound, equations, states[-1])
                return times, states, (True, True, message), k
            y = y_next
            times.append(float(grid[k]))
            states.append(y.copy())
            if advanced is not None:
                advanced(grid[k])
    except KeyboardInterrupt:
        raise _Interrupted(times, states, len(times) - 1) from None
    text = (f"linearized response (matrix exponential of the state matrix) to "
            f"psi = {grid[-1]:.6g} rad ({grid[-1] / TWO_PI:.4g} rev)")
    return times, states, (True, False, text), grid.size - 1


def simulate(case=None, theta: float = 0.0, disturbance: Mapping[str, float] | None = None,
             *, duration: float = 10.0, samples_per_revolution: int = SAMPLES_PER_REVOLUTION,
             linearized: bool = False, method: str = "Radau", rtol: float = 1e-6,
             atol: float | None = None, amplitude_bound: float = AMPLITUDE_BOUND,
             vacuum: bool = False, progress=None, **settings) -> Response:
    """Time response of a case at a collective pitch, from its equilibrium plus a disturbance.

    The equilibrium is solved by continuation from θ = 0 (as :func:`hingeless.analyses.equilibrium`);
    the motion integrates the full nonlinear residual (see the module notes).

    Parameters
    ----------
    case : Case or str, optional
        A case, a built-in name or a case file; default ``"seed-eq15"``.
    theta : float
        Collective pitch [rad].
    disturbance : mapping of str to float, optional
        Name → value, e.g. ``{"tip_lag": 0.001}``; see :func:`disturbance_state`.
    duration : float
        [revolutions].
    samples_per_revolution, linearized, method, rtol, atol, amplitude_bound
        As in :func:`simulate_equations`.
    vacuum : bool
        No aerodynamic loads (Lock number 0).
    progress : callable, optional
        ``progress(done, total)`` in revolutions, as in :func:`simulate_equations`.
    **settings
        Any Blade or Options field, e.g. ``coupling=0.0``, ``aero="quasi-steady"``,
        ``inflow_dynamics="dynamic"`` (the inflow a state of the motion).

    Returns
    -------
    Response

    Raises
    ------
    SimulationInterrupted
        On KeyboardInterrupt during the integration (a KeyboardInterrupt carrying the
        partial :class:`Response`).

    Examples
    --------
    >>> r = simulate("seed-eq15", 0.2, {"tip_lag": 1e-3}, duration=2, modes=2)
    >>> r.success, r.time.size
    (True, 73)
    """
    from .analysis import build_equations, equilibria, resolve_case

    theta = check_theta(theta)
    disturbance = check_disturbance(disturbance)
    resolved = resolve_case(case, vacuum=vacuum, **settings)
    equations = build_equations(resolved)
    state = equilibria(equations, [theta])[0]
    return simulate_equations(
        equations, state, disturbance, duration=duration,
        samples_per_revolution=samples_per_revolution, linearized=linearized, method=method,
        rtol=rtol, atol=atol, amplitude_bound=amplitude_bound, case=resolved,
        progress=progress,
    )
