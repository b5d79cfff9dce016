"""The constants of a blade's residual, each declaring how it stacks across operating points.

:class:`BladeConstants` holds every number :class:`hingeless.model.equations.BladeEquations`
reads that is fixed for one blade and one set of options but may differ from one operating
point of a lockstep batch to the next (stiffnesses, precone, the section table's node
arrays, the inflow row's constants, the structural mass and damping), the model's switches
that the points of a batch share, and the point's own records. Each field declares its
stacking rule (:func:`hingeless.model.stacking.stacks`), from which
:func:`hingeless.model.stacking.stack_equations` stacks them: a new constant is declared
here, once, and no stacking code changes. :func:`blade_constants` computes them from the
blade's parameters (docs/theory.md §16 for a section table).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import ParameterError
from .aerodynamics import SectionCoefficients
from .inflow import THRUST_FACTOR
from .modes import ModeBasis
from .sections import node_properties
from .stacking import BY_FIELDS, OWN, PER_POINT, PER_POINT_VECTOR, SHARED, stacks

__all__ = ["BladeConstants", "blade_constants", "aero_constants"]


@dataclasses.dataclass(frozen=True)
class BladeConstants:
    """The constants of one blade's residual (or of a lockstep stack of P blades).

    A constant of one blade is a float or a node array (G,) (a section table's); in a stack
    (:mod:`hingeless.model.stacking`) a ``per_point`` one is a (P, 1) column or a (P, G)
    block, a ``per_point_vector`` one a (P,) vector. None: the term is absent (the uniform
    blade, no offset, no pretwist, no damping; the rigid blade's torsion constants).
    Loads are in mΩ²R, stiffnesses in mΩ²R⁴, lengths in R (docs/theory.md).
    """

    # -- per point, broadcasting against the fields at the nodes
    cos_precone: object = stacks(PER_POINT)
    """cos β_p of the precone [-]."""
    sin_precone: object = stacks(PER_POINT)
    """sin β_p [-]."""
    coupling: object = stacks(PER_POINT)
    """The structural coupling (compliance blend) R̄ [-]."""
    stiff_flap: object = stacks(PER_POINT)
    """Flap stiffness λ_β (the rigid blade's root spring) [-]."""
    stiff_lag: object = stacks(PER_POINT)
    """Lag stiffness λ_ζ [-]."""
    inverse_flap: object = stacks(PER_POINT)
    """Flap compliance 1/EI_flap (at the nodes with a table) [-]."""
    inverse_lag: object = stacks(PER_POINT)
    """Lag compliance 1/EI_lag [-]."""
    tension_base: object = stacks(PER_POINT)
    """c_p² ∫_x^1 m ξ dξ: the centrifugal tension at the nodes [mΩ²R²]."""
    mass_to_tip: object = stacks(PER_POINT, default=None)
    """∫_x^1 m dξ at the nodes: the outboard mass, the hub acceleration's tension [-]."""
    root_mass: object = stacks(PER_POINT, default=None)
    """∫m over the span: the blade's mass [m R], for the root shear."""
    root_tension_base: object = stacks(PER_POINT, default=None)
    """c_p² ∫ m ξ dξ over the span: the centrifugal tension at the root [mΩ²R²]."""
    polar_inertia: object = stacks(PER_POINT, default=None)
    """Polar mass moment of inertia k_m² [R²] (elastic blade)."""
    propeller: object = stacks(PER_POINT, default=None)
    """The propeller moment's inertia difference times c_p² [R²] (elastic blade)."""
    rotary_flap: object = stacks(PER_POINT, default=None)
    """m k_m1²: the section's rotary inertia about the chord [R²] (``rotary_inertia``)."""
    rotary_lag: object = stacks(PER_POINT, default=None)
    """m k_m2²: its rotary inertia about the normal to the chord [R²] (``rotary_inertia``)."""
    torsion_stiffness: object = stacks(PER_POINT, default=None)
    """GJ plus the tension's k_A² T₀ [-] (elastic blade)."""
    mass: object = stacks(PER_POINT, default=None)
    """m(x) at the nodes of a section table [-]."""
    offset: object = stacks(PER_POINT, default=None)
    """m x_I: the first mass moment about the elastic axis [R]."""
    aero_offset: object = stacks(PER_POINT, default=None)
    """x_A: the aerodynamic centre ahead of the elastic axis [R]."""
    offset_flap: object = stacks(PER_POINT, default=None)
    """m z_I: the first mass moment along the chord's normal e₃ (docs/theory.md §16.8) [R]."""
    tension_offset: object = stacks(PER_POINT, default=None)
    """x_T: the tension centre ahead of the elastic axis (§16.8) [R]; with
    ``tension_offset_flap`` both are node arrays when either is not zero."""
    tension_offset_flap: object = stacks(PER_POINT, default=None)
    """z_T: the tension centre along the chord's normal e₃ (§16.8) [R]."""
    twist: object = stacks(PER_POINT, default=None)
    """θ_tw: the pretwist at the nodes [rad]."""
    twist_rotation: object = stacks(PER_POINT, default=None)
    """(sin θ_tw, cos θ_tw)."""
    twist_torque: object = stacks(PER_POINT, default=None)
    """k_A² T₀ θ_tw′: the tension's untwisting torque [mΩ²R²]."""
    offset_tension_radius: object = stacks(PER_POINT, default=None)
    """k_A² at the nodes of a table with a c.g. offset: the tension–torsion of the offsets'
    share of the axial force under precone, −c_ps_p∫m(x_I sin ϑ + z_I cos ϑ) (docs/theory.md
    §16.4, §16.8) [R²]."""
    offset_tension_twist: object = stacks(PER_POINT, default=None)
    """k_A² θ_tw′ with an offset and a pretwist: that share's untwisting [R²/R]."""
    structural_mass: object = stacks(PER_POINT, default=None)
    """The structural mass of each coordinate, (n,): the MAC's weights."""
    structural_mass_matrix: object = stacks(PER_POINT, default=None)
    """∫m ψ_i ψ_j, (n, n), with a section table (the energy fractions' metric)."""
    structural_damping: object = stacks(PER_POINT, default=None)
    """C_s, (n, n) (docs/theory.md §9.1)."""
    damping_transposed: object = stacks(PER_POINT, default=None)
    """C_sᵀ, contiguous: the damping force is q̇ @ C_sᵀ."""
    aero: SectionCoefficients = stacks(BY_FIELDS, default=None)
    """The section-load constants, chord-scaled at the nodes with a table."""
    # -- per point, as (P,) vectors: the inflow row and the thrust
    thrust_factor: object = stacks(PER_POINT_VECTOR, default=None)
    """k of the blade-element thrust C_T = (σa/2)(k θ₇₅ − k_λ λ) [-]."""
    inflow_factor: object = stacks(PER_POINT_VECTOR, default=0.5)
    """k_λ = ∫c̄x over [e, 1] [-]."""
    twist_equivalent: object = stacks(PER_POINT_VECTOR, default=0.0)
    """∫c̄x²θ_tw/∫c̄x²: the pretwist's share of θ₇₅ [rad]."""
    solidity: object = stacks(PER_POINT_VECTOR, default=None)
    """σ [-]."""
    lift_slope: object = stacks(PER_POINT_VECTOR, default=None)
    """a [1/rad]."""
    lift_reference: object = stacks(PER_POINT_VECTOR, default=None)
    """γ/6 before the chord scaling (a section table), for the thrust scale [-]."""
    # -- shared by the points of a stack
    has_aero: bool = stacks(SHARED, default=True)
    """A Lock number > 0 (not in vacuo)."""
    coupling_model: str = stacks(SHARED, default="compliance")
    """The resolved structural-coupling model, ``"axes"`` or ``"compliance"``."""
    axes: bool = stacks(SHARED, default=False)
    """``coupling_model == "axes"``: principal axes at R̄θ + φ."""
    # -- each point's own records (never read by the stacked residual)
    blade: object = stacks(OWN, default=None)
    """The nondimensional blade (hingeless.model.parameters.Blade)."""
    options: object = stacks(OWN, default=None)
    """The modelling options (hingeless.model.parameters.Options)."""
    properties: object = stacks(OWN, default=None)
    """A section table's properties at the nodes (hingeless.model.sections)."""
    rigid_frequencies: object = stacks(OWN, default=None)
    """(flap, lag) rotating frequencies of the rigid model [per rev]."""
    modal_frequencies: object = stacks(OWN, default=None)
    """The in-vacuo frequencies that set the structural damping [per rev]."""
    modal_directions: object = stacks(OWN, default=None)
    """Each such mode's direction (``"lag"``, ``"flap"``, ``"torsion"``)."""


def _rigid_frequencies(blade, given):
    flap, lag = blade.flap_frequency, blade.lag_frequency
    if flap is None or lag is None:
        if given is None:
            raise ParameterError(
                "the rigid model needs flap_frequency and lag_frequency (per rev, > 0)"
            )
        flap = given[0] if flap is None else flap
        lag = given[1] if lag is None else lag
    return float(flap), float(lag)


def aero_constants(blade, options, props) -> dict:
    """The constants of :class:`BladeConstants` that the Lock number γ enters (the only
    ones): the section-load constants ``aero`` (γ/6, chord-scaled at the nodes with a
    section table), ``lift_reference`` (γ/6 before that scaling, with a table) and
    ``has_aero`` (γ > 0).

    Parameters
    ----------
    blade, options
        The blade's parameters and modelling options.
    props : hingeless.model.sections.NodeProperties or None
        The section table's properties at the nodes (None: the uniform blade).
    """
    out = {}
    aero = SectionCoefficients.from_blade(blade, options.aero)
    if props is not None:
        out["lift_reference"] = aero.lift_factor
        aero = dataclasses.replace(aero, lift_factor=aero.lift_factor * props.chord,
                                   semichord=aero.semichord * props.chord)
    out["aero"] = aero
    out["has_aero"] = blade.lock_number > 0.0
    return out


def blade_constants(blade, options, basis: ModeBasis, to_tip, *, rigid: bool,
                    rigid_frequencies=None) -> BladeConstants:
    """The constants of one blade's residual (without the structural damping, which
    :class:`~hingeless.model.equations.BladeEquations` adds from its in-vacuo modes).

    Parameters
    ----------
    blade, options
        The blade's parameters and modelling options.
    basis : ModeBasis
        The Galerkin basis (its nodes x and weights).
    to_tip : ndarray or hingeless.model.modes.PanelIntegral
        The basis's running integral to the tip, transposed (f @ to_tip is ∫ to the tip
        at the nodes).
    rigid : bool
        The rigid-blade model.
    rigid_frequencies : tuple of float, optional
        (flap, lag) of the rigid model when the blade does not set them [per rev].
    """
    sections = getattr(blade, "sections", None)
    cutout = float(getattr(blade, "root_cutout", 0.0))
    nb, nt = basis.bending_count, basis.torsion_count
    k = {"blade": blade, "options": options}
    cos_precone = k["cos_precone"] = float(np.cos(blade.precone))
    k["sin_precone"] = float(np.sin(blade.precone))
    x = basis.x
    # Spanwise properties at the nodes (docs/theory.md §16.1); None: the uniform blade,
    # whose residual is then bit for bit the one without this section.
    props = node_properties(blade, x) if sections is not None else None
    k["properties"] = props
    if props is None:
        tension_base = cos_precone**2 * 0.5 * (1.0 - x * x)
        k["mass_to_tip"] = 1.0 - x
    else:
        # c_p² ∫_x^1 m ξ dξ: the centrifugal tension of the whole outboard mass.
        k["mass"] = props.mass
        tension_base = cos_precone**2 * ((props.mass * x) @ to_tip)
        k["mass_to_tip"] = props.mass @ to_tip
        if np.any(props.cg_offset != 0.0):
            k["offset"] = props.mass * props.cg_offset
        if np.any(props.aero_offset != 0.0):
            k["aero_offset"] = props.aero_offset
        # The flapwise c.g. and the tension-centre offsets (docs/theory.md §16.8).
        if np.any(props.cg_offset_flap != 0.0):
            k["offset_flap"] = props.mass * props.cg_offset_flap
        if np.any(props.tension_offset != 0.0) or np.any(props.tension_offset_flap != 0.0):
            k["tension_offset"] = props.tension_offset + 0.0 * x
            k["tension_offset_flap"] = props.tension_offset_flap + 0.0 * x
        if np.any(props.twist != 0.0):
            k["twist"] = props.twist
            k["twist_rotation"] = (np.sin(props.twist), np.cos(props.twist))
    k["tension_base"] = tension_base
    # The whole span's mass and centrifugal tension: the root shear (docs/theory.md §17).
    span_mass = basis.weights * (1.0 if props is None else props.mass)
    k["root_mass"] = float(np.sum(span_mass))
    k["root_tension_base"] = cos_precone**2 * float(span_mass @ x)
    k.update(aero_constants(blade, options, props))
    thrust_factor = THRUST_FACTOR[options.inflow]
    # Blade-element thrust of the undeformed blade (docs/theory.md §16.2):
    # C_T = (σa/2)(k θ₇₅ − k_λ λ), k = k₀ 3∫c̄x², k_λ = ∫c̄x over [e, 1].
    if props is not None or cutout > 0.0:
        chord = 1.0 if props is None else props.chord
        thrust_factor = thrust_factor * 3.0 * float(basis.weights @ (chord * x * x))
        k["inflow_factor"] = float(basis.weights @ (chord * x))
        if "twist" in k:
            weight = basis.weights * chord * x * x
            k["twist_equivalent"] = float(weight @ k["twist"]) / float(np.sum(weight))
    k["thrust_factor"] = thrust_factor
    k["solidity"] = float(blade.solidity)
    k["lift_slope"] = float(blade.lift_slope)
    k["coupling"] = float(blade.coupling)
    k["coupling_model"] = options.resolved_coupling_model
    # "axes": principal axes at R̄θ + φ with the full pitched stiffness (the compliance
    # blend with R̄ = 1); "compliance": the series blend with R̄ at θ + φ.
    k["axes"] = k["coupling_model"] == "axes"

    if rigid:
        flap, lag = _rigid_frequencies(blade, rigid_frequencies)
        inertia = 1.0 / 3.0
        if not flap > 1.0:
            raise ParameterError(
                "flap_frequency must be > 1 per rev for the rigid model "
                f"(a positive root spring), got {flap:g}"
            )
        k["rigid_frequencies"] = (flap, lag)
        k["stiff_flap"] = (flap * flap - 1.0) * inertia
        k["stiff_lag"] = lag * lag * inertia
    else:
        k["stiff_flap"] = float(blade.lambda_flap)
        k["stiff_lag"] = float(blade.lambda_lag)
        mu2 = blade.gyration_radius**2
        r2 = blade.gyration_ratio**2
        if props is None:
            k["polar_inertia"] = mu2
            k["propeller"] = mu2 * (1.0 - r2) / (1.0 + r2) * cos_precone**2
            k["torsion_stiffness"] = blade.kappa + blade.trapeze_ratio * mu2 * tension_base
        else:
            k["polar_inertia"] = props.polar_inertia
            k["propeller"] = props.inertia_difference * cos_precone**2
            k["torsion_stiffness"] = (props.torsion_stiffness
                                      + props.tension_radius_squared * tension_base)
            if "twist" in k:
                k["twist_torque"] = (props.tension_radius_squared * tension_base
                                     * props.twist_slope)
            if "offset" in k or "offset_flap" in k:  # their share of the axial force
                # under precone, in the tension–torsion (theory.md §16.4, §16.8)
                k["offset_tension_radius"] = props.tension_radius_squared
                if "twist" in k:
                    k["offset_tension_twist"] = (props.tension_radius_squared
                                                 * props.twist_slope)
        if options.rotary_inertia:  # m k_m1², m k_m2² from the polar sum and the difference
            polar = k["polar_inertia"]
            difference = (mu2 * (1.0 - r2) / (1.0 + r2) if props is None
                          else props.inertia_difference)
            k["rotary_flap"] = 0.5 * (polar - difference)
            k["rotary_lag"] = 0.5 * (polar + difference)

    # Compliance constants of the bending model (hingeless.model.physics.bending_moments).
    if props is None:
        k["inverse_flap"], k["inverse_lag"] = 1.0 / k["stiff_flap"], 1.0 / k["stiff_lag"]
    else:
        k["inverse_flap"] = 1.0 / props.flap_stiffness
        k["inverse_lag"] = 1.0 / props.lag_stiffness

    # Structural mass of each coordinate (diagonal: the shapes are orthonormal), the
    # weights of the MAC in root tracking. With a section table the structural mass
    # matrix ∫m ψ_i ψ_j is full (structural_mass_matrix, else None): the kinetic-energy
    # fractions of eigenvectors use it (energy_metric); its diagonal weights the MAC.
    if rigid:
        k["structural_mass"] = np.full(basis.size, 1.0 / 3.0)
    elif props is None:
        k["structural_mass"] = np.concatenate(
            [np.ones(2 * nb), np.full(nt, k["polar_inertia"])]
        )
    else:
        wt = basis.weights
        bending = (basis.shape * (props.mass * wt)) @ basis.shape.T
        torsion = (basis.twist * (props.polar_inertia * wt)) @ basis.twist.T
        matrix = np.zeros((basis.size, basis.size))
        nb2 = 2 * nb
        matrix[:nb, :nb] = bending
        matrix[nb:nb2, nb:nb2] = bending
        matrix[nb2:, nb2:] = torsion
        k["structural_mass_matrix"] = matrix
        k["structural_mass"] = np.diag(matrix).copy()
    return BladeConstants(**k)

