"""The blade's physics at the quadrature nodes: named section quantities in, section loads out.

Each function here is one part of the flap, lag and torsion equations of docs/theory.md,
written as a function of the section's deflections and their rates (:class:`Section`), the
blade's constants (:class:`hingeless.model.constants.BladeConstants`) and named spanwise
integrals, with no knowledge of batching: every argument is a plain array or a
:class:`hingeless.model.jets.Jet` of the layout (batch, G) (or broadcasting to it), a
constant of one blade a scalar or a node array (G,), of a lockstep stack a (P, 1) column or
a (P, G) block (:mod:`hingeless.model.stacking`); the same code gives the residual and,
on jets, its exact derivatives. :meth:`hingeless.model.equations.BladeEquations._rows` is
the assembly that calls them in turn.

Units (nondimensional, docs/theory.md "Nondimensionalization"): lengths [R], time [1/Ω],
loads per unit length [mΩ²R] (lag, flap) and [mΩ²R²] (moments), angles [rad].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .aerodynamics import section_loads
from .jets import integrals, sin_cos, times

__all__ = ["Section", "Kinematics", "Velocities", "Offset", "AirLoads", "named_integrals",
           "root_integrands", "kinematics", "inertial_loads", "structural_pitch",
           "centre_of_mass_offset", "section_velocities", "air_loads", "follower_load",
           "tension", "offset_axial_force", "slope_loads", "bending_moments", "elastic_moments",
           "rigid_root_moments", "torsion_loads", "RotaryInertia", "rotary_inertia",
           "root_shear"]


class Section(NamedTuple):
    """The deflections of the elastic axis at the nodes and their rates.

    v, w: lag and flap deflections [R]; a trailing 1 or 2 is the first or second derivative
    along the span (slope [-], curvature [1/R]); d and dd are the first and second
    derivatives in ψ. φ (``phi``) is the elastic twist [rad], ``phi1`` its slope, ``phid``,
    ``phidd`` its rates. A quantity that is zero (a static state, no torsion) is 0.0.
    """

    v: object
    v1: object
    v2: object
    w: object
    w1: object
    w2: object
    vd: object
    vd1: object
    vd2: object
    wd: object
    wd1: object
    wd2: object
    vdd: object
    vdd1: object
    wdd: object
    wdd1: object
    phi: object
    phi1: object
    phid: object
    phidd: object


class Kinematics(NamedTuple):
    """Foreshortening of the elastic axis, u = −½∫₀ˣ(v′² + w′²) [R], and its rate u̇ [ΩR]."""

    u: object
    ud: object


class Velocities(NamedTuple):
    """The air's velocities at a deformed section (docs/theory.md "Aerodynamics").

    tangential, normal : U_T, U_P [ΩR]; their rates [Ω²R] (0.0 but with Greenberg's
    apparent mass). pitch : θ₁, the geometric pitch [rad]; pitch_rate θ̇₁ [rad Ω]; spin ω₁,
    the section's angular velocity about the deformed span, and its rate [rad Ω, rad Ω²].
    """

    tangential: object
    normal: object
    tangential_rate: object
    normal_rate: object
    pitch: object
    pitch_rate: object
    spin: object
    spin_rate: object


class Offset(NamedTuple):
    """Loads of a centre of mass x_I ahead of the elastic axis (docs/theory.md §16.4).

    lag, flap : the distributed forces m x_I A₂ [mΩ²R]; slopes : the (lag, flap) loads on
    δv′, δw′ [mΩ²R²]; torque : the torsional moment (None without torsion) [mΩ²R²];
    tip_integrands : the integrands of its tension and its moment to the tip (under precone
    only, else empty).
    """

    lag: object
    flap: object
    slopes: list
    torque: object
    tip_integrands: dict


class AirLoads(NamedTuple):
    """The aerodynamic section loads of the deformed blade.

    lag, flap : F₂, F₃ [mΩ²R]; moment : M_φ about the elastic axis [mΩ²R²]; shaft : the load
    along the shaft (for the thrust, or None) [mΩ²R]; tip_integrands : the axial load and,
    with chordwise terms or an aerodynamic offset, the pitching moment, integrated to the tip.
    """

    lag: object
    flap: object
    moment: object
    shaft: object
    tip_integrands: dict


def named_integrals(integrands: dict, matrix) -> dict:
    """Spanwise integrals of named integrands, ``{name: integrand @ matrix}``, as one matrix
    product of plain arrays (:func:`hingeless.model.jets.integrals`), in the given order."""
    return dict(zip(integrands, integrals(list(integrands.values()), matrix)))


def root_integrands(s: Section, *, moving: bool, air: bool, spin_rate: bool) -> dict:
    """The integrands from the root: the foreshortening v′² + w′² and its rate v′v̇′ + w′ẇ′;
    with air, the kinematic pitch w″v′, the relative spin w″v̇′ − ẇ′v″ and (Greenberg's
    apparent mass only) its rate [1/R, Ω/R, Ω²/R]."""
    v, v1, v2, w, w1, w2, vd, vd1, vd2, wd, wd1, wd2, vdd, vdd1, wdd, wdd1, *_ = s
    out = {"foreshortening": v1 * v1 + w1 * w1}
    if moving:
        out["foreshortening_rate"] = v1 * vd1 + w1 * wd1
    if air:
        out["kinematic_pitch"] = w2 * v1
        if moving:
            out["relative_spin"] = w2 * vd1 - wd1 * v2
        if spin_rate:
            out["relative_spin_rate"] = wd2 * vd1 + w2 * vdd1 - wdd1 * v2 - wd1 * vd2
    return out


def kinematics(from_root: dict) -> Kinematics:
    """The foreshortening u = −½∫₀ˣ(v′² + w′²) and its rate, from the integrals from the
    root (:func:`root_integrands`)."""
    rate = from_root.get("foreshortening_rate")
    return Kinematics(-0.5 * from_root["foreshortening"], 0.0 if rate is None else -rate)


def inertial_loads(s: Section, k: Kinematics, cos_precone, sin_precone, x, mass, *,
                   moving: bool, hub=None):
    """Inertia, centrifugal and Coriolis forces per unit length m a of the elastic axis
    (docs/theory.md "Equations of motion", §16.1 with a mass distribution m(x)), and the
    hub's in-plane acceleration ``hub`` = (a_X, a_Y) in the rotating hub frame [Ω²R] (None:
    a hub at rest; §17): its lag and flap components a_Y, −s_p a_X (its axial one, c_p a_X,
    enters the tension, :func:`tension`).

    Returns
    -------
    lag, flap : the distributed forces [mΩ²R]
    tip_integrands : dict
        m w (the precone's share of the tension) and, moving, m v̇ (its Coriolis share),
        to be integrated to the tip.
    """
    c, s_ = cos_precone, sin_precone
    lag = s.vdd - s.v + (2.0 * c) * k.ud - (2.0 * s_) * s.wd
    flap = s.wdd + (2.0 * s_) * s.vd + (s_ * c) * (x + k.u) - (s_ * s_) * s.w
    if hub is not None:  # (batch, 1) columns, spread over the nodes
        spread = np.ones_like(x)
        lag = lag + hub[1] * spread
        flap = flap - (s_ * hub[0]) * spread
    tip = {"mass_flap": s.w if mass is None else mass * s.w}
    if moving:
        tip["mass_lag_rate"] = s.vd if mass is None else mass * s.vd
    if mass is not None:
        lag = mass * lag
        flap = mass * flap
    return lag, flap, tip


def structural_pitch(theta, phi, pretwist):
    """The section's pitch ϑ = θ + φ (+ θ_tw, the pretwist, docs/theory.md §16.6) [rad]."""
    pitch = theta + phi if phi is not None else theta
    return pitch if pretwist is None else pitch + pretwist


def centre_of_mass_offset(s: Section, offset, pitch_sin_cos, cos_precone, sin_precone, x, *,
                          moving: bool, accelerating: bool, torsion: bool,
                          precone: bool, hub=None) -> Offset:
    """The centre of mass x_I ahead of the elastic axis along the pitched chord e₂: the
    virtual work m x_I (A₂·δr + a·δe₂) to first order in the deflections (docs/theory.md
    §16.4); a is the elastic axis's acceleration, A₂ that of e₂.

    ``offset`` is m x_I [m R], ``pitch_sin_cos`` (sin ϑ, cos ϑ); ``precone``: the
    second-order orientation of e₂ under precone is kept (a nonzero precone); ``hub`` the
    hub's acceleration (a_X, a_Y) [Ω²R], part of a (as in :func:`inertial_loads`), or None.
    """
    c, s_ = cos_precone, sin_precone
    sp, cp = pitch_sin_cos
    a_x = (s_ * c) * s.w - (c * c) * x
    a_y = s.vdd - s.v
    a_z = s.wdd + (s_ * c) * x - (s_ * s_) * s.w
    chord_x = -(s.v1 * cp + s.w1 * sp)  # e₂·x̂ of the deflected section
    cross = s.v1 * sp - s.w1 * cp if torsion else None  # ∂(e₂·x̂)/∂ϑ
    along_y = -cp
    along_z = (c * s_) * chord_x - (s_ * s_) * sp
    if moving:
        a_x = a_x - (2.0 * c) * s.vd
        a_y = a_y - (2.0 * s_) * s.wd
        a_z = a_z + (2.0 * s_) * s.vd
        along_y = (along_y - (2.0 * c) * (s.vd1 * cp + s.wd1 * sp)
                   - (2.0 * s_) * (cp * s.phid))
        if torsion:  # the rate of e₂·x̂ through the twist rate
            along_y = along_y + (2.0 * c) * (cross * s.phid)
        along_z = along_z - (2.0 * s_) * (sp * s.phid)
    if hub is not None:
        a_x = a_x + c * hub[0]
        a_y = a_y + hub[1]
        a_z = a_z - s_ * hub[0]
    if accelerating and torsion:
        along_y = along_y - sp * s.phidd
        along_z = along_z + cp * s.phidd
    slopes = [-(offset * cp) * a_x, -(offset * sp) * a_x]
    torque = offset * (a_x * cross - a_y * sp + a_z * cp) if torsion else None
    tip = {}
    if precone:
        # The second-order orientation of e₂ under precone: g = s c m x_I x.
        precone_load = (s_ * c) * (offset * x)
        slopes[0] = slopes[0] - (precone_load * cp) * s.w1
        slopes[1] = slopes[1] - (precone_load * sp) * s.w1
        tip = {"offset_axial": offset * sp, "offset_moment": precone_load * cp}
    return Offset(offset * along_y, offset * along_z, slopes, torque, tip)


# The flapwise centre of mass and the tension centre (docs/theory.md §16.8).
__all__ += ["flapwise_centre_of_mass_offset", "combined_offset", "tension_centre_stretch",
            "tension_centre_kinematics", "tension_centre_loads"]


def flapwise_centre_of_mass_offset(s: Section, offset_flap, pitch_sin_cos, cos_precone,
                                   sin_precone, x, *, moving: bool, accelerating: bool,
                                   torsion: bool, precone: bool, hub=None) -> Offset:
    """The centre of mass z_I along the chord's normal e₃ (docs/theory.md §16.8).

    e₃ at the pitch ϑ is exactly e₂ at ϑ + π/2 (both turn with the kinematic pitch θ₁ about
    the tangent), so the virtual work m z_I (A₃·δr + a·δe₃) is that of
    :func:`centre_of_mass_offset` with (sin ϑ, cos ϑ) turned a quarter: (cos ϑ, −sin ϑ).
    ``offset_flap`` is m z_I [m R]; the other arguments as there.
    """
    sp, cp = pitch_sin_cos
    return centre_of_mass_offset(s, offset_flap, (cp, -sp), cos_precone, sin_precone, x,
                                 moving=moving, accelerating=accelerating, torsion=torsion,
                                 precone=precone, hub=hub)


def combined_offset(first: Offset | None, second: Offset | None) -> Offset | None:
    """The sum of two offsets' loads (the chordwise and the flapwise centre of mass); None
    stands for no offset."""
    if first is None or second is None:
        return second if first is None else first
    tip = dict(first.tip_integrands)
    for name, value in second.tip_integrands.items():
        tip[name] = tip[name] + value if name in tip else value
    torque = None if first.torque is None else first.torque + second.torque
    return Offset(first.lag + second.lag, first.flap + second.flap,
                  [a + b for a, b in zip(first.slopes, second.slopes)], torque, tip)


def _tension_curvatures(s: Section, pitch_sin_cos):
    """κ_c = k·e₃ = v″cos ϑ + w″sin ϑ and κ_n = −k·e₂ = w″cos ϑ − v″sin ϑ [1/R]: the
    curvatures that stretch a fibre ahead of and above the elastic axis."""
    sp, cp = pitch_sin_cos
    return cp * s.v2 + sp * s.w2, cp * s.w2 - sp * s.v2


def tension_centre_stretch(s: Section, chordwise, normal, pitch_sin_cos, *, moving: bool,
                           torsion: bool) -> dict:
    """The integrands from the root of the elastic axis's stretch when the tension centre
    (x_T ahead, z_T along e₃) is the fibre that does not stretch (docs/theory.md §16.8):
    ε_T = x_T κ_c + z_T κ_n and, moving, its rate [1/R, Ω/R].

    ``chordwise``, ``normal`` are x_T, z_T [R]; ``pitch_sin_cos`` (sin ϑ, cos ϑ).
    """
    chord_curvature, normal_curvature = _tension_curvatures(s, pitch_sin_cos)
    out = {"tension_stretch": chordwise * chord_curvature + normal * normal_curvature}
    if moving:
        sp, cp = pitch_sin_cos
        chord_rate = cp * s.vd2 + sp * s.wd2
        normal_rate = cp * s.wd2 - sp * s.vd2
        if torsion:  # the curvatures turn with the twist rate
            chord_rate = chord_rate + normal_curvature * s.phid
            normal_rate = normal_rate - chord_curvature * s.phid
        out["tension_stretch_rate"] = chordwise * chord_rate + normal * normal_rate
    return out


def tension_centre_kinematics(motion: Kinematics, from_root: dict) -> Kinematics:
    """The axial displacement u and its rate with the stretch of :func:`tension_centre_stretch`
    integrated from the root, ∫ε_T and ∫ε̇_T, added (docs/theory.md §16.8)."""
    rate = from_root.get("tension_stretch_rate")
    return Kinematics(motion.u + from_root["tension_stretch"],
                      motion.ud if rate is None else motion.ud + rate)


def tension_centre_loads(tension_, chordwise, normal, s: Section, pitch_sin_cos, *,
                         torsion: bool):
    """The tension T acting at the tension centre: −T δε_T (docs/theory.md §16.8).

    Returns the loads on δv″ and δw″, −T (x_T cos ϑ − z_T sin ϑ) and −T (x_T sin ϑ + z_T cos ϑ)
    [mΩ²R³], and on δφ, −T (x_T κ_n − z_T κ_c) (None without torsion) [mΩ²R²].
    """
    sp, cp = pitch_sin_cos
    lag = -tension_ * (chordwise * cp - normal * sp)
    flap = -tension_ * (chordwise * sp + normal * cp)
    torque = None
    if torsion:
        chord_curvature, normal_curvature = _tension_curvatures(s, pitch_sin_cos)
        torque = -tension_ * (chordwise * normal_curvature - normal * chord_curvature)
    return lag, flap, torque


def section_velocities(s: Section, k: Kinematics, from_root: dict, pitch, cos_precone,
                       sin_precone, x, inflow, *, apparent_mass: bool,
                       inflow_rate=None, hub_velocity=None) -> Velocities:
    """The air's velocities at the deformed section and its pitch and spin
    (docs/theory.md "Aerodynamics"); ``pitch`` is the structural pitch ϑ [rad],
    ``inflow`` λ [ΩR], ``inflow_rate`` λ̇ (a state's rate under dynamic inflow, in the
    velocities' rates only; None: 0) [ΩR Ω], ``from_root`` the integrals of
    :func:`root_integrands`; ``hub_velocity`` the hub's in-plane velocity (v_X, v_Y) in the
    rotating hub frame as two (batch, 1) columns, added to the section's velocity in U_T,
    U_P (not in their rates), or None (docs/theory.md §17.5) [ΩR]."""
    c, s_ = cos_precone, sin_precone
    v, v1, _, w, w1, _, vd, vd1, _, wd, wd1, _, vdd, _, wdd, _, _, _, phid, phidd = s
    pitch = pitch + from_root["kinematic_pitch"]
    spin_rel = phid + from_root["relative_spin"] if "relative_spin" in from_root else phid
    pitch_rate = spin_rel + wd1 * v1
    # Rotation of the blade frame about the deformed span axis, Ω·t.
    spin = spin_rel + s_ * (1.0 - 0.5 * (v1 * v1 + w1 * w1)) + c * w1
    lam_s = inflow * s_
    tangential = (c * (x + k.u) + vd - s_ * w + c * v * v1 - 0.5 * c * x * v1 * v1
                  - lam_s * v1)
    normal = inflow * c + wd + s_ * v + c * v * w1 - lam_s * w1
    if hub_velocity is not None:  # (c_p v_X, v_Y, −s_p v_X) on e₂′, e₃′ (§17.5)
        nodes = np.ones_like(x)  # spread over the nodes, as the jets' blocks need
        radial = c * hub_velocity[0]
        tangential = tangential + hub_velocity[1] * nodes - radial * v1
        normal = normal - hub_velocity[0] * (s_ * nodes) - radial * w1
    if not apparent_mass:
        return Velocities(tangential, normal, 0.0, 0.0, pitch, pitch_rate, spin, 0.0)
    # The rates of the velocities (Greenberg only).
    rate = from_root.get("relative_spin_rate")
    spin_rel_rate = phidd if rate is None else phidd + rate
    spin_rate = spin_rel_rate + c * wd1 - s_ * (v1 * vd1 + w1 * wd1)
    tangential_rate = (c * k.ud + vdd - s_ * wd + c * (vd * v1 + v * vd1)
                       - c * x * v1 * vd1 - lam_s * vd1)
    normal_rate = wdd + s_ * vd + c * (vd * w1 + v * wd1) - lam_s * wd1
    if inflow_rate is not None:  # the air's acceleration, λ̇Z (docs/theory.md §7.1)
        # c_p over the nodes, so that a jet's λ̇ block has the nodes' width.
        tangential_rate = tangential_rate - (inflow_rate * s_) * v1
        normal_rate = (normal_rate + inflow_rate * (c * np.ones_like(x))
                       - (inflow_rate * s_) * w1)
    return Velocities(tangential, normal, tangential_rate, normal_rate, pitch, pitch_rate,
                      spin, spin_rate)


def air_loads(coefficients, velocities: Velocities, aero_offset, s: Section, cos_precone,
              sin_precone, *, thrust: bool) -> AirLoads:
    """The strip-theory section loads (:func:`hingeless.model.aerodynamics.section_loads`)
    at the aerodynamic centre, x_A ahead of the elastic axis (``aero_offset``, or None)
    [R], which moves normally by x_A ω₁ (docs/theory.md §16.5); with ``thrust`` also the
    load along the shaft Z = s_p x̂ + c_p ẑ (§8.4)."""
    c, s_ = cos_precone, sin_precone
    vel = velocities
    normal, normal_rate = vel.normal, vel.normal_rate
    if aero_offset is not None:
        normal = normal + aero_offset * vel.spin
        if coefficients.apparent_mass:
            normal_rate = normal_rate + aero_offset * vel.spin_rate
    f_lag, f_flap, moment = section_loads(
        coefficients, vel.tangential, normal, vel.tangential_rate, normal_rate,
        vel.pitch, vel.pitch_rate, vel.spin, vel.spin_rate,
    )
    if aero_offset is not None:  # the normal force's moment about the elastic axis
        moment = moment + aero_offset * (f_flap - vel.pitch * f_lag)
    v1, w1 = s.v1, s.w1
    axial = -(f_lag * v1 + f_flap * w1)
    shaft = None
    if thrust:
        shaft = s_ * axial + c * (f_flap * (1.0 - 0.5 * w1 * w1) - f_lag * v1 * w1)
    tip = {"air_axial": axial}
    if coefficients.chordwise or aero_offset is not None:
        # The pitching moment also works through the rotation about the span that bending
        # makes, ∫₀ˣ(w″δv′ − v″δw′): its moment-to-tip acts on δv′, δw′.
        tip["air_moment"] = moment
    return AirLoads(f_lag, f_flap, moment, shaft, tip)


def follower_load(lag, flap, loads: AirLoads, s: Section):
    """The lag and flap forces ``lag``, ``flap`` less the air loads as a follower load on
    the section frame e₂′ = (−v′, 1 − v′²/2, −v′w′), e₃′ = (−w′, 0, 1 − w′²/2), working
    through δr = (δu, δv, δw) [mΩ²R]."""
    v1, w1 = s.v1, s.w1
    lag = lag - loads.lag * (1.0 - 0.5 * v1 * v1)
    flap = flap - loads.flap * (1.0 - 0.5 * w1 * w1) + loads.lag * v1 * w1
    return lag, flap


def tension(to_tip: dict, tension_base, cos_precone, sin_precone, hub=None, mass_to_tip=None):
    """The tension T = c²∫mξ − cs∫mw + 2c∫mv̇ + ∫(air axial load) (− cs∫m(x_I sin ϑ + z_I cos ϑ)
    with centre-of-mass offsets under precone) (− c a_X ∫m with the hub's acceleration ``hub`` =
    (a_X, a_Y) [Ω²R], ``mass_to_tip`` ∫m, docs/theory.md §17) [mΩ²R²], and the moment to
    the tip of the pitching moments (None if there are none) [mΩ²R³], from the integrals
    to the tip of :func:`inertial_loads`, :func:`air_loads`,
    :func:`centre_of_mass_offset` and :func:`rotary_inertia`; the centrifugal c²∫mξ is ``tension_base``. The same
    function with the integrals over the whole span gives the axial force at the root
    (:func:`root_shear`)."""
    c, s_ = cos_precone, sin_precone
    out = tension_base - (c * s_) * to_tip["mass_flap"]
    if hub is not None:
        out = out - (c * hub[0]) * mass_to_tip
    if "mass_lag_rate" in to_tip:
        out = out + (2.0 * c) * to_tip["mass_lag_rate"]
    if "air_axial" in to_tip:
        out = out + to_tip["air_axial"]
    moment_to_tip = to_tip.get("air_moment")
    if "offset_axial" in to_tip:
        out = out + offset_axial_force(to_tip, c, s_)
        offset_moment = to_tip["offset_moment"]
        moment_to_tip = -offset_moment if moment_to_tip is None else (
            moment_to_tip - offset_moment)
    if "propeller_moment" in to_tip:  # the rotary inertia's Π (rotary_inertia)
        propeller_moment = to_tip["propeller_moment"]
        moment_to_tip = -propeller_moment if moment_to_tip is None else (
            moment_to_tip - propeller_moment)
    return out, moment_to_tip


def offset_axial_force(to_tip: dict, cos_precone, sin_precone):
    """The centre-of-mass offsets' share of the axial force under precone,
    −c_ps_p∫ₓ¹m(x_I sin ϑ + z_I cos ϑ) [mΩ²R²], from the integrals to the tip of
    :func:`centre_of_mass_offset` (``"offset_axial"``): a part of :func:`tension`, and what
    the tension–torsion of :func:`torsion_loads` takes as ``offset_tension``; None without
    an offset (docs/theory.md §16.4, §16.8)."""
    axial = to_tip.get("offset_axial")
    return None if axial is None else (-(cos_precone * sin_precone)) * axial


def slope_loads(s: Section, tension_, moment_to_tip, offset_slopes):
    """The loads on δv′ and δw′: the tension's T v′, T w′, the moment to the tip's through
    the bending rotation (∓ M w″, ± M v″) and a centre-of-mass offset's [mΩ²R²]."""
    lag, flap = tension_ * s.v1, tension_ * s.w1
    if moment_to_tip is not None:
        lag = lag - moment_to_tip * s.w2
        flap = flap + moment_to_tip * s.v2
    if offset_slopes is not None:
        lag = lag + offset_slopes[0]
        flap = flap + offset_slopes[1]
    return lag, flap


def bending_moments(sin_cos_, flap_curvature, lag_curvature, coupling, inverse_flap,
                    inverse_lag):
    """Bending moments and the pitch derivative of the bending energy (docs/theory.md §5).

    The section compliance is (1 − R̄) times the hub-axes compliance plus R̄ times the
    compliance in axes rotated by the angle ϑ; the stiffness is its inverse. ``sin_cos_`` is
    (sin ϑ, cos ϑ), ``coupling`` the blend R̄ [-] (1: principal axes at ϑ),
    ``inverse_flap``, ``inverse_lag`` the compliances 1/EI [1/(mΩ²R⁴)].

    Returns
    -------
    moment_flap, moment_lag : ∂U/∂w″, ∂U/∂v″ [mΩ²R³]
    energy_rate : ∂U/∂ϑ [mΩ²R²]
    """
    inv_flap, inv_lag = inverse_flap, inverse_lag
    diff = inv_lag - inv_flap
    s, c = sin_cos_
    cc, ss = c * c, s * s  # each used three times (the same products as written out)
    s_ww = coupling * (cc * inv_flap + ss * inv_lag) + (1.0 - coupling) * inv_flap
    s_vv = coupling * (ss * inv_flap + cc * inv_lag) + (1.0 - coupling) * inv_lag
    s_wv = coupling * diff * s * c
    det = s_ww * s_vv - s_wv * s_wv
    moment_flap = (s_vv * flap_curvature - s_wv * lag_curvature) / det
    moment_lag = (s_ww * lag_curvature - s_wv * flap_curvature) / det
    sin2, cos2 = 2.0 * s * c, cc - ss
    energy_rate = -0.5 * coupling * diff * (
        sin2 * (moment_flap * moment_flap - moment_lag * moment_lag)
        + 2.0 * cos2 * moment_flap * moment_lag
    )
    return moment_flap, moment_lag, energy_rate


def elastic_moments(constants, s: Section, theta, pitch_sin_cos, *, torsion: bool):
    """The elastic blade's bending moments (flap, lag) [mΩ²R³] and ∂U/∂ϑ [mΩ²R²].

    ``"axes"`` coupling: principal bending axes at R̄θ + φ (the seed's approximate coupling
    parameter); ``"compliance"``: the series blend with R̄ at the section's pitch
    ``pitch_sin_cos`` (sin ϑ, cos ϑ). With a pretwist the bending model is in axes turned by
    it (its built-in principal axes): curvatures rotated by θ_tw, the pitch θ + φ relative
    to them, moments back.
    """
    k = constants
    flap_curvature, lag_curvature = s.w2, s.v2
    if k.twist is not None:
        st, ct = k.twist_rotation
        flap_curvature, lag_curvature = s.w2 * ct - s.v2 * st, s.v2 * ct + s.w2 * st
    if k.axes:
        axes_angle = k.coupling * theta + (s.phi if torsion else 0.0)
        moment_flap, moment_lag, energy_rate = bending_moments(
            sin_cos(axes_angle), flap_curvature, lag_curvature, 1.0, k.inverse_flap,
            k.inverse_lag)
    else:
        relative = (theta + s.phi if torsion else theta) if k.twist is not None else None
        moment_flap, moment_lag, energy_rate = bending_moments(
            pitch_sin_cos if relative is None else sin_cos(relative), flap_curvature,
            lag_curvature, k.coupling, k.inverse_flap, k.inverse_lag)
    if k.twist is not None:
        moment_flap, moment_lag = (moment_flap * ct + moment_lag * st,
                                   moment_lag * ct - moment_flap * st)
    return moment_flap, moment_lag, energy_rate


def rigid_root_moments(constants, theta, flap_angle, lag_angle):
    """The rigid blade's root-spring moments (flap, lag) [mΩ²R³] at the angles β, ζ [rad]:
    the series springs of the compliance blend at the pitch θ."""
    k = constants
    moment_flap, moment_lag, _ = bending_moments(sin_cos(theta), flap_angle, lag_angle,
                                                 k.coupling, k.inverse_flap, k.inverse_lag)
    return moment_flap, moment_lag


class RotaryInertia(NamedTuple):
    """Loads of the section's bending rotary inertia (docs/theory.md §6.1).

    lag, flap : the loads on δv′ and δw′ [mΩ²R²]; torque : on δφ (None without torsion)
    [mΩ²R²]; tip_integrands : the propeller moment's integrand, to be integrated to the tip
    (it works through the kinematic pitch θ₁, :func:`tension`).
    """

    lag: object
    flap: object
    torque: object
    tip_integrands: dict


def rotary_inertia(constants, s: Section, pitch_sin_cos, cos_precone, sin_precone, *,
                   moving: bool, accelerating: bool, torsion: bool) -> RotaryInertia:
    """The section's bending rotary inertia (docs/theory.md §6.1): its inertia, centrifugal,
    gyroscopic and precone loads on δv′, δw′ and δφ, and the propeller moment's share
    through the bending (its moment to the tip Π, :func:`tension`; the local part on δw′).

    With I₁ = m k_m1² about the chord and I₂ = m k_m2² about its normal at the structural
    pitch ϑ, the slopes' inertia tensor is I_ww = I₁cos²ϑ + I₂sin²ϑ,
    I_vv = I₁sin²ϑ + I₂cos²ϑ, I_vw = (I₂ − I₁) sinϑ cosϑ [R²]; the loads are
    lag = I_vv v̈′ + I_vw ẅ′ + s_p² I_vv v′ − cos2β_p I_vw w′ − 2c_p I_vw φ̇ − s_pc_p I_vw,
    flap = I_ww ẅ′ + I_vw v̈′ − cos2β_p (I_ww w′ + I_vw v′) − 2c_p I_ww φ̇ − s_pc_p I_ww
    + P v′ with P = c_p²I_vw the propeller moment, and the torque
    2c_p (I_ww ẇ′ + I_vw v̇′) − s_pc_p (2I_vw w′ + (I_vv − I_ww) v′).
    """
    ss, cs = pitch_sin_cos
    c, s_ = cos_precone, sin_precone
    flap_inertia = constants.rotary_flap * (cs * cs) + constants.rotary_lag * (ss * ss)
    lag_inertia = constants.rotary_flap * (ss * ss) + constants.rotary_lag * (cs * cs)
    product = (constants.rotary_lag - constants.rotary_flap) * (ss * cs)
    cos_2precone, sin_cos_precone = c * c - s_ * s_, s_ * c
    propeller = (c * c) * product
    lag = ((s_ * s_) * (lag_inertia * s.v1) - cos_2precone * (product * s.w1)
           - sin_cos_precone * product)
    flap = (propeller * s.v1 - cos_2precone * (flap_inertia * s.w1 + product * s.v1)
            - sin_cos_precone * flap_inertia)
    if accelerating:
        lag = lag + lag_inertia * s.vdd1 + product * s.wdd1
        flap = flap + flap_inertia * s.wdd1 + product * s.vdd1
    torque = None
    if torsion:
        torque = -sin_cos_precone * ((2.0 * product) * s.w1
                                     + (lag_inertia - flap_inertia) * s.v1)
        if moving:
            lag = lag - (2.0 * c) * (product * s.phid)
            flap = flap - (2.0 * c) * (flap_inertia * s.phid)
            torque = torque + (2.0 * c) * (flap_inertia * s.wd1 + product * s.vd1)
    return RotaryInertia(lag, flap, torque, {"propeller_moment": propeller})


def torsion_loads(constants, s: Section, pitch_sin_cos, energy_rate, air_moment,
                  offset_torque, *, accelerating: bool, offset_tension=None):
    """The torsion equation's loads: the torque on δφ (propeller moment, ∂U/∂ϑ, the air's
    pitching moment, the polar inertia, a centre-of-mass offset's) and the twisting moment
    on δφ′ (GJ φ′ plus the tension's untwisting of a pretwist, k_A² T θ_tw′) [mΩ²R²].
    ``offset_tension``: the c.g. offsets' share of the axial force under precone,
    −c_ps_p∫ₓ¹m(x_I sin ϑ + z_I cos ϑ) [mΩ²R²], whose tension–torsion k_A²(φ′ + θ_tw′) it
    adds (None: no offset or no precone; docs/theory.md §16.4, §16.8)."""
    k = constants
    ss, cs = pitch_sin_cos
    torque = k.propeller * ss * cs + energy_rate - air_moment
    if accelerating:
        torque = torque + k.polar_inertia * s.phidd
    if offset_torque is not None:
        torque = torque + offset_torque
    twist_moment = k.torsion_stiffness * s.phi1
    if k.twist_torque is not None:
        twist_moment = twist_moment + k.twist_torque
    if offset_tension is not None and k.offset_tension_radius is not None:
        twist_moment = twist_moment + (k.offset_tension_radius * s.phi1) * offset_tension
        if k.offset_tension_twist is not None:
            twist_moment = twist_moment + k.offset_tension_twist * offset_tension
    return torque, twist_moment


def root_shear(lag, flap, root_tension, cos_precone, sin_precone, span_integral):
    """The in-plane force the blade applies on the hub at its root, in the rotating hub
    frame (docs/theory.md §17): the span integral of the section's net load, the air's
    less the inertial, −∫(m a − f), resolved in the disk plane [mΩ²R²].

    ``lag``, ``flap`` are the residual's section loads on δv, δw (m a less the air's
    follower load, [mΩ²R]), ``root_tension`` the axial force at the root (:func:`tension`
    of the integrals over the span) [mΩ²R²], ``span_integral`` the span weights (G, 1).

    Returns
    -------
    radial, tangential : F_X = c_p T(root) + s_p ∫(flap load), F_Y = −∫(lag load), each
        (batch, 1) [mΩ²R²]
    """
    radial = cos_precone * root_tension + sin_precone * times(flap, span_integral)
    return radial, -times(lag, span_integral)

