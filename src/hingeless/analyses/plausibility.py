"""Plausibility of a case: is the blade one of the range of real blades of its class?

A case far outside that range is valid (the model holds there, e.g. the rigid limits) but
most likely a unit mistake; :func:`plausibility_warnings` says which, naming the group, the
range and the likely mistake. It computes the first rotating flap frequency, an in-vacuo
linearization, so it lives in the analyses layer (``hingeless.validation`` holds the checks
that need no analysis).

Real blades come in two classes whose nondimensional groups differ: a helicopter blade turns
fast (tip speed Ω R about 190–240 m/s), a wind-turbine blade slowly (35–100 m/s), so the
same stiffness is a larger Λ = EI/(m Ω² R⁴) and a higher frequency per rev on the second.
A case in SI units is judged against the class of its tip speed, which depends neither on
the blade's size nor on the unit of its stiffnesses or masses; a nondimensional case (no tip
speed) against the helicopter blades' ranges. The tip speed itself is checked against that
of all real rotors: that catches a rotor speed in the wrong unit.
"""

from __future__ import annotations

from ..errors import HingelessError
from .analysis import equivalent_rigid_frequencies

__all__ = ["plausibility_warnings", "blade_class", "REAL_BLADE_RANGES",
           "WIND_TURBINE_BLADE_RANGES", "IMPLAUSIBLE_FACTOR", "IMPLAUSIBLE_FLAP_FREQUENCY",
           "IMPLAUSIBLE_WIND_TURBINE_FLAP_FREQUENCY", "WIND_TURBINE_TIP_SPEED",
           "REAL_TIP_SPEEDS"]


#: Ranges of the nondimensional groups of real hingeless helicopter blades [-] (README,
#: "Parameters"); a nondimensional case, and a case in SI units whose tip speed is at least
#: :data:`WIND_TURBINE_TIP_SPEED`, is judged against them.
REAL_BLADE_RANGES: dict[str, tuple[float, float]] = {
    "lambda_flap": (0.005, 0.05), "lambda_lag": (0.02, 1.0), "kappa": (0.001, 0.05),
    "lock_number": (3.0, 15.0),
}
#: Ranges of the nondimensional groups of real wind-turbine blades [-], those of a case in
#: SI units whose tip speed is below :data:`WIND_TURBINE_TIP_SPEED` (docs/real-blades.md,
#: "Plausibility warnings by the blade's class"): Λ1 and Λ2 of the reference turbines'
#: blades at their decks' speeds (pyBModes: NREL 5-MW, IEA 3.4, 10, 15 and 22 MW, a 25 MW
#: upscale), κ from the NREL 5-MW blade's published torsion (0.014) up to the decks'
#: stiff-torsion placeholder, GJ = 100 times the edgewise stiffness (106), γ up to the
#: NREL 5-MW blade's 27 with its chord at a = 2π.
WIND_TURBINE_BLADE_RANGES: dict[str, tuple[float, float]] = {
    "lambda_flap": (0.08, 0.6), "lambda_lag": (0.2, 1.1), "kappa": (0.01, 110.0),
    "lock_number": (3.0, 30.0),
}
#: A group this factor outside its range of real blades is far outside: most likely a unit
#: mistake (a warning, not an error: the model still holds there, e.g. the rigid limits).
IMPLAUSIBLE_FACTOR: float = 100.0
#: First rotating flap frequency above which a blade is not a real hingeless helicopter
#: rotor's (real ones have 1.0–1.3/rev) [per rev].
IMPLAUSIBLE_FLAP_FREQUENCY: float = 3.0
#: First rotating flap frequency above which a blade is not a real wind turbine's (the
#: reference turbines' blades have 3.7–9.6/rev at their decks' speeds, 3 to 12.1 rpm)
#: [per rev].
IMPLAUSIBLE_WIND_TURBINE_FLAP_FREQUENCY: float = 20.0
#: Tip speed Ω R below which a case in SI units is judged as a wind-turbine blade [m/s]:
#: between the wind turbines' 34–97 m/s and the helicopters' 190–240 m/s.
WIND_TURBINE_TIP_SPEED: float = 150.0
#: Tip speeds Ω R outside which no real rotor turns at its operating speed [m/s]: below
#: the slowest reference wind turbine's 34 m/s, above the helicopters' 240 m/s (a tip Mach
#: number 0.7 in hover) short of the speed of sound. A rotor speed in the wrong unit (a
#: factor 60/(2π) = 9.55) puts every rotor of 34–240 m/s outside, except a helicopter
#: faster than 239 m/s with its rad/s given as rpm.
REAL_TIP_SPEEDS: tuple[float, float] = (25.0, 300.0)

_SYMBOLS = {"lambda_flap": "Λ1", "lambda_lag": "Λ2", "kappa": "κ", "lock_number": "γ"}
_SI_COLUMNS = {"lambda_flap": "flap_stiffness", "lambda_lag": "lag_stiffness",
               "kappa": "torsion_stiffness"}
_CLASS_RANGES = {"helicopter": REAL_BLADE_RANGES, "wind turbine": WIND_TURBINE_BLADE_RANGES}
# How a message names the blades of a class (the helicopter's as before classes existed).
_CLASS_BLADES = {"helicopter": "real blades", "wind turbine": "real wind-turbine blades"}
_TIP_SPEEDS_SEEN = "helicopters 190–240 m/s, wind turbines 34–97 m/s"


def _unit_hint(name: str, high: bool, dimensional: bool) -> str:
    """The likely unit mistake behind a group far outside real blades' range."""
    if name == "lock_number":  # only too low is possible (γ <= 30)
        return (": is the mass per length in g/m instead of kg/m (a factor 1000)?"
                if dimensional else ": γ = ρ a c R⁴/I_b (0 is in vacuo)")
    if dimensional:
        column = _SI_COLUMNS[name]
        if high:
            return f": is {column} in N·mm² instead of N·m² (a factor 1e6)?"
        return (f": is {column} in kN·m² instead of N·m² (a factor 1000), or the mass per "
                "length in g/m instead of kg/m?")
    if high:
        return ": is it a dimensional stiffness [N·m²] instead of EI/(m Ω² R⁴)?"
    return ": it is the stiffness divided by m Ω² R⁴"


def blade_class(case) -> str:
    """The class of real blades a case is judged against: ``"helicopter"`` or ``"wind
    turbine"``.

    A case in SI units turning with a tip speed Ω R below :data:`WIND_TURBINE_TIP_SPEED` is a
    wind turbine's; any other (a faster one, one at rest, a nondimensional case) a
    helicopter's.

    Parameters
    ----------
    case : Case
        The case.

    Returns
    -------
    str
        ``"helicopter"`` or ``"wind turbine"``.
    """
    rotor = case.rotor
    if rotor is None or case.at_rest:
        return "helicopter"
    return ("wind turbine" if rotor.speed * rotor.radius < WIND_TURBINE_TIP_SPEED
            else "helicopter")


def plausibility_warnings(case) -> list[str]:
    """One-line warnings for a case far outside the range of real blades of its class.

    The class is :func:`blade_class`'s, from the tip speed. A nondimensional group (Λ1, Λ2,
    κ, γ > 0) more than :data:`IMPLAUSIBLE_FACTOR` outside the class's ranges
    (:data:`REAL_BLADE_RANGES`, :data:`WIND_TURBINE_BLADE_RANGES`), a first rotating flap
    frequency in vacuo above the class's ceiling (:data:`IMPLAUSIBLE_FLAP_FREQUENCY`,
    :data:`IMPLAUSIBLE_WIND_TURBINE_FLAP_FREQUENCY`), or, in SI units, a tip speed outside
    :data:`REAL_TIP_SPEEDS`, is most likely a unit mistake (stiffnesses in N·mm² are 1e6
    times too large, a rotor speed in rpm as rad/s 9.55 times too fast); each warning names
    the quantity, the range and the likely mistake. The case is still valid: the command
    line prints the warnings on stderr and lists them in its JSON (``"warnings"``); nothing
    here prints. A blade at rest (``rpm = 0``) has no per-rev quantities: no warnings.

    Parameters
    ----------
    case : Case
        The case to check.

    Returns
    -------
    list of str
        The warnings, empty for a plausible blade.
    """
    blade, rotor = case.blade, case.rotor
    if case.at_rest:
        return []
    dimensional = rotor is not None
    out = [] if rotor is None else _tip_speed_warnings(rotor.speed * rotor.radius)
    kind = blade_class(case)
    for name, (low, high) in _CLASS_RANGES[kind].items():
        value = getattr(blade, name)
        if name == "lock_number" and value == 0.0:
            continue  # in vacuo on purpose
        if name == "kappa" and case.options.model == "rigid":
            continue  # no torsion
        if value > IMPLAUSIBLE_FACTOR * high:
            where = f"{_factor(value / high)} times the largest"
        elif value < low / IMPLAUSIBLE_FACTOR:
            where = f"1/{_factor(low / value)} of the smallest"
        else:
            continue
        out.append(f"{name} ({_SYMBOLS[name]}) = {value:.6g} is {where} of "
                   f"{_CLASS_BLADES[kind]} ({low:g}–{high:g})"
                   + _unit_hint(name, value > high, dimensional))
    flap = _flap_frequency(case)
    ceiling = (IMPLAUSIBLE_WIND_TURBINE_FLAP_FREQUENCY if kind == "wind turbine"
               else IMPLAUSIBLE_FLAP_FREQUENCY)
    if flap is not None and flap > ceiling:
        out.append(_flap_warning(flap, kind, dimensional))
    return out


def _tip_speed_warnings(tip_speed: float) -> list[str]:
    """The warning of a tip speed Ω R [m/s] outside :data:`REAL_TIP_SPEEDS`, if any."""
    slowest, fastest = REAL_TIP_SPEEDS
    if tip_speed > fastest:
        return [f"the tip speed Ω R = {tip_speed:.4g} m/s is above the {fastest:g} m/s of any "
                f"real rotor ({_TIP_SPEEDS_SEEN}): is rotor_speed in rpm instead of rad/s "
                "(a factor 9.55)?"]
    if tip_speed < slowest:
        return [f"the tip speed Ω R = {tip_speed:.4g} m/s is below the {slowest:g} m/s of any "
                f"real rotor at its operating speed ({_TIP_SPEEDS_SEEN}): is rpm in rad/s "
                "instead of rev/min (a factor 9.55)?"]
    return []


def _flap_warning(flap: float, kind: str, dimensional: bool) -> str:
    """The warning of a first rotating flap frequency [per rev] above its class's ceiling."""
    if kind == "wind turbine":  # only in SI units
        return (f"the first rotating flap frequency is {flap:.4g}/rev, above the "
                f"{IMPLAUSIBLE_WIND_TURBINE_FLAP_FREQUENCY:g}/rev of any real wind-turbine "
                "blade (they have 3.7–9.6/rev at 3–12 rpm): are the stiffnesses in N·mm² "
                "instead of N·m² (a factor 1e6, 1000 in the frequency), or rpm in rad/s "
                "instead of rev/min (a factor 9.55, as much in the frequency)?")
    hint = (": are the stiffnesses in N·mm² instead of N·m² (a factor 1e6, 1000 in the "
            "frequency)?" if dimensional else ": check lambda_flap (Λ1 = EI/(m Ω² R⁴))")
    return (f"the first rotating flap frequency is {flap:.4g}/rev, above the "
            f"{IMPLAUSIBLE_FLAP_FREQUENCY:g}/rev of any real hingeless blade (they have "
            f"1.0–1.3/rev){hint}")


def _factor(ratio: float) -> str:
    """A large ratio to two significant digits: 2100, 2.1e5."""
    return f"{ratio:.0f}" if ratio < 1e4 else f"{ratio:.2g}".replace("e+0", "e").replace(
        "e+", "e")


def _flap_frequency(case) -> float | None:
    """The first rotating flap frequency in vacuo at θ = 0 [per rev] (the rigid blade's
    ``flap_frequency`` if given); None if it cannot be computed."""
    if case.options.model == "rigid" and case.blade.flap_frequency is not None:
        return float(case.blade.flap_frequency)
    try:
        modes = case.options.modes if isinstance(case.options.modes, int) else 6  # "auto"
        return float(equivalent_rigid_frequencies(case.blade, modes)[0])
    except (HingelessError, ArithmeticError, ValueError):
        return None
