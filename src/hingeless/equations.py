"""The nonlinear modal equations of the blade, written once as a residual.

:class:`BladeEquations` holds everything that is fixed for one blade and one set of options
(the Galerkin basis, the constant fields, the stiffnesses) and evaluates the single residual

.. math:: R(q, \\dot q, \\ddot q;\\ \\theta, \\lambda) = 0,

the Galerkin projection of the flap, lag and torsion equations of ``docs/theory.md``
(sections "Equations of motion" and "Aerodynamics"). The equilibrium (Newton), the
linearization (M, C, K) and the time integration all call :meth:`BladeEquations.residual`;
derivatives are exact to rounding: complex-step in q and λ, the exact central difference in
q̇ (R is quadratic in the rates) and the exact difference in q̈ (R is linear in them).

Generalized coordinates are ordered ``q = (V_1..V_N, W_1..W_N, Φ_1..Φ_N)``: lag, flap,
torsion. For the rigid-blade model ``q = (ζ, β)``.
"""

from __future__ import annotations

import numpy as np

from .aerodynamics import SectionCoefficients, section_loads
from .errors import ParameterError
from .inflow import THRUST_FACTOR, inflow_residual, uniform_inflow
from .modes import ModeBasis, elastic_basis, rigid_basis

__all__ = ["BladeEquations", "COMPLEX_STEP"]

COMPLEX_STEP = 1e-30
"""Imaginary step of the complex-step derivatives [-]."""

DIRECTIONS = ("lag", "flap", "torsion")


def _sin_cos(angle):
    """sin and cos of a real or complex array, complex ones through real functions.

    numpy's complex sine is several times slower than the real one; for z = a + ib,
    sin z = sin a cosh b + i cos a sinh b and cos z = cos a cosh b - i sin a sinh b exactly.
    """
    if not np.iscomplexobj(angle):
        return np.sin(angle), np.cos(angle)
    a, b = angle.real, angle.imag
    sa, ca = np.sin(a), np.cos(a)
    cb, sb = np.cosh(b), np.sinh(b)
    return sa * cb + 1j * (ca * sb), ca * cb - 1j * (sa * sb)


def _times(array, matrix):
    """``array @ matrix`` for a real matrix, with a complex array done as two real products."""
    if not np.iscomplexobj(array):
        return array @ matrix
    rows = array.shape[0]
    both = np.concatenate([array.real, array.imag], axis=0) @ matrix
    return both[:rows] + 1j * both[rows:]


def _times_each(arrays, matrix):
    """``[a @ matrix for a in arrays]`` as one product; the arrays may differ in rows."""
    rows = [a.shape[0] for a in arrays]
    if any(np.iscomplexobj(a) for a in arrays):
        stacked = np.concatenate([a.real for a in arrays] + [np.imag(a) for a in arrays])
        product = stacked @ matrix
        half = sum(rows)
        product = product[:half] + 1j * product[half:]
    else:
        product = np.concatenate(arrays) @ matrix
    out, start = [], 0
    for r in rows:
        out.append(product[start:start + r])
        start += r
    return out


def _columns(array, count):
    """Split an array's columns into ``count`` equal views."""
    width = array.shape[1] // count
    return [array[:, k * width:(k + 1) * width] for k in range(count)]


class BladeEquations:
    """Nonlinear Galerkin equations of one blade with one set of options.

    Parameters
    ----------
    blade : hingeless.parameters.Blade
        Nondimensional blade parameters.
    options : hingeless.parameters.Options
        Modelling options (``modes``, ``aero``, ``inflow``, ``torsion``, ``model``).
    rigid_frequencies : tuple of float, optional
        (flap, lag) rotating frequencies at θ = 0 of the rigid-blade model [per rev]; used
        only when ``options.model == "rigid"`` and the blade does not set them.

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

    def __init__(self, blade, options, rigid_frequencies=None):
        self.blade = blade
        self.options = options
        self.rigid = options.model == "rigid"
        if self.rigid:
            self.basis: ModeBasis = rigid_basis()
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

        # Stacked tables, so that each field block is one matrix product in the residual.
        wt = basis.weights
        self._bending_table = np.hstack([basis.shape, basis.slope, basis.curvature])
        self._twist_table = np.hstack([basis.twist, basis.twist_slope])
        self._projection = np.vstack([(basis.shape * wt).T, (basis.slope * wt).T,
                                      (basis.curvature * wt).T])
        self._twist_projection = np.vstack([(basis.twist * wt).T, (basis.twist_slope * wt).T])
        self._from_root = np.ascontiguousarray(basis.from_root.T)
        self._to_tip = np.ascontiguousarray(basis.to_tip.T)

        self.cos_precone = float(np.cos(blade.precone))
        self.sin_precone = float(np.sin(blade.precone))
        x = basis.x
        self.tension_base = self.cos_precone**2 * 0.5 * (1.0 - x * x)
        self.aero = SectionCoefficients.from_blade(blade, options.aero)
        self.has_aero = blade.lock_number > 0.0
        self.thrust_factor = THRUST_FACTOR[options.inflow]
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
            self.polar_inertia = mu2
            self.propeller = mu2 * (1.0 - r2) / (1.0 + r2) * self.cos_precone**2
            self.torsion_stiffness = blade.kappa + blade.trapeze_ratio * mu2 * self.tension_base

        # Compliance constants of the bending model (see _bending).
        self._inv_flap, self._inv_lag = 1.0 / self.stiff_flap, 1.0 / self.stiff_lag

        # Structural mass of each coordinate (diagonal: the shapes are orthonormal), used for
        # kinetic-energy fractions of eigenvectors.
        if self.rigid:
            self.structural_mass = np.full(self.size, 1.0 / 3.0)
        else:
            self.structural_mass = np.concatenate(
                [np.ones(2 * self.nb), np.full(self.nt, self.polar_inertia)]
            )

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
        """
        arrays = [np.asarray(a) for a in (q, qd, qdd) if a is not None]
        inflow = np.asarray(inflow)
        theta = np.asarray(theta)
        single = all(a.ndim == 1 for a in arrays) and inflow.ndim == 0 and theta.ndim == 0
        q = np.atleast_2d(arrays[0])
        if inflow.ndim == 1:
            inflow = inflow[:, None]
        if theta.ndim == 1:  # one pitch per batch row
            theta = theta[:, None]
        b = self.basis
        nb, nt, ng = self.nb, self.nt, b.x.size
        c, s = self.cos_precone, self.sin_precone
        x = b.x
        aero = self.has_aero
        table = self._bending_table
        zero = 0.0

        def bending_fields(coordinates):
            if coordinates is None:
                return (zero,) * 6
            coordinates = np.atleast_2d(coordinates)
            lag = _times(coordinates[:, :nb], table)
            flap = _times(coordinates[:, nb:2 * nb], table)
            return (*_columns(lag, 3), *_columns(flap, 3))

        def twist_field(coordinates):
            if coordinates is None or not nt:
                return zero
            return _times(np.atleast_2d(coordinates)[:, 2 * nb:], b.twist)

        # Fields at the quadrature nodes: one product per coordinate block.
        v, v1, v2, w, w1, w2 = bending_fields(q)
        vd, vd1, vd2, wd, wd1, wd2 = bending_fields(qd)
        vdd, vdd1, _, wdd, wdd1, wdd2 = bending_fields(qdd)
        moving = qd is not None
        accelerating = qdd is not None

        # Integrals from the root: foreshortening and its rate; kinematic pitch ∫w″v′, the
        # relative spin ∫(w″v̇′ − ẇ′v″) and its rate. Each set is one matrix product.
        root_terms = [v1 * v1 + w1 * w1]
        if moving:
            root_terms.append(v1 * vd1 + w1 * wd1)
        if aero:
            root_terms.append(w2 * v1)
            if moving:
                root_terms.append(w2 * vd1 - wd1 * v2)
            if moving or accelerating:
                root_terms.append(wd2 * vd1 + w2 * vdd1 - wdd1 * v2 - wd1 * vd2)
        integrals = iter(_times_each(root_terms, self._from_root))
        u = -0.5 * next(integrals)
        ud = -next(integrals) if moving else zero

        # Inertia, centrifugal and Coriolis forces per unit length (m a), and the axial
        # force whose integral to the tip is the tension.
        lag_force = vdd - v + (2.0 * c) * ud - (2.0 * s) * wd
        flap_force = wdd + (2.0 * s) * vd + (s * c) * (x + u) - (s * s) * w
        tip_terms = [w]  # tension: c²(1−x²)/2 − cs∫w + 2c∫v̇ + ∫(aerodynamic axial load)
        if moving:
            tip_terms.append(vd)

        if nt:
            phi, phi1 = _columns(_times(q[:, 2 * nb:], self._twist_table), 2)
            phid, phidd = twist_field(qd), twist_field(qdd)
            structural_pitch = theta + phi
        else:
            phi = phid = phidd = zero

        moment_aero = zero
        if aero:
            pitch = theta + phi + next(integrals)
            spin_rel = phid + next(integrals) if moving else phid
            spin_rel_rate = phidd + next(integrals) if (moving or accelerating) else phidd
            pitch_rate = spin_rel + wd1 * v1
            # Rotation of the blade frame about the deformed span axis, Ω·t.
            spin = spin_rel + s * (1.0 - 0.5 * (v1 * v1 + w1 * w1)) + c * w1
            spin_rate = spin_rel_rate + c * wd1 - s * (v1 * vd1 + w1 * wd1)
            lam_s = inflow * s
            tangential = (c * (x + u) + vd - s * w + c * v * v1 - 0.5 * c * x * v1 * v1
                          - lam_s * v1)
            normal = inflow * c + wd + s * v + c * v * w1 - lam_s * w1
            tangential_rate = (c * ud + vdd - s * wd + c * (vd * v1 + v * vd1)
                               - c * x * v1 * vd1 - lam_s * vd1)
            normal_rate = wdd + s * vd + c * (vd * w1 + v * wd1) - lam_s * wd1
            f_lag, f_flap, moment_aero = section_loads(
                self.aero, tangential, normal, tangential_rate, normal_rate,
                pitch, pitch_rate, spin, spin_rate,
            )
            # A follower load on the section frame e₂′ = (−v′, 1 − v′²/2, −v′w′),
            # e₃′ = (−w′, 0, 1 − w′²/2), working through δr = (δu, δv, δw).
            lag_force = lag_force - f_lag * (1.0 - 0.5 * v1 * v1)
            flap_force = flap_force - f_flap * (1.0 - 0.5 * w1 * w1) + f_lag * v1 * w1
            tip_terms.append(-(f_lag * v1 + f_flap * w1))
            if self.aero.chordwise:
                # The pitching moment also works through the rotation about the span that
                # bending makes, ∫₀ˣ(w″δv′ − v″δw′): its moment-to-tip acts on δv′, δw′.
                tip_terms.append(moment_aero)

        to_tip = iter(_times_each(tip_terms, self._to_tip))
        tension = self.tension_base - (c * s) * next(to_tip)
        if moving:
            tension = tension + (2.0 * c) * next(to_tip)
        if aero:
            tension = tension + next(to_tip)
        lag_slope_term, flap_slope_term = tension * v1, tension * w1
        if aero and self.aero.chordwise:
            moment_to_tip = next(to_tip)
            lag_slope_term = lag_slope_term - moment_to_tip * w2
            flap_slope_term = flap_slope_term + moment_to_tip * v2

        batch = np.broadcast_shapes(*(np.shape(a) for a in (lag_force, flap_force, lag_slope_term,
                                                            flap_slope_term)))[0]
        if nt:
            batch = max(batch, np.broadcast_shapes(np.shape(phid), np.shape(phidd), (1,))[0])
        dtype = np.result_type(*arrays, inflow, float)
        out = np.empty((batch, self.size), dtype=dtype)

        def project(*parts):
            # Σ_k parts[k] @ projection block k; parts of one row broadcast over the batch.
            total = 0.0
            for k, part in enumerate(parts):
                total = total + _times(np.atleast_2d(part), self._projection[k * ng:(k + 1) * ng])
            return total

        if self.rigid:
            root_pitch = theta[:, 0] if theta.ndim == 2 else theta
            moment_flap, moment_lag, _ = self._bending(
                (np.sin(root_pitch), np.cos(root_pitch)), q[:, nb], q[:, 0]
            )
            out[:, :nb] = project(lag_force, lag_slope_term)
            out[:, nb:] = project(flap_force, flap_slope_term)
            out[:, 0] += moment_lag
            out[:, 1] += moment_flap
            return out[0] if single else out

        pitch_sin_cos = _sin_cos(structural_pitch) if nt else (np.sin(theta), np.cos(theta))
        if self._axes:
            # Principal bending axes at R̄θ + φ (the seed's approximate coupling parameter).
            axes_angle = self.coupling * theta + (phi if nt else 0.0)
            axes_sin_cos = _sin_cos(np.asarray(axes_angle)) if nt else (
                np.sin(axes_angle), np.cos(axes_angle))
            moment_flap, moment_lag, energy_rate = self._bending(axes_sin_cos, w2, v2, 1.0)
        else:
            moment_flap, moment_lag, energy_rate = self._bending(pitch_sin_cos, w2, v2)
        out[:, :nb] = project(lag_force, lag_slope_term, moment_lag)
        out[:, nb:2 * nb] = project(flap_force, flap_slope_term, moment_flap)
        if nt:
            ss, cs = pitch_sin_cos
            torque = self.propeller * ss * cs + energy_rate - moment_aero
            if accelerating:
                torque = torque + self.polar_inertia * phidd
            out[:, 2 * nb:] = (
                _times(np.atleast_2d(torque), self._twist_projection[:ng])
                + _times(np.atleast_2d(self.torsion_stiffness * phi1), self._twist_projection[ng:])
            )
        return out[0] if single else out

    def inflow_residual(self, q, theta, inflow):
        """Momentum-theory inflow balance at pitch θ + φ(0.75) (see :mod:`hingeless.inflow`)."""
        q = np.asarray(q)
        pitch_75 = theta + (q[..., 2 * self.nb:] @ self.basis.twist_75 if self.nt else 0.0)
        return inflow_residual(
            inflow, pitch_75, self.blade.solidity, self.blade.lift_slope, self.thrust_factor
        )

    def initial_inflow(self, theta: float) -> float:
        """Closed-form inflow of the undeformed blade at pitch θ [ΩR] (0 in vacuo)."""
        if not self.has_aero:
            return 0.0
        return float(
            uniform_inflow(theta, self.blade.solidity, self.blade.lift_slope, self.thrust_factor)
        )

    # ------------------------------------------------------------------ derivatives
    def _inflow_row(self, q, theta, inflow):
        """Last equation of the static problem: the inflow balance, or λ = 0 in vacuo."""
        return self.inflow_residual(q, theta, inflow) if self.has_aero else inflow

    def static_residual(self, q, theta, inflow):
        """Residual of the static problem in z = (q, λ): (R(q, 0, 0), inflow balance)."""
        rows = self.residual(q, theta=theta, inflow=inflow)
        return np.append(rows, self._inflow_row(q, theta, inflow))

    def static_jacobian(self, q, theta, inflow):
        """Residual and Jacobian of the static problem in the unknowns z = (q, λ).

        Returns
        -------
        residual : ndarray, shape (n + 1,)
            (R(q, 0, 0), inflow balance); the inflow row is λ itself in vacuo.
        jacobian : ndarray, shape (n + 1, n + 1)
            Exact (complex-step) derivatives.
        """
        n = self.size
        h = COMPLEX_STEP
        eye = np.eye(n + 1) * (1j * h)
        z = np.concatenate([q, [inflow]]) + eye  # row k perturbs unknown k
        qs, lams = z[:, :n], z[:, n]
        rows = self.residual(qs, theta=theta, inflow=lams)
        full = np.concatenate([rows, self._inflow_row(qs, theta, lams)[:, None]], axis=1)
        jac = full.imag.T / h
        return full[0].real, jac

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
            Also return ∂R/∂λ, from the same batch as K (one more row).

        Returns
        -------
        mass, damping, stiffness : ndarray, shape (n, n)
            :math:`\\partial R/\\partial\\ddot q`, :math:`\\partial R/\\partial\\dot q`,
            :math:`\\partial R/\\partial q` at :math:`\\dot q = \\ddot q = 0`.
        inflow_column : ndarray, shape (n,)
            :math:`\\partial R/\\partial\\lambda`, only with ``with_inflow``.
        """
        n = self.size
        h = COMPLEX_STEP
        q = np.asarray(q, dtype=float)
        eye = np.eye(n) * (1j * h)
        # Three evaluations, each perturbing one argument; the unperturbed ones are shared by
        # the whole batch (broadcast), so each costs about one batch of n.
        if with_inflow:
            qs = np.vstack([q + eye, q + 0j])
            lams = np.append(np.full(n, inflow + 0j), inflow + 1j * h)
            rows = self.residual(qs, theta=theta, inflow=lams).imag / h
            stiffness, inflow_column = rows[:n].T, rows[n]
        else:
            stiffness = self.residual(q + eye, theta=theta, inflow=inflow).imag.T / h
        # R is a quadratic polynomial in q̇ (docs/theory.md §11), so the central difference
        # with a unit step is exact: the even part cancels, in cheaper real arithmetic.
        unit = np.eye(n)
        rows = self.residual(q, np.vstack([unit, -unit]), theta=theta, inflow=inflow)
        damping = 0.5 * (rows[:n] - rows[n:]).T
        mass, _ = self.mass_and_force(q, None, theta=theta, inflow=inflow)
        if with_inflow:
            return mass, damping, stiffness, inflow_column
        return mass, damping, stiffness

    def mass_and_force(self, q, qd=None, *, theta, inflow):
        """M(q, q̇) = ∂R/∂q̈ and R(q, q̇, 0), from one real batch of n + 1 rows.

        R is linear in q̈, so column k of M is R(q, q̇, e_k) − R(q, q̇, 0), exact up to the
        rounding of the q̈-free part (relative 1e-16); no complex step is needed.
        """
        n = self.size
        unit = np.vstack([np.eye(n), np.zeros(n)])
        rows = self.residual(q, qd, unit, theta=theta, inflow=inflow)
        return (rows[:n] - rows[n]).T, rows[n]

    def static_jacobian_from(self, stiffness, inflow_column, q, theta, inflow):
        """The static Jacobian in z = (q, λ) assembled from K and ∂R/∂λ of a linearization."""
        n = self.size
        jac = np.empty((n + 1, n + 1))
        jac[:n, :n] = stiffness
        jac[:n, n] = inflow_column
        h = COMPLEX_STEP
        z = np.concatenate([q, [inflow]]) + np.eye(n + 1) * (1j * h)
        jac[n] = self._inflow_row(z[:, :n], theta, z[:, n]).imag / h
        return jac

    # ------------------------------------------------------------------ outputs
    def tip(self, q):
        """Tip lag v, flap w [R] and elastic twist φ [rad] (seed Eq. 14) of coordinates q."""
        q = np.asarray(q)
        b = self.basis
        v = q[..., :self.nb] @ b.tip_bending
        w = q[..., self.nb:2 * self.nb] @ b.tip_bending
        phi = q[..., 2 * self.nb:] @ b.tip_twist if self.nt else np.zeros_like(v)
        return w, v, phi
