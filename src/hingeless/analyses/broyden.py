"""Broyden's update of the inverse Jacobians of a batched Newton (docs/theory.md §21).

The θ_crit searches' batched Newton
(:meth:`hingeless.analyses.lockstep.LockstepPath.newton` with ``broyden=True``) corrects
each point's chord Jacobian after every accepted step that does not end the point,
keeping its inverse.
"""

from __future__ import annotations

import numpy as np

__all__ = ["broyden_inverse"]


def broyden_inverse(inverse, moved, change):
    """Broyden's ("good") update of the inverse Jacobians H = J⁻¹ of P points.

    The inverse of J₊ = J + (ΔR − J Δz) Δzᵀ / (Δzᵀ Δz), by Sherman–Morrison:
    H₊ = H + (Δz − H ΔR) Δzᵀ H / (Δzᵀ H ΔR). J₊ maps Δz onto ΔR (the secant condition) and
    acts as J did on every direction orthogonal to Δz.

    Parameters
    ----------
    inverse : ndarray, shape (P, m, m)
        The inverse Jacobians H before the steps [state per residual].
    moved : ndarray, shape (P, m)
        The accepted steps Δz [state].
    change : ndarray, shape (P, m)
        The residuals' changes ΔR over the steps [residual].

    Returns
    -------
    ndarray, shape (P, m, m)
        The updated inverses H₊ [state per residual]; all NaN where an entry is not
        finite (Δzᵀ H ΔR = 0: J₊ singular, or an overflow), so that the next step is NaN
        (no infinities, whose products warn), fails to halve the residual and brings the
        exact Jacobian.
    """
    back = (inverse @ change[:, :, None])[:, :, 0]
    row = (moved[:, None, :] @ inverse)[:, 0]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        updated = inverse + ((moved - back)[:, :, None] * row[:, None, :]
                             / np.sum(row * change, axis=1)[:, None, None])
    updated[~np.isfinite(updated).all(axis=(1, 2))] = np.nan
    return updated
