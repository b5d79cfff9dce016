"""The seed note's study as one reproducible report: figures and a Markdown file of numbers.

:func:`build_report` computes, for each aerodynamic model asked for,

* Fig. 2: the steady tip deflections and inflow against θ (``seed-fig2``);
* Figs. 3 and 4: the nonlinear time response to a tip disturbance (``seed-fig2`` at
  θ = 0.21, ``seed-fig4`` at θ = 0.2), the root loci that explain it, and the decay rate
  and frequency fitted from the simulated lag history beside the eigenvalue;
* the verification: θ_crit of ``seed-eq15`` beside the seed's 0.195 rad;
* each of the seed's six conclusions as a measured statement, with a figure and a verdict
  computed from the numbers (holds, holds partly, does not hold) and the reason;
* where Greenberg's and the quasi-steady model differ.

and writes ``report.md``, ``numbers.json`` (every number in the report) and the figures
(PNG and SVG) into one folder. Every number is computed when the report is built; nothing is
copied from elsewhere. The computations are independent tasks run on the studies' executor
(:mod:`hingeless.studies.execution`: the workers return results; only the caller writes). The module never prints:
progress goes to an optional ``progress(done, total, message)`` callback.

``quick=True`` runs the same report with N = 3 modes, coarse grids and short simulations
(for CI; its numbers are not converged and the report says so).

The rooms: :mod:`~.settings` (what is computed), :mod:`~.tasks` (the computations),
:mod:`~.figures` (the seed's figures and the verification), :mod:`~.conclusions` (the six
conclusions), :mod:`~.comparisons` (models compared), :mod:`~.text` (words and numbers) and
:mod:`~.build` (:func:`build_report` and the registry of sections).
"""

from .build import build_report
from .settings import SEED_THETA_CRIT, Report, ReportSettings

__all__ = ["SEED_THETA_CRIT", "Report", "ReportSettings", "build_report"]
