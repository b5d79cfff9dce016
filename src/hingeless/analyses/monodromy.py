"""The monodromy matrix of the rotor's periodic equations: Φ(t) over one revolution.

:func:`dop853_history` integrates Φ' = A(t) Φ over the whole revolution (the reference);
:func:`cyclic_history` integrates one N-th of it and gets the rest from the cyclic symmetry
of N identical blades (docs/theory.md §18.4). ``system`` is the periodic system of
:mod:`hingeless.analyses.ground_resonance`: ``size`` n, ``omega`` Ω [rad/s], ``phase`` (the
blades' azimuths) and ``matrices(ψ)`` → M, C, K.
"""

from __future__ import annotations

import numpy as np
import scipy.integrate

from hingeless.errors import ConvergenceError

__all__ = ["FLOQUET_RTOL", "FLOQUET_ATOL", "dop853_history", "blade_shift", "cyclic_history"]

#: The Floquet integration's relative and absolute tolerances (DOP853).
FLOQUET_RTOL = 1e-12
FLOQUET_ATOL = 1e-13


def dop853_history(system, times: np.ndarray, rpm: float) -> np.ndarray:
    """Φ(t) at ``times`` by DOP853 (tolerances :data:`FLOQUET_RTOL`, :data:`FLOQUET_ATOL`):
    (state, column, time)."""
    n, omega = system.size, system.omega

    def rhs(t, flat):
        M, C, K = system.matrices(omega * t)
        phi = flat.reshape(2 * n, 2 * n)
        acceleration = -np.linalg.solve(M, K @ phi[:n] + C @ phi[n:])
        return np.concatenate([phi[n:], acceleration]).ravel()

    solution = scipy.integrate.solve_ivp(
        rhs, (0.0, times[-1]), np.eye(2 * n).ravel(), method="DOP853", t_eval=times,
        rtol=FLOQUET_RTOL, atol=FLOQUET_ATOL)
    if not solution.success:
        raise ConvergenceError(f"the Floquet integration at {rpm:g} rpm failed: "
                               f"{solution.message}")
    return solution.y.reshape(2 * n, 2 * n, -1)


def blade_shift(system) -> np.ndarray:
    """The state's indices of the blade shift P: A(t + T/N) = P A(t) Pᵀ is
    ``A[shift][:, shift]``, blade k's rows where blade k + 1's were (the hub's fixed)."""
    N = len(system.phase)
    nb = (system.size - 2) // N
    order = np.concatenate([np.arange(2)] + [2 + ((k + 1) % N) * nb + np.arange(nb)
                                             for k in range(N)])
    return np.concatenate([order, system.size + order])


def cyclic_history(system, times: np.ndarray, rpm: float) -> np.ndarray:
    """Φ(t) at ``times`` from DOP853 over one N-th of the revolution only: N identical
    blades make A(t + T/N) = P A(t) Pᵀ (P the blade shift, :func:`blade_shift`), so
    Φ(t + kT/N) = Pᵏ Φ(t) Gᵏ with G = Pᵀ Φ(T/N), and Φ(T) = G^N (docs/theory.md §18.4):
    (state, column, time)."""
    N = len(system.phase)
    per = (len(times) - 1) // N
    part = dop853_history(system, times[:per + 1], rpm)
    shift = blade_shift(system)
    inverse = np.argsort(shift)
    G = part[:, :, -1][inverse]  # Pᵀ Φ(T/N)
    history = np.empty((part.shape[0], part.shape[1], len(times)))
    power = np.eye(part.shape[0])  # Gᵏ
    rows = np.arange(part.shape[0])  # the rows of Pᵏ
    for k in range(N):
        for s in range(per + (k == N - 1)):
            history[:, :, k * per + s] = part[:, :, s][rows] @ power if k else part[:, :, s]
        power, rows = G @ power, rows[shift]
    history[:, :, -1] = power  # G^N
    return history
