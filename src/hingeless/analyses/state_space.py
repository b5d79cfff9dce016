"""The first-order state space of the linear analysis: the inflow perturbation and the state
matrix.

The options' inflow perturbation (docs/theory.md §8.4) at one point of a linearization, or at
P stacked points (the lockstep's, :mod:`hingeless.analyses.lockstep`): M, C, K as they are
(``"frozen"``), folded by the rank-one quasi-static substitution (``"quasi-static"``), or with
the coupling of the dynamic inflow state (``"dynamic"``, :class:`InflowCoupling`); and the
state matrix of x = (q, q̇) or x = (q, q̇, δλ) that the eigen-analysis
(:mod:`hingeless.analyses.linear`) and the time response (:mod:`hingeless.analyses.motion`)
take.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.equations import BladeEquations

__all__ = [
    "INFLOW_APPARENT_MASS",
    "InflowCoupling",
    "inflow_coupling",
    "inflow_perturbation",
    "quasi_static_matrices",
    "state_matrix",
    "eliminate_inflow_rate",
]

INFLOW_APPARENT_MASS = 8.0 / (3.0 * np.pi)
"""Pitt–Peters apparent mass of the uniform inflow, 8/(3π) in ψ and ΩR (docs/theory.md
§8.4); read at each analysis, so a test may scale it."""


@dataclass(frozen=True)
class InflowCoupling:
    """The inflow perturbation of the linear analysis (docs/theory.md §8.4):
    M δq̈ + C δq̇ + K δq + r δλ + r_λ̇ δλ̇ = 0 and
    m_a δλ̇ + D δλ = T_q δq + T_q̇ δq̇ + T_q̈ δq̈ + T_λ̇ δλ̇, with D = V − T_λ, V = 4|λ₀|.

    Attributes
    ----------
    column : ndarray, shape (n,)
        r = ∂R/∂λ.
    coordinates, rates, accelerations : ndarray, shape (n,)
        T_q, T_q̇, T_q̈: derivatives of the strip-theory thrust coefficient.
    stiffness : float
        D = 4|λ₀| − T_λ [-].
    apparent_mass : float
        m_a [-].
    rate_column : ndarray, shape (n,), or None
        r_λ̇ = ∂R/∂λ̇, the inflow rate in Greenberg's apparent mass (None: zero, the other
        aerodynamic models and the quasi-static inflow).
    rate_thrust : float
        T_λ̇ = ∂C_T/∂λ̇ [-] (0 with ``rate_column`` None).

    Notes
    -----
    The coupling of P points at once (``inflow_coupling(..., point=None)``, the lockstep
    of :mod:`hingeless.analyses.lockstep`) has a leading axis P on every field but
    ``apparent_mass``: ``column`` and the thrust derivatives (P, n), ``stiffness`` (P,);
    :func:`quasi_static_matrices` and :func:`state_matrix` take it with stacked M, C, K
    (:meth:`point` gives one point's); ``rate_column`` (P, n), ``rate_thrust`` (P,).
    """

    column: np.ndarray
    coordinates: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    stiffness: float
    apparent_mass: float
    rate_column: np.ndarray | None = None
    rate_thrust: float = 0.0

    def point(self, p: int) -> InflowCoupling:
        """The coupling of point ``p`` of a stacked coupling (see Notes)."""
        rated = self.rate_column is not None
        return InflowCoupling(self.column[p], self.coordinates[p], self.rates[p],
                              self.accelerations[p], float(self.stiffness[p]),
                              self.apparent_mass,
                              self.rate_column[p] if rated else None,
                              float(self.rate_thrust[p]) if rated else 0.0)


def inflow_coupling(equations: BladeEquations, lin, thrust, inflow, point: int | None = 0):
    """The :class:`InflowCoupling` of point ``point`` of a linearization and its
    :class:`~hingeless.model.equations.Thrust` (None for ``inflow_dynamics = "frozen"`` or in
    vacuo); ``point=None``: of all its points, stacked (:class:`InflowCoupling`, Notes).
    One point's is the stacked one's :meth:`InflowCoupling.point`."""
    if equations.options.inflow_dynamics == "frozen" or not equations.has_aero:
        return None
    t = thrust
    # The inflow's rate in Greenberg's apparent mass: a state's rate under dynamic inflow
    # only (the quasi-static inflow has no rate of its own, docs/theory.md §8.4).
    rated = (equations.options.inflow_dynamics == "dynamic"
             and lin.inflow_rate_column is not None and t.inflow_rate is not None)
    stacked = InflowCoupling(
        column=lin.inflow_column, coordinates=t.coordinates, rates=t.rates,
        accelerations=t.accelerations,
        stiffness=4.0 * np.abs(np.ravel(np.asarray(inflow, dtype=float))) - t.inflow,
        apparent_mass=float(INFLOW_APPARENT_MASS),
        rate_column=lin.inflow_rate_column if rated else None,
        rate_thrust=t.inflow_rate if rated else 0.0)
    return stacked if point is None else stacked.point(point)


def quasi_static_matrices(mass, damping, stiffness, coupling: InflowCoupling):
    """M, C, K with δλ = (T_q δq + T_q̇ δq̇ + T_q̈ δq̈)/D substituted: rank-one updates by
    the column r = ∂R/∂λ (of one point, or of P points: M, C, K (P, n, n) with a stacked
    coupling)."""
    r = coupling.column[..., :, None] / np.asarray(coupling.stiffness)[..., None, None]
    return (mass + r * coupling.accelerations[..., None, :],
            damping + r * coupling.rates[..., None, :],
            stiffness + r * coupling.coordinates[..., None, :])


def state_matrix(mass, damping, stiffness, inflow: InflowCoupling | None = None) -> np.ndarray:
    """First-order state matrix of M q̈ + C q̇ + K q = 0, x = (q, q̇); with ``inflow`` (the
    dynamic inflow), of x = (q, q̇, δλ) with the Pitt–Peters row, δq̈ eliminated.

    With the inflow rate's terms (``inflow.rate_column``, Greenberg's apparent mass) δq̈ and
    δλ̇ solve a bordered system (:func:`eliminate_inflow_rate`, with q̈₀ = ℓ x,
    ℓ = −M⁻¹[K, C, r], and g = (T_q̈ ℓ + [T_q, T_q̇, −D]) x).

    M, C, K may have a leading batch axis (P, n, n) (with ``inflow`` a stacked
    :class:`InflowCoupling`): the P state matrices, (P, 2n, 2n) or (P, 2n + 1, 2n + 1).
    """
    mass = np.asarray(mass)
    n = mass.shape[-1]
    batch = mass.shape[:-2]
    if inflow is None:
        lower = -np.linalg.solve(mass, np.concatenate([stiffness, damping], axis=-1))
        a = np.zeros(batch + (2 * n, 2 * n))
        a[..., :n, n:] = np.eye(n)
        a[..., n:, :] = lower
        return a
    lower = -np.linalg.solve(mass, np.concatenate(
        [stiffness, damping, inflow.column[..., :, None]], axis=-1))
    a = np.zeros(batch + (2 * n + 1, 2 * n + 1))
    a[..., :n, n:2 * n] = np.eye(n)
    a[..., n:2 * n, :] = lower
    accelerations = inflow.accelerations
    row = accelerations @ lower if not batch else (accelerations[..., None, :] @ lower)[..., 0, :]
    row[..., :n] += inflow.coordinates
    row[..., n:2 * n] += inflow.rates
    row[..., 2 * n] -= inflow.stiffness
    if inflow.rate_column is None:
        a[..., 2 * n, :] = row / np.asarray(inflow.apparent_mass)[..., None]
        return a
    a[..., n:2 * n, :], a[..., 2 * n, :] = eliminate_inflow_rate(
        mass, lower, row, inflow.rate_column, accelerations, inflow.apparent_mass,
        inflow.rate_thrust)
    return a


def eliminate_inflow_rate(mass, acceleration, balance, rate_column, thrust_acceleration,
                          apparent_mass, rate_thrust):
    """q̈ and λ̇ of the bordered system [[M, r_λ̇], [−T_q̈, m_a − T_λ̇]] (q̈, λ̇) = (−R₀, g₀)
    (Greenberg's apparent mass under dynamic inflow, docs/theory.md §8.4), from its solution
    at λ̇ = 0: q̈₀ = −M⁻¹R₀ (``acceleration``, shape (..., n, k): k right-hand sides, the
    columns of a state matrix or one state) and the balance g = g₀ + T_q̈ q̈₀ there
    (``balance``, (..., k)). With w = −M⁻¹r_λ̇: λ̇ = g/(m_a − T_λ̇ − T_q̈ w), q̈ = q̈₀ + w λ̇.
    ``rate_column`` r_λ̇ and ``thrust_acceleration`` T_q̈ are (..., n), ``rate_thrust`` T_λ̇
    (...), ``apparent_mass`` m_a a number; returns (q̈, λ̇), shapes (..., n, k) and (..., k)."""
    shift = -np.linalg.solve(mass, rate_column[..., :, None])[..., 0]  # w
    inertia = (np.asarray(apparent_mass) - np.asarray(rate_thrust)
               - np.sum(thrust_acceleration * shift, axis=-1))
    inflow_rate = balance / np.asarray(inertia)[..., None]
    return acceleration + shift[..., :, None] * inflow_rate[..., None, :], inflow_rate


def inflow_perturbation(equations: BladeEquations, lin, thrust, inflow, point: int | None = 0):
    """M, C, K and the inflow coupling of the options' inflow perturbation at point
    ``point`` of a linearization: M, C, K folded for ``"quasi-static"``
    (:func:`quasi_static_matrices`, coupling None), the coupling of the dynamic inflow
    state for ``"dynamic"`` (uncoupled in vacuo), the plain M, C, K for ``"frozen"``.

    Parameters
    ----------
    equations : BladeEquations
        Their options and ``has_aero`` decide (a lockstep stack's are its points').
    lin : Linearization
    thrust : Thrust or None
        From the same jet pass (``BladeEquations.thrust_linearization``;
        None for ``"frozen"``).
    inflow : float or ndarray, shape (P,)
        The equilibrium inflow λ₀ of each point [ΩR].
    point : int or None
        The point; None: all P points at once (M, C, K (P, n, n), a stacked
        :class:`InflowCoupling`), the lockstep's (:mod:`hingeless.analyses.lockstep`).
        One point's are the stacked ones' at ``point`` (:meth:`InflowCoupling.point`).

    Returns
    -------
    mass, damping, stiffness : ndarray
    coupling : InflowCoupling or None
    """
    mode = equations.options.inflow_dynamics
    mass, damping, stiffness = lin.mass, lin.damping, lin.stiffness
    coupling = inflow_coupling(equations, lin, thrust, inflow, point=None)
    if mode == "quasi-static" and coupling is not None:
        mass, damping, stiffness = quasi_static_matrices(mass, damping, stiffness, coupling)
        coupling = None
    if mode == "dynamic" and coupling is None:  # in vacuo: the inflow state is uncoupled
        zero = np.zeros(mass.shape[:-1])
        stiff = 4.0 * np.abs(np.ravel(np.asarray(inflow, dtype=float)))
        coupling = InflowCoupling(zero, zero, zero, zero, stiff, float(INFLOW_APPARENT_MASS))
    if point is None:
        return mass, damping, stiffness, coupling
    return (mass[point], damping[point], stiffness[point],
            None if coupling is None else coupling.point(point))
