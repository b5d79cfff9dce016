"""The elastic blade on a moving hub: the root shear and the pieces of the coupled rotor.

The hub's in-plane acceleration (a_X, a_Y) in the rotating hub frame [Ω²R] is an input of
the one residual (``hub=`` of :meth:`hingeless.model.equations.BladeEquations.residual`,
beside θ and λ; docs/theory.md §17). The force the blade applies on the hub at its root
comes from the same pass of the same residual (``BladeEquations._rows`` with ``shear``:
:func:`hingeless.model.physics.root_shear` of its own section loads), on plain arrays
(:func:`root_shear`) or on jets (:func:`root_shear_linearization`, exact derivatives);
the residual's input matrix B = ∂R/∂a comes with its linearization
(:func:`hub_linearization`). The hub's velocity (v_X, v_Y) [ΩR], seen by the air only, is
the residual's second hub input (``hub_velocity=``, docs/theory.md §17.5): its input matrix
B_v = ∂R/∂v and the air's root-shear rows ∂F/∂v come from the same passes.
:func:`hub_coupling` gathers, at an equilibrium, what the multiblade (Coleman) assembly of
a rotor on its support needs from one blade.

Units: forces [m₀Ω²R²] (m₀ the reference mass per unit length), the hub's acceleration
[Ω²R], the blade's rows as the residual's (docs/theory.md "Nondimensionalization").
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .equations import BladeEquations
from .fields import plain_arguments, plain_hub
from .jets import Jet

__all__ = ["RootShear", "HubCoupling", "hub_linearization", "root_shear",
           "root_shear_linearization", "hub_coupling"]


class RootShear(NamedTuple):
    """The root shear F = (F_X, F_Y) at P points and its exact first derivatives.

    Attributes
    ----------
    value : ndarray, shape (P, 2)
        F(q, q̇, q̈; a) [m₀Ω²R²].
    coordinates, rates, accelerations : ndarray, shape (P, 2, n)
        ∂F/∂q, ∂F/∂q̇, ∂F/∂q̈.
    hub : ndarray, shape (P, 2, 2)
        ∂F/∂(a_X, a_Y) [m₀R].
    velocity : ndarray, shape (P, 2, 2)
        ∂F/∂(v_X, v_Y), the air's (zero in vacuo) [m₀ΩR].
    """

    value: np.ndarray
    coordinates: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    hub: np.ndarray
    velocity: np.ndarray


class HubCoupling(NamedTuple):
    """One blade's share of the rotor on its support, linearized at an equilibrium
    (q̇ = q̈ = 0, a = 0): the blade's equations M q̈ + C q̇ + K q + B a = 0 (about the
    equilibrium) and its root shear F ≈ F₀ + F_q q + F_q̇ q̇ + F_q̈ q̈ + F_a a, all in the
    blade's rotating frame (docs/theory.md §17.4).

    Attributes
    ----------
    mass, damping, stiffness : ndarray, shape (n, n)
        M, C, K of the blade (at the fixed inflow λ).
    input : ndarray, shape (n, 2)
        B = ∂R/∂(a_X, a_Y).
    shear : ndarray, shape (2,)
        F₀, the steady root shear (the centrifugal pull c_p ∫mx … and the air's) [m₀Ω²R²].
    shear_coordinates, shear_rates, shear_accelerations : ndarray, shape (2, n)
        ∂F/∂q, ∂F/∂q̇, ∂F/∂q̈.
    shear_input : ndarray, shape (2, 2)
        ∂F/∂a (−m_blade times the identity, for the blade's own share) [m₀R].
    velocity_input : ndarray, shape (n, 2)
        B_v = ∂R/∂(v_X, v_Y), the hub's velocity in the air loads (§17.5; zero in vacuo).
    shear_velocity : ndarray, shape (2, 2)
        ∂F/∂(v_X, v_Y), the air's root shear of the hub's velocity [m₀ΩR].
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    input: np.ndarray
    shear: np.ndarray
    shear_coordinates: np.ndarray
    shear_rates: np.ndarray
    shear_accelerations: np.ndarray
    shear_input: np.ndarray
    velocity_input: np.ndarray
    shear_velocity: np.ndarray


def hub_linearization(equations: BladeEquations, q, theta, inflow, *, hub=None,
                      with_theta: bool = False, with_velocity: bool = False):
    """:meth:`~hingeless.model.equations.BladeEquations.linearization` and, from the same
    jet pass, the input matrix of the hub's acceleration B = ∂R/∂(a_X, a_Y).

    Parameters
    ----------
    equations : BladeEquations
        The blade (one, or a lockstep stack).
    q, theta, inflow, with_theta
        As :meth:`~hingeless.model.equations.BladeEquations.linearization`.
    hub : array_like, shape (2,) or (P, 2), optional
        The hub's acceleration about which to linearize [Ω²R]; None: at rest.
    with_velocity : bool
        Also return B_v = ∂R/∂(v_X, v_Y), the hub's velocity in the air loads (§17.5),
        about v = 0.

    Returns
    -------
    linearization : hingeless.model.equations.Linearization
    input : ndarray, shape (P, n, 2)
        B: column 0 ∂R/∂a_X, column 1 ∂R/∂a_Y [mΩ²R² per Ω²R].
    velocity_input : ndarray, shape (P, n, 2)
        B_v (only with ``with_velocity``) [mΩ²R² per ΩR].
    """
    out = equations._linearization(q, theta, inflow, with_theta, False, hub, True,
                                   with_velocity)
    return (out[0], out[2], out[3]) if with_velocity else (out[0], out[2])


def root_shear(equations: BladeEquations, q, qd=None, qdd=None, *, theta, inflow, hub=None,
               hub_velocity=None):
    """The in-plane force the blade applies on the hub, (F_X, F_Y) in the rotating hub frame.

    Parameters
    ----------
    equations : BladeEquations
        The blade (one, or a lockstep stack).
    q, qd, qdd, theta, inflow, hub, hub_velocity
        As :meth:`~hingeless.model.equations.BladeEquations.residual` (real or complex).

    Returns
    -------
    ndarray, shape (2,) or (batch, 2)
        F_X (radial, outward positive), F_Y (in the direction of rotation) [m₀Ω²R²].
    """
    arrays, q, theta, inflow, single = plain_arguments(q, qd, qdd, theta, inflow, hub,
                                                       hub_velocity)
    fields = equations._plain_fields(q, qd, qdd)
    _, (radial, tangential) = equations._rows(
        fields, theta, inflow, moving=qd is not None, accelerating=qdd is not None,
        hub=plain_hub(hub), shear=True, hub_velocity=plain_hub(hub_velocity))
    batch = np.broadcast_shapes(np.shape(radial), np.shape(tangential), q.shape[:1] + (1,))
    out = np.empty((batch[0], 2), dtype=np.result_type(*arrays, inflow, float))
    out[:, 0:1], out[:, 1:2] = radial, tangential
    return out[0] if single else out


def _columns(jet, keys, widths, batch):
    """The derivative blocks ``keys`` of a (P, 1) jet side by side, (batch, total)."""
    parts = []
    for key in keys:
        block = jet.blocks.get(key) if isinstance(jet, Jet) else None
        parts.append(np.zeros((batch, widths[key])) if block is None else
                     np.broadcast_to(block[..., 0], (batch, widths[key])))
    return np.concatenate(parts, axis=1)


def root_shear_linearization(equations: BladeEquations, q, theta, inflow, hub=None):
    """:func:`root_shear` and its exact derivatives at q̇ = q̈ = 0, in one jet pass.

    Parameters
    ----------
    equations : BladeEquations
    q : array_like, shape (P, n) or (n,)
        Coordinates [-].
    theta, inflow : float or array_like, shape (P,)
        Pitch [rad] and inflow [ΩR], held fixed.
    hub : array_like, shape (2,) or (P, 2), optional
        The hub's acceleration about which to linearize [Ω²R]; None: zero.

    Returns
    -------
    RootShear
    """
    q = np.atleast_2d(np.asarray(q, dtype=float))
    P, eq = q.shape[0], equations
    coordinate = eq._direction_blocks("q")
    rate = eq._direction_blocks("d")
    acceleration = eq._direction_blocks("a")
    blocks = set(coordinate + rate + acceleration + ("hx", "hy", "vx", "vy"))
    _, shear = eq.jet_rows(q, theta, inflow, blocks=blocks, hub=hub, shear=True)
    widths = eq.block_widths
    value = np.stack([np.broadcast_to(f.value if isinstance(f, Jet) else f, (P, 1))[:, 0]
                      for f in shear], axis=1)
    derivatives = [np.stack([_columns(f, keys, widths, P) for f in shear], axis=1)
                   for keys in (coordinate, rate, acceleration, ("hx", "hy"), ("vx", "vy"))]
    return RootShear(value, *derivatives)


def hub_coupling(equations: BladeEquations, q, theta, inflow) -> HubCoupling:
    """One blade's M, C, K, input matrix B = ∂R/∂a and root-shear rows at an equilibrium
    (one point; q̇ = q̈ = 0, a hub at rest, the inflow λ held fixed): the pieces the
    multiblade (Coleman) transformation of a rotor on its support assembles
    (docs/theory.md §17.4), with the hub's velocity in the air loads (§17.5).

    Parameters
    ----------
    equations : BladeEquations
    q : array_like, shape (n,)
        The blade's equilibrium coordinates [-].
    theta : float
        Collective pitch [rad].
    inflow : float
        Inflow λ [ΩR].

    Returns
    -------
    HubCoupling
    """
    q = np.asarray(q, dtype=float)
    lin, columns, velocity = hub_linearization(equations, q[None], theta, inflow,
                                               with_velocity=True)
    shear = root_shear_linearization(equations, q[None], theta, inflow)
    return HubCoupling(lin.mass[0], lin.damping[0], lin.stiffness[0], columns[0],
                       shear.value[0], shear.coordinates[0], shear.rates[0],
                       shear.accelerations[0], shear.hub[0], velocity[0],
                       shear.velocity[0])
