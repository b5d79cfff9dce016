"""Brent's method for a bracketed root, without scipy.optimize (0.1–0.3 s to import).

:func:`brent_steps` is :func:`scipy.optimize.brentq`'s algorithm and arithmetic step for
step (the same iterates, the same root, bit for bit; tested against it) written as a
generator, so that a caller can evaluate the function however it likes: one point at a
time (:func:`brent_root`, the cantilever roots of :mod:`hingeless.model.modes`) or many
points in lockstep (the critical pitch, :mod:`hingeless.analyses.critical`).
"""

from __future__ import annotations

from collections.abc import Callable, Generator

import numpy as np

from .errors import BracketError, ConvergenceError

__all__ = ["brent_steps", "brent_root"]


def brent_steps(low: float, high: float, xtol: float, rtol: float,
                maxiter: int) -> Generator[float, float, float]:
    """Brent's method (``scipy.optimize.brentq``'s algorithm and arithmetic, step for
    step) as a generator: yields each abscissa x, is sent f(x), returns the root.

    Parameters
    ----------
    low, high : float
        The bracket; f(low) and f(high) must have different signs [unit of x].
    xtol, rtol : float
        The root is found to ``xtol + rtol * |x|`` [unit of x], [-], as in brentq.
    maxiter : int
        Most iterations after the two ends [-].

    Raises
    ------
    hingeless.errors.BracketError
        (a ValueError) When f(low) and f(high) have the same sign, where
        :func:`scipy.optimize.brentq` raises ValueError.
    hingeless.errors.ConvergenceError
        (a RuntimeError) When it does not converge in ``maxiter`` iterations, where
        brentq raises RuntimeError; its ``theta`` is the last iterate.
    """
    xpre, xcur = float(low), float(high)
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    fpre = yield xpre
    fcur = yield xcur
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    if np.signbit(fpre) == np.signbit(fcur):
        raise BracketError("f(a) and f(b) must have different signs")
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and np.signbit(fpre) != np.signbit(fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # extrapolate
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):
                spre, scur = scur, stry  # a good short step
            else:
                spre, scur = sbis, sbis  # bisect
        else:
            spre, scur = sbis, sbis  # bisect
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = yield xcur
    raise ConvergenceError(f"Failed to converge after {maxiter} iterations, value is {xcur}",
                           theta=xcur, iterations=maxiter)


def brent_root(function: Callable[[float], float], low: float, high: float, *,
               xtol: float = 2e-12, rtol: float = 4 * np.finfo(float).eps,
               maxiter: int = 100) -> float:
    """The root of ``function`` in [low, high] by :func:`brent_steps`: the value
    ``scipy.optimize.brentq(function, low, high, xtol=xtol, rtol=rtol, maxiter=maxiter)``
    returns, bit for bit.

    Parameters
    ----------
    function : callable
        f(x), a float [-].
    low, high : float
        The bracket [unit of x].
    xtol, rtol, maxiter
        As in :func:`brent_steps` (brentq's defaults).

    Returns
    -------
    float
        The root [unit of x].
    """
    steps = brent_steps(low, high, xtol, rtol, maxiter)
    try:
        x = next(steps)
        while True:
            x = steps.send(float(function(x)))
    except StopIteration as done:
        return done.value
