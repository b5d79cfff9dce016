"""Spanwise section properties of a nonuniform blade, nondimensional, and their values at
the quadrature nodes.

A :class:`Sections` table gives, at radial stations, the distributions of the blade's
properties **relative to the reference values** that the scalar fields of
:class:`hingeless.model.parameters.Blade` hold (Λ1, Λ2, κ, c/R, μ = k_m/R, (k_A/k_m)²), so
that a reference value scales its whole distribution (``--set lambda_flap=...`` and the
Campbell diagram's Λ/s² keep working) and a table of ones is the uniform blade. Between
stations every column is interpolated linearly (docs/theory.md §16.1); products such as the
polar inertia m(k_m1² + k_m2²) are formed at the nodes from the interpolated columns.

Columns and their units (all nondimensional):

=====================  ==========================================================  ======
column                 meaning                                                     unit
=====================  ==========================================================  ======
``r``                  radial station from the rotation axis; increasing, from     R
                       the root cutout (the clamp) to 1
``mass``               mass per unit length m(x)/m_ref                             -
``flap_stiffness``     EI_flap(x)/EI_flap,ref (times Λ1 gives the local Λ1)        -
``lag_stiffness``      EI_lag(x)/EI_lag,ref                                        -
``torsion_stiffness``  GJ(x)/GJ_ref                                                -
``chord``              c(x)/c_ref                                                  -
``mass_radius``        k_m(x)/k_m,ref (about the elastic axis)                     -
``mass_radius_flap``   k_m1(x)/k_m,ref (about the chord)                           -
``mass_radius_lag``    k_m2(x)/k_m,ref (about the normal to the chord)             -
``tension_radius``     k_A(x)/k_A,ref                                              -
``twist``              pretwist θ_tw(x), nose up                                   rad
``cg_offset``          centre of mass ahead of the elastic axis                    R
``aero_offset``        aerodynamic centre ahead of the elastic axis                R
``cg_offset_flap``     centre of mass along the chord's normal e₃ from the         R
                       elastic axis (up at zero pitch)
``tension_offset``     tension centre ahead of the elastic axis                    R
``tension_offset_flap`` tension centre along the chord's normal e₃                 R
=====================  ==========================================================  ======

The last three (docs/theory.md §16.8) are optional and default to 0, like ``twist``,
``cg_offset`` and ``aero_offset``; a table that leaves them out (or gives zeros) is the
blade without them, bit for bit.

The mass radii are about the elastic axis, so mass_radius² = mass_radius_flap² +
mass_radius_lag² at every station (checked to 1e-4 relative, which values written to 6
significant digits pass); a ``mass_radius`` left out (None) is derived from the other two.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from ..errors import ParameterError

__all__ = ["Sections", "SECTION_PROFILES", "NodeProperties", "node_properties",
           "weighted_mean"]

#: Columns of a :class:`Sections` table (besides ``r``), in order.
SECTION_PROFILES: tuple[str, ...] = (
    "mass", "flap_stiffness", "lag_stiffness", "torsion_stiffness", "chord", "mass_radius",
    "mass_radius_flap", "mass_radius_lag", "tension_radius", "twist", "cg_offset",
    "aero_offset", "cg_offset_flap", "tension_offset", "tension_offset_flap")

#: The offsets of docs/theory.md §16.8: written by :meth:`Sections.to_dict` only when not
#: all zero (a table without them reads and writes as before).
NORMAL_AND_TENSION_OFFSETS: tuple[str, ...] = ("cg_offset_flap", "tension_offset",
                                               "tension_offset_flap")
_OFFSETS = ("cg_offset", "aero_offset") + NORMAL_AND_TENSION_OFFSETS

_OPTIONAL = {"twist": 0.0, "cg_offset": 0.0, "aero_offset": 0.0, "cg_offset_flap": 0.0,
             "tension_offset": 0.0, "tension_offset_flap": 0.0}
_POSITIVE = ("mass", "flap_stiffness", "lag_stiffness", "torsion_stiffness", "chord",
             "mass_radius")
_NONNEGATIVE = ("mass_radius_flap", "mass_radius_lag", "tension_radius")
GYRATION_TOLERANCE = 1e-6  # relative excess of |cg_offset| over k_m2 allowed (rounding)
#: Relative mismatch allowed between mass_radius and √(mass_radius_flap² + mass_radius_lag²):
#: values written to 6 significant digits (rounding errors up to 5e-6 each) pass.
MASS_RADII_TOLERANCE = 1e-4


def derived_mass_radius(k_flap: float, k_lag: float) -> float:
    """The polar mass radius k_m = √(k_m1² + k_m2²) of the principal ones (any unit)."""
    return math.hypot(k_flap, k_lag)


def check_mass_radii(k_m: float, k_flap: float, k_lag: float, where: str,
                     unit: str = "") -> None:
    """Raise a one-line ParameterError unless k_m = √(k_m1² + k_m2²) to
    :data:`MASS_RADII_TOLERANCE` (relative).

    The mass radii are about the elastic axis, principal directions along and normal to the
    chord (docs/theory.md §16.1), so the polar one is made of the other two. ``where`` names
    the station in the message; ``unit`` is that of the radii (``" m"`` in SI tables).
    """
    polar = derived_mass_radius(k_flap, k_lag)
    if abs(k_m - polar) > MASS_RADII_TOLERANCE * k_m:
        raise ParameterError(
            f"{where} mass_radius = {k_m:.6g}{unit} differs from √(mass_radius_flap² + "
            f"mass_radius_lag²) = {polar:.6g}{unit} by {abs(k_m - polar) / k_m:.2g} relative, "
            f"more than the {MASS_RADII_TOLERANCE:g} allowed (values to 6 significant digits "
            "pass; leave the mass_radius column out to derive it; the radii are about the "
            "elastic axis, principal directions along and normal to the chord)")


#: Largest allowed ratio of a property to its reference value.
MAX_RATIO = 1e4


def _column(name: str, values: Any, count: int | None) -> tuple[float, ...]:
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        raise ParameterError(f"sections: column {name!r} must be a list of numbers, one per "
                             f"station, got {values!r}")
    out = []
    for k, value in enumerate(values):
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(
                float(value)):
            raise ParameterError(f"sections: {name} at station {k + 1} must be a finite "
                                 f"number, got {value!r}")
        out.append(float(value))
    if count is not None and len(out) != count:
        raise ParameterError(f"sections: column {name!r} has {len(out)} stations, column "
                             f"'r' has {count}")
    return tuple(out)


@dataclass(frozen=True)
class Sections:
    """Spanwise distributions of a nonuniform blade, relative to the Blade's reference values.

    Parameters
    ----------
    r : sequence of float
        Radial stations from the rotation axis, strictly increasing, the first at the root
        cutout (the clamp, ``Blade.root_cutout``) or inboard of it, the last at 1 [R].
    mass, flap_stiffness, lag_stiffness, torsion_stiffness, chord, mass_radius : sequence of float
        Ratios to the reference mass per length, Λ1, Λ2, κ, c/R and k_m/R; each > 0 and
        <= 1e4 [-].
    mass_radius_flap, mass_radius_lag : sequence of float
        k_m1 and k_m2 in units of the reference k_m; >= 0, with mass_radius² =
        mass_radius_flap² + mass_radius_lag² to 1e-4 relative (mass_radius None derives it
        from them) [-].
    tension_radius : sequence of float
        k_A in units of the reference k_A = k_m,ref √((k_A/k_m)²); >= 0 [-].
    twist : sequence of float, optional
        Pretwist θ_tw(x), nose up, added to the collective; default 0 [rad].
    cg_offset, aero_offset : sequence of float, optional
        Chordwise distance of the centre of mass and of the aerodynamic centre ahead of the
        elastic axis; default 0 [R].
    cg_offset_flap : sequence of float, optional
        Distance of the centre of mass from the elastic axis along the normal to the chord
        e₃ (up at zero pitch, docs/theory.md §16.8); default 0 [R].
    tension_offset, tension_offset_flap : sequence of float, optional
        The tension centre (where the section's axial force acts: the area centroid of its
        axial stiffness) ahead of the elastic axis along the chord and along its normal;
        default 0 [R].

    Raises
    ------
    hingeless.errors.ParameterError
        A one-line message naming the column and the station.
    """

    r: tuple
    mass: tuple
    flap_stiffness: tuple
    lag_stiffness: tuple
    torsion_stiffness: tuple
    chord: tuple
    mass_radius: tuple
    mass_radius_flap: tuple
    mass_radius_lag: tuple
    tension_radius: tuple
    twist: tuple | None = None
    cg_offset: tuple | None = None
    aero_offset: tuple | None = None
    cg_offset_flap: tuple | None = None
    tension_offset: tuple | None = None
    tension_offset_flap: tuple | None = None

    def __post_init__(self) -> None:
        r = _column("r", self.r, None)
        if len(r) < 2:
            raise ParameterError(f"sections: at least 2 stations are needed, got {len(r)}")
        for k in range(1, len(r)):
            if not r[k] > r[k - 1]:
                raise ParameterError(f"sections: r must increase from station to station, "
                                     f"got {r[k - 1]:g} then {r[k]:g} at station {k + 1}")
        if r[0] < 0.0 or abs(r[-1] - 1.0) > 1e-9:
            raise ParameterError(f"sections: the stations must run from the root (r >= 0) to "
                                 f"the tip (r = 1), got r = {r[0]:g} to {r[-1]:g}")
        object.__setattr__(self, "r", r)
        derive = self.mass_radius is None
        for name in SECTION_PROFILES:
            values = getattr(self, name)
            if values is None and name == "mass_radius":
                continue  # derived from the principal radii, below
            if values is None:
                values = (_OPTIONAL[name],) * len(r)
            values = _column(name, values, len(r))
            for k, value in enumerate(values):
                if name in _POSITIVE and not 0.0 < value <= MAX_RATIO:
                    raise ParameterError(f"sections: {name} at station {k + 1} must be > 0 "
                                         f"and <= {MAX_RATIO:g} (a ratio to its reference), "
                                         f"got {value:g}")
                if name in _NONNEGATIVE and not 0.0 <= value <= MAX_RATIO:
                    raise ParameterError(f"sections: {name} at station {k + 1} must be >= 0 "
                                         f"and <= {MAX_RATIO:g}, got {value:g}")
                if name == "twist" and abs(value) > 1.0:
                    raise ParameterError(f"sections: twist at station {k + 1} must be within "
                                         f"±1 rad, got {value:g}")
                if name in _OFFSETS and abs(value) > 0.2:
                    raise ParameterError(f"sections: {name} at station {k + 1} must be within "
                                         f"±0.2 (fraction of R), got {value:g}")
            object.__setattr__(self, name, values)
        if derive:
            polar = tuple(derived_mass_radius(k1, k2) for k1, k2 in
                          zip(self.mass_radius_flap, self.mass_radius_lag))
            for k, value in enumerate(polar):
                if not 0.0 < value <= MAX_RATIO:
                    raise ParameterError(f"sections: mass_radius at station {k + 1}, derived "
                                         "from mass_radius_flap and mass_radius_lag, must be "
                                         f"> 0 and <= {MAX_RATIO:g}, got {value:g}")
            object.__setattr__(self, "mass_radius", polar)
        for k in range(len(r)):
            check_mass_radii(self.mass_radius[k], self.mass_radius_flap[k],
                             self.mass_radius_lag[k], f"sections: at station {k + 1}")

    def to_dict(self) -> dict[str, list[float]]:
        """The table as lists, one per column (a ``[sections]`` table of a case file)."""
        return {f.name: list(getattr(self, f.name)) for f in fields(self)
                if f.name not in NORMAL_AND_TENSION_OFFSETS
                or any(v != 0.0 for v in getattr(self, f.name))}

    @property
    def has_offsets(self) -> bool:
        """True if a centre-of-mass, aerodynamic-centre or tension-centre offset is not zero
        somewhere."""
        return any(v != 0.0 for name in _OFFSETS for v in getattr(self, name))

    @property
    def has_twist(self) -> bool:
        """True if the pretwist is not zero somewhere."""
        return any(v != 0.0 for v in self.twist)


def weighted_mean(r, values, root: float, tip: float = 1.0) -> float:
    """The r²-weighted mean over [root, tip] of the piecewise-linear interpolant of ``values``.

    ∫ f r² dr / ∫ r² dr, exact (two Gauss points per interval: the integrand is cubic).
    The reference values of a section table are these means, so that the reference mass
    gives the blade's flap inertia about the axis, I_b = m_ref (tip³ − root³)/3.
    """
    r = np.asarray(r, dtype=float)
    values = np.asarray(values, dtype=float)
    points = np.concatenate([[root], r[(r > root) & (r < tip)], [tip]])
    g = 0.5 / np.sqrt(3.0)
    lo, hi = points[:-1], points[1:]
    mid, half = 0.5 * (lo + hi), hi - lo
    total = 0.0
    for t in (-g, g):
        s = mid + t * half
        total = total + np.sum(0.5 * half * np.interp(s, r, values) * s * s)
    return float(total / ((tip**3 - root**3) / 3.0))


@dataclass(frozen=True, eq=False)
class NodeProperties:
    """The section properties at the quadrature nodes, in the units of the residual.

    Attributes
    ----------
    mass : ndarray (G,)
        m(x) [m_ref].
    flap_stiffness, lag_stiffness, torsion_stiffness : ndarray (G,)
        Λ1(x), Λ2(x), κ(x) [m_ref Ω² R⁴].
    chord : ndarray (G,)
        c(x)/c_ref [-].
    polar_inertia : ndarray (G,)
        m (k_m1² + k_m2²) [m_ref R²], from the interpolated principal radii.
    inertia_difference : ndarray (G,)
        m (k_m2² − k_m1²) [m_ref R²], the propeller-moment coefficient.
    tension_radius_squared : ndarray (G,)
        k_A² [R²].
    twist, cg_offset, aero_offset : ndarray (G,)
        θ_tw [rad], x_I [R] and x_A [R] (ahead of the elastic axis).
    twist_slope : ndarray (G,)
        θ_tw′, the slope of the piecewise-linear pretwist on the node's interval [rad/R].
    cg_offset_flap, tension_offset, tension_offset_flap : ndarray (G,)
        z_I, x_T, z_T [R] (docs/theory.md §16.8).
    """

    mass: np.ndarray
    flap_stiffness: np.ndarray
    lag_stiffness: np.ndarray
    torsion_stiffness: np.ndarray
    chord: np.ndarray
    polar_inertia: np.ndarray
    inertia_difference: np.ndarray
    tension_radius_squared: np.ndarray
    twist: np.ndarray
    cg_offset: np.ndarray
    aero_offset: np.ndarray
    twist_slope: np.ndarray
    cg_offset_flap: np.ndarray | float = 0.0
    tension_offset: np.ndarray | float = 0.0
    tension_offset_flap: np.ndarray | float = 0.0


def node_properties(blade, x) -> NodeProperties:
    """Interpolate ``blade.sections`` linearly onto the radii ``x`` and scale by the
    reference values of ``blade`` (:class:`NodeProperties`)."""
    table = blade.sections
    r = np.asarray(table.r)

    def at(name):
        return np.interp(x, r, np.asarray(getattr(table, name)))

    mu2 = blade.gyration_radius**2
    mass = at("mass")
    k1, k2 = at("mass_radius_flap"), at("mass_radius_lag")
    return NodeProperties(
        mass=mass,
        flap_stiffness=blade.lambda_flap * at("flap_stiffness"),
        lag_stiffness=blade.lambda_lag * at("lag_stiffness"),
        torsion_stiffness=blade.kappa * at("torsion_stiffness"),
        chord=at("chord"),
        # The principal radii are interpolated, their sum is the polar radius: I_p = I₁ + I₂
        # holds at every point (k_m, interpolated on its own, would break it between
        # stations; it is checked against them at the stations).
        polar_inertia=mu2 * mass * (k1 * k1 + k2 * k2),
        inertia_difference=mu2 * mass * (k2 * k2 - k1 * k1),
        tension_radius_squared=mu2 * blade.trapeze_ratio * at("tension_radius") ** 2,
        twist=at("twist"),
        cg_offset=at("cg_offset"),
        aero_offset=at("aero_offset"),
        twist_slope=_slope(r, np.asarray(table.twist), x),
        cg_offset_flap=at("cg_offset_flap"),
        tension_offset=at("tension_offset"),
        tension_offset_flap=at("tension_offset_flap"),
    )


def _slope(r, values, x):
    """Slope of the piecewise-linear interpolant at x (nodes never sit on a station)."""
    index = np.clip(np.searchsorted(r, x) - 1, 0, len(r) - 2)
    return (values[index + 1] - values[index]) / (r[index + 1] - r[index])
