"""The nonlinear modal equations of the blade, written once as a residual.

:class:`BladeEquations` holds everything that is fixed for one blade and one set of options
(the Galerkin basis, the constant fields, the stiffnesses) and evaluates the single residual

.. math:: R(q, \\dot q, \\ddot q;\\ \\theta, \\lambda) = 0,

the Galerkin projection of the flap, lag and torsion equations of ``docs/theory.md``
(sections "Equations of motion" and "Aerodynamics"). The equilibrium (Newton), the
linearization (M, C, K) and the time integration all evaluate the same equations
(``BladeEquations._rows``), written once: on plain arrays it is :meth:`BladeEquations.residual`
(Newton, time integration, complex-step checks), on forward-mode jets
(:mod:`hingeless.model.jets`) it is :meth:`BladeEquations.linearization`, which gives R, K, ∂R/∂λ,
∂R/∂θ, C and M, exact to rounding, for a batch of operating points in one pass.

Generalized coordinates are ordered ``q = (V_1..V_N, W_1..W_N, Φ_1..Φ_N)``: lag, flap,
torsion. For the rigid-blade model ``q = (ζ, β)``.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import NamedTuple

import numpy as np

from .aerodynamics import SectionCoefficients, section_loads
from .. import resources
from ..errors import ParameterError
from .jets import Jet, integrals, sin_cos, times
from .inflow import THRUST_FACTOR, inflow_residual, uniform_inflow
from .modes import ModeBasis, basis_nodes, elastic_basis, rigid_basis
from .sections import node_properties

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
    """

    residual: np.ndarray
    stiffness: np.ndarray
    inflow_column: np.ndarray
    theta_column: np.ndarray | None
    damping: np.ndarray
    mass: np.ndarray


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
    """

    value: np.ndarray
    coordinates: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    inflow: np.ndarray


def _batched_product(array, matrices):
    """Row p of ``array`` (a plain array or a jet) times ``matrices[p]`` (P, n, m)."""
    if isinstance(array, Jet):
        value = None if array.value is None else _batched_product(array.value, matrices)
        return Jet(value, {key: a @ matrices for key, a in array.blocks.items()})
    return (np.atleast_2d(array)[:, None, :] @ matrices)[:, 0, :]


@functools.lru_cache(maxsize=64)
def _basis_tables(basis: ModeBasis) -> tuple:
    """The residual's stacked tables of one basis (read-only): the bending and torsion
    shapes side by side, the weighted projections, the running integrals transposed (f @
    _from_root is ∫ from the root at the nodes: dense, or panel by panel for a large table,
    hingeless.model.modes.PanelIntegral) and the span weights as a column."""
    wt = basis.weights
    tables = (np.hstack([basis.shape, basis.slope, basis.curvature]),
              np.hstack([basis.twist, basis.twist_slope]),
              np.vstack([(basis.shape * wt).T, (basis.slope * wt).T, (basis.curvature * wt).T]),
              np.vstack([(basis.twist * wt).T, (basis.twist_slope * wt).T]))
    out = []
    for table in tables + (_transposed(basis.from_root), _transposed(basis.to_tip),
                           np.ascontiguousarray(wt[:, None])):
        if isinstance(table, np.ndarray):
            table.setflags(write=False)
        out.append(table)
    return tuple(out)


def _transposed(matrix):
    """A running-integral matrix's transpose, contiguous if dense."""
    if isinstance(matrix, np.ndarray):
        return np.ascontiguousarray(matrix.T)
    return matrix.T


def _columns(array, count):
    """Split an array's columns into ``count`` equal views."""
    width = array.shape[1] // count
    return [array[:, k * width:(k + 1) * width] for k in range(count)]


def _plain_arguments(q, qd, qdd, theta, inflow):
    """The plain residual's arguments in its layout: (the given coordinate arrays, q as
    (batch, n), θ and λ as (batch, 1) columns or scalars, and whether all were given for
    one point, so that the result drops its batch axis)."""
    arrays = [np.asarray(a) for a in (q, qd, qdd) if a is not None]
    inflow, theta = np.asarray(inflow), np.asarray(theta)
    single = all(a.ndim == 1 for a in arrays) and inflow.ndim == 0 and theta.ndim == 0
    inflow = inflow[:, None] if inflow.ndim == 1 else inflow
    theta = theta[:, None] if theta.ndim == 1 else theta  # one pitch per batch row
    return arrays, np.atleast_2d(arrays[0]), theta, inflow, single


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
    """

    def __init__(self, blade, options, rigid_frequencies=None, nodes=None):
        self.blade = blade
        self.options = options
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
        (self._bending_table, self._twist_table, self._projection, self._twist_projection,
         self._from_root, self._to_tip, self._span_integral) = _basis_tables(basis)

        self.cos_precone = float(np.cos(blade.precone))
        self.sin_precone = float(np.sin(blade.precone))
        x = basis.x
        # Spanwise properties at the nodes (docs/theory.md §16.1); None: the uniform blade,
        # whose residual is then bit for bit the one without this section.
        self._mass = None
        self._lift_reference = None
        self._offset = None  # m x_I: the first mass moment about the elastic axis
        self._aero_offset = None  # x_A: the aerodynamic centre ahead of the elastic axis
        self._twist = None  # θ_tw: the pretwist at the nodes
        self._twist_rotation = None  # (sin θ_tw, cos θ_tw)
        self._twist_torque = None  # k_A² T₀ θ_tw′: the tension's untwisting torque
        self.twist_equivalent = 0.0  # ∫c̄x²θ_tw/∫c̄x², the pretwist's share of θ₇₅
        props = node_properties(blade, x) if self.sectioned else None
        self.properties = props
        if props is None:
            self.tension_base = self.cos_precone**2 * 0.5 * (1.0 - x * x)
        else:
            # c_p² ∫_x^1 m ξ dξ: the centrifugal tension of the whole outboard mass.
            self._mass = props.mass
            self.tension_base = self.cos_precone**2 * ((props.mass * x) @ self._to_tip)
            if np.any(props.cg_offset != 0.0):
                self._offset = props.mass * props.cg_offset
            if np.any(props.aero_offset != 0.0):
                self._aero_offset = props.aero_offset
            if np.any(props.twist != 0.0):
                self._twist = props.twist
                self._twist_rotation = (np.sin(props.twist), np.cos(props.twist))
        self.aero = SectionCoefficients.from_blade(blade, options.aero)
        if props is not None:
            self._lift_reference = self.aero.lift_factor
            self.aero = dataclasses.replace(self.aero,
                                            lift_factor=self.aero.lift_factor * props.chord,
                                            semichord=self.aero.semichord * props.chord)
        self.has_aero = blade.lock_number > 0.0
        self.thrust_factor = THRUST_FACTOR[options.inflow]
        # Blade-element thrust of the undeformed blade (docs/theory.md §16.2):
        # C_T = (σa/2)(k θ₇₅ − k_λ λ), k = k₀ 3∫c̄x², k_λ = ∫c̄x over [e, 1].
        self.inflow_factor = 0.5
        if props is not None or cutout > 0.0:
            chord = 1.0 if props is None else props.chord
            self.thrust_factor = self.thrust_factor * 3.0 * float(
                basis.weights @ (chord * x * x))
            self.inflow_factor = float(basis.weights @ (chord * x))
            if self._twist is not None:
                weight = basis.weights * chord * x * x
                self.twist_equivalent = float(weight @ self._twist) / float(np.sum(weight))
        self.solidity = float(blade.solidity)
        self.lift_slope = float(blade.lift_slope)
        self.coupling = float(blade.coupling)
        self.coupling_model = options.resolved_coupling_model
        # "axes": principal axes at R̄θ + φ with the full pitched stiffness (the compliance
        # blend with R̄ = 1); "compliance": the series blend with R̄ at θ + φ.
        self._axes = self.coupling_model == "axes"

        if self.rigid:
            flap, lag = self._rigid_frequencies(rigid_frequencies)
            inertia = 1.0 / 3.0
            if not flap > 1.0:
                raise ParameterError(
                    "flap_frequency must be > 1 per rev for the rigid model "
                    f"(a positive root spring), got {flap:g}"
                )
            self.rigid_frequencies = (flap, lag)
            self.stiff_flap = (flap * flap - 1.0) * inertia
            self.stiff_lag = lag * lag * inertia
        else:
            self.stiff_flap = float(blade.lambda_flap)
            self.stiff_lag = float(blade.lambda_lag)
            mu2 = blade.gyration_radius**2
            r2 = blade.gyration_ratio**2
            if props is None:
                self.polar_inertia = mu2
                self.propeller = mu2 * (1.0 - r2) / (1.0 + r2) * self.cos_precone**2
                self.torsion_stiffness = (blade.kappa
                                          + blade.trapeze_ratio * mu2 * self.tension_base)
            else:
                self.polar_inertia = props.polar_inertia
                self.propeller = props.inertia_difference * self.cos_precone**2
                self.torsion_stiffness = (props.torsion_stiffness
                                          + props.tension_radius_squared * self.tension_base)
                if self._twist is not None:
                    self._twist_torque = (props.tension_radius_squared * self.tension_base
                                          * props.twist_slope)

        # Compliance constants of the bending model (see _bending).
        if props is None:
            self._inv_flap, self._inv_lag = 1.0 / self.stiff_flap, 1.0 / self.stiff_lag
        else:
            self._inv_flap = 1.0 / props.flap_stiffness
            self._inv_lag = 1.0 / props.lag_stiffness

        # Structural mass of each coordinate (diagonal: the shapes are orthonormal), the
        # weights of the MAC in root tracking. With a section table the structural mass
        # matrix ∫m ψ_i ψ_j is full (structural_mass_matrix, else None): the kinetic-energy
        # fractions of eigenvectors use it (energy_metric); its diagonal weights the MAC.
        self.structural_mass_matrix = None
        if self.rigid:
            self.structural_mass = np.full(self.size, 1.0 / 3.0)
        elif props is None:
            self.structural_mass = np.concatenate(
                [np.ones(2 * self.nb), np.full(self.nt, self.polar_inertia)]
            )
        else:
            wt = basis.weights
            bending = (basis.shape * (props.mass * wt)) @ basis.shape.T
            torsion = (basis.twist * (props.polar_inertia * wt)) @ basis.twist.T
            matrix = np.zeros((self.size, self.size))
            nb2 = 2 * self.nb
            matrix[:self.nb, :self.nb] = bending
            matrix[self.nb:nb2, self.nb:nb2] = bending
            matrix[nb2:, nb2:] = torsion
            self.structural_mass_matrix = matrix
            self.structural_mass = np.diag(matrix).copy()

        # Structural damping C_s (docs/theory.md §9.1), stored transposed so that its
        # generalized force is q̇ @ C_sᵀ; None (no term at all) when every ratio is zero.
        self.structural_damping = None
        self._damping_T = None
        if any(getattr(blade, f"damping_{d}", 0.0) > 0.0 for d in DIRECTIONS):
            self.structural_damping = self._modal_damping()
            self._damping_T = np.ascontiguousarray(self.structural_damping.T)

    @property
    def energy_metric(self) -> np.ndarray:
        """The structural mass of the kinetic-energy fractions: the full matrix ∫m ψ_i ψ_j
        with a section table, else its diagonal :attr:`structural_mass` (shape (n, n) or
        (n,))."""
        matrix = self.structural_mass_matrix
        return self.structural_mass if matrix is None else matrix

    # ------------------------------------------------------------------ set-up helpers
    def _rigid_frequencies(self, given):
        flap, lag = self.blade.flap_frequency, self.blade.lag_frequency
        if flap is None or lag is None:
            if given is None:
                raise ParameterError(
                    "the rigid model needs flap_frequency and lag_frequency (per rev, > 0)"
                )
            flap = given[0] if flap is None else flap
            lag = given[1] if lag is None else lag
        return float(flap), float(lag)

    def _modal_damping(self):
        """C_s = M₀ Φ diag(2 ζ_k ω_k) Φᵀ M₀ of the in-vacuo modes about q = 0 at θ = 0.

        M₀, K₀ are the linearization of this blade without air (Lock number 0) and without
        damping at q = 0, θ = 0, λ = 0; Φ is mass-normalized (ΦᵀM₀Φ = I) and mode k gets
        the ratio ζ of the direction (lag, flap, torsion) with the largest share of its
        kinetic energy. Also sets :attr:`modal_frequencies` and :attr:`modal_directions`.
        """
        import dataclasses

        import scipy.linalg

        bare = dataclasses.replace(self.blade, lock_number=0.0, damping_flap=0.0,
                                   damping_lag=0.0, damping_torsion=0.0)
        given = self.rigid_frequencies if self.rigid else None
        eqs = BladeEquations(bare, self.options, rigid_frequencies=given, nodes=self._nodes)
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
        ratios = np.array([getattr(self.blade, f"damping_{d}") for d in directions])
        left = mass @ shapes
        self.modal_frequencies = frequencies
        self.modal_directions = np.array(directions)
        return (left * (2.0 * ratios * frequencies)) @ left.T

    def _damped(self, fields, rows):
        """The row blocks plus the structural damping force C_s q̇ (unchanged without it)."""
        matrix, velocity = self._damping_T, fields.get("velocity")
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

    # ------------------------------------------------------------------ the physics
    def _bending(self, sin_cos, flap_curvature, lag_curvature, coupling=None):
        """Bending moments and the pitch derivative of the bending energy.

        The section compliance is (1 - R̄) times the hub-axes compliance plus R̄ times the
        compliance in axes rotated by the angle ϑ; the stiffness is its inverse.
        ``sin_cos`` is (sin ϑ, cos ϑ); ``coupling`` is the blend R̄ (default: the blade's).
        With ``coupling = 1`` this is the stiffness of principal axes at ϑ. Returns the
        flap and lag moments (∂U/∂w″, ∂U/∂v″) and ∂U/∂ϑ (docs/theory.md §5).
        """
        coupling = self.coupling if coupling is None else coupling
        inv_flap, inv_lag = self._inv_flap, self._inv_lag
        diff = inv_lag - inv_flap
        s, c = sin_cos
        s_ww = coupling * (c * c * inv_flap + s * s * inv_lag) + (1.0 - coupling) * inv_flap
        s_vv = coupling * (s * s * inv_flap + c * c * inv_lag) + (1.0 - coupling) * inv_lag
        s_wv = coupling * diff * s * c
        det = s_ww * s_vv - s_wv * s_wv
        moment_flap = (s_vv * flap_curvature - s_wv * lag_curvature) / det
        moment_lag = (s_ww * lag_curvature - s_wv * flap_curvature) / det
        sin2, cos2 = 2.0 * s * c, c * c - s * s
        energy_rate = -0.5 * coupling * diff * (
            sin2 * (moment_flap * moment_flap - moment_lag * moment_lag)
            + 2.0 * cos2 * moment_flap * moment_lag
        )
        return moment_flap, moment_lag, energy_rate

    def residual(self, q, qd=None, qdd=None, *, theta, inflow):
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

        Returns
        -------
        ndarray, shape (n,) or (batch, n)
            R(q, q̇, q̈): inertial and elastic generalized forces minus the aerodynamic ones
            (lag and flap rows in mΩ²R², torsion rows in mΩ²R³; see docs/theory.md).

        See Also
        --------
        linearization : the same residual on jets, with its exact first derivatives.
        """
        arrays, q, theta, inflow, single = _plain_arguments(q, qd, qdd, theta, inflow)
        fields = self._plain_fields(q, qd, qdd)
        rows = self._rows(fields, theta, inflow, moving=qd is not None,
                          accelerating=qdd is not None)
        batch = np.broadcast_shapes(*(np.shape(r)[:1] for r in rows))[0]
        out = self._joined(rows, batch, np.result_type(*arrays, inflow, float))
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
        """Fields at the quadrature nodes of plain coordinate arrays: one product per block."""
        nb, nt = self.nb, self.nt
        table = self._bending_table

        def bending(coordinates):
            if coordinates is None:
                return (0.0,) * 6
            coordinates = np.atleast_2d(coordinates)
            lag = times(coordinates[:, :nb], table)
            flap = times(coordinates[:, nb:2 * nb], table)
            return (*_columns(lag, 3), *_columns(flap, 3))

        def twist(coordinates):
            if coordinates is None or not nt:
                return 0.0
            return times(np.atleast_2d(coordinates)[:, 2 * nb:], self.basis.twist)

        fields = {"bending": bending(q), "rate": bending(qd), "acceleration": bending(qdd)}
        if nt:
            fields["twist"] = _columns(times(q[:, 2 * nb:], self._twist_table), 2)
            fields["twist_rate"], fields["twist_acceleration"] = twist(qd), twist(qdd)
        if self.rigid:
            fields["coordinates"] = (q[:, :1], q[:, nb:nb + 1])
        if self._damping_T is not None and qd is not None:
            fields["velocity"] = np.atleast_2d(qd)
        return fields

    def _jet_fields(self, q, qd, blocks):
        """Fields of coordinates q (and rates q̇, if given) as jets about q̈ = 0 (and q̇ = 0
        if not given), carrying the derivative blocks named in ``blocks``."""
        nb, nt = self.nb, self.nt
        b = self.basis
        tables = [b.shape[None], b.slope[None], b.curvature[None]]
        table = self._bending_table

        def bending(values, lag_block, flap_block):
            if values is None:
                lag, flap = (None,) * 3, (None,) * 3
            else:
                lag = _columns(values[:, :nb] @ table, 3)
                flap = _columns(values[:, nb:2 * nb] @ table, 3)
            out = []
            for key, parts in ((lag_block, lag), (flap_block, flap)):
                wanted = key in blocks
                for part, tab in zip(parts, tables):
                    out.append(Jet(part, {key: tab} if wanted else {}))
            return tuple(out)

        def twist(values, key, table_, count):
            parts = (None,) * count if values is None else _columns(
                values[:, 2 * nb:] @ table_, count)
            if count == 1:
                tabs = [b.twist[None]]
            else:
                tabs = [b.twist[None], b.twist_slope[None]]
            return [Jet(p, {key: t} if key in blocks else {}) for p, t in zip(parts, tabs)]

        fields = {"bending": bending(q, "qv", "qw"), "rate": bending(qd, "dv", "dw"),
                  "acceleration": bending(None, "av", "aw")}
        if nt:
            fields["twist"] = twist(q, "qf", self._twist_table, 2)
            fields["twist_rate"] = twist(qd, "df", b.twist, 1)[0]
            fields["twist_acceleration"] = twist(None, "af", b.twist, 1)[0]
        if self.rigid:
            one = np.ones((1, 1, 1))
            fields["coordinates"] = (Jet(q[:, :1], {"qv": one} if "qv" in blocks else {}),
                                     Jet(q[:, nb:nb + 1], {"qw": one} if "qw" in blocks else {}))
        if self._damping_T is not None:
            # The raw rates, for the structural damping force C_s q̇.
            n, identity = self.size, np.eye(self.size)[None]
            spans = {"dv": (0, nb), "dw": (nb, 2 * nb), "df": (2 * nb, n)}
            rates = {key: identity[:, a:b] for key, (a, b) in spans.items()
                     if key in blocks and b > a}
            if qd is not None or rates:
                fields["velocity"] = Jet(qd, rates)
        return fields

    def _rows(self, fields, theta, inflow, *, moving, accelerating, thrust=False):
        """The projected equations, written once for plain arrays and for jets.

        Returns the row blocks [lag, flap] (+ [torsion]), each (batch, rows); with
        ``thrust``, also ∫₀¹f_Z dx (batch, 1), the shaft-axis component of the same section
        loads (0.0 in vacuo): ``(rows, thrust_integral)``.
        """
        b = self.basis
        nt, ng = self.nt, b.x.size
        c, s = self.cos_precone, self.sin_precone
        x = b.x
        aero = self.has_aero
        zero = 0.0

        v, v1, v2, w, w1, w2 = fields["bending"]
        vd, vd1, vd2, wd, wd1, wd2 = fields["rate"]
        vdd, vdd1, _, wdd, wdd1, _ = fields["acceleration"]

        # Integrals from the root: foreshortening and its rate; kinematic pitch ∫w″v′, the
        # relative spin ∫(w″v̇′ − ẇ′v″) and its rate. Each set is one matrix product.
        root_terms = [v1 * v1 + w1 * w1]
        if moving:
            root_terms.append(v1 * vd1 + w1 * wd1)
        if aero:
            root_terms.append(w2 * v1)
            if moving:
                root_terms.append(w2 * vd1 - wd1 * v2)
            rates = self.aero.apparent_mass and (moving or accelerating)
            if rates:  # the spin's rate: only Greenberg's apparent-mass terms use it
                root_terms.append(wd2 * vd1 + w2 * vdd1 - wdd1 * v2 - wd1 * vd2)
        from_root = iter(integrals(root_terms, self._from_root))
        u = -0.5 * next(from_root)
        ud = -next(from_root) if moving else zero

        # Inertia, centrifugal and Coriolis forces per unit length (m a), and the axial
        # force whose integral to the tip is the tension.
        lag_force = vdd - v + (2.0 * c) * ud - (2.0 * s) * wd
        flap_force = wdd + (2.0 * s) * vd + (s * c) * (x + u) - (s * s) * w
        mass = self._mass
        # tension: c²∫mξ − cs∫mw + 2c∫mv̇ + ∫(aerodynamic axial load)
        tip_terms = [w if mass is None else mass * w]
        if moving:
            tip_terms.append(vd if mass is None else mass * vd)
        if mass is not None:  # a nonuniform blade: m(x) a (docs/theory.md §16.1)
            lag_force = mass * lag_force
            flap_force = mass * flap_force

        if nt:
            phi, phi1 = fields["twist"]
            phid, phidd = fields["twist_rate"], fields["twist_acceleration"]
            structural_pitch = theta + phi
        else:
            phi = phid = phidd = zero
            structural_pitch = theta
        twist = self._twist
        if twist is not None:  # pretwist: the section's pitch is θ + θ_tw + φ (§16.6)
            structural_pitch = structural_pitch + twist

        # The centre of mass x_I ahead of the elastic axis along the pitched chord e₂: the
        # virtual work m x_I (A₂·δr + a·δe₂) to first order in the deflections
        # (docs/theory.md §16.4); a is the elastic axis's acceleration, A₂ that of e₂.
        offset = self._offset
        offset_slopes = offset_torque = None
        offset_precone = offset is not None and np.any(s != 0.0)
        if offset is not None:
            pitch_sin_cos = sin_cos(structural_pitch)
            sp, cp = pitch_sin_cos
            a_x = (s * c) * w - (c * c) * x
            a_y = vdd - v
            a_z = wdd + (s * c) * x - (s * s) * w
            chord_x = -(v1 * cp + w1 * sp)  # e₂·x̂ of the deflected section
            cross = v1 * sp - w1 * cp if nt else None  # ∂(e₂·x̂)/∂ϑ
            along_y = -cp
            along_z = (c * s) * chord_x - (s * s) * sp
            if moving:
                a_x = a_x - (2.0 * c) * vd
                a_y = a_y - (2.0 * s) * wd
                a_z = a_z + (2.0 * s) * vd
                along_y = along_y - (2.0 * c) * (vd1 * cp + wd1 * sp) - (2.0 * s) * (cp * phid)
                if nt:  # the rate of e₂·x̂ through the twist rate
                    along_y = along_y + (2.0 * c) * (cross * phid)
                along_z = along_z - (2.0 * s) * (sp * phid)
            if accelerating and nt:
                along_y = along_y - sp * phidd
                along_z = along_z + cp * phidd
            lag_force = lag_force + offset * along_y
            flap_force = flap_force + offset * along_z
            offset_slopes = [-(offset * cp) * a_x, -(offset * sp) * a_x]
            if nt:
                offset_torque = offset * (a_x * cross - a_y * sp + a_z * cp)
            if offset_precone:
                # The second-order orientation of e₂ under precone: g = s c m x_I x.
                precone_load = (s * c) * (offset * x)
                offset_slopes[0] = offset_slopes[0] - (precone_load * cp) * w1
                offset_slopes[1] = offset_slopes[1] - (precone_load * sp) * w1

        moment_aero = zero
        thrust_integral = zero
        if aero:
            pitch = (theta + phi if twist is None else structural_pitch) + next(from_root)
            spin_rel = phid + next(from_root) if moving else phid
            pitch_rate = spin_rel + wd1 * v1
            # Rotation of the blade frame about the deformed span axis, Ω·t.
            spin = spin_rel + s * (1.0 - 0.5 * (v1 * v1 + w1 * w1)) + c * w1
            lam_s = inflow * s
            tangential = (c * (x + u) + vd - s * w + c * v * v1 - 0.5 * c * x * v1 * v1
                          - lam_s * v1)
            normal = inflow * c + wd + s * v + c * v * w1 - lam_s * w1
            if self.aero.apparent_mass:  # the rates of the velocities (Greenberg only)
                spin_rel_rate = phidd + next(from_root) if rates else phidd
                spin_rate = spin_rel_rate + c * wd1 - s * (v1 * vd1 + w1 * wd1)
                tangential_rate = (c * ud + vdd - s * wd + c * (vd * v1 + v * vd1)
                                   - c * x * v1 * vd1 - lam_s * vd1)
                normal_rate = wdd + s * vd + c * (vd * w1 + v * wd1) - lam_s * wd1
            else:
                spin_rate = tangential_rate = normal_rate = zero
            aero_offset = self._aero_offset
            if aero_offset is not None:
                # The loads act at the aerodynamic centre, x_A ahead of the elastic axis,
                # which moves normally by x_A ω₁ (docs/theory.md §16.5).
                normal = normal + aero_offset * spin
                if self.aero.apparent_mass:
                    normal_rate = normal_rate + aero_offset * spin_rate
            f_lag, f_flap, moment_aero = section_loads(
                self.aero, tangential, normal, tangential_rate, normal_rate,
                pitch, pitch_rate, spin, spin_rate,
            )
            if aero_offset is not None:  # the normal force's moment about the elastic axis
                moment_aero = moment_aero + aero_offset * (f_flap - pitch * f_lag)
            # A follower load on the section frame e₂′ = (−v′, 1 − v′²/2, −v′w′),
            # e₃′ = (−w′, 0, 1 − w′²/2), working through δr = (δu, δv, δw).
            lag_force = lag_force - f_lag * (1.0 - 0.5 * v1 * v1)
            flap_force = flap_force - f_flap * (1.0 - 0.5 * w1 * w1) + f_lag * v1 * w1
            axial_load = -(f_lag * v1 + f_flap * w1)
            tip_terms.append(axial_load)
            if thrust:
                # The section load along the shaft, Z = s_p x̂ + c_p ẑ (docs/theory.md §8.4).
                shaft_load = s * axial_load + c * (f_flap * (1.0 - 0.5 * w1 * w1)
                                                   - f_lag * v1 * w1)
                thrust_integral = times(shaft_load, self._span_integral)
            if self.aero.chordwise or self._aero_offset is not None:
                # The pitching moment also works through the rotation about the span that
                # bending makes, ∫₀ˣ(w″δv′ − v″δw′): its moment-to-tip acts on δv′, δw′.
                tip_terms.append(moment_aero)
        if offset_precone:  # the offset's tension and its moment-to-tip (§16.4)
            tip_terms.append(offset * sp)
            tip_terms.append(precone_load * cp)

        to_tip = iter(integrals(tip_terms, self._to_tip))
        tension = self.tension_base - (c * s) * next(to_tip)
        if moving:
            tension = tension + (2.0 * c) * next(to_tip)
        if aero:
            tension = tension + next(to_tip)
        moment_to_tip = None
        if aero and (self.aero.chordwise or self._aero_offset is not None):
            moment_to_tip = next(to_tip)
        if offset_precone:
            tension = tension - (c * s) * next(to_tip)
            offset_moment = next(to_tip)
            moment_to_tip = -offset_moment if moment_to_tip is None else (
                moment_to_tip - offset_moment)
        lag_slope_term, flap_slope_term = tension * v1, tension * w1
        if moment_to_tip is not None:
            lag_slope_term = lag_slope_term - moment_to_tip * w2
            flap_slope_term = flap_slope_term + moment_to_tip * v2
        if offset_slopes is not None:
            lag_slope_term = lag_slope_term + offset_slopes[0]
            flap_slope_term = flap_slope_term + offset_slopes[1]

        def project(*parts):
            # Σ_k parts[k] @ projection block k; parts of one row broadcast over the batch.
            total = 0.0
            for k, part in enumerate(parts):
                total = total + times(part, self._projection[k * ng:(k + 1) * ng])
            return total

        if self.rigid:
            lag_coordinate, flap_coordinate = fields["coordinates"]
            moment_flap, moment_lag, _ = self._bending(sin_cos(theta), flap_coordinate,
                                                       lag_coordinate)
            rows = self._damped(fields, [project(lag_force, lag_slope_term) + moment_lag,
                                         project(flap_force, flap_slope_term) + moment_flap])
            return (rows, thrust_integral) if thrust else rows

        if offset is None:
            pitch_sin_cos = sin_cos(structural_pitch)
        flap_curvature, lag_curvature = w2, v2
        if twist is not None:
            # The bending model in axes turned by the pretwist (its built-in principal axes):
            # curvatures rotated by θ_tw, the pitch θ + φ relative to them, moments back.
            st, ct = self._twist_rotation
            flap_curvature, lag_curvature = w2 * ct - v2 * st, v2 * ct + w2 * st
        if self._axes:
            # Principal bending axes at R̄θ + φ (the seed's approximate coupling parameter).
            axes_angle = self.coupling * theta + (phi if nt else 0.0)
            moment_flap, moment_lag, energy_rate = self._bending(
                sin_cos(axes_angle), flap_curvature, lag_curvature, 1.0)
        else:
            relative = (theta + phi if nt else theta) if twist is not None else None
            moment_flap, moment_lag, energy_rate = self._bending(
                pitch_sin_cos if relative is None else sin_cos(relative), flap_curvature,
                lag_curvature)
        if twist is not None:
            moment_flap, moment_lag = (moment_flap * ct + moment_lag * st,
                                       moment_lag * ct - moment_flap * st)
        rows = [project(lag_force, lag_slope_term, moment_lag),
                project(flap_force, flap_slope_term, moment_flap)]
        if nt:
            ss, cs = pitch_sin_cos
            torque = self.propeller * ss * cs + energy_rate - moment_aero
            if accelerating:
                torque = torque + self.polar_inertia * phidd
            if offset_torque is not None:
                torque = torque + offset_torque
            twist_moment = self.torsion_stiffness * phi1
            if self._twist_torque is not None:
                twist_moment = twist_moment + self._twist_torque
            rows.append(times(torque, self._twist_projection[:ng])
                        + times(twist_moment, self._twist_projection[ng:]))
        rows = self._damped(fields, rows)
        return (rows, thrust_integral) if thrust else rows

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
        lift = self.aero.lift_factor if self._lift_reference is None else self._lift_reference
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
        arrays, q, theta, inflow, single = _plain_arguments(q, qd, qdd, theta, inflow)
        if not self.has_aero:
            return 0.0 if single else np.zeros(q.shape[0])
        fields = self._plain_fields(q, qd, qdd)
        _, integral = self._rows(fields, theta, inflow, moving=qd is not None,
                                 accelerating=qdd is not None, thrust=True)
        value = self.thrust_scale * np.asarray(integral)[:, 0]
        return value[0] if single else value

    def residual_and_thrust(self, q, qd=None, qdd=None, *, theta, inflow):
        """:meth:`residual` and :meth:`thrust_coefficient` of one pass (plain arrays, real or
        complex; arguments as :meth:`residual`), for the time response with the inflow as a
        state (docs/theory.md §8.4).

        Returns
        -------
        residual : ndarray, shape (n,) or (batch, n)
        thrust : float or ndarray, shape (batch,)
            C_T = (σa/2)(6/γ)∫₀¹f_Z dx [-]; 0 in vacuo.
        """
        arrays, q, theta, inflow, single = _plain_arguments(q, qd, qdd, theta, inflow)
        fields = self._plain_fields(q, qd, qdd)
        rows, integral = self._rows(fields, theta, inflow, moving=qd is not None,
                                    accelerating=qdd is not None, thrust=True)
        batch = np.broadcast_shapes(*(np.shape(r)[:1] for r in rows), np.shape(inflow)[:1],
                                    q.shape[:1])[0]
        out = self._joined(rows, batch, np.result_type(*arrays, inflow, float))
        thrust = self.thrust_scale * np.broadcast_to(
            np.reshape(np.asarray(integral), (-1, 1))[:, 0], (batch,))
        return (out[0], thrust[0]) if single else (out, thrust)

    def mass_force_and_thrust(self, q, qd=None, *, theta, inflow):
        """:meth:`mass_and_force` and the thrust with its q̈ derivative, from one jet pass.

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
        """
        acceleration = ("av", "aw", "af") if self.nt else ("av", "aw")
        q = np.asarray(q, dtype=float)
        rows, integral = self.jet_rows(
            q[None], theta, inflow, None if qd is None else np.asarray(qd, dtype=float)[None],
            blocks=set(acceleration), thrust=True)
        force = np.concatenate([np.broadcast_to(r.value, (1, r.width))[0] for r in rows])
        value, (t_a,) = self._thrust_derivatives(integral, (acceleration,), 1)
        return self._jet_matrix(rows, acceleration, 1)[0], force, float(value[0]), t_a[0]

    def jet_rows(self, q, theta, inflow, qd=None, *, blocks, thrust=False):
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
            ``"af"``.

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
        if qd is not None:
            qd = np.atleast_2d(np.asarray(qd, dtype=float))
        fields = self._jet_fields(q, qd, blocks)
        rate_blocks = any(key in blocks for key in ("dv", "dw", "df"))
        acceleration_blocks = any(key in blocks for key in ("av", "aw", "af"))
        return self._rows(fields, theta, inflow, moving=qd is not None or rate_blocks,
                          accelerating=acceleration_blocks, thrust=thrust)

    def jet_bytes(self, points: int = 1, blocks=None) -> int:
        """Estimated peak memory of one jet pass of ``points`` operating points carrying
        ``blocks`` (default: a linearization with ∂/∂θ, D = 3n + 2 directions)
        (:func:`hingeless.resources.jet_bytes`) [bytes]."""
        if blocks is None:
            directions = 3 * self.size + 2
        else:
            widths = {"qf": self.nt, "df": self.nt, "af": self.nt, "lam": 1, "th": 1}
            directions = sum(widths.get(key, self.nb) for key in blocks)
        return resources.jet_bytes(points, self.basis.x.size, directions)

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
        widths = {"qv": self.nb, "qw": self.nb, "qf": self.nt, "dv": self.nb, "dw": self.nb,
                  "df": self.nt, "av": self.nb, "aw": self.nb, "af": self.nt, "lam": 1,
                  "th": 1}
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
        widths = {"qv": self.nb, "qw": self.nb, "qf": self.nt, "dv": self.nb, "dw": self.nb,
                  "df": self.nt, "av": self.nb, "aw": self.nb, "af": self.nt, "lam": 1}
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

    def linearization(self, q, theta, inflow, *, with_theta: bool = False) -> Linearization:
        """Exact linearization of P operating points in one jet pass.

        Parameters
        ----------
        q : array_like, shape (P, n) or (n,)
            Coordinates [-].
        theta, inflow : float or array_like, shape (P,)
            Pitch [rad] and inflow [ΩR], held fixed in the perturbation.
        with_theta : bool
            Also carry ∂R/∂θ (for the continuation tangent).

        Returns
        -------
        Linearization
            R(q, 0, 0), K, ∂R/∂λ, ∂R/∂θ (None unless ``with_theta``), C and M, each with a
            leading batch axis of P.

        See Also
        --------
        thrust_linearization : the same pass, with the thrust coefficient's derivatives.
        """
        return self._linearization(q, theta, inflow, with_theta, False)[0]

    def thrust_linearization(self, q, theta, inflow, *, with_theta: bool = False):
        """:meth:`linearization` and, from the same jet pass, the strip-theory thrust
        coefficient of the same section loads with its exact derivatives (for the inflow
        perturbation, docs/theory.md §8.4).

        Returns
        -------
        (Linearization, Thrust)
        """
        return self._linearization(q, theta, inflow, with_theta, True)

    def _linearization(self, q, theta, inflow, with_theta, with_thrust):
        """(Linearization, Thrust or None) of one jet pass."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        P = q.shape[0]
        coordinate = ("qv", "qw", "qf") if self.nt else ("qv", "qw")
        rate = ("dv", "dw", "df") if self.nt else ("dv", "dw")
        acceleration = ("av", "aw", "af") if self.nt else ("av", "aw")
        blocks = set(coordinate + rate + acceleration + ("lam",) + (("th",) if with_theta
                                                                    else ()))
        rows = self.jet_rows(q, theta, inflow, blocks=blocks, thrust=with_thrust)
        thrust = None
        if with_thrust:
            rows, integral = rows
            value, (t_q, t_qd, t_qdd, t_lam) = self._thrust_derivatives(
                integral, (coordinate, rate, acceleration, ("lam",)), P)
            thrust = Thrust(value, t_q, t_qd, t_qdd, t_lam[:, 0])
        residual = np.concatenate([np.broadcast_to(r.value, (P, r.width)) for r in rows],
                                  axis=1)
        columns = self._jet_matrix(rows, ("lam", "th") if with_theta else ("lam",), P)
        return Linearization(
            residual=residual,
            stiffness=self._jet_matrix(rows, coordinate, P),
            inflow_column=columns[:, :, 0],
            theta_column=columns[:, :, 1] if with_theta else None,
            damping=self._jet_matrix(rows, rate, P),
            mass=self._jet_matrix(rows, acceleration, P),
        ), thrust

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
