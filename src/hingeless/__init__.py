"""hingeless: vibration and aeroelastic stability of elastic hingeless rotor blades in hover.

The names here are the case-level API: a case in, a result out, each function taking a
:class:`Case`, a built-in case name or a case-file path, and any Blade or Options field as a
keyword. README.md ("Python", "The package's names") lists them, each with what it returns;
``__all__`` is exactly that list.

* a case: :func:`load_case`, :func:`builtin_case`, :data:`BUILTIN_CASES`,
  :func:`resolve_case`, :class:`Case`, :class:`Blade`, :class:`Options`;
* the analyses: :func:`equilibrium_at`, :func:`stability_at`, :func:`stability_sweep`,
  :func:`frequencies`, :func:`critical_pitch`, :func:`campbell`, :func:`simulate`,
  :func:`sweep`, :func:`mode_shape`;
* their results: :class:`Equilibrium`, :class:`Stability`, :class:`Root`,
  :class:`CriticalPitch`, :class:`Campbell`, :class:`Response`, :class:`ModeShape`
  (a sweep returns an :class:`xarray.Dataset`);
* the errors and the warning: :mod:`hingeless.errors`.

The layers below are importable for work at the level of the equations
(:class:`hingeless.model.equations.BladeEquations`, ``hingeless.stability.analyze``,
``hingeless.equilibrium.solve_equilibrium``; ``build_equations``, ``equilibria``,
``solve_equilibria``, ``analyze`` and ``BladeEquations`` are also here, outside
``__all__``, as in earlier versions). ``hingeless.equilibrium`` and ``hingeless.stability``
are the modules (no function here has the name of a module). The layers, bottom to top:
:mod:`hingeless.model` (parameters, modes, the single nonlinear residual),
:mod:`hingeless.analyses` (equilibrium, stability, time response, Campbell diagram; the
functions above), :mod:`hingeless.studies` (sweeps, maps, the store) and
:mod:`hingeless.interfaces` (command line, plots, report); docs/architecture.md.
Conventions and the derivation are in ``docs/theory.md``.
"""

from ._version import __version__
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
from .analyses.mode_shapes import ModeShape, mode_shape
from .errors import (CaseFileError, ConvergenceError, HingelessError, HingelessWarning,
                     ParameterError, ResourceError)
from .model.parameters import BUILTIN_CASES, Blade, Case, Options, builtin_case, load_case
from .analyses.response import Response, simulate
from .studies.sweeps import sweep
from .analyses.stability import CriticalPitch, Root, Stability, analyze
from .analyses import equilibrium, stability  # noqa: F401  (the modules, never shadowed)

__all__ = [
    # a case
    "load_case", "builtin_case", "BUILTIN_CASES", "resolve_case", "Case", "Blade", "Options",
    # the analyses of a case
    "equilibrium_at", "stability_at", "stability_sweep", "frequencies", "critical_pitch",
    "campbell", "simulate", "sweep", "mode_shape",
    # their results
    "Equilibrium", "Stability", "Root", "CriticalPitch", "Campbell", "Response", "ModeShape",
    # errors and the warning
    "HingelessError", "ParameterError", "CaseFileError", "ConvergenceError", "ResourceError",
    "HingelessWarning",
    "__version__",
]
