"""Blade parameters, analysis options and named cases.

This module is the input layer of hingeless. It holds

* :class:`Blade`: the nondimensional properties of a uniform hingeless blade in hover,
* :class:`Options`: the choices of the analysis (number of modes, aerodynamic and inflow
  models, elastic or rigid torsion, elastic or rigid blade),
* :class:`Case`: a named pair of the two, with :meth:`Case.replace`,
  :meth:`Case.to_dict`, :meth:`Case.from_mapping` and :meth:`Case.to_toml`,
* the built-in cases of the seed note (:data:`BUILTIN_CASES`, :func:`builtin_case`),
* the readers of case files and of the command line's ``--set key=value``
  (:func:`load_case`, :func:`load_case_file`, :func:`parse_settings`,
  :func:`apply_settings`).

Every object is frozen and validated once, when it is made. A bad value raises
:class:`hingeless.errors.ParameterError` whose one-line message names the parameter, says
what is allowed and quotes the value, for example
``lambda_flap must be a finite number > 0 and <= 1e+06, got -0.01``. A case file that
cannot be read, is not valid TOML or has an unknown key raises :class:`hingeless.errors.CaseFileError`.

Nondimensionalization: lengths are divided by the rotor radius R, time by 1/Ω (so
frequencies are per rev), and stiffnesses by m Ω² R⁴, with m the mass per unit length and
Ω the rotor speed.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
import os
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hingeless.model.dimensional import (
    Rotor,
    read_dimensional_blade,
    read_section_csv,
    section_csv_path,
    speed_change,
)
from hingeless.model.sections import Sections
from hingeless.errors import CaseFileError, ParameterError

__all__ = [
    "AERODYNAMIC_MODELS",
    "COUPLING_MODELS",
    "INFLOW_MODELS",
    "INFLOW_DYNAMICS",
    "TORSION_MODELS",
    "BLADE_MODELS",
    "MAX_MODES",
    "Blade",
    "Options",
    "Case",
    "BLADE_FIELDS",
    "OPTIONS_FIELDS",
    "BUILTIN_CASES",
    "builtin_case",
    "load_case",
    "load_case_file",
    "parse_settings",
    "apply_settings",
    "at_rotor_speed",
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
#: Largest allowed :attr:`Options.modes`.
MAX_MODES: int = 20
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
    allowed = "a finite number"
    bounds = _bound_text(minimum, maximum, min_open, max_open)
    if bounds:
        allowed += " " + bounds
    if optional:
        allowed = "None or " + allowed

    def fail() -> ParameterError:
        return ParameterError(f"{name} must be {allowed}, got {_show(value)}")

    if _is_bool(value) or not isinstance(value, numbers.Real):
        raise fail()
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


# --------------------------------------------------------------------------- Options


@dataclass(frozen=True)
class Options:
    """Choices of the analysis: discretization and sub-models, each chosen by name.

    Parameters
    ----------
    modes : int, default 6
        Number N of Galerkin modes in each of flap bending, lag bending and torsion (the
        system has 3N degrees of freedom); an integer from 1 to 20 [-].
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

    Raises
    ------
    hingeless.errors.ParameterError
        If ``modes`` is not an integer from 1 to 20 or a model name is not one of the
        allowed values.
    """

    modes: int = 6
    aero: str = "greenberg"
    inflow: str = "momentum"
    torsion: str = "elastic"
    model: str = "elastic"
    coupling_model: str | None = None
    inflow_dynamics: str = "frozen"

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "modes", _integer("modes", self.modes, minimum=1, maximum=MAX_MODES)
        )
        _choice("aero", self.aero, AERODYNAMIC_MODELS)
        _choice("inflow", self.inflow, INFLOW_MODELS)
        _choice("torsion", self.torsion, TORSION_MODELS)
        _choice("model", self.model, BLADE_MODELS)
        _choice("inflow_dynamics", self.inflow_dynamics, INFLOW_DYNAMICS)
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
_CASE_KEYS: tuple[str, ...] = ("name",) + BLADE_FIELDS + OPTIONS_FIELDS


# --------------------------------------------------------------------------- Case


@dataclass(frozen=True)
class Case:
    """A named analysis case: a blade and the options to analyse it with.

    Parameters
    ----------
    name : str, default 'custom'
        Name of the case, a non-empty string [-].
    blade : Blade, default Blade()
        Blade properties [-].
    options : Options, default Options()
        Analysis options [-].
    rotor : Rotor or None, default None
        Reference scales (radius, rotor speed, reference mass, air density, blades) of a
        case given in SI units (:mod:`hingeless.model.dimensional`); None for a nondimensional
        case. Outputs state them; the analysis uses the nondimensional ``blade`` only.

    Raises
    ------
    hingeless.errors.ParameterError
        If ``name`` is not a non-empty string or ``blade``/``options`` have the wrong type.

    Examples
    --------
    >>> case = builtin_case("seed-eq15").replace(kappa=0.0018, modes=4)
    >>> case.blade.kappa, case.options.modes
    (0.0018, 4)
    """

    name: str = "custom"
    blade: Blade = field(default_factory=Blade)
    options: Options = field(default_factory=Options)
    rotor: Rotor | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ParameterError(f"name must be a non-empty string, got {_show(self.name)}")
        if not isinstance(self.blade, Blade):
            raise ParameterError(f"blade must be a Blade, got {type(self.blade).__name__}")
        if not isinstance(self.options, Options):
            raise ParameterError(f"options must be an Options, got {type(self.options).__name__}")
        if self.rotor is not None and not isinstance(self.rotor, Rotor):
            raise ParameterError(f"rotor must be a Rotor or None, got {type(self.rotor).__name__}")
        if self.rotor is not None and not self.rotor.has_chord and self.blade.lock_number > 0:
            raise ParameterError(
                f"lock_number = {self.blade.lock_number:g}: this blade's section table has no "
                "chord column, so it is in vacuo only; add a chord column and air_density "
                "to analyse it in air")

    def replace(self, **settings: Any) -> Case:
        """Return a copy with some parameters changed.

        Parameters
        ----------
        **settings
            ``name`` or any :class:`Blade` or :class:`Options` field name, with its new
            value; each goes to the object that owns it and is validated there [-].

        Returns
        -------
        Case
            The new case; ``self`` is unchanged.

        Raises
        ------
        hingeless.errors.ParameterError
            If a key is not a parameter name (the message suggests the closest name) or a
            value is invalid.
        """
        for key in settings:
            if key not in _CASE_KEYS:
                hint = _suggestion(key, _CASE_KEYS) or (
                    "; parameters are 'name' and the Blade and Options field names"
                )
                raise ParameterError(f"unknown parameter {key!r}{hint}")
        blade_changes = {k: v for k, v in settings.items() if k in BLADE_FIELDS}
        options_changes = {k: v for k, v in settings.items() if k in OPTIONS_FIELDS}
        blade = dataclasses.replace(self.blade, **blade_changes) if blade_changes else self.blade
        options = (
            dataclasses.replace(self.options, **options_changes)
            if options_changes
            else self.options
        )
        return Case(name=settings.get("name", self.name), blade=blade, options=options,
                    rotor=self.rotor)

    def to_dict(self) -> dict[str, Any]:
        """Return every parameter as one flat dict.

        Returns
        -------
        dict
            ``{"name": ..., <Blade fields>..., <Options fields>...}`` in field order;
            :meth:`from_mapping` turns it back into an equal case [-].
        """
        result: dict[str, Any] = {"name": self.name}
        result.update(dataclasses.asdict(self.blade))
        result.update(dataclasses.asdict(self.options))
        return result

    @classmethod
    def from_mapping(
        cls,
        mapping: Mapping[str, Any],
        *,
        name: str = "custom",
        base: Case | str | None = None,
    ) -> Case:
        """Build a case from a flat mapping of parameter names to values.

        Parameters
        ----------
        mapping : Mapping[str, Any]
            Parameter names (``name`` and the Blade and Options field names) and values;
            the keys it leaves out keep the value of ``base`` [-].
        name : str, default 'custom'
            Name of the case when ``mapping`` has no ``"name"`` key [-].
        base : Case or str or None, default None
            The case to start from, or the name of a built-in case; None starts from the
            defaults (``seed-eq15``) [-].

        Returns
        -------
        Case

        Raises
        ------
        hingeless.errors.ParameterError
            If a key is unknown, a value is invalid, or ``base`` is not a built-in name.
        """
        if base is None:
            start = cls(name=name)
        elif isinstance(base, Case):
            start = base
        elif isinstance(base, str):
            start = builtin_case(base)
        else:
            raise ParameterError(
                f"base must be a Case, a built-in case name or None, got {_show(base)}"
            )
        settings = dict(mapping)
        settings.setdefault("name", name)
        return start.replace(**settings)

    def to_toml(self) -> str:
        """Return the case as the text of a case file that :func:`load_case` reads back.

        Parameters that are None (the rigid-blade frequencies left to the solver) are
        left out, since TOML has no null; they default to None when read.

        Returns
        -------
        str
            TOML text with one top-level key per parameter [-].
        """
        lines, table = [], None
        for key, value in self.to_dict().items():
            if value is None:
                continue
            if key == "sections":
                table = value
                continue
            if isinstance(value, str):
                text = _toml_string(value)
            elif isinstance(value, float):
                text = repr(value)
            else:
                text = str(value)
            lines.append(f"{key} = {text}")
        if table is not None:
            lines.append("")
            lines.append("[sections]")
            for key, column in table.items():
                lines.append(f"{key} = [" + ", ".join(repr(float(v)) for v in column) + "]")
        return "\n".join(lines) + "\n"


def _toml_string(value: str) -> str:
    escaped = []
    for char in value:
        if char == "\\":
            escaped.append("\\\\")
        elif char == '"':
            escaped.append('\\"')
        elif ord(char) < 0x20 or ord(char) == 0x7F:
            escaped.append(f"\\u{ord(char):04x}")
        else:
            escaped.append(char)
    return '"' + "".join(escaped) + '"'


# --------------------------------------------------------------------------- built-ins

#: The seed note's cases, by name: ``seed-eq15`` (Eq. 15, the verification case: the
#: defaults), ``seed-fig2`` (Figs. 2-3: κ = 0.0018, β_pc = 0.05) and ``seed-fig4``
#: (Fig. 4: κ = 0.001, β_pc = 0).
BUILTIN_CASES: dict[str, Case] = {
    "seed-eq15": Case(name="seed-eq15"),
    "seed-fig2": Case(name="seed-fig2", blade=Blade(kappa=0.0018, precone=0.05)),
    "seed-fig4": Case(name="seed-fig4", blade=Blade(kappa=0.001, precone=0.0)),
}


def _builtin_names() -> str:
    return ", ".join(repr(n) for n in BUILTIN_CASES)


def builtin_case(name: str) -> Case:
    """Return the built-in case called ``name``.

    Parameters
    ----------
    name : str
        One of the keys of :data:`BUILTIN_CASES` [-].

    Returns
    -------
    Case

    Raises
    ------
    hingeless.errors.ParameterError
        If there is no built-in case of that name; the message lists the names.
    """
    if isinstance(name, str) and name in BUILTIN_CASES:
        return BUILTIN_CASES[name]
    hint = _suggestion(name, tuple(BUILTIN_CASES)) if isinstance(name, str) else ""
    raise ParameterError(
        f"unknown case {_show(name)}: built-in cases are {_builtin_names()}{hint}"
    )


# --------------------------------------------------------------------------- case files

_TOML_POSITION = re.compile(r"\s*\(at (line \d+, column \d+|end of document)\)\s*$")


def load_case_file(path: str | os.PathLike[str]) -> tuple[Case, dict[str, Any]]:
    """Read a case file, returning the case and its raw ``[sweep]`` table.

    A case file is TOML with flat top-level keys named like the parameters (``name`` and
    the Blade and Options field names), an optional ``base = "<built-in case>"`` to start
    from (the defaults otherwise), and an optional ``[sweep]`` table that is returned as
    read, for the sweep feature to interpret. The case is named by ``name``, or else by
    the file's stem. A nonuniform blade is a ``[sections]`` table of ratios
    (:class:`~hingeless.model.sections.Sections`' columns) or ``sections = "FILE.csv"``
    with the same columns (relative to the file's folder), checked by the same rules; with
    a ``[rotor]`` table the sections are in SI units (:mod:`hingeless.model.dimensional`).

    Parameters
    ----------
    path : str or os.PathLike
        Path of the TOML file [-].

    Returns
    -------
    case : Case
        The case the file describes.
    sweep : dict
        The ``[sweep]`` table, empty if the file has none [-].

    Raises
    ------
    hingeless.errors.CaseFileError
        If the file cannot be read, is not valid TOML, has an unknown key or table, or
        ``base`` is not a built-in case name, or a section table's CSV file cannot be read
        or has a cell that is not a number. The message names the file.
    hingeless.errors.ParameterError
        If a value is invalid; the message starts with the file name (the CSV file's for a
        column of a nondimensional table read from one).
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        reason = exc.strerror or exc.__class__.__name__
        raise CaseFileError(f"cannot read case file '{path}': {reason}") from None
    try:
        text = raw.decode("utf-8-sig")  # a byte-order mark (some editors write one) is fine
    except UnicodeDecodeError as exc:
        raise CaseFileError(f"{path}: not UTF-8 text (bad byte at offset {exc.start})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        message = str(exc).splitlines()[0] if str(exc) else "parse error"
        match = _TOML_POSITION.search(message)
        if match is None:
            where = ""
        elif match.group(1) == "end of document":
            where = f" at line {max(len(text.splitlines()), 1)} (end of document)"
        else:
            where = f" at {match.group(1)}"
        message = _TOML_POSITION.sub("", message)
        raise CaseFileError(f"{path}: invalid TOML{where}: {message}") from None

    known = ("name", "base", "sweep", "rotor", "sections") + BLADE_FIELDS + OPTIONS_FIELDS
    rotor = None
    if "rotor" in data:
        derived = [key for key in data if key in _DIMENSIONAL_BLADE_KEYS]
        if derived:
            raise CaseFileError(
                f"{path}: {derived[0]!r} is derived from [rotor] and [sections] in a "
                "dimensional case file; give it there, in SI units")
        if not isinstance(data.get("rotor", {}), dict):
            raise CaseFileError(f"{path}: 'rotor' must be a table [rotor]")
        derived_settings, rotor = read_dimensional_blade(data, path)
        data.update(derived_settings)
    for key, value in data.items():
        if key == "sweep":
            if not isinstance(value, dict):
                raise CaseFileError(f"{path}: 'sweep' must be a table [sweep], got {_show(value)}")
        elif key == "sections" and rotor is None:
            if not isinstance(value, (dict, str)):
                raise CaseFileError(
                    f"{path}: a nondimensional 'sections' must be a table [sections] of "
                    "ratios to the reference values or the name of a CSV file with the same"
                    f" columns (sections = \"FILE.csv\"), got {_show(value)}")
        elif isinstance(value, dict):
            raise CaseFileError(
                f"{path}: unknown table [{key}]; the tables allowed are [sweep], and "
                "[rotor] with [sections] (and [damping]) for a blade in SI units"
            )
        elif key not in known:
            raise CaseFileError(f"{path}: unknown key {key!r}{_suggestion(key, known)}")

    sweep = dict(data.pop("sweep", {}))
    base_name = data.pop("base", None)
    if base_name is not None and (
        not isinstance(base_name, str) or base_name not in BUILTIN_CASES
    ):
        raise CaseFileError(
            f"{path}: base must be one of {_builtin_names()}, got {_show(base_name)}"
        )
    csv_path = None
    if rotor is None and isinstance(data.get("sections"), str):
        # The CSV holds the inline table's columns; the Blade checks them as it checks those.
        csv_path = section_csv_path(data["sections"], path)
        data["sections"] = read_section_csv(csv_path)
    try:
        case = Case.from_mapping(data, name=path.stem or "custom", base=base_name)
    except ParameterError as exc:
        message = str(exc)
        if csv_path is not None and message.startswith("sections: "):
            raise ParameterError(f"{csv_path}: {message[len('sections: '):]}") from None
        raise ParameterError(f"{path}: {message}") from None
    if rotor is not None:
        case = dataclasses.replace(case, rotor=rotor)
    return case, sweep


#: Blade fields that a dimensional case file derives from its [rotor] and [sections] tables.
_DIMENSIONAL_BLADE_KEYS = ("lambda_flap", "lambda_lag", "kappa", "precone", "lock_number",
                           "solidity", "chord", "gyration_radius", "trapeze_ratio",
                           "gyration_ratio", "root_cutout")


def load_case(spec: str | os.PathLike[str]) -> Case:
    """Return the case named by ``spec``: a built-in case name or a case file's path.

    A string that is a key of :data:`BUILTIN_CASES` is the built-in case (even if a file
    of that name exists); anything else is read as a case file with
    :func:`load_case_file`, whose ``[sweep]`` table is ignored here.

    Parameters
    ----------
    spec : str or os.PathLike
        Built-in case name or path of a TOML case file [-].

    Returns
    -------
    Case

    Raises
    ------
    hingeless.errors.ParameterError
        If ``spec`` looks like a name (no path separator, no ``.toml`` suffix), is not a
        built-in case and no such file exists; or if a value in the file is invalid.
    hingeless.errors.CaseFileError
        If the file cannot be read or is not a valid case file.
    """
    if isinstance(spec, str) and spec in BUILTIN_CASES:
        return BUILTIN_CASES[spec]
    if isinstance(spec, str):
        looks_like_path = (
            os.sep in spec
            or (os.altsep is not None and os.altsep in spec)
            or spec.lower().endswith(".toml")
        )
        if not looks_like_path and not os.path.exists(spec):
            raise ParameterError(
                f"unknown case {spec!r}: built-in cases are {_builtin_names()}, or give the"
                f" path of a .toml case file{_suggestion(spec, tuple(BUILTIN_CASES))}"
            )
    elif not isinstance(spec, os.PathLike):
        raise ParameterError(f"case must be a built-in case name or a path, got {_show(spec)}")
    case, _sweep = load_case_file(spec)
    return case


# --------------------------------------------------------------------------- --set


def _parse_value(text: str) -> Any:
    """Parse the value of ``--set key=value`` as a TOML-like scalar."""
    text = text.strip()
    lowered = text.lower()
    if lowered == "true":
        return True
    if lowered == "false":
        return False
    if lowered == "none":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)  # also 'nan' and 'inf': rejected later by validation
    except ValueError:
        pass
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        try:
            value = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            return text
        if isinstance(value, str):
            return value
    return text


def parse_settings(items: Sequence[str]) -> dict[str, Any]:
    """Parse the command line's ``--set key=value`` items into a dict.

    Each item is split on its first ``=``; key and value are stripped of surrounding
    blanks. The value is read as a scalar: an integer (``6``), a float (``0.0105``,
    ``1e-3``), ``true``/``false``, ``none`` (None, to reset a rigid-blade frequency), a
    quoted string (``"quasi-steady"`` or ``'quasi-steady'``), or else the bare text.
    ``nan``/``inf`` parse as floats and are rejected when the value is validated. A key
    given twice keeps its last value. The keys are checked by :meth:`Case.replace`.

    Parameters
    ----------
    items : Sequence[str]
        The ``key=value`` strings [-].

    Returns
    -------
    dict
        Keys and parsed values, in the order given [-].

    Raises
    ------
    hingeless.errors.ParameterError
        If an item has no ``=`` or an empty key.

    Examples
    --------
    >>> parse_settings(["kappa=0.0018", "modes=4", "aero=quasi-steady"])
    {'kappa': 0.0018, 'modes': 4, 'aero': 'quasi-steady'}
    """
    if isinstance(items, str):
        items = [items]
    settings: dict[str, Any] = {}
    for item in items:
        if not isinstance(item, str) or "=" not in item:
            raise ParameterError(f"--set expects key=value, got {_show(item)}")
        key, _, value = item.partition("=")
        key = key.strip()
        if not key:
            raise ParameterError(f"--set expects key=value, got {_show(item)}")
        settings.pop(key, None)
        settings[key] = _parse_value(value)
    return settings


def apply_settings(case: Case, items: Sequence[str]) -> Case:
    """Return ``case`` with the ``--set key=value`` items applied.

    Parameters
    ----------
    case : Case
        The case to start from [-].
    items : Sequence[str]
        The ``key=value`` strings, parsed by :func:`parse_settings` [-].

    Returns
    -------
    Case

    Raises
    ------
    hingeless.errors.ParameterError
        If an item is malformed, a key is unknown or a value is invalid.
    """
    settings = parse_settings(items)
    if not settings:
        return case
    speeds = {key: settings.pop(key) for key in ("rpm", "rotor_speed") if key in settings}
    if speeds:  # a case in SI units at another speed (at_rotor_speed)
        case = at_rotor_speed(case, **speeds)
    return case.replace(**settings) if settings else case


def at_rotor_speed(case: Case, *, rpm: Any = None, rotor_speed: Any = None) -> Case:
    """The case of a blade given in SI units turning at another speed.

    Parameters
    ----------
    case : Case
        A case with reference scales (``case.rotor``).
    rpm, rotor_speed : float, optional
        The new speed, exactly one of them [rev/min] or [rad/s].

    Returns
    -------
    Case
        Λ1, Λ2 and κ re-derived at the new Ω, ``rotor.rotor_speed`` the new speed
        (:func:`hingeless.model.dimensional.speed_change`).

    Raises
    ------
    hingeless.errors.ParameterError
        For a nondimensional case, or a speed that is not one finite number > 0.
    """
    factor, rotor = speed_change(case.rotor, rpm=rpm, rotor_speed=rotor_speed)
    blade = case.blade
    try:
        changed = case.replace(lambda_flap=blade.lambda_flap * factor,
                               lambda_lag=blade.lambda_lag * factor, kappa=blade.kappa * factor)
    except ParameterError as exc:
        raise ParameterError(f"rotor speed {rotor.rpm:g} rpm: {exc}") from None
    return dataclasses.replace(changed, rotor=rotor)
