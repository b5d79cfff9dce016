"""Figures (matplotlib, never pyplot): of analyses (:mod:`~hingeless.plots.curves`), of the
branches a pitch sweep follows (:mod:`~hingeless.plots.branches`), Campbell diagrams and mode
shapes (:mod:`~hingeless.plots.campbell`) and of sweeps' Datasets (:mod:`~hingeless.plots.maps`).

Every function draws on given axes (or new ones) and returns what it drew. The package sits
above the analyses and below the studies that draw (the seed report) and the interfaces.
"""

from . import maps
from .branches import DEFAULT_MAX_FREQUENCY, NAME_FRACTION, Branch, follow_roots
from .campbell import plot_campbell, plot_campbell_damping, plot_mode_shape
from .common import outside_legend
from .curves import (plot_convergence, plot_critical_pitch, plot_equilibrium,
                     plot_frequency_damping, plot_root_locus, plot_time_history)

__all__ = [
    "Branch",
    "follow_roots",
    "plot_equilibrium",
    "plot_frequency_damping",
    "plot_root_locus",
    "plot_time_history",
    "plot_convergence",
    "plot_critical_pitch",
    "plot_campbell",
    "plot_campbell_damping",
    "plot_mode_shape",
    "outside_legend",
    "maps",
    "DEFAULT_MAX_FREQUENCY",
    "NAME_FRACTION",
]
