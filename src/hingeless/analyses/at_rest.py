"""The frequencies of a blade at rest (``rpm = 0`` in a case in SI units), in Hz.

The nondimensional model is per rev of a turning rotor; a blade at rest has no rev, so a
case at rest is nondimensionalized at a speed of units Ω_u = √(EI_flap/(m R⁴))
(:class:`hingeless.model.dimensional.Rotor`, ``at_rest``) and solved as the Campbell
diagram solves its speed ratio 0 (:func:`hingeless.analyses.campbell_diagram._nonrotating`):
M q̈ + K_E q = 0 about the undeformed blade, K_E the elastic stiffness alone, in vacuo (no
rotation, no airflow in hover). Its roots, per Ω_u, times Ω_u/2π are in Hz. This is the
first check of a blade table against a shake test, and against BModes or an FE model at
rest; nothing else (equilibria, stability, flutter) has a meaning at rest.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..model.equations import DIRECTIONS
from ..model.parameters import Case
from ..validation import check_theta
from .campbell_diagram import _nonrotating
from .linear import MIXED_THRESHOLD

__all__ = ["RestMode", "RestFrequencies", "frequencies_at_rest"]


@dataclass(frozen=True)
class RestMode:
    """One natural mode of the blade at rest.

    Attributes
    ----------
    name : str
        ``"<direction> <k>"``: the k-th mode whose kinetic energy is mostly in that
        direction, in ascending frequency (``"flap 1"``, ``"lag 1"``, ...).
    label : str
        The direction holding the largest share of the kinetic energy.
    frequency_hz : float
        Natural frequency f [Hz].
    fractions : dict
        Kinetic-energy share of each direction (``lag``, ``flap``, ``torsion``) [-].
    """

    name: str
    label: str
    frequency_hz: float
    fractions: dict

    @property
    def angular_frequency(self) -> float:
        """ω = 2π f [rad/s]."""
        return 2.0 * math.pi * self.frequency_hz

    @property
    def mixed(self) -> bool:
        """No direction holds :data:`MIXED_THRESHOLD` of the kinetic energy."""
        return max(self.fractions.values()) < MIXED_THRESHOLD

    def to_dict(self) -> dict:
        """The JSON record of the mode."""
        return {"name": self.name, "label": self.label, "frequency_hz": self.frequency_hz,
                "fractions": dict(self.fractions), "mixed": self.mixed}


@dataclass(frozen=True)
class RestFrequencies:
    """The natural modes of a blade at rest, ascending in frequency.

    Attributes
    ----------
    case : Case
        The case (at rest).
    theta : float
        Collective pitch [rad] (it turns the sections' principal axes).
    roots : tuple of RestMode
    """

    case: Case
    theta: float
    roots: tuple


def frequencies_at_rest(case: Case, theta: float = 0.0) -> RestFrequencies:
    """The natural frequencies of a blade at rest, in Hz.

    Parameters
    ----------
    case : Case
        A case at rest (``rpm = 0``; :func:`hingeless.analyses.analysis.resolve_case`
        chooses its N when it has ``modes = "auto"``).
    theta : float, default 0
        Collective pitch θ [rad].

    Returns
    -------
    RestFrequencies

    Raises
    ------
    hingeless.errors.ParameterError
        For a case that turns (its frequencies at rest are the Campbell diagram's speed
        ratio 0), or a bad ``theta``.
    """
    if not case.at_rest:
        raise ParameterError("frequencies_at_rest takes a case at rest (rpm = 0); a turning "
                             "blade's frequencies at rest are its Campbell diagram at speed 0")
    theta = check_theta(theta, "theta")
    unit = case.rotor.rotor_speed  # the speed of units Ω_u [rad/s]
    turning = dataclasses.replace(case, rotor=dataclasses.replace(case.rotor, at_rest=False))
    turning = dataclasses.replace(turning.replace(lock_number=0.0),
                                  mode_convergence=case.mode_convergence)
    values, _, fractions, _ = _nonrotating(turning, theta)
    frequency = np.abs(values.imag)
    order = np.argsort(frequency, kind="stable")
    counts = dict.fromkeys(DIRECTIONS, 0)
    roots = []
    for k in order:
        shares = {d: float(fractions[k][j]) for j, d in enumerate(DIRECTIONS)}
        label = max(shares, key=shares.get)
        counts[label] += 1
        roots.append(RestMode(name=f"{label} {counts[label]}", label=label,
                              frequency_hz=float(frequency[k] * unit / (2.0 * math.pi)),
                              fractions=shares))
    return RestFrequencies(case=case, theta=theta, roots=tuple(roots))
