"""Brent's method for a bracketed root, without scipy.optimize (0.1–0.3 s to import), and a
safeguarded Newton's method for a bracketed root whose derivative is known
(:func:`newton_steps`, the critical pitch's refinement).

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

__all__ = ["brent_steps", "brent_root", "newton_steps", "hermite_root"]


def _bracket_end(a: float, fa: float, b: float, fb: float) -> float | None:
    """The end of the bracket [a, b] where f is 0 (a first), None where neither is: the
    root finders' check of their bracket before the first iterate.

    Raises
    ------
    hingeless.errors.BracketError
        When f(a) and f(b) are nonzero and of one sign.
    """
    if fa == 0:
        return a
    if fb == 0:
        return b
    if np.signbit(fa) == np.signbit(fb):
        raise BracketError("f(a) and f(b) must have different signs")
    return None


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
    end = _bracket_end(xpre, fpre, xcur, fcur)
    if end is not None:
        return end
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


def hermite_root(low: float, f_low: float, d_low: float, high: float, f_high: float,
                 d_high: float):
    """The first root in [low, high] of the cubic Hermite interpolant of f through the
    values and derivatives at both ends, and the interpolant's derivative there; None when
    it has no real root inside (f_low and f_high of opposite signs make one likely, not
    certain, when a derivative is wild); None also when a value or derivative is not finite
    (a slope that could not be computed, NaN)."""
    if not np.all(np.isfinite([low, f_low, d_low, high, f_high, d_high])):
        return None
    width = high - low
    # H(t) = h00 f0 + h10 w d0 + h01 f1 + h11 w d1 on t in [0, 1], as a cubic in t.
    m0, m1 = width * d_low, width * d_high
    coefficients = (2.0 * f_low + m0 - 2.0 * f_high + m1,
                    -3.0 * f_low - 2.0 * m0 + 3.0 * f_high - m1, m0, f_low)
    roots = np.roots(coefficients)
    inside = sorted(r.real for r in roots if abs(r.imag) <= 1e-12 and 0.0 <= r.real <= 1.0)
    if not inside:
        return None
    t = inside[0]
    slope = (3.0 * coefficients[0] * t * t + 2.0 * coefficients[1] * t + m0) / width
    return low + t * width, slope


def newton_steps(low: float, high: float, f_low: float, f_high: float, xtol: float,
                 rtol: float, maxiter: int = 100):
    """Newton's method on a bracket, safeguarded, as a generator: yields ``("value", x)``
    (to be sent f(x)), ``("slope", x)`` (to be sent f'(x), at an x whose value it has) and
    first ``("slopes", (low, high))`` (to be sent (f'(low), f'(high))), returns the root.

    The first iterate is the first root of the cubic Hermite interpolant through the ends'
    values and derivatives (:func:`hermite_root`; the midpoint if it has none), the second
    a step from it with the interpolant's derivative there (a chord step: the derivative
    of the interpolant is that of f to a relative ~ width³); then Newton's. Every
    iterate stays inside the current bracket, which shrinks to the side of each new sign;
    a Newton step that leaves it, or follows one that did not halve |f|, is replaced by
    the bisection of the bracket. The root is taken at an evaluated x whose estimated
    distance to the root |f(x)/f'| is at most a quarter of ``xtol + rtol |x|`` (f' the
    exact derivative there, or before it is asked for, the derivative that predicted x:
    the interpolant's or the last iterate's), or at the better end of a bracket narrower
    than that tolerance (Brent's criterion).

    Parameters
    ----------
    low, high : float
        The bracket [unit of x].
    f_low, f_high : float
        f there, of opposite signs (a zero: that end is the root).
    xtol, rtol : float
        The tolerance ``xtol + rtol |x|`` on the root [unit of x], [-], as
        :func:`brent_steps`'.
    maxiter : int
        Most evaluations of f after the ends [-].

    Raises
    ------
    hingeless.errors.BracketError
        When f_low and f_high have the same sign.
    hingeless.errors.ConvergenceError
        When it does not converge in ``maxiter`` evaluations.
    """
    a, fa, b, fb = float(low), float(f_low), float(high), float(f_high)
    end = _bracket_end(a, fa, b, fb)
    if end is not None:
        return end

    def tolerance(x):
        return xtol + rtol * abs(x)

    da, db = yield "slopes", (a, b)
    guess = hermite_root(a, fa, da, b, fb, db)
    x, predicted = ((0.5 * (a + b), None) if guess is None or not a < guess[0] < b
                    else guess)
    previous = None  # |f| of the last iterate
    chord = guess is not None  # the interpolant's derivative not used for a step yet
    for _ in range(maxiter):
        fx = yield "value", x
        if fx == 0:
            return x
        if np.signbit(fx) == np.signbit(fa):
            a, fa = x, fx
        else:
            b, fb = x, fx
        if predicted is not None and predicted != 0 \
                and abs(fx / predicted) <= 0.25 * tolerance(x):
            return x
        if b - a <= tolerance(x):
            return a if abs(fa) <= abs(fb) else b
        if chord and predicted is not None and predicted != 0:
            # The interpolant's derivative (relative error ~ width³) makes as good a step
            # from its own root as the exact one would: one chord step, then exact slopes.
            chord, step = False, x - fx / predicted
            if a < step < b:
                x, previous = step, abs(fx)
                continue
        dx = yield "slope", x
        if not np.isfinite(dx):  # no slope (NaN, ±inf: |f/f'| = 0 is no estimate): bisect
            dx = 0.0
        if dx != 0 and abs(fx / dx) <= 0.25 * tolerance(x):
            return x
        step = x - fx / dx if dx != 0 else None
        stalled = previous is not None and abs(fx) > 0.5 * previous
        previous = abs(fx)
        if step is None or stalled or not a < step < b:
            x, predicted, previous = 0.5 * (a + b), None, None  # bisect
        else:
            x, predicted = step, dx
    raise ConvergenceError(f"Failed to converge after {maxiter} iterations, value is {x}",
                           theta=x, iterations=maxiter)
