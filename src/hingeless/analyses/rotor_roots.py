"""The rotor on its support at one speed, its roots' records and their names.

What both ways to the roots (:mod:`hingeless.analyses.ground_resonance`: multiblade and
Floquet) share: the root and the result records (:class:`RotorRoot`, :class:`RotorStability`),
each blade's matrices at a speed and the hub's (:func:`blade_matrices`), the fixed-frame
coordinate groups and their kinetic-energy weights (:func:`fixed_frame_weights`,
:func:`rotating_weights`), the name of a root from its fixed-frame shape (:func:`name_root`)
and the split of a double root's eigenspace by the groups before naming (:func:`_split_double`).

Units: real parts [1/s], frequencies [Hz] and [per rev], rotor speed [rpm].
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from hingeless.blas_threads import scipy_linalg
from hingeless.model.rotor import BladeMatrices, ElasticBlade, RotorCase

from .elastic_hub import elastic_hub_matrices

__all__ = [
    "RotorRoot",
    "RotorStability",
    "name_root",
    "fixed_frame_weights",
    "rotating_weights",
    "blade_matrices",
]

#: Two groups' energy fractions within this of each other are a tie: the root is named by
#: both (``collective/differential lag``) [-].
NAME_TIE = 1e-6
#: Roots within this of each other are one double root, whose eigenspace is split by the
#: coordinate groups before naming: eigenvalues λ relative to max(|λ|, Ω), Floquet
#: multipliers μ relative to max(|μ|, 1) [-].
DOUBLE_ROOT = 1e-7


@dataclasses.dataclass(frozen=True)
class RotorRoot:
    """One root of the rotor on its support, in the fixed frame.

    Attributes
    ----------
    real : float
        Real part σ [1/s] (> 0: growing).
    frequency_hz : float
        Frequency ω / 2π in the fixed frame [Hz], >= 0.
    frequency : float
        The same per rev of the rotor speed [-].
    damping_ratio : float
        -σ / |λ| [-].
    name : str
    fractions : dict
        The mode's kinetic-energy-weighted share in the fixed-frame coordinate groups
        (``hub``, ``collective``, ``cyclic``, ``differential``, ``cyclic_n``...) [-].
    shape : numpy.ndarray or None
        Its fixed-frame displacement amplitudes (x, y [m], the multiblade coordinates
        [rad], as :func:`~hingeless.analyses.ground_resonance.multiblade_matrices` orders
        them) for e^{iωt}, ω >= 0; for Floquet the harmonic chosen; what a sweep tracks it
        by.
    confidence : float or None
        In a sweep, the tracking confidence of the step that reached it (1 at the first
        speed; :mod:`hingeless.analyses.tracking`) [-]; None for one speed alone.
    """

    real: float
    frequency_hz: float
    frequency: float
    damping_ratio: float
    name: str
    fractions: dict = dataclasses.field(default_factory=dict, compare=False)
    shape: np.ndarray | None = dataclasses.field(default=None, compare=False, repr=False)
    confidence: float | None = dataclasses.field(default=None, compare=False)

    @property
    def eigenvalue(self) -> complex:
        """λ = σ + iω [1/s]."""
        return complex(self.real, 2 * math.pi * self.frequency_hz)

    def to_dict(self) -> dict[str, Any]:
        """The root as the JSON of ``hingeless rotor`` gives it (``confidence`` in a
        sweep)."""
        out = {"real": self.real, "frequency_hz": self.frequency_hz,
               "frequency": self.frequency, "damping_ratio": self.damping_ratio,
               "name": self.name}
        if self.confidence is not None:
            out["confidence"] = self.confidence
        return out


@dataclasses.dataclass(frozen=True)
class RotorStability:
    """The roots of the rotor at one rotor speed, least damped (largest real part) first.

    Attributes
    ----------
    rpm : float
        The rotor speed [rpm].
    roots : tuple of RotorRoot
    method : str
        ``"multiblade"`` or ``"floquet"``.
    """

    rpm: float
    roots: tuple
    method: str

    @property
    def max_real(self) -> float:
        """The largest real part [1/s]."""
        return max(root.real for root in self.roots)

    def to_dict(self) -> dict[str, Any]:
        return {"rpm": self.rpm, "roots": [r.to_dict() for r in self.roots],
                "method": self.method}


# ----------------------------------------------------------------------------------------
# the blades and the hub


def blade_matrices(blade, rotor_speed: float, *, damper: bool = True) -> BladeMatrices:
    """One blade's :class:`~hingeless.model.rotor.BladeMatrices` at Ω [rad/s]: a
    :class:`~hingeless.model.rotor.HubBlade`'s own, or the elastic blade's from its residual
    (:func:`~hingeless.analyses.elastic_hub.elastic_hub_matrices`)."""
    if isinstance(blade, ElasticBlade):
        return elastic_hub_matrices(blade, float(rotor_speed), damper=damper)
    return blade.hub_matrices(rotor_speed, damper=damper)


def _blade_set(case: RotorCase, omega: float) -> list[BladeMatrices]:
    """Each blade's matrices at Ω [rad/s] (its damper off if inoperative)."""
    return [blade_matrices(case.blade, omega, damper=k + 1 not in case.inoperative_dampers)
            for k in range(case.blades)]


def _hub(case: RotorCase, blade: BladeMatrices) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The hub's mass (the support's and the blades'), damping and stiffness, x and y."""
    support = case.support
    carried = case.blades * blade.total_mass
    return (np.array([support.mass_x + carried, support.mass_y + carried]),
            np.array([support.damping_x, support.damping_y]),
            np.array([support.stiffness_x, support.stiffness_y]))


def _groups(blades: int) -> list[tuple[str, int]]:
    """The blades' fixed-frame coordinate groups in order: (kind, harmonic).

    N >= 3: collective, the cyclics n = 1 ... (N - 1) // 2 (c and s), the differential for
    even N. N = 2 (for naming only): collective and the first cyclic, which then are three
    coordinates of two blades.
    """
    if blades == 2:
        return [("collective", 0), ("cyclic", 1)]
    groups = [("collective", 0)] + [("cyclic", n) for n in range(1, (blades - 1) // 2 + 1)]
    if blades % 2 == 0:
        groups.append(("differential", blades // 2))
    return groups


def fixed_frame_weights(case: RotorCase, rpm: float) -> np.ndarray:
    """The kinetic-energy weights of the fixed-frame coordinates of :attr:`RotorRoot.shape`
    (the hub's masses [kg], the blade coordinates' N I or N I / 2 [kg m²]), for the MAC."""
    return _weights(case, blade_matrices(case.blade, rpm * math.pi / 30.0))[0]


def rotating_weights(case: RotorCase, rpm: float) -> np.ndarray:
    """The masses of the rotating-frame coordinates of
    :func:`~hingeless.analyses.ground_resonance.rotating_matrices` (the hub's [kg], each
    blade's diagonal mass [kg m²]), for the MAC of Floquet modes."""
    omega = rpm * math.pi / 30.0
    blades = _blade_set(case, omega)
    return np.concatenate([_hub(case, blades[0])[0]] + [np.diag(b.mass) for b in blades])


def _weights(case: RotorCase, blade: BladeMatrices) -> tuple[np.ndarray, list[tuple]]:
    """Kinetic-energy weights of the fixed-frame coordinates and their groups' slices."""
    hub_mass = _hub(case, blade)[0]
    nb = blade.mass.shape[0]
    inertia = np.diag(blade.mass)
    N = case.blades
    weights = [hub_mass]
    spans = [("hub", 0, slice(0, 2))]
    at = 2
    for kind, n in _groups(N):
        width = 2 * nb if kind == "cyclic" else nb
        scale = N / 2.0 if kind == "cyclic" else float(N)
        weights.append(np.tile(scale * inertia, width // nb))
        spans.append((kind, n, slice(at, at + width)))
        at += width
    return np.concatenate(weights), spans


def _whirl(first: complex, second: complex) -> float:
    """+1 if (first, second) ~ e^{iωt} (ω > 0) whirls forward (x to y), -1 backward."""
    forward = abs(first + 1j * second)
    backward = abs(first - 1j * second)
    return 1.0 if forward >= backward else -1.0


def name_root(case: RotorCase, shape: np.ndarray, omega_root: float, omega: float,
              blade: BladeMatrices) -> tuple[str, dict]:
    """The name of a root from its fixed-frame shape, and its energy fractions.

    Parameters
    ----------
    shape : numpy.ndarray
        The mode's fixed-frame displacement amplitudes (x, y, then the blades' multiblade
        coordinates in the order of
        :func:`~hingeless.analyses.ground_resonance.multiblade_matrices`), complex, for the
        time dependence e^{iωt}.
    omega_root : float
        ω, the root's fixed-frame frequency [rad/s], >= 0.
    omega : float
        The rotor speed Ω [rad/s].

    Returns
    -------
    name : str
        The dominant group's name with the blade's mode that best matches it
        (:func:`_mode_label`; the rigid lag blade's one mode ``lag``): ``collective lag``,
        ``differential flap 1``, ``cyclic lag n`` (one mode) or ``cyclic n torsion 1``;
        for the hub and the first cyclic the one of the four that the shape is: the
        cyclic whose whirl (signed, forward positive) is below Ω is the ``regressing``,
        above Ω the ``advancing`` one (``regressing lag`` for the first lag mode,
        ``advancing flap 1``...); the hub's ``hub forward whirl`` or ``hub backward
        whirl`` on an isotropic support, ``hub x`` or ``hub y`` otherwise.
        Groups other than the hub and the first cyclic whose fractions are within
        :data:`NAME_TIE` of the largest are named together, e.g.
        ``collective/differential lag`` (two opposite blades of four in phase).
    fractions : dict
    """
    weights, spans = _weights(case, blade)
    energy = weights * np.abs(shape) ** 2
    total = float(energy.sum()) or 1.0
    fractions = {}
    for kind, n, where in spans:
        key = kind if kind in ("hub", "collective", "differential") or n == 1 else f"{kind}_{n}"
        fractions[key] = float(energy[where].sum() / total)
    group = max(fractions, key=fractions.get)
    nb = blade.mass.shape[0]
    where = {(kind if kind in ("hub", "collective", "differential") or n == 1
              else f"{kind}_{n}"): span for kind, n, span in spans}

    def label_of(key: str) -> str:
        if key in ("collective", "differential"):
            return _mode_label(blade, [shape[where[key]]])[0]
        start = where[key].start
        cos_part, sin_part = shape[start:start + nb], shape[start + nb:start + 2 * nb]
        return _mode_label(blade, [cos_part + 1j * sin_part, cos_part - 1j * sin_part])[0]

    tied = [key for key in fractions if key not in ("hub", "cyclic")
            and fractions[group] - fractions[key] <= NAME_TIE]
    if len(tied) > 1:  # e.g. two opposite blades of four in phase: half each (§18.5)
        return ("/".join(key.replace("_", " ") for key in tied) + " " + label_of(group),
                fractions)
    if group in ("collective", "differential"):
        return f"{group} {label_of(group)}", fractions
    if group.startswith("cyclic_"):
        n = group.split("_")[1]
        label = label_of(group)
        single = blade.mode_shapes is None and len(blade.mode_labels) == 1
        return (f"cyclic {label} {n}" if single else f"cyclic {n} {label}"), fractions
    if group == "cyclic":
        start = where["cyclic"].start
        cos_part, sin_part = shape[start:start + nb], shape[start + nb:start + 2 * nb]
        label, mode = _mode_label(blade, [cos_part + 1j * sin_part,
                                          cos_part - 1j * sin_part])
        if nb > 1:  # the chosen mode's share of the cos and sin parts
            cos_part = np.array([np.vdot(mode, blade.mass @ cos_part)])
            sin_part = np.array([np.vdot(mode, blade.mass @ sin_part)])
        whirl = _whirl(cos_part[0], sin_part[0]) * omega_root
        label = "lag" if label in ("lag", "lag 1") else label
        return ("advancing " if whirl > omega else "regressing ") + label, fractions
    if case.support.isotropic:
        if omega_root == 0.0:
            return "hub", fractions
        forward = _whirl(shape[0], shape[1]) > 0
        return ("hub forward whirl" if forward else "hub backward whirl"), fractions
    x, y = energy[0], energy[1]
    return ("hub x" if x >= y else "hub y"), fractions


def _mode_label(blade: BladeMatrices, parts) -> tuple[str, np.ndarray]:
    """The name of the isolated blade's mode that best matches any of ``parts`` (complex
    displacement vectors in the blade's coordinates) by the mass-weighted MAC, and that
    mode's shape. Without mode shapes each coordinate is a mode."""
    M = blade.mass
    shapes = (np.eye(M.shape[0]) if blade.mode_shapes is None else blade.mode_shapes)
    best, label, mode = -1.0, blade.mode_labels[0], shapes[:, 0]
    for part in parts:
        norm = float(np.real(np.vdot(part, M @ part)))
        if norm <= 0.0:
            continue
        for k in range(shapes.shape[1]):
            phi = shapes[:, k]
            scale = float(np.real(np.vdot(phi, M @ phi))) * norm
            for candidate in (phi, np.conj(phi)):
                mac = abs(np.vdot(candidate, M @ part)) ** 2 / scale
                if mac > best + 1e-12:
                    best, label, mode = mac, blade.mode_labels[k], candidate
    return label, mode


def _root(case, eigenvalue: complex, shape, omega: float, blade) -> RotorRoot:
    frequency = abs(eigenvalue.imag)
    if eigenvalue.imag < 0:
        shape = np.conj(shape)
    name, fractions = name_root(case, shape, frequency, omega, blade)
    modulus = abs(eigenvalue)
    return RotorRoot(real=float(eigenvalue.real), frequency_hz=frequency / (2 * math.pi),
                     frequency=frequency / omega,
                     damping_ratio=float(-eigenvalue.real / modulus) if modulus else 0.0,
                     name=name, fractions=fractions, shape=np.asarray(shape))


def _ordered(roots: list[RotorRoot]) -> tuple:
    return tuple(sorted(roots, key=lambda r: (-r.real, r.frequency_hz, r.name)))


def _split_double(values: np.ndarray, vectors: np.ndarray, transform: np.ndarray | None,
                  weights: np.ndarray, spans: list, scale: float) -> np.ndarray:
    """The eigenvectors with each double (or multiple) root's eigenspace split by the
    fixed-frame coordinate groups (docs/theory.md §18.5, "Degenerate and tied shapes").

    Eigenvalues within :data:`DOUBLE_ROOT` of each other (relative to max(|value|,
    ``scale``)) share an eigenspace in which the eigen-solver's vectors are an arbitrary mix
    (the collective and differential lag of identical blades have one equation). Within
    it, the combinations stationary for the group-coded energy ratio
    vᴴTᴴWGTv / vᴴTᴴWTv are taken (T: ``transform``, the vectors' displacement part to the
    fixed-frame coordinates, None for the identity; W the kinetic-energy ``weights``; G a
    distinct number per group of ``spans``): a group's pure mode, where the eigenspace
    holds one, is one of them exactly.
    """
    n = len(weights) if transform is None else transform.shape[1]
    done = np.zeros(len(values), dtype=bool)
    energy = coded = None
    for j, value in enumerate(values):
        if done[j]:
            continue
        near = np.flatnonzero(np.abs(values - value) <= DOUBLE_ROOT * max(scale, abs(value)))
        done[near] = True
        if len(near) < 2:
            continue
        if energy is None:
            to_fixed = np.eye(n) if transform is None else transform
            code = np.zeros(len(weights))
            for g, (_, _, where) in enumerate(spans):
                code[where] = g + 1.0
            energy = to_fixed.T @ np.diag(weights) @ to_fixed
            coded = to_fixed.T @ np.diag(weights * code) @ to_fixed
        basis = vectors[:n, near]
        gram = basis.conj().T @ energy @ basis
        if np.linalg.cond(gram) > 1e8:  # a defective root (a coalescence): one direction
            continue
        _, mix = scipy_linalg().eigh(basis.conj().T @ coded @ basis, gram)
        split = vectors[:, near] @ mix
        vectors[:, near] = split / np.linalg.norm(split, axis=0)
    return vectors
