"""What the seed report computes and how: its cases, variants and models
(:class:`ReportSettings`, full or the CI's quick preset), and what it returns
(:class:`Report`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path


SEED_THETA_CRIT = 0.195
"""The seed note's flutter pitch for its Eq. 15 blade (its §VII) [rad]."""


FIG3 = ("seed-fig2", 0.21)


FIG4 = ("seed-fig4", 0.2)


TIP_NAMES = {"w": "tip_flap", "v": "tip_lag", "phi": "tip_twist"}
"""The output names (README "Outputs") of the keys of ``tip()`` and ``tip_deviation()``."""


LOW_FREQUENCY = 4.0  # branches drawn and compared: frequency at θ = 0 at most this [/rev]


SOFT_INPLANE = 0.024  # Λ2 of the seed's soft in-plane blade (Table 2)


AERO_NAMES = {"greenberg": "Greenberg", "quasi-steady": "quasi-steady", "steady": "steady"}


AERO_STYLE = {"greenberg": {"linestyle": "-"}, "quasi-steady": {"linestyle": "--"},
              "steady": {"linestyle": ":"}}


#: Aerodynamic models the report compares by default (the steady strip theory, which lacks
#: the pitch damping, can be added with ``aero=``).
REPORT_AERO = ("greenberg", "quasi-steady")


#: The verification also runs these (the steady strip theory shows what the pitch damping does).
VERIFICATION_AERO = ("greenberg", "quasi-steady", "steady")


#: Structural-coupling settings of the verification: R̄ and the coupling model (the elastic
#: blade's default is the seed's principal-axes model, "axes"; both coincide at R̄ = 1).
VARIANTS = {
    "R=1": {"coupling": 1.0},
    "R=1 compliance": {"coupling": 1.0, "coupling_model": "compliance"},
    "R=0": {"coupling": 0.0},
    "R=0 compliance": {"coupling": 0.0, "coupling_model": "compliance"},
    "R=1 rigid torsion": {"coupling": 1.0, "torsion": "rigid"},
    "R=0 rigid torsion": {"coupling": 0.0, "torsion": "rigid"},
}


VARIANT_NAMES = {
    "R=1": "R̄ = 1 (axes = compliance)", "R=1 compliance": "R̄ = 1, compliance",
    "R=0": "R̄ = 0, axes", "R=0 compliance": "R̄ = 0, compliance",
    "R=1 rigid torsion": "R̄ = 1, rigid torsion", "R=0 rigid torsion": "R̄ = 0, rigid torsion",
}


#: Structural couplings of the torsional-flexibility study on the soft in-plane blade.
TORSION_VARIANTS = ("R=1", "R=0", "R=0 compliance")


#: Structural couplings and inflow options of the responding-inflow section (the frozen
#: θ_crit are the verification's).
INFLOW_VARIANTS = ("R=1", "R=0", "R=0 compliance")


INFLOW_OPTIONS = ("frozen", "quasi-static", "dynamic")


#: Pitches of the rigid-blade collective flap damping against its closed form [rad].
INFLOW_RIGID_THETAS = (0.0, 0.1, 0.2, 0.3)


#: The rigid blade of that closed form: steady strip theory, no precone, no drag, the lag
#: mode far above the flap mode (3/rev against 1.15/rev) so that the flap root is nearly pure
#: (docs/theory.md §8.4).
INFLOW_RIGID = {"model": "rigid", "aero": "steady", "precone": 0.0, "drag_coefficient": 0.0,
                "flap_frequency": 1.15, "lag_frequency": 3.0}


@dataclass(frozen=True)
class ReportSettings:
    """What the report computes; :meth:`full` and :meth:`quick` are the two presets.

    Attributes
    ----------
    quick : bool
        The CI preset (numbers not converged).
    modes : int
        Galerkin modes N of every analysis except the convergence study [-].
    theta_step, theta_stop : float
        Pitch grid of the sweeps, 0 to ``theta_stop`` [rad].
    duration : float
        Length of the time responses [revolutions].
    rtol : float
        Relative tolerance of the time integration [-].
    disturbance : dict
        Initial disturbance of the time responses (see :mod:`hingeless.analyses.response`).
    convergence_modes : tuple of int
        N of the convergence study.
    kappas : tuple of float
        Torsional stiffnesses κ of the torsional-flexibility study (plus rigid torsion).
    precones : tuple of float
        Precone angles of the precone study [rad].
    drags : tuple of float
        Profile drag coefficients of the drag study [-].
    search : tuple of float
        Pitch range of the critical-pitch searches [rad].
    aero : tuple of str
        Aerodynamic models, each drawn and tabulated.
    formats : tuple of str
        Figure file formats.
    """

    quick: bool = False
    modes: int = 6
    theta_step: float = 0.01
    theta_stop: float = 0.5
    duration: float = 8.0
    rtol: float = 3e-5
    disturbance: dict = field(default_factory=lambda: {"tip_lag": 1e-3})
    convergence_modes: tuple = tuple(range(1, 11))
    kappas: tuple = (0.001, 0.0018, 0.0058)
    precones: tuple = (0.0, 0.025, 0.05, 0.075, 0.1)
    drags: tuple = (0.0, 0.005, 0.01, 0.02)
    search: tuple = (0.0, 0.6)
    aero: tuple = REPORT_AERO
    formats: tuple = ("png", "svg")

    @classmethod
    def full(cls, **changes) -> "ReportSettings":
        """The full study (about a minute on two cores)."""
        return cls(**changes)

    @classmethod
    def quick_preset(cls, **changes) -> "ReportSettings":
        """The CI study: N = 3, coarse grids, three-revolution responses."""
        values = dict(quick=True, modes=3, theta_step=0.05, duration=3.0, rtol=1e-4,
                      convergence_modes=(1, 2, 3, 4), kappas=(0.001, 0.0058),
                      precones=(0.0, 0.05, 0.1), drags=(0.0, 0.01, 0.02))
        values.update(changes)
        return cls(**values)

    @property
    def thetas(self) -> list:
        """The sweep grid [rad]."""
        count = int(round(self.theta_stop / self.theta_step))
        return [round(k * self.theta_step, 10) for k in range(count + 1)]


@dataclass(frozen=True)
class Report:
    """A written report.

    Attributes
    ----------
    directory : Path
        The folder written.
    markdown : Path
        ``report.md``.
    numbers_file : Path
        ``numbers.json``: every number of the report.
    figures : tuple of Path
        The figure files.
    numbers : dict
        The same numbers as a dictionary.
    elapsed : float
        Wall time of the build [s].
    settings : ReportSettings
    """

    directory: Path
    markdown: Path
    numbers_file: Path
    figures: tuple
    numbers: dict = field(repr=False)
    elapsed: float = 0.0
    settings: ReportSettings | None = field(default=None, repr=False)
