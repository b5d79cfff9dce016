"""The roots of a pitch sweep followed from point to point, for the figures.

:func:`follow_roots` works on the light results the figures get (eigenvalues and energy
fractions, no mode vectors: the report's workers send Stability records without their
matrices), so it matches consecutive roots by their distance in the complex plane
(:func:`hingeless.analyses.stability.match_roots`, the package's nearest-root assignment),
not by the mass-weighted MAC of the mode tracker
(:func:`hingeless.analyses.tracking.track_branches`), which needs the mode vectors.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..analyses.stability import match_roots
from ..model.equations import DIRECTIONS

__all__ = ["Branch", "follow_roots", "DEFAULT_MAX_FREQUENCY", "NAME_FRACTION"]

DEFAULT_MAX_FREQUENCY = 4.0
"""Branches whose frequency at the first pitch is at most this are drawn [per rev]."""

NAME_FRACTION = 0.05
"""A branch is named by the directions holding at least this share of its kinetic energy
at the first pitch, largest first (e.g. ``"flap–torsion 2.45/rev"``) [-]."""


@dataclass(frozen=True)
class Branch:
    """One eigenvalue followed along a sequence of pitch angles.

    Attributes
    ----------
    name : str
        The directions holding at least :data:`NAME_FRACTION` of its kinetic energy and its
        frequency, at the first pitch, e.g. ``"lag 1.19/rev"``, ``"flap–torsion 2.45/rev"``.
    direction : str
        ``"lag"``, ``"flap"`` or ``"torsion"`` (kinetic-energy label at the first pitch).
    theta : ndarray, shape (k,)
        Pitch angles [rad].
    eigenvalues : ndarray of complex, shape (k,)
        s = σ + iω along the branch [per rev].
    fractions : ndarray, shape (k, 3)
        Kinetic-energy fractions in (lag, flap, torsion) along the branch [-].
    """

    name: str
    direction: str
    theta: np.ndarray
    eigenvalues: np.ndarray
    fractions: np.ndarray

    @property
    def real(self) -> np.ndarray:
        """σ along the branch [per rev]."""
        return self.eigenvalues.real

    @property
    def frequency(self) -> np.ndarray:
        """ω along the branch [per rev]."""
        return self.eigenvalues.imag

    def at(self, theta: float) -> complex:
        """The eigenvalue at the listed pitch nearest ``theta``."""
        return complex(self.eigenvalues[int(np.argmin(np.abs(self.theta - theta)))])


def follow_roots(results: Sequence, max_frequency: float | None = DEFAULT_MAX_FREQUENCY,
                 ) -> list[Branch]:
    """Follow the roots of a pitch sweep from point to point.

    Consecutive points are matched by the optimal assignment on the distance in the complex
    plane (:func:`hingeless.analyses.stability.match_roots`); the sweep should be fine enough that
    roots move less than their spacing between points.

    Parameters
    ----------
    results : sequence of Stability
        In order of pitch.
    max_frequency : float or None
        Keep the branches whose frequency at the first point is at most this [per rev];
        None keeps all.

    Returns
    -------
    list of Branch
        In ascending frequency at the first point.
    """
    if not results:
        return []
    first = results[0]
    values = [np.asarray(first.eigenvalues)]
    fractions = [np.asarray(first.fractions)]
    current = values[0]
    for result in results[1:]:
        index = match_roots(current, np.asarray(result.eigenvalues))
        current = np.asarray(result.eigenvalues)[index]
        values.append(current)
        fractions.append(np.asarray(result.fractions)[index])
    values = np.array(values)
    fractions = np.array(fractions)
    theta = np.array([r.theta for r in results])
    branches = []
    for k in np.argsort(values[0].imag, kind="stable"):
        frequency = values[0, k].imag
        if frequency <= 0 or (max_frequency is not None and frequency > max_frequency):
            continue
        share = fractions[0, k]
        root = first.roots[k] if getattr(first, "roots", None) else None
        if root is not None and getattr(root, "name", None):
            # Named by the in-vacuo mode it continues from (hingeless.analyses.stability.label_roots).
            direction, title = root.label, root.name
        else:
            direction = DIRECTIONS[int(np.argmax(share))]
            title = "–".join(DIRECTIONS[j] for j in np.argsort(-share)
                             if share[j] >= NAME_FRACTION)
        branches.append(Branch(
            name=f"{title} {frequency:.2f}/rev", direction=direction, theta=theta,
            eigenvalues=values[:, k].copy(), fractions=fractions[:, k].copy(),
        ))
    return branches


# --------------------------------------------------------------------------- figures
