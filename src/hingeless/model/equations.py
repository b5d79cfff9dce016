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
rounding, for a batch of operating points in one pass. The jet passes and what is read from
them are the base class :class:`hingeless.model.linearization.JetDerivatives`, in their own
module; this one holds the set-up, the assembly ``_rows`` and the plain-array
evaluations. Its constants are one frozen
:class:`hingeless.model.constants.BladeConstants`, whose fields declare how they stack
across the points of a batch (:mod:`hingeless.model.stacking`).

Generalized coordinates are ordered ``q = (V_1..V_N, W_1..W_N, Φ_1..Φ_N)``: lag, flap,
torsion. For the rigid-blade model ``q = (ζ, β)``.
"""

from __future__ import annotations

import copy
import dataclasses
import operator

import numpy as np

from .. import resources
from ..errors import ParameterError
from . import physics
from .constants import BladeConstants, aero_constants, blade_constants
from .fields import basis_tables, jet_fields, plain_arguments, plain_fields, plain_hub
from .inflow import inflow_residual, uniform_inflow
from .jets import Jet, sin_cos, times
from .linearization import JetDerivatives, Linearization, Thrust
from .stacking import _replaced, compact_constants
from .blade_modes import RESIDUAL_NODES, blade_basis
from .modes import ModeBasis, basis_nodes, elastic_basis, rigid_basis

# Linearization and Thrust, the types of the jet passes, live in hingeless.model.linearization
# and are still named here, their first home.
__all__ = ["BladeEquations", "Linearization", "Thrust", "COMPLEX_STEP"]

COMPLEX_STEP = 1e-30
"""Imaginary step of the complex-step derivatives [-]."""

DIRECTIONS = ("lag", "flap", "torsion")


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


class BladeEquations(JetDerivatives):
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
        elif options.basis == "blade":  # the blade's own modes (docs/theory.md §16.11)
            if self.sectioned:
                count = basis_nodes(options.modes, nodes or RESIDUAL_NODES, cutout,
                                    sections.r)
                resources.check_memory(
                    resources.table_bytes(count, 3 * options.modes),
                    f"the mode tables of a {len(sections.r)}-station section table "
                    f"({count} quadrature nodes, N = {options.modes})",
                    "use fewer stations or fewer modes")
            self.basis = blade_basis(blade, options.modes,
                                     torsion=(options.torsion == "elastic"), nodes=nodes)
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
        self.constants: BladeConstants = self._blade_constants(blade, options,
                                                               rigid_frequencies)

    def _blade_constants(self, blade, options, rigid_frequencies) -> BladeConstants:
        """Every constant of the residual of ``blade`` on these equations' basis, each
        declaring how it stacks across the points of a lockstep batch
        (:mod:`hingeless.model.stacking`)."""
        constants = blade_constants(blade, options, self.basis, self._tables.to_tip,
                                    rigid=self.rigid, rigid_frequencies=rigid_frequencies)
        # Structural damping C_s (docs/theory.md §9.1), also stored transposed so that its
        # generalized force is q̇ @ C_sᵀ; None (no term at all) when every ratio is zero.
        if any(getattr(blade, f"damping_{d}", 0.0) > 0.0 for d in DIRECTIONS):
            constants = self._with_modal_damping(constants)
        return constants

    def with_blade(self, blade) -> "BladeEquations":
        """The equations of another blade under these options, equal attribute for
        attribute to ``BladeEquations(blade, options)`` (no ``rigid_frequencies``): where
        the basis does not depend on the blade (the rigid blade, or the elastic one's
        cantilever modes, neither blade with a section table or a root cutout, no own
        ``nodes``), these equations' basis, tables and sizes, copies of their names
        (:meth:`_copy`) and the new blade's constants (:meth:`_blade_constants`), without
        building the rest again; otherwise built anew. A θ_crit map's in-vacuo
        frequencies take one per grid point
        (:func:`hingeless.analyses.rigid_frequencies.rotating_frequencies`).

        Parameters
        ----------
        blade : Blade
            The other blade.

        Returns
        -------
        BladeEquations
        """
        options = self.constants.options
        shared = (self._nodes is None and not self.sectioned
                  and getattr(blade, "sections", None) is None
                  and float(getattr(self.constants.blade, "root_cutout", 0.0)) == 0.0
                  and float(getattr(blade, "root_cutout", 0.0)) == 0.0
                  and (self.rigid or options.basis != "blade"))
        if not shared:
            return BladeEquations(blade, options)
        out = self._copy()
        out.constants = out._blade_constants(blade, options, None)
        return out

    def _copy(self) -> "BladeEquations":
        """A shallow copy of these equations that shares only what cannot change: the
        basis and its tables (read-only arrays) and the numbers; ``directions`` and
        ``coordinate_names`` (a writable array and a list) its own, so that changing one
        equations' leaves another's as built (:meth:`with_blade`,
        :meth:`with_lock_number`)."""
        out = copy.copy(self)
        out.directions = self.directions.copy()
        out.coordinate_names = list(self.coordinate_names)
        return out

    def with_lock_number(self, lock_number: float) -> "BladeEquations":
        """The equations of the same blade with another Lock number γ, equal constant for
        constant to ``BladeEquations(dataclasses.replace(blade, lock_number=γ), options)``
        (with the same ``rigid_frequencies`` and ``nodes``) without building them again: γ
        enters only the constants of :func:`hingeless.model.constants.aero_constants`; the
        basis, its tables and every other constant (the structural damping too, made from
        the blade in vacuo) are these equations' own. The naming's continuation from vacuum
        (:mod:`hingeless.analyses.naming`) takes one per Lock-number step.

        Parameters
        ----------
        lock_number : float
            γ, >= 0 [-].

        Returns
        -------
        BladeEquations
        """
        constants = self.constants
        blade = constants.blade.with_lock_number(lock_number)
        out = self._copy()
        # dataclasses.replace's fields without its generated __init__ (the constants have
        # no __post_init__): 19 -> 5 us a step, five steps per named map point.
        out.constants = _replaced(constants, dict(
            blade=blade, **aero_constants(blade, constants.options, constants.properties)))
        return out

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
        from ..blas_threads import scipy_linalg  # scipy's BLAS on the threads in force

        blade = constants.blade
        bare = dataclasses.replace(blade, lock_number=0.0, damping_flap=0.0,
                                   damping_lag=0.0, damping_torsion=0.0)
        given = constants.rigid_frequencies if self.rigid else None
        eqs = BladeEquations(bare, constants.options, rigid_frequencies=given,
                             nodes=self._nodes)
        mass, _, stiffness = eqs.linearize(np.zeros(self.size), 0.0, 0.0)
        squared, shapes = scipy_linalg().eigh(0.5 * (stiffness + stiffness.T), mass)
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

    def _jet_fields(self, q, qd, blocks, seeds=None):
        """Fields of coordinates q (and rates q̇, if given) as jets about q̈ = 0 (and q̇ = 0
        if not given), carrying the derivative blocks named in ``blocks`` (in the
        directions ``seeds``, if given) (:func:`hingeless.model.fields.jet_fields`)."""
        return jet_fields(self.basis, self._tables, q, qd, blocks, rigid=self.rigid,
                          damped=self.constants.damping_transposed is not None, seeds=seeds)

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
        # The constants, those equal at every point of a stack as one row (bit for bit).
        k, tables, x = compact_constants(self.constants), self._tables, self.basis.x
        c, s = k.cos_precone, k.sin_precone
        torsion, air = bool(self.nt), k.has_aero
        section = fields["section"]

        # Integrals from the root (one matrix product): the foreshortening and its rate;
        # with air the kinematic pitch, the relative spin and its rate (Greenberg's only).
        spin_rate = air and k.aero.apparent_mass and (moving or accelerating)
        from_root = physics.named_integrals(physics.root_integrands(
            section, moving=moving, air=air, spin_rate=spin_rate), tables.from_root)
        motion = physics.kinematics(from_root)
        pitch = physics.structural_pitch(theta, section.phi if torsion else None, k.twist)
        pitch_sin_cos = None if self.rigid else sin_cos(pitch)
        tension_pitch = None
        if k.tension_offset is not None:  # the tension centre's stretch (§16.8)
            tension_pitch = sin_cos(pitch) if pitch_sin_cos is None else pitch_sin_cos
            motion = physics.tension_centre_kinematics(motion, physics.named_integrals(
                physics.tension_centre_stretch(
                    section, k.tension_offset, k.tension_offset_flap, tension_pitch,
                    moving=moving, torsion=torsion), tables.from_root))
        # Section loads per unit length, and the integrands of the tension (to the tip).
        lag, flap, to_tip = physics.inertial_loads(section, motion, c, s, x, k.mass,
                                                   moving=moving, hub=hub)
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
                offset_tension = physics.offset_axial_force(tip_integrals, c, s)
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

    # ------------------------------------------------------------------ statics, thrust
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


    # ------------------------------------------------------------------ outputs
    def tip(self, q):
        """(w, v, φ): tip flap w, lag v [R] and elastic twist φ [rad] (seed Eq. 14) of
        coordinates q."""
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
