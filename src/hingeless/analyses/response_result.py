"""The result of a time response: :class:`Response` (the histories, how the run ended, the
fits and records), and :class:`SimulationInterrupted`, the Ctrl-C that keeps them.

:func:`hingeless.analyses.response.simulate` makes them; see ``docs/response.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .equilibrium import Equilibrium
from ..validation import validity_problems

__all__ = ["Response", "SimulationInterrupted", "TWO_PI"]

TWO_PI = 2.0 * math.pi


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
        (``inflow_dynamics`` ``"dynamic"``: the state; ``"quasi-static"``: the algebraic
        state of the default Radau, or with scipy's integrators the balance solved at each
        sample); None when it is frozen at :attr:`inflow`.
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

        from .._version import __version__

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
