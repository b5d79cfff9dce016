"""Linear analysis about one equilibrium: M, C, K, the eigen-analysis, the kinetic-energy
fractions, the order of the roots, and the result types (the inflow perturbation and the state
matrix are :mod:`hingeless.analyses.state_space`'s).

M, C and K are the exact derivatives of the residual at the equilibrium
(:meth:`hingeless.model.equations.BladeEquations.linearize`); the eigenvalues s = σ + iω of the
first-order system are given per rev. Conventions (``docs/theory.md``, "Conventions"):
frequency ω = Im s ≥ 0 [per rev], decay rate −σ [per rev], damping ratio ζ = −σ/|s|.
:func:`analyze` labels each root ``"lag"``, ``"flap"`` or ``"torsion"`` by the direction
that holds the largest share of its kinetic energy (structural mass); a root whose largest
share is below :data:`MIXED_THRESHOLD` is flagged as mixed. The naming by the in-vacuo mode a
root continues from is :mod:`hingeless.analyses.naming`'s.

Every function here works at one θ, and the stacked forms (a leading batch axis on M, C, K)
are those of the lockstep (:mod:`hingeless.analyses.lockstep`); nothing here continues,
iterates in θ or names.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..model.energy import kinetic_energy_metric
from ..model.equations import DIRECTIONS, BladeEquations
from .equilibrium import Equilibrium
from .state_space import InflowCoupling, inflow_perturbation, state_matrix

__all__ = [
    "MIXED_THRESHOLD",
    "UNSTABLE_TOLERANCE",
    "Root",
    "Stability",
    "LightAnalysis",
    "LinearAnalysis",
    "lowest_block_mode",
    "lowest_block_modes",
    "eigen_analysis",
    "eigen_parts",
    "energy_fractions",
    "equal_root_order",
    "kept_roots",
    "root_order",
    "has_inflow_root",
    "linear_analysis",
    "path_tangent",
    "analyze",
    "stability_record",
    "inflow_label_confidence",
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
    """Linear stability about one equilibrium: the one result type of an analysis at one θ.

    A *light* analysis (:func:`light_analysis`: what continuation, root matching and Brent's
    method need) has the eigenvalues, the static Jacobian and the tangent only; its
    matrices, modes and fractions are None and it has no root records (:attr:`light`).

    Attributes
    ----------
    equilibrium : Equilibrium
        The state linearized about.
    mass, damping, stiffness : ndarray, shape (n, n), or None
        M, C, K [-] (None on a light analysis).
    eigenvalues : ndarray of complex, shape (k,)
        One root per conjugate pair (Im ≥ 0), least damped first [per rev].
    modes : ndarray of complex, shape (n, k), or None
        Generalized-coordinate part of each eigenvector, unit kinetic-energy norm.
    fractions : ndarray, shape (k, 3), or None
        Kinetic-energy fractions in (lag, flap, torsion) [-].
    roots : tuple of Root
        The same roots as records (empty on a light analysis).
    """

    equilibrium: Equilibrium
    mass: np.ndarray | None = field(default=None, repr=False)
    damping: np.ndarray | None = field(default=None, repr=False)
    stiffness: np.ndarray | None = field(default=None, repr=False)
    eigenvalues: np.ndarray | None = field(default=None, repr=False)
    modes: np.ndarray | None = field(default=None, repr=False)
    fractions: np.ndarray | None = field(default=None, repr=False)
    roots: tuple = field(default=(), repr=False)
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
    def light(self) -> bool:
        """True for an eigenvalues-only analysis (no matrices, modes or root records)."""
        return self.modes is None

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


def lowest_block_mode(mass, stiffness, index):
    """Lowest undamped mode of the block ``index`` of M q̈ + K q = 0 (other coordinates held):
    :func:`lowest_block_modes` of one point.

    Returns
    -------
    omega_squared : float
        Smallest eigenvalue of M⁻¹K on the block [per rev²].
    vector : ndarray
        Its (real) eigenvector on the block.
    """
    values, vectors = lowest_block_modes(np.asarray(mass)[None], np.asarray(stiffness)[None],
                                         index)
    return float(values[0]), vectors[0]


def lowest_block_modes(mass, stiffness, index):
    """Lowest undamped mode of the block ``index`` of M q̈ + K q = 0 at each of P points,
    from one stacked ``solve`` and ``eig`` (LAPACK's routine for each matrix, so each point's
    numbers are those of the point alone).

    Parameters
    ----------
    mass, stiffness : ndarray, shape (P, n, n)
        M and K of each point [-].
    index : ndarray of int
        The coordinates of the block, the same at every point.

    Returns
    -------
    omega_squared : ndarray, shape (P,)
        Smallest real part of the eigenvalues of M⁻¹K on the block [per rev²].
    vectors : ndarray, shape (P, len(index))
        Their eigenvectors' real parts.
    """
    index = np.asarray(index)
    block = (slice(None), index[:, None], index[None, :])
    values, vectors = np.linalg.eig(np.linalg.solve(mass[block], stiffness[block]))
    points = np.arange(values.shape[0])
    lowest = np.argmin(values.real, axis=1)
    return values[points, lowest].real, np.real(vectors[points, :, lowest])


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
    :func:`hingeless.analyses.stacked_eigen.stacked_eigen_analysis`).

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
    fractions, vectors = energy_fractions(vectors, structural_mass, directions,
                                          inflow_state)
    order = order[equal_root_order(values[order], fractions[order], inflow_state)]
    return values[order], vectors[:, order], fractions[order]


def energy_fractions(vectors, structural_mass, directions, inflow_state=False):
    """Kinetic-energy fractions of modes and the modes scaled to unit kinetic energy.

    Parameters
    ----------
    vectors : ndarray of complex, shape (n, k) or (P, n, k)
        The structural part of each eigenvector (of one point, or of P).
    structural_mass : ndarray, shape (n,) or (n, n) (with P: (P, n) or (P, n, n))
        Its diagonal, or the full matrix M_s (a blade with a section table), whose direction
        blocks split x^H M_s x into the lag, flap and torsion shares.
    directions : ndarray of str, shape (n,)
        Direction of each coordinate.
    inflow_state : bool
        The modes belong to a state with the dynamic inflow: a mode without structural
        energy (the pure inflow root in vacuo) keeps zero fractions.

    Returns
    -------
    fractions : ndarray, shape (k, 3) or (P, k, 3)
        In (lag, flap, torsion) [-], summing to 1.
    modes : ndarray, shape of ``vectors``
        ``vectors`` with unit kinetic energy.
    """
    vectors = np.asarray(vectors)
    if np.ndim(structural_mass) == vectors.ndim:
        energy = (np.conj(vectors) * (structural_mass @ vectors)).real
    else:
        energy = structural_mass[..., :, None] * np.abs(vectors) ** 2
    fractions = np.stack(
        [energy[..., directions == d, :].sum(axis=-2) for d in DIRECTIONS], axis=-1
    )
    total = fractions.sum(axis=-1, keepdims=True)
    if inflow_state:
        total = np.where(total > 0.0, total, 1.0)  # a pure inflow root (in vacuo)
    return fractions / total, vectors / np.sqrt(total[..., 0])[..., None, :]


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


@dataclass(frozen=True)
class LinearAnalysis:
    """What :func:`linear_analysis` makes at an equilibrium (no root records).

    Attributes
    ----------
    mass, damping, stiffness : ndarray, shape (n, n)
        M, C, K [-] (folded with the quasi-static inflow).
    eigenvalues, modes, fractions : ndarray
        As :func:`eigen_analysis`.
    static_jacobian : ndarray, shape (n + 1, n + 1)
        Exact Jacobian J of the static problem in (q, λ), for continuation.
    tangent : ndarray, shape (n + 1,), or None
        The path tangent dz/dθ = −J⁻¹ ∂(R, inflow row)/∂θ (None where J is singular or
        where it was not asked for).
    inflow : InflowCoupling or None
        The dynamic inflow state (``inflow_dynamics = "dynamic"``).
    """

    mass: np.ndarray = field(repr=False)
    damping: np.ndarray = field(repr=False)
    stiffness: np.ndarray = field(repr=False)
    eigenvalues: np.ndarray = field(repr=False)
    modes: np.ndarray = field(repr=False)
    fractions: np.ndarray = field(repr=False)
    static_jacobian: np.ndarray = field(repr=False)
    tangent: np.ndarray | None = field(default=None, repr=False)
    inflow: InflowCoupling | None = field(default=None, repr=False)


def linear_analysis(equations: BladeEquations, equilibrium: Equilibrium, *,
                    tangent: bool = False) -> LinearAnalysis:
    """Linearization, eigen-analysis and static Jacobian at an equilibrium (no records).

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
    tangent : bool
        Also make the path tangent dz/dθ (same jet pass).

    Returns
    -------
    LinearAnalysis
    """
    lam = equilibrium.inflow
    lin, mass, damping, stiffness, coupling = _linear_parts(equations, equilibrium)
    values, modes, fractions = eigen_analysis(
        mass, damping, stiffness,
        kinetic_energy_metric(equations, equilibrium.theta, equilibrium.coordinates),
        equations.directions, coupling
    )
    jacobians, dtheta = equations.static_jacobians(lin, lam)
    jacobian = jacobians[0]
    return LinearAnalysis(mass, damping, stiffness, values, modes, fractions, jacobian,
                          path_tangent(jacobian, dtheta[0]) if tangent else None, coupling)


def path_tangent(jacobian, dtheta):
    """dz/dθ = −J⁻¹ ∂F/∂θ of the static problem F(z, θ) = 0 (None if J is singular)."""
    try:
        return -np.linalg.solve(jacobian, dtheta)
    except np.linalg.LinAlgError:
        return None


def analyze(equations: BladeEquations, equilibrium: Equilibrium, *,
            records: bool = True) -> Stability:
    """Linearize about an equilibrium and solve the eigenproblem.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
    records : bool
        Make the root records (False: ``roots`` empty, as :func:`stability_record`).

    Returns
    -------
    Stability
    """
    return stability_record(equations, equilibrium,
                            linear_analysis(equations, equilibrium, tangent=True),
                            records=records)


def stability_record(equations: BladeEquations, equilibrium: Equilibrium,
                     linear: LinearAnalysis, *, records: bool = True) -> Stability:
    """The :class:`Stability` of :func:`analyze` from its :class:`LinearAnalysis`: the roots
    labelled by their largest kinetic-energy share. ``records`` False: without them
    (``roots`` empty; what the mode tracker reads of a continuation step, the rest made
    later by this function from the same fields if asked)."""
    mass, damping, stiffness, coupling = linear.mass, linear.damping, linear.stiffness, \
        linear.inflow
    values, fractions = linear.eigenvalues, linear.fractions
    roots = []
    if records and len(values):
        # Each root's numbers as Python floats at once (tolist: the float of each element)
        # and its largest share's index (argmax per row: the first of equal shares).
        shares = np.asarray(fractions)
        tops = shares.argmax(axis=1).tolist()
        numbers = np.asarray(values)
        for real, imag, frac, top in zip(numbers.real.tolist(), numbers.imag.tolist(),
                                         shares.tolist(), tops):
            roots.append(Root(real=real, imag=max(imag, 0.0), label=DIRECTIONS[top],
                              fractions=dict(zip(DIRECTIONS, frac)),
                              mixed=frac[top] < MIXED_THRESHOLD))
    if has_inflow_root(equations) and records:
        confidence = inflow_label_confidence(state_matrix(mass, damping, stiffness,
                                                          coupling))
        roots[-1] = _inflow_root(roots[-1], confidence < INFLOW_LABEL_CONFIDENCE)
    return Stability(
        equilibrium=equilibrium, mass=mass, damping=damping, stiffness=stiffness,
        eigenvalues=values, modes=linear.modes, fractions=fractions, roots=tuple(roots),
        static_jacobian=linear.static_jacobian, tangent=linear.tangent, inflow=coupling,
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
    return replace(root, label="inflow", name="inflow", mixed=bool(ambiguous),
                   dominant=root.dominant or root.label)


def _structural(stability: Stability) -> Stability:
    """The analysis without its inflow root (the last), for the naming of the others."""
    return replace(stability, eigenvalues=stability.eigenvalues[:-1],
                   modes=stability.modes[:, :-1], fractions=stability.fractions[:-1],
                   roots=stability.roots[:-1])


def _with_inflow(named: Stability, original: Stability) -> Stability:
    """``named`` (the structural roots of ``original``, named) with ``original``'s inflow
    root appended again."""
    root = original.roots[-1]
    dominant = root.dominant if root.label == "inflow" and root.dominant else \
        DIRECTIONS[int(np.argmax([root.fractions[d] for d in DIRECTIONS]))]
    root = replace(root, label="inflow", name="inflow", dominant=dominant)
    return replace(named, eigenvalues=original.eigenvalues, modes=original.modes,
                   fractions=original.fractions, roots=tuple(named.roots) + (root,))


LightAnalysis = Stability
"""The eigenvalues-only analysis is a :class:`Stability` with :attr:`Stability.light` set
(the name kept for the readers of earlier versions)."""


def light_analysis(equations: BladeEquations, equilibrium: Equilibrium) -> Stability:
    """Jet linearization, static Jacobian, path tangent and eigenvalues only
    (:func:`numpy.linalg.eigvals`; kept and ordered by :func:`root_order`, as
    :func:`eigen_analysis` keeps and orders them; with the dynamic inflow state the
    eigenvectors are needed for that order, and taken)."""
    lam = equilibrium.inflow
    lin, mass, damping, stiffness, coupling = _linear_parts(equations, equilibrium)
    jacobians, dtheta = equations.static_jacobians(lin, lam)
    matrix = state_matrix(mass, damping, stiffness, coupling)
    if coupling is None:
        values = np.linalg.eigvals(matrix)
        keep, order = root_order(values)
    else:
        values, vectors = np.linalg.eig(matrix)
        keep, order = root_order(values, vectors[equations.size])
    return Stability(equilibrium, eigenvalues=values[keep][order],
                     static_jacobian=jacobians[0],
                     tangent=path_tangent(jacobians[0], dtheta[0]))


