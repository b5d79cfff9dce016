"""The rotor on its support over a range of rotor speeds: the fixed-frame Coleman diagram
and the unstable bands (ground resonance).

:func:`rotor_sweep` solves the roots at each rpm (:func:`~hingeless.analyses.
ground_resonance.rotor_stability`, multiblade or Floquet) and finds each band where the
largest real part exceeds a threshold τ (:data:`GROWTH_THRESHOLD` times Ω, a round-off
floor of the method) by Brent's method between the speeds that bracket its edges; the
peak growth rate by a bounded scalar maximization inside the band. Where the growth rises
as the square root of the distance to the edge (an undamped coalescence), the edge found
is within (τ / c)² of the true one, far below the tolerances of the tests. A band
narrower than the spacing of the speeds can be missed; a band open at the sweep's end has
that speed as its edge.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import scipy.optimize

from hingeless.analyses.ground_resonance import RotorStability, rotor_stability
from hingeless.model.rotor import RotorCase

__all__ = ["UnstableBand", "RotorSweep", "rotor_sweep", "GROWTH_THRESHOLD"]

#: τ / Ω, the growth rate below which a root counts as neutral, by method [-].
GROWTH_THRESHOLD = {"multiblade": 1e-10, "floquet": 1e-8}


@dataclasses.dataclass(frozen=True)
class UnstableBand:
    """A range of rotor speed in which a root grows.

    Attributes
    ----------
    start_rpm, stop_rpm : float
        Its edges [rpm].
    name : str
        The growing root's name at the peak.
    peak_real : float
        The largest growth rate in the band [1/s].
    peak_rpm : float
        Where [rpm].
    """

    start_rpm: float
    stop_rpm: float
    name: str
    peak_real: float
    peak_rpm: float

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class RotorSweep:
    """The roots of the rotor at each speed of a sweep and its unstable bands.

    Attributes
    ----------
    case : RotorCase
    points : tuple of RotorStability
        One per rpm, in the order asked.
    bands : tuple of UnstableBand
    method : str
    """

    case: RotorCase
    points: tuple
    bands: tuple
    method: str

    @property
    def rpm(self) -> np.ndarray:
        """The rotor speeds [rpm]."""
        return np.array([p.rpm for p in self.points])

    def to_dict(self) -> dict[str, Any]:
        """The sweep as the JSON of ``hingeless rotor``: ``rpm``, ``roots`` (a list per
        rpm), ``bands``, ``method``."""
        return {"rpm": [float(r) for r in self.rpm],
                "roots": [[root.to_dict() for root in p.roots] for p in self.points],
                "bands": [band.to_dict() for band in self.bands],
                "method": self.method}


def _method(case: RotorCase, method: str | None) -> str:
    return method or ("multiblade" if case.time_invariant else "floquet")


def rotor_sweep(case: RotorCase, rpms, *, method: str | None = None) -> RotorSweep:
    """The Coleman diagram and the unstable bands of a rotor over its speeds.

    Parameters
    ----------
    case : RotorCase
    rpms : sequence of float
        Rotor speeds [rpm], > 0, increasing.
    method : str, optional
        ``"multiblade"`` or ``"floquet"``; default as :func:`rotor_stability` chooses.

    Returns
    -------
    RotorSweep
    """
    chosen = _method(case, method)
    rpms = [float(r) for r in rpms]
    points = tuple(rotor_stability(case, r, method=chosen) for r in rpms)
    return RotorSweep(case=case, points=points,
                      bands=tuple(_bands(case, points, chosen)), method=chosen)


def _growth(case: RotorCase, method: str):
    def excess(rpm: float) -> float:
        omega = rpm * math.pi / 30.0
        return rotor_stability(case, rpm, method=method).max_real - (
            GROWTH_THRESHOLD[method] * omega)
    return excess


def _bands(case: RotorCase, points, method: str) -> list[UnstableBand]:
    if not points:
        return []
    excess = _growth(case, method)
    values = [p.max_real - GROWTH_THRESHOLD[method] * p.rpm * math.pi / 30.0 for p in points]
    rpms = [p.rpm for p in points]
    bands = []
    start = rpms[0] if values[0] > 0 else None
    for j in range(1, len(points)):
        if values[j - 1] <= 0 < values[j]:
            start = _edge(excess, rpms[j - 1], rpms[j])
        elif values[j - 1] > 0 >= values[j]:
            bands.append(_band(case, method, start, _edge(excess, rpms[j - 1], rpms[j])))
            start = None
    if start is not None:
        bands.append(_band(case, method, start, rpms[-1]))
    return bands


def _edge(excess, low: float, high: float) -> float:
    return float(scipy.optimize.brentq(excess, low, high, xtol=1e-11, rtol=1e-15,
                                       maxiter=200))


def _band(case: RotorCase, method: str, start: float, stop: float) -> UnstableBand:
    def negative_growth(rpm: float) -> float:
        return -rotor_stability(case, rpm, method=method).max_real

    if stop > start:
        found = scipy.optimize.minimize_scalar(negative_growth, bounds=(start, stop),
                                               method="bounded",
                                               options={"xatol": 1e-6 * stop})
        peak_rpm = float(found.x)
    else:
        peak_rpm = start
    at_peak = rotor_stability(case, peak_rpm, method=method)
    top = at_peak.roots[0]
    return UnstableBand(start_rpm=float(start), stop_rpm=float(stop), name=top.name,
                        peak_real=float(top.real), peak_rpm=peak_rpm)
