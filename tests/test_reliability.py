"""Reliability: bad output paths, bad schedulers, too many workers, results outside the
model's validity, the Python API's argument checks, and the small consistency fixes
(issue 7, items 3-7 and 9)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hingeless as h
from hingeless.errors import ParameterError


# --------------------------------------------------------------------------- item 7: API


def test_documented_module_functions_are_not_shadowed():
    import hingeless.equilibrium
    import hingeless.stability

    assert h.stability is hingeless.stability
    assert h.equilibrium is hingeless.equilibrium
    assert callable(h.stability.sweep)  # named in docs/sweeps.md
    assert callable(h.stability.critical_pitch)
    assert callable(h.equilibrium.solve_equilibrium)
    state = h.equilibrium_at("seed-eq15", 0.1, modes=2)
    roots = h.stability_at("seed-eq15", 0.1, modes=2)
    assert state.theta == 0.1 and roots.theta == 0.1


@pytest.mark.parametrize("function, arguments, name", [
    ("equilibrium_at", {"theta": math.nan}, "theta"),
    ("equilibrium_at", {"theta": math.inf}, "theta"),
    ("equilibrium_at", {"theta": [0.1, 0.2]}, "theta"),
    ("equilibrium_at", {"theta": "0.1"}, "theta"),
    ("stability_at", {"theta": math.nan}, "theta"),
    ("stability_sweep", {"thetas": [0.1, math.nan]}, "thetas[1]"),
    ("stability_sweep", {"thetas": "0:0.1:2"}, "thetas"),
    ("frequencies", {"theta": -math.inf}, "theta"),
    ("critical_pitch", {"start": math.nan}, "start"),
    ("simulate", {"theta": math.nan}, "theta"),
    ("simulate", {"theta": [0.1]}, "theta"),
    ("simulate", {"theta": 0.1, "disturbance": "tip_lag=0.001"}, "disturbance"),
    ("simulate", {"theta": 0.1, "disturbance": [("tip_lag", 0.001)]}, "disturbance"),
    ("simulate", {"theta": 0.1, "disturbance": {"tip_lag": "big"}}, "disturbance tip_lag"),
    ("simulate", {"theta": 0.1, "rtol": "tight"}, "rtol"),
    ("sweep", {"grid": {"kappa": [0.001, 0.002]}, "theta": "a"}, "theta"),
    ("sweep", {"grid": {"kappa": [0.001, 0.002]}, "theta": [0.1, "x"]}, "theta[1]"),
])
def test_python_api_arguments_are_parameter_errors(function, arguments, name):
    with pytest.raises(ParameterError, match=r"^" + name.replace("[", r"\[").replace("]", r"\]")):
        getattr(h, function)("seed-eq15", modes=1, **arguments)


def test_python_api_accepts_numpy_pitch_values():
    states = h.equilibria(h.build_equations("seed-eq15", modes=1), np.array([0.0, 0.1]))
    assert [s.theta for s in states] == [0.0, 0.1]
    assert h.equilibrium_at("seed-eq15", np.float64(0.1), modes=1).theta == 0.1
