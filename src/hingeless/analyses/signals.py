"""Damped sinusoids fitted to a sampled signal (the decay rates and frequencies of a time
response): :func:`fit_damped_sinusoids` and its result :class:`DampedSinusoids`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DampedSinusoids", "fit_damped_sinusoids"]


# --------------------------------------------------------------------------- fitting


@dataclass(frozen=True)
class DampedSinusoids:
    """A signal fitted as a sum of complex exponentials :math:`\\sum_k a_k e^{s_k t}`.

    Attributes
    ----------
    exponents : ndarray of complex, shape (m,)
        s_k = σ_k + iω_k, one per conjugate pair (ω ≥ 0), largest amplitude first
        [1/unit of time; per rev when time is ψ].
    amplitudes : ndarray, shape (m,)
        Real amplitude of each component at t = start (2|a_k| for a pair) [signal units].
    phases : ndarray, shape (m,)
        Phase of each component at t = start [rad].
    residual : float
        RMS misfit divided by the RMS of the signal [-].
    start : float
        Time origin of the amplitudes [time units].
    """

    exponents: np.ndarray
    amplitudes: np.ndarray
    phases: np.ndarray
    residual: float
    start: float

    def dominant(self, minimum_frequency: float = 0.0) -> complex:
        """The exponent of the largest-amplitude component with ω ≥ ``minimum_frequency``."""
        for s in self.exponents:
            if s.imag >= minimum_frequency:
                return complex(s)
        raise ValueError(f"no component with frequency >= {minimum_frequency:g}")

    def evaluate(self, time) -> np.ndarray:
        """The fitted signal at ``time``."""
        t = np.asarray(time, dtype=float) - self.start
        out = np.zeros_like(t)
        for s, a, p in zip(self.exponents, self.amplitudes, self.phases):
            if abs(s.imag) > 0:
                out = out + a * np.exp(s.real * t) * np.cos(s.imag * t + p)
            else:
                out = out + a * np.exp(s.real * t) * np.cos(p)
        return out


def fit_damped_sinusoids(time, signal, order: int | None = None, *,
                         threshold: float = 1e-7) -> DampedSinusoids:
    """Fit a uniformly sampled signal with damped sinusoids by the matrix-pencil method.

    The signal (offset included: a constant is the exponent s = 0) is written
    :math:`y_j = \\sum_k a_k z_k^j`, :math:`z_k = e^{s_k\\Delta t}`. The poles z_k are the
    eigenvalues of the pencil of the Hankel matrix of the data, truncated to the ``order``
    largest singular values (Hua & Sarkar 1990); the amplitudes follow by linear least
    squares. Frequencies above the Nyquist limit π/Δt alias; sample finely enough.

    Parameters
    ----------
    time : array_like, shape (k,)
        Uniformly spaced times.
    signal : array_like, shape (k,)
        Real samples.
    order : int, optional
        Number of complex exponentials (a damped sinusoid counts two, a constant one);
        default: the singular values above ``threshold`` times the largest.
    threshold : float
        Relative singular-value cut when ``order`` is not given.

    Returns
    -------
    DampedSinusoids
    """
    t = np.asarray(time, dtype=float)
    y = np.asarray(signal, dtype=float)
    if t.ndim != 1 or t.shape != y.shape or t.size < 8:
        raise ValueError("time and signal must be 1-D arrays of the same length >= 8")
    dt = (t[-1] - t[0]) / (t.size - 1)
    if not np.allclose(np.diff(t), dt, rtol=1e-6, atol=0):
        raise ValueError("time must be uniformly spaced")
    count = y.size
    pencil = count // 3
    hankel = np.lib.stride_tricks.sliding_window_view(y, pencil + 1)
    _, singular, vh = np.linalg.svd(hankel, full_matrices=False)
    if order is None:
        order = int(np.sum(singular > threshold * singular[0]))
    order = max(1, min(order, pencil))
    v = vh[:order].conj().T
    poles = np.linalg.eigvals(np.linalg.pinv(v[:-1]) @ v[1:])
    exponents = np.log(poles.astype(complex)) / dt
    basis = np.exp(np.outer(t - t[0], exponents))
    coefficients, *_ = np.linalg.lstsq(basis, y.astype(complex), rcond=None)
    fitted = (basis @ coefficients).real
    scale = float(np.sqrt(np.mean(y * y))) or 1.0
    residual = float(np.sqrt(np.mean((fitted - y) ** 2)) / scale)
    # One record per conjugate pair (ω ≥ 0); real exponents kept as they are.
    keep = exponents.imag >= -1e-12 * np.maximum(1.0, np.abs(exponents))
    s, a = exponents[keep], coefficients[keep]
    pair = np.abs(s.imag) > 1e-9 * np.maximum(1.0, np.abs(s))
    amplitude = np.where(pair, 2.0 * np.abs(a), np.abs(a))
    phase = np.angle(a)
    order_index = np.argsort(-amplitude)
    return DampedSinusoids(
        exponents=s[order_index], amplitudes=amplitude[order_index],
        phases=phase[order_index], residual=residual, start=float(t[0]),
    )
