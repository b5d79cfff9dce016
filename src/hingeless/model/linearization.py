"""The residual's exact derivatives: the one residual on forward-mode jets, and what is read
from them.

:class:`JetDerivatives` is the part of :class:`hingeless.model.equations.BladeEquations`
that evaluates the residual's single assembly (``BladeEquations._rows``) on jets
(:mod:`hingeless.model.jets`) and reads its derivatives off the blocks:
:meth:`~JetDerivatives.jet_rows` (one pass, with a memory check before it starts),
:meth:`~JetDerivatives.linearization` (R, K, ∂R/∂λ, ∂R/∂θ, C and M of P operating points,
exact to rounding), the thrust coefficient's derivatives from the same pass, the static
Jacobians of Newton and of the continuation, and the mass matrix of the time integration.
Nothing here writes physics: every number comes from ``_rows``, so a term added there
reaches every derivative by itself (docs/theory.md §11). It is a base class of
``BladeEquations`` so that these stay methods of the equations where their callers use
them; it reads the equations' ``_rows``, ``_jet_fields``, ``size``, ``nb``, ``nt``,
``basis``, their constants and the inflow row (``_inflow_row``,
``_inflow_row_derivatives``).
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np

from .. import resources
from .fields import jet_hub
from .jets import Jet

__all__ = ["JetDerivatives", "Linearization", "Thrust"]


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


@functools.lru_cache(maxsize=None)
def _block_widths(bending: int, torsion: int) -> dict:
    """:attr:`JetDerivatives.block_widths` of N = ``bending``, N_t = ``torsion`` (made once;
    read only)."""
    widths = dict.fromkeys(("qv", "qw", "dv", "dw", "av", "aw"), bending)
    widths.update(dict.fromkeys(("qf", "df", "af"), torsion))
    return {**widths, **dict.fromkeys(("lam", "lamd", "th", "hx", "hy", "vx", "vy"), 1)}


_DIRECTION_BLOCKS = {kind: (kind + "v", kind + "w", kind + "f") for kind in "qda"}

SEEDED_PASS_BYTES = 7
"""A seeded jet pass of D directions (:meth:`JetDerivatives.directional_derivatives`, the
eigenvalues' slopes) holds about this many times :func:`hingeless.resources.jet_bytes` of
D directions at its peak: complex values (twice the bytes) and every field's block (P, D,
G) from the start (the coordinates' blocks of a linearization are (1, N, G) tables):
tracemalloc 6.1–6.8 × on the soft-in-plane example resampled onto 30, 300 and 700 stations,
D = 2 to 74, 1 to 4 points (2026-12-24; 7.0–7.8 × of the estimate of 26 arrays before
:data:`~hingeless.resources.LIVE_ARRAYS` became 30), rounded up; the estimate of its memory
check [-]."""


class JetDerivatives:
    """The residual's exact first derivatives from jet passes, methods of
    :class:`hingeless.model.equations.BladeEquations` (its base class; see the module's
    docstring for what it reads of the equations)."""

    def _direction_blocks(self, kind: str) -> tuple:
        """The derivative blocks of the coordinates (``kind`` ``"q"``), their rates
        (``"d"``) or accelerations (``"a"``): lag, flap and, with torsion, torsion."""
        return _DIRECTION_BLOCKS[kind][:3 if self.nt else 2]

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
        acceleration = self._direction_blocks("a")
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
                 shear=False, hub_velocity=None, seeds=None):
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
        seeds : dict, optional
            Per block name a (P or 1, D, width) array: D directions, row d of each
            block's array direction d's components in that block's coordinates (the
            blocks ``"qv"``, ``"qw"``, ``"qf"``, their rates and accelerations, ``"lam"``,
            ``"lamd"``), carried together as the one block ``"seed"`` instead of one
            direction per coordinate (:meth:`directional_derivatives`). With seeds, q, θ
            and λ may be complex (a complex step along a path).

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
        kind = float if seeds is None else complex  # complex values: seeded passes only
        q = np.atleast_2d(np.asarray(q, dtype=kind))
        P = q.shape[0]
        self._check_memory(P, blocks, seeds)
        theta = np.broadcast_to(np.asarray(theta, dtype=kind), (P,))[:, None]
        inflow = np.broadcast_to(np.asarray(inflow, dtype=kind), (P,))[:, None]
        one = np.ones((1, 1, 1))
        seeded = {} if seeds is None else seeds
        theta = Jet(theta, {"th": one} if "th" in blocks else {})
        lam, lamd = ("seed", "seed") if seeds is not None else ("lam", "lamd")
        inflow = Jet(inflow, {lam: seeded.get("lam", one)} if "lam" in blocks else {})
        inflow_rate = (Jet(np.zeros((P, 1)), {lamd: seeded.get("lamd", one)})
                       if "lamd" in blocks else None)
        hub = jet_hub(hub, blocks, P)
        hub_velocity = jet_hub(hub_velocity, blocks, P, ("vx", "vy"))
        if qd is not None:
            qd = np.atleast_2d(np.asarray(qd, dtype=float))
        fields = self._jet_fields(q, qd, blocks, seeds)
        rate_blocks = any(key in blocks for key in ("dv", "dw", "df"))
        acceleration_blocks = any(key in blocks for key in ("av", "aw", "af"))
        return self._rows(fields, theta, inflow, moving=qd is not None or rate_blocks,
                          accelerating=acceleration_blocks, thrust=thrust, hub=hub,
                          shear=shear, inflow_rate=inflow_rate, hub_velocity=hub_velocity)

    def directional_derivatives(self, q, theta, inflow, seeds, *, thrust=False):
        """The residual's (and the thrust's) derivatives along D given directions, one
        seeded jet pass (docs/theory.md §20.3).

        Each direction d has a component in each of the blocks of ``seeds`` (coordinates,
        rates, accelerations, λ, λ̇, all at q̇ = q̈ = λ̇ = 0); the derivative along it is
        Σ_blocks ∂R/∂(block) · d_block. The values may be complex: q + i h t_q,
        θ + i h, λ + i h t_λ (h ≈ 1e-30) make the imaginary parts, divided by h, the
        derivatives of these directional derivatives along the path (q, λ)(θ) with
        tangent t (the complex step: every operation of the residual is analytic there).

        Parameters
        ----------
        q : array_like, shape (P, n)
            Coordinates, real or complex [-].
        theta, inflow : array_like, shape (P,)
            Pitch [rad] and inflow [ΩR], real or complex.
        seeds : dict
            Block name (``"qv"``, ``"qw"``, ``"qf"``, ``"dv"``, ..., ``"av"``, ...,
            ``"lam"``, ``"lamd"``) → (P or 1, D, width) real directions in its
            coordinates (``"lamd"``: the inflow rate of Greenberg's apparent mass).
        thrust : bool
            Also the thrust coefficient's derivatives.

        Returns
        -------
        rows : ndarray, shape (P, D, n)
            Σ ∂R/∂(block) · d of each direction (complex with complex values).
        thrust : ndarray, shape (P, D), or None
            The same of C_T (with ``thrust``; zeros in vacuo).
        """
        keys = set(seeds)
        q = np.atleast_2d(q)
        P, D = q.shape[0], next(iter(seeds.values())).shape[1]
        rows = self.jet_rows(q, theta, inflow, blocks=keys, thrust=thrust, seeds=seeds)
        if thrust:
            rows, integral = rows
        out = np.zeros((P, D, self.size), dtype=complex)
        start = 0
        for r in rows:
            for a in r.blocks.values():
                out[:, :, start:start + r.width] += a
            start += r.width
        if not thrust:
            return out, None
        total = np.zeros((P, D), dtype=complex)
        if isinstance(integral, Jet):
            for a in integral.blocks.values():
                total += a[..., 0]
        scale = self.thrust_scale
        return out, total * (np.reshape(scale, (-1, 1)) if np.ndim(scale) else scale)

    def jet_bytes(self, points: int = 1, blocks=None) -> int:
        """Estimated peak memory of one jet pass of ``points`` operating points carrying
        ``blocks`` (default: a linearization with ∂/∂θ, D = 3n + 2 directions)
        (:func:`hingeless.resources.jet_bytes`) [bytes]."""
        if blocks is None:
            directions = 3 * self.size + 2
        else:
            widths = _block_widths(self.nb, self.nt)
            directions = sum(widths[key] for key in blocks)
        return resources.jet_bytes(points, self.basis.x.size, directions)

    @property
    def block_widths(self) -> dict:
        """The number of directions D of each derivative block (:mod:`hingeless.model.jets`):
        N for the lag and flap coordinates, rates, accelerations, N_t for the torsion's, 1
        for λ, λ̇, θ, the hub's a_X, a_Y and its v_X, v_Y."""
        return dict(_block_widths(self.nb, self.nt))

    def _check_memory(self, points, blocks, seeds=None):
        """Stop a jet pass that would not fit in memory, before it starts
        (:func:`hingeless.resources.check_memory`); a seeded pass by the seeds' D
        directions (:data:`SEEDED_PASS_BYTES`)."""
        if seeds is None:
            needed = self.jet_bytes(points, blocks)
        else:
            directions = next(iter(seeds.values())).shape[1]
            needed = SEEDED_PASS_BYTES * resources.jet_bytes(points, self.basis.x.size,
                                                            directions)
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
        widths = _block_widths(self.nb, self.nt)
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
        widths = _block_widths(self.nb, self.nt)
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
        coordinate = self._direction_blocks("q")
        rate = self._direction_blocks("d")
        acceleration = self._direction_blocks("a")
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
        coordinate = self._direction_blocks("q")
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
        acceleration = self._direction_blocks("a")
        q = np.asarray(q, dtype=float)
        rows = self.jet_rows(q[None], theta, inflow,
                             None if qd is None else np.asarray(qd, dtype=float)[None],
                             blocks=set(acceleration))
        force = np.concatenate([r.value[0] for r in rows])
        return self._jet_matrix(rows, acceleration, 1)[0], force

    def mass_and_stiffness(self, q, theta, inflow):
        """M = ∂R/∂q̈ and K = ∂R/∂q of P points at q̇ = q̈ = 0, from one jet pass that
        carries those derivative blocks only (:meth:`linearization`'s M and K, bit for bit:
        each block is its own arithmetic; about half the pass).

        Parameters
        ----------
        q : array_like, shape (P, n)
            Coordinates [-].
        theta, inflow : float or array_like, shape (P,)
            Pitch [rad] and inflow [ΩR], held fixed.

        Returns
        -------
        mass, stiffness : ndarray, shape (P, n, n)
        """
        coordinate = self._direction_blocks("q")
        acceleration = self._direction_blocks("a")
        q = np.atleast_2d(np.asarray(q, dtype=float))
        rows = self.jet_rows(q, theta, inflow, blocks=set(coordinate + acceleration))
        P = q.shape[0]
        return self._jet_matrix(rows, acceleration, P), self._jet_matrix(rows, coordinate, P)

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
