"""The blade and the options of an analysis: the two frozen, validated inputs of a case.

* :class:`Blade`: the nondimensional properties of a hingeless blade in hover (uniform, or
  with a section table, :class:`hingeless.model.sections.Sections`),
* :class:`Options`: the choices of the analysis (number of modes, aerodynamic and inflow
  models, elastic or rigid torsion, elastic or rigid blade),

with the value checks they share with the case readers of :mod:`hingeless.model.parameters`
(which also exports every name here). A bad value raises
:class:`hingeless.errors.ParameterError` whose one-line message names the parameter, says
what is allowed and quotes the value.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from hingeless.errors import ParameterError
from hingeless.model.sections import Sections

__all__ = [
    "AERODYNAMIC_MODELS",
    "COUPLING_MODELS",
    "INFLOW_MODELS",
    "INFLOW_DYNAMICS",
    "TORSION_MODELS",
    "BLADE_MODELS",
    "GALERKIN_BASES",
    "MAX_MODES",
    "AUTO_MODES",
    "MAX_STIFFNESS",
    "MAX_LOCK_NUMBER",
    "Blade",
    "Options",
    "BLADE_FIELDS",
    "OPTIONS_FIELDS",
]

#: Allowed values of :attr:`Options.aero`.
AERODYNAMIC_MODELS: tuple[str, ...] = ("greenberg", "quasi-steady", "steady")
#: Allowed values of :attr:`Options.coupling_model`.
COUPLING_MODELS: tuple[str, ...] = ("axes", "compliance")
#: Allowed values of :attr:`Options.inflow`.
INFLOW_MODELS: tuple[str, ...] = ("momentum", "seed")
#: Allowed values of :attr:`Options.inflow_dynamics`.
INFLOW_DYNAMICS: tuple[str, ...] = ("frozen", "quasi-static", "dynamic")
#: Allowed values of :attr:`Options.torsion`.
TORSION_MODELS: tuple[str, ...] = ("elastic", "rigid")
#: Allowed values of :attr:`Options.model`.
BLADE_MODELS: tuple[str, ...] = ("elastic", "rigid")
#: Allowed values of :attr:`Options.basis` (docs/theory.md §16.11).
GALERKIN_BASES: tuple[str, ...] = ("cantilever", "blade")
#: Largest allowed :attr:`Options.modes`.
MAX_MODES: int = 40
#: The value of :attr:`Options.modes` that lets the analysis choose N (a section table's
#: default: ``hingeless.analyses.convergence``).
AUTO_MODES: str = "auto"
#: Largest allowed stiffness Λ1, Λ2 or κ [-].
MAX_STIFFNESS: float = 1e6
#: Largest allowed Lock number γ [-].
MAX_LOCK_NUMBER: float = 30.0

_MAX_SHOWN = 60  # characters of a bad value quoted in a message


# --------------------------------------------------------------------------- helpers


def _show(value: Any) -> str:
    """Quote a value for a one-line error message."""
    if isinstance(value, bool) or value is None:
        text = repr(value)
    elif isinstance(value, numbers.Integral):
        text = str(int(value))
    elif isinstance(value, numbers.Real):
        try:
            text = repr(float(value))
        except (OverflowError, ValueError):
            text = repr(value)
    else:
        text = repr(value)
    text = text.replace("\r", "\\r").replace("\n", "\\n")
    if len(text) > _MAX_SHOWN:
        text = text[: _MAX_SHOWN - 3] + "..."
    return text


def _is_bool(value: Any) -> bool:
    # numpy.bool_ is neither bool nor numbers.Real; catch it by name to avoid importing numpy
    return isinstance(value, bool) or type(value).__name__ in ("bool_", "bool")


def _bound_text(
    minimum: float | None, maximum: float | None, min_open: bool, max_open: bool
) -> str:
    parts = []
    if minimum is not None:
        parts.append(f"{'>' if min_open else '>='} {minimum:g}")
    if maximum is not None:
        parts.append(f"{'<' if max_open else '<='} {maximum:g}")
    return " and ".join(parts)


def _real(
    name: str,
    value: Any,
    *,
    minimum: float | None = None,
    maximum: float | None = None,
    min_open: bool = False,
    max_open: bool = False,
    optional: bool = False,
) -> float | None:
    """Check that ``value`` is a finite real number within bounds; return it as float."""
    if optional and value is None:
        return None

    def fail() -> ParameterError:  # the text only when it is needed (a Blade has 20 checks)
        allowed = "a finite number"
        bounds = _bound_text(minimum, maximum, min_open, max_open)
        if bounds:
            allowed += " " + bounds
        if optional:
            allowed = "None or " + allowed
        return ParameterError(f"{name} must be {allowed}, got {_show(value)}")

    if type(value) is float:  # most values: a float is a real number and no bool
        number = value
    elif _is_bool(value) or not isinstance(value, numbers.Real):
        raise fail()
    else:
        try:
            number = float(value)
        except (OverflowError, TypeError, ValueError):
            raise fail() from None
    if not math.isfinite(number):
        raise fail()
    if minimum is not None and (number <= minimum if min_open else number < minimum):
        raise fail()
    if maximum is not None and (number >= maximum if max_open else number > maximum):
        raise fail()
    return number


def _integer(name: str, value: Any, *, minimum: int, maximum: int) -> int:
    """Check that ``value`` is an integer in ``minimum..maximum``; return it as int."""
    if (
        _is_bool(value)
        or not isinstance(value, numbers.Integral)
        or not minimum <= int(value) <= maximum
    ):
        raise ParameterError(
            f"{name} must be an integer >= {minimum} and <= {maximum}, got {_show(value)}"
        )
    return int(value)


def _choice(name: str, value: Any, allowed: Sequence[str]) -> str:
    """Check that ``value`` is one of the strings ``allowed``."""
    if not isinstance(value, str) or value not in allowed:
        listed = ", ".join(repr(a) for a in allowed)
        raise ParameterError(f"{name} must be one of {listed}, got {_show(value)}")
    return value


def _suggestion(key: str, candidates: Sequence[str]) -> str:
    close = difflib.get_close_matches(key, candidates, n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


# --------------------------------------------------------------------------- Blade


@dataclass(frozen=True)
class Blade:
    """Nondimensional properties of a hingeless blade in hover.

    The scalar fields describe the uniform, untwisted blade clamped at the rotation axis; with
    ``sections`` they are the reference values of a nonuniform blade whose spanwise
    distributions, pretwist and chordwise offsets the table gives, and ``root_cutout`` puts
    the clamp off the axis (docs/theory.md §16).

    The defaults are the seed note's Table 2 and Eq. 15 values (with Λ1 = 0.0105, as in
    Eq. 15 and the figure captions; Table 2 misprints it as 0.00105).

    Parameters
    ----------
    lambda_flap : float, default 0.0105
        Flapwise bending stiffness Λ1 = EI_flap/(m Ω² R⁴): the flapwise (out-of-plane)
        bending stiffness divided by m Ω² R⁴; must be > 0 and <= 1e6 [-].
    lambda_lag : float, default 0.1
        Lead-lag bending stiffness Λ2 = EI_lag/(m Ω² R⁴): the in-plane bending stiffness
        divided by m Ω² R⁴; must be > 0 and <= 1e6 [-].
    kappa : float, default 0.001
        Torsional stiffness κ = GJ/(m Ω² R⁴): the torsional stiffness divided by
        m Ω² R⁴; must be > 0 and <= 1e6 [-].
    precone : float, default 0.0
        Precone angle β_pc, positive tilting the blade up out of the plane of rotation;
        must satisfy |β_pc| <= 0.5 [rad].
    coupling : float, default 1.0
        Flap-lag structural coupling parameter R̄: the fraction of the bending flexibility
        that pitches with the collective (1: principal axes rotate with θ, full
        coupling; 0: no structural coupling from θ); must be in [0, 1] [-].
    lock_number : float, default 5.0
        Lock number γ = ρ a c R⁴ / I_b: aerodynamic lift divided by the blade's flapwise
        inertia I_b; 0 means in vacuo; must be >= 0 and <= 30 [-].
    solidity : float, default 0.1
        Rotor solidity σ = b c / (π R): blade area divided by the disk area; must be > 0
        and <= 1 [-].
    chord : float, default 0.07854
        Chord c/R: the blade chord divided by the radius; must be > 0 and < 1 [-].
    lift_slope : float, default 2π
        Lift-curve slope a of the section; must be > 0 [1/rad].
    drag_coefficient : float, default 0.01
        Profile drag coefficient c_d0 of the section (drag per unit length divided by
        ½ ρ U² c); must be >= 0 [-].
    gyration_radius : float, default 0.025
        Mass radius of gyration μ = k_m/R: the section's mass radius of gyration about the
        elastic axis divided by the radius; must be > 0 and < 1 [-].
    trapeze_ratio : float, default 1.5
        Tension-torsion coefficient (k_A/k_m)²: the squared polar radius of gyration of
        the cross-sectional area divided by the squared mass radius of gyration; must be
        >= 0 [-].
    gyration_ratio : float, default 0.0
        Ratio k_m1/k_m2 of the mass radii of gyration about the chord and about the normal
        to it (0 puts all the polar inertia in k_m2; above 1, a section whose flap inertia
        exceeds its lag inertia, the propeller moment changes sign); must be >= 0 [-].
    flap_frequency : float or None, default None
        Rotating flap frequency ω_β/Ω of the spring-restrained rigid-blade model, the
        frequency divided by the rotor speed; None lets the solver derive it from the
        elastic blade; must be None or > 0 [per rev].
    lag_frequency : float or None, default None
        Rotating lag frequency ω_ζ/Ω of the spring-restrained rigid-blade model, the
        frequency divided by the rotor speed; None lets the solver derive it from the
        elastic blade; must be None or > 0 [per rev].
    damping_flap, damping_lag, damping_torsion : float, default 0.0
        Structural (viscous) damping ratios ζ of the in-vacuo modes at θ = 0 and the
        nominal speed, by direction: each mode gets the ratio of the direction with the
        largest share of its kinetic energy (docs/theory.md §9.1); must be >= 0 and < 1 [-].
    root_cutout : float, default 0.0
        Radius e of the clamped root from the rotation axis divided by R; the blade spans
        [e, 1]; must be >= 0 and <= 0.5 (docs/theory.md §16.2) [-].
    sections : Sections or mapping or None, default None
        Spanwise distributions of a nonuniform blade relative to the reference values
        above (:class:`hingeless.model.sections.Sections`); None is the uniform blade.
        With a table, ``gyration_ratio`` must be 0: the table's mass radii give the
        propeller moment (docs/theory.md §16.1) [-].

    Raises
    ------
    hingeless.errors.ParameterError
        If a value is not a finite real number (booleans are not numbers) or lies outside
        its range. Integers are accepted and stored as floats.

    Notes
    -----
    m is the mass per unit length, Ω the rotor speed, R the radius, ρ the air density,
    b the number of blades and I_b = m R³/3 the flapwise inertia of the uniform blade.

    Examples
    --------
    >>> Blade(kappa=0.0018, precone=0.05).kappa
    0.0018
    """

    lambda_flap: float = 0.0105
    lambda_lag: float = 0.1
    kappa: float = 0.001
    precone: float = 0.0
    coupling: float = 1.0
    lock_number: float = 5.0
    solidity: float = 0.1
    chord: float = 0.07854
    lift_slope: float = 2.0 * math.pi
    drag_coefficient: float = 0.01
    gyration_radius: float = 0.025
    trapeze_ratio: float = 1.5
    gyration_ratio: float = 0.0
    flap_frequency: float | None = None
    lag_frequency: float | None = None
    damping_flap: float = 0.0
    damping_lag: float = 0.0
    damping_torsion: float = 0.0
    root_cutout: float = 0.0
    sections: Sections | None = None

    def __post_init__(self) -> None:
        for name, rule in _BLADE_RULES.items():
            object.__setattr__(self, name, _real(name, getattr(self, name), **rule))
        table = self.sections
        if table is None:
            return
        if isinstance(table, Mapping):
            unknown = [key for key in table if key not in _SECTION_FIELDS]
            if unknown:
                raise ParameterError(f"sections: unknown column {unknown[0]!r}; columns are "
                                     + ", ".join(_SECTION_FIELDS))
            missing = [key for key in _SECTION_FIELDS[:10]
                       if key not in table and key != "mass_radius"]
            if missing:
                raise ParameterError(f"sections: missing column {missing[0]!r}")
            # mass_radius left out: derived from mass_radius_flap and mass_radius_lag
            table = Sections(**{"mass_radius": None, **table})
            object.__setattr__(self, "sections", table)
        elif not isinstance(table, Sections):
            raise ParameterError("sections must be a Sections table, a mapping of its "
                                 f"columns or None, got {type(table).__name__}")
        if table.r[0] > self.root_cutout + 1e-9:
            raise ParameterError(f"sections: the stations must cover the span from the root "
                                 f"cutout ({self.root_cutout:g}) to the tip, got r = "
                                 f"{table.r[0]:g} at station 1")
        for k, (offset, k2) in enumerate(zip(table.cg_offset, table.mass_radius_lag)):
            if abs(offset) > self.gyration_radius * k2 * (1.0 + 1e-6):
                raise ParameterError(
                    f"sections: at station {k + 1} |cg_offset| = {abs(offset):g} exceeds the "
                    f"mass radius about the normal, {self.gyration_radius * k2:g} (k_m2 about "
                    "the elastic axis contains the offset's share: k_m2² >= cg_offset²)")
        if self.gyration_ratio != 0.0:
            raise ParameterError("gyration_ratio must be 0 with a section table (its "
                                 "mass_radius_flap and mass_radius_lag give the propeller "
                                 f"moment), got {self.gyration_ratio:g}")

    def with_lock_number(self, lock_number: float) -> "Blade":
        """The blade with another Lock number γ: ``dataclasses.replace(self,
        lock_number=lock_number)``, equal to it field for field, checking only the new value
        (:meth:`with_values`); the naming's continuation from vacuum makes one per
        Lock-number step.

        Parameters
        ----------
        lock_number : float
            γ, >= 0 and <= the largest Lock number [-].
        """
        return self.with_values(lock_number=lock_number)

    def with_values(self, **values: Any) -> "Blade":
        """The blade with some scalar parameters changed: ``dataclasses.replace(self,
        **values)``, equal to it field for field, the same error for a bad value (the
        first in the fields' order), checking only the new values: the others are checked
        already, and none of these enters another field's check. Values of other fields
        (those the section table's checks read: ``root_cutout``, ``gyration_radius``,
        ``gyration_ratio``; ``sections``) go through ``dataclasses.replace``. A θ_crit
        map makes one per grid point (its case) and one more (its blade in vacuo).

        Parameters
        ----------
        **values
            Field names of :data:`_BLADE_RULES` and their new values [-].

        Returns
        -------
        Blade
            A new blade (of this blade's class); this one is unchanged.
        """
        if (type(self).__post_init__ is not Blade.__post_init__
                or any(name not in _SCALAR_RULES for name in values)):
            return dataclasses.replace(self, **values)
        out = object.__new__(type(self))
        out.__dict__.update(self.__dict__)
        for name, rule in _SCALAR_RULES.items():
            if name in values:
                object.__setattr__(out, name, _real(name, values[name], **rule))
        return out


_BLADE_RULES: dict[str, dict[str, Any]] = {
    # Upper bounds: beyond them a value cannot describe a blade (real blades have Λ1 ~ 0.01,
    # Λ2 ~ 0.02-1, κ ~ 0.001-0.01 and γ ~ 3-15); 1e6 still allows the rigid limits that the
    # tests check, and the arithmetic stays exact enough there.
    "lambda_flap": dict(minimum=0.0, min_open=True, maximum=MAX_STIFFNESS),
    "lambda_lag": dict(minimum=0.0, min_open=True, maximum=MAX_STIFFNESS),
    "kappa": dict(minimum=0.0, min_open=True, maximum=MAX_STIFFNESS),
    "precone": dict(minimum=-0.5, maximum=0.5),
    "coupling": dict(minimum=0.0, maximum=1.0),
    "lock_number": dict(minimum=0.0, maximum=MAX_LOCK_NUMBER),
    "solidity": dict(minimum=0.0, maximum=1.0, min_open=True),
    "chord": dict(minimum=0.0, maximum=1.0, min_open=True, max_open=True),
    "lift_slope": dict(minimum=0.0, min_open=True),
    "drag_coefficient": dict(minimum=0.0),
    "gyration_radius": dict(minimum=0.0, maximum=1.0, min_open=True, max_open=True),
    "trapeze_ratio": dict(minimum=0.0),
    # Either order of k_m1 and k_m2 is a real section: p = (1 − r²)/(1 + r²) in (−1, 1].
    "gyration_ratio": dict(minimum=0.0),
    "flap_frequency": dict(minimum=0.0, min_open=True, optional=True),
    "lag_frequency": dict(minimum=0.0, min_open=True, optional=True),
    "damping_flap": dict(minimum=0.0, maximum=1.0, max_open=True),
    "damping_lag": dict(minimum=0.0, maximum=1.0, max_open=True),
    "damping_torsion": dict(minimum=0.0, maximum=1.0, max_open=True),
    "root_cutout": dict(minimum=0.0, maximum=0.5),
}
_SECTION_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Sections))
_SCALAR_RULES: dict[str, dict[str, Any]] = {
    name: rule for name, rule in _BLADE_RULES.items()
    if name not in ("root_cutout", "gyration_radius", "gyration_ratio")}
"""The rules of the fields that no other field's check reads (:meth:`Blade.with_values`)."""


# --------------------------------------------------------------------------- Options


@dataclass(frozen=True)
class Options:
    """Choices of the analysis: discretization and sub-models, each chosen by name.

    Parameters
    ----------
    modes : int or 'auto', default 6
        Number N of Galerkin modes in each of flap bending, lag bending and torsion (the
        system has 3N degrees of freedom); an integer from 1 to 40, or ``'auto'``: the
        analysis increases N until its estimate of the error left in the lowest in-vacuo
        frequencies is within a tolerance (:mod:`hingeless.analyses.convergence`,
        docs/theory.md §16.9). A case file with a section table has ``'auto'`` unless it
        gives ``modes`` [-].
    aero : {'greenberg', 'quasi-steady', 'steady'}, default 'greenberg'
        Aerodynamic model: Greenberg's unsteady strip theory with C(k) = 1; quasi-steady
        thin-airfoil theory (C(k) = 1, three-quarter-chord downwash, pitch-rate lift and
        quarter-chord pitch damping, no apparent mass); or steady strip theory without any
        chordwise term (no pitch-rate terms, no pitching moment) [-].
        See docs/theory.md §7.
    inflow : {'momentum', 'seed'}, default 'momentum'
        Uniform induced inflow: from momentum theory, or with the factor of the seed
        note's Eq. 9 [-].
    torsion : {'elastic', 'rigid'}, default 'elastic'
        Elastic torsion, or a torsionally rigid blade [-].
    model : {'elastic', 'rigid'}, default 'elastic'
        Elastic blade (Galerkin with cantilever modes), or the spring-restrained rigid
        flap-lag blade [-].
    coupling_model : {'axes', 'compliance'} or None, default None
        Meaning of the structural coupling parameter R̄ (``coupling``): ``'axes'``, the
        seed's approximate coupling parameter, bending principal axes at R̄θ + φ;
        ``'compliance'``, a series hub/blade compliance, a fraction 1 − R̄ of the bending
        compliance in hub axes and R̄ in axes at θ + φ. Both coincide at R̄ = 1. None means
        the model's own: ``'axes'`` for the elastic blade, ``'compliance'`` for the rigid
        blade, whose root springs are always series springs (Ormiston–Hodges);
        ``'axes'`` with ``model='rigid'`` is an error. See docs/theory.md §5 [-].
    inflow_dynamics : {'frozen', 'quasi-static', 'dynamic'}, default 'frozen'
        The inflow perturbation in the linear analysis: held at the equilibrium's λ₀
        (``'frozen'``, the seed's); following the strip-theory thrust through momentum theory
        at once (``'quasi-static'``); or the Pitt–Peters uniform-inflow state, one more
        first-order state and an ``inflow`` root (``'dynamic'``). The isolated blade's
        inflow is the rotor's collective mode. Not yet supported by the time response.
        See docs/theory.md §8.4 [-].
    rotary_inertia : bool, default False
        Keep the section's bending rotary inertia (flap about the chord with k_m1, lag about
        the normal with k_m2, at the structural pitch), its centrifugal stiffness and its
        gyroscopic coupling with the twist rate (elastic blade only; the rigid blade ignores
        it). False keeps the seed's ordering, μ = k_m/R = O(ε). See docs/theory.md §6.1 [-].
    basis : {'cantilever', 'blade'}, default 'cantilever'
        Galerkin basis of the elastic blade: the uniform cantilever's modes, or the blade's
        own non-rotating, in-vacuo, uncoupled modes (of its section table and root cutout;
        flap and lag modes interleaved into the N bending shapes), which converge much
        faster on a section table; for the uniform blade the two are the same basis.
        See docs/theory.md §16.11 [-].

    Raises
    ------
    hingeless.errors.ParameterError
        If ``modes`` is not an integer from 1 to 40 or 'auto', or a model name is not one of the
        allowed values.
    """

    modes: int | str = 6
    aero: str = "greenberg"
    inflow: str = "momentum"
    torsion: str = "elastic"
    model: str = "elastic"
    coupling_model: str | None = None
    inflow_dynamics: str = "frozen"
    rotary_inertia: bool = False
    basis: str = "cantilever"

    def __post_init__(self) -> None:
        if self.modes != AUTO_MODES:
            try:
                modes = _integer("modes", self.modes, minimum=1, maximum=MAX_MODES)
            except ParameterError:
                raise ParameterError(f"modes must be an integer >= 1 and <= {MAX_MODES} or "
                                     f"{AUTO_MODES!r}, got {_show(self.modes)}") from None
            object.__setattr__(self, "modes", modes)
        _choice("aero", self.aero, AERODYNAMIC_MODELS)
        _choice("inflow", self.inflow, INFLOW_MODELS)
        _choice("torsion", self.torsion, TORSION_MODELS)
        _choice("model", self.model, BLADE_MODELS)
        _choice("inflow_dynamics", self.inflow_dynamics, INFLOW_DYNAMICS)
        _choice("basis", self.basis, GALERKIN_BASES)
        if self.basis != "cantilever" and self.model == "rigid":
            raise ParameterError("basis = 'blade' is a basis of the elastic blade; the rigid "
                                 "blade has none: give model = 'elastic' or basis = 'cantilever'")
        if not _is_bool(self.rotary_inertia):
            raise ParameterError(
                f"rotary_inertia must be true or false, got {_show(self.rotary_inertia)}")
        object.__setattr__(self, "rotary_inertia", bool(self.rotary_inertia))
        if self.coupling_model is not None:
            _choice("coupling_model", self.coupling_model, COUPLING_MODELS)
            if self.model == "rigid" and self.coupling_model != "compliance":
                raise ParameterError(
                    "coupling_model must be 'compliance' for the rigid model (its root springs "
                    f"are series springs), got {_show(self.coupling_model)}"
                )

    @property
    def resolved_coupling_model(self) -> str:
        """The coupling model in force: ``coupling_model``, or the model's own if None [-]."""
        if self.coupling_model is not None:
            return self.coupling_model
        return "compliance" if self.model == "rigid" else "axes"


#: Field names of :class:`Blade`, in order.
BLADE_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Blade))
#: Field names of :class:`Options`, in order.
OPTIONS_FIELDS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Options))
