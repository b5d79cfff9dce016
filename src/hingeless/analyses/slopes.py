"""Exact derivatives of the eigenvalues along the equilibrium path, ds/dθ (docs/theory.md §20).

A root s of the state matrix A(θ) moves along the equilibrium path z(θ) = (q, λ)(θ) at

.. math:: \\frac{ds}{d\\theta} = \\frac{y^H (dA/d\\theta)\\, x}{y^H x}
          = -\\frac{\\tilde\\psi^H B_\\theta(s)\\, \\tilde\\phi}
                   {\\tilde\\psi^H B_s(s)\\, \\tilde\\phi},

x, y its right and left eigenvectors, dA/dθ the total derivative along the path
(∂A/∂θ + ∂A/∂z · dz/dθ). The second form is the same number written on the bordered
matrix B(s) of the linearized equations and the inflow balance, B(s) φ̃ = 0 (φ̃ = (φ, μ): the
mode and its inflow perturbation, ψ̃ the left null vector): B(s) φ̃ is the derivative of
(R, g) along the direction (q, q̇, q̈, λ, λ̇) = (φ, sφ, s²φ, μ, sμ), so B_θ φ̃ is one
directional second derivative of the residual, which a jet pass seeded with that direction
(two real directions per root) on values complex-stepped along the path gives exactly
(:meth:`~hingeless.model.linearization.JetDerivatives.directional_derivatives`). No
derivative of M, C or K as matrices is ever formed.

:func:`eigenvalue_slopes` is the one-point form (the batch of one of
:func:`stacked_slopes`, which the lockstep engine calls for many points at once).
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..model.equations import COMPLEX_STEP, BladeEquations
from .linear import Stability
from .state_space import inflow_coupling, inflow_perturbation

__all__ = ["eigenvalue_slopes", "stacked_slopes", "ROOT_DISTANCE", "CONDITION_LIMIT"]

ROOT_DISTANCE = 1e-8
"""Largest distance of a value from a root of B(s), relative to 1 + |s|, estimated to first
order from its null vectors' residuals, |B φ̃|/|ψ̃ᴴ B_s φ̃| (and the left one's), whose
slope is returned [-]: ~1e-14 at a root the eigen-analysis computed."""

CONDITION_LIMIT = 1e5
"""Largest condition |B_s φ̃|/|ψ̃ᴴ B_s φ̃| (unit null vectors: one over the cosine of ψ̃ and
B_s φ̃) of a root whose slope is returned [-]: 1 to 2.3·10² on the blades of the tests; it
grows as two roots coalesce (a defective root, where ds/dθ is unbounded), ~10⁶ at a
coalescence the eigen-analysis splits by rounding. The slope's relative error is about
ε c², ≲ 10⁻⁶ below the limit."""


def eigenvalue_slopes(equations: BladeEquations, analysis: Stability, roots=None) -> np.ndarray:
    """ds/dθ of the roots of an analysis along its equilibrium path, exact to rounding.

    Parameters
    ----------
    equations : BladeEquations
    analysis : Stability
        A light or full analysis with its eigenvalues and path tangent (every analysis of
        :func:`~hingeless.analyses.linear.analyze`, of a continuation step).
    roots : sequence of int, optional
        Indices into ``analysis.eigenvalues`` (default: all), from -n to n - 1 for n
        eigenvalues (a negative one counts from the end, as in a Python list).

    Returns
    -------
    ndarray of complex, shape (k,)
        dσ/dθ + i dω/dθ of each root [per rev per rad], with the options' inflow
        perturbation (frozen, quasi-static, dynamic); at λ₀ = 0 (the kink of the momentum
        term 4|λ₀|) the derivative from above; NaN for a root whose slope cannot be given
        (as :func:`stacked_slopes`).

    Raises
    ------
    hingeless.errors.ParameterError
        (a ValueError) When the analysis has no path tangent (its static Jacobian is
        singular), or ``roots`` is not a sequence of integers in range.
    """
    values = np.asarray(analysis.eigenvalues)
    index = np.arange(values.size) if roots is None else _root_indices(roots, values.size)
    if analysis.tangent is None:
        raise ParameterError("the analysis has no path tangent (singular static Jacobian): "
                             "its eigenvalues have no derivative along the path")
    eq = analysis.equilibrium
    state = np.append(eq.coordinates, eq.inflow)[None]
    return stacked_slopes(equations, state, np.array([eq.theta]),
                          np.asarray(analysis.tangent)[None], values[index][None])[0]


def _root_indices(roots, count: int) -> np.ndarray:
    """``roots`` checked as indices into ``count`` eigenvalues: integers from -count to
    count - 1 (a float, a bool or a bare integer is refused, not truncated or read as 0/1)."""
    allowed = f"from {-count} to {count - 1} (the analysis has {count} eigenvalues)"
    try:
        flat = not isinstance(roots, (str, bytes)) and np.ndim(roots) == 1
    except ValueError:  # a ragged nesting, which numpy cannot shape
        flat = False
    if not flat:
        raise ParameterError(f"roots must be a sequence of root indices {allowed}, got "
                             f"{roots!r}")
    for root in roots:
        if isinstance(root, (bool, np.bool_)) or not isinstance(root, (int, np.integer)):
            raise ParameterError(f"roots must be integer indices {allowed}, got {root!r}")
        if not -count <= root < count:
            raise ParameterError(f"roots: index {int(root)} is out of range; give indices "
                                 f"{allowed}")
    return np.asarray(roots, dtype=int).reshape(-1)


def _null_vectors(matrices):
    """Right and left null vectors (unit 2-norm) of nearly singular matrices (..., m, m):
    two steps of inverse iteration each (two solves per matrix and side; a stack with an
    exactly singular matrix is shifted off by 1e-14 of its largest entry, every matrix of
    it)."""
    m = matrices.shape[-1]
    start = 1.0 + (np.arange(m) / m) * (0.37 + 0.29j)  # not orthogonal to a null vector
    start = np.broadcast_to(start / np.linalg.norm(start), matrices.shape[:-1])
    adjoint = np.conj(np.swapaxes(matrices, -1, -2))

    def iterated(matrix):
        vector = start
        for _ in range(2):
            vector = np.linalg.solve(matrix, vector[..., None])[..., 0]
            vector = vector / np.linalg.norm(vector, axis=-1, keepdims=True)
        return vector

    out = []
    for matrix in (matrices, adjoint):
        try:
            vector = iterated(matrix)
        except np.linalg.LinAlgError:  # exactly singular: shifted off by rounding
            scale = np.abs(matrix).max(axis=(-2, -1), keepdims=True)
            vector = iterated(matrix + (1e-14 * scale) * np.eye(m))
        out.append(vector)
    return out


def stacked_slopes(equations: BladeEquations, states, thetas, tangents, values) -> np.ndarray:
    """ds/dθ of k roots at each of P points of one structure (:func:`eigenvalue_slopes`
    batched: one jet pass for the matrices, one seeded complex-step pass for the path
    derivatives).

    Parameters
    ----------
    equations : BladeEquations
        The P points' equations (a lockstep stack, or one point's for P = 1).
    states : ndarray, shape (P, n + 1)
        Equilibria z = (q, λ) [-], [ΩR].
    thetas : ndarray, shape (P,)
        Their pitch [rad].
    tangents : ndarray, shape (P, n + 1)
        Their path tangents dz/dθ [per rad] (NaN: none, a singular static Jacobian; the
        point's slopes are NaN).
    values : ndarray of complex, shape (P, k)
        The roots to differentiate at each point [per rev].

    Returns
    -------
    ndarray of complex, shape (P, k)
        ds/dθ [per rev per rad]; NaN where a value is not a root to :data:`ROOT_DISTANCE`
        (or its inverse iteration did not converge) or the root is numerically defective
        (its condition above :data:`CONDITION_LIMIT`: two roots coalescing, ds/dθ
        unbounded) (docs/theory.md §20.2).
    """
    eqs = equations
    states, tangents = np.asarray(states, dtype=float), np.asarray(tangents, dtype=float)
    thetas = np.asarray(thetas, dtype=float)
    s = np.asarray(values, dtype=complex)
    P, k = s.shape
    lost = ~np.isfinite(tangents).all(axis=1)  # no tangent (NaN): no slope, NaN
    if lost.any():
        tangents = np.where(lost[:, None], 0.0, tangents)
    n = eqs.size
    q, lam = states[:, :n], states[:, n]
    mode, air = eqs.options.inflow_dynamics, bool(eqs.has_aero)
    if mode != "frozen" and air:
        lin, thrust = eqs.thrust_linearization(q, thetas, lam)
    else:
        lin, thrust = eqs.linearization(q, thetas, lam), None
    # The inflow perturbation of the state matrix's (§8.4; None: frozen, or quasi-static in
    # vacuo), so that B(s) is the pencil of the same equations; in vacuo the dynamic inflow
    # state is uncoupled (inflow_perturbation's coupling).
    coupling = (inflow_perturbation(eqs, lin, thrust, lam, point=None)[3]
                if mode == "dynamic" else inflow_coupling(eqs, lin, thrust, lam, point=None))
    bordered = coupling is not None
    rated = coupling is not None and coupling.rate_column is not None
    ss = s[..., None, None]
    M, C, K = (a[:, None] for a in (lin.mass, lin.damping, lin.stiffness))
    m = n + 1 if bordered else n
    B = np.zeros((P, k, m, m), dtype=complex)
    Bs = np.zeros((P, k, m, m), dtype=complex)
    B[..., :n, :n] = ss * ss * M + ss * C + K
    Bs[..., :n, :n] = 2.0 * ss * M + C
    if bordered:
        sv = s[..., None]
        r, t_q, t_d, t_a = (a[:, None] for a in (
            coupling.column, coupling.coordinates, coupling.rates, coupling.accelerations))
        stiffness = np.asarray(coupling.stiffness)[:, None]  # D = 4|λ₀| − T_λ
        B[..., :n, n] = r
        B[..., n, :n] = -(t_q + sv * t_d + sv * sv * t_a)
        B[..., n, n] = stiffness
        Bs[..., n, :n] = -(t_d + 2.0 * sv * t_a)
        if mode == "dynamic":
            inertia = coupling.apparent_mass - np.asarray(coupling.rate_thrust)[..., None]
            B[..., n, n] += s * inertia
            Bs[..., n, n] = inertia
            if rated:
                rate_column = coupling.rate_column[:, None]
                B[..., :n, n] += sv * rate_column
                Bs[..., :n, n] = rate_column
    right, left = _null_vectors(B)
    denominator = np.sum(np.conj(left) * (Bs @ right[..., None])[..., 0], axis=-1)

    # The direction (φ, sφ, s²φ, μ, sμ) of each root as two real directions (its real and
    # imaginary parts), the values complex-stepped along the path.
    phi = right[..., :n]
    parts = {"q": phi, "d": s[..., None] * phi, "a": (s * s)[..., None] * phi}
    seeds = {}
    spans = ((0, eqs.nb), (eqs.nb, 2 * eqs.nb), (2 * eqs.nb, n))
    for kind, direction in parts.items():
        both = np.concatenate([direction.real, direction.imag], axis=1)  # (P, 2k, n)
        for key, (a, b) in zip(eqs._direction_blocks(kind), spans):
            seeds[key] = both[:, :, a:b]
    if bordered:
        mu = right[..., n]
        seeds["lam"] = np.concatenate([mu.real, mu.imag], axis=1)[..., None]
        if rated:
            rate = s * mu
            seeds["lamd"] = np.concatenate([rate.real, rate.imag], axis=1)[..., None]
    h = COMPLEX_STEP
    rows, thrusts = eqs.directional_derivatives(
        q + 1j * h * tangents[:, :n], thetas + 1j * h, lam + 1j * h * tangents[:, n],
        seeds, thrust=bordered and air)
    path = rows.imag / h
    along = path[:, :k] + 1j * path[:, k:]  # (P, k, n): the top rows of B_θ φ̃
    numerator = np.sum(np.conj(left[..., :n]) * along, axis=-1)
    if bordered:
        # g = m_a λ̇ + 2λ|λ| − C_T: its directional derivative 4|λ₀|μ − δC_T (+ m_a sμ)
        # moves along the path by 4 (d|λ₀|/dθ) μ − d(δC_T)/dθ; at λ₀ = 0 (θ = 0 of an
        # untwisted blade), where |λ₀| has a kink, d|λ₀|/dθ from above, |dλ₀/dθ|.
        rate = tangents[:, n]
        bottom = 4.0 * np.where(lam == 0.0, np.abs(rate), np.sign(lam) * rate)[:, None] * mu
        if air:
            moved = thrusts.imag / h
            bottom = bottom - (moved[:, :k] + 1j * moved[:, k:])
        numerator = numerator + np.conj(left[..., n]) * bottom
    slopes = -numerator / denominator
    # A slope the arithmetic cannot give is NaN, never a wrong number: a value that is
    # not a root (the distance to the nearest root of B, estimated to first order as
    # |B φ̃|/|ψ̃ᴴ B_s φ̃|, above ROOT_DISTANCE), null vectors that are not (the inverse
    # iteration not converged: the same estimate from the left), or a root numerically
    # defective (two roots coalescing: ψ̃ᴴ B_s φ̃ → 0, the slope unbounded).
    norm = np.linalg.norm
    residual = np.maximum(
        norm((B @ right[..., None])[..., 0], axis=-1),
        norm((np.conj(np.swapaxes(B, -1, -2)) @ left[..., None])[..., 0], axis=-1))
    distance = residual / np.abs(denominator)
    condition = norm((Bs @ right[..., None])[..., 0], axis=-1) / np.abs(denominator)
    unreliable = ~((distance <= ROOT_DISTANCE * (1.0 + np.abs(s)))
                   & (condition <= CONDITION_LIMIT))
    slopes[unreliable | lost[:, None]] = np.nan
    return slopes
