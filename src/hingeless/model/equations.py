"""The nonlinear modal equations of the blade, written once as a residual.

:class:`BladeEquations` holds everything that is fixed for one blade and one set of options
(the Galerkin basis, the constant fields, the stiffnesses) and evaluates the single residual

.. math:: R(q, \\dot q, \\ddot q;\\ \\theta, \\lambda) = 0,

the Galerkin projection of the flap, lag and torsion equations of ``docs/theory.md``
(sections "Equations of motion" and "Aerodynamics"). The equilibrium (Newton), the
linearization (M, C, K) and the time integration all evaluate the same equations
(``BladeEquations._rows``, the assembly of the named physics functions of
:mod:`hingeless.model.physics` on the fields of :mod:`hingeless.model.fields`), written once:
on plain arrays it is :meth:`BladeEquations.residual` (Newton, time integration,
complex-step checks), on forward-mode jets (:mod:`hingeless.model.jets`) it is
:meth:`BladeEquations.linearization`, which gives R, K, ∂R/∂λ, ∂R/∂θ, C and M, exact to
rounding, for a batch of operating points in one pass. Its constants are one frozen
:class:`hingeless.model.constants.BladeConstants`, whose fields declare how they stack
across the points of a batch (:mod:`hingeless.model.stacking`).

Generalized coordinates are ordered ``q = (V_1..V_N, W_1..W_N, Φ_1..Φ_N)``: lag, flap,
torsion. For the rigid-blade model ``q = (ζ, β)``.
"""

from __future__ import annotations

import dataclasses
import operator
from typing import NamedTuple

import numpy as np

from .. import resources
from ..errors import ParameterError
from . import physics
from .constants import BladeConstants, blade_constants
from .fields import (basis_tables, jet_fields, jet_hub, plain_arguments, plain_fields,
                     plain_hub)
from .inflow import inflow_residual, uniform_inflow
from .jets import Jet, sin_cos, times
from .modes import ModeBasis, basis_nodes, elastic_basis, rigid_basis

__all__ = ["BladeEquations", "Linearization", "Thrust", "COMPLEX_STEP"]

COMPLEX_STEP = 1e-30
"""Imaginary step of the complex-step derivatives [-]."""

DIRECTIONS = ("lag", "flap", "torsion")


class Linearization(NamedTuple):
    """Exact first derivatives of the residual at P operating points (q̇ = q̈ = 0).

    Attributes
    ----------
    residual : ndarray, shape (P, n)
        R(q, 0, 0).
    stiffness, damping, mass : ndarray, shape (P, n, n)
        K = ∂R/∂q, C = ∂R/∂q̇, M = ∂R/∂q̈.
    inflow_column : ndarray, shape (P, n)
        ∂R/∂λ.
    theta_column : ndarray, shape (P, n), or None
        ∂R/∂θ (when asked for).
    inflow_rate_column : ndarray, shape (P, n), or None
        ∂R/∂λ̇, the inflow rate's share of Greenberg's apparent mass (with the thrust's
        derivatives, :meth:`BladeEquations.thrust_linearization`, and Greenberg's model;
        else None: zero).
    """

    residual: np.ndarray
    stiffness: np.ndarray
    inflow_column: np.ndarray
    theta_column: np.ndarray | None
    damping: np.ndarray
    mass: np.ndarray
    inflow_rate_column: np.ndarray | None = None


class Thrust(NamedTuple):
    """The blade-element thrust coefficient C_T = (σa/2)(6/γ)∫₀¹f_Z dx of the residual's own
    section loads (docs/theory.md §8.4) and its exact derivatives at P points (q̇ = q̈ = 0).

    Attributes
    ----------
    value : ndarray, shape (P,)
        C_T [-].
    coordinates, rates, accelerations : ndarray, shape (P, n)
        T_q, T_q̇, T_q̈.
    inflow : ndarray, shape (P,)
        T_λ = ∂C_T/∂λ.
    inflow_rate : ndarray, shape (P,), or None
        T_λ̇ = ∂C_T/∂λ̇ (Greenberg's apparent mass; None: zero, the other models).
    """

    value: np.ndarray
    coordinates: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    inflow: np.ndarray
    inflow_rate: np.ndarray | None = None


def _rate_column(inflow_rate):
    """The inflow's rate λ̇ in the residual's layout: None, a scalar or a (batch, 1) column."""
    if inflow_rate is None:
        return None
    inflow_rate = np.asarray(inflow_rate)
    return inflow_rate[:, None] if inflow_rate.ndim == 1 else inflow_rate


def _batched_product(array, matrices):
    """Row p of ``array`` (a plain array or a jet) times ``matrices[p]`` (P, n, m)."""
    if isinstance(array, Jet):
        value = None if array.value is None else _batched_product(array.value, matrices)
        return Jet(value, {key: a @ matrices for key, a in array.blocks.items()})
    return (np.atleast_2d(array)[:, None, :] @ matrices)[:, 0, :]


class BladeEquations:
    """Nonlinear Galerkin equations of one blade with one set of options.

    Parameters
    ----------
    blade : hingeless.model.parameters.Blade
        Nondimensional blade parameters.
    options : hingeless.model.parameters.Options
        Modelling options (``modes``, ``aero``, ``inflow``, ``torsion``, ``model``).
    rigid_frequencies : tuple of float, optional
        (flap, lag) rotating frequencies at θ = 0 of the rigid-blade model [per rev]; used
        only when ``options.model == "rigid"`` and the blade does not set them.
    nodes : int, optional
        Gauss–Legendre nodes of the elastic blade's span quadrature (default
        :func:`hingeless.model.modes.default_nodes`, 16 + 4N); with a section table they are
        shared among the panels between its stations (a composite rule,
        :func:`hingeless.model.modes.panel_nodes`, docs/theory.md §16.3) [-].

    Attributes
    ----------
    basis : ModeBasis
        The Galerkin basis.
    size : int
        Number of generalized coordinates n [-].
    directions : ndarray of str, shape (n,)
        ``"lag"``, ``"flap"`` or ``"torsion"`` for each coordinate.
    coordinate_names : list of str
        ``"V1"``, ..., ``"W1"``, ..., ``"PHI1"``, ... (``"zeta"``, ``"beta"`` for the rigid blade).
    constants : hingeless.model.constants.BladeConstants
        Every constant of the residual, each declaring how it stacks across operating
        points (:mod:`hingeless.model.stacking`); each also reads as an attribute of the
        equations (``equations.solidity`` is ``equations.constants.solidity``).
    """

    def __init__(self, blade, options, rigid_frequencies=None, nodes=None):
        if not isinstance(options.modes, int):
            raise ParameterError("modes = 'auto' is chosen by the analyses (resolve_case, "
                                 "hingeless.analyses.convergence.resolve_modes); the equations "
                                 "take a number of modes")
        self.rigid = options.model == "rigid"
        self._nodes = nodes
        sections = getattr(blade, "sections", None)
        cutout = float(getattr(blade, "root_cutout", 0.0))
        self.sectioned = sections is not None
        if self.rigid and (self.sectioned or cutout > 0.0):
            raise ParameterError("model='rigid' takes the uniform blade clamped at the axis: "
                                 "a section table or a root_cutout needs model='elastic'")
        if self.rigid:
            self.basis: ModeBasis = rigid_basis()
        elif cutout > 0.0 or nodes is not None or self.sectioned:
            if self.sectioned:  # the node tables of a large table: will they fit?
                count = basis_nodes(options.modes, nodes, cutout, sections.r)
                resources.check_memory(
                    resources.table_bytes(count, 3 * options.modes),
                    f"the mode tables of a {len(sections.r)}-station section table "
                    f"({count} quadrature nodes, N = {options.modes})",
                    "use fewer stations or fewer modes")
            # A section table's interior stations split the quadrature into panels.
            self.basis = elastic_basis(options.modes, torsion=(options.torsion == "elastic"),
                                       nodes=nodes, root=cutout,
                                       stations=sections.r if self.sectioned else None)
        else:
            self.basis = elastic_basis(options.modes, torsion=(options.torsion == "elastic"))
        basis = self.basis
        self.nb = basis.bending_count
        self.nt = basis.torsion_count
        self.size = basis.size
        self.directions = np.array(
            ["lag"] * self.nb + ["flap"] * self.nb + ["torsion"] * self.nt
        )
        if self.rigid:
            self.coordinate_names = ["zeta", "beta"]
        else:
            self.coordinate_names = (
                [f"V{j}" for j in range(1, self.nb + 1)]
                + [f"W{j}" for j in range(1, self.nb + 1)]
                + [f"PHI{j}" for j in range(1, self.nt + 1)]
            )

        # Stacked tables, so that each field block is one matrix product in the residual;
        # one read-only set per basis, shared by the blades of it (a sweep's points).
        self._tables = basis_tables(basis)
        # Every constant of the residual, each declaring how it stacks across the points of
        # a lockstep batch (hingeless.model.stacking).
        self.constants: BladeConstants = blade_constants(
            blade, options, basis, self._tables.to_tip, rigid=self.rigid,
            rigid_frequencies=rigid_frequencies)
        # Structural damping C_s (docs/theory.md §9.1), also stored transposed so that its
        # generalized force is q̇ @ C_sᵀ; None (no term at all) when every ratio is zero.
        if any(getattr(blade, f"damping_{d}", 0.0) > 0.0 for d in DIRECTIONS):
            self.constants = self._with_modal_damping(self.constants)

    @property
    def energy_metric(self) -> np.ndarray:
        """The structural mass of the kinetic-energy fractions: the full matrix ∫m ψ_i ψ_j
        with a section table, else its diagonal :attr:`structural_mass` (shape (n, n) or
        (n,))."""
        matrix = self.structural_mass_matrix
        return self.structural_mass if matrix is None else matrix

    # ------------------------------------------------------------------ set-up helpers
    def _with_modal_damping(self, constants: BladeConstants) -> BladeConstants:
        """The constants with C_s = M₀ Φ diag(2 ζ_k ω_k) Φᵀ M₀ of the in-vacuo modes about
        q = 0 at θ = 0.

        M₀, K₀ are the linearization of this blade without air (Lock number 0) and without
        damping at q = 0, θ = 0, λ = 0; Φ is mass-normalized (ΦᵀM₀Φ = I) and mode k gets
        the ratio ζ of the direction (lag, flap, torsion) with the largest share of its
        kinetic energy. Also sets the records ``modal_frequencies`` and
        ``modal_directions``.
        """
        import scipy.linalg

        blade = constants.blade
        bare = dataclasses.replace(blade, lock_number=0.0, damping_flap=0.0,
                                   damping_lag=0.0, damping_torsion=0.0)
        given = constants.rigid_frequencies if self.rigid else None
        eqs = BladeEquations(bare, constants.options, rigid_frequencies=given,
                             nodes=self._nodes)
        mass, _, stiffness = eqs.linearize(np.zeros(self.size), 0.0, 0.0)
        squared, shapes = scipy.linalg.eigh(0.5 * (stiffness + stiffness.T), mass)
        if not np.all(squared > 0.0):
            raise ParameterError(
                "structural damping needs a blade whose in-vacuo modes at θ = 0 are stable, "
                f"got a squared frequency {float(np.min(squared)):g}")
        frequencies = np.sqrt(squared)
        energy = shapes * (mass @ shapes)  # kinetic-energy shares, column k: mode k
        shares = np.stack([energy[self.directions == d].sum(axis=0) for d in DIRECTIONS])
        directions = [DIRECTIONS[k] for k in np.argmax(shares, axis=0)]
        ratios = np.array([getattr(blade, f"damping_{d}") for d in directions])
        left = mass @ shapes
        damping = (left * (2.0 * ratios * frequencies)) @ left.T
        return dataclasses.replace(
            constants, structural_damping=damping,
            damping_transposed=np.ascontiguousarray(damping.T),
            modal_frequencies=frequencies, modal_directions=np.array(directions))

    def _damped(self, fields, rows):
        """The row blocks plus the structural damping force C_s q̇ (unchanged without it)."""
        matrix, velocity = self.constants.damping_transposed, fields.get("velocity")
        if matrix is None or velocity is None:
            return rows
        out, start = [], 0
        for r in rows:
            width = (r.width if isinstance(r, Jet) else np.shape(r)[1])
            part = matrix[..., start:start + width]
            out.append(r + (times(velocity, part) if part.ndim == 2
                            else _batched_product(velocity, part)))
            start += width
        return out

    def residual(self, q, qd=None, qdd=None, *, theta, inflow, hub=None, inflow_rate=None,
                 hub_velocity=None):
        """Generalized-force residual of the nonlinear equations.

        Parameters
        ----------
        q : array_like, shape (n,) or (batch, n)
            Generalized coordinates; real or complex (complex-step derivatives) [-].
        qd, qdd : array_like, shape (n,) or (batch, n), or None
            First and second derivatives in ψ; None means zero (the static problem).
            The three arrays broadcast against each other along the batch axis.
        theta : float or array_like, shape (batch,)
            Collective pitch θ at the root, nose up [rad].
        inflow : float or array_like, shape (batch,)
            Uniform induced inflow λ, positive down [ΩR].
        hub : array_like, shape (2,) or (batch, 2), optional
            The hub's in-plane acceleration (a_X, a_Y) in the rotating hub frame (X radial
            at the blade, Y in the direction of rotation), real or complex; None: a hub at
            rest (docs/theory.md §17) [Ω²R].
        inflow_rate : float or array_like, shape (batch,), optional
            λ̇, the inflow's rate when it is a state (dynamic inflow): it enters the rates
            of the section's velocities, i.e. Greenberg's apparent mass (docs/theory.md
            §7.1, §8.4); None: 0 [ΩR Ω].
        hub_velocity : array_like, shape (2,) or (batch, 2), optional
            The hub's in-plane velocity (v_X, v_Y) in the rotating hub frame, seen by the
            air: added to the section's velocity in U_T, U_P (docs/theory.md §17.5); None:
            the air sees the blade's motion relative to the hub only (bit for bit the
            residual without it) [ΩR].

        Returns
        -------
        ndarray, shape (n,) or (batch, n)
            R(q, q̇, q̈): inertial and elastic generalized forces minus the aerodynamic ones
            (lag and flap rows in mΩ²R², torsion rows in mΩ²R³; see docs/theory.md).

        See Also
        --------
        linearization : the same residual on jets, with its exact first derivatives.
        """
        arrays, q, theta, inflow, single = plain_arguments(q, qd, qdd, theta, inflow, hub,
                                                           hub_velocity)
        rate = _rate_column(inflow_rate)
        fields = self._plain_fields(q, qd, qdd)
        rows = self._rows(fields, theta, inflow, moving=qd is not None,
                          accelerating=qdd is not None, hub=plain_hub(hub), inflow_rate=rate,
                          hub_velocity=plain_hub(hub_velocity))
        batch = np.broadcast_shapes(*(np.shape(r)[:1] for r in rows))[0]
        out = self._joined(rows, batch, np.result_type(*arrays, inflow, float,
                                                       *(() if rate is None else (rate,))))
        return out[0] if single else out

    def _joined(self, rows, batch, dtype):
        """The residual's rows (lag, flap, torsion blocks) side by side, (batch, n)."""
        out = np.empty((batch, self.size), dtype=dtype)
        start = 0
        for r in rows:
            width = np.shape(r)[1]
            out[:, start:start + width] = r
            start += width
        return out

    def _plain_fields(self, q, qd, qdd):
        """Fields at the quadrature nodes of plain coordinate arrays
        (:func:`hingeless.model.fields.plain_fields`)."""
        return plain_fields(self.basis, self._tables, q, qd, qdd, rigid=self.rigid,
                            damped=self.constants.damping_transposed is not None)

    def _jet_fields(self, q, qd, blocks):
        """Fields of coordinates q (and rates q̇, if given) as jets about q̈ = 0 (and q̇ = 0
        if not given), carrying the derivative blocks named in ``blocks``
        (:func:`hingeless.model.fields.jet_fields`)."""
        return jet_fields(self.basis, self._tables, q, qd, blocks, rigid=self.rigid,
                          damped=self.constants.damping_transposed is not None)

    # ------------------------------------------------------------------ the physics
    def _rows(self, fields, theta, inflow, *, moving, accelerating, thrust=False, hub=None,
              shear=False, inflow_rate=None, hub_velocity=None):
        """The projected equations, written once for plain arrays and for jets: the
        assembly of the physics of :mod:`hingeless.model.physics` with named integrals.

        ``moving``: the rates q̇ are not all zero; ``accelerating``: nor the q̈; ``hub``:
        the hub's acceleration (a_X, a_Y) as two (batch, 1) columns, or None. Returns the
        row blocks [lag, flap] (+ [torsion]), each (batch, rows); with ``thrust``, also
        ∫₀¹f_Z dx (batch, 1), the shaft-axis component of the same section loads (0.0 in
        vacuo): ``(rows, thrust_integral)``; with ``shear`` (not with ``thrust``), the root
        shear (F_X, F_Y) of the same loads (:func:`hingeless.model.physics.root_shear`):
        ``(rows, shear)``. ``inflow_rate``: λ̇ (a (batch, 1) column or a jet), in Greenberg's
        apparent mass only; None: 0. ``hub_velocity``: the hub's velocity (v_X, v_Y) as two
        (batch, 1) columns or jets, seen by the air only (§17.5), or None.
        """
        k, tables, x = self.constants, self._tables, self.basis.x
        c, s = k.cos_precone, k.sin_precone
        torsion, air = bool(self.nt), k.has_aero
        section = fields["section"]

        # Integrals from the root (one matrix product): the foreshortening and its rate;
        # with air the kinematic pitch, the relative spin and its rate (Greenberg's only).
        spin_rate = air and k.aero.apparent_mass and (moving or accelerating)
        from_root = physics.named_integrals(physics.root_integrands(
            section, moving=moving, air=air, spin_rate=spin_rate), tables.from_root)
        motion = physics.kinematics(from_root)
        tension_pitch = None
        if k.tension_offset is not None:  # the tension centre's stretch (§16.8)
            tension_pitch = sin_cos(physics.structural_pitch(
                theta, section.phi if torsion else None, k.twist))
            motion = physics.tension_centre_kinematics(motion, physics.named_integrals(
                physics.tension_centre_stretch(
                    section, k.tension_offset, k.tension_offset_flap, tension_pitch,
                    moving=moving, torsion=torsion), tables.from_root))
        # Section loads per unit length, and the integrands of the tension (to the tip).
        lag, flap, to_tip = physics.inertial_loads(section, motion, c, s, x, k.mass,
                                                   moving=moving, hub=hub)
        pitch = physics.structural_pitch(theta, section.phi if torsion else None, k.twist)
        pitch_sin_cos = None if self.rigid else sin_cos(pitch)
        offset = None
        if k.offset is not None:
            offset = physics.centre_of_mass_offset(
                section, k.offset, pitch_sin_cos, c, s, x, moving=moving,
                accelerating=accelerating, torsion=torsion, precone=bool(np.any(s != 0.0)),
                hub=hub)
            lag, flap = lag + offset.lag, flap + offset.flap
        if k.offset_flap is not None:  # the centre of mass along e₃ (§16.8)
            normal_offset = physics.flapwise_centre_of_mass_offset(
                section, k.offset_flap, pitch_sin_cos, c, s, x, moving=moving,
                accelerating=accelerating, torsion=torsion, precone=bool(np.any(s != 0.0)),
                hub=hub)
            lag, flap = lag + normal_offset.lag, flap + normal_offset.flap
            offset = physics.combined_offset(offset, normal_offset)
        air_moment = thrust_integral = 0.0
        if air:
            velocities = physics.section_velocities(
                section, motion, from_root, pitch, c, s, x, inflow,
                apparent_mass=k.aero.apparent_mass,
                inflow_rate=inflow_rate if k.aero.apparent_mass else None,
                hub_velocity=hub_velocity)
            loads = physics.air_loads(k.aero, velocities, k.aero_offset, section, c, s,
                                      thrust=thrust)
            lag, flap = physics.follower_load(lag, flap, loads, section)
            to_tip.update(loads.tip_integrands)
            air_moment = loads.moment
            if thrust:
                thrust_integral = times(loads.shaft, tables.span_integral)
        if offset is not None:
            to_tip.update(offset.tip_integrands)
        rotary = None if k.rotary_flap is None else physics.rotary_inertia(
            k, section, pitch_sin_cos, c, s, moving=moving, accelerating=accelerating,
            torsion=torsion)  # docs/theory.md §6.1
        if rotary is not None:
            to_tip.update(rotary.tip_integrands)
        tip_integrals = physics.named_integrals(to_tip, tables.to_tip)
        tension, moment_to_tip = physics.tension(tip_integrals, k.tension_base, c, s, hub,
                                                 k.mass_to_tip)
        if shear:  # the same loads over the whole span (docs/theory.md §17)
            root_tension = physics.tension(
                physics.named_integrals(to_tip, tables.span_integral), k.root_tension_base,
                c, s, hub, k.root_mass)[0]
            root_shear = physics.root_shear(lag, flap, root_tension, c, s,
                                            tables.span_integral)
        lag_slope, flap_slope = physics.slope_loads(
            section, tension, moment_to_tip, None if offset is None else offset.slopes)
        if rotary is not None:
            lag_slope, flap_slope = lag_slope + rotary.lag, flap_slope + rotary.flap

        if self.rigid:
            lag_angle, flap_angle = fields["coordinates"]
            moment_flap, moment_lag = physics.rigid_root_moments(k, theta, flap_angle,
                                                                 lag_angle)
            rows = [self._project(lag, lag_slope) + moment_lag,
                    self._project(flap, flap_slope) + moment_flap]
        else:
            moment_flap, moment_lag, energy_rate = physics.elastic_moments(
                k, section, theta, pitch_sin_cos, torsion=torsion)
            tension_centre = None
            if tension_pitch is not None:  # the tension acting at the tension centre
                tension_centre = physics.tension_centre_loads(
                    tension, k.tension_offset, k.tension_offset_flap, section,
                    tension_pitch, torsion=torsion)
                moment_lag = moment_lag + tension_centre[0]
                moment_flap = moment_flap + tension_centre[1]
            rows = [self._project(lag, lag_slope, moment_lag),
                    self._project(flap, flap_slope, moment_flap)]
            if torsion:
                # The c.g. offsets' share of the axial force in the tension–torsion (§16.8).
                offset_tension = (-(c * s)) * tip_integrals["offset_axial"] \
                    if "offset_axial" in tip_integrals else None
                torque, twist_moment = physics.torsion_loads(
                    k, section, pitch_sin_cos, energy_rate, air_moment,
                    None if offset is None else offset.torque, accelerating=accelerating,
                    offset_tension=offset_tension)
                if rotary is not None:
                    torque = torque + rotary.torque
                if tension_centre is not None:
                    torque = torque + tension_centre[2]
                ng, projection = x.size, tables.twist_projection
                rows.append(times(torque, projection[:ng])
                            + times(twist_moment, projection[ng:]))
        rows = self._damped(fields, rows)
        if shear:
            return rows, root_shear
        return (rows, thrust_integral) if thrust else rows

    def _project(self, *parts):
        """Σ_k parts[k] @ (projection block k: the weighted shapes, slopes, curvatures);
        parts of one row broadcast over the batch."""
        ng, projection = self.basis.x.size, self._tables.projection
        total = 0.0
        for k, part in enumerate(parts):
            total = total + times(part, projection[k * ng:(k + 1) * ng])
        return total

    def inflow_residual(self, q, theta, inflow):
        """Momentum-theory inflow balance at pitch θ + φ(0.75) (see :mod:`hingeless.model.inflow`)."""
        q = np.asarray(q)
        pitch_75 = theta + (q[..., 2 * self.nb:] @ self.basis.twist_75 if self.nt else 0.0)
        # Per-point vectors (P,) in a lockstep stack (hingeless.analyses.lockstep).
        if np.any(self.twist_equivalent != 0.0):
            pitch_75 = pitch_75 + self.twist_equivalent
        if np.any(self.inflow_factor != 0.5):
            return inflow_residual(inflow, pitch_75, self.solidity, self.lift_slope,
                                   self.thrust_factor, inflow_factor=self.inflow_factor)
        return inflow_residual(inflow, pitch_75, self.solidity, self.lift_slope,
                               self.thrust_factor)

    def initial_inflow(self, theta: float) -> float:
        """Closed-form inflow of the undeformed blade at pitch θ [ΩR] (0 in vacuo)."""
        if not self.has_aero:
            return 0.0
        if self.inflow_factor != 0.5:
            return float(uniform_inflow(theta + self.twist_equivalent, self.blade.solidity,
                                        self.blade.lift_slope, self.thrust_factor,
                                        inflow_factor=self.inflow_factor))
        return float(
            uniform_inflow(theta, self.blade.solidity, self.blade.lift_slope, self.thrust_factor)
        )

    # ------------------------------------------------------------------ derivatives
    def _inflow_row(self, q, theta, inflow):
        """Last equation of the static problem: the inflow balance, or λ = 0 in vacuo."""
        return self.inflow_residual(q, theta, inflow) if self.has_aero else inflow

    def _inflow_row_derivatives(self, inflow):
        """Exact derivatives of the inflow row: (∂/∂(q, λ) per point (P, n + 1), ∂/∂θ).

        The row is 2λ|λ| − (σa/2)(k(θ + φ(0.75)) − λ/2), or λ itself in vacuo.
        """
        n, nb = self.size, self.nb
        inflow = np.atleast_1d(np.asarray(inflow, dtype=float))
        rows = np.zeros((inflow.size, n + 1))
        if not self.has_aero:
            rows[:, n] = 1.0
            return rows, 0.0
        sa = np.asarray(self.solidity * self.lift_slope)  # per point in a stack
        k = np.asarray(self.thrust_factor)
        if self.nt:
            rows[:, 2 * nb:n] = -0.5 * (sa * k)[..., None] * self.basis.twist_75
        rows[:, n] = 4.0 * np.abs(inflow) + (0.5 * self.inflow_factor) * sa
        return rows, -0.5 * sa * k

    def static_residual(self, q, theta, inflow):
        """Residual of the static problem in z = (q, λ): (R(q, 0, 0), inflow balance)."""
        rows = self.residual(q, theta=theta, inflow=inflow)
        return np.append(rows, self._inflow_row(q, theta, inflow))

    @property
    def thrust_scale(self):
        """(σa/2)(6/γ): C_T per ∫₀¹f_Z dx (loads in mΩ²R) [-]; 0 in vacuo."""
        if not self.has_aero:
            return 0.0
        lift = self.aero.lift_factor if self.lift_reference is None else self.lift_reference
        if np.ndim(lift) == 2:  # a lockstep stack's (P, 1) column (hingeless.analyses.lockstep)
            lift = lift[:, 0]
        return 3.0 * self.solidity * self.lift_slope / (6.0 * lift)

    def thrust_coefficient(self, q, qd=None, qdd=None, *, theta, inflow):
        """Strip-theory thrust coefficient C_T = (σa/2)(6/γ)∫₀¹f_Z dx of the residual's
        section loads (docs/theory.md §8.4), on plain arrays; arguments as :meth:`residual`.

        Returns
        -------
        float or ndarray, shape (batch,)
        """
        arrays, q, theta, inflow, single = plain_arguments(q, qd, qdd, theta, inflow)
        if not self.has_aero:
            return 0.0 if single else np.zeros(q.shape[0])
        fields = self._plain_fields(q, qd, qdd)
        _, integral = self._rows(fields, theta, inflow, moving=qd is not None,
                                 accelerating=qdd is not None, thrust=True)
        value = self.thrust_scale * np.asarray(integral)[:, 0]
        return value[0] if single else value

    def residual_and_thrust(self, q, qd=None, qdd=None, *, theta, inflow, inflow_rate=None):
        """:meth:`residual` and :meth:`thrust_coefficient` of one pass (plain arrays, real or
        complex; arguments as :meth:`residual`), for the time response with the inflow as a
        state (docs/theory.md §8.4).

        Returns
        -------
        residual : ndarray, shape (n,) or (batch, n)
        thrust : float or ndarray, shape (batch,)
            C_T = (σa/2)(6/γ)∫₀¹f_Z dx [-]; 0 in vacuo.
        """
        arrays, q, theta, inflow, single = plain_arguments(q, qd, qdd, theta, inflow)
        rate = _rate_column(inflow_rate)
        fields = self._plain_fields(q, qd, qdd)
        rows, integral = self._rows(fields, theta, inflow, moving=qd is not None,
                                    accelerating=qdd is not None, thrust=True,
                                    inflow_rate=rate)
        batch = np.broadcast_shapes(*(np.shape(r)[:1] for r in rows), np.shape(inflow)[:1],
                                    q.shape[:1])[0]
        out = self._joined(rows, batch, np.result_type(*arrays, inflow, float,
                                                       *(() if rate is None else (rate,))))
        thrust = self.thrust_scale * np.broadcast_to(
            np.reshape(np.asarray(integral), (-1, 1))[:, 0], (batch,))
        return (out[0], thrust[0]) if single else (out, thrust)

    def mass_force_and_thrust(self, q, qd=None, *, theta, inflow, with_inflow_rate=False):
        """:meth:`mass_and_force` and the thrust with its q̈ derivative, from one jet pass.

        With ``with_inflow_rate`` also the derivatives in the inflow's rate λ̇ (R and C_T
        are linear in q̈ and λ̇ jointly, with no product of the two: Greenberg's apparent
        mass, docs/theory.md §8.4).

        Returns
        -------
        mass : ndarray, shape (n, n)
            M(q, q̇) = ∂R/∂q̈.
        force : ndarray, shape (n,)
            R(q, q̇, 0).
        thrust : float
            C_T(q, q̇, 0) [-].
        thrust_acceleration : ndarray, shape (n,)
            ∂C_T/∂q̈ (C_T is linear in q̈: Greenberg's apparent mass) [-].
        rate_column : ndarray, shape (n,)
            ∂R/∂λ̇, only with ``with_inflow_rate``.
        thrust_rate : float
            ∂C_T/∂λ̇ [-], only with ``with_inflow_rate``.
        """
        acceleration = ("av", "aw", "af") if self.nt else ("av", "aw")
        keys = acceleration + (("lamd",) if with_inflow_rate else ())
        q = np.asarray(q, dtype=float)
        rows, integral = self.jet_rows(
            q[None], theta, inflow, None if qd is None else np.asarray(qd, dtype=float)[None],
            blocks=set(keys), thrust=True)
        force = np.concatenate([np.broadcast_to(r.value, (1, r.width))[0] for r in rows])
        value, (t_a,) = self._thrust_derivatives(integral, (keys,), 1)
        matrix = self._jet_matrix(rows, keys, 1)[0]
        n = self.size
        out = (matrix[:, :n], force, float(value[0]), t_a[0, :n])
        return out + (matrix[:, n], float(t_a[0, n])) if with_inflow_rate else out

    def jet_rows(self, q, theta, inflow, qd=None, *, blocks, thrust=False, hub=None,
                 shear=False, hub_velocity=None):
        """The residual on jets: its row blocks with the derivative blocks ``blocks``.

        Parameters
        ----------
        q : array_like, shape (P, n)
            Coordinates of P operating points [-].
        theta, inflow : array_like, shape (P,)
            Pitch [rad] and inflow [ΩR] of each point.
        qd : array_like, shape (P, n), optional
            Rates; default q̇ = 0 (the rate fields are then exact zeros). q̈ = 0.
        blocks : collection of str
            Derivative blocks to carry (see :mod:`hingeless.model.jets`): ``"qv"``, ``"qw"``,
            ``"qf"``, ``"lam"``, ``"th"``, ``"dv"``, ``"dw"``, ``"df"``, ``"av"``, ``"aw"``,
            ``"af"``, ``"lamd"`` (the inflow's rate λ̇, about λ̇ = 0), and ``"hx"``, ``"hy"``
            (the hub's acceleration a_X, a_Y), ``"vx"``, ``"vy"`` (the hub's velocity v_X,
            v_Y seen by the air).
        hub : array_like, shape (2,) or (P, 2), optional
            The hub's acceleration (a_X, a_Y) [Ω²R]; None: at rest (zero, with its blocks).
        hub_velocity : array_like, shape (2,) or (P, 2), optional
            The hub's velocity (v_X, v_Y) in the air loads [ΩR]; None: left out (zero, with
            its blocks, if ``"vx"``/``"vy"`` are asked for).
        shear : bool
            Also return the root shear's jets (F_X, F_Y) (:meth:`_rows`).

        Returns
        -------
        list of hingeless.model.jets.Jet
            The lag, flap (and torsion) rows, values (P, rows), blocks (P or 1, D, rows).

        Raises
        ------
        hingeless.errors.ResourceError
            Before the pass, when its estimated peak (:meth:`jet_bytes`) exceeds 80 % of the
            available memory (a large section table, many points at once).
        """
        q = np.atleast_2d(np.asarray(q, dtype=float))
        P = q.shape[0]
        self._check_memory(P, blocks)
        theta = np.broadcast_to(np.asarray(theta, dtype=float), (P,))[:, None]
        inflow = np.broadcast_to(np.asarray(inflow, dtype=float), (P,))[:, None]
        one = np.ones((1, 1, 1))
        theta = Jet(theta, {"th": one} if "th" in blocks else {})
        inflow = Jet(inflow, {"lam": one} if "lam" in blocks else {})
        inflow_rate = (Jet(np.zeros((P, 1)), {"lamd": one}) if "lamd" in blocks else None)
        hub = jet_hub(hub, blocks, P)
        hub_velocity = jet_hub(hub_velocity, blocks, P, ("vx", "vy"))
        if qd is not None:
            qd = np.atleast_2d(np.asarray(qd, dtype=float))
        fields = self._jet_fields(q, qd, blocks)
        rate_blocks = any(key in blocks for key in ("dv", "dw", "df"))
        acceleration_blocks = any(key in blocks for key in ("av", "aw", "af"))
        return self._rows(fields, theta, inflow, moving=qd is not None or rate_blocks,
                          accelerating=acceleration_blocks, thrust=thrust, hub=hub,
                          shear=shear, inflow_rate=inflow_rate, hub_velocity=hub_velocity)

    def jet_bytes(self, points: int = 1, blocks=None) -> int:
        """Estimated peak memory of one jet pass of ``points`` operating points carrying
        ``blocks`` (default: a linearization with ∂/∂θ, D = 3n + 2 directions)
        (:func:`hingeless.resources.jet_bytes`) [bytes]."""
        if blocks is None:
            directions = 3 * self.size + 2
        else:
            directions = sum(self.block_widths[key] for key in blocks)
        return resources.jet_bytes(points, self.basis.x.size, directions)

    @property
    def block_widths(self) -> dict:
        """The number of directions D of each derivative block (:mod:`hingeless.model.jets`):
        N for the lag and flap coordinates, rates, accelerations, N_t for the torsion's, 1
        for λ, λ̇, θ, the hub's a_X, a_Y and its v_X, v_Y."""
        widths = dict.fromkeys(("qv", "qw", "dv", "dw", "av", "aw"), self.nb)
        widths.update(dict.fromkeys(("qf", "df", "af"), self.nt))
        return {**widths, **dict.fromkeys(("lam", "lamd", "th", "hx", "hy", "vx", "vy"), 1)}

    def _check_memory(self, points, blocks):
        """Stop a jet pass that would not fit in memory, before it starts
        (:func:`hingeless.resources.check_memory`)."""
        needed = self.jet_bytes(points, blocks)
        if needed <= resources.CHECKED_ABOVE:
            return
        sections = getattr(self.blade, "sections", None)
        table = "" if sections is None else f", a {len(sections.r)}-station section table"
        at_once = "1 operating point" if points == 1 else f"{points} operating points at once"
        resources.check_memory(
            needed, f"the residual's derivatives at {at_once} on {self.basis.x.size} "
            f"quadrature nodes (N = {self.nb}{table})",
            "use fewer points at a time (a sweep's --chunk-size), fewer stations or fewer "
            "modes")

    def _jet_matrix(self, rows, keys, batch):
        """Assemble ∂R/∂(blocks ``keys``) as (batch, n, D_total) from jet rows."""
        widths = self.block_widths
        total = sum(widths[k] for k in keys)
        out = np.zeros((batch, self.size, total))
        start = 0
        for r in rows:
            width = r.width
            column = 0
            for key in keys:
                a = r.blocks.get(key)
                if a is not None:
                    out[:, start:start + width, column:column + widths[key]] = \
                        a.transpose(0, 2, 1)
                column += widths[key]
            start += width
        return out

    def _thrust_derivatives(self, integral, keys, P):
        """C_T and its derivatives in the blocks ``keys`` (each (P, width)) from the jet
        ∫f_Z (or 0.0 in vacuo)."""
        widths = self.block_widths
        scale = self.thrust_scale
        scale_row = np.reshape(scale, (-1, 1)) if np.ndim(scale) else scale
        out = []
        for group in keys:
            parts = []
            for key in group:
                block = integral.blocks.get(key) if isinstance(integral, Jet) else None
                if block is None:
                    parts.append(np.zeros((P, widths[key])))
                else:
                    parts.append(np.broadcast_to(scale_row * block[..., 0], (P, widths[key])))
            out.append(np.concatenate(parts, axis=1))
        value = getattr(integral, "value", None)
        value = np.zeros(P) if value is None or not isinstance(integral, Jet) else \
            np.broadcast_to((scale_row * np.asarray(value))[:, 0], (P,))
        return value, out

    def linearization(self, q, theta, inflow, *, with_theta: bool = False,
                      hub=None) -> Linearization:
        """Exact linearization of P operating points in one jet pass.

        Parameters
        ----------
        q : array_like, shape (P, n) or (n,)
            Coordinates [-].
        theta, inflow : float or array_like, shape (P,)
            Pitch [rad] and inflow [ΩR], held fixed in the perturbation.
        with_theta : bool
            Also carry ∂R/∂θ (for the continuation tangent).
        hub : array_like, shape (2,) or (P, 2), optional
            The hub's acceleration (a_X, a_Y) about which to linearize [Ω²R]; None: at rest
            (its input matrix ∂R/∂a: :func:`hingeless.model.hub.hub_linearization`).

        Returns
        -------
        Linearization
            R(q, 0, 0), K, ∂R/∂λ, ∂R/∂θ (None unless ``with_theta``), C and M, each with a
            leading batch axis of P.

        See Also
        --------
        thrust_linearization : the same pass, with the thrust coefficient's derivatives.
        """
        return self._linearization(q, theta, inflow, with_theta, False, hub)[0]

    def thrust_linearization(self, q, theta, inflow, *, with_theta: bool = False):
        """:meth:`linearization` and, from the same jet pass, the strip-theory thrust
        coefficient of the same section loads with its exact derivatives (for the inflow
        perturbation, docs/theory.md §8.4).

        Returns
        -------
        (Linearization, Thrust)
        """
        return self._linearization(q, theta, inflow, with_theta, True)[:2]

    def _linearization(self, q, theta, inflow, with_theta, with_thrust, hub=None,
                       with_hub=False, with_hub_velocity=False):
        """(Linearization, Thrust or None, ∂R/∂(a_X, a_Y) (P, n, 2) or None) of one jet
        pass; with ``with_hub_velocity`` also ∂R/∂(v_X, v_Y) (P, n, 2), the hub's velocity
        seen by the air (§17.5), as a fourth item."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        P = q.shape[0]
        coordinate = ("qv", "qw", "qf") if self.nt else ("qv", "qw")
        rate = ("dv", "dw", "df") if self.nt else ("dv", "dw")
        acceleration = ("av", "aw", "af") if self.nt else ("av", "aw")
        blocks = set(coordinate + rate + acceleration + ("lam",) + (("th",) if with_theta
                                                                    else ()))
        if with_hub:
            blocks |= {"hx", "hy"}
        if with_hub_velocity:
            blocks |= {"vx", "vy"}
        # The inflow's rate enters Greenberg's apparent mass only (docs/theory.md §8.4).
        with_rate = with_thrust and self.has_aero and bool(self.aero.apparent_mass)
        if with_rate:
            blocks.add("lamd")
        rows = self.jet_rows(q, theta, inflow, blocks=blocks, thrust=with_thrust, hub=hub)
        thrust = None
        if with_thrust:
            rows, integral = rows
            value, (t_q, t_qd, t_qdd, t_lam, t_rate) = self._thrust_derivatives(
                integral, (coordinate, rate, acceleration, ("lam",), ("lamd",)), P)
            thrust = Thrust(value, t_q, t_qd, t_qdd, t_lam[:, 0],
                            t_rate[:, 0] if with_rate else None)
        residual = np.concatenate([np.broadcast_to(r.value, (P, r.width)) for r in rows],
                                  axis=1)
        columns = self._jet_matrix(rows, ("lam", "th") if with_theta else ("lam",), P)
        out = Linearization(
            residual=residual,
            stiffness=self._jet_matrix(rows, coordinate, P),
            inflow_column=columns[:, :, 0],
            theta_column=columns[:, :, 1] if with_theta else None,
            damping=self._jet_matrix(rows, rate, P),
            mass=self._jet_matrix(rows, acceleration, P),
            inflow_rate_column=(self._jet_matrix(rows, ("lamd",), P)[:, :, 0] if with_rate
                                else None),
        ), thrust, self._jet_matrix(rows, ("hx", "hy"), P) if with_hub else None
        if with_hub_velocity:
            return out + (self._jet_matrix(rows, ("vx", "vy"), P),)
        return out

    def static_jacobian(self, q, theta, inflow):
        """Residual and Jacobian of the static problem in the unknowns z = (q, λ).

        Returns
        -------
        residual : ndarray, shape (n + 1,)
            (R(q, 0, 0), inflow balance); the inflow row is λ itself in vacuo.
        jacobian : ndarray, shape (n + 1, n + 1)
            Exact derivatives (one jet pass, :meth:`jet_rows`).
        """
        n = self.size
        q = np.asarray(q, dtype=float)
        coordinate = ("qv", "qw", "qf") if self.nt else ("qv", "qw")
        rows = self.jet_rows(q[None], theta, inflow, blocks=set(coordinate + ("lam",)))
        jac = np.empty((n + 1, n + 1))
        jac[:n] = self._jet_matrix(rows, coordinate + ("lam",), 1)[0]
        jac[n] = self._inflow_row_derivatives(inflow)[0][0]
        residual = np.concatenate([r.value[0] for r in rows])
        return np.append(residual, self._inflow_row(q, theta, inflow)), jac

    def linearize(self, q, theta, inflow, *, with_inflow: bool = False):
        """Mass, damping and stiffness matrices about a state, at fixed inflow.

        Parameters
        ----------
        q : array_like, shape (n,)
            Equilibrium generalized coordinates [-].
        theta : float
            Collective pitch [rad].
        inflow : float
            Inflow λ, held fixed in the perturbation (no dynamic inflow) [ΩR].
        with_inflow : bool
            Also return ∂R/∂λ, from the same pass.

        Returns
        -------
        mass, damping, stiffness : ndarray, shape (n, n)
            :math:`\\partial R/\\partial\\ddot q`, :math:`\\partial R/\\partial\\dot q`,
            :math:`\\partial R/\\partial q` at :math:`\\dot q = \\ddot q = 0`, exact (one jet
            pass, :meth:`linearization`).
        inflow_column : ndarray, shape (n,)
            :math:`\\partial R/\\partial\\lambda`, only with ``with_inflow``.
        """
        lin = self.linearization(np.asarray(q, dtype=float)[None], theta, inflow)
        if with_inflow:
            return lin.mass[0], lin.damping[0], lin.stiffness[0], lin.inflow_column[0]
        return lin.mass[0], lin.damping[0], lin.stiffness[0]

    def mass_and_force(self, q, qd=None, *, theta, inflow):
        """M(q, q̇) = ∂R/∂q̈ and R(q, q̇, 0), from one jet pass (R is linear in q̈)."""
        acceleration = ("av", "aw", "af") if self.nt else ("av", "aw")
        q = np.asarray(q, dtype=float)
        rows = self.jet_rows(q[None], theta, inflow,
                             None if qd is None else np.asarray(qd, dtype=float)[None],
                             blocks=set(acceleration))
        force = np.concatenate([r.value[0] for r in rows])
        return self._jet_matrix(rows, acceleration, 1)[0], force

    def static_jacobians(self, lin: Linearization, inflow):
        """Static Jacobians (P, n + 1, n + 1) and ∂/∂θ of the static residual (P, n + 1)
        of a batched :class:`Linearization` (with ``theta_column`` for the latter)."""
        n = self.size
        P = lin.stiffness.shape[0]
        jac = np.empty((P, n + 1, n + 1))
        jac[:, :n, :n] = lin.stiffness
        jac[:, :n, n] = lin.inflow_column
        row, row_theta = self._inflow_row_derivatives(inflow)
        jac[:, n] = row
        dtheta = None
        if lin.theta_column is not None:
            dtheta = np.empty((P, n + 1))
            dtheta[:, :n] = lin.theta_column
            dtheta[:, n] = row_theta
        return jac, dtheta

    # ------------------------------------------------------------------ outputs
    def tip(self, q):
        """Tip lag v, flap w [R] and elastic twist φ [rad] (seed Eq. 14) of coordinates q."""
        q = np.asarray(q)
        b = self.basis
        v = q[..., :self.nb] @ b.tip_bending
        w = q[..., self.nb:2 * self.nb] @ b.tip_bending
        phi = q[..., 2 * self.nb:] @ b.tip_twist if self.nt else np.zeros_like(v)
        return w, v, phi


# Each constant reads as a (read-only) attribute of the equations: eqs.aero, eqs.blade, ...
for _field in dataclasses.fields(BladeConstants):
    assert not hasattr(BladeEquations, _field.name), _field.name
    setattr(BladeEquations, _field.name, property(
        operator.attrgetter(f"constants.{_field.name}"),
        doc=f"``constants.{_field.name}`` (:class:`~hingeless.model.constants.BladeConstants`)."))
del _field
