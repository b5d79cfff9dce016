"""Uniform induced inflow from momentum theory in hover.

Blade-element thrust of an untwisted blade at pitch :math:`\\theta_{75}` with uniform inflow,
:math:`C_T = (\\sigma a/2)(k\\,\\theta_{75} - \\lambda/2)`, equals the momentum thrust
:math:`C_T = 2\\lambda|\\lambda|`. The blade-element factor is :math:`k = 1/3`
(``"momentum"``); the seed note's Eq. 9 corresponds to :math:`k = 3/8` (``"seed"``). See
``docs/theory.md``, section "Inflow".
"""

from __future__ import annotations

import numpy as np

__all__ = ["INFLOW_MODELS", "THRUST_FACTOR", "inflow_residual", "momentum_thrust",
           "uniform_inflow"]

THRUST_FACTOR = {"momentum": 1.0 / 3.0, "seed": 3.0 / 8.0}
"""Blade-element thrust factor k of each inflow model [-]."""

INFLOW_MODELS = tuple(THRUST_FACTOR)


def momentum_thrust(inflow):
    """Momentum-theory thrust coefficient of the uniform inflow in hover, 2λ|λ|.

    Parameters
    ----------
    inflow : array_like
        :math:`\\lambda`, positive down through the disk [ΩR].

    Returns
    -------
    array_like
        C_T [-]; |λ| is written as sqrt(λ²), so complex-step derivatives hold away from 0.
        The equilibrium's balance (:func:`inflow_residual`) and the time response's inflow
        state (:mod:`hingeless.analyses.response`, docs/theory.md §8.4) both use it.
    """
    return 2.0 * inflow * np.sqrt(inflow * inflow)


def inflow_residual(inflow, pitch_75, solidity: float, lift_slope: float, factor: float,
                    inflow_factor: float = 0.5):
    """Momentum balance :math:`2\\lambda|\\lambda| - (\\sigma a/2)(k\\theta_{75} - k_\\lambda\\lambda)`.

    Parameters
    ----------
    inflow : array_like
        :math:`\\lambda`, induced inflow, positive down through the disk [ΩR].
    pitch_75 : array_like
        :math:`\\theta + \\phi(0.75)` [rad].
    solidity, lift_slope, factor : float
        σ [-], a [1/rad], k [-].
    inflow_factor : float, default 0.5
        k_λ = ∫c̄x dx, ½ for the uniform blade clamped at the axis (docs/theory.md §16.2) [-].

    Returns
    -------
    array_like
        Residual [-, thrust coefficient]. Analytic in ``inflow`` away from zero (|λ| is
        written as sqrt(λ²)), so complex-step derivatives hold.
    """
    return momentum_thrust(inflow) - 0.5 * solidity * lift_slope * (
        factor * pitch_75 - inflow_factor * inflow
    )


def uniform_inflow(pitch_75, solidity: float, lift_slope: float, factor: float = 1.0 / 3.0,
                   inflow_factor: float = 0.5):
    """Closed-form root of :func:`inflow_residual`.

    Parameters
    ----------
    pitch_75 : array_like
        :math:`\\theta + \\phi(0.75)` [rad].
    solidity, lift_slope, factor : float
        σ [-], a [1/rad], k [-].

    Returns
    -------
    ndarray
        :math:`\\lambda = \\operatorname{sign}(\\theta_{75})\\,(\\sigma a/16)
        (\\sqrt{1 + 64 k|\\theta_{75}|/(\\sigma a)} - 1)` [ΩR]; with k = 1/3 the factor is
        64/(3σa), i.e. 32/(3πσ) for a = 2π; with k = 3/8 it is 12/(πσ), the seed's.
    """
    pitch_75 = np.asarray(pitch_75, dtype=float)
    if inflow_factor != 0.5:
        # 2λ² + Aλ − B = 0 with A = σa k_λ/2, B = σa k|θ₇₅|/2.
        a_term = 0.5 * solidity * lift_slope * inflow_factor
        b_term = 0.5 * solidity * lift_slope * factor * np.abs(pitch_75)
        return np.sign(pitch_75) * 0.25 * a_term * (
            np.sqrt(1.0 + 8.0 * b_term / (a_term * a_term)) - 1.0)
    scale = solidity * lift_slope / 16.0
    return np.sign(pitch_75) * scale * (
        np.sqrt(1.0 + 64.0 * factor * np.abs(pitch_75) / (solidity * lift_slope)) - 1.0
    )
