"""The structural mass matrix of the kinetic-energy fractions (docs/theory.md §11, "Energy
fractions").

The fractions (the ``lag``, ``flap``, ``torsion`` shares of each root, and with them the labels)
split the structural kinetic energy x^H M_s x of an eigenvector by the rows of M_s, the
mass matrix of the blade's inertia at the analysis' pitch: the mass at the elastic axis
∫m ψ_i ψ_j, the polar inertia ∫I_p ϑ_i ϑ_j, and, when the blade has them, the centre-of-mass
offset's flap–torsion and lag–torsion inertia ∫m x_I cos ϑ ψ_i ϑ_j, −∫m x_I sin ϑ ψ_i ϑ_j
(§16.4), those of the flapwise one with the direction turned a quarter, −∫m z_I sin ϑ ψ_i ϑ_j,
−∫m z_I cos ϑ ψ_i ϑ_j (§16.8; the tension-centre offsets are stiffness-side and add no
inertia to the order kept), and the bending rotary inertia on the slopes, ∫I_vv ψ_i′ψ_j′,
∫I_ww ψ_i′ψ_j′, ∫I_vw ψ_i′ψ_j′ (§6.1), with ϑ = θ + θ_tw + φ₀ the structural pitch at the
nodes. These are the q̈ terms of the residual's inertial loads at q = 0 in vacuo, exactly; a
blade with no c.g. offset and no rotary inertia keeps its θ-independent metric
(:attr:`hingeless.model.equations.BladeEquations.energy_metric`) bit for bit.
"""

from __future__ import annotations

import numpy as np

__all__ = ["kinetic_energy_metric"]


def _per_point(value, points, nodes):
    """A constant of one blade (scalar, (G,)) or of a stack ((P, 1), (P, G)) as (P, G)."""
    return np.broadcast_to(np.asarray(value, dtype=float), (points, nodes))


def kinetic_energy_metric(equations, theta, coordinates=None):
    """M_s at collective pitch θ (and the equilibrium's elastic twist), for the fractions.

    Parameters
    ----------
    equations : hingeless.model.equations.BladeEquations
        One blade's, or a lockstep stack's (:mod:`hingeless.model.stacking`).
    theta : float or array_like, shape (P,)
        Collective pitch of the point(s) [rad].
    coordinates : array_like, shape (n,) or (P, n), optional
        The equilibrium's coordinates: their elastic twist φ₀ enters the pitch ϑ of the
        offset's and the rotary inertia's terms; None: φ₀ = 0 [-].

    Returns
    -------
    ndarray
        :attr:`~hingeless.model.equations.BladeEquations.energy_metric` itself, (n,), (n, n)
        or stacked, without offset and rotary inertia; else the full matrix, (n, n), or
        (P, n, n) for several points [-, the structural mass of the coordinates].
    """
    k, basis = equations.constants, equations.basis
    offset = k.offset if equations.nt else None  # no torsion: no flap–torsion inertia
    offset_flap = k.offset_flap if equations.nt else None
    if offset is None and offset_flap is None and k.rotary_flap is None:
        return equations.energy_metric
    theta = np.asarray(theta, dtype=float)
    metric = np.asarray(equations.energy_metric, dtype=float)
    stacked_metric = np.ndim(k.structural_mass) == 2  # a lockstep stack: (P, n)
    q = None if coordinates is None else np.atleast_2d(np.asarray(coordinates, dtype=float))
    points = max(theta.size, 1 if q is None else q.shape[0],
                 metric.shape[0] if stacked_metric else 1)
    nodes, n, nb = basis.x.size, equations.size, equations.nb
    pitch = np.broadcast_to(np.reshape(theta, (-1, 1)), (points, nodes))
    if k.twist is not None:
        pitch = pitch + _per_point(k.twist, points, nodes)
    if q is not None and equations.nt:
        pitch = pitch + q[:, 2 * nb:] @ basis.twist
    sin, cos = np.sin(pitch), np.cos(pitch)
    full = np.zeros((points, n, n))
    if metric.ndim == (2 if stacked_metric else 1):  # the diagonal
        full[:, np.arange(n), np.arange(n)] = np.broadcast_to(metric, (points, n))
    else:
        full[:] = metric
    weights = basis.weights
    lag, flap, torsion = slice(0, nb), slice(nb, 2 * nb), slice(2 * nb, n)

    def add(rows, cols, left, density, right):
        block = np.einsum("ig,pg,jg->pij", left, density * weights, right)
        full[:, rows, cols] += block
        if rows != cols:
            full[:, cols, rows] += block.transpose(0, 2, 1)

    if offset is not None:  # m x_I (−S δv + C δw) φ̈ and its symmetric partner (§16.4)
        first_moment = _per_point(offset, points, nodes)
        add(flap, torsion, basis.shape, first_moment * cos, basis.twist)
        add(lag, torsion, basis.shape, -first_moment * sin, basis.twist)
    if offset_flap is not None:  # m z_I along e₃ = e₂(ϑ + π/2): (C, S) → (−S, C) (§16.8)
        normal_moment = _per_point(offset_flap, points, nodes)
        add(flap, torsion, basis.shape, -normal_moment * sin, basis.twist)
        add(lag, torsion, basis.shape, -normal_moment * cos, basis.twist)
    if k.rotary_flap is not None:  # the slopes' inertia tensor at ϑ (§6.1)
        about_chord = _per_point(k.rotary_flap, points, nodes)
        about_normal = _per_point(k.rotary_lag, points, nodes)
        add(lag, lag, basis.slope, about_chord * sin * sin + about_normal * cos * cos,
            basis.slope)
        add(flap, flap, basis.slope, about_chord * cos * cos + about_normal * sin * sin,
            basis.slope)
        add(lag, flap, basis.slope, (about_normal - about_chord) * sin * cos, basis.slope)
    single = theta.ndim == 0 and (q is None or np.ndim(coordinates) == 1) and not stacked_metric
    return full[0] if single else full
