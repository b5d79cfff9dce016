"""The elastic hingeless blade's matrices on the moving hub, in SI units, at a rotor speed.

:func:`elastic_hub_matrices` turns :class:`~hingeless.model.rotor.ElasticBlade` into the
:class:`~hingeless.model.rotor.BladeMatrices` the rotor's assembly takes
(:mod:`hingeless.analyses.ground_resonance`): the blade rescaled to the speed
(:func:`hingeless.analyses.campbell_diagram.at_speed`, as the Campbell diagram does it), its
equilibrium at the rotor's collective pitch (continuation from θ = 0), and at it the blade's
M, C, K, the input matrix of the hub's acceleration and the root shear's rows
(:func:`hingeless.model.hub.hub_coupling`, all from the one residual), dimensioned by the
reference scales m₀ [kg/m], R [m] and the speed Ω [rad/s] (docs/theory.md §18.6):

M m₀R³, C m₀R³Ω, K m₀R³Ω², B m₀R², F_q m₀Ω²R², F_q̇ m₀ΩR², F_q̈ m₀R², m_b = m₀R ∫m dx,
and, in air with the blade's ``hub_air`` (the default), the hub's velocity in the air
loads (§17.5): B_v m₀ΩR², F_v m₀ΩR.

The blade's rows are then its nondimensional rows times m₀Ω²R³ with time in seconds, and
its modal coordinates stay as they are [-]. A blade without its lag damper is the case with
``damping_lag = 0``.
"""

from __future__ import annotations

import functools

import numpy as np

from hingeless.errors import ConvergenceError
from hingeless.model.hub import hub_coupling, root_shear_linearization
from hingeless.model.rotor import BladeMatrices, ElasticBlade

from .analysis import build_equations, equilibrium_at, stability_at
from .campbell_diagram import at_speed
from .linear import _structural, _with_inflow, analyze, has_inflow_root
from .naming import names_by_branch
from .tracking import LOW_CONFIDENCE, track_branches

__all__ = ["elastic_hub_matrices", "inertial_shear_rows", "coordinate_labels"]


def coordinate_labels(equations) -> tuple[str, ...]:
    """The names of the blade's coordinates: ``lag j``, ``flap j``, ``torsion j``."""
    nb, nt = equations.nb, equations.nt
    return tuple([f"lag {j}" for j in range(1, nb + 1)] + [f"flap {j}" for j in range(1, nb + 1)]
                 + [f"torsion {j}" for j in range(1, nt + 1)])


@functools.lru_cache(maxsize=256)
def elastic_hub_matrices(blade: ElasticBlade, rotor_speed: float, *,
                         damper: bool = True) -> BladeMatrices:
    """The elastic blade's :class:`~hingeless.model.rotor.BladeMatrices` at Ω [rad/s].

    Parameters
    ----------
    blade : ElasticBlade
    rotor_speed : float
        Ω [rad/s] (in the units of :attr:`ElasticBlade.scales` for a nondimensional case),
        > 0.
    damper : bool
        False: the blade's structural lag damping removed (an inoperative damper).

    Returns
    -------
    BladeMatrices
        Cached per (blade, Ω, damper); its arrays must not be changed.

    Raises
    ------
    hingeless.errors.ConvergenceError
        If the blade's equilibrium does not converge at this speed.
    """
    mass_per_length, radius, _ = blade.scales
    case = _speed_case(blade, rotor_speed, damper)
    equations = build_equations(case)
    state = equilibrium_at(case, blade.theta)
    c = hub_coupling(equations, state.coordinates, blade.theta, state.inflow)
    inertial = inertial_shear_rows(c.input)
    if case.blade.lock_number > 0.0:  # the air's share of the root shear (§17.2)
        vacuum = root_shear_linearization(build_equations(case.replace(lock_number=0.0)),
                                          state.coordinates[None], blade.theta, state.inflow)
        air = [full - alone[0] for full, alone in zip(
            (c.shear_coordinates, c.shear_rates, c.shear_accelerations),
            (vacuum.coordinates, vacuum.rates, vacuum.accelerations))]
        inertial = [a + b for a, b in zip(inertial, air)]
    omega = float(rotor_speed)
    velocity = {}
    if case.blade.lock_number > 0.0 and blade.hub_air:  # the air on the moving hub (§17.5)
        velocity = {"velocity_input": mass_per_length * radius ** 2 * omega * c.velocity_input,
                    "shear_velocity": mass_per_length * radius * omega * c.shear_velocity}
    rows = mass_per_length * radius ** 3  # the blade's rows: m₀R³ (Ω² with K, Ω with C)
    shear = mass_per_length * radius ** 2
    total_mass = -0.5 * float(np.trace(c.shear_input)) * mass_per_length * radius
    return BladeMatrices(
        mass=rows * c.mass, damping=rows * omega * c.damping,
        stiffness=rows * omega ** 2 * c.stiffness, input=shear * c.input,
        shear_coordinates=shear * omega ** 2 * inertial[0],
        shear_rates=shear * omega * inertial[1],
        shear_accelerations=shear * inertial[2], total_mass=total_mass,
        labels=coordinate_labels(equations), **velocity,
        **_named_modes(blade, rotor_speed, damper, equations, state))


#: The spacing of the naming's anchor speeds, a fraction of the blade's nominal speed [-]:
#: the isolated blade's roots are named from vacuum at the anchor nearest each speed and
#: carried from there to the speed by the mode tracker, one step of at most half of it.
ANCHOR_SPACING = 0.2


def anchor_speed(blade: ElasticBlade, rotor_speed: float) -> float:
    """The anchor speed [rad/s] the names at Ω = ``rotor_speed`` are carried from: the
    multiple of :data:`ANCHOR_SPACING` times the nominal speed nearest Ω (Ω itself below
    half a spacing)."""
    nominal = blade.scales[2]
    multiple = round(rotor_speed / (ANCHOR_SPACING * nominal))
    return rotor_speed if multiple < 1 else multiple * ANCHOR_SPACING * nominal


def _speed_case(blade: ElasticBlade, rotor_speed: float, damper: bool):
    case = at_speed(blade.case, rotor_speed / blade.scales[2])
    return case if damper else case.replace(damping_lag=0.0)


@functools.lru_cache(maxsize=64)
def _anchor_stability(blade: ElasticBlade, rotor_speed: float, damper: bool):
    """The isolated blade's analysis at Ω [rad/s], every root named from vacuum
    (:func:`hingeless.analyses.analysis.stability_at`); cached per (blade, Ω, damper)."""
    return stability_at(_speed_case(blade, rotor_speed, damper), blade.theta)


def _named_modes(blade: ElasticBlade, rotor_speed: float, damper: bool, equations,
                 state) -> dict:
    """The isolated blade's mode shapes (displacements) at Ω and the package's names for
    them, for naming the rotor's roots: each root named by the in-vacuo mode it continues
    from (:func:`hingeless.analyses.analysis.stability_at`) at the anchor speed
    (:func:`anchor_speed`), and carried from the anchor to Ω by the mode tracker
    (:func:`hingeless.analyses.tracking.track_branches`, as the Campbell diagram carries
    its names over the speeds). The speed then costs one linear analysis of the blade at
    its equilibrium ``state``; where the tracker is not confident (below
    :data:`~hingeless.analyses.tracking.LOW_CONFIDENCE`) or a root continues no branch, the
    roots are named from vacuum at Ω itself."""
    anchor = anchor_speed(blade, rotor_speed)
    stability = None
    if anchor != rotor_speed:
        try:
            named = _anchor_stability(blade, anchor, damper)
        except ConvergenceError:  # the anchor's equilibrium fails: named at Ω itself
            named = None
        if named is not None:
            stability = _carried(named, analyze(equations, state), equations)
    if stability is None:
        stability = _anchor_stability(blade, rotor_speed, damper)
    return {"mode_shapes": np.asarray(stability.modes),
            "mode_labels": tuple(root.name or root.label for root in stability.roots)}


def _carried(named, target, equations):
    """``target`` with the names of ``named``'s roots carried by one step of the mode
    tracker, or None where the step is not confident."""
    inflow = has_inflow_root(equations)
    source, goal = (_structural(named), _structural(target)) if inflow else (named, target)
    count = len(source.roots)
    if len(goal.roots) != count:
        return None
    tracked = track_branches([source.eigenvalues, goal.eigenvalues],
                             [source.modes, goal.modes], weights=equations.structural_mass,
                             first_order=np.arange(count))
    if np.any(tracked.confidence[1] < LOW_CONFIDENCE):  # one long step: confident only
        return None
    carried = names_by_branch(source, goal, tracked.index[1])
    if carried is None:
        return None
    return _with_inflow(carried, target) if inflow else carried


def inertial_shear_rows(input_matrix) -> list[np.ndarray]:
    """The root shear's rows F_q, F_q̇, F_q̈ of the blade's inertia, from its in-plane first
    moment's Jacobian P = Bᵀ (docs/theory.md §18.6): the force on the hub is minus the
    fixed-frame second derivative of the first moment, seen in the rotating frame
    (time in 1/Ω): F = −(P q̈ + 2 J P q̇ − P q), J the quarter turn (X, Y) → (−Y, X).

    Parameters
    ----------
    input_matrix : array_like, shape (n, 2)
        B = ∂R/∂(a_X, a_Y) of the blade's rows [m₀R², nondimensional].

    Returns
    -------
    list of numpy.ndarray
        F_q, F_q̇, F_q̈, each (2, n): rows F_X, F_Y.
    """
    first = np.asarray(input_matrix, dtype=float).T  # P, (2, n)
    quarter = np.array([-first[1], first[0]])       # J P
    return [first.copy(), -2.0 * quarter, -first]
