"""Plausibility of a case: is the blade one of the range of real blades?

A case far outside that range is valid (the model holds there, e.g. the rigid limits) but
most likely a unit mistake; :func:`plausibility_warnings` says which, naming the group, the
range and the likely mistake. It computes the first rotating flap frequency, an in-vacuo
linearization, so it lives in the analyses layer (``hingeless.validation`` holds the checks
that need no analysis).
"""

from __future__ import annotations

from ..errors import HingelessError
from .analysis import equivalent_rigid_frequencies

__all__ = ["plausibility_warnings", "REAL_BLADE_RANGES", "IMPLAUSIBLE_FACTOR",
           "IMPLAUSIBLE_FLAP_FREQUENCY"]


#: Ranges of the nondimensional groups of real hingeless blades [-] (README, "Parameters").
REAL_BLADE_RANGES: dict[str, tuple[float, float]] = {
    "lambda_flap": (0.005, 0.05), "lambda_lag": (0.02, 1.0), "kappa": (0.001, 0.05),
    "lock_number": (3.0, 15.0),
}
#: A group this factor outside its range of real blades is far outside: most likely a unit
#: mistake (a warning, not an error: the model still holds there, e.g. the rigid limits).
IMPLAUSIBLE_FACTOR: float = 100.0
#: First rotating flap frequency above which a blade is not a real hingeless rotor's
#: (real ones have 1.0–1.3/rev) [per rev].
IMPLAUSIBLE_FLAP_FREQUENCY: float = 3.0

_SYMBOLS = {"lambda_flap": "Λ1", "lambda_lag": "Λ2", "kappa": "κ", "lock_number": "γ"}
_SI_COLUMNS = {"lambda_flap": "flap_stiffness", "lambda_lag": "lag_stiffness",
               "kappa": "torsion_stiffness"}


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


def plausibility_warnings(case) -> list[str]:
    """One-line warnings for a case far outside the range of real blades.

    A nondimensional group (Λ1, Λ2, κ, γ > 0) more than :data:`IMPLAUSIBLE_FACTOR` outside
    :data:`REAL_BLADE_RANGES`, or a first rotating flap frequency in vacuo above
    :data:`IMPLAUSIBLE_FLAP_FREQUENCY`, is most likely a unit mistake (stiffnesses in
    N·mm² are 1e6 times too large); each warning names the group, the range and the likely
    mistake. The case is still valid: the command line prints the warnings on stderr and
    lists them in its JSON (``"warnings"``); nothing here prints.

    Parameters
    ----------
    case : Case
        The case to check.

    Returns
    -------
    list of str
        The warnings, empty for a plausible blade.
    """
    blade, dimensional = case.blade, case.rotor is not None
    out = []
    for name, (low, high) in REAL_BLADE_RANGES.items():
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
        out.append(f"{name} ({_SYMBOLS[name]}) = {value:.6g} is {where} of real blades "
                   f"({low:g}–{high:g})"
                   + _unit_hint(name, value > high, dimensional))
    flap = _flap_frequency(case)
    if flap is not None and flap > IMPLAUSIBLE_FLAP_FREQUENCY:
        hint = (": are the stiffnesses in N·mm² instead of N·m² (a factor 1e6, 1000 in the "
                "frequency)?" if dimensional else ": check lambda_flap (Λ1 = EI/(m Ω² R⁴))")
        out.append(f"the first rotating flap frequency is {flap:.4g}/rev, above the "
                   f"{IMPLAUSIBLE_FLAP_FREQUENCY:g}/rev of any real hingeless blade (they have "
                   f"1.0–1.3/rev){hint}")
    return out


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
