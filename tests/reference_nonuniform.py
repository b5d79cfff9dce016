"""An independent Rayleigh–Ritz reference for the in-vacuo frequencies of a nonuniform blade
with a root cutout at θ = 0, without precone.

Independent of the package's modal machinery: a polynomial basis s²P_k(2s − 1) (bending) and sP_k(2s − 1)
(torsion), s = (x − e)/(1 − e), P_k Legendre, k < K (clamped at x = e), integrals by 40-point Gauss–Legendre quadrature on each interval between stations,
where the linearly interpolated properties are linear and every integrand a polynomial (exact); the centrifugal tension
T(x) = ∫_x^1 m ξ dξ integrated in closed form on each interval. At θ = 0 and zero deflection
flap, lag and torsion decouple (docs/theory.md §16.1), so each is a symmetric eigenproblem:

* flap:    ½∫EI_f w″² + ½∫T w′²,                 kinetic ½∫m ẇ²
* lag:     ½∫EI_l v″² + ½∫T v′² − ½∫m v²,       kinetic ½∫m v̇²
* torsion: ½∫(GJ + k_A² T) φ′² + ½∫m(k_m2² − k_m1²) φ², kinetic ½∫m k_m² φ̇²

(nondimensional: m by m_ref, stiffnesses by m_ref Ω² R⁴, lengths by R, frequencies per rev).
Rotation can be switched off (``rotating=False``) for the nonrotating cantilever.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg


def _interp(blade, name):
    table = blade.sections
    r = np.asarray(table.r)
    values = np.asarray(getattr(table, name))
    return lambda x: float(np.interp(x, r, values))


def _tension(blade):
    """T(x) = ∫_x^1 m ξ dξ for the piecewise-linear m, exactly."""
    table = blade.sections
    r, m = np.asarray(table.r), np.asarray(table.mass)

    def piece(a, b):  # ∫_a^b m ξ dξ with m linear on [a, b] inside one interval
        ma, mb = np.interp(a, r, m), np.interp(b, r, m)
        slope = (mb - ma) / (b - a)
        c0 = ma - slope * a
        return c0 * (b * b - a * a) / 2 + slope * (b**3 - a**3) / 3

    def tension(x):
        points = [x] + [s for s in r if s > x] + ([1.0] if r[-1] < 1.0 else [])
        points = sorted(set(points))
        return sum(piece(a, b) for a, b in zip(points[:-1], points[1:]))

    return tension


def frequencies(blade, direction, count=4, order=14, rotating=True):
    """The lowest ``count`` frequencies [per rev] of ``direction`` ('flap', 'lag', 'torsion')."""
    e = blade.root_cutout
    table = blade.sections
    breaks = sorted(set([e] + [s for s in table.r if e < s < 1.0] + [1.0]))
    mass = _interp(blade, "mass")
    tension = _tension(blade) if rotating else (lambda x: 0.0)
    spin = 1.0 if rotating else 0.0
    mu2 = blade.gyration_radius**2
    if direction == "torsion":
        powers = np.arange(1, order)
        stiffness_field = _interp(blade, "torsion_stiffness")
        radius_a = _interp(blade, "tension_radius")
        k1, k2, k_m = (_interp(blade, n) for n in ("mass_radius_flap", "mass_radius_lag",
                                                   "mass_radius"))

        def elastic(x):
            return (blade.kappa * stiffness_field(x)
                    + mu2 * blade.trapeze_ratio * radius_a(x) ** 2 * tension(x))

        def potential(x):
            return spin * mu2 * mass(x) * (k2(x) ** 2 - k1(x) ** 2)

        def inertia(x):
            return mu2 * mass(x) * k_m(x) ** 2

        derivative = 1
    else:
        powers = np.arange(2, order + 2)
        name, scale = (("flap_stiffness", blade.lambda_flap) if direction == "flap"
                       else ("lag_stiffness", blade.lambda_lag))
        stiffness_field = _interp(blade, name)

        def elastic(x):
            return scale * stiffness_field(x)

        def potential(x):
            return -spin * mass(x) if direction == "lag" else 0.0

        inertia = mass
        derivative = 2

    length = 1.0 - e
    legendre = [np.polynomial.legendre.Legendre.basis(k) for k in range(len(powers))]
    derivatives = [(P, P.deriv(1), P.deriv(2)) for P in legendre]

    def basis(k, x, d):
        # s^{p0} P_k(2s − 1), s = (x − e)/L, p0 = 2 (bending) or 1 (torsion): clamped at e.
        s_ = (x - e) / length
        t = 2.0 * s_ - 1.0
        P, P1, P2 = (float(f(t)) for f in derivatives[k])
        if derivative == 2:  # bending
            if d == 0:
                return s_ * s_ * P
            if d == 1:
                return (2.0 * s_ * P + 2.0 * s_ * s_ * P1) / length
            return (2.0 * P + 8.0 * s_ * P1 + 4.0 * s_ * s_ * P2) / length**2
        if d == 0:
            return s_ * P
        return (P + 2.0 * s_ * P1) / length

    # On each interval between stations every integrand is a polynomial (the properties are
    # linear there, T cubic): Gauss–Legendre with 40 points per interval is exact to rounding.
    t, wt = np.polynomial.legendre.leggauss(40)
    xs, ws = [], []
    for a, b in zip(breaks[:-1], breaks[1:]):
        xs.append(0.5 * (a + b) + 0.5 * (b - a) * t)
        ws.append(0.5 * (b - a) * wt)
    xs, ws = np.concatenate(xs), np.concatenate(ws)
    n = len(powers)
    table = {d: np.array([[basis(k, x, d) for x in xs] for k in range(n)])
             for d in range(derivative + 1)}
    fields = {name: np.array([f(x) for x in xs]) for name, f in
              (("elastic", elastic), ("potential", potential), ("inertia", inertia),
               ("tension", tension))}
    D = table[derivative]
    K = (D * (fields["elastic"] * ws)) @ D.T
    if derivative == 2:
        K += (table[1] * (fields["tension"] * ws)) @ table[1].T
    K += (table[0] * (fields["potential"] * ws)) @ table[0].T
    M = (table[0] * (fields["inertia"] * ws)) @ table[0].T
    values = scipy.linalg.eigh(K, M, eigvals_only=True)
    return np.sqrt(values[:count])
