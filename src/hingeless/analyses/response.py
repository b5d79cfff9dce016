"""Nonlinear time response of the blade about its equilibrium.

The equations of motion are the residual of :class:`hingeless.model.equations.BladeEquations`,
the same function the equilibrium and the linearization use,

.. math:: R(q, \\dot q, \\ddot q;\\ \\theta, \\lambda) = 0 .

R is exactly linear in the accelerations, :math:`R = R(q, \\dot q, 0) + M(q, \\dot q)\\,\\ddot q`,
and :math:`M` is obtained from one batched real evaluation of R (rows :math:`\\ddot q = e_k`
minus the row :math:`\\ddot q = 0`). The first-order system in the state
:math:`x = (q, \\dot q)` is

.. math:: \\dot x = \\big(\\dot q,\\; -M^{-1}R(q, \\dot q, 0)\\big),

integrated for the deviation :math:`y = x - x_{eq}` from the Newton equilibrium (so that the
relative tolerance applies to the motion, not to the steady deflection). The default
integrator (Radau IIA, :mod:`hingeless.analyses.integrator`) takes the implicit form
:math:`F(x, \\dot x) = (\\dot q - v,\\ R(q, v, \\dot v)) = 0` instead, with
:math:`\\partial F/\\partial\\dot x = \\mathrm{diag}(I, M)` and
:math:`\\partial F/\\partial x = [[0, -I], [\\partial R/\\partial q,\\,
\\partial R/\\partial\\dot q]]`, so that an evaluation is one plain residual pass (no M, no
solve); scipy's integrators take the explicit form with its exact Jacobian
:math:`[[0, I], [-M^{-1}\\partial R/\\partial q,\\, -M^{-1}\\partial R/\\partial\\dot q]]`.
Both Jacobians are the complex-step derivatives of the same residual at the current state
and its acceleration. The collective pitch θ is held at its equilibrium
value; the uniform inflow λ follows the option ``inflow_dynamics`` (docs/theory.md §8.4):

* ``"frozen"`` (default): λ held at its equilibrium value λ₀, as in the linearization;
* ``"dynamic"``: λ is one more state, with the Pitt–Peters equation
  :math:`m_a\\dot\\lambda = [C_T(q, \\dot q, \\ddot q, \\lambda) - C_{T0}]
  - [2\\lambda|\\lambda| - 2\\lambda_0|\\lambda_0|]`, C_T the strip-theory thrust of the same
  residual pass (:meth:`~hingeless.model.equations.BladeEquations.residual_and_thrust`) and
  C_T0 its value at the equilibrium; q̈ enters C_T linearly (Greenberg's apparent mass), so
  the system's mass matrix is block lower-triangular, [[M, 0], [−∂C_T/∂q̈, m_a]];
* ``"quasi-static"``: the same balance with m_a = 0, an index-1 algebraic equation: with
  the default Radau λ is an algebraic state of the implicit form; with scipy's integrators
  it is solved at every evaluation (chord Newton from the last λ). The samples stay (q, q̇).

Time is the azimuth ψ = Ωt [rad]; one revolution is 2π. Deflections are divided by R, the
twist is in rad. See ``docs/response.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np
from scipy.integrate import BDF, LSODA, Radau
from scipy.linalg import expm
from scipy.optimize import brentq

from ..model.equations import COMPLEX_STEP, BladeEquations
from ..model.inflow import momentum_thrust
from .equilibrium import Equilibrium
from ..errors import ParameterError
from . import linear
from .integrator import ImplicitRadau
from .linear import (InflowCoupling, inflow_coupling, lowest_block_mode,
                     quasi_static_matrices, state_matrix)
from ..validation import check_disturbance, check_theta, validity_problems

__all__ = [
    "AMPLITUDE_BOUND",
    "DEFAULT_DISTURBANCE",
    "INFLOW_DISTURBANCE",
    "INTEGRATORS",
    "SAMPLES_PER_REVOLUTION",
    "TIP_DISTURBANCES",
    "DampedSinusoids",
    "Response",
    "SimulationInterrupted",
    "disturbance_names",
    "disturbance_state",
    "fit_damped_sinusoids",
    "jacobi_integral",
    "simulate",
    "simulate_equations",
]

TWO_PI = 2.0 * math.pi

SAMPLES_PER_REVOLUTION = 36
"""Default output samples per revolution (every 10° of azimuth) [-]."""

MIN_SAMPLES_PER_REVOLUTION = 20
"""Fewest output samples per revolution allowed [-]."""

MAX_SAMPLES_PER_REVOLUTION = 3600
"""Most output samples per revolution allowed (one every 0.1° of azimuth) [-]."""

MAX_INFLOW_ITERATIONS = 50
"""Most chord-Newton iterations of the quasi-static inflow balance per evaluation [-]."""

MAX_SAMPLES = 2_000_000
"""Most output samples of one run (duration times samples per revolution) [-]."""

AMPLITUDE_BOUND = 0.1
"""Default bound on the tip deviation from the equilibrium: |Δw|, |Δv| [R] or |Δφ| [rad].

The moderate-deflection model (docs/theory.md, §1) is not meant beyond it; a growing
response stops there."""

DEFAULT_DISTURBANCE = {"tip_lag": 1e-3}
"""Disturbance used when none is given: the tip lagged forward by 0.001 R."""

INTEGRATORS = {"Radau": ImplicitRadau, "scipy-Radau": Radau, "BDF": BDF, "LSODA": LSODA}
"""Stiffness-aware integrators by name. ``"Radau"`` (implicit Runge-Kutta, order 5,
L-stable), the default, is :class:`hingeless.analyses.integrator.ImplicitRadau` on the
implicit equations R(q, q̇, q̈) = 0 (no M⁻¹ per evaluation; a quasi-static λ is an
algebraic state of it); ``"scipy-Radau"`` is
``scipy.integrate.Radau`` on the explicit right-hand side, the same method (the reference
of the implicit one); BDF and LSODA are scipy's. Radau keeps lightly damped oscillations
with few steps, where BDF of order > 2 needs many more (measured in docs/response.md)."""

TIP_DISTURBANCES = {
    "tip_lag": ("lag", "displacement"),
    "tip_flap": ("flap", "displacement"),
    "tip_twist": ("torsion", "displacement"),
    "tip_lag_velocity": ("lag", "velocity"),
    "tip_flap_velocity": ("flap", "velocity"),
    "tip_twist_velocity": ("torsion", "velocity"),
}
"""Disturbances of the tip: direction and whether it is a displacement or a velocity.

A tip disturbance has the shape of the first mode of its direction alone (the lowest
eigenvector of that direction's block of M⁻¹K at the equilibrium), scaled so that the tip
value (w, v [R] or φ [rad]; velocities per unit ψ) equals the given number; the other
directions start at their equilibrium values."""

INFLOW_DISTURBANCE = "inflow"
"""Name of the disturbance of the inflow state (``inflow_dynamics = "dynamic"`` only): the
initial δλ [ΩR]."""

_VELOCITY_SUFFIX = "_velocity"


# --------------------------------------------------------------------------- results


@dataclass(frozen=True)
class Response:
    """Time response of the blade about an equilibrium.

    Attributes
    ----------
    time : ndarray, shape (k,)
        Azimuth ψ = Ωt of each sample, from 0 [rad].
    coordinates : ndarray, shape (k, n)
        Generalized coordinates q(ψ) (lag V_j, flap W_j, torsion Φ_j) [-].
    velocities : ndarray, shape (k, n)
        Their rates dq/dψ [-].
    tip_flap, tip_lag : ndarray, shape (k,)
        Tip flap w (up) and lag v (toward the leading edge) [R], equilibrium included.
    tip_twist : ndarray, shape (k,)
        Tip elastic twist φ, nose up [rad], equilibrium included.
    equilibrium : Equilibrium
        The Newton equilibrium the motion starts from and is disturbed about.
    disturbance : dict
        The disturbance, name → value (see :func:`disturbance_names`).
    success : bool
        True when the integrator worked to the end of the run: the requested duration, or
        the amplitude bound (then ``reached_bound`` is True). False when it failed; the
        samples computed before the failure are kept.
    message : str
        What happened, in one sentence.
    reached_bound : bool
        True when the tip deviation reached ``amplitude_bound`` and the run stopped there
        (a growing response).
    amplitude_bound : float
        Bound on max(|Δw|, |Δv|, |Δφ|) at the tip [R, rad].
    linearized : bool
        True for the response of the linearized equations (matrix exponential).
    method : str
        Integrator name (``"expm"`` for the linearized response).
    rtol, atol : float
        Tolerances of the integrator on the deviation from the equilibrium [-].
    evaluations : int
        Batched residual passes (of the implicit Radau; right-hand sides of scipy's
        integrators) [-].
    steps : int
        Integrator steps [-].
    duration : float
        Requested duration [revolutions].
    coordinate_names : tuple of str
        Names of the coordinates.
    case : Case or None
        The case simulated, when known.
    inflow_history : ndarray, shape (k,), or None
        Uniform inflow λ(ψ), equilibrium included [ΩR], when it responds
        (``inflow_dynamics`` ``"dynamic"``: the state; ``"quasi-static"``: the balance solved
        at each sample); None when it is frozen at :attr:`inflow`.
    inflow_dynamics : str
        The option the run used: ``"frozen"``, ``"quasi-static"`` or ``"dynamic"``.
    interrupted : bool
        True when a KeyboardInterrupt stopped the run (``success`` is then False and the
        samples are those computed before it; see :class:`SimulationInterrupted`).
    """

    time: np.ndarray = field(repr=False)
    coordinates: np.ndarray = field(repr=False)
    velocities: np.ndarray = field(repr=False)
    tip_flap: np.ndarray = field(repr=False)
    tip_lag: np.ndarray = field(repr=False)
    tip_twist: np.ndarray = field(repr=False)
    equilibrium: Equilibrium = field(repr=False)
    disturbance: dict
    success: bool
    message: str
    reached_bound: bool
    amplitude_bound: float
    linearized: bool
    method: str
    rtol: float
    atol: float
    evaluations: int
    steps: int
    duration: float
    coordinate_names: tuple = field(repr=False, default=())
    case: Any = field(repr=False, default=None)
    inflow_history: np.ndarray | None = field(repr=False, default=None)
    inflow_dynamics: str = "frozen"
    interrupted: bool = False

    @property
    def theta(self) -> float:
        """Collective pitch [rad]."""
        return self.equilibrium.theta

    @property
    def inflow(self) -> float:
        """Uniform inflow of the equilibrium [ΩR] (held there when frozen; see
        :attr:`inflow_history` otherwise)."""
        return self.equilibrium.inflow

    @property
    def revolutions(self) -> np.ndarray:
        """Time in revolutions, ψ/2π [-]."""
        return self.time / TWO_PI

    @property
    def end(self) -> float:
        """Azimuth of the last sample [rad]."""
        return float(self.time[-1])

    def tip(self) -> dict:
        """Tip histories ``{"w", "v", "phi"}`` [R, R, rad]."""
        return {"w": self.tip_flap, "v": self.tip_lag, "phi": self.tip_twist}

    def tip_deviation(self) -> dict:
        """Tip histories minus the equilibrium ``{"w", "v", "phi"}`` [R, R, rad]."""
        eq = self.equilibrium
        return {"w": self.tip_flap - eq.tip_flap, "v": self.tip_lag - eq.tip_lag,
                "phi": self.tip_twist - eq.tip_twist}

    def to_dict(self) -> dict:
        """The ``simulate --json`` record: ``time`` [rad], the tip histories ``tip_flap``,
        ``tip_lag`` [R], ``tip_twist`` [rad], the ``equilibrium`` (its ``tip_flap``,
        ``tip_lag``, ``tip_twist`` and ``induced_inflow`` [ΩR]), status; with a responding
        inflow also ``"induced_inflow"`` (λ(ψ) [ΩR]) and ``"inflow_dynamics"``."""
        eq = self.equilibrium
        record = {
            "time": self.time.tolist(),
            "tip_flap": self.tip_flap.tolist(), "tip_lag": self.tip_lag.tolist(),
            "tip_twist": self.tip_twist.tolist(),
            "equilibrium": {"tip_flap": eq.tip_flap, "tip_lag": eq.tip_lag,
                            "tip_twist": eq.tip_twist, "induced_inflow": eq.inflow},
            "success": bool(self.success),
            "message": self.message,
            "outside_validity": self.outside_validity,
        }
        if self.inflow_history is not None:
            record["induced_inflow"] = self.inflow_history.tolist()
            record["inflow_dynamics"] = self.inflow_dynamics
        return record

    @property
    def outside_validity(self) -> bool:
        """The equilibrium lies beyond the model's range of validity
        (:data:`hingeless.validation.VALIDITY_LIMITS`)."""
        eq = self.equilibrium
        return bool(validity_problems(eq.tip_flap, eq.tip_lag, eq.tip_twist))

    def to_dataset(self):
        """The response as an :class:`xarray.Dataset` (dimensions ``time``, ``coordinate``).

        Units are in each variable's ``units`` attribute; the run's settings, status and the
        case (TOML text) are in the dataset's attributes. NetCDF has no boolean type, so the
        flags are stored as 0/1 integers.
        """
        import xarray as xr

        from .. import __version__

        eq = self.equilibrium
        names = list(self.coordinate_names) or [f"q{k + 1}" for k in
                                                range(self.coordinates.shape[1])]
        data = {
            "tip_flap": ("time", self.tip_flap, {"units": "R", "long_name": "tip flap w, up"}),
            "tip_lag": ("time", self.tip_lag,
                        {"units": "R", "long_name": "tip lag v, toward the leading edge"}),
            "tip_twist": ("time", self.tip_twist,
                          {"units": "rad", "long_name": "tip elastic twist phi, nose up"}),
            "q": (("time", "coordinate"), self.coordinates,
                  {"units": "1", "long_name": "generalized coordinates"}),
            "qdot": (("time", "coordinate"), self.velocities,
                     {"units": "1/rad", "long_name": "rates of the coordinates, d/dpsi"}),
            "q_equilibrium": ("coordinate", np.asarray(eq.coordinates),
                              {"units": "1", "long_name": "equilibrium coordinates"}),
        }
        if self.inflow_history is not None:
            data["induced_inflow"] = ("time", self.inflow_history,
                              {"units": "Omega R", "long_name": "uniform induced inflow lambda, "
                               f"positive down ({self.inflow_dynamics})"})
        attrs = {
            "title": "hingeless time response" + (" (linearized)" if self.linearized else ""),
            "theta": self.theta, "theta_units": "rad",
            "equilibrium_induced_inflow": self.inflow,
            "equilibrium_induced_inflow_units": "Omega R (held fixed)"
            if self.inflow_history is None else "Omega R",
            "inflow_dynamics": self.inflow_dynamics,
            "equilibrium_tip_flap": eq.tip_flap, "equilibrium_tip_lag": eq.tip_lag,
            "equilibrium_tip_twist": eq.tip_twist,
            "disturbance": ", ".join(f"{k}={v:g}" for k, v in self.disturbance.items()),
            "success": int(self.success), "reached_bound": int(self.reached_bound),
            "linearized": int(self.linearized), "message": self.message,
            "outside_validity": int(self.outside_validity),
            "amplitude_bound": self.amplitude_bound, "method": self.method,
            "rtol": self.rtol, "atol": self.atol, "evaluations": self.evaluations,
            "steps": self.steps, "duration_revolutions": self.duration,
            "hingeless_version": __version__,
        }
        if self.case is not None:
            attrs["case_name"] = self.case.name
            attrs["case_toml"] = self.case.to_toml()
        return xr.Dataset(
            {name: (dims, values, meta) for name, (dims, values, meta) in data.items()},
            coords={
                "time": ("time", self.time, {"units": "rad", "long_name": "azimuth psi = Omega t"}),
                "coordinate": ("coordinate", names),
            },
            attrs=attrs,
        )

    def to_dataframe(self):
        """Tip histories and coordinates as a :class:`pandas.DataFrame` indexed by ψ [rad].

        Columns ``tip_flap``, ``tip_lag`` [R], ``tip_twist`` [rad], ``induced_inflow`` [ΩR]
        (only when it responds), then one column per generalized coordinate.
        """
        import pandas as pd

        columns = {"tip_flap": self.tip_flap, "tip_lag": self.tip_lag,
                   "tip_twist": self.tip_twist}
        if self.inflow_history is not None:
            columns["induced_inflow"] = self.inflow_history
        frame = pd.DataFrame(columns, index=pd.Index(self.time, name="time"))
        names = list(self.coordinate_names) or [f"q{k + 1}" for k in
                                                range(self.coordinates.shape[1])]
        for k, name in enumerate(names):
            frame[name] = self.coordinates[:, k]
        return frame

    def to_netcdf(self, path) -> None:
        """Write :meth:`to_dataset` to a NetCDF-4 file (h5netcdf engine)."""
        self.to_dataset().to_netcdf(path, engine="h5netcdf")

    def to_csv(self, path) -> None:
        """Write :meth:`to_dataframe` as CSV (first column ``time`` [rad])."""
        self.to_dataframe().to_csv(path, float_format="%.12g")


class SimulationInterrupted(KeyboardInterrupt):
    """A KeyboardInterrupt (Ctrl-C) during the integration, carrying what was computed.

    Raised by :func:`simulate` and :func:`simulate_equations` instead of a bare
    KeyboardInterrupt once the integration has started; ``except KeyboardInterrupt`` still
    catches it.

    Attributes
    ----------
    response : Response
        The samples up to the interrupt (``interrupted`` True, ``success`` False, the
        message naming the azimuth reached).
    """

    def __init__(self, response: Response):
        super().__init__(response.message)
        self.response = response


# --------------------------------------------------------------------------- disturbances


def disturbance_names(equations: BladeEquations) -> list[str]:
    """The disturbance names allowed for these equations.

    The tip disturbances of :data:`TIP_DISTURBANCES` (``tip_twist`` only with elastic
    torsion), then one modal amplitude per generalized coordinate (``V1``, ``W1``,
    ``PHI1``, ...; ``zeta``, ``beta`` for the rigid blade), each also with the suffix
    ``_velocity`` for its rate.
    """
    names = [name for name, (direction, _) in TIP_DISTURBANCES.items()
             if direction != "torsion" or equations.nt]
    names += list(equations.coordinate_names)
    names += [name + _VELOCITY_SUFFIX for name in equations.coordinate_names]
    if has_inflow_state(equations):
        names.append(INFLOW_DISTURBANCE)
    return names


def has_inflow_state(equations: BladeEquations) -> bool:
    """True when the time response carries the inflow λ as a state
    (``inflow_dynamics = "dynamic"``)."""
    return equations.options.inflow_dynamics == "dynamic"


def _allowed_text(equations: BladeEquations) -> str:
    tips = [n for n in disturbance_names(equations) if n.startswith("tip_")]
    coords = list(equations.coordinate_names)
    if len(coords) > 2:
        modal = f"{coords[0]}..{coords[-1]}"
    else:
        modal = ", ".join(coords)
    text = ", ".join(tips) + f", or a modal amplitude {modal} (each also with _velocity)"
    if has_inflow_state(equations):
        text += f", or {INFLOW_DISTURBANCE} [Omega R]"
    return text


def _direction_mode(equations, mass, stiffness, direction):
    """Lowest eigenvector of one direction's block of M⁻¹K, tip value 1."""
    index = np.flatnonzero(equations.directions == direction)
    vector = lowest_block_mode(mass, stiffness, index)[1]
    tip_shape = equations.basis.tip_twist if direction == "torsion" \
        else equations.basis.tip_bending
    return index, vector / float(vector @ tip_shape)


def disturbance_state(equations: BladeEquations, equilibrium: Equilibrium,
                      disturbance: Mapping[str, float], *, mass=None,
                      stiffness=None) -> np.ndarray:
    """Initial deviation y₀ = (Δq, Δq̇) from the equilibrium for a disturbance.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
        The state disturbed.
    disturbance : mapping of str to float
        Name → value; the contributions add. Names as in :func:`disturbance_names`:
        ``tip_lag``, ``tip_flap`` [R], ``tip_twist`` [rad] (first-mode shape of that
        direction, see :data:`TIP_DISTURBANCES`), their ``_velocity`` forms [R/rad, 1]
        per unit ψ, and modal amplitudes ``V1``, ``W2``, ``PHI1``... [-] and their rates.
    mass, stiffness : ndarray, optional
        M and K of the linearization at the equilibrium (computed when not given).

    Returns
    -------
    ndarray, shape (2n,), or (2n + 1,) with the inflow state
        (Δq, Δq̇), and Δλ last when ``inflow_dynamics = "dynamic"`` (the disturbance
        ``inflow`` [ΩR]).

    Raises
    ------
    ParameterError
        For an unknown name or a value that is not a finite number.
    """
    n = equations.size
    state = np.zeros(2 * n + (1 if has_inflow_state(equations) else 0))
    if not disturbance:
        return state
    allowed = disturbance_names(equations)
    modes = {}
    for name, value in disturbance.items():
        if name not in allowed:
            raise ParameterError(
                f"unknown disturbance {name!r}; allowed: {_allowed_text(equations)}"
            )
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating,
                                                             np.integer)) \
                or not math.isfinite(float(value)):
            raise ParameterError(
                f"disturbance {name} must be a finite number, got {value!r}"
            )
        value = float(value)
        if name == INFLOW_DISTURBANCE:
            state[2 * n] += value
        elif name in TIP_DISTURBANCES:
            direction, kind = TIP_DISTURBANCES[name]
            if direction not in modes:
                if mass is None or stiffness is None:
                    mass, _, stiffness = equations.linearize(
                        equilibrium.coordinates, equilibrium.theta, equilibrium.inflow)
                modes[direction] = _direction_mode(equations, mass, stiffness, direction)
            index, shape = modes[direction]
            offset = n if kind == "velocity" else 0
            state[offset + index] += value * shape
        else:
            velocity = name.endswith(_VELOCITY_SUFFIX)
            base = name[:-len(_VELOCITY_SUFFIX)] if velocity else name
            k = list(equations.coordinate_names).index(base)
            state[(n if velocity else 0) + k] += value
    return state


# --------------------------------------------------------------------------- the system


class _Motion:
    """First-order equations of motion for the deviation from an equilibrium."""

    def __init__(self, equations: BladeEquations, equilibrium: Equilibrium):
        self.equations = equations
        self.n = n = equations.size
        self.theta = equilibrium.theta
        self.inflow = equilibrium.inflow
        self.base = np.concatenate([np.asarray(equilibrium.coordinates, dtype=float),
                                    np.zeros(n)])
        # R is linear in q̈ with a coefficient that depends on the state only through the
        # unsteady (Greenberg) aerodynamic terms; otherwise M is constant and one residual
        # row per evaluation suffices.
        self.constant_mass = not (equations.has_aero and equations.aero.apparent_mass)
        self.mass = equations.mass_and_force(self.base[:n], self.base[n:], theta=self.theta,
                                             inflow=self.inflow)[0]
        self.evaluations = 0

    def mass_and_force(self, q, qd):
        """M(q, q̇) and R(q, q̇, 0)."""
        if self.constant_mass:
            return self.mass, self.equations.residual(q, qd, theta=self.theta,
                                                      inflow=self.inflow)
        return self.equations.mass_and_force(q, qd, theta=self.theta, inflow=self.inflow)

    def rhs(self, t, y):
        self.evaluations += 1
        n = self.n
        x = self.base + y
        q, qd = x[:n], x[n:]
        mass, force = self.mass_and_force(q, qd)
        acceleration = -np.linalg.solve(mass, force)
        if not np.all(np.isfinite(acceleration)):
            raise FloatingPointError("non-finite acceleration")
        return np.concatenate([qd, acceleration])

    def _linear_parts(self, y):
        """M(q, q̇), ∂R/∂q̇ and ∂R/∂q at the state's own q̈ = −M⁻¹R(q, q̇, 0): complex-step
        derivatives of the residual at fixed q̈, exact to rounding."""
        n = self.n
        x = self.base + y
        q, qd = x[:n], x[n:]
        mass, force = self.mass_and_force(q, qd)
        acceleration = -np.linalg.solve(mass, force)
        h = COMPLEX_STEP
        step = np.eye(n) * (1j * h)
        qs = np.vstack([q + step, np.broadcast_to(q + 0j, (n, n))])
        qds = np.vstack([np.broadcast_to(qd + 0j, (n, n)), qd + step])
        rows = self.equations.residual(qs, qds, acceleration, theta=self.theta,
                                       inflow=self.inflow).imag / h
        return mass, rows[n:].T, rows[:n].T

    def jacobian(self, t, y):
        """Exact Jacobian of :meth:`rhs`: complex-step derivatives at fixed q̈."""
        return state_matrix(*self._linear_parts(y))

    # The implicit form F(y, ẏ) = (q̇ − v, R(q, v, v̇)) of hingeless.analyses.integrator.
    def residual(self, y, ydot):
        """F(y, ẏ) of rows of deviations y and rates ẏ (k, 2n): one batched residual."""
        self.evaluations += 1
        n = self.n
        x = self.base + y
        out = np.empty(np.shape(y))
        out[:, :n] = ydot[:, :n] - x[:, n:]
        out[:, n:] = self.equations.residual(x[:, :n], x[:, n:], ydot[:, n:],
                                             theta=self.theta, inflow=self.inflow)
        return out

    def matrices(self, y):
        """E = ∂F/∂ẏ = diag(I, M) and ∂F/∂y = [[0, −I], [∂R/∂q, ∂R/∂q̇]] at a state."""
        mass, damping, stiffness = self._linear_parts(y)
        n = self.n
        e = np.eye(2 * n)
        e[n:, n:] = mass
        j = np.zeros((2 * n, 2 * n))
        j[:n, n:] = -np.eye(n)
        j[n:, :n] = stiffness
        j[n:, n:] = damping
        return e, j

    def rate(self, y):
        """ẏ at a state (the explicit right-hand side)."""
        return self.rhs(0.0, y)

    def implicit_start(self, y0):
        """The integrator's start: y₀ itself."""
        return np.asarray(y0, dtype=float)


class _InflowMotion:
    """First-order equations of motion with the inflow responding (docs/theory.md §8.4).

    The balance of the uniform inflow is

    .. math:: m_a\\dot\\lambda = g(q, \\dot q, \\lambda), \\qquad
              g = [C_T(q, \\dot q, \\ddot q, \\lambda) - C_{T0}] - [2\\lambda|\\lambda|
              - 2\\lambda_0|\\lambda_0|],

    with q̈ = −M⁻¹R(q, q̇, 0; λ) and C_T the strip-theory thrust of the same residual pass.
    Measured from the equilibrium (C_T0 = C_T(q₀, 0, 0, λ₀)), g vanishes there whatever the
    equilibrium's inflow model (its closed-form blade-element thrust is not the deformed
    blade's strip thrust), and its linearization is the Pitt–Peters perturbation of the
    eigen-analysis exactly. ``"dynamic"``: the state is y = (Δq, Δq̇, Δλ), m_a the
    Pitt–Peters apparent mass (:data:`hingeless.analyses.linear.INFLOW_APPARENT_MASS`,
    read here). ``"quasi-static"``: m_a = 0, g = 0 solved for λ at each evaluation by chord
    Newton (the slope ∂g/∂λ of the last Jacobian, updated by secants) from the first-order
    predictor λ_J + ℓ·(y − y_J) of the last Jacobian, to 10⁻³ of the integrator's atol
    (g is nearly affine in λ: 2–3 residual passes per evaluation); the state stays
    y = (Δq, Δq̇).
    """

    def __init__(self, equations: BladeEquations, equilibrium: Equilibrium):
        self.equations = equations
        self.n = n = equations.size
        self.dynamic = equations.options.inflow_dynamics == "dynamic"
        self.theta = equilibrium.theta
        self.inflow = float(equilibrium.inflow)
        q0 = np.asarray(equilibrium.coordinates, dtype=float)
        self.base = np.concatenate([q0, np.zeros(n)] + ([[self.inflow]] if self.dynamic
                                                        else []))
        self.implicit_base = np.concatenate([q0, np.zeros(n), [self.inflow]])
        self.constant_mass = not (equations.has_aero and equations.aero.apparent_mass)
        self.mass = equations.mass_and_force(q0, np.zeros(n), theta=self.theta,
                                             inflow=self.inflow)[0]
        self.apparent_mass = float(linear.INFLOW_APPARENT_MASS)
        self.reference_thrust = float(equations.residual_and_thrust(
            q0, np.zeros(n), theta=self.theta, inflow=self.inflow)[1])
        self.reference_momentum = float(momentum_thrust(self.inflow))
        self.evaluations = 0
        self.last_inflow = self.inflow
        self.inflow_tolerance = 1e-15
        """Quasi-static: accept λ when the chord correction |g/(∂g/∂λ)| is at most this [ΩR]
        (:func:`simulate_equations` sets 10⁻³ atol)."""
        if not self.dynamic:  # the chord slope and the predictor at the equilibrium
            self.slope = self._linear_pieces(q0, np.zeros(n), self.inflow)[2]
            self.jacobian(0.0, np.zeros(2 * n))

    # -------------------------------------------------------------- one evaluation
    def accelerations(self, q, qd, inflow):
        """q̈ = −M⁻¹R(q, q̇, 0; λ), the balance g, M and ∂C_T/∂q̈ at a state."""
        self.evaluations += 1
        equations = self.equations
        if self.constant_mass:  # no apparent mass: C_T does not depend on q̈
            mass = self.mass
            force, thrust = equations.residual_and_thrust(q, qd, theta=self.theta,
                                                          inflow=inflow)
            thrust_acceleration = None
        else:
            mass, force, thrust, thrust_acceleration = equations.mass_force_and_thrust(
                q, qd, theta=self.theta, inflow=inflow)
        acceleration = -np.linalg.solve(mass, force)
        if thrust_acceleration is not None:
            thrust = thrust + thrust_acceleration @ acceleration
        if not (np.all(np.isfinite(acceleration)) and math.isfinite(thrust)):
            raise FloatingPointError("non-finite acceleration or thrust")
        balance = (float(thrust) - self.reference_thrust) - (
            float(momentum_thrust(inflow)) - self.reference_momentum)
        return acceleration, balance, mass, thrust_acceleration

    def solve_inflow(self, q, qd, guess=None):
        """λ with g(q, q̇, λ) = 0 (quasi-static) and q̈ there: chord Newton from ``guess``
        (default the last λ)."""
        inflow = self.last_inflow if guess is None else guess
        previous = None
        for _ in range(MAX_INFLOW_ITERATIONS):
            acceleration, balance, _, _ = self.accelerations(q, qd, inflow)
            if previous is not None and inflow != previous[0] and balance != previous[1]:
                # The secant slope of this state (g is nearly affine in λ), kept for the next.
                secant = (balance - previous[1]) / (inflow - previous[0])
                if secant < 0.0 and abs(secant - self.slope) < 0.5 * abs(self.slope):
                    self.slope = secant
            correction = balance / self.slope
            if abs(correction) <= self.inflow_tolerance:
                self.last_inflow = inflow
                return inflow, acceleration
            previous = (inflow, balance)
            inflow = inflow - correction
        raise FloatingPointError(f"the quasi-static inflow balance did not converge in "
                                 f"{MAX_INFLOW_ITERATIONS} iterations")

    def _split(self, y):
        x = self.base + y
        n = self.n
        return x[:n], x[n:2 * n], (float(x[2 * n]) if self.dynamic else None)

    def rhs(self, t, y):
        q, qd, inflow = self._split(y)
        if self.dynamic:
            acceleration, balance, _, _ = self.accelerations(q, qd, inflow)
            return np.concatenate([qd, acceleration, [balance / self.apparent_mass]])
        # First-order predictor from the last Jacobian: λ ≈ λ_J + ℓ·(y − y_J).
        guess = self.gradient_inflow + self.inflow_gradient @ (y - self.gradient_state)
        acceleration = self.solve_inflow(q, qd, guess)[1]
        return np.concatenate([qd, acceleration])

    # The implicit form of hingeless.analyses.integrator: F = (q̇ − v, R(q, v, v̇; λ),
    # m_a λ̇ − g(q, v, v̇, λ)) in y = (Δq, Δq̇, Δλ); quasi-static (m_a = 0): the same with λ
    # a state of the integrator too (an index-1 DAE), which _nonlinear_run drops from the
    # samples.
    def residual(self, y, ydot):
        """F(y, ẏ) of rows of deviations y and rates ẏ (k, 2n + 1): one batched residual
        and thrust pass."""
        self.evaluations += 1
        n = self.n
        x = self.implicit_base + y
        q, qd, inflow = x[:, :n], x[:, n:2 * n], x[:, 2 * n]
        rows, thrust = self.equations.residual_and_thrust(
            q, qd, ydot[:, n:2 * n], theta=self.theta, inflow=inflow)
        balance = (thrust - self.reference_thrust) - (
            momentum_thrust(inflow) - self.reference_momentum)
        out = np.empty(np.shape(y))
        out[:, :n] = ydot[:, :n] - qd
        out[:, n:2 * n] = rows
        out[:, 2 * n] = (self.apparent_mass * ydot[:, 2 * n] if self.dynamic else 0.0) \
            - balance
        return out

    def matrices(self, y):
        """E = ∂F/∂ẏ and ∂F/∂y at a state (the pieces of the dynamic state matrix)."""
        x = self.implicit_base + y
        n = self.n
        q, qd, inflow = x[:n], x[n:2 * n], float(x[2 * n])
        (mass, damping, stiffness), coupling, _ = self._linear_pieces(q, qd, inflow)
        e = np.eye(2 * n + 1)
        e[n:2 * n, n:2 * n] = mass
        e[2 * n, n:2 * n] = -coupling.accelerations
        e[2 * n, 2 * n] = self.apparent_mass if self.dynamic else 0.0
        j = np.zeros((2 * n + 1, 2 * n + 1))
        j[:n, n:2 * n] = -np.eye(n)
        j[n:2 * n, :n] = stiffness
        j[n:2 * n, n:2 * n] = damping
        j[n:2 * n, 2 * n] = coupling.column
        j[2 * n, :n] = -coupling.coordinates
        j[2 * n, n:2 * n] = -coupling.rates
        j[2 * n, 2 * n] = coupling.stiffness
        return e, j

    def rate(self, y):
        """ẏ at a state (the explicit right-hand side; quasi-static: with λ̇ = ℓ·ẏ, the
        implicit-function derivative of λ(q, q̇), and λ solved, whatever y's λ)."""
        if self.dynamic:
            return self.rhs(0.0, y)
        y = np.asarray(y)[:2 * self.n]
        self.jacobian(0.0, y)  # ℓ at this state
        rate = self.rhs(0.0, y)
        return np.append(rate, self.inflow_gradient @ rate)

    def implicit_start(self, y0):
        """The integrator's start: y₀, and quasi-static its λ − λ₀ from the balance."""
        if self.dynamic:
            return np.asarray(y0, dtype=float)
        q, qd, _ = self._split(np.asarray(y0, dtype=float))
        return np.append(y0, self.solve_inflow(q, qd)[0] - self.inflow)

    def inflow_at(self, y):
        """λ of state(s) y [ΩR]: the state itself (dynamic) or the balance solved."""
        y = np.atleast_2d(y)
        if self.dynamic:
            return self.inflow + y[:, 2 * self.n]
        out = np.empty(y.shape[0])
        for i, row in enumerate(y):
            q, qd, _ = self._split(row)
            out[i] = self.solve_inflow(q, qd)[0]
        return out

    # -------------------------------------------------------------- Jacobian
    def _linear_pieces(self, q, qd, inflow):
        """(M, C, K) at fixed q̈ and the :class:`InflowCoupling` of the state; ∂g/∂λ.

        Complex-step derivatives of R and C_T in q, q̇ and λ at the current q̈, one batch."""
        n = self.n
        acceleration, _, mass, thrust_acceleration = self.accelerations(q, qd, inflow)
        h = COMPLEX_STEP
        step = np.eye(n) * (1j * h)
        qs = np.vstack([q + step, np.broadcast_to(q + 0j, (n + 1, n))])
        qds = np.vstack([np.broadcast_to(qd + 0j, (n, n)), qd + step,
                         np.broadcast_to(qd + 0j, (1, n))])
        lams = np.full(2 * n + 1, inflow, dtype=complex)
        lams[2 * n] += 1j * h
        rows, thrust = self.equations.residual_and_thrust(qs, qds, acceleration,
                                                          theta=self.theta, inflow=lams)
        rows, thrust = rows.imag / h, np.asarray(thrust).imag / h
        zero = np.zeros(n)
        coupling = InflowCoupling(
            column=rows[2 * n], coordinates=thrust[:n], rates=thrust[n:2 * n],
            accelerations=zero if thrust_acceleration is None else thrust_acceleration,
            stiffness=float(4.0 * abs(inflow) - thrust[2 * n]),
            apparent_mass=self.apparent_mass)
        matrices = (mass, rows[n:2 * n].T, rows[:n].T)
        # ∂g/∂λ at fixed (q, q̇), through q̈(λ) too.
        slope = -coupling.stiffness - coupling.accelerations @ np.linalg.solve(
            mass, coupling.column)
        return matrices, coupling, slope

    def jacobian(self, t, y):
        """Exact Jacobian of :meth:`rhs` (complex-step derivatives at fixed q̈): the state
        matrix of the (2n + 1)-state system (dynamic) or of the quasi-static rank-one
        matrices (the implicit-function derivative of λ(q, q̇))."""
        q, qd, inflow = self._split(y)
        if not self.dynamic:
            inflow = self.solve_inflow(q, qd)[0]
        matrices, coupling, slope = self._linear_pieces(q, qd, inflow)
        if self.dynamic:
            return state_matrix(*matrices, coupling)
        self.slope = slope
        a = state_matrix(*quasi_static_matrices(*matrices, coupling))
        n = self.n
        self.inflow_gradient = (np.concatenate([coupling.coordinates, coupling.rates])
                                + coupling.accelerations @ a[n:]) / coupling.stiffness
        self.gradient_state, self.gradient_inflow = np.array(y, dtype=float), inflow
        return a


def _tip_deviation(equations, y):
    """max(|Δw|, |Δv|, |Δφ|) at the tip of deviation(s) y (rows or a single vector)."""
    n = equations.size
    w, v, phi = equations.tip(np.asarray(y)[..., :n])
    return np.maximum(np.maximum(np.abs(w), np.abs(v)), np.abs(phi))


# --------------------------------------------------------------------------- simulation


def _check_run(duration, samples_per_revolution, amplitude_bound, method, rtol, atol):
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) \
            or not math.isfinite(duration) or duration <= 0:
        raise ParameterError(f"duration must be a finite number > 0 (revolutions), "
                             f"got {duration!r}")
    if isinstance(samples_per_revolution, bool) or not isinstance(samples_per_revolution, int) \
            or not MIN_SAMPLES_PER_REVOLUTION <= samples_per_revolution \
            <= MAX_SAMPLES_PER_REVOLUTION:
        raise ParameterError(
            f"samples_per_revolution must be an integer from {MIN_SAMPLES_PER_REVOLUTION} to "
            f"{MAX_SAMPLES_PER_REVOLUTION}, got {samples_per_revolution!r}")
    if duration * samples_per_revolution > MAX_SAMPLES:
        raise ParameterError(
            f"duration x samples_per_revolution must be at most {MAX_SAMPLES:,} output "
            f"samples, got {duration:g} x {samples_per_revolution} (fewer samples or a "
            "shorter run)")
    if not (isinstance(amplitude_bound, (int, float)) and amplitude_bound > 0
            and math.isfinite(amplitude_bound)):
        raise ParameterError(f"amplitude_bound must be a finite number > 0 (R or rad), "
                             f"got {amplitude_bound!r}")
    if method not in INTEGRATORS:
        allowed = ", ".join(repr(m) for m in INTEGRATORS)
        raise ParameterError(f"method must be one of {allowed}, got {method!r}")
    if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) or not (0 < rtol < 1):
        raise ParameterError(f"rtol must be in (0, 1), got {rtol!r}")
    if atol is not None and (isinstance(atol, bool) or not isinstance(atol, (int, float))
                             or not math.isfinite(atol) or not atol > 0):
        raise ParameterError(f"atol must be a finite number > 0, got {atol!r}")


def simulate_equations(equations: BladeEquations, equilibrium: Equilibrium,
                       disturbance: Mapping[str, float] | None = None, *,
                       duration: float = 10.0,
                       samples_per_revolution: int = SAMPLES_PER_REVOLUTION,
                       linearized: bool = False, method: str = "Radau",
                       rtol: float = 1e-6, atol: float | None = None,
                       amplitude_bound: float = AMPLITUDE_BOUND,
                       case=None, progress=None) -> Response:
    """Time response from an equilibrium plus a disturbance.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
        Newton equilibrium at the collective pitch and its inflow λ₀ (held fixed with
        ``inflow_dynamics = "frozen"``; the state's start with ``"dynamic"``; the
        reference of the balance with ``"quasi-static"``, see the module notes).
    disturbance : mapping of str to float, optional
        Initial disturbance, name → value (see :func:`disturbance_state`; ``inflow`` [ΩR]
        with ``"dynamic"``); default :data:`DEFAULT_DISTURBANCE`. An empty mapping starts at
        the equilibrium itself.
    duration : float
        Length of the run [revolutions].
    samples_per_revolution : int
        Output samples per revolution, at least 20 [-].
    linearized : bool
        Response of the equations linearized about the equilibrium (exact matrix
        exponential of the state matrix) instead of the nonlinear equations.
    method : {'Radau', 'BDF', 'LSODA'}
        scipy integrator of the nonlinear equations.
    rtol : float
        Relative tolerance of the integrator on the deviation from the equilibrium [-].
    atol : float, optional
        Absolute tolerance [-]; default ``rtol`` times the largest initial
        deviation (coordinates and rates), so that the tolerance follows the size of the
        motion.
    amplitude_bound : float
        The run stops when max(|Δw|, |Δv|, |Δφ|) at the tip reaches this [R, rad];
        the response is then marked ``reached_bound`` and keeps the samples so far.
    case : Case, optional
        Stored with the result.
    progress : callable, optional
        Called as ``progress(done, total)`` in revolutions [rev] as the integration
        advances (after every step of the nonlinear integrator, every sample of the
        linearized run) and once at the end with ``done == total``; the library never
        prints.

    Returns
    -------
    Response
        Sampled at ``samples_per_revolution`` per revolution from ψ = 0, plus the stop
        point when the run ends early.

    Raises
    ------
    SimulationInterrupted
        On KeyboardInterrupt during the integration; its ``response`` holds the samples
        computed until then.
    """
    _check_run(duration, samples_per_revolution, amplitude_bound, method, rtol, atol)
    disturbance = check_disturbance(disturbance)
    if disturbance is None:
        disturbance = dict(DEFAULT_DISTURBANCE)
    mode = equations.options.inflow_dynamics
    # In vacuo the quasi-static inflow has nothing to balance (no thrust): it stays frozen.
    responding = mode == "dynamic" or (mode == "quasi-static" and equations.has_aero)
    motion = _InflowMotion(equations, equilibrium) if responding \
        else _Motion(equations, equilibrium)
    n = equations.size
    need_linear = linearized or any(name in TIP_DISTURBANCES for name in disturbance)
    matrices = (equations.linearize(equilibrium.coordinates, equilibrium.theta,
                                    equilibrium.inflow) if need_linear else None)
    y0 = disturbance_state(equations, equilibrium, disturbance,
                           mass=None if matrices is None else matrices[0],
                           stiffness=None if matrices is None else matrices[2])
    start = float(_tip_deviation(equations, y0))
    if start >= amplitude_bound:
        raise ParameterError(
            f"the disturbance puts the tip {start:.3g} (R or rad) from the equilibrium, at or "
            f"above the amplitude bound {amplitude_bound:g} (--bound) from the start: give a "
            "smaller disturbance or a larger bound")
    scale = float(np.max(np.abs(y0))) if np.any(y0) else 1e-3
    if atol is None:
        atol = rtol * scale
    if isinstance(motion, _InflowMotion):  # the quasi-static λ, well inside the motion's atol
        motion.inflow_tolerance = max(1e-3 * atol, 1e-15)
    end = TWO_PI * float(duration)
    count = int(round(duration * samples_per_revolution))
    grid = np.linspace(0.0, end, count + 1)

    if progress is not None:
        def advanced(psi, total=float(duration)):
            progress(min(psi / TWO_PI, total), total)
    else:
        advanced = None
    interrupted = False
    try:
        if linearized:
            if responding:
                a, inflow_row = _responding_state_matrix(equations, equilibrium)
            else:
                a, inflow_row = state_matrix(*matrices), None
            times, states, status, steps = _linear_run(equations, a, y0, grid,
                                                       amplitude_bound, advanced)
        else:
            times, states, status, steps = _nonlinear_run(motion, y0, grid, end,
                                                          amplitude_bound, method, rtol, atol,
                                                          advanced)
    except _Interrupted as stop:
        interrupted = True
        times, states, steps = stop.times, stop.states, stop.steps
        status = (False, False, f"interrupted at psi = {times[-1]:.6g} rad "
                  f"({times[-1] / TWO_PI:.4g} rev) after {steps} steps; samples up to there "
                  "are kept")
    evaluations, used = (0, "expm") if linearized else (motion.evaluations, method)
    if progress is not None and not interrupted:
        progress(float(duration), float(duration))
    success, reached, message = status
    states = np.asarray(states)
    full = motion.base + states
    coordinates, velocities = full[:, :n], full[:, n:2 * n]
    inflow_history = None
    if responding and linearized:
        inflow_history = float(equilibrium.inflow) + (
            states[:, 2 * n] if inflow_row is None else states @ inflow_row)
    elif responding:
        inflow_history = motion.inflow_at(states)
    w, v, phi = equations.tip(coordinates)
    arrays = [np.asarray(a, dtype=float) for a in (times, coordinates, velocities, w, v, phi)]
    if inflow_history is not None:
        arrays.append(np.asarray(inflow_history, dtype=float))
    for a in arrays:
        a.setflags(write=False)
    response = Response(
        time=arrays[0], coordinates=arrays[1], velocities=arrays[2], tip_flap=arrays[3],
        tip_lag=arrays[4], tip_twist=arrays[5], equilibrium=equilibrium,
        disturbance=disturbance, success=bool(success), message=message,
        reached_bound=bool(reached), amplitude_bound=float(amplitude_bound),
        linearized=bool(linearized), method=used, rtol=float(rtol), atol=float(atol),
        evaluations=int(evaluations), steps=int(steps), duration=float(duration),
        coordinate_names=tuple(equations.coordinate_names), case=case,
        inflow_history=arrays[6] if inflow_history is not None else None,
        inflow_dynamics=mode, interrupted=interrupted,
    )
    if interrupted:
        raise SimulationInterrupted(response)
    return response


_TIP_NAMES = ("flap deviation", "lag deviation", "twist deviation")


def _bound_message(time, bound, equations=None, y=None):
    """The stop at the bound, naming the tip deviation that reached it (when y is given):
    the bound applies to |Δw|, |Δv| [R] and |Δφ| [rad] alike, and a twist or flap transient
    can reach it before any growth."""
    which = "deviation"
    if y is not None:
        w, v, phi = equations.tip(np.asarray(y)[:equations.size])
        which = _TIP_NAMES[int(np.argmax(np.abs([w, v, phi])))]
    return (f"stopped at psi = {time:.6g} rad ({time / TWO_PI:.4g} rev): the tip {which} "
            f"reached the amplitude bound {bound:g} (growing response)")


def _first(dense, size):
    """The dense output restricted to the first ``size`` states."""
    full = getattr(dense, "y_old", None)
    if full is None or full.size == size:
        return dense
    return lambda t: dense(t)[:size]


class _Interrupted(Exception):
    """A run stopped by KeyboardInterrupt, with the samples and steps it had."""

    def __init__(self, times, states, steps):
        super().__init__("interrupted")
        count = min(len(times), len(states))  # an interrupt between the two appends
        self.times, self.states, self.steps = times[:count], states[:count], steps


def _nonlinear_run(motion, y0, grid, end, bound, method, rtol, atol, advanced=None):
    """Step the integrator, sampling on ``grid`` from its dense output; stop at the bound."""
    equations = motion.equations
    times, states = [0.0], [y0.copy()]
    steps = 0
    if _tip_deviation(equations, y0) >= bound:
        return times, states, (True, True, _bound_message(0.0, bound)), steps
    kwargs = {"rtol": rtol, "atol": atol}
    implicit = method == "Radau"  # ImplicitRadau on the motion's implicit form
    if method in ("scipy-Radau", "BDF"):
        kwargs["jac"] = motion.jacobian
    size = y0.size  # quasi-static: the integrator's state has λ last, the samples do not
    try:
        if implicit:
            solver = ImplicitRadau(motion, 0.0, motion.implicit_start(y0), end, **kwargs)
        else:
            solver = INTEGRATORS[method](motion.rhs, 0.0, y0, end, **kwargs)
    except (np.linalg.LinAlgError, FloatingPointError, ValueError) as exc:
        return times, states, (False, False, f"integration failed at psi = 0: {exc}"), steps
    try:
        next_sample = 1
        while solver.status == "running":
            try:
                message = solver.step()
            except (np.linalg.LinAlgError, FloatingPointError, ValueError) as exc:
                text = (f"integration failed at psi = {times[-1]:.6g} rad: the equations could "
                        f"not be evaluated ({exc}); samples up to there are kept")
                return times, states, (False, False, text), steps
            steps += 1
            if advanced is not None:
                advanced(solver.t)
            if solver.status == "failed":
                text = (f"integration failed at psi = {solver.t:.6g} rad ({message}); samples "
                        "up to there are kept")
                return times, states, (False, False, text), steps
            t_old, t_new = solver.t_old, solver.t
            dense = _first(solver.dense_output(), size)
            # Samples in this step, and a few interior points to catch a crossing of the bound.
            last = np.searchsorted(grid, t_new, side="right")
            sample_times = grid[next_sample:last]
            probe = np.union1d(sample_times, np.linspace(t_old, t_new, 5)[1:])
            probe_states = np.atleast_2d(dense(probe).T)
            over = np.flatnonzero(_tip_deviation(equations, probe_states) >= bound)
            if over.size:
                t_hit = probe[over[0]]
                t_before = probe[over[0] - 1] if over[0] > 0 else t_old
                crossing = brentq(lambda t: _tip_deviation(equations, dense(t)) - bound,
                                  t_before, t_hit, xtol=1e-12 * max(1.0, t_hit)) \
                    if _tip_deviation(equations, dense(t_before)) < bound else t_before
                keep = sample_times[sample_times < crossing]
                for t in keep:
                    times.append(float(t))
                    states.append(dense(t))
                times.append(float(crossing))
                states.append(dense(crossing))
                return times, states, (True, True, _bound_message(crossing, bound, equations,
                                                                  states[-1])), steps
            for t in sample_times:
                times.append(float(t))
                states.append(dense(t))
            next_sample = last
    except KeyboardInterrupt:
        raise _Interrupted(times, states, steps) from None
    if next_sample < grid.size:  # the end point, if rounding left it out
        times.append(float(grid[-1]))
        states.append(solver.y[:size].copy())
    text = (f"integrated to psi = {grid[-1]:.6g} rad ({grid[-1] / TWO_PI:.4g} rev) with "
            f"{steps} steps")
    return times, states, (True, False, text), steps


def _responding_state_matrix(equations, equilibrium):
    """State matrix of the linearized equations with the inflow responding, and (for
    quasi-static, whose state is (δq, δq̇)) the row δλ = ℓ·y; None for dynamic (δλ is the
    last state). The matrices of the eigen-analysis (docs/theory.md §8.4)."""
    q, theta, lam = equilibrium.coordinates, equilibrium.theta, equilibrium.inflow
    lin, thrust = equations.thrust_linearization(q, theta, lam)
    matrices = (lin.mass[0], lin.damping[0], lin.stiffness[0])
    coupling = inflow_coupling(equations, lin, thrust, lam)
    n = equations.size
    if coupling is None:  # in vacuo (dynamic): the inflow state is uncoupled
        zero = np.zeros(n)
        coupling = InflowCoupling(zero, zero, zero, zero, 4.0 * abs(float(lam)),
                                  float(linear.INFLOW_APPARENT_MASS))
    if equations.options.inflow_dynamics == "dynamic":
        return state_matrix(*matrices, coupling), None
    a = state_matrix(*quasi_static_matrices(*matrices, coupling))
    row = (np.concatenate([coupling.coordinates, coupling.rates])
           + coupling.accelerations @ a[n:]) / coupling.stiffness
    return a, row


def _linear_run(equations, a, y0, grid, bound, advanced=None):
    """Exact response of the linearized equations: y(ψ) = exp(Aψ) y₀ on the grid, A the
    first-order state matrix."""

    spacing = grid[1] - grid[0]
    propagator = expm(a * spacing)
    times, states = [0.0], [y0.copy()]
    if _tip_deviation(equations, y0) >= bound:
        return times, states, (True, True, _bound_message(0.0, bound)), 0
    try:
        y = y0.copy()
        for k in range(1, grid.size):
            y_next = propagator @ y
            if _tip_deviation(equations, y_next) >= bound:
                start = grid[k - 1]
                def excess(tau, y=y):
                    return _tip_deviation(equations, expm(a * tau) @ y) - bound
                tau = brentq(excess, 0.0, spacing, xtol=1e-12)
                times.append(float(start + tau))
                states.append(expm(a * tau) @ y)
                message = _bound_message(start + tau, bound, equations, states[-1])
                return times, states, (True, True, message), k
            y = y_next
            times.append(float(grid[k]))
            states.append(y.copy())
            if advanced is not None:
                advanced(grid[k])
    except KeyboardInterrupt:
        raise _Interrupted(times, states, len(times) - 1) from None
    text = (f"linearized response (matrix exponential of the state matrix) to "
            f"psi = {grid[-1]:.6g} rad ({grid[-1] / TWO_PI:.4g} rev)")
    return times, states, (True, False, text), grid.size - 1


def simulate(case=None, theta: float = 0.0, disturbance: Mapping[str, float] | None = None,
             *, duration: float = 10.0, samples_per_revolution: int = SAMPLES_PER_REVOLUTION,
             linearized: bool = False, method: str = "Radau", rtol: float = 1e-6,
             atol: float | None = None, amplitude_bound: float = AMPLITUDE_BOUND,
             vacuum: bool = False, progress=None, **settings) -> Response:
    """Time response of a case at a collective pitch, from its equilibrium plus a disturbance.

    The equilibrium is solved by continuation from θ = 0 (as :func:`hingeless.analyses.equilibrium`);
    the motion integrates the full nonlinear residual (see the module notes).

    Parameters
    ----------
    case : Case or str, optional
        A case, a built-in name or a case file; default ``"seed-eq15"``.
    theta : float
        Collective pitch [rad].
    disturbance : mapping of str to float, optional
        Name → value, e.g. ``{"tip_lag": 0.001}``; see :func:`disturbance_state`.
    duration : float
        [revolutions].
    samples_per_revolution, linearized, method, rtol, atol, amplitude_bound
        As in :func:`simulate_equations`.
    vacuum : bool
        No aerodynamic loads (Lock number 0).
    progress : callable, optional
        ``progress(done, total)`` in revolutions, as in :func:`simulate_equations`.
    **settings
        Any Blade or Options field, e.g. ``coupling=0.0``, ``aero="quasi-steady"``,
        ``inflow_dynamics="dynamic"`` (the inflow a state of the motion).

    Returns
    -------
    Response

    Raises
    ------
    SimulationInterrupted
        On KeyboardInterrupt during the integration (a KeyboardInterrupt carrying the
        partial :class:`Response`).

    Examples
    --------
    >>> r = simulate("seed-eq15", 0.2, {"tip_lag": 1e-3}, duration=2, modes=2)
    >>> r.success, r.time.size
    (True, 73)
    """
    from .analysis import build_equations, equilibria, resolve_case

    theta = check_theta(theta)
    disturbance = check_disturbance(disturbance)
    resolved = resolve_case(case, vacuum=vacuum, **settings)
    equations = build_equations(resolved)
    state = equilibria(equations, [theta])[0]
    return simulate_equations(
        equations, state, disturbance, duration=duration,
        samples_per_revolution=samples_per_revolution, linearized=linearized, method=method,
        rtol=rtol, atol=atol, amplitude_bound=amplitude_bound, case=resolved,
        progress=progress,
    )


# --------------------------------------------------------------------------- energy


def jacobi_integral(equations: BladeEquations, equilibrium: Equilibrium, coordinates,
                    velocities, *, nodes: int = 8) -> np.ndarray:
    """Jacobi integral (energy in the rotating frame) of states, relative to the equilibrium.

    .. math:: H = \\tfrac12\\dot q^T M\\dot q + V(q),\\qquad
              V(q) = \\int_0^1 R\\big(q_0 + s(q-q_0), 0, 0\\big)\\cdot(q - q_0)\\,ds,

    with q₀ the equilibrium and R the static residual. In vacuo the static residual is the
    gradient of the strain and centrifugal potential (docs/theory.md, §3), so V is that
    potential (path-independent) and, the Coriolis terms being gyroscopic, H is constant
    along a motion. With aerodynamics the loads are not conservative and H is only a
    measure of the disturbance's size. The path integral is computed by Gauss-Legendre
    quadrature in s with ``nodes`` points.

    Parameters
    ----------
    equations : BladeEquations
    equilibrium : Equilibrium
    coordinates, velocities : array_like, shape (k, n) or (n,)
        States q, dq/dψ [-].
    nodes : int
        Gauss nodes of the path integral [-].

    Returns
    -------
    ndarray, shape (k,) or ()
        H [mΩ²R² units of the residual times the coordinates].
    """
    q = np.atleast_2d(np.asarray(coordinates, dtype=float))
    qd = np.atleast_2d(np.asarray(velocities, dtype=float))
    q0 = np.asarray(equilibrium.coordinates, dtype=float)
    delta = q - q0
    s, weights = np.polynomial.legendre.leggauss(nodes)
    s, weights = 0.5 * (s + 1.0), 0.5 * weights
    k, n = delta.shape
    points = (q0[None, None, :] + s[None, :, None] * delta[:, None, :]).reshape(-1, n)
    forces = equations.residual(points, theta=equilibrium.theta,
                                inflow=equilibrium.inflow).reshape(k, nodes, n)
    potential = np.einsum("kmn,kn,m->k", forces, delta, weights)
    motion = _Motion(equations, equilibrium)
    kinetic = np.empty(k)
    for i in range(k):
        mass = motion.mass if motion.constant_mass else equations.mass_and_force(
            q[i], qd[i], theta=equilibrium.theta, inflow=equilibrium.inflow)[0]
        kinetic[i] = 0.5 * qd[i] @ mass @ qd[i]
    out = kinetic + potential
    return out[0] if np.ndim(coordinates) == 1 else out


# --------------------------------------------------------------------------- fitting


@dataclass(frozen=True)
class DampedSinusoids:
    """A signal fitted as a sum of complex exponentials :math:`\\sum_k a_k e^{s_k t}`.

    Attributes
    ----------
    exponents : ndarray of complex, shape (m,)
        s_k = σ_k + iω_k, one per conjugate pair (ω ≥ 0), largest amplitude first
        [1/unit of time; per rev when time is ψ].
    amplitudes : ndarray, shape (m,)
        Real amplitude of each component at t = start (2|a_k| for a pair) [signal units].
    phases : ndarray, shape (m,)
        Phase of each component at t = start [rad].
    residual : float
        RMS misfit divided by the RMS of the signal [-].
    start : float
        Time origin of the amplitudes [time units].
    """

    exponents: np.ndarray
    amplitudes: np.ndarray
    phases: np.ndarray
    residual: float
    start: float

    def dominant(self, minimum_frequency: float = 0.0) -> complex:
        """The exponent of the largest-amplitude component with ω ≥ ``minimum_frequency``."""
        for s in self.exponents:
            if s.imag >= minimum_frequency:
                return complex(s)
        raise ValueError(f"no component with frequency >= {minimum_frequency:g}")

    def evaluate(self, time) -> np.ndarray:
        """The fitted signal at ``time``."""
        t = np.asarray(time, dtype=float) - self.start
        out = np.zeros_like(t)
        for s, a, p in zip(self.exponents, self.amplitudes, self.phases):
            if abs(s.imag) > 0:
                out = out + a * np.exp(s.real * t) * np.cos(s.imag * t + p)
            else:
                out = out + a * np.exp(s.real * t) * np.cos(p)
        return out


def fit_damped_sinusoids(time, signal, order: int | None = None, *,
                         threshold: float = 1e-7) -> DampedSinusoids:
    """Fit a uniformly sampled signal with damped sinusoids by the matrix-pencil method.

    The signal (offset included: a constant is the exponent s = 0) is written
    :math:`y_j = \\sum_k a_k z_k^j`, :math:`z_k = e^{s_k\\Delta t}`. The poles z_k are the
    eigenvalues of the pencil of the Hankel matrix of the data, truncated to the ``order``
    largest singular values (Hua & Sarkar 1990); the amplitudes follow by linear least
    squares. Frequencies above the Nyquist limit π/Δt alias; sample finely enough.

    Parameters
    ----------
    time : array_like, shape (k,)
        Uniformly spaced times.
    signal : array_like, shape (k,)
        Real samples.
    order : int, optional
        Number of complex exponentials (a damped sinusoid counts two, a constant one);
        default: the singular values above ``threshold`` times the largest.
    threshold : float
        Relative singular-value cut when ``order`` is not given.

    Returns
    -------
    DampedSinusoids
    """
    t = np.asarray(time, dtype=float)
    y = np.asarray(signal, dtype=float)
    if t.ndim != 1 or t.shape != y.shape or t.size < 8:
        raise ValueError("time and signal must be 1-D arrays of the same length >= 8")
    dt = (t[-1] - t[0]) / (t.size - 1)
    if not np.allclose(np.diff(t), dt, rtol=1e-6, atol=0):
        raise ValueError("time must be uniformly spaced")
    count = y.size
    pencil = count // 3
    hankel = np.lib.stride_tricks.sliding_window_view(y, pencil + 1)
    _, singular, vh = np.linalg.svd(hankel, full_matrices=False)
    if order is None:
        order = int(np.sum(singular > threshold * singular[0]))
    order = max(1, min(order, pencil))
    v = vh[:order].conj().T
    poles = np.linalg.eigvals(np.linalg.pinv(v[:-1]) @ v[1:])
    exponents = np.log(poles.astype(complex)) / dt
    basis = np.exp(np.outer(t - t[0], exponents))
    coefficients, *_ = np.linalg.lstsq(basis, y.astype(complex), rcond=None)
    fitted = (basis @ coefficients).real
    scale = float(np.sqrt(np.mean(y * y))) or 1.0
    residual = float(np.sqrt(np.mean((fitted - y) ** 2)) / scale)
    # One record per conjugate pair (ω ≥ 0); real exponents kept as they are.
    keep = exponents.imag >= -1e-12 * np.maximum(1.0, np.abs(exponents))
    s, a = exponents[keep], coefficients[keep]
    pair = np.abs(s.imag) > 1e-9 * np.maximum(1.0, np.abs(s))
    amplitude = np.where(pair, 2.0 * np.abs(a), np.abs(a))
    phase = np.angle(a)
    order_index = np.argsort(-amplitude)
    return DampedSinusoids(
        exponents=s[order_index], amplitudes=amplitude[order_index],
        phases=phase[order_index], residual=residual, start=float(t[0]),
    )
