"""Radau IIA (order 5) for implicit equations of motion F(y, ẏ) = 0, linear in ẏ.

The time response (:mod:`hingeless.analyses.response`) integrates the blade's residual
R(q, q̇, q̈) = 0 in the first-order state y = (q, v):

.. math:: F(y, \\dot y) = \\big(\\dot q - v,\\; R(q, v, \\dot v)\\big) = E(y)\\,\\dot y - f(y) = 0 ,

with E = diag(I, M(q, v)). Written this way the collocation equations need only plain
residual passes (the three stages in one batch) and never M⁻¹: an explicit right-hand side
ẏ = E⁻¹f would cost a jet pass for M(q, q̇) and a solve at every evaluation, which made
``scipy.integrate.Radau`` spend 8 of 10 ms per step there.

The method is the three-stage Radau IIA collocation (Hairer & Wanner, *Solving Ordinary
Differential Equations II*, §IV.8) with the mass-matrix form of its simplified Newton
iteration, its embedded error estimate and its step-size rule; the stage values, the step
control and the dense output follow the algorithm of ``scipy.integrate.Radau`` (same
tolerances, same Newton tolerance, same safety factors, a step of one Newton iteration
counted as one of two), with E entering where the identity stands for an explicit
system, and one departure, the stopping rule of Newton's iteration (below), which saves a
residual pass in most steps:

* the stages Y_i = y₀ + Z_i at ψ₀ + c_i h satisfy F(Y_i, (A⁻¹Z)_i / h) = 0, A the Radau
  IIA matrix;
* simplified Newton: transformed by the eigenvectors of A⁻¹, one real and one complex
  system, with the matrices (μ/h)E + ∂F/∂y, factorized once and reused while the iteration
  converges (a new Jacobian only when it converges slowly or not at all, a new
  factorization when the step changes);
* Newton stops when the predicted distance to the solution, θ/(1 − θ) times the last
  correction's scaled norm, is below the Newton tolerance κ, θ the contraction rate (the
  ratio of successive corrections). scipy measures θ within the step, so that every step
  takes at least two iterations (two batched passes). Here a step may stop after one: when
  the factorization is that of this very step size (not the shortened last step, say),
  θ was measured with the same Jacobian within the last :data:`UNMEASURED_STEPS` steps (the
  first ratio of an earlier step, the one that bounds what a first correction leaves), and
  θ/(1 − θ) · max(1, h/h_θ) · ‖ΔW₁‖ < κ, h_θ the step θ was measured at (the rate grows
  with h). This is RADAU5's use of the last step's rate (Hairer & Wanner; its FACCON),
  with the first rate and the step ratio in place of its inflation of FACCON. What such a
  step left is checked at the next step's first pass, whose row F(y₀, ẏ₀) is the
  residual of the third stage at the accepted iterate: the correction it calls for over
  ‖ΔW₁‖ is a rate the estimate is raised to (a state moving away from the Jacobian's makes
  θ grow from step to step). Measured on the blade (docs/response.md): the correction a
  second iteration would have made is below κ in the median and at most 10 κ, 1 % of the
  local error tolerance; the steps and the errors against a 10⁴ times tighter run are
  those of the two-iteration rule;
* the error estimate (μ_real/h E + ∂F/∂y)⁻¹ (f(y₀) + E(y₀) e·Z/h): F being linear in ẏ,
  f(y₀) + E(y₀)e·Z/h = −F(y₀, ẏ₀) + E(y₀)(e·Z/h + ẏ₀), the first term exact from one
  more row of the step's first Newton pass (ẏ₀ the slope of the last step's polynomial),
  the second, O(h³), with the E of the Newton matrices — so a step costs one batched pass
  per Newton iteration (one to two) and nothing more (a rejected step's second estimate,
  scipy's f(y₀ + error) + E(y₀)e·Z/h, one more with F(y₀, 0));
* dense output: the collocation polynomial through (0, y₀), (c_i h, Y_i).

The system object supplies ``residual(y, ydot)`` (batched, rows of states and rates),
``matrices(y)`` (E and ∂F/∂y at a state, exact) and ``rate(y)`` (ẏ, for the first step
only). The solver offers the part of scipy's ``OdeSolver`` interface the time response uses
(``step``, ``status``, ``t``, ``t_old``, ``y``, ``dense_output``).
"""

from __future__ import annotations

import math

import numpy as np

from ..blas_threads import scipy_linalg

__all__ = ["ImplicitRadau"]

_S6 = math.sqrt(6.0)
NODES = np.array([(4.0 - _S6) / 10.0, (4.0 + _S6) / 10.0, 1.0])
"""Collocation nodes c_i of Radau IIA, order 5 [-]."""

BUTCHER = np.array([
    [(88.0 - 7.0 * _S6) / 360.0, (296.0 - 169.0 * _S6) / 1800.0, (-2.0 + 3.0 * _S6) / 225.0],
    [(296.0 + 169.0 * _S6) / 1800.0, (88.0 + 7.0 * _S6) / 360.0, (-2.0 - 3.0 * _S6) / 225.0],
    [(16.0 - _S6) / 36.0, (16.0 + _S6) / 36.0, 1.0 / 9.0],
])
"""The Radau IIA matrix A [-]."""

STAGE_RATES = np.linalg.inv(BUTCHER)
"""A⁻¹: the stage rates are (A⁻¹Z)/h."""


def _transformation():
    """T with A⁻¹T = T [[μ, 0, 0], [0, α, β], [0, −β, α]], T⁻¹, μ and α − iβ."""
    values, vectors = np.linalg.eig(STAGE_RATES)
    real = int(np.argmin(np.abs(values.imag)))
    pair = int(np.argmax(values.imag))
    u = vectors[:, pair]
    t = np.column_stack([vectors[:, real].real, u.real, u.imag])
    return t, np.linalg.inv(t), float(values[real].real), complex(values[pair].conjugate())


TRANSFORM, TRANSFORM_INVERSE, MU_REAL, MU_COMPLEX = _transformation()

ERROR_WEIGHTS = np.array([-13.0 - 7.0 * _S6, -13.0 + 7.0 * _S6, -1.0]) / 3.0
"""Weights e of the embedded error estimate, divided by the real eigenvalue's γ₀ (scaled
as in Hairer & Wanner's RADAU5 and scipy) [-]."""

DENSE = np.linalg.inv(NODES[:, None] ** np.arange(1, 4)[None, :])
"""Z_i = Σ_k b_k c_iᵏ (k = 1..3) solved for the coefficients b of the collocation polynomial."""

NEWTON_MAXITER = 6
UNMEASURED_STEPS = 10
"""Most consecutive steps accepted after one Newton iteration on a contraction rate
measured earlier; the next one measures it again [-]."""
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
EPS = np.finfo(float).eps


def _norm(x):
    """RMS norm: ‖x‖₂/√size, ‖x‖₂ = √(x·x) as ``numpy.linalg.norm`` forms it."""
    flat = x.ravel()
    return math.sqrt(float(flat @ flat)) / math.sqrt(x.size)


def _factorization(matrix):
    """LAPACK's getrf of ``matrix`` (``scipy.linalg.lu_factor``), real or complex, with the
    getrs that solves with it: (LU, pivots, getrs). scipy.linalg is imported at the first
    factorization (:func:`hingeless.blas_threads.scipy_linalg`), not with the module: it is
    about 0.15 s of ``import hingeless``, and only a time response needs it (issue 22,
    start-up)."""
    linalg = scipy_linalg()
    lu, pivots = linalg.lu_factor(matrix, check_finite=False)
    return lu, pivots, (linalg.lapack.zgetrs if lu.dtype.kind == "c" else linalg.lapack.dgetrs)


def _solve(factorization, rhs):
    """x with (LU) x = rhs for a :func:`_factorization`: LAPACK's getrs, real or complex, as
    ``scipy.linalg.lu_solve`` calls it (without the wrapper's checks, which cost six times
    the solve at N = 36). getrs reports only an illegal argument (info < 0), which a
    factorization of getrf and a right-hand side of its size cannot be."""
    lu, pivots, getrs = factorization
    return getrs(lu, pivots, rhs)[0]


def _finite(x):
    """True when every element of x is finite (the sum first: one pass when it is)."""
    return math.isfinite(float(x.sum())) or bool(np.isfinite(x).all())


class _Dense:
    """The collocation polynomial of one step: y(t) for t in [t_old, t]."""

    def __init__(self, t_old, h, y_old, coefficients):
        self.t_old, self.h, self.y_old, self.coefficients = t_old, h, y_old, coefficients

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        x = (t - self.t_old) / self.h
        powers = np.atleast_1d(x)[None, :] ** np.arange(1, 4)[:, None]  # (3, k)
        out = self.y_old[:, None] + self.coefficients.T @ powers
        return out[:, 0] if t.ndim == 0 else out


class ImplicitRadau:
    """Radau IIA, order 5, for F(y, ẏ) = 0 linear in ẏ (see the module notes).

    Parameters
    ----------
    system : object
        ``residual(y, ydot)`` of rows (k, N) → (k, N); ``matrices(y)`` → (E, ∂F/∂y), each
        (N, N); ``rate(y)`` → ẏ (N,).
    t0, y0 : float, ndarray (N,)
        Start.
    t_bound : float
        End of the integration (> t0).
    rtol, atol : float
        Tolerances, as in scipy (the local error scaled by atol + rtol|y|).

    Attributes
    ----------
    status : str
        ``"running"``, ``"finished"`` or ``"failed"``.
    t, t_old, y : float, float, ndarray
        Current time, the previous one and the state.
    residual_passes, jacobians, factorizations : int
        Batched residual evaluations, Jacobians and pairs of LU factorizations so far [-].
    single_iteration_steps : int
        The accepted steps so far that took one Newton iteration (see the module notes) [-].
    """

    TOO_SMALL_STEP = "Required step size is less than spacing between numbers."

    def __init__(self, system, t0, y0, t_bound, *, rtol, atol):
        self.system = system
        self.t = float(t0)
        self.t_old = None
        self.y = np.array(y0, dtype=float)
        self.t_bound = float(t_bound)
        self.rtol, self.atol = float(rtol), float(atol)
        self.n = self.y.size
        self.status = "running" if self.t < self.t_bound else "finished"
        self.newton_tol = max(10.0 * EPS / self.rtol, min(0.03, self.rtol ** 0.5))
        self.residual_passes = 0
        self.jacobians = 0
        self.factorizations = 0
        self.single_iteration_steps = 0
        self.matrices = self._matrices(self.y)
        self.current_jac = True
        self.lu_real = self.lu_complex = None
        self.lu_h = None  # the step the LU factors are for
        self.unmeasured = 0  # steps of one Newton iteration since the rate was measured
        self.left = None  # F(y₀, ẏ₀) at the current state, from the step's first Newton pass
        self.at_rest = None  # F(y₀, 0), formed only for a rejected step's second estimate
        self.first_correction = 0.0  # scaled norm of the first Newton correction
        self.h_abs = self._initial_step()
        self.h_abs_old = None
        self.error_norm_old = None
        self.sol = None

    # ------------------------------------------------------------------ pieces
    def _residual(self, y, ydot):
        self.residual_passes += 1
        return self.system.residual(y, ydot)

    def _matrices(self, y):
        self.jacobians += 1
        # θ/(1 − θ), θ the first Newton rate measured with these matrices, and its step
        self.contraction, self.contraction_h = math.inf, math.inf
        return self.system.matrices(y)

    def _factorize(self, h):
        mass, jac = self.matrices
        self.factorizations += 1
        self.lu_h = h
        return (_factorization(MU_REAL / h * mass + jac),
                _factorization(MU_COMPLEX / h * mass + jac))

    def _initial_step(self):
        """Hairer, Nørsett & Wanner's starting step for an error estimator of order 3."""
        span = self.t_bound - self.t
        y0 = self.y
        f0 = self.ydot = self.system.rate(y0)
        scale = self.atol + np.abs(y0) * self.rtol
        d0, d1 = _norm(y0 / scale), _norm(f0 / scale)
        h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
        h0 = min(h0, span)
        f1 = self.system.rate(y0 + h0 * f0)
        d2 = _norm((f1 - f0) / scale) / h0
        if d1 <= 1e-15 and d2 <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** (1.0 / 4.0)
        return min(100.0 * h0, h1, span)

    def _collocation(self, h, z0, scale):
        """Simplified Newton on the stage equations from the guess z0 (3, N)."""
        y, t_inv = self.y, TRANSFORM_INVERSE
        w = t_inv @ z0
        z = z0
        dw = np.empty_like(w)
        previous = None
        rate = first = None
        converged = False
        k = 0
        for k in range(NEWTON_MAXITER):
            points, rates = y + z, (STAGE_RATES @ z) / h
            if self.left is None:  # F(y₀, ẏ₀) for the error estimate
                g = self._residual(np.concatenate([points, y[None]]),
                                   np.concatenate([rates, self.ydot[None]]))
                self.left = g[3]
                if self.unmeasured:  # the last step stopped after one iteration
                    self._check_last_step(self.left, scale)
                g = g[:3]
            else:
                g = self._residual(points, rates)
            if not _finite(g):
                break
            g = t_inv @ g
            dw[0] = -_solve(self.lu_real, g[0])
            dc = -_solve(self.lu_complex, g[1] + 1j * g[2])
            dw[1], dw[2] = dc.real, dc.imag
            dw_norm = _norm(dw / scale)
            if k == 0:
                self.first_correction = dw_norm
            if previous is not None:
                rate = dw_norm / previous
                if first is None:
                    first = rate
            if rate is not None and (rate >= 1.0 or rate ** (NEWTON_MAXITER - k)
                                     / (1.0 - rate) * dw_norm > self.newton_tol):
                break
            w = w + dw
            z = TRANSFORM @ w
            if dw_norm == 0.0 or (rate is not None
                                  and rate / (1.0 - rate) * dw_norm < self.newton_tol) \
                    or (rate is None and abs(h - self.lu_h) <= 1e-6 * h
                        and self.unmeasured < UNMEASURED_STEPS
                        and self.contraction * max(1.0, h / self.contraction_h) * dw_norm
                        < self.newton_tol):
                converged = True
                break
            previous = dw_norm
        return converged, k + 1, z, rate, first

    def _check_last_step(self, residual, scale):
        """Raise the contraction estimate to what the last step, stopped after one Newton
        iteration, left: F(y₀, ẏ₀) of this step's first pass is the residual of its third
        stage at the accepted iterate, and the correction it alone calls for, over the
        step's first correction, is a rate that the one-iteration rule must not undercut."""
        weights = TRANSFORM_INVERSE[:, 2]
        left = np.empty((3, self.n))
        left[0] = _solve(self.lu_real, weights[0] * residual)
        rest = _solve(self.lu_complex, (weights[1] + 1j * weights[2]) * residual)
        left[1], left[2] = rest.real, rest.imag
        rate = _norm(left / scale) / self.first_correction if self.first_correction else 1.0
        step = self.t - self.t_old
        current = self.contraction * max(1.0, step / self.contraction_h)
        self.contraction = max(current, rate / (1.0 - rate) if rate < 1.0 else math.inf)
        self.contraction_h = step

    @staticmethod
    def _factor(h_abs, h_abs_old, error_norm, error_norm_old):
        if error_norm_old is None or h_abs_old is None or error_norm == 0.0:
            multiplier = 1.0
        else:
            multiplier = h_abs / h_abs_old * (error_norm_old / error_norm) ** 0.25
        if error_norm == 0.0:  # an exact step (a Python float cannot be raised to −¼ there)
            return math.inf
        return min(1.0, multiplier) * error_norm ** -0.25

    # ------------------------------------------------------------------ one step
    def step(self):
        """Advance by one accepted step; returns None or a failure message."""
        if self.status != "running":
            raise RuntimeError("attempt to step on a finished or failed solver")
        message = self._step()
        if message is not None:
            self.status = "failed"
        elif self.t >= self.t_bound:
            self.status = "finished"
        return message

    def _step(self):
        t, y = self.t, self.y
        min_step = 10.0 * abs(math.nextafter(t, math.inf) - t)
        if self.h_abs < min_step:
            h_abs, h_abs_old, error_norm_old = min_step, None, None
        else:
            h_abs, h_abs_old, error_norm_old = self.h_abs, self.h_abs_old, self.error_norm_old
        rejected = False
        while True:
            if h_abs < min_step:
                return self.TOO_SMALL_STEP
            t_new = min(t + h_abs, self.t_bound)
            h = t_new - t
            h_abs = abs(h)
            z0 = np.zeros((3, self.n)) if self.sol is None else \
                self.sol(t + h * NODES).T - y
            scale = self.atol + np.abs(y) * self.rtol
            while True:
                if self.lu_real is None:
                    self.lu_real, self.lu_complex = self._factorize(h)
                converged, iterations, z, rate, first = self._collocation(h, z0, scale)
                if converged or self.current_jac:
                    break
                self.matrices = self._matrices(y)
                self.current_jac = True
                self.lu_real = self.lu_complex = None
            if not converged:
                h_abs *= 0.5
                self.lu_real = self.lu_complex = None
                continue
            y_new = y + z[-1]
            ze = (z.T @ ERROR_WEIGHTS) / h
            # f(y₀) + E(y₀) ze = −F(y₀, ẏ₀) + E(y₀)(ze + ẏ₀) (F is linear in ẏ): the first
            # term exact, the second O(h³) (e·c = −1, e·c² = e·c³ = 0), with the E of the
            # Newton matrices.
            moved = self.matrices[0] @ (ze + self.ydot)
            error = _solve(self.lu_real, moved - self.left)
            scale = self.atol + np.maximum(np.abs(y), np.abs(y_new)) * self.rtol
            error_norm = _norm(error / scale)
            # scipy's safety factor, a step of one iteration counted as two (the fewest a
            # measured convergence takes): the step sizes stay those of scipy's Radau.
            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER
                                                       + max(iterations, 2))
            if rejected and error_norm > 1.0:  # scipy's f(y₀ + error) + E(y₀) ze
                if self.at_rest is None:
                    again, self.at_rest = self._residual(np.stack([y + error, y]),
                                                         np.zeros((2, self.n)))
                else:
                    again = self._residual((y + error)[None], np.zeros((1, self.n)))[0]
                weighted = moved - (self.left - self.at_rest)  # E(y₀) ze
                error = _solve(self.lu_real, weighted - again)
                error_norm = _norm(error / scale)
            if error_norm > 1.0:
                factor = self._factor(h_abs, h_abs_old, error_norm, error_norm_old)
                h_abs *= max(MIN_FACTOR, safety * factor)
                self.lu_real = self.lu_complex = None
                rejected = True
                continue
            break
        if first is not None:  # converged: every rate, the first too, is below 1
            self.contraction, self.contraction_h, self.unmeasured = first / (1.0 - first), h, 0
        else:  # no rate: converged at the first iteration (one-iteration rule or ΔW = 0)
            self.unmeasured += 1
            self.single_iteration_steps += 1
        recompute = iterations > 2 and rate > 1e-3
        factor = self._factor(h_abs, h_abs_old, error_norm, error_norm_old)
        factor = min(MAX_FACTOR, safety * factor)
        if not recompute and factor < 1.2:
            factor = 1.0
        else:
            self.lu_real = self.lu_complex = None
        if recompute:
            self.matrices = self._matrices(y_new)
            self.current_jac = True
        else:
            self.current_jac = False
        self.h_abs_old = self.h_abs
        self.error_norm_old = error_norm
        self.h_abs = h_abs * factor
        self.t_old, self.t, self.y = t, t_new, y_new
        self.ydot = (STAGE_RATES[2] @ z) / h  # the collocation polynomial's slope at t_new
        self.left = self.at_rest = None
        self.sol = _Dense(t, h, y, DENSE @ z)
        return None

    def dense_output(self):
        """The collocation polynomial of the last step (callable on ψ, scalar or array)."""
        return self.sol
