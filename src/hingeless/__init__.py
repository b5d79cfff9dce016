"""hingeless: vibration and aeroelastic stability of elastic hingeless rotor blades in hover.

The package is layered as the pipeline runs:

* :mod:`hingeless.model`: parameters and case files → modes → the single nonlinear
  residual (:mod:`hingeless.model.equations`);
* :mod:`hingeless.analyses`: equilibrium → stability → time response, Campbell diagram;
  :mod:`hingeless.analyses.analysis` runs them for a case;
* :mod:`hingeless.studies`: sweeps, maps, lockstep batches, the store and dask;
* :mod:`hingeless.interfaces`: command line, plots, report.

The user functions are exported here: ``equilibrium_at``, ``equilibria``, ``stability_at``,
``stability_sweep``, ``frequencies``, ``critical_pitch`` (no function here has the name of a
module, so ``hingeless.stability.sweep`` and ``hingeless.equilibrium.solve_equilibrium`` are
the modules' functions). Conventions and the derivation are in ``docs/theory.md``.
"""

from .analyses.analysis import (
    build_equations,
    critical_pitch,
    equilibria,
    equilibrium_at,
    frequencies,
    resolve_case,
    stability_at,
    stability_sweep,
)
from .analyses.campbell_diagram import Campbell, campbell
from .model.equations import BladeEquations
from .analyses.equilibrium import Equilibrium, solve_equilibria, solve_equilibrium
from .errors import CaseFileError, ConvergenceError, HingelessError, ParameterError
from .model.parameters import BUILTIN_CASES, Blade, Case, Options, builtin_case, load_case
from .analyses.response import Response, simulate
from .studies.sweeps import sweep
from .analyses.stability import CriticalPitch, Root, Stability, analyze
from .analyses import equilibrium, stability  # noqa: F401  (the modules, never shadowed)
from ._version import __version__


__all__ = [
    "Blade", "Options", "Case", "BUILTIN_CASES", "builtin_case", "load_case", "resolve_case",
    "BladeEquations", "Equilibrium", "solve_equilibrium", "solve_equilibria",
    "Stability", "Root", "analyze", "CriticalPitch",
    "build_equations", "equilibrium_at", "equilibria", "stability_at", "stability_sweep",
    "frequencies", "critical_pitch", "Campbell", "campbell", "Response", "simulate", "sweep",
    "HingelessError", "ParameterError", "CaseFileError", "ConvergenceError",
    "__version__",
]
