"""Ground resonance: the rotor of N blades on a hub that moves in its plane.

Two ways to the rotor's roots in the fixed frame (docs/theory.md, "Ground resonance"):

* **multiblade** (:func:`multiblade_stability`): identical blades on an isotropic support
  with N >= 3. In Coleman's multiblade coordinates (collective, cyclic n c/s,
  differential) the equations are time-invariant; the first cyclic couples with the hub
  x, y, the others not. One eigen-solve of the assembled M, C, K per rotor speed.
* **Floquet** (:func:`floquet_stability`): an anisotropic support, dissimilar blades (an
  inoperative damper) or N = 2. The periodic equations in the blades' own coordinates are
  integrated over one revolution for the monodromy matrix Φ(T); each characteristic
  multiplier μ gives λ = ln μ / T, whose frequency is known only modulo Ω. It is resolved
  by the dominant harmonic of the mode's periodic part seen in the fixed frame (hub x, y
  and the blades' multiblade coordinates).

Each root is named from its fixed-frame shape
(:func:`~hingeless.analyses.rotor_roots.name_root`): ``regressing lag``, ``advancing lag``,
``hub forward whirl``/``hub backward whirl`` (isotropic support) or ``hub x``/``hub y``,
``collective lag``, ``differential lag``, ``cyclic lag n`` (two groups tied:
``collective/differential lag``; a double root's eigenspace is first split by the groups,
:func:`~hingeless.analyses.rotor_roots._split_double`); a hingeless blade's after its own
modes (``collective flap 1``, ``regressing torsion 1``, ``cyclic 2 lag 2``). Every blade model
that gives :class:`~hingeless.model.rotor.BladeMatrices` (its rows, the input matrix of the
hub's acceleration, the root shear's rows) is assembled by the same general rows
(docs/theory.md §18.6): the rigid lag blade (in vacuo) and the elastic hingeless blade (its
own loads, in air or in vacuo; in air with the hub's velocity in the loads, its input
matrix B_v and the air's root shear F_v as damping rows, §17.5).

Units: real parts [1/s], frequencies [Hz] and [per rev], rotor speed [rpm].
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from hingeless.blas_threads import scipy_linalg
from hingeless.errors import ParameterError
from hingeless.model.rotor import RotorCase

from .monodromy import cyclic_history, dop853_history
from .rotor_roots import (RotorRoot, RotorStability, _blade_set, _groups, _hub, _ordered, _root,
                          _split_double, _weights, blade_matrices)
from .state_space import state_matrix

__all__ = [
    "multiblade_matrices",
    "isotropic_part",
    "multiblade_stability",
    "floquet_stability",
    "FloquetModes",
    "floquet_modes",
    "floquet_root",
    "rotor_stability",
    "rotating_matrices",
    "FLOQUET_SAMPLES",
]

#: Samples per revolution of a Floquet mode's periodic part (its harmonics up to half).
FLOQUET_SAMPLES = 64


def multiblade_matrices(case: RotorCase, rpm: float) -> tuple[np.ndarray, np.ndarray,
                                                              np.ndarray, list[str]]:
    """M, C, K of the rotor on its support in multiblade coordinates (time-invariant).

    Parameters
    ----------
    case : RotorCase
        Identical blades, an isotropic support, N >= 3 (:attr:`RotorCase.time_invariant`).
        Another case is assembled as given (the first blade's damper, x and y as they
        are), but its multiblade form then leaves out the periodic terms:
        :func:`rotor_stability` takes Floquet for it.
    rpm : float
        Rotor speed [rpm].

    Returns
    -------
    M, C, K : numpy.ndarray
        (n, n): the coordinates x, y [m], then the blade coordinates' collective, cyclic
        1c, 1s, ..., differential [rad].
    labels : list of str
        The coordinates' names.
    """
    omega = rpm * math.pi / 30.0
    blade = blade_matrices(case.blade, omega)
    Mb, Cb, Kb = blade.mass, blade.damping, blade.stiffness
    BX, BY = blade.input[:, 0], blade.input[:, 1]
    GqX, GqY = blade.shear_coordinates
    GdX, GdY = blade.shear_rates
    GaX, GaY = blade.shear_accelerations
    nb = Mb.shape[0]
    N = case.blades
    hub_mass, hub_damping, hub_stiffness = _hub(case, blade)
    groups = _groups(N)
    size = 2 + nb * sum(2 if kind == "cyclic" else 1 for kind, _ in groups)
    M = np.zeros((size, size))
    C = np.zeros((size, size))
    K = np.zeros((size, size))
    M[0, 0], M[1, 1] = hub_mass
    C[0, 0], C[1, 1] = hub_damping
    K[0, 0], K[1, 1] = hub_stiffness
    labels = ["x", "y"]
    at = 2
    for kind, n in groups:
        if kind != "cyclic":
            block = slice(at, at + nb)
            M[block, block] = N * Mb
            C[block, block] = N * Cb
            K[block, block] = N * Kb
            labels += [f"{kind}[{j}]" for j in range(nb)]
            at += nb
            continue
        c, s = slice(at, at + nb), slice(at + nb, at + 2 * nb)
        half, w = N / 2.0, n * omega
        for rows, other, sign in ((c, s, 1.0), (s, c, -1.0)):
            M[rows, rows] = half * Mb
            C[rows, rows] = half * Cb
            C[rows, other] = sign * half * 2 * w * Mb
            K[rows, rows] = half * (Kb - w ** 2 * Mb)
            K[rows, other] = sign * half * w * Cb
        if n == 1:  # the first cyclic and the hub (docs/theory.md §18.6)
            M[c, 0], M[c, 1], M[s, 0], M[s, 1] = half * BX, half * BY, -half * BY, half * BX
            M[0, c], M[0, s] = -half * GaX, half * GaY
            M[1, c], M[1, s] = -half * GaY, -half * GaX
            C[0, c] = -half * (GdX + (2.0 * w) * GaY)
            C[0, s] = -half * ((2.0 * w) * GaX - GdY)
            C[1, c] = -half * (GdY - (2.0 * w) * GaX)
            C[1, s] = -half * (GdX + (2.0 * w) * GaY)
            K[0, c] = K[1, s] = -half * (GqX + w * (GdY - w * GaX))
            K[0, s] = -half * (w * (GdX + w * GaY) - GqY)
            K[1, c] = -half * (GqY - w * (GdX + w * GaY))
            if blade.velocity_input is not None:  # the air on the moving hub (§17.5)
                VX, VY = blade.velocity_input[:, 0], blade.velocity_input[:, 1]
                C[c, 0], C[c, 1], C[s, 0], C[s, 1] = half * VX, half * VY, -half * VY, half * VX
                C[:2, :2] -= N * isotropic_part(blade.shear_velocity)
        labels += [f"cyclic{n}c[{j}]" for j in range(nb)] + [
            f"cyclic{n}s[{j}]" for j in range(nb)]
        at += 2 * nb
    return M, C, K, labels


def isotropic_part(matrix) -> np.ndarray:
    """The mean over the azimuth of R(ψ) F R(ψ)ᵀ for a 2 × 2 rotating-frame matrix F =
    [[a, b], [c, d]], R the rotation by ψ: ½(a + d) I + ½(c − b) J, J the quarter turn
    (the 2ψ part averages out over N >= 3 equally spaced blades; docs/theory.md §17.5)."""
    (a, b), (c, d) = np.asarray(matrix, dtype=float)
    return 0.5 * np.array([[a + d, b - c], [c - b, a + d]])


def multiblade_stability(case: RotorCase, rpm: float) -> RotorStability:
    """The rotor's roots at one speed in multiblade coordinates (time-invariant case).

    One eigen-solve of the coupled state matrix; each oscillating pair is kept once, with
    ω >= 0 (real roots once each).

    Parameters
    ----------
    case : RotorCase
        Identical blades on an isotropic support, N >= 3.
    rpm : float
        Rotor speed [rpm], > 0.
    """
    omega = rpm * math.pi / 30.0
    M, C, K, _ = multiblade_matrices(case, rpm)
    values, vectors = scipy_linalg().eig(state_matrix(M, C, K))
    n = M.shape[0]
    blade = blade_matrices(case.blade, omega)
    weights, spans = _weights(case, blade)
    vectors = _split_double(values, vectors, None, weights, spans, omega)
    roots = [_root(case, complex(v), vectors[:n, j], omega, blade)
             for j, v in enumerate(values) if v.imag >= 0.0]  # a real root is exactly real
    return RotorStability(rpm=float(rpm), roots=_ordered(roots), method="multiblade")


# ----------------------------------------------------------------------------------------
# Floquet


class _PeriodicSystem:
    """The rotor's periodic M(ψ), C(ψ), K(ψ) in the blades' own coordinates, with the
    constant parts assembled once (the Floquet integration evaluates it thousands of
    times per revolution)."""

    def __init__(self, case: RotorCase, rpm: float):
        omega = rpm * math.pi / 30.0
        blades = _blade_set(case, omega)
        nb = blades[0].mass.shape[0]
        N = case.blades
        size = 2 + N * nb
        self.omega, self.size = omega, size
        self.M, self.C, self.K = (np.zeros((size, size)) for _ in range(3))
        hub_mass, hub_damping, hub_stiffness = _hub(case, blades[0])
        self.M[0, 0], self.M[1, 1] = hub_mass
        self.C[0, 0], self.C[1, 1] = hub_damping
        self.K[0, 0], self.K[1, 1] = hub_stiffness
        for k, blade in enumerate(blades):
            q = slice(2 + k * nb, 2 + (k + 1) * nb)
            self.M[q, q], self.C[q, q], self.K[q, q] = (blade.mass, blade.damping,
                                                        blade.stiffness)
        self.columns = np.arange(2, size)
        self.input = np.concatenate([blade.input for blade in blades])  # (N n_b, 2)
        self.rows = [np.concatenate([getattr(blade, name) for blade in blades], axis=1)
                     for name in ("shear_coordinates", "shear_rates", "shear_accelerations")]
        self.coupling = (np.concatenate([blade.first_moment for blade in blades])
                         if all(blade.first_moment is not None for blade in blades) else None)
        # The hub's velocity in the air loads (§17.5): B_v per blade, F_v per blade.
        self.velocity_input = (None if blades[0].velocity_input is None else
                               np.concatenate([blade.velocity_input for blade in blades]))
        self.shear_velocity = (None if blades[0].shear_velocity is None else
                               np.stack([blade.shear_velocity for blade in blades]))
        self.blade_of = np.repeat(np.arange(N), nb)
        self.phase = 2 * np.pi * np.arange(N) / N

    def matrices(self, azimuth: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        psi = azimuth + self.phase
        if self.coupling is not None:  # the first-moment form (§18.2), its own arithmetic
            return self._first_moment_matrices(psi)
        sin, cos = np.sin(psi)[self.blade_of], np.cos(psi)[self.blade_of]
        M, C, K = self.M.copy(), self.C.copy(), self.K.copy()
        j = self.columns
        BX, BY = self.input[:, 0], self.input[:, 1]
        M[j, 0] = cos * BX - sin * BY  # the blade's a_X, a_Y from the hub's ẍ, ÿ
        M[j, 1] = sin * BX + cos * BY
        for matrix, (X, Y) in zip((K, C, M), self.rows):  # the root shears in x, y
            matrix[0, j] = -(cos * X - sin * Y)
            matrix[1, j] = -(sin * X + cos * Y)
        if self.velocity_input is not None:  # the blade's v_X, v_Y from ẋ, ẏ; the air's
            VX, VY = self.velocity_input[:, 0], self.velocity_input[:, 1]  # root shear
            C[j, 0] = cos * VX - sin * VY
            C[j, 1] = sin * VX + cos * VY
            c, s = np.cos(psi), np.sin(psi)
            rotation = np.array([[c, -s], [s, c]]).transpose(2, 0, 1)  # R(ψ_k), (N, 2, 2)
            C[:2, :2] -= np.einsum("kij,kjl,kml->im", rotation, self.shear_velocity,
                                   rotation)
        return M, C, K

    def _first_moment_matrices(self, psi: np.ndarray):
        """The general rows' special case of blades whose root shear is the second
        derivative of their first moment bᵀq: the hub's rows ∓d²/dt² Σ bᵀq_k (sin, cos)ψ_k
        expanded (docs/theory.md §18.2), equal to the general rows to rounding."""
        sin = np.sin(psi)[self.blade_of] * self.coupling
        cos = np.cos(psi)[self.blade_of] * self.coupling
        M, C, K = self.M.copy(), self.C.copy(), self.K.copy()
        j, w = self.columns, self.omega
        M[0, j] = M[j, 0] = -sin
        M[1, j] = M[j, 1] = cos
        C[0, j] = -2 * w * cos
        C[1, j] = -2 * w * sin
        K[0, j] = w ** 2 * sin
        K[1, j] = -w ** 2 * cos
        return M, C, K


def rotating_matrices(case: RotorCase, rpm: float, azimuth: float) -> tuple[np.ndarray,
                                                                             np.ndarray,
                                                                             np.ndarray]:
    """M(ψ), C(ψ), K(ψ) of the rotor on its support in the blades' own coordinates.

    Blade k's equation is that of :class:`~hingeless.model.rotor.BladeMatrices` at
    ψ_k = ψ + 2π (k - 1) / N; the hub's: m ẍ + c ẋ + k x = d²/dt² Σ bᵀq_k sin ψ_k and
    m ÿ + c ẏ + k y = -d²/dt² Σ bᵀq_k cos ψ_k, expanded (docs/theory.md).

    Parameters
    ----------
    rpm : float
        Rotor speed [rpm].
    azimuth : float
        ψ = Ω t, the first blade's azimuth [rad].

    Returns
    -------
    M, C, K : numpy.ndarray
        (2 + N n_b): x, y [m], then each blade's coordinates [rad] in turn.
    """
    return _PeriodicSystem(case, rpm).matrices(azimuth)


def _to_fixed(case: RotorCase, nb: int, displacement: np.ndarray,
              azimuth: np.ndarray) -> np.ndarray:
    """Rotating-frame displacements (2 + N n_b, samples) at the azimuths ψ to the fixed
    frame's coordinates (x, y, the multiblade coordinates), (n_fixed, samples)."""
    N = case.blades
    blade = displacement[2:].reshape(N, nb, -1)
    psi = azimuth[None, :] + 2 * np.pi * np.arange(N)[:, None] / N  # (N, samples)
    parts = [displacement[:2]]
    for kind, n in _groups(N):
        if kind == "collective":
            parts.append(blade.mean(axis=0))
        elif kind == "differential":
            sign = (-1.0) ** np.arange(N)
            parts.append(np.einsum("k,kjs->js", sign, blade) / N)
        else:
            parts.append(2.0 / N * np.einsum("ks,kjs->js", np.cos(n * psi), blade))
            parts.append(2.0 / N * np.einsum("ks,kjs->js", np.sin(n * psi), blade))
    return np.concatenate(parts)


@dataclasses.dataclass(frozen=True)
class FloquetModes:
    """The characteristic multipliers of the rotor at one speed and what names them.

    Attributes
    ----------
    rpm : float
        The rotor speed [rpm].
    multipliers : numpy.ndarray
        μ_j, the monodromy matrix's eigenvalues (2n,) [-].
    vectors : numpy.ndarray
        Its eigenvectors (2n, 2n), columns: the rotating-frame state (displacements, then
        velocities) at ψ = 0 [m, rad, m/s, rad/s].
    spectra : numpy.ndarray
        (2n, n_fixed, samples): each mode's periodic part in the fixed frame, by harmonic
        (the order of :func:`numpy.fft.fftfreq`) [m, rad].
    energy : numpy.ndarray
        (2n, samples): the kinetic-energy-weighted share of each harmonic [kg m², kg m²].
    harmonics : numpy.ndarray
        The integer harmonics m of the spectra's columns.
    """

    rpm: float
    multipliers: np.ndarray
    vectors: np.ndarray
    spectra: np.ndarray
    energy: np.ndarray
    harmonics: np.ndarray

    @property
    def principal(self) -> np.ndarray:
        """ln μ / T, the principal exponents [1/s] (frequency in (-Ω/2, Ω/2])."""
        period = 2 * math.pi / (self.rpm * math.pi / 30.0)
        return np.log(self.multipliers.astype(complex)) / period


def floquet_modes(case: RotorCase, rpm: float, *, samples: int = FLOQUET_SAMPLES,
                  integrator: str | None = None) -> FloquetModes:
    """The monodromy matrix's eigen-decomposition at one speed, each mode's periodic part
    in the fixed frame Fourier-analysed (:func:`floquet_stability` for the method).

    Parameters
    ----------
    case : RotorCase
    rpm : float
        Rotor speed [rpm], > 0.
    samples : int
        Azimuths per revolution of the periodic part.
    integrator : str, optional
        ``"cyclic"``: DOP853 over one N-th of the revolution and the rest by the rotor's
        cyclic symmetry (:func:`~hingeless.analyses.monodromy.cyclic_history`), where the
        blades are identical and N divides ``samples`` (the whole revolution otherwise);
        ``"dop853"``: the whole revolution, the reference. Both at :data:`~hingeless.analyses.monodromy.FLOQUET_RTOL`.
        Default: cyclic for the elastic blade (3.3 times faster), DOP853 for the rigid
        lag blade (its 12 states integrate as fast either way).

    Raises
    ------
    ConvergenceError
        If the integration fails.
    hingeless.errors.ParameterError
        For an unknown integrator.
    """
    omega = rpm * math.pi / 30.0
    period = 2 * math.pi / omega
    system = _PeriodicSystem(case, rpm)
    n = system.size

    times = np.linspace(0.0, period, samples + 1)
    cyclic = (not case.inoperative_dampers and case.blades >= 2
              and samples % case.blades == 0 and system.coupling is None)
    chosen = integrator or ("cyclic" if cyclic else "dop853")
    if chosen == "cyclic" and cyclic:
        history = cyclic_history(system, times, rpm)
    elif chosen in ("cyclic", "dop853"):
        history = dop853_history(system, times, rpm)
    else:
        raise ParameterError(f"integrator must be 'cyclic' or 'dop853', got {integrator!r}")
    monodromy = history[:, :, -1]
    multipliers, vectors = scipy_linalg().eig(monodromy)
    blade = blade_matrices(case.blade, omega)
    nb = blade.mass.shape[0]
    weights, spans = _weights(case, blade)
    transform = np.column_stack([_to_fixed(case, nb, column[:, None], np.zeros(1))[:, 0]
                                 for column in np.eye(n)])  # at ψ = 0
    vectors = _split_double(multipliers, vectors, transform, weights, spans, 1.0)
    spectra, energy = [], []
    for j, mu in enumerate(multipliers):
        principal = complex(np.log(complex(mu))) / period
        motion = np.einsum("scj,c->sj", history[:n, :, :-1], vectors[:, j])
        periodic = motion * np.exp(-principal * times[:-1])[None, :]
        fixed = _to_fixed(case, nb, periodic, omega * times[:-1])
        spectrum = np.fft.fft(fixed, axis=1) / samples  # (coordinate, harmonic)
        spectra.append(spectrum)
        energy.append(weights @ np.abs(spectrum) ** 2)
    return FloquetModes(rpm=float(rpm), multipliers=multipliers, vectors=vectors,
                        spectra=np.array(spectra), energy=np.array(energy),
                        harmonics=np.fft.fftfreq(samples, 1.0 / samples))


def floquet_root(case: RotorCase, modes: FloquetModes, j: int, column: int) -> RotorRoot:
    """The root of multiplier ``j`` with the fixed-frame frequency of the harmonic in
    ``column`` of its spectrum: λ = ln μ / T + i m Ω."""
    omega = modes.rpm * math.pi / 30.0
    eigenvalue = modes.principal[j] + 1j * modes.harmonics[column] * omega
    return _root(case, complex(eigenvalue), modes.spectra[j][:, column], omega,
                 blade_matrices(case.blade, omega))


def floquet_stability(case: RotorCase, rpm: float, *,
                      samples: int = FLOQUET_SAMPLES) -> RotorStability:
    """The rotor's roots at one speed by Floquet analysis over one revolution.

    The monodromy matrix Φ(T), T = 2π/Ω, by integrating Φ' = A(t) Φ (DOP853, relative
    tolerance :data:`~hingeless.analyses.monodromy.FLOQUET_RTOL`) with the state at ``samples`` azimuths kept. Each
    multiplier μ gives σ = ln|μ| / T and a frequency arg(μ)/T known modulo Ω; the mode's
    periodic part p(t) = e^{-λ₀ t} Φ(t) v, seen in the fixed frame, has one dominant
    harmonic m (by the kinetic-energy weights), and the frequency is arg(μ)/T + m Ω. For a
    time-invariant case p has the one harmonic exactly, so the roots are the multiblade
    ones (``tests/test_ground_resonance.py``). A sweep keeps the harmonic consistent along
    each tracked branch instead (:mod:`hingeless.analyses.rotor_sweep`).

    Parameters
    ----------
    case : RotorCase
    rpm : float
        Rotor speed [rpm], > 0.
    samples : int
        Azimuths per revolution of the periodic part (even, >= 16).

    Raises
    ------
    ConvergenceError
        If the integration fails.
    """
    modes = floquet_modes(case, rpm, samples=samples)
    roots = []
    for j, mu in enumerate(modes.multipliers):
        column = int(np.argmax(modes.energy[j]))
        if modes.principal[j].imag + modes.harmonics[column] * rpm * math.pi / 30.0 < 0.0 \
                and mu.imag != 0.0:
            continue  # the conjugate multiplier's root, kept with ω > 0
        roots.append(floquet_root(case, modes, j, column))
    return RotorStability(rpm=float(rpm), roots=_ordered(roots), method="floquet")


def rotor_stability(case: RotorCase, rpm: float, *, method: str | None = None) -> RotorStability:
    """The rotor's roots at one speed: multiblade if the case is time-invariant (identical
    blades, isotropic support, N >= 3), Floquet otherwise, or as ``method`` says
    (``"multiblade"`` only for a time-invariant case).

    Raises
    ------
    hingeless.errors.ParameterError
        For an unknown method, or multiblade asked for a periodic case.
    """
    chosen = method or ("multiblade" if case.time_invariant else "floquet")
    if chosen == "multiblade":
        if not case.time_invariant:
            raise ParameterError(
                "method 'multiblade' needs identical blades on an isotropic support with at "
                "least 3 blades; this case is periodic: use 'floquet'")
        return multiblade_stability(case, rpm)
    if chosen == "floquet":
        return floquet_stability(case, rpm)
    raise ParameterError(f"method must be 'multiblade' or 'floquet', got {method!r}")
