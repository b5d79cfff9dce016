"""Mode shapes: the flap, lag and torsion deflections along the span of one root.

A root's eigenvector holds the generalized coordinates (lag V_j, flap W_j, torsion Φ_j; the
rigid blade's ζ, β); the deflections are those coordinates times the basis shapes
(:mod:`hingeless.model.modes`): v(x) = Σ V_j ψ_j(x), w(x) = Σ W_j ψ_j(x),
φ(x) = Σ Φ_j ϑ_j(x), with ψ_j the cantilever bending shapes and ϑ_j the torsion shapes,
both clamped at the root cutout e (zero inboard of it); for the rigid blade v = x ζ,
w = x β, φ = 0. The shape is normalized by its **reference direction**, the one holding
the largest share of the root's kinetic energy (the root's ``dominant`` direction): that
component's largest modulus over the span (on a fine grid) is 1, real and positive; the
others keep their size relative to it (w, v in R, φ in rad per R of the reference
deflection; per rad when the reference is torsion). In vacuo the shapes are real; in air
a mode is complex (its components are not in phase) and :attr:`ModeShape.phase` gives each
direction's phase. Functions here never print.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError
from ..model.equations import DIRECTIONS
from ..model.modes import bending_shapes, torsion_shapes

__all__ = ["ModeShape", "mode_shape", "NORMALIZATION_POINTS", "SHAPE_POINTS"]

SHAPE_POINTS = 101
"""Default stations of :func:`mode_shape`: evenly spaced from the root cutout to the tip."""

NORMALIZATION_POINTS = 801
"""Stations on which the reference component's largest value is found for the
normalization (the same for every grid ``x``, so that the shape does not depend on it)."""


@dataclass(frozen=True)
class ModeShape:
    """Flap, lag and torsion deflections along the span of one root, normalized.

    Attributes
    ----------
    x : ndarray, shape (m,)
        Radial stations [R].
    flap, lag, twist : ndarray of complex, shape (m,)
        w (up) and v (toward the leading edge) [R] and the elastic twist φ (nose up) [rad]
        of the mode, scaled so that the reference direction's largest value over the span
        is 1 (real, > 0).
    name : str or None
        The root's name (``"lag 1"``; None for an unnamed analysis).
    eigenvalue : complex
        The root s = real + i frequency [per rev; of the nominal speed for a Campbell
        diagram].
    speed : float or None
        Rotor speed ratio Ω/Ω₀ of a Campbell diagram's root; None otherwise.
    reference : str
        The direction normalized to 1 (``"flap"``, ``"lag"``, ``"torsion"``): the one with
        the largest kinetic-energy share.
    """

    x: np.ndarray = field(repr=False)
    flap: np.ndarray = field(repr=False)
    lag: np.ndarray = field(repr=False)
    twist: np.ndarray = field(repr=False)
    name: str | None
    eigenvalue: complex
    speed: float | None = None
    reference: str = "flap"

    @property
    def frequency(self) -> float:
        """Frequency Im s [per rev]."""
        return float(self.eigenvalue.imag)

    @property
    def real(self) -> float:
        """Real part Re s [per rev]; positive is unstable."""
        return float(self.eigenvalue.real)

    @property
    def damping_ratio(self) -> float:
        """−Re s/|s| [-] (0 for a zero root)."""
        modulus = abs(self.eigenvalue)
        return float(-self.eigenvalue.real / modulus) if modulus > 0 else 0.0

    def components(self) -> dict:
        """``{"flap": w, "lag": v, "torsion": φ}`` (complex arrays)."""
        return {"flap": self.flap, "lag": self.lag, "torsion": self.twist}

    @property
    def amplitude(self) -> dict:
        """Largest modulus of each direction over the stations ``x`` [R, R, rad]."""
        return {d: float(np.max(np.abs(v))) if v.size else 0.0
                for d, v in self.components().items()}

    @property
    def phase(self) -> dict:
        """Phase of each direction at its largest modulus, relative to the reference
        component (0 there) [rad]; None for a direction with no deflection (below 10⁻⁹ of
        the reference: rounding)."""
        out = {}
        for direction, values in self.components().items():
            if not values.size or np.max(np.abs(values)) <= 1e-9:
                out[direction] = None
                continue
            out[direction] = float(np.angle(values[int(np.argmax(np.abs(values)))]))
        return out

    @property
    def complexity(self) -> float:
        """How far the mode is from a real one: the largest ratio, over the directions, of
        a component's largest |Im| to its largest modulus (0 for a real, in-vacuo mode;
        directions below 10⁻⁹ of the reference are rounding and left out) [-]."""
        out = 0.0
        for values in self.components().values():
            peak = float(np.max(np.abs(values))) if values.size else 0.0
            if peak > 1e-9:
                out = max(out, float(np.max(np.abs(values.imag))) / peak)
        return out

    def to_dict(self) -> dict:
        """JSON-ready record: ``x``, the real and imaginary parts of ``tip_flap``-style
        components along the span, ``name``, ``real``, ``frequency``, ``damping_ratio``."""
        record = {"name": self.name, "real": self.real, "frequency": self.frequency,
                  "damping_ratio": self.damping_ratio, "speed": self.speed,
                  "reference": self.reference, "x": self.x.tolist()}
        for key, values in (("flap", self.flap), ("lag", self.lag), ("twist", self.twist)):
            record[key] = values.real.tolist()
            record[f"{key}_imag"] = values.imag.tolist()
        return record


def _equations_of(case):
    from ..model.equations import BladeEquations
    from .analysis import build_equations

    if isinstance(case, BladeEquations):
        return case
    return build_equations(case)


def _fields(equations, vector, x):
    """w, v, φ of the coordinates ``vector`` at the stations ``x`` (complex)."""
    vector = np.asarray(vector, dtype=complex)
    nb, nt = equations.nb, equations.nt
    if equations.rigid:
        return vector[nb] * x, vector[0] * x, np.zeros_like(x, dtype=complex)
    cutout = float(getattr(equations.blade, "root_cutout", 0.0))
    length = 1.0 - cutout
    xi = np.clip((x - cutout) / length, 0.0, 1.0)
    outboard = x >= cutout
    bend = bending_shapes(xi, nb)[0] / math.sqrt(length) * outboard
    v = vector[:nb] @ bend
    w = vector[nb:2 * nb] @ bend
    if nt:
        phi = vector[2 * nb:] @ (torsion_shapes(xi, nt)[0] / math.sqrt(length) * outboard)
    else:
        phi = np.zeros_like(x, dtype=complex)
    return w, v, phi


def _stations(x, cutout: float) -> np.ndarray:
    if x is None:
        return np.linspace(cutout, 1.0, SHAPE_POINTS)
    x = np.atleast_1d(np.asarray(x, dtype=float))
    if x.ndim != 1 or x.size == 0 or not np.all(np.isfinite(x)) or x.min() < 0 or x.max() > 1:
        raise ParameterError("x must be one or more finite radial stations from 0 to 1 [R]")
    return x


def _select(names, root, count: int, what: str) -> int:
    """Index of ``root`` (an index, or a name among ``names``)."""
    if isinstance(root, str):
        if root in names:
            return list(names).index(root)
        known = ", ".join(n for n in names if n)
        raise ParameterError(f"no {what} named {root!r}; the {what}s are {known}")
    if isinstance(root, (bool, np.bool_)) or not isinstance(root, (int, np.integer)) \
            or not 0 <= int(root) < count:
        raise ParameterError(f"root must be a name or an index from 0 to {count - 1}, "
                             f"got {root!r}")
    return int(root)


def mode_shape(result, root, x=None, *, case=None, speed: float | None = None) -> ModeShape:
    """The flap, lag and torsion deflections along the span of one root.

    Parameters
    ----------
    result : Stability or Campbell
        A linear analysis (:func:`hingeless.stability_at`; give ``case``) or a Campbell
        diagram (:func:`hingeless.campbell`, which knows its case).
    root : str or int
        The root's name (``"lag 1"``, ``"inflow"``; a Campbell branch name), or its index
        in ``result.roots`` (a Campbell diagram: in ``result.names``).
    x : array_like, optional
        Radial stations, 0 to 1 [R]; default :data:`SHAPE_POINTS` from the root cutout to
        the tip.
    case : Case, str or BladeEquations
        The case analysed (a Stability only).
    speed : float, optional
        Of a Campbell diagram: the speed ratio Ω/Ω₀ of the root, one of ``result.speed``
        (default: the nominal speed 1 if computed, else the speed nearest to it).

    Returns
    -------
    ModeShape
        Normalized so that the component of the direction with the largest kinetic-energy
        share is 1 where it is largest, real and positive.

    Raises
    ------
    hingeless.errors.ParameterError
        For an unknown root or speed, stations outside 0–1, or a Stability without
        ``case``.
    """
    from .campbell_diagram import Campbell

    if isinstance(result, Campbell):
        if result.modes is None:
            raise ParameterError("this Campbell diagram has no mode vectors")
        speeds = np.asarray(result.speed, dtype=float)
        if speed is None:
            step = int(np.argmin(np.abs(speeds - 1.0)))
        else:
            near = np.flatnonzero(np.abs(speeds - float(speed)) <= 1e-9 * max(1.0, speed))
            if not near.size:
                raise ParameterError(
                    f"speed {speed:g} is not one of the Campbell diagram's speeds "
                    f"({', '.join(f'{s:g}' for s in speeds[:12])}"
                    f"{', ...' if speeds.size > 12 else ''})")
            step = int(near[0])
        j = _select(result.names, root, result.branches, "branch")
        value = result.eigenvalues[step, j]
        if np.isnan(value.real):
            raise ParameterError(f"branch {result.names[j]!r} has no root at speed "
                                 f"{speeds[step]:g}")
        equations = _equations_of(result.case)
        vector, name, at = result.modes[step, :, j], result.names[j], float(speeds[step])
        shares = result.fractions[step, j]
    else:
        if case is None:
            raise ParameterError("mode_shape of a Stability needs case= (the case analysed)")
        names = [r.name for r in result.roots]
        j = _select(names, root, len(result.roots), "root")
        equations = _equations_of(case)
        if result.modes.shape[0] != equations.size:
            raise ParameterError(
                f"case= has {equations.size} coordinates, the analysis {result.modes.shape[0]}:"
                " give the case that was analysed")
        value = complex(result.roots[j].real, result.roots[j].imag)
        vector, name, at = result.modes[:, j], result.roots[j].name, None
        shares = result.fractions[j]
    cutout = 0.0 if equations.rigid else float(getattr(equations.blade, "root_cutout", 0.0))
    stations = _stations(x, cutout)
    fine = np.linspace(cutout, 1.0, NORMALIZATION_POINTS)
    reference = DIRECTIONS[int(np.argmax(np.nan_to_num(shares, nan=-1.0)))]
    parts = dict(zip(("flap", "lag", "torsion"), _fields(equations, vector, fine)))
    peak = parts[reference]
    scale = peak[int(np.argmax(np.abs(peak)))]
    if not abs(scale) > 0.0:
        raise ParameterError(f"root {name!r} has no structural deflection to draw")
    w, v, phi = (p / scale for p in _fields(equations, vector, stations))
    return ModeShape(x=stations, flap=w, lag=v, twist=phi, name=name,
                     eigenvalue=complex(value), speed=at, reference=reference)
