"""The number of modes chosen by the analysis (``modes = "auto"``) and the error it leaves.

A section table converges slowly in the number N of cantilever modes: the table's
properties change abruptly where the cantilever shapes are smooth, so the error falls in
steps as N grows, with plateaus on which two consecutive N agree to 1e-5 while both are
0.4 % off (the NREL 5-MW blade at N = 6-10, docs/real-blades.md). :func:`resolve_modes`
therefore never trusts two neighbouring N: it computes the lowest in-vacuo frequencies at
the N of :data:`AUTO_SEQUENCE` (each about 1.3-1.5 times the previous) and estimates the
error left at N_k from the change since N_{k-1} with the slowest algebraic rate a section
table can have, p = 1 (a step in a stiffness: docs/theory.md §16.9),

    e_k = max_j |f_j(N_k) - f_j(N_{k-1})| / f_j(N_k) / ((N_k / N_{k-1})^p - 1),

the largest over the checked frequencies (pooling them: on a plateau of one frequency
another still moves). The first N_k with e_k within the tolerance is chosen, else the
largest, reported as not converged. The frequencies checked are those of the blade in vacuo
about its undeformed state at θ = 0: at its nominal speed, or at rest for a case at rest;
the lowest :data:`CHECKED_ROOTS` and the lowest torsion root.

With the blade's own modes (``basis = "blade"``, docs/theory.md §16.11) the same rule runs on
the same N, and the estimate adds the error of the modes' own expansion, which no change of
N can show (:func:`hingeless.model.blade_modes.expansion_error`, the same rule on the number
of expansion functions). The blade's own torsion modes represent the static twist less
well than its frequencies (docs/theory.md §16.11: 4e-4 at N = 12 on the five-station table
in air at θ = 0.2, where the frequencies are within 1e-5), so with that basis the rule also
pools the equilibrium tip deflections (flap, lag, twist) at :data:`CHECKED_PITCH`, and the
chosen N converges them too.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from ..errors import ParameterError
from ..model.blade import AUTO_MODES, MAX_MODES, Options
from ..model.blade_modes import expansion_error
from ..model.energy import kinetic_energy_metric
from ..model.equations import BladeEquations
from ..model.modes import ModeConvergence
from ..model.parameters import Case
from .equilibrium import equilibrium_path
from .linear import eigen_analysis

__all__ = ["AUTO_SEQUENCE", "AUTO_TOLERANCE", "CONVERGENCE_RATE", "CHECKED_ROOTS",
           "CHECKED_PITCH", "resolve_modes", "mode_convergence", "checked_frequencies",
           "checked_tip"]

AUTO_SEQUENCE: tuple[int, ...] = (6, 8, 12, 16, 24, 32, 40)
"""The numbers of modes ``modes = "auto"`` tries, in order [-]."""

AUTO_TOLERANCE = 1e-4
"""Relative error of the checked frequencies that ``modes = "auto"`` asks for [-]."""

CONVERGENCE_RATE = 1.0
"""Algebraic rate p assumed in the error estimate, error ∝ N^-p: the slowest of a section
table (a step in a stiffness, docs/theory.md §16.9), so that the estimate errs high [-]."""

CHECKED_ROOTS = 6
"""The lowest in-vacuo frequencies checked (with the lowest torsion frequency) [-]."""

CHECKED_PITCH = 0.2
"""Collective pitch θ of the equilibrium whose tip deflections ``modes = "auto"`` also checks
with the blade's own modes (docs/theory.md §16.11) [rad]."""

TIP_FLOOR = (1e-6, 1e-4)
"""The smallest scales the tip's bending deflection [R] and its twist [rad] are compared to: a
change of a tip deflection smaller than these is measured against them, not against itself
(a torsionally stiff blade's twist of 1e-9 rad, NREL 5-MW, is not a number to converge) [-]."""


@functools.lru_cache(maxsize=128)
def checked_frequencies(blade, options: Options, at_rest: bool = False) -> np.ndarray:
    """The checked in-vacuo frequencies of a blade with an integer ``options.modes``.

    Parameters
    ----------
    blade : Blade
        The blade (its Lock number is set to 0 here).
    options : Options
        With ``modes`` an integer.
    at_rest : bool
        The blade at rest: M q̈ + K_E q = 0 with K_E the elastic stiffness alone (the part of
        the stiffness linear in Λ1, Λ2, κ), as the Campbell diagram's speed ratio 0.

    Returns
    -------
    ndarray
        The lowest :data:`CHECKED_ROOTS` frequencies, ascending, then the lowest
        torsion-dominated one (when the blade has elastic torsion and it is not among them)
        [per rev of the blade's speed]; read-only (cached per blade and options).
    """
    bare = dataclasses.replace(blade, lock_number=0.0)
    equations = BladeEquations(bare, options)
    zero = np.zeros(equations.size)
    mass, damping, stiffness = equations.linearize(zero, 0.0, 0.0)
    if at_rest:
        doubled = dataclasses.replace(bare, lambda_flap=2.0 * bare.lambda_flap,
                                      lambda_lag=2.0 * bare.lambda_lag, kappa=2.0 * bare.kappa)
        stiffness = BladeEquations(doubled, options).linearize(zero, 0.0, 0.0)[2] - stiffness
        damping = np.zeros_like(mass)
    # The fractions by the kinetic-energy metric every analysis names its roots by (the
    # offsets' and rotary inertia's terms included), so the torsion root is theirs.
    values, _, fractions = eigen_analysis(mass, damping, stiffness,
                                          kinetic_energy_metric(equations, 0.0),
                                          equations.directions)
    frequency = np.abs(values.imag)
    order = np.argsort(frequency, kind="stable")
    frequency, fractions = frequency[order], fractions[order]
    chosen = list(frequency[:CHECKED_ROOTS])
    torsion = np.flatnonzero(np.argmax(fractions, axis=1) == 2)
    if torsion.size and torsion[0] >= CHECKED_ROOTS:
        chosen.append(frequency[torsion[0]])
    chosen = np.asarray(chosen)
    chosen.setflags(write=False)  # cached: shared by every caller
    return chosen


@functools.lru_cache(maxsize=128)
def checked_tip(blade, options: Options, theta: float = CHECKED_PITCH):
    """The equilibrium tip deflections at pitch ``theta``, and the scale of each.

    Parameters
    ----------
    blade : Blade
        The blade, in air or in vacuo as given.
    options : Options
        With ``modes`` an integer.
    theta : float
        Collective pitch θ, reached by continuation from θ = 0 [rad].

    Returns
    -------
    (tip, scale) or None
        None when the continuation does not reach ``theta``: the estimate at that N and the
        next is then unknown (infinite), so that N is never taken as converged. ``tip``,
        shape (3,): tip flap w, lag v [R] and elastic twist φ [rad]; ``scale``, shape (3,):
        the size each is compared to, the tip's bending deflection √(w² + v²) for w and v,
        |φ| for φ, at least :data:`TIP_FLOOR` [R, rad]. Read-only (cached per blade,
        options and pitch).
    """
    equations = BladeEquations(blade, options)
    path = np.linspace(0.0, theta, 1 + math.ceil(abs(theta) / 0.05))
    result = equilibrium_path(equations, path)
    if not result.success:  # the estimate is then unknown at this N (never converged)
        return None
    w, v, phi = equations.tip(result.records[-1].coordinates)
    tip = np.array([w, v, phi], dtype=float)
    bending = max(math.hypot(tip[0], tip[1]), TIP_FLOOR[0])
    scale = np.array([bending, bending, max(abs(tip[2]), TIP_FLOOR[1])])
    for array in (tip, scale):
        array.setflags(write=False)
    return tip, scale


def _tip_change(previous, current, checked: bool) -> float:
    """The largest change of the checked tip deflections relative to their scales: 0 when
    the tip is not checked, infinite (unknown: never converged) when it is and the
    equilibrium was not found at either N."""
    if not checked:
        return 0.0
    if previous is None or current is None:
        return math.inf
    return float(np.max(np.abs(current[0] - previous[0]) / current[1]))


@functools.lru_cache(maxsize=64)
def _convergence(blade, options: Options, at_rest: bool, tolerance: float) -> ModeConvergence:
    tried, errors, changes = [], [], []
    previous = None
    floor = (expansion_error(blade, options.torsion == "elastic", CHECKED_ROOTS)
             if options.basis == "blade" else 0.0)
    tips = options.basis == "blade" and not at_rest  # the static tip too (§16.11)
    previous_tip = None
    for count in AUTO_SEQUENCE:
        counted = dataclasses.replace(options, modes=count)
        current = checked_frequencies(blade, counted, at_rest)
        current_tip = checked_tip(blade, counted) if tips else None
        tried.append(count)
        if previous is None:
            errors.append(math.nan)
            changes.append(math.nan)
        else:
            size = min(len(previous), len(current))
            change = float(np.max(np.abs(current[:size] - previous[:size]) / current[:size]))
            change = max(change, _tip_change(previous_tip, current_tip, tips))
            ratio = (count / tried[-2]) ** CONVERGENCE_RATE - 1.0
            changes.append(change)
            errors.append(change / ratio + floor)
            if errors[-1] <= tolerance:
                break
        previous, previous_tip = current, current_tip
    return ModeConvergence(count=tried[-1], estimated_error=errors[-1], tolerance=tolerance,
                           tried=tuple(tried), errors=tuple(errors), changes=tuple(changes),
                           roots=len(previous if previous is not None else current),
                           basis=options.basis, tip_pitch=CHECKED_PITCH if tips else None)


def mode_convergence(case: Case, tolerance: float = AUTO_TOLERANCE) -> ModeConvergence:
    """The N that ``modes = "auto"`` chooses for a case, and the error it leaves.

    Parameters
    ----------
    case : Case
        An elastic blade (any ``modes``: it is replaced by each N of :data:`AUTO_SEQUENCE`).
    tolerance : float
        Relative error asked for, > 0 [-].

    Returns
    -------
    ModeConvergence
    """
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and tolerance > 0):
        raise ParameterError(f"tolerance must be a finite number > 0, got {tolerance!r}")
    if case.options.model != "elastic":
        raise ParameterError("modes = 'auto' chooses the elastic blade's number of modes; the "
                             "rigid blade has none: give model = 'elastic' or a number")
    options = dataclasses.replace(case.options, modes=AUTO_SEQUENCE[0])
    return _convergence(case.blade, options, case.at_rest, float(tolerance))


def resolve_modes(case: Case) -> Case:
    """The case with ``modes = "auto"`` replaced by the N chosen, and its record kept.

    A case with a number of modes is returned as it is.

    Parameters
    ----------
    case : Case

    Returns
    -------
    Case
        ``modes`` the N of :func:`mode_convergence`, ``mode_convergence`` its record.
    """
    if case.options.modes != AUTO_MODES:
        return case
    record = mode_convergence(case)
    assert 1 <= record.count <= MAX_MODES
    return dataclasses.replace(case.replace(modes=record.count), mode_convergence=record)
