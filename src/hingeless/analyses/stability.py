"""Linear stability of one case: the documented module ``hingeless.stability``.

The names users and the docs reach through this module, from the rooms that hold them:
the linear analysis at one θ and its results (:mod:`.linear`: :func:`analyze`,
:class:`Stability`, :class:`Root`, :func:`eigen_analysis`; its state matrix from
:mod:`.state_space`: :func:`state_matrix`, :func:`inflow_perturbation`), the θ sweep
of one case (:mod:`.segments`: :func:`sweep`), the names of the roots (:mod:`.naming`:
:func:`label_roots`, :func:`carry_names`, :func:`vacuum_names`) and the critical pitch
(:mod:`.critical`: :func:`search_critical_pitch`, :class:`CriticalPitch`; the case-level
``hingeless.critical_pitch`` is :func:`hingeless.analyses.analysis.critical_pitch`).
"""

from __future__ import annotations

from .critical import (CriticalPitch, critical_result, critical_result_steps, critical_steps,
                       search_critical_pitch)
from .linear import (MIXED_THRESHOLD, UNSTABLE_TOLERANCE, LightAnalysis, Root, Stability,
                     analyze, eigen_analysis, eigen_parts, equal_root_order,
                     lowest_block_mode, root_order, stability_record)
from .naming import carry_names, label_roots, label_roots_steps, vacuum_names
from .scan import MAX_STRIDE, scan_crossing
from .segments import sweep
from .state_space import inflow_perturbation, state_matrix
from .tracking import match_roots, predict_roots

__all__ = [
    "lowest_block_mode",
    "MIXED_THRESHOLD",
    "UNSTABLE_TOLERANCE",
    "Root",
    "Stability",
    "analyze",
    "sweep",
    "eigen_analysis",
    "eigen_parts",
    "state_matrix",
    "inflow_perturbation",
    "CriticalPitch",
    "search_critical_pitch",
    "label_roots",
    "carry_names",
    "vacuum_names",
    "scan_crossing",
    "critical_steps",
    "critical_result",
    "root_order",
    "equal_root_order",
    "LightAnalysis",
    "label_roots_steps",
    "critical_result_steps",
    "stability_record",
    "MAX_STRIDE",
    "match_roots",
    "predict_roots",
]
