"""A rotor of N blades on a hub that moves in the plane of the rotor (ground resonance).

A rotor case is a case file with a ``[support]`` table: the hub's support (landing gear,
fuselage) in x and y, the rotor (``blades``, ``rpm``, ``inoperative_dampers``) and the
blade. With a ``[blade]`` table the blade is the rigid articulated or equivalent-hinge lag
blade given in SI units (:class:`LagBlade`); without one the file is a hingeless blade's
ordinary case (SI with ``[rotor]`` and ``[sections]``, or nondimensional) and the blade is
:class:`ElasticBlade`, with the rotor's ``theta`` and ``inoperative_dampers`` in
``[rotor]`` (SI) or beside ``blades`` at the top level (nondimensional). Every value is
checked once, when the case is made: a bad one is a
:class:`~hingeless.errors.ParameterError` (or :class:`~hingeless.errors.CaseFileError` for
the file's form) of one line naming the key and what is allowed.

The seam for blade models is :class:`BladeMatrices`: one blade's rotating-frame mass,
damping and stiffness matrices, the input matrix of the hub's in-plane acceleration and the
rows of the root shear it applies on the hub; the rotor's equations
(:mod:`hingeless.analyses.ground_resonance`) are assembled from that alone. The rigid lag
blade gives its own (:class:`HubBlade`); the hingeless blade's come from its residual at
each speed (:mod:`hingeless.analyses.elastic_hub`).

Units: SI throughout (kg, m, s, rad); the rotor speed in rpm in the file. A nondimensional
case is computed in the units m₀ = 1 kg/m, R = 1 m, Ω₀ = 1 rpm
(:data:`NONDIMENSIONAL_ROTOR_SPEED`; docs/theory.md §18.6).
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

from .dimensional import MAX_CASE_BLADES
from .parameters import BLADE_FIELDS, OPTIONS_FIELDS, Case, case_from_file_data

__all__ = [
    "BladeMatrices",
    "HubBlade",
    "LagBlade",
    "ElasticBlade",
    "NONDIMENSIONAL_ROTOR_SPEED",
    "Support",
    "RotorCase",
    "MAX_BLADES",
    "MAX_RPM",
    "MIN_RPM_RATIO",
    "check_rotor_speeds",
    "MAX_BLADE_THETA",
    "check_blade_theta",
    "load_rotor_case",
    "rotor_case_from_mapping",
    "is_rotor_case_file",
]

#: The largest number of blades a rotor case may have: a case's ``[rotor]`` table's
#: (:data:`hingeless.model.dimensional.MAX_CASE_BLADES`), one number for both.
MAX_BLADES = MAX_CASE_BLADES

#: The fastest rotor speed of a case or a sweep [rpm]: no rotor runs near it, and far
#: above it the hub's Ω² terms overflow (a speed of 1e300 rpm was an OverflowError).
MAX_RPM = 1e6

#: The slowest speed of a sweep, as a ratio to the case's rpm [-]: the Floquet method
#: integrates one revolution, whose length grows as 1/Ω (the articulated example, rpm 230,
#: one speed from the command line: 3.6 s at 250 rpm, 3.3 s at 2.5, 15 s at 0.025, more
#: than 100 s at 0.0025).
MIN_RPM_RATIO = 1e-3


def check_rotor_speeds(case: "RotorCase", rpms, name: str = "rpm") -> None:
    """Check that every speed of ``rpms`` [rpm] is one ``case`` can be solved at: from
    :data:`MIN_RPM_RATIO` times its rpm to :data:`MAX_RPM`.

    Raises
    ------
    hingeless.errors.ParameterError
        Naming ``name`` (the option typed, e.g. ``--rpm``) and the range.
    """
    low = MIN_RPM_RATIO * case.rpm
    for rpm in rpms:
        if not (math.isfinite(rpm) and low <= rpm <= MAX_RPM):
            why = (f"from {MIN_RPM_RATIO:g} times its rpm {case.rpm:g}: a slower revolution "
                   "takes the Floquet method minutes" if rpm < low else
                   f"no rotor runs near {MAX_RPM:g} rpm, and far above it the hub's terms "
                   "overflow")
            raise ParameterError(
                f"{name}: {rpm:g} rpm is outside {low:g} to {MAX_RPM:g} rpm, the speeds this "
                f"case is solved at ({why})")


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

    M q̈ + C q̇ + K q + B (a_X, a_Y) = 0, with (a_X, a_Y) the hub's acceleration in the
    blade's rotating frame (radial, in the direction of rotation): a_X + i a_Y =
    e^{-iψ}(ẍ + iÿ), ψ the blade's azimuth and (x, y) the hub's displacement in the fixed
    frame. The force the blade applies on the hub, in the same frame, is (perturbation about
    the equilibrium) F = F_q q + F_q̇ q̇ + F_q̈ q̈ − m_b (a_X, a_Y) (docs/theory.md §17.2,
    §18.2). In air the hub's velocity (v_X, v_Y), v_X + i v_Y = e^{-iψ}(ẋ + iẏ), adds
    B_v (v_X, v_Y) to the rows and F_v (v_X, v_Y) to F (§17.5). The rigid lag blade is the
    special case :meth:`from_first_moment`.

    Attributes
    ----------
    mass : numpy.ndarray
        M, (n, n) [kg m² for an angle-like coordinate].
    damping : numpy.ndarray
        C, (n, n) [N m s].
    stiffness : numpy.ndarray
        K, (n, n), the centrifugal stiffness included [N m].
    input : numpy.ndarray
        B, (n, 2): the coefficients of a_X and a_Y in the blade's rows [kg m].
    shear_coordinates, shear_rates, shear_accelerations : numpy.ndarray
        F_q, F_q̇, F_q̈, (2, n): rows F_X, F_Y [N, N s, N s²].
    total_mass : float
        m_b, the blade's mass, carried by the hub [kg].
    labels : tuple of str
        The coordinates' names (``"lag"`` for the rigid lag blade, ``"lag 1"``,
        ``"flap 1"``, ``"torsion 1"``... for the elastic blade's modal coordinates).
    mode_shapes : numpy.ndarray or None
        (n, k): the isolated blade's mode shapes in these coordinates, what names the
        rotor's roots (None: each coordinate is a mode).
    mode_labels : tuple of str
        Their names (the blade's own, ``"lag 1"``, ``"flap 1"``...; :attr:`labels` if
        ``mode_shapes`` is None).
    first_moment : numpy.ndarray or None
        b of :meth:`from_first_moment`, whose rows it is (None for another blade): the
        periodic assembly then keeps the rigid lag blade's own arithmetic, bit for bit.
    velocity_input : numpy.ndarray or None
        B_v, (n, 2): the coefficients of the hub's velocity (v_X, v_Y) in the blade's rows,
        through the air loads (docs/theory.md §17.5) [kg m/s]; None: the air does not see
        the hub's velocity (in vacuo, the rigid lag blade, or ``hub_air`` off).
    shear_velocity : numpy.ndarray or None
        F_v, (2, 2): the air's root shear per unit hub velocity, rows F_X, F_Y, columns
        v_X, v_Y [N s/m]; None with :attr:`velocity_input`.
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    input: np.ndarray
    shear_coordinates: np.ndarray
    shear_rates: np.ndarray
    shear_accelerations: np.ndarray
    total_mass: float
    labels: tuple = ("lag",)
    mode_shapes: np.ndarray | None = None
    mode_labels: tuple | None = None
    first_moment: np.ndarray | None = None
    velocity_input: np.ndarray | None = None
    shear_velocity: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.mode_labels is None:
            object.__setattr__(self, "mode_labels", tuple(self.labels))

    @classmethod
    def from_first_moment(cls, mass, damping, stiffness, coupling, total_mass: float,
                          rotor_speed: float, labels: tuple = ("lag",)) -> BladeMatrices:
        """The blade whose in-plane first moment is bᵀq (lead-lag coordinates only): its
        rows take b a_Y, its root shear is F_X = 2Ω bᵀq̇, F_Y = −bᵀ(q̈ − Ω² q), so that the
        hub is driven by the second derivative of the blades' first moment in the fixed
        frame (the rigid lag blade, docs/theory.md §18.2).

        Parameters
        ----------
        mass, damping, stiffness : array_like, shape (n, n)
        coupling : array_like, shape (n,)
            b, the in-plane first moment of each coordinate [kg m].
        total_mass : float
            [kg].
        rotor_speed : float
            Ω [rad/s].
        labels : tuple of str
        """
        b = np.asarray(coupling, dtype=float)
        zero = np.zeros_like(b)
        return cls(mass=np.asarray(mass, dtype=float), damping=np.asarray(damping, dtype=float),
                   stiffness=np.asarray(stiffness, dtype=float),
                   input=np.stack([zero, b], axis=1),
                   shear_coordinates=np.stack([zero, rotor_speed * (rotor_speed * b)]),
                   shear_rates=np.stack([(2.0 * rotor_speed) * b, zero]),
                   shear_accelerations=np.stack([zero, -b]),
                   total_mass=float(total_mass), labels=tuple(labels), first_moment=b)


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

    @property
    def has_damper(self) -> bool:
        """Whether the blade has a lag damper (what an inoperative damper removes)."""
        return self.lag_damping > 0.0

    def lag_frequency(self, rotor_speed: float) -> float:
        """ν, the rotating lag frequency on a fixed hub [per rev] at Ω [rad/s] (Ω > 0)."""
        return math.sqrt((self.lag_stiffness / rotor_speed ** 2
                          + self.first_moment * self.hinge_offset) / self.inertia)

    def hub_matrices(self, rotor_speed: float, *, damper: bool = True) -> BladeMatrices:
        """The blade's :class:`BladeMatrices` (one coordinate, ζ [rad]) at Ω [rad/s]."""
        stiffness = self.lag_stiffness + self.first_moment * self.hinge_offset * rotor_speed ** 2
        return BladeMatrices.from_first_moment(
            mass=np.array([[self.inertia]]),
            damping=np.array([[self.lag_damping if damper else 0.0]]),
            stiffness=np.array([[stiffness]]),
            coupling=np.array([self.first_moment]),
            total_mass=self.mass, rotor_speed=rotor_speed)


#: The nominal rotor speed of a nondimensional rotor case in the units it is computed in
#: [rad/s]: 1 rpm, so that its speeds in rpm are the speed ratios Ω/Ω₀ (with the reference
#: mass per length m₀ = 1 kg/m and the radius R = 1 m; docs/theory.md §18.6).
NONDIMENSIONAL_ROTOR_SPEED = math.pi / 30.0


#: The largest collective pitch of a hingeless rotor's blades, either way [rad].
MAX_BLADE_THETA = 0.5


def check_blade_theta(theta, name: str = "theta (the rotor's collective pitch)") -> float:
    """A hingeless rotor's collective pitch: a number from −:data:`MAX_BLADE_THETA` to
    :data:`MAX_BLADE_THETA` [rad].

    Raises
    ------
    hingeless.errors.ParameterError
        Naming ``name`` (the command line's ``--theta``), if it is not.
    """
    if isinstance(theta, bool) or not isinstance(theta, (int, float)) or not (
            math.isfinite(theta) and abs(theta) <= MAX_BLADE_THETA):
        raise ParameterError(f"{name} must be a number from -{MAX_BLADE_THETA:g} to "
                             f"{MAX_BLADE_THETA:g} [rad], got {theta!r}")
    return float(theta)


@dataclasses.dataclass(frozen=True)
class ElasticBlade:
    """The elastic (or rigid-model) hingeless blade of a case on the moving hub.

    Its matrices come from the blade's own residual at its equilibrium at the collective
    pitch ``theta`` (:func:`hingeless.analyses.elastic_hub.elastic_hub_matrices`: the
    linearization, the input matrix of the hub's acceleration and the root shear's rows of
    :func:`hingeless.model.hub.hub_coupling`), at each rotor speed the blade rescaled as the
    Campbell diagram does it, turned into SI units by the case's reference scales.

    Attributes
    ----------
    case : hingeless.model.parameters.Case
        The blade's case: in SI units (``case.rotor``) or nondimensional.
    theta : float
        θ, the collective pitch [rad].
    hub_air : bool
        True (the default): the air loads see the hub's velocity, so that the rotor's air
        damps (or drives) the hub's motion (docs/theory.md §17.5); False: the air sees the
        blade's motion relative to the hub only (the package's rotor before it; case key
        ``hub_air = false``). Nothing changes in vacuo.
    """

    case: Case
    theta: float = 0.0
    hub_air: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.case, Case):
            raise ParameterError(f"an elastic rotor blade needs a Case, got "
                                 f"{type(self.case).__name__}")
        object.__setattr__(self, "theta", check_blade_theta(self.theta))
        if not isinstance(self.hub_air, bool):
            raise ParameterError(f"hub_air (the hub's velocity in the air loads) must be true "
                                 f"or false, got {self.hub_air!r}")

    @property
    def nondimensional(self) -> bool:
        """Whether the blade's case is nondimensional (no reference scales in SI)."""
        return self.case.rotor is None

    @property
    def scales(self) -> tuple[float, float, float]:
        """(m₀ [kg/m], R [m], Ω₀ [rad/s]): the reference mass per length, the radius and
        the nominal rotor speed (:data:`NONDIMENSIONAL_ROTOR_SPEED` and unit m₀, R for a
        nondimensional case)."""
        rotor = self.case.rotor
        if rotor is None:
            return 1.0, 1.0, NONDIMENSIONAL_ROTOR_SPEED
        return float(rotor.mass), float(rotor.radius), float(rotor.rotor_speed)

    @property
    def has_damper(self) -> bool:
        """Whether the blade has structural lag damping (what an inoperative damper
        removes)."""
        return self.case.blade.damping_lag > 0.0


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
    blade : LagBlade or ElasticBlade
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

    blade: LagBlade | ElasticBlade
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
        if self.rpm > MAX_RPM:
            raise ParameterError(f"[rotor] rpm must be at most {MAX_RPM:g} [rpm], got "
                                 f"{self.rpm:g}")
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
        if dampers and isinstance(self.blade, ElasticBlade) and not self.blade.has_damper:
            raise ParameterError(
                "[rotor] inoperative_dampers: this hingeless blade has no structural lag "
                "damping to remove (damping_lag = 0); give it ([damping] lag, or damping_lag) "
                "or leave inoperative_dampers out")

    @property
    def nondimensional(self) -> bool:
        """Whether the case is nondimensional (an elastic blade without SI scales): its
        rpm are then speed ratios Ω/Ω₀ and the outputs are per rev of Ω₀."""
        return isinstance(self.blade, ElasticBlade) and self.blade.nondimensional

    @property
    def rotor_speed(self) -> float:
        """The nominal rotor speed Ω [rad/s]."""
        return self.rpm * math.pi / 30.0

    @property
    def similar(self) -> bool:
        """Whether the blades are identical (no damper inoperative, or the damper does
        nothing anyway)."""
        return not self.inoperative_dampers or not self.blade.has_damper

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
    support = _support_table(data, source)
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
        If the file cannot be read, is not UTF-8 text or not TOML, has no ``[support]``
        table or an unknown key.
    ParameterError
        For a bad value.
    """
    if str(path) == "":  # Path("") is the current folder
        raise CaseFileError("cannot read rotor case '': give the path of a .toml file")
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise CaseFileError(f"cannot read rotor case {str(path)!r}: {exc.strerror}") from None
    try:  # a byte-order mark (some editors write one) is fine, as in a blade's case file
        data = tomllib.loads(raw.decode("utf-8-sig"))
    except UnicodeDecodeError as exc:
        raise CaseFileError(f"{path}: not UTF-8 text (bad byte at offset {exc.start})"
                            ) from None
    except tomllib.TOMLDecodeError as exc:
        raise CaseFileError(f"{path}: not valid TOML: {exc}") from None
    if not is_rotor_case_file(data):
        raise CaseFileError(f"{path}: not a rotor case: a rotor case has a [support] table "
                            "(with [rotor] and [blade])")
    if "blade" in data:
        hingeless = [key for key in data if key in _HINGELESS_KEYS]
        rotor = data.get("rotor")
        if isinstance(rotor, dict):
            hingeless += [f"[rotor] {key}" for key in rotor if key in _SI_ROTOR_KEYS]
        if hingeless:
            raise CaseFileError(
                f"{path}: a [blade] table is the rigid lag blade (mass, first_moment, inertia"
                f", ...) and cannot be mixed with the hingeless blade's {hingeless[0]!r}; give"
                " one or the other")
        return rotor_case_from_mapping(data, str(path))
    return _elastic_rotor_case(data, path)


#: Top-level keys and tables of a hingeless blade's case file (not of the rigid form).
_HINGELESS_KEYS = ("sections", "damping", "base", "sweep") + BLADE_FIELDS + OPTIONS_FIELDS
#: [rotor] keys of a hingeless blade in SI units (not of the rigid form).
_SI_ROTOR_KEYS = ("radius", "rotor_speed", "air_density", "precone", "root_cutout")
#: The rotor's own keys beside the hingeless blade's: in [rotor] (SI) or at the top level.
_ELASTIC_ROTOR_KEYS = ("blades", "inoperative_dampers", "theta", "hub_air")


def _support_table(data: dict, source: str) -> dict:
    if not isinstance(data.get("support"), dict):
        raise CaseFileError(f"{source}: 'support' must be a table [support]")
    support = _table(data, "support", _SUPPORT_KEYS, (), source)
    for axis in ("x", "y"):
        missing = [k for k in (f"mass_{axis}", f"stiffness_{axis}") if k not in support]
        if missing:
            raise ParameterError(f"{source}: [support] needs the {axis} axis: "
                                 f"{', '.join(missing)} missing (give mass_{axis} [kg], "
                                 f"stiffness_{axis} [N/m], damping_{axis} [N s/m])")
    return support


def _elastic_rotor_case(data: dict, path: Path) -> RotorCase:
    """The rotor of hingeless blades: a blade's case file (SI with [rotor] and [sections],
    or nondimensional) with a [support] table; the rotor's keys ``blades``,
    ``inoperative_dampers``, ``theta`` and ``hub_air`` in [rotor] (SI) or at the top level
    (nondimensional, where [support] is in the units of docs/theory.md §18.6)."""
    source = str(path)
    support = _support_table(data, source)
    del data["support"]
    if "sweep" in data:
        raise CaseFileError(f"{source}: a rotor case takes no [sweep] table (hingeless rotor "
                            "sweeps the rpm with --rpm)")
    rotor_table = data.get("rotor")
    if isinstance(rotor_table, dict):
        if "sections" not in data:
            raise CaseFileError(
                f"{source}: a rotor case needs a [blade] table (the rigid lag blade: mass, "
                "first_moment, inertia, ...) or a hingeless blade ([rotor] radius, rpm or "
                "rotor_speed, blades, air_density with [sections], or a nondimensional case)")
        misplaced = [key for key in _ELASTIC_ROTOR_KEYS if key in data]
        if misplaced:
            raise CaseFileError(f"{source}: {misplaced[0]!r} of a rotor case in SI units goes "
                                "in its [rotor] table (with blades)")
        own = {key: rotor_table.pop(key) for key in ("inoperative_dampers", "theta", "hub_air")
               if key in rotor_table}
        own["blades"] = rotor_table.get("blades")
        where = "[rotor] "
    else:
        own = {key: data.pop(key) for key in _ELASTIC_ROTOR_KEYS if key in data}
        if "blades" not in own:
            raise ParameterError(f"{source}: a nondimensional rotor case needs 'blades' (the "
                                 "number of blades, 2 to 20) at the top level")
        where = ""
    case, _ = case_from_file_data(data, path)
    blade_scales = ElasticBlade(case=case).scales
    if case.rotor is None:  # the support in m₀R, m₀Ω₀²R, m₀Ω₀R: to the computing units
        mass_unit, length, speed = blade_scales
        for key, scale in (("stiffness", speed ** 2), ("damping", speed)):
            for axis in ("x", "y"):
                name = f"{key}_{axis}"
                if name in support and isinstance(support[name], (int, float)) and not \
                        isinstance(support[name], bool):
                    support[name] = support[name] * mass_unit * length * scale
    dampers = own.get("inoperative_dampers", ())
    if isinstance(dampers, list):
        dampers = tuple(dampers)
    try:
        blade = ElasticBlade(case=case, theta=own.get("theta", 0.0),
                             hub_air=own.get("hub_air", True))
        return RotorCase(blade=blade, support=Support(**support), blades=own["blades"],
                         rpm=(case.rotor.rpm if case.rotor is not None else 1.0),
                         inoperative_dampers=dampers, name=case.name)
    except ParameterError as exc:
        message = str(exc)
        if where == "" and message.startswith("[rotor] "):
            message = message[len("[rotor] "):]
        raise ParameterError(f"{source}: {message}") from None
