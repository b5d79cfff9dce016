"""Linear stability about the equilibrium: eigenvalues, labels, critical pitch.

M, C and K are the exact derivatives of the residual at the equilibrium
(:meth:`hingeless.equations.BladeEquations.linearize`); the eigenvalues s = σ + iω of the
first-order system are given per rev. Conventions (``docs/theory.md``, "Conventions"):
frequency ω = Im s ≥ 0 [per rev], decay rate −σ [per rev], damping ratio ζ = −σ/|s|.
Each root is labelled ``"lag"``, ``"flap"`` or ``"torsion"`` by the direction that holds
the largest share of its kinetic energy (structural mass); a root whose largest share is
below :data:`MIXED_THRESHOLD` is flagged as mixed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from .equations import DIRECTIONS, BladeEquations
from .equilibrium import Equilibrium, continuation_path, solve_equilibria
from .errors import ConvergenceError, ParameterError

__all__ = [
    "lowest_block_mode",
    "MIXED_THRESHOLD",
    "Root",
    "Stability",
    "analyze",
    "eigen_analysis",
    "CriticalPitch",
    "critical_pitch",
]

MIXED_THRESHOLD = 0.7
"""A root whose dominant kinetic-energy fraction is below this is flagged ``mixed``."""

UNSTABLE_TOLERANCE = 1e-9
"""Real parts above this count as unstable [per rev]; in vacuo roots sit at ±1e-14."""


@dataclass(frozen=True)
class Root:
    """One eigenvalue of the linearized blade (one per conjugate pair).

    Attributes
    ----------
    real : float
        σ, real part of s [per rev]; positive is unstable.
    imag : float
        ω, imaginary part of s, ≥ 0 [per rev].
    label : str
        ``"lag"``, ``"flap"`` or ``"torsion"``.
    fractions : dict
        Kinetic-energy fraction in each direction [-], summing to 1.
    mixed : bool
        True when no direction holds at least :data:`MIXED_THRESHOLD` of the energy.
    """

    real: float
    imag: float
    label: str
    fractions: dict
    mixed: bool

    @property
    def frequency(self) -> float:
        """Damped frequency ω = Im s [per rev]."""
        return self.imag

    @property
    def decay_rate(self) -> float:
        """Decay rate −σ [per rev]; negative when unstable."""
        return -self.real

    @property
    def damping_ratio(self) -> float:
        """Damping ratio −σ/|s| [-]."""
        modulus = np.hypot(self.real, self.imag)
        return float(-self.real / modulus) if modulus > 0 else 0.0

    def to_dict(self) -> dict:
        """JSON-ready record (the ``stability --json`` contract)."""
        return {
            "real": self.real, "imag": self.imag, "frequency": self.frequency,
            "damping_ratio": self.damping_ratio, "label": self.label,
            "fractions": dict(self.fractions), "mixed": self.mixed,
        }


@dataclass(frozen=True)
class Stability:
    """Linear stability about one equilibrium.

    Attributes
    ----------
    equilibrium : Equilibrium
        The state linearized about.
    mass, damping, stiffness : ndarray, shape (n, n)
        M, C, K [-].
    eigenvalues : ndarray of complex, shape (k,)
        One root per conjugate pair (Im ≥ 0), least damped first [per rev].
    modes : ndarray of complex, shape (n, k)
        Generalized-coordinate part of each eigenvector, unit kinetic-energy norm.
    fractions : ndarray, shape (k, 3)
        Kinetic-energy fractions in (lag, flap, torsion) [-].
    roots : tuple of Root
        The same roots as records.
    """

    equilibrium: Equilibrium
    mass: np.ndarray = field(repr=False)
    damping: np.ndarray = field(repr=False)
    stiffness: np.ndarray = field(repr=False)
    eigenvalues: np.ndarray = field(repr=False)
    modes: np.ndarray = field(repr=False)
    fractions: np.ndarray = field(repr=False)
    roots: tuple = field(repr=False)
    static_jacobian: np.ndarray | None = field(default=None, repr=False)
    """Exact Jacobian of the static problem in (q, λ) at the equilibrium (for continuation)."""
    tangent: np.ndarray | None = field(default=None, repr=False)
    """Exact dz/dθ of the equilibrium path z = (q, λ) (for the Hermite predictor)."""

    @property
    def theta(self) -> float:
        """Collective pitch [rad]."""
        return self.equilibrium.theta

    @property
    def least_stable(self) -> Root:
        """The root with the largest real part."""
        return self.roots[0]

    @property
    def stable(self) -> bool:
        """True when every real part is at most :data:`UNSTABLE_TOLERANCE`."""
        return self.least_stable.real <= UNSTABLE_TOLERANCE

    def by_frequency(self) -> list:
        """Roots in ascending frequency."""
        return sorted(self.roots, key=lambda r: (r.imag, r.real))

    def state_matrix(self) -> np.ndarray:
        """First-order state matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]] of x = (q, q̇)."""
        return state_matrix(self.mass, self.damping, self.stiffness)


def state_matrix(mass, damping, stiffness) -> np.ndarray:
    """First-order state matrix of M q̈ + C q̇ + K q = 0."""
    n = mass.shape[0]
    lower = -np.linalg.solve(mass, np.hstack([stiffness, damping]))
    return np.block([[np.zeros((n, n)), np.eye(n)], [lower]])


def lowest_block_mode(mass, stiffness, index):
    """Lowest undamped mode of the block ``index`` of M q̈ + K q = 0 (other coordinates held).

    Returns
    -------
    omega_squared : float
        Smallest eigenvalue of M⁻¹K on the block [per rev²].
    vector : ndarray
        Its (real) eigenvector on the block.
    """
    block = np.ix_(index, index)
    values, vectors = np.linalg.eig(np.linalg.solve(mass[block], stiffness[block]))
    lowest = int(np.argmin(values.real))
    return float(values[lowest].real), np.real(vectors[:, lowest])


def eigen_analysis(mass, damping, stiffness, structural_mass, directions):
    """Eigenvalues, eigenvectors and kinetic-energy fractions of M q̈ + C q̇ + K q = 0.

    Parameters
    ----------
    mass, damping, stiffness : ndarray, shape (n, n)
    structural_mass : ndarray, shape (n,)
        Diagonal structural mass of the coordinates, for the energy fractions.
    directions : ndarray of str, shape (n,)
        Direction of each coordinate.

    Returns
    -------
    eigenvalues : ndarray, shape (k,)
        One per conjugate pair (Im ≥ 0; real roots each kept), largest real part first.
    modes : ndarray, shape (n, k)
    fractions : ndarray, shape (k, 3)
    """
    n = mass.shape[0]
    values, vectors = np.linalg.eig(state_matrix(mass, damping, stiffness))
    scale = np.maximum(np.abs(values), 1.0)
    keep = values.imag >= -1e-10 * scale
    # A real root appears once; a complex pair keeps its upper member only.
    values, vectors = values[keep], vectors[:n, keep]
    energy = structural_mass[:, None] * np.abs(vectors) ** 2
    fractions = np.stack(
        [energy[directions == d].sum(axis=0) for d in DIRECTIONS], axis=1
    )
    total = fractions.sum(axis=1, keepdims=True)
    fractions = fractions / total
    vectors = vectors / np.sqrt(total[:, 0])
    order = np.lexsort((values.imag, -values.real))
    return values[order], vectors[:, order], fractions[order]


def linear_analysis(equations: BladeEquations, equilibrium: Equilibrium, *,
                    tangent: bool = False):
    """Linearization, eigen-analysis and static Jacobian at an equilibrium (no records).

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
    tangent : bool
        Also return the path tangent dz/dθ = −J⁻¹ ∂(R, inflow row)/∂θ (same jet pass).

    Returns
    -------
    mass, damping, stiffness : ndarray
    eigenvalues, modes, fractions : ndarray
        As :func:`eigen_analysis`.
    static_jacobian : ndarray
        Exact Jacobian J of the static problem in (q, λ), for continuation.
    tangent : ndarray, shape (n + 1,)
        Only with ``tangent``.
    """
    q, theta, lam = equilibrium.coordinates, equilibrium.theta, equilibrium.inflow
    lin = equations.linearization(q, theta, lam, with_theta=True)
    mass, damping, stiffness = lin.mass[0], lin.damping[0], lin.stiffness[0]
    values, modes, fractions = eigen_analysis(
        mass, damping, stiffness, equations.structural_mass, equations.directions
    )
    jacobians, dtheta = equations.static_jacobians(lin, lam)
    jacobian = jacobians[0]
    if not tangent:
        return mass, damping, stiffness, values, modes, fractions, jacobian
    return (mass, damping, stiffness, values, modes, fractions, jacobian,
            path_tangent(jacobian, dtheta[0]))


def path_tangent(jacobian, dtheta):
    """dz/dθ = −J⁻¹ ∂F/∂θ of the static problem F(z, θ) = 0 (None if J is singular)."""
    try:
        return -np.linalg.solve(jacobian, dtheta)
    except np.linalg.LinAlgError:
        return None


def analyze(equations: BladeEquations, equilibrium: Equilibrium) -> Stability:
    """Linearize about an equilibrium and solve the eigenproblem.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium

    Returns
    -------
    Stability
    """
    mass, damping, stiffness, values, modes, fractions, jacobian, tangent = linear_analysis(
        equations, equilibrium, tangent=True
    )
    roots = []
    for value, frac in zip(values, fractions):
        top = int(np.argmax(frac))
        roots.append(Root(
            real=float(value.real), imag=float(max(value.imag, 0.0)), label=DIRECTIONS[top],
            fractions={d: float(f) for d, f in zip(DIRECTIONS, frac)},
            mixed=bool(frac[top] < MIXED_THRESHOLD),
        ))
    return Stability(
        equilibrium=equilibrium, mass=mass, damping=damping, stiffness=stiffness,
        eigenvalues=values, modes=modes, fractions=fractions, roots=tuple(roots),
        static_jacobian=jacobian, tangent=tangent,
    )


def continue_equilibrium(equations: BladeEquations, theta: float, history) -> Equilibrium:
    """Equilibrium at θ continued from up to three solved neighbours, oldest first.

    The neighbours are any objects with ``theta``, ``equilibrium`` and ``static_jacobian``
    (and optionally ``tangent``; a :class:`Stability`, for example). The start is the
    cubic Hermite extrapolation through the last two solutions and their exact tangents
    (Lagrange through the solutions where tangents are missing) and their static Jacobian
    extrapolated linearly in θ (see ``_newton``).
    """
    jacobian = None
    if history:
        jacobian = history[-1].static_jacobian
        if len(history) > 1 and history[-1].theta != history[-2].theta:
            ratio = (theta - history[-1].theta) / (history[-1].theta - history[-2].theta)
            jacobian = jacobian + ratio * (jacobian - history[-2].static_jacobian)
    return solve_equilibria(
        equations, [theta], history=[st.equilibrium for st in history], jacobian=jacobian,
        tangents=[getattr(st, "tangent", None) for st in history],
    )[0]


def sweep(equations: BladeEquations, thetas, *, start: Stability | None = None,
          history=None) -> list:
    """Equilibrium and stability along a sequence of pitch angles, by continuation.

    Each Newton solve starts from a polynomial extrapolation of the last solutions and the
    exact static Jacobian of the last linearization, so a point costs about one
    linearization, one eigen-analysis and a few residual evaluations.

    Parameters
    ----------
    equations : BladeEquations
    thetas : sequence of float
        Pitch angles in the order to visit them [rad].
    start : Stability, optional
        A solved neighbour to continue from.
    history : list of Stability, optional
        Up to three solved neighbours, oldest first (instead of ``start``).

    Returns
    -------
    list of Stability
    """
    out = []
    if history is None:
        history = [] if start is None else [start]
    history = list(history)[-3:]
    for theta in np.atleast_1d(np.asarray(thetas, dtype=float)):
        result = analyze(equations, continue_equilibrium(equations, theta, history))
        out.append(result)
        history = (history + [result])[-3:]
    return out


@dataclass(frozen=True)
class CriticalPitch:
    """The lowest collective pitch at which a root crosses into instability.

    Attributes
    ----------
    theta_crit : float or None
        Critical (flutter) pitch [rad]; None when no root crosses Re s = 0 in the range.
    label : str or None
        Direction of the crossing root.
    frequency : float or None
        Its frequency at the crossing [per rev].
    search_range : tuple of float
        (start, stop) of the pitch range searched [rad].
    unstable_at_start : tuple of Root
        Roots already unstable at the start of the range (they do not define θ_crit).
    stability : Stability or None
        The analysis at ``theta_crit``.
    evaluations : int
        Equilibrium + eigen-analyses performed.
    """

    theta_crit: float | None
    label: str | None
    frequency: float | None
    search_range: tuple
    unstable_at_start: tuple = ()
    stability: Stability | None = field(default=None, repr=False)
    evaluations: int = 0

    def to_dict(self) -> dict:
        """JSON-ready record (the ``flutter --json`` contract)."""
        out = {"theta_crit": self.theta_crit, "label": self.label, "frequency": self.frequency}
        if self.theta_crit is None:
            out["range"] = list(self.search_range)
        if self.unstable_at_start:
            out["unstable_at_start"] = [
                {"label": r.label, "frequency": r.frequency, "real": r.real}
                for r in self.unstable_at_start
            ]
        return out


def match_roots(previous: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Index into ``current`` of the root that continues each root of ``previous``.

    Optimal assignment on the distance in the complex plane (small pitch steps); roots that
    appear or vanish (a pair turning real) are matched to the nearest one left.
    """
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(previous[:, None] - current[None, :])
    rows, cols = linear_sum_assignment(cost)
    index = np.argmin(cost, axis=1)
    index[rows] = cols
    return index


def critical_pitch(equations: BladeEquations, start: float = 0.0, stop: float = 0.6, *,
                   step: float = 0.01, tolerance: float = 1e-8) -> CriticalPitch:
    """Critical (flutter) pitch: the first θ in [start, stop] where a root crosses Re s = 0.

    The range is scanned with continuation in steps of at most ``step``; roots are followed
    from step to step by optimal assignment in the complex plane. The first root whose real
    part goes from ≤ 0 to > 0 defines the bracket, which Brent's method refines on that root's
    real part (equilibrium re-solved from the bracketing solutions) to ``tolerance``. Roots
    that are already unstable at ``start`` are reported, not used.

    Parameters
    ----------
    equations : BladeEquations
    start, stop : float
        Pitch range [rad], start < stop.
    step : float
        Largest scan step [rad].
    tolerance : float
        Absolute tolerance on θ_crit [rad].

    Returns
    -------
    CriticalPitch
    """
    if not (np.isfinite(start) and np.isfinite(stop) and stop > start):
        raise ParameterError(f"theta range must have start < stop, got {start:g}:{stop:g}")
    count = int(np.ceil((stop - start) / step)) + 1
    thetas = np.linspace(start, stop, count)
    # Reach the start of the range by continuation from the undeformed blade at θ = 0.
    first = sweep(equations, continuation_path([start])[0])[-1]
    evaluations = 1
    at_start = tuple(r for r in first.roots if r.real > UNSTABLE_TOLERANCE)
    was_unstable = first.eigenvalues.real > UNSTABLE_TOLERANCE
    before = first
    recent = [first]
    bracket = None
    for theta in thetas[1:]:
        now = sweep(equations, [theta], history=recent)[0]
        recent = (recent + [now])[-3:]
        evaluations += 1
        index = match_roots(before.eigenvalues, now.eigenvalues)
        crossing = [
            k for k, j in enumerate(index)
            if not was_unstable[k] and before.eigenvalues[k].real <= UNSTABLE_TOLERANCE
            and now.eigenvalues[j].real > UNSTABLE_TOLERANCE
        ]
        if crossing:
            k = max(crossing, key=lambda k: now.eigenvalues[index[k]].real)
            bracket = (before, now, before.eigenvalues[k], now.eigenvalues[index[k]])
            break
        carried = np.zeros(len(now.eigenvalues), dtype=bool)
        carried[index] = was_unstable  # each root's flag follows it to its continuation
        was_unstable = carried
        before = now
    if bracket is None:
        return CriticalPitch(None, None, None, (float(start), float(stop)),
                             unstable_at_start=at_start, evaluations=evaluations)

    low, high, s_low, s_high = bracket
    # The bracket ends are solved already: Brent's first two evaluations come from here.
    cache = {low.theta: (low, int(np.argmin(np.abs(low.eigenvalues - s_low)))),
             high.theta: (high, int(np.argmin(np.abs(high.eigenvalues - s_high))))}

    def tracked_real(theta):
        nonlocal evaluations
        if theta in cache:
            res, j = cache[theta]
            return res.eigenvalues[j].real
        near = low if abs(theta - low.theta) <= abs(theta - high.theta) else high
        res = sweep(equations, [theta], start=near)[0]
        evaluations += 1
        fraction = (theta - low.theta) / (high.theta - low.theta)
        predicted = s_low + fraction * (s_high - s_low)
        j = int(np.argmin(np.abs(res.eigenvalues - predicted)))
        cache[theta] = (res, j)
        return res.eigenvalues[j].real

    if s_low.real >= 0.0:
        # A neutral root (|Re s| below the tolerance) that turns unstable at once.
        theta_crit = low.theta
    else:
        theta_crit = brentq(tracked_real, low.theta, high.theta, xtol=tolerance,
                            rtol=4 * np.finfo(float).eps, maxiter=100)
    tracked_real(theta_crit)
    at, j = cache[theta_crit]
    root = at.roots[j]
    return CriticalPitch(
        theta_crit=float(theta_crit), label=root.label, frequency=root.frequency,
        search_range=(float(start), float(stop)), unstable_at_start=at_start, stability=at,
        evaluations=evaluations,
    )
