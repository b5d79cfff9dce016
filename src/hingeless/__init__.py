"""hingeless: vibration and aeroelastic stability of elastic hingeless rotor blades in hover.

The pipeline: parameters (:mod:`hingeless.parameters`) → modes (:mod:`hingeless.modes`) →
equations (:mod:`hingeless.equations`, the single nonlinear residual) → equilibrium
(:mod:`hingeless.equilibrium`) → stability (:mod:`hingeless.stability`). The functions of
:mod:`hingeless.analysis` run it for a case and are exported here: ``equilibrium_at``,
``equilibria``, ``stability_at``, ``stability_sweep``, ``frequencies``, ``critical_pitch``
(no function here has the name of a module, so ``hingeless.stability.sweep`` and
``hingeless.equilibrium.solve_equilibrium`` are the modules' functions). Conventions and
the derivation are in ``docs/theory.md``.
"""

from .analysis import (
    build_equations,
    critical_pitch,
    equilibria,
    equilibrium_at,
    frequencies,
    resolve_case,
    stability_at,
    stability_sweep,
)
from .campbell_diagram import Campbell, campbell
from .equations import BladeEquations
from .equilibrium import Equilibrium, solve_equilibria, solve_equilibrium
from .errors import CaseFileError, ConvergenceError, HingelessError, ParameterError
from .parameters import BUILTIN_CASES, Blade, Case, Options, builtin_case, load_case
from .response import Response, simulate
from .sweeps import sweep
from .stability import CriticalPitch, Root, Stability, analyze
from . import equilibrium, stability  # the modules, never shadowed by a function

__version__ = "0.2.0"

__all__ = [
    "Blade", "Options", "Case", "BUILTIN_CASES", "builtin_case", "load_case", "resolve_case",
    "BladeEquations", "Equilibrium", "solve_equilibrium", "solve_equilibria",
    "Stability", "Root", "analyze", "CriticalPitch",
    "build_equations", "equilibrium_at", "equilibria", "stability_at", "stability_sweep",
    "frequencies", "critical_pitch", "Campbell", "campbell", "Response", "simulate", "sweep",
    "HingelessError", "ParameterError", "CaseFileError", "ConvergenceError",
    "__version__",
]
