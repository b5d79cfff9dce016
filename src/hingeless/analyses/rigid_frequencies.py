"""The first rotating flap and lag frequencies in vacuo of many blades at once.

:func:`rotating_frequencies` is :func:`hingeless.analyses.analysis.equivalent_rigid_frequencies`
(the rigid-blade model's default frequencies, and a θ_crit map's ``flap_frequency`` and
``lag_frequency`` outputs) of several blades, stacked as the lockstep engine stacks a sweep
chunk's equations (:func:`hingeless.model.stacking.stack_equations`).
"""

from __future__ import annotations

import numpy as np

from ..model.equations import BladeEquations
from ..model.parameters import Options
from ..model.stacking import stack_equations, structure_key
from .linear import lowest_block_modes

__all__ = ["rotating_frequencies"]


def rotating_frequencies(blades, modes: int) -> list:
    """:func:`hingeless.analyses.analysis.equivalent_rigid_frequencies` of several blades
    (the first rotating flap and lag frequencies in vacuo at θ = 0, no precone, torsion
    rigid) from one stacked jet pass for M and K
    (:meth:`~hingeless.model.equations.BladeEquations.mass_and_stiffness`) and, per
    direction, one stacked ``solve`` and ``eig`` of the blocks
    (:func:`hingeless.analyses.linear.lowest_block_modes`); equal to it to rounding. The
    blades' equations after the first are its
    :meth:`~hingeless.model.equations.BladeEquations.with_blade` (the same attributes).

    Parameters
    ----------
    blades : sequence of Blade
    modes : int
        Galerkin modes [-].

    Returns
    -------
    list of (float, float)
        (flap, lag) per blade [per rev].
    """
    options = Options(modes=modes, torsion="rigid")
    bare = []  # the first built, the others its equations of another blade (with_blade)
    for b in blades:
        b = b.with_values(lock_number=0.0, precone=0.0)
        bare.append(bare[0].with_blade(b) if bare else BladeEquations(b, options))
    groups: dict = {}  # blades of other bases or kinds of table: one stack each
    for p, eqs in enumerate(bare):
        groups.setdefault(structure_key(eqs), []).append(p)
    out = [None] * len(bare)
    for members in groups.values():
        stacked = stack_equations([bare[p] for p in members])
        P, n = len(members), stacked.size
        mass, stiffness = stacked.mass_and_stiffness(np.zeros((P, n)), np.zeros(P), np.zeros(P))
        flap, lag = (np.sqrt(lowest_block_modes(
            mass, stiffness, np.flatnonzero(stacked.directions == direction))[0])
            for direction in ("flap", "lag"))
        for g, p in enumerate(members):
            out[p] = (float(flap[g]), float(lag[g]))
    return out
