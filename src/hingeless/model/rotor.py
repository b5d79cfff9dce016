"""A rotor of N blades on a hub that moves in the plane of the rotor (ground resonance).

A rotor case is a case file with a ``[support]`` table: the hub's support (landing gear,
fuselage) in x and y, the rotor (``blades``, ``rpm``, ``inoperative_dampers``) and the
blade, here the rigid articulated or equivalent-hinge lag blade given in SI units. Every
value is checked once, when the case is made: a bad one is a
:class:`~hingeless.errors.ParameterError` (or :class:`~hingeless.errors.CaseFileError` for
the file's form) of one line naming the key and what is allowed.

The seam for other blade models is :class:`HubBlade`: anything that gives one blade's
rotating-frame mass, damping and stiffness matrices and its coupling with the hub's
in-plane acceleration (:class:`BladeMatrices`) can sit on the hub; the rotor's equations
(:mod:`hingeless.analyses.ground_resonance`) are assembled from that alone. The rigid lag
blade :class:`LagBlade` is the first such model; the elastic hingeless blade (its modal
M, C, K and the modal first moments ∫ m φ dr) is the next.

Units: SI throughout (kg, m, s, rad); the rotor speed in rpm in the file.
"""

from __future__ import annotations

import dataclasses
import math
import os
import tomllib
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from hingeless.errors import CaseFileError, ParameterError

__all__ = [
    "BladeMatrices",
    "HubBlade",
    "LagBlade",
    "Support",
    "RotorCase",
    "MAX_BLADES",
    "load_rotor_case",
    "rotor_case_from_mapping",
    "is_rotor_case_file",
]

#: The largest number of blades a rotor case may have.
MAX_BLADES = 20


def _number(where: str, value: Any, unit: str, *, positive: bool) -> float:
    """A finite real number, > 0 (``positive``) or >= 0; else a one-line ParameterError."""
    allowed = "> 0" if positive else ">= 0"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{where} must be a number {allowed} [{unit}], got {value!r}")
    number = float(value)
    if not math.isfinite(number) or (number <= 0.0 if positive else number < 0.0):
        raise ParameterError(f"{where} must be a finite number {allowed} [{unit}], got "
                             f"{value!r}")
    return number


@dataclasses.dataclass(frozen=True)
class BladeMatrices:
    """One blade's linear equations on the moving hub, in its own rotating coordinates q.

    M q̈ + C q̇ + K q + b (-ẍ sin ψ + ÿ cos ψ) = 0, with ψ the blade's azimuth and
    (x, y) the hub's displacement in the fixed frame; the blade's root shear on the hub is
    the second derivative of its in-plane first moment bᵀq (docs/theory.md, "Ground
    resonance").

    Attributes
    ----------
    mass : numpy.ndarray
        M, (n, n) [kg m² for a lag angle].
    damping : numpy.ndarray
        C, (n, n) [N m s].
    stiffness : numpy.ndarray
        K, (n, n), the centrifugal stiffness included [N m].
    coupling : numpy.ndarray
        b, (n,): the in-plane (lead-lag) first moment of each coordinate [kg m].
    total_mass : float
        The blade's mass, carried by the hub [kg].
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    coupling: np.ndarray
    total_mass: float


class HubBlade(Protocol):
    """A blade model that can sit on the moving hub: the seam for new blade models."""

    def hub_matrices(self, rotor_speed: float, *, damper: bool = True) -> BladeMatrices:
        """The blade's :class:`BladeMatrices` at the rotor speed Ω [rad/s]; ``damper``
        False: its lag damper inoperative."""


@dataclasses.dataclass(frozen=True)
class LagBlade:
    """The rigid articulated (or equivalent-hinge) lag blade: one lag angle ζ about a
    hinge at ``hinge_offset`` e from the rotor axis, with a viscous damper and a spring.

    Its equation on a fixed hub: I ζ̈ + c ζ̇ + (k + S e Ω²) ζ = 0, so the rotating lag
    frequency is ν Ω with ν² = (k / Ω² + S e) / I.

    Attributes
    ----------
    mass : float
        The blade's mass outboard of the hinge [kg].
    first_moment : float
        S, its first mass moment about the hinge [kg m].
    inertia : float
        I, its second mass moment about the hinge [kg m²].
    hinge_offset : float
        e, the lag hinge's distance from the rotor axis [m].
    lag_damping : float
        c, the lag damper [N m s/rad].
    lag_stiffness : float
        k, the lag spring [N m/rad].
    """

    mass: float
    first_moment: float
    inertia: float
    hinge_offset: float = 0.0
    lag_damping: float = 0.0
    lag_stiffness: float = 0.0

    def __post_init__(self) -> None:
        for name, unit, positive in (("mass", "kg", True), ("first_moment", "kg m", True),
                                     ("inertia", "kg m^2", True),
                                     ("hinge_offset", "m", False),
                                     ("lag_damping", "N m s/rad", False),
                                     ("lag_stiffness", "N m/rad", False)):
            object.__setattr__(self, name, _number(f"[blade] {name}", getattr(self, name),
                                                   unit, positive=positive))
        if self.first_moment ** 2 > self.mass * self.inertia * (1.0 + 1e-12):
            raise ParameterError(
                f"[blade] first_moment^2 = {self.first_moment ** 2:g} kg^2 m^2 must be at most"
                f" mass * inertia = {self.mass * self.inertia:g} kg^2 m^2 (a real mass "
                "distribution: S^2 <= m I)")

    def lag_frequency(self, rotor_speed: float) -> float:
        """ν, the rotating lag frequency on a fixed hub [per rev] at Ω [rad/s] (Ω > 0)."""
        return math.sqrt((self.lag_stiffness / rotor_speed ** 2
                          + self.first_moment * self.hinge_offset) / self.inertia)

    def hub_matrices(self, rotor_speed: float, *, damper: bool = True) -> BladeMatrices:
        """The blade's :class:`BladeMatrices` (one coordinate, ζ [rad]) at Ω [rad/s]."""
        stiffness = self.lag_stiffness + self.first_moment * self.hinge_offset * rotor_speed ** 2
        return BladeMatrices(
            mass=np.array([[self.inertia]]),
            damping=np.array([[self.lag_damping if damper else 0.0]]),
            stiffness=np.array([[stiffness]]),
            coupling=np.array([self.first_moment]),
            total_mass=self.mass)


@dataclasses.dataclass(frozen=True)
class Support:
    """The hub's support in the plane of the rotor: x and y, each a mass, a spring and a
    viscous damper (the blades' mass is added by the rotor's equations).

    Attributes
    ----------
    mass_x, mass_y : float
        The support's effective masses [kg], > 0.
    stiffness_x, stiffness_y : float
        Its stiffnesses [N/m], >= 0.
    damping_x, damping_y : float
        Its dampers [N s/m], >= 0.
    """

    mass_x: float
    mass_y: float
    stiffness_x: float
    stiffness_y: float
    damping_x: float = 0.0
    damping_y: float = 0.0

    def __post_init__(self) -> None:
        for name, unit, positive in (("mass_x", "kg", True), ("mass_y", "kg", True),
                                     ("stiffness_x", "N/m", False),
                                     ("stiffness_y", "N/m", False),
                                     ("damping_x", "N s/m", False),
                                     ("damping_y", "N s/m", False)):
            object.__setattr__(self, name, _number(f"[support] {name}", getattr(self, name),
                                                   unit, positive=positive))

    @property
    def isotropic(self) -> bool:
        """Whether x and y are the same support."""
        return (self.mass_x == self.mass_y and self.stiffness_x == self.stiffness_y
                and self.damping_x == self.damping_y)


@dataclasses.dataclass(frozen=True)
class RotorCase:
    """A rotor of ``blades`` blades on a support.

    Attributes
    ----------
    blade : LagBlade
        The blade (every blade the same, but for an inoperative damper).
    support : Support
    blades : int
        N, from 2 to :data:`MAX_BLADES`.
    rpm : float
        The nominal rotor speed [rpm], > 0.
    inoperative_dampers : tuple of int
        The blades (numbered from 1) whose lag damper does not work.
    name : str
    """

    blade: LagBlade
    support: Support
    blades: int
    rpm: float
    inoperative_dampers: tuple[int, ...] = ()
    name: str = "rotor"

    def __post_init__(self) -> None:
        if (isinstance(self.blades, bool) or not isinstance(self.blades, int)
                or not 2 <= self.blades <= MAX_BLADES):
            raise ParameterError(
                f"[rotor] blades must be an integer from 2 to {MAX_BLADES} for a rotor on a "
                f"support (one blade on a support is not a rotor), got {self.blades!r}")
        object.__setattr__(self, "rpm", _number("[rotor] rpm", self.rpm, "rpm",
                                                positive=True))
        dampers = self.inoperative_dampers
        if isinstance(dampers, (int, str)) or not all(
                isinstance(k, int) and not isinstance(k, bool) for k in dampers):
            raise ParameterError(
                "[rotor] inoperative_dampers must be a list of blade numbers from 1 to "
                f"{self.blades}, got {dampers!r}")
        for k in dampers:
            if not 1 <= k <= self.blades:
                raise ParameterError(
                    f"[rotor] inoperative_dampers: blade {k} is not a blade of this rotor; "
                    f"blades are numbered from 1 to {self.blades}")
        if len(set(dampers)) != len(dampers):
            raise ParameterError(f"[rotor] inoperative_dampers names a blade twice: "
                                 f"{list(dampers)!r}")
        object.__setattr__(self, "inoperative_dampers", tuple(sorted(dampers)))

    @property
    def rotor_speed(self) -> float:
        """The nominal rotor speed Ω [rad/s]."""
        return self.rpm * math.pi / 30.0

    @property
    def similar(self) -> bool:
        """Whether the blades are identical (no damper inoperative, or the damper does
        nothing anyway)."""
        return not self.inoperative_dampers or self.blade.lag_damping == 0.0

    @property
    def time_invariant(self) -> bool:
        """Whether multiblade coordinates make the equations time-invariant: identical
        blades, an isotropic support, and N >= 3."""
        return self.similar and self.support.isotropic and self.blades >= 3

    def replace(self, **changes: Any) -> RotorCase:
        """A copy with fields of the rotor, ``blade_<field>`` or ``support_<field>`` set."""
        blade = {k[6:]: v for k, v in changes.items() if k.startswith("blade_")}
        support = {k[8:]: v for k, v in changes.items() if k.startswith("support_")}
        own = {k: v for k, v in changes.items()
               if not k.startswith(("blade_", "support_"))}
        return dataclasses.replace(
            self, blade=dataclasses.replace(self.blade, **blade),
            support=dataclasses.replace(self.support, **support), **own)


_SUPPORT_KEYS = tuple(f.name for f in dataclasses.fields(Support))
_BLADE_KEYS = tuple(f.name for f in dataclasses.fields(LagBlade))
_ROTOR_KEYS = ("blades", "rpm", "inoperative_dampers")
_REQUIRED_BLADE = ("mass", "first_moment", "inertia")


def _table(data: dict, name: str, keys: tuple, required: tuple, source: str) -> dict:
    table = data.get(name)
    if not isinstance(table, dict):
        raise CaseFileError(f"{source}: a rotor case needs a table [{name}] with "
                            f"{', '.join(required or keys)}")
    for key in table:
        if key not in keys:
            raise CaseFileError(f"{source}: [{name}] has unknown key {key!r}; keys are "
                                f"{', '.join(keys)}")
    for key in required:
        if key not in table:
            raise ParameterError(f"{source}: [{name}] needs {key!r} (keys: "
                                 f"{', '.join(keys)})")
    return dict(table)


def rotor_case_from_mapping(data: dict, source: str = "rotor case") -> RotorCase:
    """A :class:`RotorCase` from a case file's parsed tables.

    Parameters
    ----------
    data : dict
        ``name`` (optional) and the tables ``[rotor]`` (``blades``, ``rpm``, optional
        ``inoperative_dampers``), ``[blade]`` and ``[support]``.
    source : str
        Named in the messages (the file's path).

    Raises
    ------
    CaseFileError
        For an unknown key or a missing table.
    ParameterError
        For a missing or out-of-range value (the message names the key and what is
        allowed).
    """
    for key in data:
        if key not in ("name", "rotor", "blade", "support"):
            raise CaseFileError(f"{source}: unknown key {key!r} in a rotor case; keys are "
                                "name and the tables [rotor], [blade], [support]")
    support_keys = _SUPPORT_KEYS
    if not isinstance(data.get("support"), dict):
        raise CaseFileError(f"{source}: 'support' must be a table [support]")
    support = _table(data, "support", support_keys, (), source)
    for axis in ("x", "y"):
        missing = [k for k in (f"mass_{axis}", f"stiffness_{axis}") if k not in support]
        if missing:
            raise ParameterError(f"{source}: [support] needs the {axis} axis: "
                                 f"{', '.join(missing)} missing (give mass_{axis} [kg], "
                                 f"stiffness_{axis} [N/m], damping_{axis} [N s/m])")
    blade = _table(data, "blade", _BLADE_KEYS, _REQUIRED_BLADE, source)
    rotor = _table(data, "rotor", _ROTOR_KEYS, ("blades", "rpm"), source)
    name = data.get("name", "rotor")
    if not isinstance(name, str):
        raise CaseFileError(f"{source}: name must be a string, got {name!r}")
    dampers = rotor.pop("inoperative_dampers", ())
    if isinstance(dampers, list):
        dampers = tuple(dampers)
    try:
        return RotorCase(blade=LagBlade(**blade), support=Support(**support),
                         inoperative_dampers=dampers, name=name, **rotor)
    except ParameterError as exc:
        raise ParameterError(f"{source}: {exc}") from None


def is_rotor_case_file(data: dict) -> bool:
    """Whether a parsed case file is a rotor case (it has a ``[support]`` table)."""
    return "support" in data


def load_rotor_case(path: str | os.PathLike[str]) -> RotorCase:
    """Read a rotor case file (TOML with ``[rotor]``, ``[blade]``, ``[support]``).

    Raises
    ------
    CaseFileError
        If the file cannot be read, is not TOML, has no ``[support]`` table or an unknown
        key.
    ParameterError
        For a bad value.
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise CaseFileError(f"cannot read rotor case {str(path)!r}: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise CaseFileError(f"{path}: not valid TOML: {exc}") from None
    if not is_rotor_case_file(data):
        raise CaseFileError(f"{path}: not a rotor case: a rotor case has a [support] table "
                            "(with [rotor] and [blade])")
    return rotor_case_from_mapping(data, str(path))
