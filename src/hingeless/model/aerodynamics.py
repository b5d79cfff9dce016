"""Strip-theory section loads: Greenberg's unsteady terms, quasi-steady thin-airfoil theory, steady strip theory.

All quantities are nondimensional (velocities by ΩR, time by 1/Ω, forces per unit length by
mΩ²R, moments per unit length by mΩ²R²); see ``docs/theory.md``, section "Aerodynamics".
The functions take arrays of any shape (including complex ones, for complex-step
derivatives, and :class:`hingeless.model.jets.Jet` fields) and never branch on their values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .jets import zeros_like
from .stacking import PER_POINT, SHARED, stacks

__all__ = ["AERO_MODELS", "SectionCoefficients", "section_loads"]

AERO_MODELS = ("greenberg", "quasi-steady", "steady")
"""Names of the aerodynamic models; ``"greenberg"`` is the seed's.

* ``"greenberg"``: Theodorsen's thin-airfoil loads with C(k) = 1 in a pulsating stream
  (Greenberg): circulatory lift at the three-quarter-chord downwash, apparent mass,
  free-stream-rate and pitch-rate terms, the quarter-chord pitching moment.
* ``"quasi-steady"``: the same theory with every rate of the section's velocities dropped
  (no apparent mass, no free-stream rate); keeps the three-quarter-chord downwash, the
  pitch-rate lift and the quarter-chord pitch damping.
* ``"steady"``: strip theory with no chordwise terms (the b → 0 limit of ``"quasi-steady"``):
  lift at the elastic-axis angle of attack and profile drag, no pitching moment; the
  aerodynamics of the classical rigid flap-lag equations.
"""


@dataclass(frozen=True)
class SectionCoefficients:
    """Constants of the section loads.

    In a lockstep stack (:mod:`hingeless.model.stacking`) the four numbers are per-point
    (P, 1) columns, or (P, G) with a section table; the two switches are shared.

    Attributes
    ----------
    lift_factor : float
        :math:`\\gamma/6 = \\rho a c R/(2m)`, the circulatory-load factor [-].
    drag_ratio : float
        :math:`c_{d0}/a` [-].
    semichord : float
        b = c/(2R) [-].
    potential_ratio : float
        :math:`2\\pi/a`, the non-circulatory (potential-flow) loads relative to the
        circulatory factor [-].
    chordwise : bool
        True when the loads keep the chordwise terms of thin-airfoil theory: the spin in the
        three-quarter-chord downwash, the pitch-rate lift and the pitching moment
        (``"greenberg"`` and ``"quasi-steady"``).
    apparent_mass : bool
        True when the loads also keep the rates of the section's velocities: apparent mass
        and the free-stream-rate term (``"greenberg"`` only).
    """

    # How each stacks across the points of a lockstep batch (hingeless.model.stacking).
    lift_factor: float = stacks(PER_POINT)
    drag_ratio: float = stacks(PER_POINT)
    semichord: float = stacks(PER_POINT)
    potential_ratio: float = stacks(PER_POINT)
    chordwise: bool = stacks(SHARED)
    apparent_mass: bool = stacks(SHARED)

    @classmethod
    def from_blade(cls, blade, aero: str) -> "SectionCoefficients":
        """Coefficients of a blade for the named aerodynamic model."""
        return cls(
            lift_factor=blade.lock_number / 6.0,
            drag_ratio=blade.drag_coefficient / blade.lift_slope,
            semichord=0.5 * blade.chord,
            potential_ratio=2.0 * np.pi / blade.lift_slope,
            chordwise=(aero in ("greenberg", "quasi-steady")),
            apparent_mass=(aero == "greenberg"),
        )


def section_loads(coef: SectionCoefficients, tangential, normal, tangential_rate, normal_rate,
                  pitch, pitch_rate, spin, spin_rate):
    r"""Aerodynamic forces and pitching moment per unit length on a blade section.

    Parameters
    ----------
    coef : SectionCoefficients
    tangential : array_like
        :math:`U_T`, air speed along the chord, toward the trailing edge [ΩR].
    normal : array_like
        :math:`U_P`, blade speed relative to the air along the section normal, up (inflow
        plus flap velocity) [ΩR].
    tangential_rate, normal_rate : array_like
        :math:`\dot U_T`, :math:`\dot U_P` [Ω²R].
    pitch : array_like
        :math:`\theta_1`, geometric pitch of the section, nose up [rad].
    pitch_rate : array_like
        :math:`\dot\theta_1`, rate of the geometric pitch [rad Ω].
    spin, spin_rate : array_like
        :math:`\omega_1`, angular velocity of the section about the span axis relative to
        still air (pitch rate plus the rotor's rotation about the span), and its rate
        [rad Ω, rad Ω²]. ``spin`` is used by the chordwise terms (``"greenberg"``,
        ``"quasi-steady"``), ``spin_rate`` and the velocity rates by Greenberg's only.

    Returns
    -------
    lag_force : array_like
        :math:`F_2`, force along the unpitched chord axis, toward the leading edge [mΩ²R].
    flap_force : array_like
        :math:`F_3`, force along the unpitched section normal, up [mΩ²R].
    moment : array_like
        :math:`M_\phi`, pitching moment about the elastic axis (quarter chord), nose up
        [mΩ²R²]; zero for the steady model.

    Notes
    -----
    Circulatory normal velocity at the three-quarter chord
    :math:`w_c = U_T\theta_1 - U_P + b\,\omega_1` (steady: without :math:`b\,\omega_1`), lift
    :math:`L_C = (\gamma/6)U_T w_c` normal to the relative wind, drag
    :math:`D = (\gamma/6)(c_{d0}/a)U_T^2` along it. The non-circulatory force, normal to the
    plate, is :math:`L_{NC} = (\gamma/6)(2\pi/a)(b/2)[\dot w_{qc} + (b/2)\dot\omega_1]` with
    :math:`\dot w_{qc} = \tfrac{d}{d\psi}(U_T\theta_1 - U_P)`, and the moment
    :math:`-(\gamma/6)(2\pi/a)(b^2/4)[\dot w_{qc} + U_T\omega_1 + \tfrac34 b\dot\omega_1]`
    (Greenberg, C(k) = 1). Quasi-steady drops the rates of the velocities:
    :math:`\dot w_{qc}\to U_T\dot\theta_1` and :math:`\dot\omega_1\to 0`. See docs/theory.md,
    "Aerodynamics".
    """
    g = coef.lift_factor
    b = coef.semichord
    downwash = tangential * pitch - normal
    circulation = downwash + b * spin if coef.chordwise else downwash
    flap_force = g * (tangential * circulation - coef.drag_ratio * tangential * normal)
    lag_force = -g * (normal * circulation + coef.drag_ratio * tangential * tangential)
    if not coef.chordwise:
        return lag_force, flap_force, zeros_like(flap_force)
    # Rate of the pivot's normal velocity d/dψ(U_T θ₁ − U_P), and the spin's rate; the
    # quasi-steady model keeps only the part at constant velocities, U_T θ̇₁.
    if coef.apparent_mass:
        downwash_rate = tangential_rate * pitch + tangential * pitch_rate - normal_rate
        spin_acceleration = 0.5 * b * spin_rate
    else:
        downwash_rate = tangential * pitch_rate
        spin_acceleration = 0.0
    potential = g * coef.potential_ratio
    noncirculatory = potential * 0.5 * b * (downwash_rate + spin_acceleration)
    # Normal to the plate: (−θ₁, 1) in the small-angle form used for the incidence, which
    # makes the added-mass matrix symmetric.
    flap_force = flap_force + noncirculatory
    lag_force = lag_force - pitch * noncirculatory
    moment = -potential * 0.25 * b * b * (
        downwash_rate + tangential * spin + 1.5 * spin_acceleration
    )
    return lag_force, flap_force, moment
