"""Independent reference solutions used by the tests (not the package's code paths)."""

import numpy as np
from scipy.linalg import eigh_tridiagonal

# Wright, Smith, Thresher & Wang (1982), rotating uniform cantilever, flap:
# ω̄ = ω sqrt(m R⁴/EI) against ν = Ω sqrt(m R⁴/EI). Also Hodges & Rutkowski (1981).
WRIGHT_FLAP = {
    0: (3.51602, 22.03449, 61.69721),
    2: (4.13732, 22.61492, 62.27318),
    4: (5.58500, 24.27335, 63.96676),
    6: (7.36037, 26.80908, 66.68391),
    8: (9.25684, 29.99538, 70.29296),
    10: (11.20233, 33.64037, 74.64929),
    12: (13.17015, 37.60311, 79.61448),
}


def torsion_frequencies_fd(kappa, inertia, trapeze, propeller, count=3, cells=4000):
    """Torsion frequencies of -[(κ + trapeze·μ²(1-x²)/2) φ']' + propeller·φ = μ² ω² φ.

    Clamped at x = 0, free at x = 1; second-order finite volumes on two grids and one
    Richardson extrapolation (error O(h⁴)). ``inertia`` is μ², ``propeller`` the coefficient
    of φ (μ² p cos 2θ) [-]. Returns ω [per rev].
    """

    def solve(n):
        h = 1.0 / n
        nodes = np.arange(1, n + 1) * h  # unknowns at x_1..x_n (x_0 = 0 clamped)
        half = (np.arange(n) + 0.5) * h  # faces between x_{i-1} and x_i
        a = kappa + trapeze * inertia * 0.5 * (1 - half**2)
        mass = np.full(n, h)
        mass[-1] = 0.5 * h  # free end: half cell
        diag = np.empty(n)
        diag[:-1] = (a[:-1] + a[1:]) / h
        diag[-1] = a[-1] / h
        diag = diag + propeller * mass
        off = -a[1:] / h
        # symmetric generalized problem K x = ω² μ² M x with diagonal M
        s = 1 / np.sqrt(mass * inertia)
        values = eigh_tridiagonal(diag * s * s, off * s[:-1] * s[1:], select="i",
                                  select_range=(0, count - 1))[0]
        return np.sqrt(values)

    coarse, fine = solve(cells), solve(2 * cells)
    return (4 * fine**2 - coarse**2) ** 0.5 / np.sqrt(3)


def _ritz(stiffness, in_plane, terms):
    """The Rayleigh–Ritz eigenproblem of :func:`rotating_beam_frequencies`: squared
    frequencies, eigenvectors (columns) and the Legendre polynomials of the trial functions."""
    from numpy.polynomial.legendre import Legendre, leggauss
    from scipy.linalg import eigh

    nodes, weights = leggauss(2 * terms + 8)
    x, weights = 0.5 * (nodes + 1), 0.5 * weights
    legendre = [Legendre.basis(k, domain=[0, 1]) for k in range(terms)]
    p0, p1, p2 = (np.array([p.deriv(m)(x) if m else p(x) for p in legendre]) for m in range(3))
    value = x**2 * p0  # φ = x²P, φ′ = 2xP + x²P′, φ″ = 2P + 4xP′ + x²P″
    slope = 2 * x * p0 + x**2 * p1
    curvature = 2 * p0 + 4 * x * p1 + x**2 * p2
    tension = 0.5 * (1 - x**2)
    stiff = (stiffness * (curvature * weights) @ curvature.T
             + (slope * weights * tension) @ slope.T)
    mass = (value * weights) @ value.T
    if in_plane:
        stiff = stiff - mass
    squares, vectors = eigh(stiff, mass)
    return squares, vectors, legendre


def rotating_beam_frequencies(stiffness, count=3, in_plane=False, terms=16):
    """Rotating uniform cantilever (no precone), Rayleigh–Ritz in polynomials.

    Λ w'''' − ((1−x²)/2 · w')' − [in plane: w] = ω² w, clamped at 0, free at 1. Trial
    functions x²·P_k(2x−1), k = 0…terms−1 (shifted Legendre; not the package's cantilever
    modes), integrals by Gauss–Legendre quadrature, exact for these polynomial integrands.
    An upper bound that converges spectrally. Returns ω [per rev].
    """
    return np.sqrt(_ritz(stiffness, in_plane, terms)[0][:count])


def rotating_beam_modes(stiffness, x, count=3, in_plane=False, terms=16):
    """The Rayleigh–Ritz solution of :func:`rotating_beam_frequencies` with its mode shapes.

    Returns ω [per rev], shape (count,), and the shapes at the stations ``x``, shape
    (count, len(x)), each scaled so that its largest |value| on ``x`` is +1.
    """
    squares, vectors, legendre = _ritz(stiffness, in_plane, terms)
    x = np.asarray(x, dtype=float)
    trial = x**2 * np.array([p(x) for p in legendre])
    shapes = (vectors[:, :count].T @ trial)
    peak = shapes[np.arange(count), np.argmax(np.abs(shapes), axis=1)]
    return np.sqrt(squares[:count]), shapes / peak[:, None]
