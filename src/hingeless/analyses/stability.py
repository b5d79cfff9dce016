"""Linear stability about the equilibrium: eigenvalues, labels, critical pitch.

M, C and K are the exact derivatives of the residual at the equilibrium
(:meth:`hingeless.model.equations.BladeEquations.linearize`); the eigenvalues s = σ + iω of the
first-order system are given per rev. Conventions (``docs/theory.md``, "Conventions"):
frequency ω = Im s ≥ 0 [per rev], decay rate −σ [per rev], damping ratio ζ = −σ/|s|.
:func:`analyze` labels each root ``"lag"``, ``"flap"`` or ``"torsion"`` by the direction
that holds the largest share of its kinetic energy (structural mass); a root whose largest
share is below :data:`MIXED_THRESHOLD` is flagged as mixed. :func:`label_roots` (used by
every output: ``hingeless.analyses.analysis``, the command line, the critical pitch, sweeps, the
report) names each root by the in-vacuo mode it continues from instead (``"torsion 1"``),
keeping the largest-share direction as ``dominant`` and the shares as ``fractions``.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field

import numpy as np

from ..model.equations import DIRECTIONS, BladeEquations
from .equilibrium import Equilibrium, continuation_path, solve_equilibria
from ..errors import ConvergenceError, ParameterError
from ..validation import check_segments

__all__ = [
    "lowest_block_mode",
    "MIXED_THRESHOLD",
    "Root",
    "Stability",
    "analyze",
    "eigen_analysis",
    "eigen_parts",
    "inflow_perturbation",
    "CriticalPitch",
    "critical_pitch",
    "label_roots",
    "carry_names",
    "vacuum_names",
    "scan_crossing",
    "critical_steps",
    "critical_result",
    "light_step",
    "root_order",
    "equal_root_order",
    "LightAnalysis",
    "answer_step",
    "label_roots_steps",
    "critical_result_steps",
    "stability_record",
    "MAX_STRIDE",
    "match_roots",
    "predict_roots",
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
        ``"lag"``, ``"flap"`` or ``"torsion"``: the direction of the in-vacuo mode the root
        continues from (:func:`label_roots`); on the plain records of :func:`analyze`, the
        direction with the largest share of the kinetic energy.
    fractions : dict
        Kinetic-energy fraction in each direction [-], summing to 1.
    mixed : bool
        True when no direction holds at least :data:`MIXED_THRESHOLD` of the energy.
    name : str or None
        The in-vacuo mode the root continues from, e.g. ``"torsion 1"`` (set by
        :func:`label_roots`).
    dominant : str or None
        The direction with the largest share of the kinetic energy (set by
        :func:`label_roots`).
    vacuum_frequency : float or None
        Frequency of that in-vacuo mode at θ = 0 [per rev].
    """

    real: float
    imag: float
    label: str
    fractions: dict
    mixed: bool
    name: str | None = None
    dominant: str | None = None
    vacuum_frequency: float | None = None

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
            "real": self.real, "frequency": self.frequency,
            "damping_ratio": self.damping_ratio, "label": self.label,
            "fractions": dict(self.fractions), "mixed": self.mixed,
            "name": self.name, "dominant": self.dominant if self.dominant else self.label,
            "vacuum_frequency": self.vacuum_frequency,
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
    inflow: InflowCoupling | None = field(default=None, repr=False)
    """The dynamic inflow state (``inflow_dynamics = "dynamic"``; its root is the last)."""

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
        """Roots in ascending frequency (then real part); the members of a double root,
        equal within rounding, by direction as in :func:`equal_root_order`."""
        roots = sorted(self.roots, key=lambda r: (r.imag, r.real))
        values = np.array([complex(r.real, r.imag) for r in roots])
        fractions = np.array([[r.fractions[d] for d in DIRECTIONS] for r in roots])
        return [roots[j] for j in equal_root_order(values, fractions)]

    def state_matrix(self) -> np.ndarray:
        """First-order state matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]] of x = (q, q̇) (with the
        dynamic inflow, of x = (q, q̇, δλ))."""
        return state_matrix(self.mass, self.damping, self.stiffness, self.inflow)


INFLOW_APPARENT_MASS = 8.0 / (3.0 * np.pi)
"""Pitt–Peters apparent mass of the uniform inflow, 8/(3π) in ψ and ΩR (docs/theory.md
§8.4); read at each analysis, so a test may scale it."""


@dataclass(frozen=True)
class InflowCoupling:
    """The inflow perturbation of the linear analysis (docs/theory.md §8.4):
    M δq̈ + C δq̇ + K δq + r δλ = 0 and
    m_a δλ̇ + D δλ = T_q δq + T_q̇ δq̇ + T_q̈ δq̈, with D = V − T_λ, V = 4|λ₀|.

    Attributes
    ----------
    column : ndarray, shape (n,)
        r = ∂R/∂λ.
    coordinates, rates, accelerations : ndarray, shape (n,)
        T_q, T_q̇, T_q̈: derivatives of the strip-theory thrust coefficient.
    stiffness : float
        D = 4|λ₀| − T_λ [-].
    apparent_mass : float
        m_a [-].

    Notes
    -----
    The coupling of P points at once (``inflow_coupling(..., point=None)``, the lockstep
    of :mod:`hingeless.analyses.lockstep`) has a leading axis P on every field but
    ``apparent_mass``: ``column`` and the thrust derivatives (P, n), ``stiffness`` (P,);
    :func:`quasi_static_matrices` and :func:`state_matrix` take it with stacked M, C, K
    (:meth:`point` gives one point's).
    """

    column: np.ndarray
    coordinates: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    stiffness: float
    apparent_mass: float

    def point(self, p: int) -> InflowCoupling:
        """The coupling of point ``p`` of a stacked coupling (see Notes)."""
        return InflowCoupling(self.column[p], self.coordinates[p], self.rates[p],
                              self.accelerations[p], float(self.stiffness[p]),
                              self.apparent_mass)


def inflow_coupling(equations: BladeEquations, lin, thrust, inflow, point: int | None = 0):
    """The :class:`InflowCoupling` of point ``point`` of a linearization and its
    :class:`~hingeless.model.equations.Thrust` (None for ``inflow_dynamics = "frozen"`` or in
    vacuo); ``point=None``: of all its points, stacked (:class:`InflowCoupling`, Notes)."""
    if equations.options.inflow_dynamics == "frozen" or not equations.has_aero:
        return None
    t = thrust
    if point is None:
        return InflowCoupling(
            column=lin.inflow_column, coordinates=t.coordinates, rates=t.rates,
            accelerations=t.accelerations,
            stiffness=4.0 * np.abs(np.ravel(np.asarray(inflow, dtype=float))) - t.inflow,
            apparent_mass=float(INFLOW_APPARENT_MASS))
    return InflowCoupling(
        column=lin.inflow_column[point], coordinates=t.coordinates[point],
        rates=t.rates[point], accelerations=t.accelerations[point],
        stiffness=float(4.0 * abs(float(np.ravel(inflow)[point])) - t.inflow[point]),
        apparent_mass=float(INFLOW_APPARENT_MASS))


def quasi_static_matrices(mass, damping, stiffness, coupling: InflowCoupling):
    """M, C, K with δλ = (T_q δq + T_q̇ δq̇ + T_q̈ δq̈)/D substituted: rank-one updates by
    the column r = ∂R/∂λ (of one point, or of P points: M, C, K (P, n, n) with a stacked
    coupling)."""
    r = coupling.column[..., :, None] / np.asarray(coupling.stiffness)[..., None, None]
    return (mass + r * coupling.accelerations[..., None, :],
            damping + r * coupling.rates[..., None, :],
            stiffness + r * coupling.coordinates[..., None, :])


def state_matrix(mass, damping, stiffness, inflow: InflowCoupling | None = None) -> np.ndarray:
    """First-order state matrix of M q̈ + C q̇ + K q = 0, x = (q, q̇); with ``inflow`` (the
    dynamic inflow), of x = (q, q̇, δλ) with the Pitt–Peters row, δq̈ eliminated.

    M, C, K may have a leading batch axis (P, n, n) (with ``inflow`` a stacked
    :class:`InflowCoupling`): the P state matrices, (P, 2n, 2n) or (P, 2n + 1, 2n + 1).
    """
    mass = np.asarray(mass)
    n = mass.shape[-1]
    batch = mass.shape[:-2]
    if inflow is None:
        lower = -np.linalg.solve(mass, np.concatenate([stiffness, damping], axis=-1))
        a = np.zeros(batch + (2 * n, 2 * n))
        a[..., :n, n:] = np.eye(n)
        a[..., n:, :] = lower
        return a
    lower = -np.linalg.solve(mass, np.concatenate(
        [stiffness, damping, inflow.column[..., :, None]], axis=-1))
    a = np.zeros(batch + (2 * n + 1, 2 * n + 1))
    a[..., :n, n:2 * n] = np.eye(n)
    a[..., n:2 * n, :] = lower
    accelerations = inflow.accelerations
    row = accelerations @ lower if not batch else (accelerations[..., None, :] @ lower)[..., 0, :]
    row[..., :n] += inflow.coordinates
    row[..., n:2 * n] += inflow.rates
    row[..., 2 * n] -= inflow.stiffness
    a[..., 2 * n, :] = row / np.asarray(inflow.apparent_mass)[..., None]
    return a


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


def eigen_analysis(mass, damping, stiffness, structural_mass, directions, inflow=None):
    """Eigenvalues, eigenvectors and kinetic-energy fractions of M q̈ + C q̇ + K q = 0.

    Parameters
    ----------
    mass, damping, stiffness : ndarray, shape (n, n)
    structural_mass : ndarray, shape (n,) or (n, n)
        Structural mass of the coordinates, for the energy fractions: its diagonal, or the
        full matrix M_s (a blade with a section table), whose direction blocks split
        x^H M_s x into the lag, flap and torsion shares.
    directions : ndarray of str, shape (n,)
        Direction of each coordinate.
    inflow : InflowCoupling, optional
        The dynamic inflow state (``inflow_dynamics = "dynamic"``): one more root, the
        ``inflow`` root, placed last (the root whose eigenvector has the largest inflow
        component); its energy fractions are those of its structural part.

    Returns
    -------
    eigenvalues : ndarray, shape (k,)
        One per conjugate pair (Im ≥ 0; real roots each kept), largest real part first
        (the inflow root, if any, last).
    modes : ndarray, shape (n, k)
        The structural part of each eigenvector.
    fractions : ndarray, shape (k, 3)
    """
    values, vectors = np.linalg.eig(state_matrix(mass, damping, stiffness, inflow))
    return eigen_parts(values, vectors, mass.shape[0], structural_mass, directions,
                       inflow is not None)


def eigen_parts(values, vectors, n, structural_mass, directions, inflow_state=False):
    """What :func:`eigen_analysis` makes of the eigenvalues and eigenvectors of one state
    matrix (the lockstep's stacked ``eig`` gives them for many,
    :func:`hingeless.analyses.lockstep.stacked_eigen_analysis`).

    Parameters
    ----------
    values : ndarray, shape (m,)
    vectors : ndarray, shape (m, m)
        Of the state matrix, m = 2n or 2n + 1 (``inflow_state``: the last state δλ).
    n : int
        Coordinates.
    structural_mass, directions
        As :func:`eigen_analysis`.
    inflow_state : bool
        The dynamic inflow state is the last state.

    Returns
    -------
    eigenvalues, modes, fractions
        As :func:`eigen_analysis`.
    """
    keep, order = root_order(values, vectors[2 * n] if inflow_state else None)
    values, vectors = values[keep], vectors[:n, keep]
    if np.ndim(structural_mass) == 2:
        energy = (np.conj(vectors) * (structural_mass @ vectors)).real
    else:
        energy = structural_mass[:, None] * np.abs(vectors) ** 2
    fractions = np.stack(
        [energy[directions == d].sum(axis=0) for d in DIRECTIONS], axis=1
    )
    total = fractions.sum(axis=1, keepdims=True)
    if inflow_state:
        total = np.where(total > 0.0, total, 1.0)  # a pure inflow root (in vacuo)
    fractions = fractions / total
    vectors = vectors / np.sqrt(total[:, 0])
    order = order[equal_root_order(values[order], fractions[order], inflow_state)]
    return values[order], vectors[:, order], fractions[order]


def equal_root_order(values, fractions, inflow_last=False):
    """Order among equal roots, which :func:`root_order` leaves to rounding.

    Roots that :func:`root_order` puts next to each other and that are equal within
    rounding, |s_a − s_b| ≤ 1e-11 max(|s|, 1) (a double root: the rigid blade in vacuo with
    equal flap and lag frequencies), come out of ``eig`` in either order and with real and
    imaginary parts that differ in the last bits either way, so their order would follow the
    machine's BLAS. They are put in the order of their dominant direction
    (:data:`~hingeless.model.equations.DIRECTIONS`: lag, flap, torsion), and otherwise
    keep their order.

    Parameters
    ----------
    values : ndarray of complex, shape (k,)
        Roots in :func:`root_order`'s order.
    fractions : ndarray, shape (k, 3)
        Their energy fractions, in that order.
    inflow_last : bool
        The last root is the inflow root and stays last.

    Returns
    -------
    ndarray of int, shape (k,)
        Permutation of ``values`` (the identity when no two roots are equal).
    """
    count = len(values) - (1 if inflow_last else 0)
    index = np.arange(len(values))
    if count < 2:
        return index
    head = values[:count]
    equal = np.abs(np.diff(head)) <= 1e-11 * np.maximum(np.abs(head[1:]), 1.0)
    if not equal.any():
        return index
    dominant = np.argmax(fractions[:count], axis=1)
    start = 0
    for j in range(1, count + 1):  # runs of equal neighbours
        if j == count or not equal[j - 1]:
            if j - start > 1:
                run = index[start:j]
                index[start:j] = run[np.argsort(dominant[run], kind="stable")]
            start = j
    return index


def kept_roots(values):
    """The roots of a state matrix that :func:`root_order` keeps: one per conjugate pair
    (Im s ≥ −1e-10 max(|s|, 1), the upper member; a real root once). ``values`` of one
    matrix (m,) or of a stack (P, m); a boolean array of that shape."""
    values = np.asarray(values)
    return values.imag >= -1e-10 * np.maximum(np.abs(values), 1.0)


def root_order(values, inflow_component=None):
    """The one rule that keeps and orders the roots of a state matrix.

    One root per conjugate pair is kept (Im s ≥ −1e-10 max(|s|, 1): the upper member; a
    real root once); the kept roots are ordered largest real part first, then by
    ascending imaginary part (a real part within rounding of zero, |Re s| ≤ 1e-11
    max(|s|, 1), counts as zero: undamped roots in vacuo go by frequency, not by the
    sign of their rounding); with the dynamic inflow state, the root whose eigenvector
    has the largest inflow component is put last.

    Parameters
    ----------
    values : ndarray of complex, shape (m,) or (P, m)
        Eigenvalues of one state matrix, or of a stack.
    inflow_component : ndarray, shape like ``values``, optional
        Each eigenvector's inflow component (dynamic inflow only; per row for a stack).

    Returns
    -------
    keep : ndarray of bool, shape like ``values``
    order : ndarray of int, shape (k,) or (P, k)
        Order of the kept roots (indices into ``values[keep]``, per row for a stack: all
        rows must keep as many roots).
    """
    values = np.asarray(values)
    scale = np.maximum(np.abs(values), 1.0)
    keep = kept_roots(values)
    real = np.where(np.abs(values.real) <= 1e-11 * scale, 0.0, values.real)
    if values.ndim == 1:
        kept = values[keep]
        order = np.lexsort((kept.imag, -real[keep]))
        if inflow_component is not None:
            last = int(np.argmax(np.abs(np.asarray(inflow_component)[keep])))
            order = np.append(order[order != last], last)
        return keep, order
    rows = values.shape[0]
    count = int(keep[0].sum())
    kept = values[keep].reshape(rows, count)
    # np.lexsort((imag, -real)) row by row: a stable sort on the secondary key, then on
    # the primary one.
    first = np.argsort(kept.imag, axis=1, kind="stable")
    real = real[keep].reshape(rows, count)
    second = np.argsort(-np.take_along_axis(real, first, axis=1), axis=1, kind="stable")
    order = np.take_along_axis(first, second, axis=1)
    if inflow_component is not None:  # the one-row rule, row by row
        share = np.abs(np.asarray(inflow_component)[keep]).reshape(rows, count)
        last = np.argmax(share, axis=1)
        others = order[order != last[:, None]].reshape(rows, count - 1)
        order = np.concatenate([others, last[:, None]], axis=1)
    return keep, order


def has_inflow_root(equations: BladeEquations) -> bool:
    """True when the analysis carries the dynamic inflow state (its root last)."""
    return equations.options.inflow_dynamics == "dynamic"


def _linear_parts(equations: BladeEquations, equilibrium: Equilibrium):
    """Jet linearization at an equilibrium with the inflow perturbation of the options:
    (lin, mass, damping, stiffness, coupling); M, C, K folded for "quasi-static",
    coupling the dynamic inflow state (else None)."""
    q, theta, lam = equilibrium.coordinates, equilibrium.theta, equilibrium.inflow
    if equations.options.inflow_dynamics == "frozen":
        lin, thrust = equations.linearization(q, theta, lam, with_theta=True), None
    else:
        lin, thrust = equations.thrust_linearization(q, theta, lam, with_theta=True)
    return (lin,) + inflow_perturbation(equations, lin, thrust, lam)


def inflow_perturbation(equations: BladeEquations, lin, thrust, inflow, point: int | None = 0):
    """M, C, K and the inflow coupling of the options' inflow perturbation at point
    ``point`` of a linearization: M, C, K folded for ``"quasi-static"``
    (:func:`quasi_static_matrices`, coupling None), the coupling of the dynamic inflow
    state for ``"dynamic"`` (uncoupled in vacuo), the plain M, C, K for ``"frozen"``.

    Parameters
    ----------
    equations : BladeEquations
        Their options and ``has_aero`` decide (a lockstep stack's are its points').
    lin : Linearization
    thrust : Thrust or None
        From the same jet pass (``BladeEquations.thrust_linearization``;
        None for ``"frozen"``).
    inflow : float or ndarray, shape (P,)
        The equilibrium inflow λ₀ of each point [ΩR].
    point : int or None
        The point; None: all P points at once (M, C, K (P, n, n), a stacked
        :class:`InflowCoupling`), the lockstep's (:mod:`hingeless.analyses.lockstep`).

    Returns
    -------
    mass, damping, stiffness : ndarray
    coupling : InflowCoupling or None
    """
    mode = equations.options.inflow_dynamics
    if point is None:
        mass, damping, stiffness = lin.mass, lin.damping, lin.stiffness
    else:
        mass, damping, stiffness = lin.mass[point], lin.damping[point], lin.stiffness[point]
    coupling = inflow_coupling(equations, lin, thrust, inflow, point)
    if mode == "quasi-static" and coupling is not None:
        mass, damping, stiffness = quasi_static_matrices(mass, damping, stiffness, coupling)
        coupling = None
    if mode == "dynamic" and coupling is None:  # in vacuo: the inflow state is uncoupled
        zero = np.zeros(mass.shape[:-1])
        if point is None:
            stiff = 4.0 * np.abs(np.ravel(np.asarray(inflow, dtype=float)))
        else:
            stiff = 4.0 * abs(float(np.ravel(inflow)[point]))
        coupling = InflowCoupling(zero, zero, zero, zero, stiff, float(INFLOW_APPARENT_MASS))
    return mass, damping, stiffness, coupling


def linear_analysis(equations: BladeEquations, equilibrium: Equilibrium, *,
                    tangent: bool = False, _with_coupling: bool = False):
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
    lam = equilibrium.inflow
    lin, mass, damping, stiffness, coupling = _linear_parts(equations, equilibrium)
    values, modes, fractions = eigen_analysis(
        mass, damping, stiffness, equations.energy_metric, equations.directions, coupling
    )
    jacobians, dtheta = equations.static_jacobians(lin, lam)
    jacobian = jacobians[0]
    out = (mass, damping, stiffness, values, modes, fractions, jacobian)
    if tangent:
        out = out + (path_tangent(jacobian, dtheta[0]),)
    return out + (coupling,) if _with_coupling else out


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
    (mass, damping, stiffness, values, modes, fractions, jacobian, tangent,
     coupling) = linear_analysis(equations, equilibrium, tangent=True, _with_coupling=True)
    return stability_record(equations, equilibrium, mass, damping, stiffness, values, modes,
                            fractions, jacobian, tangent, coupling)


def stability_record(equations, equilibrium, mass, damping, stiffness, values, modes,
                     fractions, jacobian, tangent, coupling=None) -> Stability:
    """The :class:`Stability` of :func:`analyze` from its parts (:func:`linear_analysis`'s
    arrays): the roots labelled by their largest kinetic-energy share."""
    roots = []
    for value, frac in zip(values, fractions):
        top = int(np.argmax(frac))
        roots.append(Root(
            real=float(value.real), imag=float(max(value.imag, 0.0)), label=DIRECTIONS[top],
            fractions={d: float(f) for d, f in zip(DIRECTIONS, frac)},
            mixed=bool(frac[top] < MIXED_THRESHOLD),
        ))
    if has_inflow_root(equations):
        confidence = inflow_label_confidence(state_matrix(mass, damping, stiffness,
                                                          coupling))
        roots[-1] = _inflow_root(roots[-1], confidence < INFLOW_LABEL_CONFIDENCE)
    return Stability(
        equilibrium=equilibrium, mass=mass, damping=damping, stiffness=stiffness,
        eigenvalues=values, modes=modes, fractions=fractions, roots=tuple(roots),
        static_jacobian=jacobian, tangent=tangent, inflow=coupling,
    )


INFLOW_LABEL_CONFIDENCE = 0.5
"""Below this :func:`inflow_label_confidence` the inflow root is flagged ``mixed`` [-]."""


def inflow_label_confidence(matrix) -> float:
    """How clearly one root is the inflow state's: 1 − s₂/s₁ of the two largest δλ
    components |v_λ| of the unit eigenvectors of the (2n + 1)-state matrix (one per
    conjugate pair) [-]. Near 1 the inflow root stands apart; near 0 (it has coalesced with
    a structural root, or two roots share the inflow state alike) the choice of the root
    named ``inflow`` is arbitrary."""
    values, vectors = np.linalg.eig(matrix)
    keep = kept_roots(values)
    share = np.sort(np.abs(vectors[-1, keep]))[::-1]
    if share.size < 2 or share[0] == 0.0:
        return 1.0
    return float(1.0 - share[1] / share[0])


def _inflow_root(root, ambiguous: bool = False):
    """The dynamic inflow state's root, named ``inflow``; ``mixed`` when the label is
    ambiguous (:func:`inflow_label_confidence` below :data:`INFLOW_LABEL_CONFIDENCE`)."""
    from dataclasses import replace

    return replace(root, label="inflow", name="inflow", mixed=bool(ambiguous),
                   dominant=root.dominant or root.label)


def _structural(stability: Stability) -> Stability:
    """The analysis without its inflow root (the last), for the naming of the others."""
    from dataclasses import replace

    return replace(stability, eigenvalues=stability.eigenvalues[:-1],
                   modes=stability.modes[:, :-1], fractions=stability.fractions[:-1],
                   roots=stability.roots[:-1])


def _with_inflow(named: Stability, original: Stability) -> Stability:
    """``named`` (the structural roots of ``original``, named) with ``original``'s inflow
    root appended again."""
    from dataclasses import replace

    root = original.roots[-1]
    dominant = root.dominant if root.label == "inflow" and root.dominant else \
        DIRECTIONS[int(np.argmax([root.fractions[d] for d in DIRECTIONS]))]
    root = replace(root, label="inflow", name="inflow", dominant=dominant)
    return replace(named, eigenvalues=original.eigenvalues, modes=original.modes,
                   fractions=original.fractions, roots=tuple(named.roots) + (root,))


def continue_equilibrium(equations: BladeEquations, theta: float, history, *,
                         jacobian_order: int = 1) -> Equilibrium:
    """Equilibrium at θ continued from up to three solved neighbours, oldest first.

    The neighbours are any objects with ``theta``, ``equilibrium`` and ``static_jacobian``
    (and optionally ``tangent``; a :class:`Stability`, for example). The start is the
    cubic Hermite extrapolation through the last two solutions and their exact tangents
    (Lagrange through the solutions where tangents are missing) and their static Jacobian
    extrapolated in θ (:func:`predict_jacobian`, linearly by default; see ``_newton``).
    """
    return solve_equilibria(
        equations, [theta], history=[st.equilibrium for st in history],
        jacobian=predict_jacobian(theta, history, jacobian_order),
        tangents=[getattr(st, "tangent", None) for st in history],
    )[0]


def predict_jacobian(theta: float, history, order: int = 1):
    """The static Jacobian at θ extrapolated from the neighbours' (oldest first): Lagrange
    through the last ``order + 1`` of them with distinct pitches (order 1: linear through
    the last two; order 2: quadratic through the last three, where there are three),
    the last one's alone with one; None with none."""
    if not history:
        return None
    jacobian = history[-1].static_jacobian
    if order >= 2 and len(history) >= 3 and len({st.theta for st in history[-3:]}) == 3:
        points = history[-3:]
        out = 0.0
        for i, a in enumerate(points):
            weight = 1.0
            for j, b in enumerate(points):
                if j != i:
                    weight *= (theta - b.theta) / (a.theta - b.theta)
            out = out + weight * a.static_jacobian
        return out
    if len(history) > 1 and history[-1].theta != history[-2].theta:
        ratio = (theta - history[-1].theta) / (history[-1].theta - history[-2].theta)
        jacobian = jacobian + ratio * (jacobian - history[-2].static_jacobian)
    return jacobian


def sweep(equations: BladeEquations, thetas, *, start: Stability | None = None,
          history=None, segments: int | None = None) -> list:
    """Equilibrium and stability along a sequence of pitch angles, by continuation.

    Each Newton solve starts from a polynomial extrapolation of the last solutions and the
    exact static Jacobian of the last linearization, so a point costs about one
    linearization, one eigen-analysis and a few residual evaluations. A long sweep is cut
    into segments carried in lockstep, each segment checked to continue the one before it
    (:func:`hingeless.analyses.lockstep.segment_sweep`): the same records to Newton's
    tolerance, at a fraction of the cost.

    Parameters
    ----------
    equations : BladeEquations
    thetas : sequence of float
        Pitch angles in the order to visit them [rad].
    start : Stability, optional
        A solved neighbour to continue from.
    history : list of Stability, optional
        Up to three solved neighbours, oldest first (instead of ``start``).
    segments : int, optional
        Segments to cut the sweep into (1: point after point); by default about one per
        six points (:func:`hingeless.analyses.lockstep.segment_count`).

    Returns
    -------
    list of Stability

    Raises
    ------
    ConvergenceError
        Where a step fails (after the step halving of :func:`continue_equilibrium`); its
        ``reached`` holds the records solved before it, in the order of ``thetas``.
    """
    out = []
    if history is None:
        history = [] if start is None else [start]
    history = list(history)[-3:]
    thetas = np.atleast_1d(np.asarray(thetas, dtype=float))
    # The batched analyses import this module: imported when called.
    from .lockstep import segment_count, segment_sweep

    segments = check_segments(segments)
    if segments is None:
        segments = segment_count(equations, len(thetas))
    if segments > 1:
        return segment_sweep(equations, thetas, history, segments)
    for theta in thetas:
        try:
            result = analyze(equations, continue_equilibrium(equations, theta, history))
        except ConvergenceError as error:
            error.reached = out
            raise
        out.append(result)
        history = (history + [result])[-3:]
    return out


LOCK_STEP = 1.0
"""Largest Lock-number step of the continuation from vacuum that names the roots [-]."""


def _lock_path(lock_number: float) -> np.ndarray:
    """Lock numbers from 0 to ``lock_number`` in equal steps of at most :data:`LOCK_STEP`
    (at least four)."""
    count = max(4, int(np.ceil(lock_number / LOCK_STEP - 1e-9)))
    return np.linspace(0.0, lock_number, count + 1)


def vacuum_names(equations: BladeEquations, equilibrium: Equilibrium, eigenvalues, modes,
                 fractions):
    """Name each root by the in-vacuo mode it continues from.

    The roots at the equilibrium are continued from the blade in vacuo at the same θ,
    raising the Lock number from 0 to the blade's in steps of at most :data:`LOCK_STEP`
    (equilibrium re-solved at each step from the last), and followed with the
    mode tracker (:func:`hingeless.analyses.tracking.track_branches`: mass-weighted MAC with
    optimal assignment and linearly predicted eigenvalues). The in-vacuo modes are named
    by their dominant direction, numbered in ascending frequency in each direction
    (``flap 1``, ``lag 1``, ``flap 2``, ``torsion 1``, ...). A root that continues no
    in-vacuo mode (the second real root of a pair that damping split in two) is named
    after the mode of its sibling, e.g. ``"flap 1 (2nd real)"``.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
        The equilibrium the roots belong to.
    eigenvalues, modes, fractions : ndarray
        As :func:`eigen_analysis` at that equilibrium.

    Returns
    -------
    names : list of str
    labels : list of str
        Direction of each root's in-vacuo mode.
    vacuum_frequencies : list of float
        Its frequency in vacuo [per rev] (NaN for a root without one).
    """
    return drive(_vacuum_names_steps(equations, equilibrium, eigenvalues, modes, fractions),
                 answer_step)


def _vacuum_names_steps(equations, equilibrium, eigenvalues, modes, fractions):
    """:func:`vacuum_names` as a generator of analysis requests (:func:`answer_step`)."""
    eigenvalues = np.asarray(eigenvalues)
    if has_inflow_root(equations):  # the inflow root (last) is named "inflow"
        names, labels, frequencies = yield from _structural_names_steps(
            equations, equilibrium, eigenvalues[:-1], np.asarray(modes)[:, :-1],
            np.asarray(fractions)[:-1], strip=True)
        return names + ["inflow"], labels + ["inflow"], frequencies + [float("nan")]
    return (yield from _structural_names_steps(equations, equilibrium, eigenvalues, modes,
                                               fractions))


def answer_step(request):
    """The single-point answer to an analysis request of the naming and θ_crit
    generators (a batch of them is answered together by
    :func:`hingeless.analyses.lockstep.answer_steps`).

    Requests are tuples:

    * ``("step", equations, theta, history)``: the continuation step
      ``analyze(equations, continue_equilibrium(equations, theta, history))`` → Stability;
    * ``("analyze", equations, equilibrium)``: ``analyze(equations, equilibrium)`` →
      Stability;
    * ``("lock", equations, theta, guess, jacobian)``: a step of the Lock-number
      continuation from vacuum: Newton from the equilibrium ``guess`` with ``jacobian``
      (None: exact), or if that fails the continuation in θ from 0, and the linear
      analysis there → (equilibrium, eigenvalues, modes, fractions, static Jacobian);
    * ``("light", equations, theta, history)``: :func:`light_step` → LightAnalysis.
    """
    kind, equations = request[0], request[1]
    if kind == "step":
        return analyze(equations, continue_equilibrium(equations, *request[2:]))
    if kind == "analyze":
        return analyze(equations, request[2])
    if kind == "light":
        return light_step(equations, *request[2:])
    if kind == "lock":
        from .equilibrium import solve_equilibrium

        theta, guess, jacobian = request[2:]
        try:  # Newton from the last solution, with its Jacobian to start
            state = solve_equilibrium(equations, theta, guess, jacobian=jacobian)
        except ConvergenceError:
            state = solve_equilibria(equations, continuation_path([theta])[0])[-1]
        _, _, _, values, vectors, shares, jacobian = linear_analysis(equations, state)
        return state, values, vectors, shares, jacobian
    raise ValueError(f"internal: unknown analysis request {kind!r}")


def _vacuum_names(equations, equilibrium, eigenvalues, modes, fractions, strip=False):
    """:func:`vacuum_names` of the structural roots (``strip``: drop each Lock step's
    inflow root, the last)."""
    return drive(_structural_names_steps(equations, equilibrium, eigenvalues, modes,
                                         fractions, strip), answer_step)


def _structural_names_steps(equations, equilibrium, eigenvalues, modes, fractions,
                            strip=False):
    """:func:`_vacuum_names` as a generator of analysis requests."""
    from dataclasses import replace

    from .tracking import track_branches

    gamma = float(equations.blade.lock_number)
    steps = [(equations, equilibrium, eigenvalues, modes, fractions)]
    if gamma > 0.0:
        rigid = getattr(equations, "rigid_frequencies", None) if equations.rigid else None
        guess, jacobian = equilibrium, None
        for value in _lock_path(gamma)[-2::-1]:
            eqs = BladeEquations(replace(equations.blade, lock_number=float(value)),
                                 equations.options, rigid_frequencies=rigid)
            state, values, vectors, shares, jacobian = yield (
                "lock", eqs, equilibrium.theta, guess, jacobian)
            if strip:
                values, vectors, shares = values[:-1], vectors[:, :-1], shares[:-1]
            steps.append((eqs, state, values, vectors, shares))
            guess = state
        steps.reverse()  # from vacuum up to the blade's Lock number
    gammas = [float(st[0].blade.lock_number) for st in steps]
    tracked = track_branches([st[2] for st in steps], [st[3] for st in steps], gammas,
                             weights=equations.structural_mass)
    vacuum_values, vacuum_fractions = steps[0][2], steps[0][4]
    index0 = tracked.index[0]
    count = {d: 0 for d in DIRECTIONS}
    branch_names, branch_labels, branch_freq = [], [], []
    for b in range(tracked.branches):  # branches 0.. are the vacuum roots, by frequency
        if b < len(index0) and index0[b] >= 0:
            direction = DIRECTIONS[int(np.argmax(vacuum_fractions[index0[b]]))]
            count[direction] += 1
            branch_names.append(f"{direction} {count[direction]}")
            branch_labels.append(direction)
            branch_freq.append(float(abs(vacuum_values[index0[b]].imag)))
        else:
            branch_names.append(None)
            branch_labels.append(None)
            branch_freq.append(float("nan"))
    # Branches born on the way (a pair split into two real roots): named after the branch
    # whose root at the birth step is the nearest real one.
    for b in range(tracked.branches):
        if branch_names[b] is not None:
            continue
        born = int(np.flatnonzero(tracked.index[:, b] >= 0)[0])
        values = steps[born][2]
        mine = values[tracked.index[born, b]]
        best, sibling = np.inf, None
        for other in range(tracked.branches):
            j = tracked.index[born, other]
            if other == b or j < 0 or branch_names[other] is None:
                continue
            distance = abs(values[j] - mine)
            if distance < best:
                best, sibling = distance, other
        if sibling is None:
            direction = DIRECTIONS[int(np.argmax(steps[born][4][tracked.index[born, b]]))]
            branch_names[b], branch_labels[b] = f"{direction} (new root)", direction
        else:
            branch_names[b] = f"{branch_names[sibling]} (2nd real)"
            branch_labels[b] = branch_labels[sibling]
            branch_freq[b] = branch_freq[sibling]
    last = tracked.index[-1]
    names = [None] * len(eigenvalues)
    labels = [None] * len(eigenvalues)
    frequencies = [float("nan")] * len(eigenvalues)
    for b, j in enumerate(last):
        if j >= 0:
            names[j], labels[j], frequencies[j] = branch_names[b], branch_labels[b], \
                branch_freq[b]
    fractions = np.asarray(fractions)
    for j in range(len(eigenvalues)):  # never happens with a complete tracking
        if names[j] is None:
            labels[j] = DIRECTIONS[int(np.argmax(fractions[j]))]
            names[j] = f"{labels[j]} (new root)"
    return names, labels, frequencies


def _label_direct_structural_steps(equations, stability):
    """:func:`_label_direct` of an analysis whose inflow root is stripped already (a
    generator of analysis requests)."""
    from dataclasses import replace

    names, labels, frequencies = yield from _structural_names_steps(
        equations, stability.equilibrium, stability.eigenvalues, stability.modes,
        stability.fractions, strip=has_inflow_root(equations))
    roots = tuple(
        replace(root, label=label, name=name, dominant=root.label,
                vacuum_frequency=None if not np.isfinite(freq) else freq)
        for root, name, label, freq in zip(stability.roots, names, labels, frequencies))
    return replace(stability, roots=roots)


def _label_direct_steps(equations: BladeEquations, stability: Stability):
    """The analysis with its roots named by :func:`vacuum_names` at its own θ (a
    generator of analysis requests)."""
    from dataclasses import replace

    names, labels, frequencies = yield from _vacuum_names_steps(
        equations, stability.equilibrium, stability.eigenvalues, stability.modes,
        stability.fractions)
    roots = tuple(
        replace(root, label=label, name=name,
                dominant=root.dominant if root.label == "inflow" else root.label,
                vacuum_frequency=None if not np.isfinite(freq) else freq)
        for root, name, label, freq in zip(stability.roots, names, labels, frequencies))
    return replace(stability, roots=roots)


_ZERO_NAMES: dict = {}


def _named_at_zero_steps(equations: BladeEquations):
    """The analysis at θ = 0 (from the undeformed blade), its roots named from vacuum;
    cached per equations object (a generator of analysis requests)."""
    hit = _ZERO_NAMES.get(id(equations))
    if hit is not None and hit[0] is equations:
        return hit[1]
    zero = yield "step", equations, 0.0, ()
    named = yield from _label_direct_steps(equations, zero)
    if len(_ZERO_NAMES) >= 64:
        _ZERO_NAMES.clear()
    _ZERO_NAMES[id(equations)] = (equations, named)
    return named


def _transfer(named: Stability, target: Stability) -> Stability:
    """``target`` with the names of ``named``'s roots (the same roots, to rounding: paired
    by optimal assignment on the eigenvalues)."""
    from dataclasses import replace

    if target.inflow is not None and target.roots and target.roots[-1].label == "inflow":
        source = _structural(named) if named.inflow is not None else named
        return _with_inflow(_transfer(source, _structural(target)), target)

    from scipy.optimize import linear_sum_assignment

    a = np.array([complex(r.real, r.imag) for r in named.roots])
    b = np.array([complex(r.real, r.imag) for r in target.roots])
    rows, cols = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
    roots = list(target.roots)
    for i, j in zip(rows, cols):
        source = named.roots[i]
        roots[j] = replace(target.roots[j], label=source.label, name=source.name,
                           dominant=target.roots[j].dominant or target.roots[j].label,
                           vacuum_frequency=source.vacuum_frequency)
    for j, root in enumerate(roots):
        if root.name is None:  # a root without a partner: named where it is
            roots[j] = _label_direct_root(root)
    return replace(target, roots=tuple(roots))


def _label_direct_root(root):
    from dataclasses import replace

    return replace(root, name=f"{root.label} (new root)", dominant=root.label)


def carry_names(equations: BladeEquations, steps) -> list:
    """Name the roots of a continuation that starts at θ = 0 (``steps``: Stability along
    the path, ascending from θ = 0): named from vacuum at θ = 0, then carried step by step
    with the mode tracker (:func:`hingeless.analyses.tracking.track_branches`). A step where a root
    continues no named branch (a pair split into two real roots) is named from vacuum at
    its own θ."""
    return drive(_carry_names_steps(equations, steps), answer_step)


def _carry_names_steps(equations: BladeEquations, steps, last_only: bool = False):
    """:func:`carry_names` as a generator of analysis requests (``last_only``: only the
    last step named, returned alone in the list: what :func:`label_roots` needs; its names
    are the same, since each step's come from the first step's and the tracking)."""
    if has_inflow_root(equations):
        originals = list(steps)
        first = _transfer((yield from _named_at_zero_steps(equations)), steps[0])
        named = yield from _carry_structural_steps(equations, _structural(first),
                                                   [_structural(st) for st in steps],
                                                   last_only)
        originals = originals[-len(named):]
        return [_with_inflow(st, original) for st, original in zip(named, originals)]
    first = _transfer((yield from _named_at_zero_steps(equations)), steps[0])
    return (yield from _carry_structural_steps(equations, first, steps, last_only))


def _carry_structural_steps(equations, first, steps, last_only: bool = False):
    """:func:`carry_names` from the named first step ``first`` (a generator of analysis
    requests; ``last_only`` as :func:`_carry_names_steps`)."""
    from dataclasses import replace

    from .tracking import track_branches

    count = len(first.roots)
    tracked = track_branches([st.eigenvalues for st in steps], [st.modes for st in steps],
                             [st.theta for st in steps], weights=equations.structural_mass,
                             first_order=np.arange(count))
    out = [first]
    for k in range(max(1, len(steps) - 1) if last_only else 1, len(steps)):
        st, row = steps[k], tracked.index[k]
        if len(st.roots) != count or np.any(row[:count] < 0) or np.any(row[count:] >= 0):
            out.append((yield from _label_direct_structural_steps(equations, st)))
            continue
        roots = list(st.roots)
        for branch, j in enumerate(row[:count]):
            source = first.roots[branch]
            roots[j] = replace(st.roots[j], label=source.label, name=source.name,
                               dominant=st.roots[j].label,
                               vacuum_frequency=source.vacuum_frequency)
        out.append(replace(st, roots=tuple(roots)))
    return out[-1:] if last_only else out


def label_roots(equations: BladeEquations, stability: Stability) -> Stability:
    """The analysis with every root named by the in-vacuo mode it continues from.

    One naming for every output: the roots at θ = 0 are named by :func:`vacuum_names`
    (followed from Lock number 0 to the blade's), then followed along the continuation in
    θ from 0 to the analysis' θ (:func:`hingeless.analyses.equilibrium.continuation_path`, steps of
    at most 0.05 rad) with the mode tracker (:func:`carry_names`), as a sweep's branches
    are. ``label`` becomes the direction of that in-vacuo mode, ``name`` the mode (e.g.
    ``"torsion 1"``), ``vacuum_frequency`` its in-vacuo frequency at θ = 0; ``dominant``
    keeps the direction with the largest kinetic-energy share, ``fractions`` the shares.
    """
    return drive(label_roots_steps(equations, stability), answer_step)


def label_roots_steps(equations: BladeEquations, stability: Stability):
    """:func:`label_roots` as a generator of analysis requests (see :func:`answer_step`),
    so that the names of many points can be found in lockstep."""
    if stability.roots and stability.roots[0].name is not None:
        return stability
    path = continuation_path([stability.theta])[0]
    zero = yield from _named_at_zero_steps(equations)
    steps, history = [zero], [zero]
    for theta in path[1:]:  # stability.sweep(equations, path[1:], start=zero)
        result = yield "step", equations, float(theta), tuple(history)
        steps.append(result)
        history = (history + [result])[-3:]
    return _transfer((yield from _carry_names_steps(equations, steps, last_only=True))[-1],
                     stability)


@dataclass(frozen=True)
class CriticalPitch:
    """The lowest collective pitch at which a counted root is unstable.

    A root is *counted* when its frequency is in ``band`` and its real part is above
    ``min_growth`` (and above :data:`UNSTABLE_TOLERANCE`); by default every root is
    counted. A blade with a counted root already unstable at the start of the range is
    unstable there: ``theta_crit`` is the start and ``unstable_at_start`` lists the roots.

    Attributes
    ----------
    theta_crit : float or None
        Critical (flutter) pitch [rad]: the start of the range when a counted root is
        unstable there, else the first crossing of Re s = ``min_growth`` by a counted root;
        None when no counted root is unstable anywhere in the range.
    label : str or None
        Direction of the unstable root (at the start: the least stable counted one).
    frequency : float or None
        Its frequency at ``theta_crit`` [per rev].
    search_range : tuple of float
        (start, stop) of the pitch range searched [rad].
    unstable_at_start : tuple of Root
        Counted roots already unstable at the start of the range (``theta_crit`` is then
        the start).
    stability : Stability or None
        The analysis at ``theta_crit``.
    evaluations : int
        Equilibrium + eigen-analyses performed.
    band : tuple of float or None
        (low, high) frequency band of the counted roots [per rev]; None: all.
    min_growth : float
        Real parts up to this are not counted as unstable [per rev].
    excluded : tuple of (float, Root)
        Roots unstable (Re s > :data:`UNSTABLE_TOLERANCE`) that the filters excluded, each
        with the first pitch of the scan at which it was seen so [rad], up to
        ``theta_crit`` (or the end of the range).
    name : str or None
        The unstable root's name (its in-vacuo mode, e.g. ``"torsion 1"``).
    """

    theta_crit: float | None
    label: str | None
    frequency: float | None
    search_range: tuple
    unstable_at_start: tuple = ()
    stability: Stability | None = field(default=None, repr=False)
    evaluations: int = 0
    band: tuple | None = None
    min_growth: float = 0.0
    excluded: tuple = ()
    name: str | None = None

    @property
    def at_start(self) -> bool:
        """True when the blade is already unstable at the start of the range."""
        return bool(self.unstable_at_start)

    def to_dict(self) -> dict:
        """JSON-ready record (the ``flutter --json`` contract)."""
        out = {"theta_crit": self.theta_crit, "label": self.label, "frequency": self.frequency,
               "name": self.name}
        if self.theta_crit is None:
            out["range"] = list(self.search_range)
        if self.unstable_at_start:
            out["unstable_at_start"] = [_root_record(r) for r in self.unstable_at_start]
        out["filters"] = {"band": None if self.band is None else list(self.band),
                          "min_growth": self.min_growth}
        out["excluded"] = [dict(_root_record(r), theta=theta) for theta, r in self.excluded]
        return out


def _root_record(root) -> dict:
    record = {"label": root.label, "frequency": root.frequency, "real": root.real}
    for key in ("name", "dominant"):
        if getattr(root, key, None) is not None:
            record[key] = getattr(root, key)
    return record


def match_roots(previous: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Index into ``current`` of the root that continues each root of ``previous``.

    Optimal assignment on the distance in the complex plane (small pitch steps; pass the
    previous roots extrapolated to the current step, see :func:`predict_roots`); roots
    that appear or vanish (a pair turning real) are matched to the nearest one left.
    """
    from scipy.optimize import linear_sum_assignment

    cost = np.abs(previous[:, None] - current[None, :])
    rows, cols = linear_sum_assignment(cost)
    index = np.argmin(cost, axis=1)
    index[rows] = cols
    return index


def predict_roots(last, before, ratio):
    """Roots extrapolated linearly one step on: ``last + ratio * (last - before)``.

    ``before`` holds each root's value one step earlier (NaN where it has none; its last
    value is then the prediction); ``ratio`` is the new step over the old one.
    """
    last = np.asarray(last)
    trend = last + ratio * (last - np.asarray(before))
    return np.where(np.isfinite(trend), trend, last)


def _check_filters(band, min_growth):
    if band is not None:
        try:
            low, high = (float(v) for v in band)
        except (TypeError, ValueError):
            raise ParameterError(f"band must be (low, high) frequencies [per rev], got"
                                 f" {band!r}") from None
        if not (low >= 0.0 and high > low and not np.isnan(high)):
            raise ParameterError(f"band must have 0 <= low < high [per rev], got"
                                 f" {low:g}:{high:g}")
        band = (low, high)
    try:
        min_growth = float(min_growth)
    except (TypeError, ValueError):
        raise ParameterError(f"min_growth must be a number >= 0 [per rev], got"
                             f" {min_growth!r}") from None
    if not (np.isfinite(min_growth) and min_growth >= 0.0):
        raise ParameterError(f"min_growth must be a number >= 0 [per rev], got {min_growth!r}")
    return band, min_growth


def _margin(values, band, min_growth):
    """min(Re s − min_growth, ω − low, high − ω): positive exactly for the counted unstable
    roots (with the band, also continuous in θ, for Brent's method)."""
    values = np.asarray(values)
    margin = values.real - min_growth
    if band is not None:
        omega = np.abs(values.imag)
        margin = np.minimum(margin, np.minimum(omega - band[0], band[1] - omega))
    return margin


MAX_STRIDE = 5
"""Most grid steps of :func:`critical_pitch`'s scan in one step (see :func:`scan_crossing`)."""


def _stride(thetas, position, values, rates, max_stride):
    """Grid steps to the next scan point: the most (up to ``max_stride``) for which every
    root is stable now and, moving at twice its last rate, stays so up to the new point;
    one where any root is unstable, near Re s = 0 or without a known rate."""
    values = np.asarray(values)
    if max_stride <= 1 or not values.size or not np.isfinite(rates).all():
        return 1
    real = values.real
    if real.max() >= -UNSTABLE_TOLERANCE:
        return 1
    rising = 2.0 * np.maximum(rates, 0.0)
    # The longest first; a shorter stride is safe wherever a longer one is (the rates
    # taken are >= 0), so the first safe one is the answer.
    for stride in range(min(max_stride, len(thetas) - 1 - position), 1, -1):
        distance = thetas[position + stride] - thetas[position]
        if (real + distance * rising).max() < -UNSTABLE_TOLERANCE:
            return stride
    return 1


def scan_crossing(thetas, evaluate, *, band=None, min_growth=0.0, max_stride=1):
    """Scan the pitch steps for the first counted unstable root (the matching and
    bracketing of :func:`critical_pitch`, on any eigenvalue source).

    Parameters
    ----------
    thetas : sequence of float
        The scan's pitch steps (grid), ascending [rad].
    evaluate : callable
        ``evaluate(theta, index)`` → an object with ``eigenvalues`` and ``theta`` (index
        is the grid position).
    band, min_growth
        As :func:`critical_pitch`.
    max_stride : int
        Most grid steps in one scan step. With more than 1 the scan skips grid points (up
        to ``max_stride - 1`` in a row) only where every root is stable (Re s below
        −:data:`UNSTABLE_TOLERANCE`) and, moving at twice its rate over the last step,
        stays so up to the next point; anywhere else (a root unstable, near Re s = 0, or
        new since the last step) it visits every grid point. A stride whose end finds a
        root newly unstable (counted or excluded) goes back and visits the grid points it
        skipped one by one, so each is found at its first unstable grid point, as by the
        scan of every grid point. 1: every grid point.

    Returns
    -------
    dict
        ``first`` (the result at the start), ``at_start`` (indices of its counted unstable
        roots), ``bracket`` (None, or (low, high, s_low, s_high): the results at the
        bracketing steps and the crossing root's values there), ``excluded`` (list of
        (theta, result, index) of roots that the filters excluded while unstable),
        ``evaluations``, ``visited`` (the pitch steps evaluated, in order).
    """
    return drive(_scan_steps(thetas, band=band, min_growth=min_growth,
                             max_stride=max_stride), lambda request: evaluate(*request))


def drive(steps, answer):
    """Run a generator of requests to its end: each request it yields is answered with
    ``answer(request)``; returns the generator's return value."""
    try:
        request = next(steps)
        while True:
            request = steps.send(answer(request))
    except StopIteration as stop:
        return stop.value


def _scan_steps(thetas, *, band, min_growth, max_stride):
    """:func:`scan_crossing` as a generator: yields ``(theta, index)``, is sent the result
    there, returns the scan's dict (so that many scans can run in lockstep)."""
    threshold = max(min_growth, UNSTABLE_TOLERANCE)
    level = min_growth
    thetas = np.asarray(thetas, dtype=float)

    def counted(values):
        values = np.asarray(values)
        inside = values.real > threshold
        if band is not None:
            omega = np.abs(values.imag)
            inside &= (omega >= band[0]) & (omega <= band[1])
        return inside

    first = yield float(thetas[0]), 0
    evaluations = 1
    values = np.asarray(first.eigenvalues)
    at_start = np.flatnonzero(counted(values))
    excluded = []
    flagged = (values.real > UNSTABLE_TOLERANCE) & ~counted(values)
    excluded += [(float(first.theta), first, int(k)) for k in np.flatnonzero(flagged)]
    visited = [float(thetas[0])]
    result = {"first": first, "at_start": at_start, "bracket": None, "excluded": excluded,
              "evaluations": evaluations, "visited": visited}
    if at_start.size:
        return result
    before, before_values = first, values
    previous_values = np.full(values.shape, np.nan + 0j)  # each root one step earlier
    previous_step = None
    rates = np.full(values.shape, np.nan)  # d(Re s)/dθ over the last step; NaN: unknown
    position = 0
    careful_until = 0  # revisit every grid point up to here (after a stride saw a change)
    seen = None  # (position, result) of the stride's end, to reuse on the way back
    while position < len(thetas) - 1:
        if position < careful_until:
            stride = 1
        else:
            stride = _stride(thetas, position, before_values, rates, max_stride)
        start_position, position = position, position + stride
        theta = thetas[position]
        if seen is not None and seen[0] == position:
            now, seen = seen[1], None
        else:
            now = yield float(theta), position
            evaluations += 1
            visited.append(float(theta))
        current = np.asarray(now.eigenvalues)
        ratio = 0.0 if previous_step is None else (theta - before.theta) / previous_step
        index = match_roots(predict_roots(before_values, previous_values, ratio), current)
        inside = counted(current)
        hit = np.flatnonzero(inside)
        unstable_excluded = (current.real > UNSTABLE_TOLERANCE) & ~inside
        was = np.zeros(len(current), dtype=bool)
        was[index] = flagged  # each root's flag follows it to its continuation
        new_excluded = np.flatnonzero(unstable_excluded & ~was)
        if stride > 1 and (hit.size or new_excluded.size):
            # A root turned unstable somewhere in the skipped grid points: go back and
            # visit them one by one, so that the crossing and the excluded roots are
            # found at their first unstable grid point, as by the scan of every point.
            careful_until, seen, position = position, (position, now), start_position
            continue
        for j in new_excluded:
            excluded.append((float(now.theta), now, int(j)))
        if hit.size:
            j = int(max(hit, key=lambda j: _margin(current[j], band, level)))
            # The crossing root's value one step before: the root it continues.
            sources = np.flatnonzero(index == j)
            if sources.size == 1:
                s_low = before_values[sources[0]]
            else:  # a new (real) root, or a duplicate continuation: the nearest
                s_low = before_values[int(np.argmin(np.abs(before_values - current[j])))]
            result.update(bracket=(before, now, s_low, current[j]))
            break
        flagged = unstable_excluded
        successor = np.full(current.shape, np.nan + 0j)
        successor[index] = before_values
        rates = (current.real - successor.real) / (theta - before.theta)
        previous_values, previous_step = successor, theta - before.theta
        before, before_values = now, current
    result["evaluations"] = evaluations
    return result


@dataclass(frozen=True)
class LightAnalysis:
    """An eigenvalues-only analysis: what continuation, root matching and Brent's method
    need (no eigenvectors, no Root records).

    Attributes
    ----------
    theta : float
        Collective pitch [rad].
    equilibrium : Equilibrium
    eigenvalues : ndarray of complex
        Kept and ordered by :func:`root_order` [per rev].
    static_jacobian : ndarray, shape (n + 1, n + 1)
        Exact Jacobian of the static problem in (q, λ).
    tangent : ndarray, shape (n + 1,), or None
        dz/dθ (None where the Jacobian is singular).
    """

    theta: float
    equilibrium: Equilibrium
    eigenvalues: np.ndarray
    static_jacobian: np.ndarray
    tangent: np.ndarray | None


def _light_analysis(equations: BladeEquations, equilibrium: Equilibrium) -> LightAnalysis:
    """Jet linearization, static Jacobian, path tangent and eigenvalues only
    (:func:`numpy.linalg.eigvals`; kept and ordered by :func:`root_order`, as
    :func:`eigen_analysis` keeps and orders them; with the dynamic inflow state the
    eigenvectors are needed for that order, and taken)."""
    theta, lam = equilibrium.theta, equilibrium.inflow
    lin, mass, damping, stiffness, coupling = _linear_parts(equations, equilibrium)
    jacobians, dtheta = equations.static_jacobians(lin, lam)
    matrix = state_matrix(mass, damping, stiffness, coupling)
    if coupling is None:
        values = np.linalg.eigvals(matrix)
        keep, order = root_order(values)
    else:
        values, vectors = np.linalg.eig(matrix)
        keep, order = root_order(values, vectors[equations.size])
    return LightAnalysis(float(theta), equilibrium, values[keep][order], jacobians[0],
                  path_tangent(jacobians[0], dtheta[0]))


LIGHT_JACOBIAN_ORDER = 2
"""Order of the Jacobian extrapolation of the θ_crit scan's steps (:func:`light_step`):
its strides are long, where the linear one makes Newton slow."""


def light_step(equations: BladeEquations, theta: float, history) -> LightAnalysis:
    """One eigenvalues-only continuation step: the equilibrium at θ continued from
    ``history`` (:func:`continue_equilibrium`, the Jacobian extrapolated with
    :data:`LIGHT_JACOBIAN_ORDER`) and its :func:`_light_analysis`."""
    return _light_analysis(equations, continue_equilibrium(
        equations, theta, history, jacobian_order=LIGHT_JACOBIAN_ORDER))


def _brent_steps(low, high, xtol, rtol, maxiter):
    """Brent's method (``scipy.optimize.brentq``'s algorithm and arithmetic, step for
    step) as a generator: yields each abscissa x [rad], is sent f(x), returns the root.

    Raises ValueError when f(low) and f(high) have the same sign and RuntimeError when
    it does not converge in ``maxiter`` iterations, as :func:`scipy.optimize.brentq`.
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
        raise ValueError("f(a) and f(b) must have different signs")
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
    raise RuntimeError(f"Failed to converge after {maxiter} iterations, value is {xcur}")


def critical_steps(equations: BladeEquations, start: float, stop: float, *,
                   step: float = 0.01,
                   tolerance: float = 1e-8, band=None, min_growth: float = 0.0,
                   max_stride: int = MAX_STRIDE):
    """The eigenvalues-only part of :func:`critical_pitch` (the scan and Brent's
    refinement) as a generator, so that many points can be driven in lockstep.

    It yields each continuation step it needs as ``("light", equations, theta, history)``
    (history: up to three solved neighbours, oldest first, as :func:`continue_equilibrium`
    takes them) and must be sent that step's :func:`light_step` (:func:`answer_step`); it
    returns the outcome that :func:`critical_result` turns into a :class:`CriticalPitch`.
    Arguments are those of :func:`critical_pitch`, checked already.
    """
    count = int(np.ceil((stop - start) / step)) + 1
    thetas = np.linspace(start, stop, count)
    recent = []
    scan_steps = _scan_steps(thetas, band=band, min_growth=min_growth,
                             max_stride=int(max_stride))
    try:
        theta, index = next(scan_steps)
        while True:
            if index == 0:
                # Reach the start of the range by continuation from the undeformed blade.
                for point in continuation_path([start])[0]:
                    recent = (recent + [(yield "light", equations, point, tuple(recent))])[-3:]
            else:
                recent = (recent + [(yield "light", equations, theta, tuple(recent))])[-3:]
            theta, index = scan_steps.send(recent[-1])
    except StopIteration as stop_scan:
        scan = stop_scan.value
    outcome = {"scan": scan, "evaluations": scan["evaluations"], "crossing": None}
    if scan["at_start"].size or scan["bracket"] is None:
        return outcome
    low, high, s_low, s_high = scan["bracket"]
    # The bracket ends are solved already: Brent's first two evaluations come from here.
    cache = {low.theta: (low, int(np.argmin(np.abs(low.eigenvalues - s_low)))),
             high.theta: (high, int(np.argmin(np.abs(high.eigenvalues - s_high))))}

    def margin_at(theta):
        res, j = cache[theta]
        return float(_margin(res.eigenvalues[j], band, min_growth))

    def tracked(theta):
        """Make sure ``cache`` holds θ (the crossing root followed from the bracket)."""
        if theta in cache:
            return
        # Newton's start: the cubic Hermite interpolation between the nearest solved
        # points on either side (the bracket's ends at first, then Brent's own iterates).
        solved = [r for r, _ in cache.values()]
        below = max((r for r in solved if r.theta < theta), key=lambda r: r.theta)
        above = min((r for r in solved if r.theta > theta), key=lambda r: r.theta)
        res = yield "light", equations, theta, (below, above)
        outcome["evaluations"] += 1
        fraction = (theta - low.theta) / (high.theta - low.theta)
        predicted = s_low + fraction * (s_high - s_low)
        cache[theta] = (res, int(np.argmin(np.abs(res.eigenvalues - predicted))))

    if margin_at(low.theta) >= 0.0:
        # A neutral root (|Re s| below the tolerance) that turns unstable at once.
        theta_crit = low.theta
    else:
        brent = _brent_steps(low.theta, high.theta, tolerance, 4 * np.finfo(float).eps, 100)
        try:
            x = next(brent)
            while True:
                yield from tracked(x)
                x = brent.send(margin_at(x))
        except StopIteration as done:
            theta_crit = done.value
    yield from tracked(theta_crit)
    outcome["crossing"] = (float(theta_crit),) + cache[theta_crit]
    return outcome


def critical_result(equations: BladeEquations, outcome, start: float, stop: float, *,
                    band=None, min_growth: float = 0.0) -> CriticalPitch:
    """The :class:`CriticalPitch` of a finished :func:`critical_steps`: full analyses
    (eigenvectors, root records, names by :func:`label_roots`) only where a result is
    reported (at θ_crit, at the start when a counted root is unstable there, where an
    excluded root is first seen)."""
    return drive(critical_result_steps(equations, outcome, start, stop, band=band,
                                       min_growth=min_growth), answer_step)


def critical_result_steps(equations: BladeEquations, outcome, start: float, stop: float, *,
                          band=None, min_growth: float = 0.0):
    """:func:`critical_result` as a generator of analysis requests (:func:`answer_step`)."""
    from scipy.optimize import linear_sum_assignment

    scan, evaluations = outcome["scan"], outcome["evaluations"]
    first = scan["first"]
    if scan["at_start"].size:
        limit, reported = float(first.theta), [first]
    elif outcome["crossing"] is None:
        limit, reported = None, []
    else:
        limit, reported = float(outcome["crossing"][0]), [outcome["crossing"][1]]
    excluded = [(theta, res, j) for theta, res, j in scan["excluded"]
                if limit is None or theta <= limit]
    full = {}
    for result in reported + [res for _, res, _ in excluded]:
        # The full analysis at the result's equilibrium, roots named, and the index of
        # each of the result's eigenvalues among its roots.
        key = id(result)
        if key in full:
            continue
        analysis = yield "analyze", equations, result.equilibrium
        at = yield from label_roots_steps(equations, analysis)
        cost = np.abs(np.asarray(result.eigenvalues)[:, None] - at.eigenvalues[None, :])
        rows, cols = linear_sum_assignment(cost)
        index = np.argmin(cost, axis=1)
        index[rows] = cols
        full[key] = (at, index)

    def root_of(result, j):
        at, index = full[id(result)]
        return at.roots[int(index[j])]

    excluded_roots = tuple((theta, root_of(res, j)) for theta, res, j in excluded)
    common = dict(search_range=(float(start), float(stop)), band=band,
                  min_growth=min_growth, excluded=excluded_roots)
    if scan["at_start"].size:
        at, _ = full[id(first)]
        roots = tuple(root_of(first, k) for k in scan["at_start"])  # least stable first
        worst = roots[0]
        return CriticalPitch(
            theta_crit=float(first.theta), label=worst.label, frequency=worst.frequency,
            unstable_at_start=roots, stability=at, evaluations=evaluations,
            name=worst.name, **common)
    if outcome["crossing"] is None:
        return CriticalPitch(None, None, None, evaluations=evaluations, **common)
    theta_crit, res, j = outcome["crossing"]
    at, _ = full[id(res)]  # the one full analysis of the refinement: names, frequency
    root = root_of(res, j)
    return CriticalPitch(
        theta_crit=float(theta_crit), label=root.label, frequency=root.frequency,
        stability=at, evaluations=evaluations, name=root.name, **common,
    )


#: Most scan grid steps of a critical-pitch search: 100 rad at the default 0.01 rad (as
#: many as a --theta list may hold; a wider range overflowed or ran out of memory).
MAX_SCAN_STEPS = 10_000


def check_scan_range(start, stop, step: float = 0.01) -> None:
    """Raise a one-line ParameterError unless ``start < stop`` are finite and the range
    holds at most :data:`MAX_SCAN_STEPS` scan steps of ``step`` [rad]."""
    if not (np.isfinite(start) and np.isfinite(stop) and stop > start):
        raise ParameterError(f"theta range must have start < stop, got {start:g}:{stop:g}")
    if not (isinstance(step, numbers.Real) and np.isfinite(step) and step > 0):
        raise ParameterError(f"step must be a finite number > 0 [rad], got {step!r}")
    steps = (float(stop) - float(start)) / float(step)
    if not steps <= MAX_SCAN_STEPS:
        raise ParameterError(
            f"theta range {start:g}:{stop:g} rad is too wide: {steps:.3g} scan steps of "
            f"{step:g} rad, at most {MAX_SCAN_STEPS} (a range of at most "
            f"{MAX_SCAN_STEPS * step:g} rad)")


def check_critical(start, stop, band, min_growth, max_stride, step: float = 0.01):
    """Check :func:`critical_pitch`'s arguments; returns (band, min_growth) normalized."""
    check_scan_range(start, stop, step)
    band, min_growth = _check_filters(band, min_growth)
    if not (isinstance(max_stride, (int, np.integer)) and max_stride >= 1):
        raise ParameterError(f"max_stride must be an integer >= 1, got {max_stride!r}")
    return band, min_growth


def critical_pitch(equations: BladeEquations, start: float = 0.0, stop: float = 0.6, *,
                   step: float = 0.01, tolerance: float = 1e-8, band=None,
                   min_growth: float = 0.0, max_stride: int = MAX_STRIDE) -> CriticalPitch:
    """Critical (flutter) pitch: the first θ in [start, stop] where a counted root is
    unstable.

    By default every root counts. ``band`` and ``min_growth`` let a user leave out roots
    they do not trust (e.g. the highest roots of an N-mode truncation): a root counts only
    while its frequency is in ``band`` and its real part exceeds ``min_growth``. Roots the
    filters leave out are still reported (``excluded``).

    The range is scanned with continuation over a grid of steps of at most ``step``; roots
    are followed from step to step by optimal assignment in the complex plane on their
    values extrapolated linearly from the last two steps. The scan's analyses are
    eigenvalues only (:func:`numpy.linalg.eigvals`), and it skips up to ``max_stride - 1``
    grid points in a row where every root is stable and, moving at twice its last rate,
    stays so (:func:`scan_crossing`); near Re s = 0 it visits every grid point. Full
    analyses (eigenvectors, root records, names) are made only where a result is reported:
    at θ_crit, at the start when a counted root is unstable there, and where an excluded
    root is first seen. If a counted root is unstable at
    ``start``, the blade is unstable there: ``theta_crit`` is ``start`` and
    ``unstable_at_start`` lists those roots. Otherwise the first step with a counted
    unstable root defines the bracket, which Brent's method refines on that root's margin
    min(Re s − min_growth, ω − low, high − ω) (just Re s − min_growth without a band;
    equilibrium re-solved from the bracketing solutions) to ``tolerance``.

    Parameters
    ----------
    equations : BladeEquations
    start, stop : float
        Pitch range [rad], start < stop.
    step : float
        Largest scan step [rad].
    tolerance : float
        Absolute tolerance on θ_crit [rad].
    band : (float, float), optional
        (low, high): count only roots with frequencies in this band [per rev]; default
        all.
    min_growth : float
        Count a root as unstable only when Re s > ``min_growth`` [per rev]; default 0
        (Re s above :data:`UNSTABLE_TOLERANCE`).
    max_stride : int
        Most grid steps in one scan step (1: every grid point); θ_crit does not depend on
        it beyond the tolerance.

    Returns
    -------
    CriticalPitch

    Notes
    -----
    The scan and the refinement are :func:`critical_steps` driven by :func:`light_step`
    one point at a time; :func:`hingeless.analyses.lockstep.critical_points` drives many
    points' :func:`critical_steps` together with batched steps instead.
    """
    band, min_growth = check_critical(start, stop, band, min_growth, max_stride, step)
    steps = critical_steps(equations, start, stop, step=step, tolerance=tolerance, band=band,
                           min_growth=min_growth, max_stride=max_stride)
    outcome = drive(steps, answer_step)
    return critical_result(equations, outcome, start, stop, band=band, min_growth=min_growth)
