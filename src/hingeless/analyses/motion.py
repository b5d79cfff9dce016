"""The equations of motion of the time response: the first-order system of the deviation
from an equilibrium (:class:`_Motion`; with the quasi-static inflow balanced at each
evaluation, :class:`_InflowMotion`), and the Jacobi integral of the free motion in vacuo
(:func:`jacobi_integral`, a check of the integrators).

The runs and the user functions are :mod:`hingeless.analyses.response`'s.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.equations import COMPLEX_STEP, BladeEquations
from ..model.inflow import momentum_thrust
from .equilibrium import Equilibrium
from . import state_space
from .state_space import InflowCoupling, eliminate_inflow_rate, quasi_static_matrices, state_matrix

__all__ = ["MAX_INFLOW_ITERATIONS", "jacobi_integral"]

MAX_INFLOW_ITERATIONS = 50
"""Most chord-Newton iterations of the quasi-static inflow balance per evaluation [-]."""



# --------------------------------------------------------------------------- the system


class _Motion:
    """First-order equations of motion for the deviation from an equilibrium."""

    def __init__(self, equations: BladeEquations, equilibrium: Equilibrium):
        self.equations = equations
        self.n = n = equations.size
        self.theta = equilibrium.theta
        self.inflow = equilibrium.inflow
        self.base = np.concatenate([np.asarray(equilibrium.coordinates, dtype=float),
                                    np.zeros(n)])
        # R is linear in q̈ with a coefficient that depends on the state only through the
        # unsteady (Greenberg) aerodynamic terms; otherwise M is constant and one residual
        # row per evaluation suffices.
        self.constant_mass = not (equations.has_aero and equations.aero.apparent_mass)
        self.mass = equations.mass_and_force(self.base[:n], self.base[n:], theta=self.theta,
                                             inflow=self.inflow)[0]
        self.evaluations = 0

    def mass_and_force(self, q, qd):
        """M(q, q̇) and R(q, q̇, 0)."""
        if self.constant_mass:
            return self.mass, self.equations.residual(q, qd, theta=self.theta,
                                                      inflow=self.inflow)
        return self.equations.mass_and_force(q, qd, theta=self.theta, inflow=self.inflow)

    def rhs(self, t, y):
        self.evaluations += 1
        n = self.n
        x = self.base + y
        q, qd = x[:n], x[n:]
        mass, force = self.mass_and_force(q, qd)
        acceleration = -np.linalg.solve(mass, force)
        if not np.all(np.isfinite(acceleration)):
            raise FloatingPointError("non-finite acceleration")
        return np.concatenate([qd, acceleration])

    def _linear_parts(self, y):
        """M(q, q̇), ∂R/∂q̇ and ∂R/∂q at the state's own q̈ = −M⁻¹R(q, q̇, 0): complex-step
        derivatives of the residual at fixed q̈, exact to rounding."""
        n = self.n
        x = self.base + y
        q, qd = x[:n], x[n:]
        mass, force = self.mass_and_force(q, qd)
        acceleration = -np.linalg.solve(mass, force)
        h = COMPLEX_STEP
        step = np.eye(n) * (1j * h)
        qs = np.vstack([q + step, np.broadcast_to(q + 0j, (n, n))])
        qds = np.vstack([np.broadcast_to(qd + 0j, (n, n)), qd + step])
        rows = self.equations.residual(qs, qds, acceleration, theta=self.theta,
                                       inflow=self.inflow).imag / h
        return mass, rows[n:].T, rows[:n].T

    def jacobian(self, t, y):
        """Exact Jacobian of :meth:`rhs`: complex-step derivatives at fixed q̈."""
        return state_matrix(*self._linear_parts(y))

    # The implicit form F(y, ẏ) = (q̇ − v, R(q, v, v̇)) of hingeless.analyses.integrator.
    def residual(self, y, ydot):
        """F(y, ẏ) of rows of deviations y and rates ẏ (k, 2n): one batched residual."""
        self.evaluations += 1
        n = self.n
        x = self.base + y
        out = np.empty(np.shape(y))
        out[:, :n] = ydot[:, :n] - x[:, n:]
        out[:, n:] = self.equations.residual(x[:, :n], x[:, n:], ydot[:, n:],
                                             theta=self.theta, inflow=self.inflow)
        return out

    def matrices(self, y):
        """E = ∂F/∂ẏ = diag(I, M) and ∂F/∂y = [[0, −I], [∂R/∂q, ∂R/∂q̇]] at a state."""
        mass, damping, stiffness = self._linear_parts(y)
        n = self.n
        e = np.eye(2 * n)
        e[n:, n:] = mass
        j = np.zeros((2 * n, 2 * n))
        j[:n, n:] = -np.eye(n)
        j[n:, :n] = stiffness
        j[n:, n:] = damping
        return e, j

    def rate(self, y):
        """ẏ at a state (the explicit right-hand side)."""
        return self.rhs(0.0, y)

    def implicit_start(self, y0):
        """The integrator's start: y₀ itself."""
        return np.asarray(y0, dtype=float)


class _InflowMotion:
    """First-order equations of motion with the inflow responding (docs/theory.md §8.4).

    The balance of the uniform inflow is

    .. math:: m_a\\dot\\lambda = g(q, \\dot q, \\lambda), \\qquad
              g = [C_T(q, \\dot q, \\ddot q, \\lambda) - C_{T0}] - [2\\lambda|\\lambda|
              - 2\\lambda_0|\\lambda_0|],

    with q̈ = −M⁻¹R(q, q̇, 0; λ) and C_T the strip-theory thrust of the same residual pass.
    Measured from the equilibrium (C_T0 = C_T(q₀, 0, 0, λ₀)), g vanishes there whatever the
    equilibrium's inflow model (its closed-form blade-element thrust is not the deformed
    blade's strip thrust), and its linearization is the Pitt–Peters perturbation of the
    eigen-analysis exactly. ``"dynamic"``: the state is y = (Δq, Δq̇, Δλ), m_a the
    Pitt–Peters apparent mass (:data:`hingeless.analyses.state_space.INFLOW_APPARENT_MASS`,
    read here). ``"quasi-static"``: m_a = 0, g = 0 solved for λ at each evaluation by chord
    Newton (the slope ∂g/∂λ of the last Jacobian, updated by secants) from the first-order
    predictor λ_J + ℓ·(y − y_J) of the last Jacobian, to 10⁻³ of the integrator's atol
    (g is nearly affine in λ: 2–3 residual passes per evaluation); the state stays
    y = (Δq, Δq̇).
    """

    def __init__(self, equations: BladeEquations, equilibrium: Equilibrium):
        self.equations = equations
        self.n = n = equations.size
        self.dynamic = equations.options.inflow_dynamics == "dynamic"
        self.theta = equilibrium.theta
        self.inflow = float(equilibrium.inflow)
        q0 = np.asarray(equilibrium.coordinates, dtype=float)
        self.base = np.concatenate([q0, np.zeros(n)] + ([[self.inflow]] if self.dynamic
                                                        else []))
        self.implicit_base = np.concatenate([q0, np.zeros(n), [self.inflow]])
        self.constant_mass = not (equations.has_aero and equations.aero.apparent_mass)
        self.mass = equations.mass_and_force(q0, np.zeros(n), theta=self.theta,
                                             inflow=self.inflow)[0]
        self.apparent_mass = float(state_space.INFLOW_APPARENT_MASS)
        self.reference_thrust = float(equations.residual_and_thrust(
            q0, np.zeros(n), theta=self.theta, inflow=self.inflow)[1])
        self.reference_momentum = float(momentum_thrust(self.inflow))
        self.evaluations = 0
        self.last_inflow = self.inflow
        self.inflow_tolerance = 1e-15
        """Quasi-static: accept λ when the chord correction |g/(∂g/∂λ)| is at most this [ΩR]
        (:func:`simulate_equations` sets 10⁻³ atol)."""
        if not self.dynamic:  # the chord slope and the predictor at the equilibrium
            self.slope = self._linear_pieces(q0, np.zeros(n), self.inflow)[2]
            self.jacobian(0.0, np.zeros(2 * n))

    # -------------------------------------------------------------- one evaluation
    def accelerations(self, q, qd, inflow):
        """q̈, the balance g, M, ∂C_T/∂q̈ and the inflow rate's pieces at a state.

        q̈ = −M⁻¹R(q, q̇, 0; λ); under dynamic inflow with Greenberg's apparent mass R and
        C_T also hold λ̇ (linearly, r_λ̇ λ̇ and T_λ̇ λ̇), and q̈, λ̇ solve
        [[M, r_λ̇], [−T_q̈, m_a − T_λ̇]] (q̈, λ̇) = (−R₀, g₀), R₀ and g₀ at q̈ = λ̇ = 0:
        then g = m_a λ̇. The last item is None or (r_λ̇, T_λ̇, λ̇)."""
        self.evaluations += 1
        equations = self.equations
        rated = None
        if self.constant_mass:  # no apparent mass: C_T does not depend on q̈
            mass = self.mass
            force, thrust = equations.residual_and_thrust(q, qd, theta=self.theta,
                                                          inflow=inflow)
            thrust_acceleration = None
        elif self.dynamic:
            mass, force, thrust, thrust_acceleration, rate_column, rate_thrust = \
                equations.mass_force_and_thrust(q, qd, theta=self.theta, inflow=inflow,
                                                with_inflow_rate=True)
        else:
            mass, force, thrust, thrust_acceleration = equations.mass_force_and_thrust(
                q, qd, theta=self.theta, inflow=inflow)
        acceleration = -np.linalg.solve(mass, force)
        if thrust_acceleration is not None:
            thrust = thrust + thrust_acceleration @ acceleration
        if not (np.all(np.isfinite(acceleration)) and math.isfinite(thrust)):
            raise FloatingPointError("non-finite acceleration or thrust")
        balance = (float(thrust) - self.reference_thrust) - (
            float(momentum_thrust(inflow)) - self.reference_momentum)
        if not self.constant_mass and self.dynamic:
            acceleration, inflow_rate = eliminate_inflow_rate(
                mass, acceleration[:, None], np.array([balance]), rate_column,
                thrust_acceleration, self.apparent_mass, rate_thrust)
            acceleration, inflow_rate = acceleration[:, 0], inflow_rate[0]
            balance = self.apparent_mass * inflow_rate
            rated = (rate_column, rate_thrust, inflow_rate)
        return acceleration, balance, mass, thrust_acceleration, rated

    def solve_inflow(self, q, qd, guess=None):
        """λ with g(q, q̇, λ) = 0 (quasi-static) and q̈ there: chord Newton from ``guess``
        (default the last λ)."""
        inflow = self.last_inflow if guess is None else guess
        previous = None
        for _ in range(MAX_INFLOW_ITERATIONS):
            acceleration, balance = self.accelerations(q, qd, inflow)[:2]
            if previous is not None and inflow != previous[0] and balance != previous[1]:
                # The secant slope of this state (g is nearly affine in λ), kept for the next.
                secant = (balance - previous[1]) / (inflow - previous[0])
                if secant < 0.0 and abs(secant - self.slope) < 0.5 * abs(self.slope):
                    self.slope = secant
            correction = balance / self.slope
            if abs(correction) <= self.inflow_tolerance:
                self.last_inflow = inflow
                return inflow, acceleration
            previous = (inflow, balance)
            inflow = inflow - correction
        raise FloatingPointError(f"the quasi-static inflow balance did not converge in "
                                 f"{MAX_INFLOW_ITERATIONS} iterations")

    def _split(self, y):
        x = self.base + y
        n = self.n
        return x[:n], x[n:2 * n], (float(x[2 * n]) if self.dynamic else None)

    def rhs(self, t, y):
        q, qd, inflow = self._split(y)
        if self.dynamic:
            acceleration, balance = self.accelerations(q, qd, inflow)[:2]
            return np.concatenate([qd, acceleration, [balance / self.apparent_mass]])
        # First-order predictor from the last Jacobian: λ ≈ λ_J + ℓ·(y − y_J).
        guess = self.gradient_inflow + self.inflow_gradient @ (y - self.gradient_state)
        acceleration = self.solve_inflow(q, qd, guess)[1]
        return np.concatenate([qd, acceleration])

    # The implicit form of hingeless.analyses.integrator: F = (q̇ − v, R(q, v, v̇; λ),
    # m_a λ̇ − g(q, v, v̇, λ)) in y = (Δq, Δq̇, Δλ); quasi-static (m_a = 0): the same with λ
    # a state of the integrator too (an index-1 DAE), which _nonlinear_run drops from the
    # samples.
    def residual(self, y, ydot):
        """F(y, ẏ) of rows of deviations y and rates ẏ (k, 2n + 1): one batched residual
        and thrust pass."""
        self.evaluations += 1
        n = self.n
        x = self.implicit_base + y
        q, qd, inflow = x[:, :n], x[:, n:2 * n], x[:, 2 * n]
        rows, thrust = self.equations.residual_and_thrust(
            q, qd, ydot[:, n:2 * n], theta=self.theta, inflow=inflow,
            inflow_rate=ydot[:, 2 * n] if self.dynamic else None)
        balance = (thrust - self.reference_thrust) - (
            momentum_thrust(inflow) - self.reference_momentum)
        out = np.empty(np.shape(y))
        out[:, :n] = ydot[:, :n] - qd
        out[:, n:2 * n] = rows
        out[:, 2 * n] = (self.apparent_mass * ydot[:, 2 * n] if self.dynamic else 0.0) \
            - balance
        return out

    def matrices(self, y):
        """E = ∂F/∂ẏ and ∂F/∂y at a state (the pieces of the dynamic state matrix)."""
        x = self.implicit_base + y
        n = self.n
        q, qd, inflow = x[:n], x[n:2 * n], float(x[2 * n])
        (mass, damping, stiffness), coupling, _ = self._linear_pieces(q, qd, inflow)
        e = np.eye(2 * n + 1)
        e[n:2 * n, n:2 * n] = mass
        e[2 * n, n:2 * n] = -coupling.accelerations
        e[2 * n, 2 * n] = self.apparent_mass if self.dynamic else 0.0
        if coupling.rate_column is not None:  # the inflow rate in the apparent mass
            e[n:2 * n, 2 * n] = coupling.rate_column
            e[2 * n, 2 * n] -= coupling.rate_thrust
        j = np.zeros((2 * n + 1, 2 * n + 1))
        j[:n, n:2 * n] = -np.eye(n)
        j[n:2 * n, :n] = stiffness
        j[n:2 * n, n:2 * n] = damping
        j[n:2 * n, 2 * n] = coupling.column
        j[2 * n, :n] = -coupling.coordinates
        j[2 * n, n:2 * n] = -coupling.rates
        j[2 * n, 2 * n] = coupling.stiffness
        return e, j

    def rate(self, y):
        """ẏ at a state (the explicit right-hand side; quasi-static: with λ̇ = ℓ·ẏ, the
        implicit-function derivative of λ(q, q̇), and λ solved, whatever y's λ)."""
        if self.dynamic:
            return self.rhs(0.0, y)
        y = np.asarray(y)[:2 * self.n]
        self.jacobian(0.0, y)  # ℓ at this state
        rate = self.rhs(0.0, y)
        return np.append(rate, self.inflow_gradient @ rate)

    def implicit_start(self, y0):
        """The integrator's start: y₀, and quasi-static its λ − λ₀ from the balance."""
        if self.dynamic:
            return np.asarray(y0, dtype=float)
        q, qd, _ = self._split(np.asarray(y0, dtype=float))
        return np.append(y0, self.solve_inflow(q, qd)[0] - self.inflow)

    def inflow_at(self, y):
        """λ of state(s) y [ΩR]: the state itself (dynamic) or the balance solved."""
        y = np.atleast_2d(y)
        if self.dynamic:
            return self.inflow + y[:, 2 * self.n]
        out = np.empty(y.shape[0])
        for i, row in enumerate(y):
            q, qd, _ = self._split(row)
            out[i] = self.solve_inflow(q, qd)[0]
        return out

    # -------------------------------------------------------------- Jacobian
    def _linear_pieces(self, q, qd, inflow):
        """(M, C, K) at fixed q̈ and the :class:`InflowCoupling` of the state; ∂g/∂λ.

        Complex-step derivatives of R and C_T in q, q̇ and λ at the current q̈, one batch."""
        n = self.n
        acceleration, _, mass, thrust_acceleration, rated = self.accelerations(q, qd, inflow)
        h = COMPLEX_STEP
        step = np.eye(n) * (1j * h)
        qs = np.vstack([q + step, np.broadcast_to(q + 0j, (n + 1, n))])
        qds = np.vstack([np.broadcast_to(qd + 0j, (n, n)), qd + step,
                         np.broadcast_to(qd + 0j, (1, n))])
        lams = np.full(2 * n + 1, inflow, dtype=complex)
        lams[2 * n] += 1j * h
        rows, thrust = self.equations.residual_and_thrust(
            qs, qds, acceleration, theta=self.theta, inflow=lams,
            inflow_rate=None if rated is None else np.full(2 * n + 1, rated[2]))
        rows, thrust = rows.imag / h, np.asarray(thrust).imag / h
        zero = np.zeros(n)
        coupling = InflowCoupling(
            column=rows[2 * n], coordinates=thrust[:n], rates=thrust[n:2 * n],
            accelerations=zero if thrust_acceleration is None else thrust_acceleration,
            stiffness=float(4.0 * abs(inflow) - thrust[2 * n]),
            apparent_mass=self.apparent_mass,
            rate_column=None if rated is None else rated[0],
            rate_thrust=0.0 if rated is None else rated[1])
        matrices = (mass, rows[n:2 * n].T, rows[:n].T)
        # ∂g/∂λ at fixed (q, q̇), through q̈(λ) too.
        slope = -coupling.stiffness - coupling.accelerations @ np.linalg.solve(
            mass, coupling.column)
        return matrices, coupling, slope

    def jacobian(self, t, y):
        """Exact Jacobian of :meth:`rhs` (complex-step derivatives at fixed q̈): the state
        matrix of the (2n + 1)-state system (dynamic) or of the quasi-static rank-one
        matrices (the implicit-function derivative of λ(q, q̇))."""
        q, qd, inflow = self._split(y)
        if not self.dynamic:
            inflow = self.solve_inflow(q, qd)[0]
        matrices, coupling, slope = self._linear_pieces(q, qd, inflow)
        if self.dynamic:
            return state_matrix(*matrices, coupling)
        self.slope = slope
        a = state_matrix(*quasi_static_matrices(*matrices, coupling))
        n = self.n
        self.inflow_gradient = (np.concatenate([coupling.coordinates, coupling.rates])
                                + coupling.accelerations @ a[n:]) / coupling.stiffness
        self.gradient_state, self.gradient_inflow = np.array(y, dtype=float), inflow
        return a


# --------------------------------------------------------------------------- energy


def jacobi_integral(equations: BladeEquations, equilibrium: Equilibrium, coordinates,
                    velocities, *, nodes: int = 8) -> np.ndarray:
    """Jacobi integral (energy in the rotating frame) of states, relative to the equilibrium.

    .. math:: H = \\tfrac12\\dot q^T M\\dot q + V(q),\\qquad
              V(q) = \\int_0^1 R\\big(q_0 + s(q-q_0), 0, 0\\big)\\cdot(q - q_0)\\,ds,

    with q₀ the equilibrium and R the static residual. In vacuo the static residual is the
    gradient of the strain and centrifugal potential (docs/theory.md, §3), so V is that
    potential (path-independent) and, the Coriolis terms being gyroscopic, H is constant
    along a motion. With aerodynamics the loads are not conservative and H is only a
    measure of the disturbance's size. The path integral is computed by Gauss-Legendre
    quadrature in s with ``nodes`` points.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
    coordinates, velocities : array_like, shape (k, n) or (n,)
        States q, dq/dψ [-].
    nodes : int
        Gauss nodes of the path integral [-].

    Returns
    -------
    ndarray, shape (k,) or ()
        H [mΩ²R² units of the residual times the coordinates].
    """
    q = np.atleast_2d(np.asarray(coordinates, dtype=float))
    qd = np.atleast_2d(np.asarray(velocities, dtype=float))
    q0 = np.asarray(equilibrium.coordinates, dtype=float)
    delta = q - q0
    s, weights = np.polynomial.legendre.leggauss(nodes)
    s, weights = 0.5 * (s + 1.0), 0.5 * weights
    k, n = delta.shape
    points = (q0[None, None, :] + s[None, :, None] * delta[:, None, :]).reshape(-1, n)
    forces = equations.residual(points, theta=equilibrium.theta,
                                inflow=equilibrium.inflow).reshape(k, nodes, n)
    potential = np.einsum("kmn,kn,m->k", forces, delta, weights)
    motion = _Motion(equations, equilibrium)
    kinetic = np.empty(k)
    for i in range(k):
        mass = motion.mass if motion.constant_mass else equations.mass_and_force(
            q[i], qd[i], theta=equilibrium.theta, inflow=equilibrium.inflow)[0]
        kinetic[i] = 0.5 * qd[i] @ mass @ qd[i]
    out = kinetic + potential
    return out[0] if np.ndim(coordinates) == 1 else out
